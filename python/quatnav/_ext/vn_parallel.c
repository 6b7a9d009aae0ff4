/*
 * vn_parallel.c — a large chunk parsed on several threads into the result
 * one thread would give.
 *
 * The events from a byte on depend only on the bytes from there (the stream
 * parser's events do not depend on how the bytes arrive), so a chunk is cut
 * into pieces at bytes where a fresh parser accepts a record. The calling
 * thread parses pieces from the front, in order, straight into the result;
 * the other threads take pieces from the back, each parsed by a fresh parser
 * into rows of its own, until the two ends meet: so the work divides itself
 * whatever each thread's speed (the caller's is lower: its rows are fresh
 * pages), and a thread held up by other work on the machine just takes fewer
 * (qn_threads_share of threads.c). Then the pieces from the back are stitched
 * in order: the parser of all before a piece goes on into it until one of its
 * events ends exactly where the piece begins. Then the piece's events are the
 * ones a single parser gives (their lines shifted by the lines before it) and
 * its parser takes over; if instead an event spans the cut (a record the cut
 * fell into), the rest of the piece is parsed again, in order. Either way the result is one thread's,
 * exactly.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "threads.h"
#include "vn_parallel.h"

#define PIECE (1u << 19) /* bytes: small enough to share out evenly, large to stitch rarely */
#define CUT_SEARCH 65536 /* bytes searched for a cut */

typedef struct {
    const unsigned char *data;
    size_t n;
    qn_vn_stream st;
    collected *c;
    int ok;
} piece;

/* the pieces of a chunk as qn_threads_share hands them out */
typedef struct {
    piece *pieces;
    collected **spare; /* the pieces' rows, allocated on first use and kept (warm pages) */
    qn_vn_stream *st;  /* the parser of all before: the front pieces go on in it into c */
    collected *c;
    int ok;
} chunk;

/* piece k from the front: parsed in order, straight into the result */
static int parse_front(void *arg, int k)
{
    chunk *ch = arg;
    ch->ok = run_stream(ch->st, ch->pieces[k].data, ch->pieces[k].n, 0, collect, ch->c);
    return ch->ok;
}

/* piece k from the back: parsed by a fresh parser into rows of its own */
static void parse_back(void *arg, int k)
{
    chunk *ch = arg;
    piece *p = &ch->pieces[k];
    if (ch->spare[k] == NULL)
        ch->spare[k] = PyMem_RawCalloc(1, sizeof *ch->spare[k]);
    p->c = ch->spare[k];
    p->ok = p->c != NULL && run_stream(&p->st, p->data, p->n, 0, collect, p->c);
}

/* whether a fresh parser accepts a record at data[0] */
static int record_starts(const unsigned char *data, size_t n, unsigned flags)
{
    qn_vn_stream st;
    qn_vn_event ev;
    qn_vn_stream_init(&st, flags);
    qn_vn_push(&st, data, n);
    return qn_vn_next(&st, &ev) && ev.kind != QN_VN_EVENT_REJECTED;
}

/* the first byte in data[from, to) where a fresh parser accepts a record, or 0 */
static size_t cut_at(const unsigned char *data, size_t n, size_t from, size_t to, unsigned flags)
{
    size_t k;
    for (k = from; k < to; k++)
        if ((data[k] == '$' || data[k] == 0xFA) && record_starts(data + k, n - k, flags))
            return k;
    return 0;
}

/* Parses on from data[*pos] (up to data[to]) into st and c until an event
 * ends exactly at stream offset b: 1 (the piece from b may be taken); or ends
 * beyond it, or the bytes run out: 0 (parse on in order from *pos); -1 on an
 * error. */
static int reach(qn_vn_stream *st, collected *c, const unsigned char *data, size_t *pos, size_t to,
                 unsigned long long b)
{
    qn_vn_event ev;
    if (st->start == st->end && st->offset == b)
        return 1;
    while (*pos < to) {
        *pos += qn_vn_push(st, data + *pos, to - *pos);
        while (qn_vn_next(st, &ev)) {
            if (!collect(&ev, c))
                return -1;
            if (ev.offset + ev.length >= b)
                return ev.offset + ev.length == b;
        }
    }
    return 0;
}

int run_parallel(qn_vn_stream *st, collected *c, collected **spare, const unsigned char *data,
                 size_t n, int threads)
{
    piece *pieces;
    chunk ch;
    size_t starts[MAX_PIECES + 1], pos, want = n / PIECE;
    const unsigned long long base = st->offset + (st->end - st->start); /* of data[0] */
    int np = 1, k, front;
    if (want > MAX_PIECES)
        want = MAX_PIECES;
    if (threads < 2 || want < 2)
        return run_stream(st, data, n, 0, collect, c);
    starts[0] = 0;
    for (k = 1; k < (int)want; k++) {
        const size_t from = (size_t)k * (n / want);
        const size_t at = cut_at(data, n, from, from + CUT_SEARCH < n ? from + CUT_SEARCH : n,
                                 st->flags);
        if (at > starts[np - 1])
            starts[np++] = at;
    }
    starts[np] = n;
    pieces = PyMem_RawCalloc((size_t)np, sizeof *pieces); /* (a parser is 1 kB and more) */
    if (pieces == NULL)
        return 0;
    for (k = 0; k < np; k++) {
        piece *p = &pieces[k];
        p->data = data + starts[k];
        p->n = starts[k + 1] - starts[k];
        qn_vn_stream_init(&p->st, st->flags);
        p->st.offset = base + starts[k];
    }
    ch.pieces = pieces;
    ch.spare = spare;
    ch.st = st;
    ch.c = c;
    ch.ok = 1;
    front = qn_threads_share(np, threads, parse_front, parse_back, &ch);
    for (k = front; k < np && ch.ok; k++) { /* the pieces from the back, stitched in order */
        piece *p = &pieces[k];
        int r = 0;
        pos = starts[k];
        if (p->ok && mergeable(c, p->c))
            r = reach(st, c, data, &pos, starts[k + 1], base + starts[k]);
        if (r == 1) {
            const unsigned long lines = st->line - 1; /* before the piece */
            ch.ok = merge(c, p->c, (long long)lines);
            p->st.line += lines;
            *st = p->st;
        } else {
            ch.ok = r == 0 && run_stream(st, data + pos, starts[k + 1] - pos, 0, collect, c);
        }
    }
    for (k = 0; k < np; k++)
        if (pieces[k].c != NULL)
            empty_collected(pieces[k].c);
    PyMem_RawFree(pieces);
    return ch.ok;
}
