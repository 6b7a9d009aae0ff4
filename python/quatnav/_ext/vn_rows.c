/*
 * vn_rows.c — the row buffers of vn_rows.h: 8-byte cells in the layout of
 * the structured arrays quatnav.vn returns, handed to numpy without a copy.
 *
 * Small ones grow with PyMem_Raw* (usable without the GIL). On Linux, from
 * MAPPED_ROWS bytes on, they get a mapping of their own, which mremap grows
 * without moving a byte (glibc's realloc copies: once a large buffer has been
 * freed it keeps buffers up to 32 MB in the heap), and which is asked for
 * transparent huge pages as numpy asks for its arrays of 4 MB and more
 * (numpy/_core/src/multiarray/alloc.c): fresh pages then fault in 2 MB at a
 * time instead of 4 kB, and first writes to the rows are a large part of a
 * parse.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_22_API_VERSION
#define NO_IMPORT_ARRAY
#define PY_ARRAY_UNIQUE_SYMBOL quatnav_ARRAY_API
#include <numpy/arrayobject.h>

#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "vn_rows.h"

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

int rows_grow_for(rows *r, size_t bytes)
{
    size_t cap = r->cap ? 2 * r->cap : 1 << 16;
    while (cap < r->n + bytes)
        cap *= 2;
    return grow(r, cap);
}

void rows_free(rows *r)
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
    rows_free(r);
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

PyObject *rows_take(rows *r)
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
