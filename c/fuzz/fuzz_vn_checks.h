/*
 * fuzz_vn_checks.h — the invariants every fuzz target of the VectorNav parser
 * checks, included by each (c/fuzz/fuzz_*.c), each a libFuzzer target run
 * under ASan and UBSan by `make fuzz`. check_stream feeds bytes to the stream
 * parser and checks the accounting: events tile the stream exactly, each
 * accepted ASCII event re-parses to the same message, each accepted binary
 * packet of decodable fields is written back byte for byte from its values,
 * a sentence ends where its checksum field does (the next byte cannot
 * continue it), a rejected sentence is rejected for the reason it has alone,
 * and the same events come out whatever the chunk size, and from a fresh
 * parser started where an event ends (what the threads of the binding rely
 * on: vn_parallel.c). An accepted async message (or register read of one)
 * has its table's field count, its integer fields integers, its trailers
 * within their widths, and re-parses to the same values and trailers.
 */
#ifndef FUZZ_VN_CHECKS_H
#define FUZZ_VN_CHECKS_H

#include "quatnav_vn.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static qn_vn_stream st;

/* The values of one field (or entry) of the given slots at p, into floats[]
 * and ints[]; 0 if a float is a NaN (a signalling NaN may come back quiet). */
static int take_values(const qn_vn_slot *slots, int m, const unsigned char *p, double *floats,
                       size_t *nfloat, unsigned long long *ints, size_t *nint)
{
    int j;
    for (j = 0; j < m; j++) {
        const qn_vn_value v = qn_vn_wire_value(slots[j].type, p + slots[j].at);
        if (slots[j].type == QN_VN_F32 || slots[j].type == QN_VN_F64) {
            if (v.f != v.f)
                return 0;
            floats[(*nfloat)++] = v.f;
        } else {
            ints[(*nint)++] = (unsigned long long)v.i;
        }
    }
    return 1;
}

/* the bytes of a field (or entry) the slots do not cover: reserved */
static size_t slots_end(const qn_vn_slot *slots, int m)
{
    size_t end = 0;
    int j;
    for (j = 0; j < m; j++)
        if (slots[j].at + (size_t)qn_vn_wire_bytes(slots[j].type) > end)
            end = slots[j].at + (size_t)qn_vn_wire_bytes(slots[j].type);
    return end;
}

/* The fields of an accepted packet tile it from the header to the CRC, and a
 * variable-length field's size is its fixed part and its entries. */
static void check_located(const unsigned char *packet, size_t n)
{
    qn_vn_located at[QN_VN_MAX_LOCATED];
    const size_t m = qn_vn_binary_locate(packet, n, at, QN_VN_MAX_LOCATED);
    size_t k, end = qn_vn_binary_header_length(packet);
    if (m == 0 || end == 0)
        abort();
    for (k = 0; k < m; k++) {
        const long f = qn_vn_binary_index(at[k].group, at[k].bit);
        qn_vn_slot slots[16];
        if (at[k].at != end)
            abort();
        end += at[k].size;
        if (f >= 0 && qn_vn_binary_entry_plan((size_t)f, slots) > 0) {
            const size_t entries = qn_vn_binary_entries((size_t)f, packet + at[k].at);
            const size_t one = slots_end(slots, qn_vn_binary_entry_plan((size_t)f, slots));
            if (entries > 0 && qn_vn_binary_entry_at((size_t)f, packet + at[k].at, entries - 1) +
                                       one != packet + at[k].at + at[k].size)
                abort();
        }
    }
    if (end + 2 != n)
        abort();
}

/* A packet whose fields are all in the core's table (and whose reserved bytes
 * are 0) comes back from the writer as it was, entries and all. */
