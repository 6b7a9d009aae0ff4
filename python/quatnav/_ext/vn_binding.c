/*
 * The VectorNav protocol of the C core (c/src/vn_protocol.c) for quatnav.vn:
 * VnReader parses a log in chunks into rows grouped by message (and records
 * every rejected run), VnStream hands out the events of a live stream, and
 * the checksums and the binary writer. Parsing runs without the GIL; no
 * protocol logic here.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_22_API_VERSION
#define NO_IMPORT_ARRAY
#define PY_ARRAY_UNIQUE_SYMBOL quatnav_ARRAY_API
#include <numpy/arrayobject.h>

#include <pthread.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "quatnav_vn.h"
#include "vn_binding.h"

/* Rows of 8-byte cells (doubles and 64-bit integers) in the layout of the
 * structured arrays quatnav.vn returns, handed to numpy without a copy. Small
 * ones grow with PyMem_Raw* (usable without the GIL). On Linux, from
 * MAPPED_ROWS bytes on, they get a mapping of their own, which mremap grows
 * without moving a byte (glibc's realloc copies: once a large buffer has been
 * freed it keeps buffers up to 32 MB in the heap), and which is asked for
 * transparent huge pages as numpy asks for its arrays of 4 MB and more
 * (numpy/_core/src/multiarray/alloc.c): fresh pages then fault in 2 MB at a
 * time instead of 4 kB, and first writes to the rows are a large part of a
 * parse. */
typedef struct {
    unsigned char *p;
    size_t n, cap; /* bytes */
    int mapped;    /* p is a mapping of cap bytes */
} rows;

#if defined(__linux__) && defined(MREMAP_MAYMOVE)
#define MAPPED_ROWS (4u << 20)
#endif

/* r->p with room for cap bytes (cap > r->cap); 0 when out of memory */
static int grow(rows *r, size_t cap)
{
    unsigned char *p;
#ifdef MAPPED_ROWS
    if (cap >= MAPPED_ROWS) {
        p = r->mapped ? mremap(r->p, r->cap, cap, MREMAP_MAYMOVE)
                      : mmap(NULL, cap, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED)
            return 0;
        (void)madvise(p, cap, MADV_HUGEPAGE); /* a hint: without it the rows work the same */
        if (!r->mapped) {
            memcpy(p, r->p, r->n);
            PyMem_RawFree(r->p);
        }
        r->p = p;
        r->cap = cap;
        r->mapped = 1;
        return 1;
    }
#endif
    p = PyMem_RawRealloc(r->p, cap);
    if (p == NULL)
        return 0;
    r->p = p;
    r->cap = cap;
    return 1;
}

/* room in r for `bytes` more (its capacity doubled as often as needed); 0
 * when out of memory */
static int room(rows *r, size_t bytes)
{
    size_t cap = r->cap ? 2 * r->cap : 1 << 16;
    if (r->n + bytes <= r->cap)
        return 1;
    while (cap < r->n + bytes)
        cap *= 2;
    return grow(r, cap);
}

static int put(rows *r, const void *cells, size_t k)
{
    if (!room(r, 8 * k))
        return 0;
    memcpy(r->p + r->n, cells, 8 * k);
    r->n += 8 * k;
    return 1;
}

static int put_int(rows *r, long long v)
{
    return put(r, &v, 1);
}

/* a row of an ASCII record: its k values, then the event's offset and line */
static int put_row(rows *r, const double *values, size_t k, const qn_vn_event *ev)
{
    const long long at[2] = {(long long)ev->offset, (long long)ev->line};
    if (!room(r, 8 * (k + 2)))
        return 0;
    memcpy(r->p + r->n, values, 8 * k);
    memcpy(r->p + r->n + 8 * k, at, 16);
    r->n += 8 * (k + 2);
    return 1;
}

static void free_rows(rows *r)
{
#ifdef MAPPED_ROWS
    if (r->mapped) {
        munmap(r->p, r->cap);
        return;
    }
#endif
    PyMem_RawFree(r->p);
}

/* the bytes a numpy array was handed, freed with it */
static void free_capsule(PyObject *capsule)
{
    rows *r = PyCapsule_GetPointer(capsule, NULL);
    free_rows(r);
    PyMem_RawFree(r);
}

