/*
 * threads.c — the extension's one thread layer: the thread count, threads
 * started and joined for each call (no pool to keep alive, nothing left
 * behind), and the two ways work is shared out (threads.h). The platform's
 * thread calls are all here, so that another backend replaces this file's
 * three primitives (start, join, lock) and nothing else.
 *
 * Results never depend on the number of threads: the gufunc loops compute
 * every element from its own input alone, and the pieces of a parse are
 * stitched back into one thread's result by their caller.
 */
#include "threads.h"

#include <pthread.h>
#include <signal.h>

#define QN_PARALLEL_MIN 65536 /* elements: ~0.1-1 ms of work, against ~30 us to start a thread */

/* written under the GIL, read by loops that run without it */
static volatile sig_atomic_t num_threads = 1;

int qn_threads_default(void)
{
    return (int)num_threads;
}

/* ---- the primitive: fn(ctx, k) for k in [0, n) on n threads ---- */

typedef struct {
    void (*fn)(void *ctx, int k);
    void *ctx;
    int k;
    pthread_t thread;
    int started;
} member;

static void *run_member(void *arg)
{
    member *m = arg;
    m->fn(m->ctx, m->k);
    return NULL;
}

/* fn(ctx, 0) on the calling thread, fn(ctx, k) for 0 < k < n on threads of
 * their own; when a thread cannot be had, the calling thread runs its k
 * after its own. Returns when all are done. */
static void run_team(int n, void (*fn)(void *ctx, int k), void *ctx)
{
    member team[QN_THREADS_MAX];
    int k;
    if (n > QN_THREADS_MAX)
        n = QN_THREADS_MAX;
    for (k = 1; k < n; k++) {
        team[k].fn = fn;
        team[k].ctx = ctx;
        team[k].k = k;
        team[k].started = pthread_create(&team[k].thread, NULL, run_member, &team[k]) == 0;
    }
    fn(ctx, 0);
    for (k = 1; k < n; k++) {
        if (team[k].started)
            pthread_join(team[k].thread, NULL);
        else
            fn(ctx, k);
    }
}

/* ---- contiguous pieces of equal size ---- */

typedef struct {
    void (*fn)(void *ctx, size_t begin, size_t end);
    void *ctx;
    size_t n, threads;
} even_split;

static void run_even_piece(void *arg, int k)
{
    const even_split *s = arg;
    const size_t i = (size_t)k;
    s->fn(s->ctx, s->n / s->threads * i, i + 1 == s->threads ? s->n : s->n / s->threads * (i + 1));
}

void qn_parallel_for(size_t n, void (*fn)(void *ctx, size_t begin, size_t end), void *ctx)
{
    even_split s;
    s.fn = fn;
    s.ctx = ctx;
    s.n = n;
    /* read once: a set_num_threads on another thread meanwhile sizes the next
     * loop's team, never this one's (the team and its split live on this stack) */
    s.threads = (size_t)num_threads;
    if (s.threads > n / QN_PARALLEL_MIN)
        s.threads = n / QN_PARALLEL_MIN;
    if (s.threads < 2) {
        fn(ctx, 0, n);
        return;
    }
    run_team((int)s.threads, run_even_piece, &s);
}

/* ---- pieces taken from both ends ---- */

typedef struct {
    int (*front)(void *ctx, int k);
    void (*back)(void *ctx, int k);
    void *ctx;
    int next_front, end_back; /* the pieces not taken yet: [next_front, end_back) */
    pthread_mutex_t lock;
} shared_pieces;

/* the next piece from the back or the front, or -1 when none is left */
static int take(shared_pieces *s, int from_back)
{
    int k;
    pthread_mutex_lock(&s->lock);
    k = s->next_front == s->end_back ? -1 : from_back ? --s->end_back : s->next_front++;
    pthread_mutex_unlock(&s->lock);
    return k;
}

static void run_shared_pieces(void *arg, int member_k)
{
    shared_pieces *s = arg;
    int k;
    if (member_k == 0) {
        while ((k = take(s, 0)) >= 0 && s->front(s->ctx, k))
            ;
    } else {
        while ((k = take(s, 1)) >= 0)
            s->back(s->ctx, k);
    }
}

int qn_threads_share(int n, int threads, int (*front)(void *ctx, int k),
                     void (*back)(void *ctx, int k), void *ctx)
{
    shared_pieces s;
    int k;
    if (threads < 2 || pthread_mutex_init(&s.lock, NULL) != 0) {
        for (k = 0; k < n;)
            if (!front(ctx, k++))
                break;
        return k;
    }
    s.front = front;
    s.back = back;
    s.ctx = ctx;
    s.next_front = 0;
    s.end_back = n;
    run_team(threads, run_shared_pieces, &s);
    pthread_mutex_destroy(&s.lock);
    return s.next_front;
}

/* ---- the count, from Python ---- */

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
    num_threads = n > QN_THREADS_MAX ? QN_THREADS_MAX : n;
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"set_num_threads", set_num_threads, METH_VARARGS,
     "set_num_threads(n): threads for large gufunc loops and parses (use quatnav.set_num_threads)."},
    {NULL, NULL, 0, NULL},
};

int qn_py_add_threads(PyObject *m)
{
    return PyModule_AddFunctions(m, methods);
}