static void rewrite(const unsigned char *packet, size_t n)
{
    qn_vn_located at[QN_VN_MAX_LOCATED];
    const size_t m = qn_vn_binary_locate(packet, n, at, QN_VN_MAX_LOCATED);
    size_t ks[QN_VN_MAX_LOCATED], k, nfloat = 0, nint = 0, e;
    static double floats[4096];
    static unsigned long long ints[4096];
    static unsigned char out[QN_VN_BUFFER];
    for (k = 0; k < m; k++) {
        const long f = qn_vn_binary_index(at[k].group, at[k].bit);
        const unsigned char *p = packet + at[k].at;
        qn_vn_slot slots[16];
        int nslots;
        size_t b, fixed = at[k].size;
        if (f < 0)
            return; /* a field located but not decoded */
        ks[k] = (size_t)f;
        nslots = qn_vn_binary_plan(ks[k], slots);
        if (!take_values(slots, nslots, p, floats, &nfloat, ints, &nint))
            return;
        nslots = qn_vn_binary_entry_plan(ks[k], slots);
        for (e = 0; nslots > 0 && e < qn_vn_binary_entries(ks[k], p); e++)
            if (!take_values(slots, nslots, qn_vn_binary_entry_at(ks[k], p, e), floats, &nfloat,
                             ints, &nint))
                return;
        if (nslots > 0)
            fixed = (size_t)(qn_vn_binary_entry_at(ks[k], p, 0) - p);
        nslots = qn_vn_binary_plan(ks[k], slots);
        for (b = slots_end(slots, nslots); b < fixed; b++)
            if (p[b] != 0)
                return; /* reserved bytes the writer writes as 0 */
    }
    if (qn_vn_binary_write(ks, m, floats, ints, out, sizeof out) != n || memcmp(out, packet, n) != 0)
        abort();
}

/* the row of the table of messages of type, or NULL for a reply */
static const qn_vn_message_info *message_row(qn_vn_ascii_type type)
{
    size_t n, k;
    const qn_vn_message_info *m = qn_vn_ascii_messages(&n);
    for (k = 0; k < n; k++)
        if (m[k].type == type)
            return &m[k];
    return 0;
}

static int is_count(double v, double most)
{
    return v >= 0 && v <= most && v == (double)(unsigned long long)v;
}

/* An accepted message, and its re-parse from its own bytes, against the table. */
static void check_message(const qn_vn_ascii *msg, const qn_vn_ascii *again)
{
    const qn_vn_message_info *m = message_row(msg->type);
    int k;
    if (m == 0)
        return;
    if (msg->n != m->fields || (msg->reg != 0 && msg->reg != m->reg) ||
        (msg->trailers & ~(QN_VN_TRAILER_STATUS | QN_VN_TRAILER_COUNT)) != 0 ||
        (msg->trailers & QN_VN_TRAILER_STATUS && msg->status > 0xFFFFu) ||
        (msg->trailers & QN_VN_TRAILER_COUNT && !is_count(msg->count, 999999999999999.0)))
        abort();
    for (k = 0; k < m->fields; k++)
        if (m->integers >> k & 1u &&
            !is_count(msg->v[k], m->hex >> k & 1u ? 4294967295.0 : 999999999999999.0))
            abort();
    if (again->type != msg->type || again->reg != msg->reg || again->trailers != msg->trailers ||
        (msg->trailers & QN_VN_TRAILER_STATUS && again->status != msg->status) ||
        (msg->trailers & QN_VN_TRAILER_COUNT && again->count != msg->count) ||
        memcmp(again->v, msg->v, sizeof msg->v[0] * (size_t)msg->n) != 0)
        abort();
}

typedef struct {
    unsigned long long offset;
    size_t length;
    int kind, reason;
} event_row;

#define MAX_ROWS 4096
static event_row rows_all[MAX_ROWS], rows_from[MAX_ROWS];

static int checksum_byte(unsigned char c)
{
    return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'F') || (c >= 'a' && c <= 'f') || c == 'X';
}

/* the event's sentence without its line end */
static size_t sentence_length(const qn_vn_event *ev)
{
    size_t len = ev->length;
    while (len > 0 && (ev->bytes[len - 1] == '\r' || ev->bytes[len - 1] == '\n'))
        len--;
    return len;
}

/* runs data through the parser; returns the number of events (the first
 * MAX_ROWS in rows), aborts on a broken invariant */
