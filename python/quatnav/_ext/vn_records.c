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

/* L planned from the first packet of its layout: where each value of each
 * decodable field is (the fields of known size but unnamed content are
 * located, not decoded) */
static void plan_layout(layout *L, const qn_vn_event *ev, size_t h)
{
    size_t nf;
    const qn_vn_field_info *fields = qn_vn_binary_fields(&nf);
    qn_vn_located at[QN_VN_MAX_LOCATED];
    const size_t n = qn_vn_binary_locate(ev->bytes, ev->length, at, QN_VN_MAX_LOCATED);
    size_t j;
    memcpy(L->header, ev->bytes, h);
    L->header_len = h;
    L->nfields = L->variable = L->nvariable = 0;
    L->nruns = L->ncells = 0;
    for (j = 0; j < n; j++) {
        const long k = qn_vn_binary_index(at[j].group, at[j].bit);
        qn_vn_slot slots[16];
        int c, m;
        L->base[j] = at[j].at;
        if (k < 0)
            continue;
        L->fields[L->nfields++] = (int)k;
        m = qn_vn_binary_plan((size_t)k, slots);
        for (c = 0; c < m; c++, L->ncells++) {
            cell_run *R = L->nruns ? &L->plan[L->nruns - 1] : NULL;
            if (R != NULL && R->field == j && R->type == QN_VN_F32 &&
                slots[c].type == QN_VN_F32 && slots[c].at == R->at + 4u * R->count) {
                R->count++;
                continue;
            }
            R = &L->plan[L->nruns++];
            R->field = (unsigned short)j;
            R->at = (unsigned short)slots[c].at;
            R->count = 1;
            R->type = slots[c].type;
        }
        if (fields[k].entries != NULL) {
            L->variable = 1;
            L->entries_of[L->nvariable] = (int)j;
            L->entry_field[L->nvariable++] = (int)k;
        }
    }
}

/* the cells of a row of entries of the table's field k: its values, the tail */
static size_t entry_cells(int k)
{
    qn_vn_slot slots[16];
    return (size_t)qn_vn_binary_entry_plan((size_t)k, slots) + TAIL_CELLS;
}

/* the entries of L's variable-length field e of the packet p (fields at base) */
static int add_entries(layout *L, int e, const unsigned char *p, const size_t *base,
                       const qn_vn_event *ev)
{
    const size_t k = (size_t)L->entry_field[e];
    const unsigned char *field = p + base[L->entries_of[e]];
    const size_t count = qn_vn_binary_entries(k, field);
    qn_vn_slot slots[16];
    qn_vn_value v[16];
    const int m = qn_vn_binary_entry_plan(k, slots);
    size_t i;
    int c;
    for (i = 0; i < count; i++) {
        const unsigned char *entry = qn_vn_binary_entry_at(k, field, i);
        for (c = 0; c < m; c++)
            v[c] = qn_vn_wire_value(slots[c].type, entry + slots[c].at);
        if (!rows_put(&L->entries[e], v, (size_t)m) || !put_tail(&L->entries[e], ev))
            return 0;
    }
    return 1;
}

static int add_binary(layout *layouts, size_t *nlayouts, const qn_vn_event *ev)
{
    const unsigned char *p = ev->bytes;
    size_t l, r, c, walked[QN_VN_MAX_LOCATED];
    const size_t *base;
    unsigned char *row;
    layout *L;
    int e;
    /* a header says where it ends, so a packet that starts with a known header has it */
    for (l = 0; l < *nlayouts; l++)
        if (layouts[l].header_len <= ev->length &&
            memcmp(layouts[l].header, p, layouts[l].header_len) == 0)
            break;
    if (l == *nlayouts) {
        if (l == N_LAYOUTS)
            return 2; /* more layouts than kept: reported as unknown */
        plan_layout(&layouts[l], ev, qn_vn_binary_header_length(p));
        ++*nlayouts;
    }
    L = &layouts[l];
    base = L->base;
    if (L->variable) { /* the fields after a variable-length one move from packet to packet */
        qn_vn_located at[QN_VN_MAX_LOCATED];
        const size_t n = qn_vn_binary_locate(p, ev->length, at, QN_VN_MAX_LOCATED);
        size_t j;
        for (j = 0; j < n; j++)
            walked[j] = at[j].at;
        base = walked;
    }
    if (!rows_room(&L->rows, 8 * L->ncells))
        return 0;
    row = L->rows.p + L->rows.n;
    for (r = 0; r < L->nruns; r++) {
        const cell_run *R = &L->plan[r];
        const unsigned char *at = p + base[R->field] + R->at;
        if (R->type == QN_VN_F32) {
            for (c = 0; c < R->count; c++, row += 8) {
                const qn_vn_value v = qn_vn_wire_value(QN_VN_F32, at + 4 * c);
                memcpy(row, &v, 8);
            }
        } else {
            const qn_vn_value v = qn_vn_wire_value(R->type, at);
            memcpy(row, &v, 8);
            row += 8;
        }
    }
    L->rows.n += 8 * L->ncells;
    for (e = 0; e < L->nvariable; e++)
        if (!add_entries(L, e, p, base, ev))
            return 0;
    return put_tail(&L->rows, ev);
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
    for (g = 0; g < N_LAYOUTS; g++) {
        int e;
        rows_free(&c->layouts[g].rows);
        for (e = 0; e < MAX_VARIABLE; e++)
            rows_free(&c->layouts[g].entries[e]);
    }
    rows_free(&c->rejected);
    PyMem_RawFree(c);
}

