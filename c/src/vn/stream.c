/*
 * stream.c — the streaming framer: bytes pushed in chunks of any size come
 * out as events (an ASCII message, a binary packet, a rejected run), every
 * byte in exactly one, with its stream offset and line.
 */
#include "vn_private.h"

#include <string.h>

static int starts_record(unsigned char c)
{
    return c == '$' || c == QN_VN_SYNC;
}

void qn_vn_stream_init(qn_vn_stream *s, unsigned flags)
{
    s->start = s->end = 0;
    s->offset = 0;
    s->line = 1;
    s->flags = flags;
    s->at_end = 0;
    s->header_len = 0;
}

size_t qn_vn_push(qn_vn_stream *s, const unsigned char *data, size_t n)
{
    size_t room;
    if (s->start > 0) { /* keep what is held at the front */
        memmove(s->buf, s->buf + s->start, s->end - s->start);
        s->end -= s->start;
        s->start = 0;
    }
    room = QN_VN_BUFFER - s->end;
    if (n > room)
        n = room;
    memcpy(s->buf + s->end, data, n);
    s->end += n;
    return n;
}

void qn_vn_finish(qn_vn_stream *s)
{
    s->at_end = 1;
}

/* the LF bytes in p[0..n), 8 at a time (as the portable line scan tests bytes) */
static unsigned long count_lf(const unsigned char *p, size_t n)
{
    size_t i = 0;
    unsigned long count = 0;
    for (; i + 8 <= n; i += 8) {
        unsigned long long w, zero;
        memcpy(&w, p + i, 8);
        w ^= QN_VN_BYTES('\n');
        /* 0x80 where LF was, then the sum of the bytes */
        zero = ~(((w & QN_VN_BYTES(0x7F)) + QN_VN_BYTES(0x7F)) | w) & QN_VN_BYTES(0x80);
        count += (unsigned long)(((zero >> 7) * QN_VN_BYTES(1)) >> 56);
    }
    for (; i < n; i++)
        count += p[i] == '\n';
    return count;
}

/* Emits buf[start, start + length) as an event and moves past it; its first
 * no_lf bytes are known to hold no LF (the line count skips them). */
static int emit(qn_vn_stream *s, qn_vn_event *ev, qn_vn_event_kind kind, int reason, size_t length,
                size_t no_lf)
{
    ev->kind = kind;
    ev->reason = reason;
    ev->offset = s->offset;
    ev->line = s->line;
    ev->length = length;
    ev->bytes = s->buf + s->start;
    s->line += count_lf(s->buf + s->start + no_lf, length - no_lf);
    s->start += length;
    s->offset += length;
    return 1;
}

/* Whether waiting can change a decision: not after qn_vn_finish, and not when
 * the buffer is full (then the bytes held must be decided on as they are). */
static int more_may_come(const qn_vn_stream *s)
{
    return !s->at_end && s->end - s->start < QN_VN_BUFFER;
}

/* the first index in [from, to) that could start a record, or to */
static size_t next_start(const qn_vn_stream *s, size_t from, size_t to)
{
    while (from < to && !starts_record(s->buf[from]))
        from++;
    return from;
}

/* CR and LF bytes at buf[i..): how many (the line end of a record) */
static size_t line_end(const qn_vn_stream *s, size_t i)
{
    size_t k = i;
    while (k < s->end && (s->buf[k] == '\r' || s->buf[k] == '\n'))
        k++;
    return k - i;
}

/*
 * An ASCII sentence: '$', its body up to '*', and the checksum field. A
 * sentence with a checksum field of a valid form (2 or 4 hex digits, or XX)
 * is decided on whatever byte follows the field, since that byte (a quote, a
 * comma, a space, a NUL) cannot continue it: so sentences kept inside CSV
 * cells or other text are found, and one that ends the stream is complete.
 * The line end right after it belongs to it. A candidate without such a
 * field is malformed when a line end stops it, else truncated (cut by the
 * next record, another byte or the end of the stream).
 */