static size_t run(const unsigned char *data, size_t n, size_t chunk, unsigned long long *digest,
                  event_row *rows)
{
    qn_vn_event ev;
    size_t pos = 0, events = 0;
    unsigned long long covered = 0;
    qn_vn_stream_init(&st, QN_VN_ALLOW_NO_CHECKSUM);
    *digest = 0;
    for (;;) {
        if (pos < n)
            pos += qn_vn_push(&st, data + pos, n - pos < chunk ? n - pos : chunk);
        else
            qn_vn_finish(&st);
        while (qn_vn_next(&st, &ev)) {
            if (ev.offset != covered || ev.length == 0 || ev.offset + ev.length > n ||
                memcmp(ev.bytes, data + ev.offset, ev.length) != 0)
                abort();
            if (ev.kind == QN_VN_EVENT_ASCII) {
                qn_vn_ascii again;
                size_t len = sentence_length(&ev);
                if (qn_vn_parse_ascii((const char *)ev.bytes, len, QN_VN_ALLOW_NO_CHECKSUM,
                                      &again) != QN_VN_OK ||
                    again.n != ev.ascii.n ||
                    (ev.offset + len < n && checksum_byte(data[ev.offset + len])))
                    abort();
                /* a reply's values within what it can hold: an error's one code
                 * of 2 hex digits, a register's id and at most QN_VN_MAX_FIELDS */
                if ((ev.ascii.type == QN_VN_ERR &&
                     (ev.ascii.n != 1 || !(ev.ascii.v[0] >= 0 && ev.ascii.v[0] <= 255))) ||
                    ev.ascii.n < 0 || ev.ascii.n > QN_VN_MAX_FIELDS || ev.ascii.reg < 0 ||
                    ev.ascii.reg > 255)
                    abort();
                check_message(&ev.ascii, &again);
            }
            if (ev.kind == QN_VN_EVENT_REJECTED &&
                (ev.reason == QN_VN_BAD_CHECKSUM || ev.reason == QN_VN_NO_CHECKSUM ||
                 ev.reason == QN_VN_UNKNOWN || ev.reason == QN_VN_FOREIGN) &&
                ev.bytes[0] == '$') {
                qn_vn_ascii again;
                if (qn_vn_parse_ascii((const char *)ev.bytes, sentence_length(&ev),
                                      QN_VN_ALLOW_NO_CHECKSUM, &again) != (qn_vn_status)ev.reason)
                    abort();
            }
            if (rows != NULL && events < MAX_ROWS) {
                rows[events].offset = ev.offset;
                rows[events].length = ev.length;
                rows[events].kind = (int)ev.kind;
                rows[events].reason = ev.reason;
            }
            if (ev.kind == QN_VN_EVENT_BINARY) {
                check_located(ev.bytes, ev.length);
                rewrite(ev.bytes, ev.length);
            }
            covered += ev.length;
            *digest = *digest * 1000003u + ev.offset * 31u + (unsigned)ev.kind * 7u +
                      (unsigned)ev.reason;
            events++;
        }
        if (pos == n && st.at_end)
            break;
    }
    if (covered != n)
        abort();
    return events;
}

/* data[0..size) through the parser in pushes of chunk bytes and in one,
 * then from the end of the middle event: the checks above, and the same
 * events each way */
static void check_stream(const unsigned char *data, size_t size, size_t chunk)
{
    unsigned long long a, b;
    size_t all;
    run(data, size, chunk, &a, NULL);
    all = run(data, size, size + 1, &b, rows_all);
    if (a != b) /* the chunking must not change the events */
        abort();
    if (all >= 2 && all <= MAX_ROWS) { /* a fresh parser from the end of the middle event */
        const size_t e = all / 2 - 1, from = (size_t)(rows_all[e].offset + rows_all[e].length);
        size_t k, rest = run(data + from, size - from, chunk, &b, rows_from);
        if (rest != all - e - 1)
            abort();
        for (k = 0; k < rest; k++)
            if (rows_from[k].offset + from != rows_all[e + 1 + k].offset ||
                rows_from[k].length != rows_all[e + 1 + k].length ||
                rows_from[k].kind != rows_all[e + 1 + k].kind ||
                rows_from[k].reason != rows_all[e + 1 + k].reason)
                abort();
    }
}

/* the input, read from the front; past its end every byte reads as 0 */
typedef struct {
    const uint8_t *p;
    size_t n;
} input;

static inline unsigned take_byte(input *in)
{
    unsigned b = 0;
    if (in->n > 0) {
        b = in->p[0];
        in->p++;
        in->n--;
    }
    return b;
}

/* width little-endian bytes of the input */
static inline unsigned long long take_bits(input *in, int width)
{
    unsigned long long v = 0;
    int b;
    for (b = 0; b < width; b++)
        v |= (unsigned long long)take_byte(in) << (8 * b);
    return v;
}

#endif
