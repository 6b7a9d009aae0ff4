/*
 * vn_writer.c — what writers of VectorNav output call: the checksums of
 * ASCII messages and the binary packet writer of the core.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "module.h"
#include "quatnav_vn.h"

#include <string.h>

/* checksum8(data) and crc16(data) of the core, for writers of VectorNav messages */
static PyObject *checksum8_of(PyObject *self, const unsigned char *data, size_t n)
{
    (void)self;
    return PyLong_FromUnsignedLong(qn_vn_checksum8(data, n));
}

static PyObject *crc16_of(PyObject *self, const unsigned char *data, size_t n)
{
    (void)self;
    return PyLong_FromUnsignedLong(qn_vn_crc16(data, n));
}

static PyObject *checksum8(PyObject *self, PyObject *args)
{
    return qn_py_on_bytes(self, args, checksum8_of);
}

static PyObject *crc16(PyObject *self, PyObject *args)
{
    return qn_py_on_bytes(self, args, crc16_of);
}

/* the values of field f (and of its entries) in floats and integers; 0 when
 * the integers given, from *ni on, end before its count of entries */
static int count_values(const qn_vn_field_info *f, const Py_buffer *ints, size_t *nfloat,
                        size_t *ni)
{
    const size_t first = *ni;
    int v;
    for (v = 0; v < f->count; v++)
        qn_vn_value_type(f, v) == QN_VN_F32 || qn_vn_value_type(f, v) == QN_VN_F64 ? ++*nfloat
                                                                                    : ++*ni;
    if (f->entries != NULL) {
        size_t at = first;
        unsigned long long count;
        for (v = 0; v < f->entries->count_value; v++)
            at += qn_vn_value_type(f, v) != QN_VN_F32 && qn_vn_value_type(f, v) != QN_VN_F64;
        if ((at + 1) * sizeof count > (size_t)ints->len)
            return 0;
        memcpy(&count, (const unsigned char *)ints->buf + at * sizeof count, sizeof count);
        if (count > 255)
            return 0;
        for (v = 0; v < f->entries->count; v++) {
            const qn_vn_wire_type t = f->entries->types[v];
            if (t == QN_VN_F32 || t == QN_VN_F64)
                *nfloat += (size_t)count;
            else
                *ni += (size_t)count;
        }
    }
    return 1;
}

/* binary_packet(fields, floats, integers): the packet of the table's fields
 * (indices) with their values (float64 and uint64 buffers, field after field,
 * signed integers as two's complement, a variable-length field's entries
 * after its values), as qn_vn_binary_write */
static PyObject *binary_packet(PyObject *self, PyObject *args)
{
    PyObject *seq, *fast = NULL, *r = NULL;
    Py_buffer floats, ints;
    size_t ks[QN_VN_MAX_LOCATED], m, j, len = 0, nf, nfloat = 0, nint = 0;
    const qn_vn_field_info *table = qn_vn_binary_fields(&nf);
    unsigned char out[QN_VN_BUFFER];
    int counted = 1;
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
        counted = counted && count_values(&table[k], &ints, &nfloat, &nint);
    }
    /* the core reads that many values of each: exactly what was given */
    if (counted && (size_t)floats.len == nfloat * sizeof(double) &&
        (size_t)ints.len == nint * sizeof(unsigned long long))
        len = qn_vn_binary_write(ks, m, floats.buf, ints.buf, out, sizeof out);
    if (len == 0)
        PyErr_SetString(PyExc_ValueError, "no such packet: a field repeated, the wrong number "
                                          "of values, an integer out of its field's range, "
                                          "or longer than a packet can be");
    else
        r = PyBytes_FromStringAndSize((const char *)out, (Py_ssize_t)len);
done:
    Py_XDECREF(fast);
    PyBuffer_Release(&floats);
    PyBuffer_Release(&ints);
    return r;
}

static PyMethodDef methods[] = {
    {"checksum8", checksum8, METH_VARARGS, "8-bit XOR of the bytes (VectorNav *HH)."},
    {"crc16", crc16, METH_VARARGS, "CRC-16/XMODEM of the bytes (VectorNav *HHHH)."},
    {"binary_packet", binary_packet, METH_VARARGS,
     "binary_packet(fields, floats, integers): a VectorNav binary packet (see quatnav.vn.format_binary)."},
    {NULL, NULL, 0, NULL},
};

int qn_py_add_vn_writer(PyObject *m)
{
    return PyModule_AddFunctions(m, methods);
}