/* r's bytes cut to size: 0 when out of memory (r is kept) */
static int fit(rows *r)
{
    unsigned char *p;
#ifdef MAPPED_ROWS
    if (r->mapped) { /* shrinks in place: the pages past the end go back */
        const size_t page = (size_t)sysconf(_SC_PAGESIZE);
        const size_t keep = r->n ? (r->n + page - 1) / page * page : page;
        if (keep < r->cap && mremap(r->p, r->cap, keep, 0) != MAP_FAILED)
            r->cap = keep;
        return 1;
    }
#endif
    p = PyMem_RawRealloc(r->p, r->n ? r->n : 1);
    if (p == NULL)
        return 0;
    r->p = p;
    r->cap = r->n;
    return 1;
}

/* r's bytes as a uint8 array that owns them (r is left empty) */
static PyObject *take_rows(rows *r)
{
    npy_intp dims[1];
    rows *owned = PyMem_RawMalloc(sizeof *owned);
    PyObject *a, *capsule;
    if (owned == NULL || !fit(r)) {
        PyMem_RawFree(owned);
        return PyErr_NoMemory();
    }
    *owned = *r;
    memset(r, 0, sizeof *r);
    capsule = PyCapsule_New(owned, NULL, free_capsule);
    if (capsule == NULL) {
        free_rows(owned);
        PyMem_RawFree(owned);
        return NULL;
    }
    dims[0] = (npy_intp)owned->n;
    a = PyArray_SimpleNewFromData(1, dims, NPY_UINT8, owned->p);
    if (a == NULL || PyArray_SetBaseObject((PyArrayObject *)a, capsule) < 0) {
        Py_XDECREF(a);
        Py_DECREF(capsule);
        return NULL;
    }
    return a;
}

/* Binary packets grouped by their header: one layout each, so every packet of
 * a layout holds the same fields at the same offsets, located once. A row:
 * each decodable field's values (integer fields as int64), offset, line. */
#define N_LAYOUTS 16
#define MAX_HEADER 16 /* sync, group byte and a field word for each of 7 groups */
#define MAX_FIELDS 32
typedef struct {
    unsigned char header[MAX_HEADER];
    size_t header_len;
    int fields[MAX_FIELDS], nfields; /* indices into the core's table of decodable fields */
    size_t at[MAX_FIELDS];           /* their offsets in the packet */
    rows rows;
} layout;

static int add_binary(layout *layouts, size_t *nlayouts, const qn_vn_event *ev)
{
    const qn_vn_field_info *fields;
    size_t nf, k, h = qn_vn_binary_header_length(ev->bytes), l, size;
    double v[9];
    int f;
    fields = qn_vn_binary_fields(&nf);
    for (l = 0; l < *nlayouts; l++)
        if (layouts[l].header_len == h && memcmp(layouts[l].header, ev->bytes, h) == 0)
            break;
    if (l == *nlayouts) {
        layout *L = &layouts[l];
        if (l == N_LAYOUTS)
            return 2; /* more layouts than kept: reported as unknown */
        memcpy(L->header, ev->bytes, h);
        L->header_len = h;
        for (k = 0; k < nf && L->nfields < MAX_FIELDS; k++) {
            const unsigned char *p =
                qn_vn_binary_field(ev->bytes, ev->length, fields[k].group, fields[k].bit, &size);
            if (p != NULL) {
                L->at[L->nfields] = (size_t)(p - ev->bytes);
                L->fields[L->nfields++] = (int)k;
            }
        }
        ++*nlayouts;
    }
    for (f = 0; f < layouts[l].nfields; f++) {
        k = (size_t)layouts[l].fields[f];
        const unsigned char *at = ev->bytes + layouts[l].at[f];
        unsigned long long u;
        if (qn_vn_binary_value_u64(k, at, &u)) { /* integers exactly, not through a double */
            if (!put_int(&layouts[l].rows, (long long)u))
                return 0;
        } else {
            qn_vn_binary_value(k, at, v);
            if (!put(&layouts[l].rows, v, (size_t)fields[k].count))
                return 0;
        }
    }
    return put_int(&layouts[l].rows, (long long)ev->offset) &&
           put_int(&layouts[l].rows, (long long)ev->line);
}

/* Pushes data[0..n) through the parser, and then the end of the stream if
 * finish, handing every event to fn (which returns 0 to stop, on an error);
 * returns 0 if fn stopped it. */
