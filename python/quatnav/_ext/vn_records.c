/*
 * vn_records.c — the records of a parse collected into rows by kind, merged
 * from the pieces of a parallel parse, and handed to Python (vn_records.h).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_22_API_VERSION
#define NO_IMPORT_ARRAY
#define PY_ARRAY_UNIQUE_SYMBOL quatnav_ARRAY_API
#include <numpy/arrayobject.h>

#include <math.h>
#include <string.h>

#include "vn_records.h"

const char *const qn_vn_tail_cells[TAIL_CELLS] = {[TAIL_OFFSET] = "offset", [TAIL_LINE] = "line"};
const char *const qn_vn_trailer_cells[ASCII_TRAILER_CELLS] = {"serial_status", "serial_count"};
const char *const qn_vn_rejected_cells[REJECTED_CELLS] = {
    [REJECTED_OFFSET] = "offset",
    [REJECTED_LENGTH] = "length",
    [REJECTED_LINE] = "line",
    [REJECTED_REASON] = "reason",
};

/* the tail of a record's row */
static int put_tail(rows *r, const qn_vn_event *ev)
{
    long long cells[TAIL_CELLS];
    cells[TAIL_OFFSET] = (long long)ev->offset;
    cells[TAIL_LINE] = (long long)ev->line;
    return rows_put(r, cells, TAIL_CELLS);
}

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
            if (!rows_put_int(&layouts[l].rows, (long long)u))
                return 0;
        } else {
            qn_vn_binary_value(k, at, v);
            if (!rows_put(&layouts[l].rows, v, (size_t)fields[k].count))
                return 0;
        }
    }
    return put_tail(&layouts[l].rows, ev);
}

