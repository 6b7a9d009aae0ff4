/*
 * direct.h — gufuncs with a direct call for one element (direct.c).
 */
#ifndef QUATNAV_DIRECT_H
#define QUATNAV_DIRECT_H
#include <Python.h>

#include <numpy/ufuncobject.h>

/* Once, before qn_direct_wrap: 0, or -1 with an exception set. */
int qn_direct_init(void);

/* ufunc (a new reference, or NULL) wrapped with the direct call of its float and
 * double loops, types as numpy's (float's nin + nout first), or ufunc itself where
 * its signature names a dimension. Steals ufunc; NULL with an exception on failure. */
PyObject *qn_direct_wrap(PyObject *ufunc, PyUFuncGenericFunction loops[2], void **data,
                         const char *types, int nin, int nout, const char *signature);
#endif
