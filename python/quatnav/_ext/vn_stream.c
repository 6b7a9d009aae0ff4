/*
 * vn_stream.c — VnStream: the core's stream parser as a Python object, for
 * live input (quatnav.vn.iter_messages). feed(data) -> list of events,
 * finish() -> the events of what was held:
 *   ("ascii", header, register, (values...), offset, line, (serial_status, serial_count))
 *   ("binary", packet bytes, offset, line)
 *   ("rejected", reason code, offset, length, line)
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <math.h>

#include "module.h"

#include "vn_records.h"

/* feed() holds the GIL, but building its events allocates, the collector can
 * run finalizers, and a finalizer's Python code lets other threads run: so a
 * second call (or init) can reach the parser between two of its events. busy,
 * taken and cleared with the GIL held, turns that into a RuntimeError. */
typedef struct {
    PyObject_HEAD
    qn_vn_stream *st;
    int busy;
} VnStream;

static const char in_use[] = "VnStream is in use by another thread";

static int VnStream_init(VnStream *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"allow_no_checksum", NULL};
    int allow = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|p", names, &allow))
        return -1;
    if (self->busy) {
        PyErr_SetString(PyExc_RuntimeError, in_use);
        return -1;
    }
    return open_stream(&self->st, allow);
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
        /* then the trailers of register 30, NaN when absent (as in VnReader's rows) */
        t = Py_BuildValue(
            "(ssiOKk(dd))", "ascii", qn_vn_ascii_header(ev->ascii.type), ev->ascii.reg, vals,
            ev->offset, ev->line,
            ev->ascii.trailers & QN_VN_TRAILER_STATUS ? (double)ev->ascii.status : NAN,
            ev->ascii.trailers & QN_VN_TRAILER_COUNT ? ev->ascii.count : NAN);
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
    if (self->busy) {
        PyErr_SetString(PyExc_RuntimeError, in_use);
        return NULL;
    }
    self->busy = 1;
    list = PyList_New(0);
    if (list != NULL && !run_stream(self->st, data, n, finish, append_event, list))
        Py_CLEAR(list);
    self->busy = 0;
    return list;
}

static PyObject *stream_feed(PyObject *self, const unsigned char *data, size_t n)
{
    return drain((VnStream *)self, data, n, 0);
}

static PyObject *VnStream_feed(VnStream *self, PyObject *args)
{
    return qn_py_on_bytes((PyObject *)self, args, stream_feed);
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

int qn_py_add_vn_stream(PyObject *m)
{
    return qn_py_add_type(m, "quatnav._ext.VnStream", sizeof(VnStream),
                          "The VectorNav stream parser of the C core (see quatnav.vn.iter_messages).",
                          (void *)VnStream_init, (void *)VnStream_dealloc, VnStream_methods);
}
