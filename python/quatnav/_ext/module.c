/*
 * module.c — the quatnav._ext module: its definition, numpy's C API imported
 * once for every file, the registration of each file's part (module.h), and
 * set_num_threads (the thread layer, threads.c, is plain C).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_22_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL quatnav_ARRAY_API
#include <numpy/arrayobject.h>

#include <string.h>

#include "module.h"
#include "threads.h"

int qn_py_add_type(PyObject *m, const char *qualname, int size, const char *doc, void *init,
                   void *dealloc, PyMethodDef *methods)
{
    PyType_Slot slots[] = {
        {Py_tp_doc, (void *)doc},   {Py_tp_new, (void *)PyType_GenericNew},
        {Py_tp_init, init},         {Py_tp_dealloc, dealloc},
        {Py_tp_methods, methods},   {0, NULL},
    };
    PyType_Spec spec = {qualname, size, 0, Py_TPFLAGS_DEFAULT, slots};
    PyObject *type = PyType_FromSpec(&spec);
    int r = type == NULL ? -1 : PyModule_AddObjectRef(m, strrchr(qualname, '.') + 1, type);
    Py_XDECREF(type);
    return r;
}

PyObject *qn_py_on_bytes(PyObject *self, PyObject *args,
                         PyObject *(*fn)(PyObject *self, const unsigned char *data, size_t n))
{
    Py_buffer buf;
    PyObject *r;
    if (!PyArg_ParseTuple(args, "y*", &buf))
        return NULL;
    r = fn(self, buf.buf, (size_t)buf.len);
    PyBuffer_Release(&buf);
    return r;
}

static PyObject *set_num_threads(PyObject *self, PyObject *args)
{
    int n;
    (void)self;
    if (!PyArg_ParseTuple(args, "i", &n))
        return NULL;
    if (n < 1) {
        PyErr_SetString(PyExc_ValueError, "the number of threads must be at least 1");
        return NULL;
    }
    qn_threads_set(n);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"set_num_threads", set_num_threads, METH_VARARGS,
     "set_num_threads(n): threads for large gufunc loops and parses (use quatnav.set_num_threads)."},
    {NULL, NULL, 0, NULL},
};

static int (*const parts[])(PyObject *m) = {
    qn_py_add_gufuncs,   qn_py_add_vn_reader, qn_py_add_vn_stream,
    qn_py_add_vn_writer, qn_py_add_vn_tables,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_ext",
    "The quatnav C core for Python: gufuncs and the VectorNav parser; use quatnav instead.", -1,
    methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__ext(void)
{
    PyObject *m;
    size_t k;
    import_array();
    m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    for (k = 0; k < sizeof parts / sizeof parts[0]; k++)
        if (parts[k](m) < 0) {
            Py_DECREF(m);
            return NULL;
        }
    return m;
}