typedef int (*event_fn)(const qn_vn_event *ev, void *ctx);

static int run_stream(qn_vn_stream *st, const unsigned char *data, size_t n, int finish,
                      event_fn fn, void *ctx)
{
    size_t pos = 0;
    qn_vn_event ev;
    while (pos < n) {
        pos += qn_vn_push(st, data + pos, n - pos);
        while (qn_vn_next(st, &ev))
            if (!fn(&ev, ctx))
                return 0;
    }
    if (finish) {
        qn_vn_finish(st);
        while (qn_vn_next(st, &ev))
            if (!fn(&ev, ctx))
                return 0;
    }
    return 1;
}

/* one group of ASCII records: the async messages by type, register reads by
 * register; a row: the values, offset, line */
#define N_KINDS 16
typedef struct {
    qn_vn_ascii_type type;
    int reg;
    rows rows;
} group;

/* what a VnReader collects, event by event; rejected rows: offset, length, line, reason */
typedef struct {
    group groups[N_KINDS];
    size_t ngroups;
    layout layouts[N_LAYOUTS];
    size_t nlayouts;
    rows rejected;
} collected;

static int add_rejected(collected *c, const qn_vn_event *ev, int reason)
{
    long long r[4];
    r[0] = (long long)ev->offset;
    r[1] = (long long)ev->length;
    r[2] = (long long)ev->line;
    r[3] = reason;
    return put(&c->rejected, r, 4);
}

static int collect(const qn_vn_event *ev, void *ctx)
{
    collected *c = ctx;
    group *G;
    size_t g;
    int added;
    if (ev->kind == QN_VN_EVENT_REJECTED)
        return add_rejected(c, ev, ev->reason);
    if (ev->kind == QN_VN_EVENT_BINARY) {
        added = add_binary(c->layouts, &c->nlayouts, ev);
        return added == 2 ? add_rejected(c, ev, QN_VN_UNKNOWN) : added; /* a 17th layout */
    }
    for (g = 0; g < c->ngroups; g++)
        if (c->groups[g].type == ev->ascii.type && c->groups[g].reg == ev->ascii.reg)
            break;
    G = &c->groups[g];
    if (g == c->ngroups) { /* fewer kinds exist than N_KINDS */
        G->type = ev->ascii.type;
        G->reg = ev->ascii.reg;
        c->ngroups++;
    }
    return put_row(&G->rows, ev->ascii.v, (size_t)ev->ascii.n, ev);
}

static void free_collected(collected *c)
{
    size_t g;
    for (g = 0; g < N_KINDS; g++)
        free_rows(&c->groups[g].rows);
    for (g = 0; g < N_LAYOUTS; g++)
        free_rows(&c->layouts[g].rows);
    free_rows(&c->rejected);
    PyMem_RawFree(c);
}

/* {(header, register): rows, "binary": [(field indices, rows)] one per layout,
 * "rejected": rows}; the rows move into the arrays */
static PyObject *collected_dict(collected *c)
{
    PyObject *result = PyDict_New(), *bins = PyList_New(0), *rej;
    size_t g;
    for (g = 0; result != NULL && g < c->ngroups; g++) {
        PyObject *key = Py_BuildValue("(si)", qn_vn_ascii_header(c->groups[g].type), c->groups[g].reg);
        PyObject *a = take_rows(&c->groups[g].rows);
        if (key == NULL || a == NULL || PyDict_SetItem(result, key, a) < 0)
            Py_CLEAR(result);
        Py_XDECREF(key);
        Py_XDECREF(a);
    }
    for (g = 0; bins != NULL && g < c->nlayouts; g++) {
        layout *L = &c->layouts[g];
        PyObject *head = PyList_New(L->nfields), *a = take_rows(&L->rows), *item = NULL;
        int f;
        for (f = 0; head != NULL && f < L->nfields; f++)
            PyList_SET_ITEM(head, f, PyLong_FromLong(L->fields[f]));
        if (head != NULL && a != NULL)
            item = PyTuple_Pack(2, head, a);
        if (item == NULL || PyList_Append(bins, item) < 0)
            Py_CLEAR(bins);
        Py_XDECREF(head);
        Py_XDECREF(a);
        Py_XDECREF(item);
    }
    rej = take_rows(&c->rejected);
    if (result == NULL || bins == NULL || rej == NULL ||
        PyDict_SetItemString(result, "binary", bins) < 0 ||
        PyDict_SetItemString(result, "rejected", rej) < 0)
        Py_CLEAR(result);
    Py_XDECREF(bins);
    Py_XDECREF(rej);
    return result;
}