int open_stream(qn_vn_stream **st, int allow_no_checksum)
{
    if (*st == NULL)
        *st = PyMem_RawMalloc(sizeof **st);
    if (*st == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    qn_vn_stream_init(*st, allow_no_checksum ? QN_VN_ALLOW_NO_CHECKSUM : 0);
    return 0;
}

int run_stream(qn_vn_stream *st, const unsigned char *data, size_t n, int finish, event_fn fn,
               void *ctx)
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


static int add_rejected(collected *c, const qn_vn_event *ev, int reason)
{
    long long r[REJECTED_CELLS];
    r[REJECTED_OFFSET] = (long long)ev->offset;
    r[REJECTED_LENGTH] = (long long)ev->length;
    r[REJECTED_LINE] = (long long)ev->line;
    r[REJECTED_REASON] = reason;
    return rows_put(&c->rejected, r, REJECTED_CELLS);
}

/* the group of ASCII records of a type and register, added if new (fewer
 * kinds exist than N_KINDS) */
static group *group_of(collected *c, qn_vn_ascii_type type, int reg)
{
    size_t g;
    for (g = 0; g < c->ngroups; g++)
        if (c->groups[g].type == type && c->groups[g].reg == reg)
            return &c->groups[g];
    c->groups[g].type = type;
    c->groups[g].reg = reg;
    c->ngroups++;
    return &c->groups[g];
}

int collect(const qn_vn_event *ev, void *ctx)
{
    collected *c = ctx;
    group *G;
    int added;
    if (ev->kind == QN_VN_EVENT_REJECTED)
        return add_rejected(c, ev, ev->reason);
    if (ev->kind == QN_VN_EVENT_BINARY) {
        added = add_binary(c->layouts, &c->nlayouts, ev);
        return added == 2 ? add_rejected(c, ev, QN_VN_UNKNOWN) : added; /* a 17th layout */
    }
    G = group_of(c, ev->ascii.type, ev->ascii.reg);
    if (ev->ascii.type == QN_VN_RRG || ev->ascii.type == QN_VN_WRG) {
        double v[1 + QN_VN_MAX_FIELDS];
        int k;
        v[0] = ev->ascii.n;
        for (k = 0; k < QN_VN_MAX_FIELDS; k++)
            v[1 + k] = k < ev->ascii.n ? ev->ascii.v[k] : NAN;
        return rows_put(&G->rows, v, 1 + QN_VN_MAX_FIELDS) && put_tail(&G->rows, ev);
    }
    if (ev->ascii.trailers != 0) {
        double t[1 + ASCII_TRAILER_CELLS];
        t[0] = (double)(G->rows.n / (8 * ((size_t)ev->ascii.n + TAIL_CELLS)));
        t[1] = ev->ascii.trailers & QN_VN_TRAILER_STATUS ? (double)ev->ascii.status : NAN;
        t[2] = ev->ascii.trailers & QN_VN_TRAILER_COUNT ? ev->ascii.count : NAN;
        if (!rows_put(&G->trailers, t, 1 + ASCII_TRAILER_CELLS))
            return 0;
    }
    return rows_put(&G->rows, ev->ascii.v, (size_t)ev->ascii.n) && put_tail(&G->rows, ev);
}

size_t group_values(qn_vn_ascii_type type)
{
    return type == QN_VN_RRG || type == QN_VN_WRG ? 1 + QN_VN_MAX_FIELDS
                                                  : (size_t)qn_vn_ascii_fields(type);
}

void free_collected(collected *c)
{
    size_t g;
    for (g = 0; g < N_KINDS; g++) {
        rows_free(&c->groups[g].rows);
        rows_free(&c->groups[g].trailers);
    }
    for (g = 0; g < N_LAYOUTS; g++)
        rows_free(&c->layouts[g].rows);
    rows_free(&c->rejected);
    PyMem_RawFree(c);
}

PyObject *collected_dict(collected *c)
{
    PyObject *result = PyDict_New(), *bins = PyList_New(0), *trailers = PyDict_New(), *rej;
    size_t g;
    for (g = 0; result != NULL && trailers != NULL && g < c->ngroups; g++) {
        PyObject *key = Py_BuildValue("(si)", qn_vn_ascii_header(c->groups[g].type), c->groups[g].reg);
        PyObject *a = rows_take(&c->groups[g].rows), *t = NULL;
        if (key == NULL || a == NULL || PyDict_SetItem(result, key, a) < 0)
            Py_CLEAR(result);
        else if (c->groups[g].trailers.n != 0 &&
                 ((t = rows_take(&c->groups[g].trailers)) == NULL ||
                  PyDict_SetItem(trailers, key, t) < 0))
            Py_CLEAR(result);
        Py_XDECREF(key);
        Py_XDECREF(a);
        Py_XDECREF(t);
    }
    for (g = 0; bins != NULL && g < c->nlayouts; g++) {
        layout *L = &c->layouts[g];
        PyObject *head = PyList_New(L->nfields), *a = rows_take(&L->rows), *item = NULL;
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
    rej = rows_take(&c->rejected);
    if (result == NULL || bins == NULL || trailers == NULL || rej == NULL ||
        PyDict_SetItemString(result, "binary", bins) < 0 ||
        PyDict_SetItemString(result, "trailers", trailers) < 0 ||
        PyDict_SetItemString(result, "rejected", rej) < 0)
        Py_CLEAR(result);
    Py_XDECREF(bins);
    Py_XDECREF(trailers);
    Py_XDECREF(rej);
    return result;
}

/* from's rows of k cells appended to into's, cell `line` of each shifted by delta */
static int append_rows(rows *into, const rows *from, size_t k, size_t line, long long delta)
{
    const size_t first = into->n / 8, nrows = from->n / (8 * k);
    size_t r;
    if (!rows_put(into, from->p, from->n / 8))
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

/* from's side rows of trailers appended to into's, their row indices shifted
 * by the rows into held before */
static int append_trailers(rows *into, const rows *from, double before)
{
    const size_t first = into->n, k = 8 * (1 + ASCII_TRAILER_CELLS);
    size_t at;
    if (!rows_put(into, from->p, from->n / 8))
        return 0;
    for (at = first; at < into->n; at += k) {
        double row;
        memcpy(&row, into->p + at, 8);
        row += before;
        memcpy(into->p + at, &row, 8);
    }
    return 1;
}

/* cells of a layout's row: each field's values (one for an integer field), the tail */
static size_t layout_cells(const layout *L)
{
    size_t nf, cells = TAIL_CELLS;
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

/* A single parser keeps the first N_LAYOUTS binary layouts and reports
 * packets of any other as unknown, so from must not have run out of layouts
 * itself, and its new ones must fit. */
int mergeable(collected *into, collected *from)
{
    size_t l, fresh = 0;
    for (l = 0; l < from->nlayouts; l++)
        fresh += find_layout(into, &from->layouts[l]) == NULL;
    return from->nlayouts < N_LAYOUTS && into->nlayouts + fresh <= N_LAYOUTS;
}

int merge(collected *into, collected *from, long long delta)
{
    size_t g, l;
    for (g = 0; g < from->ngroups; g++) {
        group *G = &from->groups[g], *H = group_of(into, G->type, G->reg);
        const size_t values = group_values(G->type);
        const size_t before = H->rows.n / (8 * (values + TAIL_CELLS));
        if (!append_rows(&H->rows, &G->rows, values + TAIL_CELLS, values + TAIL_LINE, delta) ||
            !append_trailers(&H->trailers, &G->trailers, (double)before))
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
        if (!append_rows(&M->rows, &L->rows, cells, cells - TAIL_CELLS + TAIL_LINE, delta))
            return 0;
    }
    return append_rows(&into->rejected, &from->rejected, REJECTED_CELLS, REJECTED_LINE, delta);
}

void empty_collected(collected *c)
{
    size_t g;
    for (g = 0; g < N_KINDS; g++)
        c->groups[g].rows.n = c->groups[g].trailers.n = 0;
    for (g = 0; g < N_LAYOUTS; g++) {
        c->layouts[g].rows.n = 0;
        c->layouts[g].header_len = 0;
        c->layouts[g].nfields = 0;
    }
    c->rejected.n = 0;
    c->ngroups = c->nlayouts = 0;
}