/* the bytes a numpy array was handed, freed with it */
static void free_capsule(PyObject *capsule)
{
    rows *r = PyCapsule_GetPointer(capsule, NULL);
    rows_free(r);
    PyMem_RawFree(r);
}

/* r's bytes as a uint8 array that owns them (r is left empty); NULL with an
 * exception set on failure */
static PyObject *rows_take(rows *r)
{
    npy_intp dims[1];
    rows *owned = PyMem_RawMalloc(sizeof *owned);
    PyObject *a, *capsule;
    if (owned == NULL || !rows_fit(r)) {
        PyMem_RawFree(owned);
        return PyErr_NoMemory();
    }
    *owned = *r;
    memset(r, 0, sizeof *r);
    capsule = PyCapsule_New(owned, NULL, free_capsule);
    if (capsule == NULL) {
        rows_free(owned);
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
        char kind[128];
        PyObject *head = PyList_New(L->nfields), *a = rows_take(&L->rows);
        PyObject *entries = PyList_New(L->nvariable), *item = NULL;
        int f;
        qn_vn_binary_kind(L->header, L->header_len, kind, sizeof kind);
        for (f = 0; head != NULL && f < L->nfields; f++)
            PyList_SET_ITEM(head, f, PyLong_FromLong(L->fields[f]));
        for (f = 0; entries != NULL && f < L->nvariable; f++) {
            PyObject *e = rows_take(&L->entries[f]);
            PyObject *pair = e == NULL ? NULL : Py_BuildValue("(iN)", L->entry_field[f], e);
            if (pair == NULL)
                Py_CLEAR(entries);
            else
                PyList_SET_ITEM(entries, f, pair);
        }
        if (head != NULL && a != NULL && entries != NULL)
            item = Py_BuildValue("(sOOO)", kind, head, a, entries);
        if (item == NULL || PyList_Append(bins, item) < 0)
            Py_CLEAR(bins);
        Py_XDECREF(head);
        Py_XDECREF(a);
        Py_XDECREF(entries);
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
        const size_t cells = L->ncells + TAIL_CELLS;
        int e;
        if (M == NULL) {
            M = &into->layouts[into->nlayouts++];
            memcpy(M, L, sizeof *M);
            memset(&M->rows, 0, sizeof M->rows);
            memset(M->entries, 0, sizeof M->entries);
        }
        if (!append_rows(&M->rows, &L->rows, cells, L->ncells + TAIL_LINE, delta))
            return 0;
        for (e = 0; e < L->nvariable; e++) {
            const size_t ec = entry_cells(L->entry_field[e]);
            if (!append_rows(&M->entries[e], &L->entries[e], ec, ec - TAIL_CELLS + TAIL_LINE,
                             delta))
                return 0;
        }
    }
    return append_rows(&into->rejected, &from->rejected, REJECTED_CELLS, REJECTED_LINE, delta);
}

void empty_collected(collected *c)
{
    size_t g;
    for (g = 0; g < N_KINDS; g++)
        c->groups[g].rows.n = c->groups[g].trailers.n = 0;
    for (g = 0; g < N_LAYOUTS; g++) {
        int e;
        c->layouts[g].rows.n = 0;
        for (e = 0; e < MAX_VARIABLE; e++)
            c->layouts[g].entries[e].n = 0;
        c->layouts[g].header_len = 0;
        c->layouts[g].nfields = c->layouts[g].nvariable = 0;
    }
    c->rejected.n = 0;
    c->ngroups = c->nlayouts = 0;
}