/* ---- a large chunk parsed by several threads ------------------------------
 *
 * The events from a byte on depend only on the bytes from there (the stream
 * parser's events do not depend on how the bytes arrive), so a chunk is cut
 * into pieces at bytes where a fresh parser accepts a record. The calling
 * thread parses pieces from the front, in order, straight into the result;
 * the other threads take pieces from the back, each parsed by a fresh parser
 * into rows of its own, until the two ends meet: so the work divides itself
 * whatever each thread's speed (the caller's is lower: its rows are fresh
 * pages), and a thread held up by other work on the machine just takes fewer.
 * Then the pieces from the back are stitched in order: the parser of all
 * before a piece goes on into it until one of its events ends exactly where
 * the piece begins. Then the piece's events are the ones a single parser gives
 * (their lines shifted by the lines before it) and its parser takes over; if
 * instead an event spans the cut (a record the cut fell into), the rest of the
 * piece is parsed again, in order. Either way the result is one thread's,
 * exactly. */

#define MAX_THREADS 64
#define PIECE (1u << 19) /* bytes: small enough to share out evenly, large to stitch rarely */
#define MAX_PIECES 64
#define CUT_SEARCH 65536 /* bytes searched for a cut */

typedef struct {
    const unsigned char *data;
    size_t n;
    qn_vn_stream st;
    collected *c;
    int ok;
} piece;

/* the pieces of a chunk not taken yet, [front, back) */
typedef struct {
    piece *pieces;
    collected **spare; /* the pieces' rows, allocated on first use and kept (warm pages) */
    int front, back;
    pthread_mutex_t lock;
} queue;

/* the next piece from the back or the front (-1 when none is left) */
static int take(queue *q, int from_back)
{
    int k;
    pthread_mutex_lock(&q->lock);
    k = q->front == q->back ? -1 : from_back ? --q->back : q->front++;
    pthread_mutex_unlock(&q->lock);
    return k;
}