static int next_ascii(qn_vn_stream *s, qn_vn_event *ev)
{
    const size_t a = s->start, held = s->end - a;
    size_t i, eol, star, field;
    unsigned x;
    qn_vn_status status;
    i = a + qn_vn_scan_line(s->buf + a, held < QN_VN_MAX_ASCII ? held : QN_VN_MAX_ASCII, &star, &x);
    if (i - a >= QN_VN_MAX_ASCII)
        return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_MALFORMED, next_start(s, a + 1, i) - a, 0);
    if (i == s->end && more_may_come(s))
        return 0; /* the sentence or its checksum field may go on */
    star += a;
    field = star < i ? i - star - 1 : 0;
    if (field != 2 && field != 4 && (i == s->end || (s->buf[i] != '\r' && s->buf[i] != '\n')))
        return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_TRUNCATED, i - a, 0);
    eol = line_end(s, i);
    if (i + eol == s->end && more_may_come(s))
        return 0; /* more of the line end may come */
    status = qn_vn_parse_line((const char *)s->buf + a, i - a, star - a, x, s->flags, &ev->ascii);
    if (status == QN_VN_OK)
        return emit(s, ev, QN_VN_EVENT_ASCII, 0, i - a + eol, i - a);
    return emit(s, ev, QN_VN_EVENT_REJECTED, (int)status, i - a + eol, i - a);
}

/* Rejects from buf[start] up to the next byte that could start a record, once
 * that byte is held (so that the runs do not depend on the chunking). */
static int reject_to_next_start(qn_vn_stream *s, qn_vn_event *ev, int reason)
{
    size_t g = next_start(s, s->start + 1, s->end);
    if (g == s->end && more_may_come(s))
        return 0;
    return emit(s, ev, QN_VN_EVENT_REJECTED, reason, g - s->start, 0);
}

/* The length that the header at p implies (as qn_vn_walk_header returns it),
 * remembered for the header last walked when the header fixes it: packets of
 * one layout in a row are the common case, and comparing a header is cheaper
 * than walking it. */
static long packet_length(qn_vn_stream *s, const unsigned char *p, size_t held)
{
    size_t unused, h;
    long length;
    if (s->header_len > 0 && held >= s->header_len && memcmp(p, s->header, s->header_len) == 0)
        return (long)s->packet_len;
    length = qn_vn_walk_header(p, held, -1, -1, &unused);
    h = length > 0 && qn_vn_length_is_fixed(p) ? qn_vn_binary_header_length(p) : 0;
    if (h > 0 && h <= sizeof s->header) {
        memcpy(s->header, p, h);
        s->header_len = h;
        s->packet_len = (size_t)length;
    }
    return length;
}

static int next_binary(qn_vn_stream *s, qn_vn_event *ev)
{
    const size_t a = s->start;
    size_t n;
    long length = packet_length(s, s->buf + a, s->end - a);
    if (length == 0 && more_may_come(s))
        return 0;
    if (length <= 0) {
        int reason = length == -1 ? QN_VN_UNKNOWN : length == -2 ? QN_VN_MALFORMED : QN_VN_TRUNCATED;
        return reject_to_next_start(s, ev, reason);
    }
    n = (size_t)length;
    if (s->end - a < n) {
        if (more_may_come(s))
            return 0;
        return reject_to_next_start(s, ev, QN_VN_TRUNCATED);
    }
    if (qn_vn_crc16(s->buf + a + 1, n - 1) == 0)
        return emit(s, ev, QN_VN_EVENT_BINARY, 0, n, 0);
    return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_BAD_CHECKSUM, next_start(s, a + 1, a + n) - a, 0);
}

int qn_vn_next(qn_vn_stream *s, qn_vn_event *ev)
{
    size_t g;
    if (s->start == s->end)
        return 0;
    if (s->buf[s->start] == '$')
        return next_ascii(s, ev);
    if (s->buf[s->start] == QN_VN_SYNC)
        return next_binary(s, ev);
    g = next_start(s, s->start, s->end);
    if (g == s->end && more_may_come(s))
        return 0; /* the run of garbage may go on */
    return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_GARBAGE, g - s->start, 0);
}
