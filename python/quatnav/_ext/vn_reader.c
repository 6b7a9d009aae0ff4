/*
 * vn_reader.c — VnReader(allow_no_checksum=False, threads=n): a log read in
 * chunks into arrays (quatnav.vn.read); threads defaults to the number
 * set_num_threads set. feed(data) parses a chunk without the GIL (large
 * chunks on up to `threads` threads); finish() returns the rows by kind
 * (collected_dict of vn_records.h). take() returns the rows collected so far
 * and goes on: the parser keeps its state (a record cut by the chunk's end,
 * line and offset, the binary layouts known), so the rows of every take()
 * and the finish() are, in order, those one finish() would give
 * (quatnav.vn.read_batches).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "module.h"
#include "threads.h"
#include "vn_parallel.h"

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
    int allow = 0, threads = qn_threads_default();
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
    self->c = PyMem_RawCalloc(1, sizeof *self->c);
    if (self->c == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    return open_stream(&self->st, allow);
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

static PyObject *reader_feed(PyObject *self, const unsigned char *data, size_t n)
{
    return reader_run((VnReader *)self, data, n, 0);
}

static PyObject *VnReader_feed(VnReader *self, PyObject *args)
{
    return qn_py_on_bytes((PyObject *)self, args, reader_feed);
}

static PyObject *VnReader_finish(VnReader *self, PyObject *noargs)
{
    PyObject *r = reader_run(self, NULL, 0, 1), *d;
    (void)noargs;
    if (r == NULL)
        return NULL;
    Py_DECREF(r);
    /* collected_dict allocates, so other threads may run: keep them out of c */
    self->busy = 1;
    d = collected_dict(self->c);
    free_collected(self->c);
    self->c = NULL;
    self->busy = 0;
    return d;
}

static PyObject *VnReader_take(VnReader *self, PyObject *noargs)
{
    (void)noargs;
    if (self->c == NULL || self->busy) {
        PyErr_SetString(PyExc_RuntimeError,
                        self->busy ? "VnReader is in use" : "VnReader not initialized or finished");
        return NULL;
    }
    return collected_dict(self->c); /* takes the rows, keeps the kinds and layouts */
}

static PyMethodDef VnReader_methods[] = {
    {"feed", (PyCFunction)VnReader_feed, METH_VARARGS, "feed(data): parse a chunk"},
    {"finish", (PyCFunction)VnReader_finish, METH_NOARGS,
     "the end of the input: {(header, register): rows, 'binary': [(kind, fields, rows, "
     "[(field, entry rows)])], "
     "'rejected': rows}"},
    {"take", (PyCFunction)VnReader_take, METH_NOARGS,
     "the rows so far, as finish() gives them, emptied; the parser goes on"},
    {NULL, NULL, 0, NULL},
};

int qn_py_add_vn_reader(PyObject *m)
{
    return qn_py_add_type(m, "quatnav._ext.VnReader", sizeof(VnReader),
                          "A VectorNav log parsed in chunks into rows (see quatnav.vn.read).",
                          (void *)VnReader_init, (void *)VnReader_dealloc, VnReader_methods);
}
