/*
 * direct.c — a gufunc with a short way in for one element.
 *
 * numpy's gufunc call resolves types, builds an iterator and checks the
 * floating-point flags: about twice the instructions of a plain ufunc such as
 * np.sqrt, which is most of a single quat_to_ypr(q) call. When every input is
 * an exact ndarray of the float or double loop's types, holding exactly one
 * core element, and no output is given, the answer is the loop's own on one
 * element: this object calls that loop directly on fresh outputs. Every other
 * call goes to the ufunc as it is, and so does every attribute: the object
 * stands for the ufunc it wraps.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_22_API_VERSION
#define NO_IMPORT_ARRAY
#define PY_ARRAY_UNIQUE_SYMBOL quatnav_ARRAY_API
#include <numpy/arrayobject.h>
#include <numpy/ufuncobject.h>

#include <ctype.h>
#include <stddef.h>

#include "direct.h"

#define MAX_ARGS 4
#define MAX_CORE 3 /* core dimensions of one operand */

typedef struct {
    PyObject_HEAD
    vectorcallfunc vectorcall;
    PyObject *ufunc;
    PyUFuncGenericFunction loops[2];
    void *data[2];
    char types[2][MAX_ARGS];
    int nin, nargs;
    int ndim[MAX_ARGS];
    npy_intp shape[MAX_ARGS][MAX_CORE];
    npy_intp dims[1 + MAX_ARGS * MAX_CORE]; /* numpy's: the outer length, then each size once */
} direct;

static PyObject *out_kwname;

/* The loop of k (0: float, 1: double) whose input types the arguments have, or -1. */
static int loop_of(const direct *d, PyObject *const *args)
{
    int k, i;
    for (k = 0; k < 2; k++) {
        for (i = 0; i < d->nin; i++) {
            PyArrayObject *a = (PyArrayObject *)args[i];
            if (PyArray_TYPE(a) != d->types[k][i])
                break;
        }
        if (i == d->nin)
            return k;
    }
    return -1;
}

/* Whether args are one element for the loop: exact, aligned, native-order ndarrays
 * of the core shapes. */
static int one_element(const direct *d, PyObject *const *args)
{
    int i, j;
    for (i = 0; i < d->nin; i++) {
        PyArrayObject *a = (PyArrayObject *)args[i];
        if (!PyArray_CheckExact(args[i]) || PyArray_NDIM(a) != d->ndim[i] ||
            !PyArray_ISALIGNED(a) || !PyArray_ISNOTSWAPPED(a))
            return 0;
        for (j = 0; j < d->ndim[i]; j++)
            if (PyArray_DIMS(a)[j] != d->shape[i][j])
                return 0;
    }
    return 1;
}

static PyObject *direct_call(PyObject *self, PyObject *const *args, size_t nargsf,
                             PyObject *kwnames)
{
    const direct *d = (const direct *)self;
    const Py_ssize_t nargs = PyVectorcall_NARGS(nargsf);
    PyArrayObject *outs[MAX_ARGS] = {NULL};
    char *data[MAX_ARGS];
    npy_intp steps[MAX_ARGS + MAX_ARGS * MAX_CORE];
    int k, i, j, s;
    PyObject *r;
    /* the wrappers in quatnav pass out=None, which numpy takes for one output only */
    const int no_out = kwnames == NULL ||
                       (d->nargs - d->nin == 1 && PyTuple_GET_SIZE(kwnames) == 1 &&
                        PyTuple_GET_ITEM(kwnames, 0) == out_kwname && args[nargs] == Py_None);
    if (nargs != d->nin || !no_out || !one_element(d, args) || (k = loop_of(d, args)) < 0)
        return PyObject_Vectorcall(d->ufunc, args, nargsf, kwnames);
    for (i = d->nin; i < d->nargs; i++) {
        outs[i] = (PyArrayObject *)PyArray_SimpleNew(d->ndim[i], (npy_intp *)d->shape[i],
                                                     d->types[k][i]);
        if (outs[i] == NULL)
            goto fail;
    }
    s = d->nargs;
    for (i = 0; i < d->nargs; i++) {
        PyArrayObject *a = i < d->nin ? (PyArrayObject *)args[i] : outs[i];
        data[i] = PyArray_BYTES(a);
        steps[i] = 0;
        for (j = 0; j < d->ndim[i]; j++)
            steps[s++] = PyArray_STRIDES(a)[j];
    }
    d->loops[k](data, d->dims, steps, d->data[k]);
    if (d->nargs - d->nin == 1)
        return PyArray_Return(outs[d->nin]);
    r = PyTuple_New(d->nargs - d->nin);
    if (r == NULL)
        goto fail;
    for (i = d->nin; i < d->nargs; i++)
        PyTuple_SET_ITEM(r, i - d->nin, PyArray_Return(outs[i]));
    return r;
fail:
    for (i = d->nin; i < d->nargs; i++)
        Py_XDECREF(outs[i]);
    return NULL;
}

