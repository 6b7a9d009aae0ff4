/*
 * threads.h — the extension's one thread layer (threads.c): the number of
 * threads and every way work is handed to them. No other file starts, joins
 * or locks anything. Plain C, no Python: Win32 threads on Windows, POSIX
 * elsewhere.
 */
#ifndef QUATNAV_THREADS_H
#define QUATNAV_THREADS_H
#include <stddef.h>

#define QN_THREADS_MAX 64
#define QN_PARALLEL_MIN 65536 /* elements: ~0.1-1 ms of work, against ~30 us to start a thread */

/* the number of threads set by qn_threads_set (quatnav.set_num_threads); 1 at first */
int qn_threads_default(void);

/* the number of threads from now on, n limited to [1, QN_THREADS_MAX]; a loop
 * that has started keeps the count it read */
void qn_threads_set(int n);

/* fn(ctx, begin, end) over [0, n) in contiguous pieces, on up to the set number
 * of threads (one below QN_PARALLEL_MIN elements a thread); returns when all are
 * done. For work whose every element costs the same (the gufunc loops). */
void qn_parallel_for(size_t n, void (*fn)(void *ctx, size_t begin, size_t end), void *ctx);

/* Pieces 0..n-1 shared out on up to `threads` threads, for pieces of uneven
 * cost: the calling thread runs front(ctx, k) for k = 0, 1, ... in order until
 * front returns 0 or the pieces run out, while the others run back(ctx, k)
 * for k = n-1, n-2, ... until the two ends meet, so that each piece runs once
 * and a slower thread just takes fewer. Returns the number of pieces the
 * calling thread took (those from it on went to back); when no thread can be
 * had, that is all of them. */
int qn_threads_share(int n, int threads, int (*front)(void *ctx, int k),
                     void (*back)(void *ctx, int k), void *ctx);
#endif
