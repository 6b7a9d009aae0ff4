/*
 * module.h — how the files of the extension register into the module that
 * module.c defines: each adds its own functions, types and constants to it,
 * returning 0, or -1 with an exception set.
 */
#ifndef QUATNAV_MODULE_H
#define QUATNAV_MODULE_H
#include <Python.h>

int qn_py_add_gufuncs(PyObject *m);   /* gufuncs.c: the gufuncs, batch_isa */
int qn_py_add_vn_reader(PyObject *m); /* vn_reader.c: VnReader */
int qn_py_add_vn_stream(PyObject *m); /* vn_stream.c: VnStream */
int qn_py_add_vn_writer(PyObject *m); /* vn_writer.c: checksum8, crc16, binary_packet */
int qn_py_add_vn_tables(PyObject *m); /* vn_tables.c: the protocol's tables, the rows' cells */

/* a type with these slots added to m under the last part of qualname
 * ("quatnav._ext.VnReader" as VnReader) */
int qn_py_add_type(PyObject *m, const char *qualname, int size, const char *doc, void *init,
                   void *dealloc, PyMethodDef *methods);

/* fn(self, data, n) on the one bytes-like argument of args (feed(data)) */
PyObject *qn_py_on_bytes(PyObject *self, PyObject *args,
                         PyObject *(*fn)(PyObject *self, const unsigned char *data, size_t n));
#endif
