/*
 * vn_tables.c — the tables quatnav.vn builds its own from, exported as
 * module constants as they are in the core and the binding: the ASCII
 * messages, the decodable binary fields, the rejection reasons, and the cells
 * of the rows VnReader fills.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "module.h"
#include "vn_records.h"

/* tuple(item(table, k) for k in range(n)), or NULL */
static PyObject *table_tuple(const void *table, size_t n, PyObject *(*item)(const void *, size_t))
{
    PyObject *t = PyTuple_New((Py_ssize_t)n);
    size_t k;
    for (k = 0; t != NULL && k < n; k++) {
        PyObject *it = item(table, k);
        if (it == NULL)
            Py_CLEAR(t);
        else
            PyTuple_SET_ITEM(t, (Py_ssize_t)k, it);
    }
    return t;
}

static PyObject *message_item(const void *table, size_t k)
{
    const qn_vn_message_info *m = (const qn_vn_message_info *)table + k;
    return Py_BuildValue("(siiII)", m->header, m->fields, m->reg, m->integers, m->hex);
}

/* for each of the n slots, 'f' (a float value), 's' (a signed integer) or 'u' */
static void kinds_of(const qn_vn_slot *slots, int n, char *out)
{
    int j;
    for (j = 0; j < n; j++) {
        const qn_vn_wire_type t = slots[j].type;
        out[j] = t == QN_VN_F32 || t == QN_VN_F64 ? 'f' : t == QN_VN_I8 || t == QN_VN_I16 ? 's' : 'u';
    }
    out[n] = '\0';
}

static PyObject *field_item(const void *table, size_t k)
{
    const qn_vn_field_info *f = (const qn_vn_field_info *)table + k;
    qn_vn_slot slots[16];
    char kinds[17], entry_kinds[17];
    kinds_of(slots, qn_vn_binary_plan(k, slots), kinds);
    if (f->entries == NULL)
        return Py_BuildValue("(iiissO)", f->group, f->bit, f->count, f->name, kinds, Py_None);
    kinds_of(slots, qn_vn_binary_entry_plan(k, slots), entry_kinds);
    return Py_BuildValue("(iiiss(ssi))", f->group, f->bit, f->count, f->name, kinds,
                         f->entries->name, entry_kinds, f->entries->count_value);
}

static PyObject *code_name_item(const void *table, size_t k)
{
    const qn_vn_code_name *c = (const qn_vn_code_name *)table + k;
    return Py_BuildValue("(is)", c->code, c->name);
}

static PyObject *name_item(const void *table, size_t k)
{
    return PyUnicode_FromString(((const char *const *)table)[k]);
}

/* The module constants, tuples of:
 *   ASCII_MESSAGES  (header, number of values, register or 0, bits of the integer
 *                   fields, bits of the hex ones)
 *   ASCII_TRAILERS  the names of the trailer cells after an async message's values
 *   BINARY_TABLE    (group, bit, count, name, kinds, entries) of each decodable field:
 *                   kinds "f", "s" or "u" per value (float, signed or unsigned integer), entries None or
 *                   (name, kinds of an entry's values, which value counts the entries)
 *   REASONS         (code, name) of each rejection reason
 *   ERROR_CODES     (code, meaning) of each error a sensor reports in $VNERR
 *   MAX_FIELDS      the fields a register response's row holds
 *   ROW_TAIL        the names of the cells after a record's values
 *   REJECTED_ROW    the names of the cells of a rejected run */
int qn_py_add_vn_tables(PyObject *m)
{
    size_t nm, nf, nr, ne;
    const qn_vn_message_info *messages = qn_vn_ascii_messages(&nm);
    const qn_vn_field_info *fields = qn_vn_binary_fields(&nf);
    const qn_vn_code_name *reasons = qn_vn_reasons(&nr);
    const qn_vn_code_name *errors = qn_vn_errors(&ne);
    PyObject *t[8];
    const char *const names[8] = {"ASCII_MESSAGES", "BINARY_TABLE", "REASONS",
                                  "ROW_TAIL",       "REJECTED_ROW", "ERROR_CODES",
                                  "MAX_FIELDS",     "ASCII_TRAILERS"};
    int k, ok = 1;
    t[0] = table_tuple(messages, nm, message_item);
    t[1] = table_tuple(fields, nf, field_item);
    t[2] = table_tuple(reasons, nr, code_name_item);
    t[3] = table_tuple(qn_vn_tail_cells, TAIL_CELLS, name_item);
    t[4] = table_tuple(qn_vn_rejected_cells, REJECTED_CELLS, name_item);
    t[5] = table_tuple(errors, ne, code_name_item);
    t[6] = PyLong_FromLong(QN_VN_MAX_FIELDS);
    t[7] = table_tuple(qn_vn_trailer_cells, ASCII_TRAILER_CELLS, name_item);
    for (k = 0; k < 8; k++) {
        ok = ok && t[k] != NULL && PyModule_AddObjectRef(m, names[k], t[k]) == 0;
        Py_XDECREF(t[k]);
    }
    return ok ? 0 : -1;
}