static void *parse_from_back(void *arg)
{
    queue *q = arg;
    int k;
    while ((k = take(q, 1)) >= 0) {
        piece *p = &q->pieces[k];
        if (q->spare[k] == NULL)
            q->spare[k] = PyMem_RawCalloc(1, sizeof *q->spare[k]);
        p->c = q->spare[k];
        p->ok = p->c != NULL && run_stream(&p->st, p->data, p->n, 0, collect, p->c);
    }
    return NULL;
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

/* from's rows of k cells appended to into's, cell `line` of each shifted by delta */
static int append_rows(rows *into, const rows *from, size_t k, size_t line, long long delta)
{
    const size_t first = into->n / 8, nrows = from->n / (8 * k);
    size_t r;
    if (!put(into, from->p, from->n / 8))
        return 0;
    for (r = 0; r < nrows; r++) {
        unsigned char *cell = into->p + 8 * (first + r * k + line);
        long long v;
        memcpy(&v, cell, 8);
        v += delta;
        memcpy(cell, &v, 8);
    }
    return 1;
}

/* cells of a layout's row: a field's values (one for an integer field), offset, line */
static size_t layout_cells(const layout *L)
{
    size_t nf, cells = 2;
    const qn_vn_field_info *fields = qn_vn_binary_fields(&nf);
    int f;
    for (f = 0; f < L->nfields; f++) {
        const qn_vn_field_info *fi = &fields[L->fields[f]];
        cells += fi->type == QN_VN_F32 || fi->type == QN_VN_F64 ? (size_t)fi->count : 1;
    }
    return cells;
}

static layout *find_layout(collected *c, const layout *like)
{
    size_t l;
    for (l = 0; l < c->nlayouts; l++)
        if (c->layouts[l].header_len == like->header_len &&
            memcmp(c->layouts[l].header, like->header, like->header_len) == 0)
            return &c->layouts[l];
    return NULL;
}

/* Whether from can be appended to into as one parser would have collected
 * both: a single parser keeps the first N_LAYOUTS binary layouts and reports
 * packets of any other as unknown, so from must not have run out of layouts
 * itself, and its new ones must fit. */
static int mergeable(collected *into, collected *from)
{
    size_t l, fresh = 0;
    for (l = 0; l < from->nlayouts; l++)
        fresh += find_layout(into, &from->layouts[l]) == NULL;
    return from->nlayouts < N_LAYOUTS && into->nlayouts + fresh <= N_LAYOUTS;
}

/* from's rows appended to into's (see mergeable), their lines shifted by delta */
static int merge(collected *into, collected *from, long long delta)
{
    size_t g, h, l;
    for (g = 0; g < from->ngroups; g++) {
        group *G = &from->groups[g], *H;
        const size_t cells = (size_t)qn_vn_ascii_fields(G->type) + 2;
        for (h = 0; h < into->ngroups; h++)
            if (into->groups[h].type == G->type && into->groups[h].reg == G->reg)
                break;
        H = &into->groups[h];
        if (h == into->ngroups) { /* fewer kinds of ASCII record exist than N_KINDS */
            H->type = G->type;
            H->reg = G->reg;
            into->ngroups++;
        }
        if (!append_rows(&H->rows, &G->rows, cells, cells - 1, delta))
            return 0;
    }
    for (l = 0; l < from->nlayouts; l++) {
        layout *L = &from->layouts[l], *M = find_layout(into, L);
        const size_t cells = layout_cells(L);
        if (M == NULL) {
            M = &into->layouts[into->nlayouts++];
            memcpy(M, L, sizeof *M);
            memset(&M->rows, 0, sizeof M->rows);
        }
        if (!append_rows(&M->rows, &L->rows, cells, cells - 1, delta))
            return 0;
    }
    return append_rows(&into->rejected, &from->rejected, 4, 2, delta);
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

/* c emptied for reuse, its row buffers kept (no new pages to fault in) */
static void empty_collected(collected *c)
{
    size_t g;
    for (g = 0; g < N_KINDS; g++)
        c->groups[g].rows.n = 0;
    for (g = 0; g < N_LAYOUTS; g++) {
        c->layouts[g].rows.n = 0;
        c->layouts[g].header_len = 0;
        c->layouts[g].nfields = 0;
    }
    c->rejected.n = 0;
    c->ngroups = c->nlayouts = 0;
}

/* run_stream(st, data, n, 0, collect, c) on up to `threads` threads; the
 * pieces from the back collect into spare[k] */
static int run_parallel(qn_vn_stream *st, collected *c, collected **spare, const unsigned char *data,
                        size_t n, int threads)
{
    piece *pieces;
    pthread_t workers[MAX_THREADS];
    queue q;
    size_t starts[MAX_PIECES + 1], pos, want = n / PIECE;
    const unsigned long long base = st->offset + (st->end - st->start); /* of data[0] */
    int np = 1, k, ok = 1, started = 0;
    if (threads > MAX_THREADS)
        threads = MAX_THREADS;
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
    q.pieces = pieces;
    q.spare = spare;
    q.front = 0;
    q.back = np;
    if (pthread_mutex_init(&q.lock, NULL) != 0) {
        PyMem_RawFree(pieces);
        return run_stream(st, data, n, 0, collect, c);
    }
    for (; started < threads - 1; started++)
        if (pthread_create(&workers[started], NULL, parse_from_back, &q) != 0)
            break; /* fewer threads: the others take more pieces */
    while (ok && (k = take(&q, 0)) >= 0)
        ok = run_stream(st, pieces[k].data, pieces[k].n, 0, collect, c);
    for (k = 0; k < started; k++)
        pthread_join(workers[k], NULL);
    pthread_mutex_destroy(&q.lock);
    for (k = q.front; k < np && ok; k++) { /* the pieces from the back, stitched in order */
        piece *p = &pieces[k];
        int r = 0;
        pos = starts[k];
        if (p->ok && mergeable(c, p->c))
            r = reach(st, c, data, &pos, starts[k + 1], base + starts[k]);
        if (r == 1) {
            const unsigned long lines = st->line - 1; /* before the piece */
            ok = merge(c, p->c, (long long)lines);
            p->st.line += lines;
            *st = p->st;
        } else {
            ok = r == 0 && run_stream(st, data + pos, starts[k + 1] - pos, 0, collect, c);
        }
    }
    for (k = 0; k < np; k++)
        if (pieces[k].c != NULL)
            empty_collected(pieces[k].c);
    PyMem_RawFree(pieces);
    return ok;
}

/* VnReader(allow_no_checksum=False, threads=1): a log read in chunks into
 * arrays (quatnav.vn.read). feed(data) parses a chunk without the GIL (large
 * chunks on up to `threads` threads); finish() returns collected_dict. */
typedef struct {
    PyObject_HEAD
    qn_vn_stream *st;
    collected *c;
    collected *spare[MAX_PIECES]; /* the pieces' own rows, reused chunk after chunk */
    int threads;
    int busy; /* feed() runs without the GIL: a second thread must not enter */
} VnReader;

static int VnReader_init(VnReader *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"allow_no_checksum", "threads", NULL};
    int allow = 0, threads = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|pi", names, &allow, &threads))
        return -1;
    if (threads < 1) {
        PyErr_SetString(PyExc_ValueError, "threads must be at least 1");
        return -1;
    }
    if (self->busy) {
        PyErr_SetString(PyExc_RuntimeError, "VnReader is in use");
        return -1;
    }
    self->threads = threads;
    if (self->c != NULL)
        free_collected(self->c);
    if (self->st == NULL)
        self->st = PyMem_RawMalloc(sizeof *self->st);
    self->c = PyMem_RawCalloc(1, sizeof *self->c);
    if (self->st == NULL || self->c == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    qn_vn_stream_init(self->st, allow ? QN_VN_ALLOW_NO_CHECKSUM : 0);
    return 0;
}

static void VnReader_dealloc(VnReader *self)
{
    PyTypeObject *type = Py_TYPE(self);
    freefunc tp_free = (freefunc)PyType_GetSlot(type, Py_tp_free);
    int k;
    PyMem_RawFree(self->st);
    if (self->c != NULL)
        free_collected(self->c);
    for (k = 0; k < MAX_PIECES; k++)
        if (self->spare[k] != NULL)
            free_collected(self->spare[k]);
    tp_free(self);
    Py_DECREF(type); /* heap types own a reference per instance */
}

static PyObject *reader_run(VnReader *self, const unsigned char *data, size_t n, int finish)
{
    int ok;
    if (self->c == NULL || self->busy) {
        PyErr_SetString(PyExc_RuntimeError,
                        self->busy ? "VnReader is in use" : "VnReader not initialized or finished");
        return NULL;
    }
    self->busy = 1;
    Py_BEGIN_ALLOW_THREADS;
    ok = finish ? run_stream(self->st, data, n, 1, collect, self->c)
                : run_parallel(self->st, self->c, self->spare, data, n, self->threads);
    Py_END_ALLOW_THREADS;
    self->busy = 0;
    if (!ok)
        return PyErr_NoMemory();
    Py_RETURN_NONE;
}

static PyObject *VnReader_feed(VnReader *self, PyObject *args)
{
    Py_buffer buf;
    PyObject *r;
    if (!PyArg_ParseTuple(args, "y*", &buf))
        return NULL;
    r = reader_run(self, buf.buf, (size_t)buf.len, 0);
    PyBuffer_Release(&buf);
    return r;
}

static PyObject *VnReader_finish(VnReader *self, PyObject *noargs)
{
    PyObject *r = reader_run(self, NULL, 0, 1), *d;
    (void)noargs;
    if (r == NULL)
        return NULL;
    Py_DECREF(r);
    d = collected_dict(self->c);
    free_collected(self->c);
    self->c = NULL;
    return d;
}

static PyMethodDef VnReader_methods[] = {
    {"feed", (PyCFunction)VnReader_feed, METH_VARARGS, "feed(data): parse a chunk"},
    {"finish", (PyCFunction)VnReader_finish, METH_NOARGS,
     "the end of the input: {(header, register): rows, 'binary': [(fields, rows)], "
     "'rejected': rows}"},
    {NULL, NULL, 0, NULL},
};

static PyType_Slot VnReader_slots[] = {
    {Py_tp_doc, (void *)"A VectorNav log parsed in chunks into rows (see quatnav.vn.read)."},
    {Py_tp_new, (void *)PyType_GenericNew},
    {Py_tp_init, (void *)VnReader_init},
    {Py_tp_dealloc, (void *)VnReader_dealloc},
    {Py_tp_methods, (void *)VnReader_methods},
    {0, NULL},
};

static PyType_Spec VnReader_spec = {"quatnav._ext.VnReader", sizeof(VnReader), 0, Py_TPFLAGS_DEFAULT,
                                    VnReader_slots};

PyObject *qn_py_vnreader_type(void)
{
    return PyType_FromSpec(&VnReader_spec);
}

/* checksum8(data) and crc16(data) of the core, for writers of VectorNav messages */
static PyObject *checksum_of(PyObject *args, unsigned (*fn)(const unsigned char *, size_t))
{
    Py_buffer buf;
    unsigned v;
    if (!PyArg_ParseTuple(args, "y*", &buf))
        return NULL;
    v = fn(buf.buf, (size_t)buf.len);
    PyBuffer_Release(&buf);
    return PyLong_FromUnsignedLong(v);
}

PyObject *qn_py_checksum8(PyObject *self, PyObject *args)
{
    (void)self;
    return checksum_of(args, qn_vn_checksum8);
}

PyObject *qn_py_crc16(PyObject *self, PyObject *args)
{
    (void)self;
    return checksum_of(args, qn_vn_crc16);
}

/* binary_packet(fields, floats, integers): the packet of the table's fields
 * (indices) with their values (float64 and uint64 buffers, field after field),
 * as qn_vn_binary_write */
PyObject *qn_py_binary_packet(PyObject *self, PyObject *args)
{
    PyObject *seq, *fast = NULL, *r = NULL;
    Py_buffer floats, ints;
    size_t ks[64], m, j, len = 0, nf, nfloat = 0, nint = 0;
    const qn_vn_field_info *table = qn_vn_binary_fields(&nf);
    unsigned char out[1024];
    (void)self;
    if (!PyArg_ParseTuple(args, "Oy*y*", &seq, &floats, &ints))
        return NULL;
    fast = PySequence_Fast(seq, "fields must be a sequence of indices");
    if (fast == NULL)
        goto done;
    m = (size_t)PySequence_Fast_GET_SIZE(fast);
    if (m > sizeof ks / sizeof ks[0]) {
        PyErr_SetString(PyExc_ValueError, "too many fields");
        goto done;
    }
    for (j = 0; j < m; j++) {
        Py_ssize_t k = PyNumber_AsSsize_t(PySequence_Fast_GET_ITEM(fast, (Py_ssize_t)j), NULL);
        if (k < 0 || (size_t)k >= nf) {
            if (!PyErr_Occurred())
                PyErr_SetString(PyExc_ValueError, "no such field index");
            goto done;
        }
        ks[j] = (size_t)k;
        if (table[k].type == QN_VN_F32 || table[k].type == QN_VN_F64)
            nfloat += (size_t)table[k].count;
        else
            nint++;
    }
    /* the core reads that many values of each: exactly what was given */
    if ((size_t)floats.len == nfloat * sizeof(double) &&
        (size_t)ints.len == nint * sizeof(unsigned long long))
        len = qn_vn_binary_write(ks, m, floats.buf, ints.buf, out, sizeof out);
    if (len == 0)
        PyErr_SetString(PyExc_ValueError, "no such packet: a field repeated, the wrong number "
                                          "of values, or an integer too large for its field");
    else
        r = PyBytes_FromStringAndSize((const char *)out, (Py_ssize_t)len);
done:
    Py_XDECREF(fast);
    PyBuffer_Release(&floats);
    PyBuffer_Release(&ints);
    return r;
}

/* binary_fields(): the core's decodable fields as (group, bit, count, name,
 * is_integer) */
PyObject *qn_py_binary_fields(PyObject *self, PyObject *args)
{
    size_t n, k;
    const qn_vn_field_info *f = qn_vn_binary_fields(&n);
    PyObject *list = PyList_New((Py_ssize_t)n);
    (void)self;
    (void)args;
    for (k = 0; list != NULL && k < n; k++) {
        PyObject *item = Py_BuildValue("(iiisi)", f[k].group, f[k].bit, f[k].count, f[k].name,
                                       f[k].type != QN_VN_F32 && f[k].type != QN_VN_F64);
        if (item == NULL)
            Py_CLEAR(list);
        else
            PyList_SET_ITEM(list, (Py_ssize_t)k, item);
    }
    return list;
}

/* VnStream: the core's stream parser as a Python object, for live input.
 * feed(data) -> list of events, finish() -> the events of what was held:
 *   ("ascii", header, register, (values...), offset, line)
 *   ("binary", packet bytes, offset, line)
 *   ("rejected", reason code, offset, length, line) */
typedef struct {
    PyObject_HEAD
    qn_vn_stream *st;
} VnStream;

static int VnStream_init(VnStream *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"allow_no_checksum", NULL};
    int allow = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|p", names, &allow))
        return -1;
    if (self->st == NULL)
        self->st = PyMem_RawMalloc(sizeof *self->st);
    if (self->st == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    qn_vn_stream_init(self->st, allow ? QN_VN_ALLOW_NO_CHECKSUM : 0);
    return 0;
}

static void VnStream_dealloc(VnStream *self)
{
    PyTypeObject *type = Py_TYPE(self);
    freefunc tp_free = (freefunc)PyType_GetSlot(type, Py_tp_free);
    PyMem_RawFree(self->st);
    tp_free(self);
    Py_DECREF(type); /* heap types own a reference per instance */
}

static PyObject *event_tuple(const qn_vn_event *ev)
{
    if (ev->kind == QN_VN_EVENT_ASCII) {
        PyObject *vals = PyTuple_New(ev->ascii.n), *t;
        int i;
        for (i = 0; vals != NULL && i < ev->ascii.n; i++)
            PyTuple_SET_ITEM(vals, i, PyFloat_FromDouble(ev->ascii.v[i]));
        if (vals == NULL)
            return NULL;
        t = Py_BuildValue("(ssiOKk)", "ascii", qn_vn_ascii_header(ev->ascii.type), ev->ascii.reg,
                          vals, ev->offset, ev->line);
        Py_DECREF(vals);
        return t;
    }
    if (ev->kind == QN_VN_EVENT_BINARY)
        return Py_BuildValue("(sy#Kk)", "binary", (const char *)ev->bytes, (Py_ssize_t)ev->length,
                             ev->offset, ev->line);
    return Py_BuildValue("(siKnk)", "rejected", ev->reason, ev->offset, (Py_ssize_t)ev->length,
                         ev->line);
}

static int append_event(const qn_vn_event *ev, void *list)
{
    PyObject *t = event_tuple(ev);
    int ok = t != NULL && PyList_Append(list, t) == 0;
    Py_XDECREF(t);
    return ok;
}

/* the events available now, after pushing data (and the end, if finish) */
static PyObject *drain(VnStream *self, const unsigned char *data, size_t n, int finish)
{
    PyObject *list;
    if (self->st == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "VnStream not initialized");
        return NULL;
    }
    list = PyList_New(0);
    if (list != NULL && !run_stream(self->st, data, n, finish, append_event, list))
        Py_CLEAR(list);
    return list;
}

static PyObject *VnStream_feed(VnStream *self, PyObject *args)
{
    Py_buffer buf;
    PyObject *r;
    if (!PyArg_ParseTuple(args, "y*", &buf))
        return NULL;
    r = drain(self, buf.buf, (size_t)buf.len, 0);
    PyBuffer_Release(&buf);
    return r;
}

static PyObject *VnStream_finish(VnStream *self, PyObject *noargs)
{
    (void)noargs;
    return drain(self, NULL, 0, 1);
}

static PyMethodDef VnStream_methods[] = {
    {"feed", (PyCFunction)VnStream_feed, METH_VARARGS, "feed(data) -> list of events"},
    {"finish", (PyCFunction)VnStream_finish, METH_NOARGS, "the end of the input: the rest"},
    {NULL, NULL, 0, NULL},
};

static PyType_Slot VnStream_slots[] = {
    {Py_tp_doc, (void *)"The VectorNav stream parser of the C core (see quatnav.vn.iter_messages)."},
    {Py_tp_new, (void *)PyType_GenericNew},
    {Py_tp_init, (void *)VnStream_init},
    {Py_tp_dealloc, (void *)VnStream_dealloc},
    {Py_tp_methods, (void *)VnStream_methods},
    {0, NULL},
};

static PyType_Spec VnStream_spec = {"quatnav._ext.VnStream", sizeof(VnStream), 0, Py_TPFLAGS_DEFAULT,
                                    VnStream_slots};

PyObject *qn_py_vnstream_type(void)
{
    return PyType_FromSpec(&VnStream_spec);
}
