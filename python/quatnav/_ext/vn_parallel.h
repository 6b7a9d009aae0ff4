/*
 * vn_parallel.h — a large chunk parsed on several threads (vn_parallel.c).
 */
#ifndef QUATNAV_VN_PARALLEL_H
#define QUATNAV_VN_PARALLEL_H
#include "vn_records.h"

#define MAX_PIECES 64 /* pieces of a chunk at most: spare rows kept for each */

/* run_stream(st, data, n, 0, collect, c) on up to `threads` threads, with
 * the same result; the pieces from the back collect into spare[k] (allocated
 * here on first use, kept by the caller for the next chunk); 0 when out of
 * memory */
int run_parallel(qn_vn_stream *st, collected *c, collected **spare, const unsigned char *data,
                 size_t n, int threads);
#endif