static PyObject *direct_ufunc(PyObject *self, void *closure)
{
    (void)closure;
    return Py_NewRef(((direct *)self)->ufunc);
}

static PyGetSetDef direct_getset[] = {
    {"ufunc", direct_ufunc, NULL, "The numpy ufunc this object calls for all but one element.",
     NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

/* its own attributes (ufunc), else the ufunc's (signature, nin, types, ...) */
static PyObject *direct_getattro(PyObject *self, PyObject *name)
{
    PyObject *r = PyObject_GenericGetAttr(self, name);
    if (r != NULL || !PyErr_ExceptionMatches(PyExc_AttributeError))
        return r;
    PyErr_Clear();
    return PyObject_GetAttr(((direct *)self)->ufunc, name);
}

static PyObject *direct_repr(PyObject *self)
{
    return PyObject_Repr(((direct *)self)->ufunc);
}

static void direct_dealloc(PyObject *self)
{
    Py_XDECREF(((direct *)self)->ufunc);
    Py_TYPE(self)->tp_free(self);
}

static PyTypeObject direct_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "quatnav._ext.gufunc",
    .tp_basicsize = sizeof(direct),
    .tp_dealloc = direct_dealloc,
    .tp_vectorcall_offset = offsetof(direct, vectorcall),
    .tp_repr = direct_repr,
    .tp_call = PyVectorcall_Call,
    .tp_getattro = direct_getattro,
    .tp_getset = direct_getset,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_VECTORCALL,
    .tp_doc = "A quatnav gufunc: the ufunc it wraps, with a direct call for one element.",
};

/* The core shapes of signature into d (ndim, shape, dims); 0 if a dimension is named
 * ("(n,4)"), which only the ufunc's own call can size. */
static int parse_cores(direct *d, const char *signature)
{
    int i = 0, k, ndims = 0;
    const char *c;
    for (c = signature; *c != '\0'; c++) {
        if (*c == '(') {
            if (i == d->nargs)
                return 0;
            d->ndim[i] = 0;
        } else if (*c == ')') {
            i++;
        } else if (isdigit((unsigned char)*c)) {
            npy_intp size = 0;
            for (; isdigit((unsigned char)*c); c++)
                size = 10 * size + (*c - '0');
            c--;
            if (d->ndim[i] == MAX_CORE)
                return 0;
            d->shape[i][d->ndim[i]++] = size;
            for (k = 0; k < ndims && d->dims[1 + k] != size; k++)
                ;
            if (k == ndims)
                d->dims[1 + ndims++] = size;
        } else if (isalpha((unsigned char)*c)) {
            return 0;
        }
    }
    d->dims[0] = 1;
    return i == d->nargs;
}

PyObject *qn_direct_wrap(PyObject *ufunc, PyUFuncGenericFunction loops[2], void **data,
                         const char *types, int nin, int nout, const char *signature)
{
    direct *d;
    int k, i;
    if (ufunc == NULL || nin + nout > MAX_ARGS)
        return ufunc;
    d = PyObject_New(direct, &direct_type);
    if (d == NULL) {
        Py_DECREF(ufunc);
        return NULL;
    }
    d->ufunc = ufunc;
    d->vectorcall = direct_call;
    d->nin = nin;
    d->nargs = nin + nout;
    for (k = 0; k < 2; k++) {
        d->loops[k] = loops[k];
        d->data[k] = data[k];
        for (i = 0; i < d->nargs; i++)
            d->types[k][i] = types[k * d->nargs + i];
    }
    if (!parse_cores(d, signature)) {
        Py_INCREF(ufunc);
        Py_DECREF(d);
        return ufunc;
    }
    return (PyObject *)d;
}

int qn_direct_init(void)
{
    out_kwname = PyUnicode_InternFromString("out");
    return out_kwname == NULL || PyType_Ready(&direct_type) < 0 ? -1 : 0;
}
