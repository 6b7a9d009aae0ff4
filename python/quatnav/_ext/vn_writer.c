/*
 * vn_writer.c — what writers of VectorNav output call: the checksums of
 * ASCII messages and the binary packet writer of the core.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "module.h"
#include "quatnav_vn.h"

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

/* binary_packet(fields, floats, integers): the packet of the table's fields
 * (indices) with their values (float64 and uint64 buffers, field after field),
 * as qn_vn_binary_write */
static PyObject *binary_packet(PyObject *self, PyObject *args)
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
