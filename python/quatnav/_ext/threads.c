/*
 * threads.c — the extension's one thread layer: the thread count, threads
 * started and joined for each call (no pool to keep alive, nothing left
 * behind), and the two ways work is shared out (threads.h). The platform's
 * thread calls are all here, in three primitives (start and join a thread, a
 * lock): Win32 on Windows (MSVC, the compiler of the standard Windows Python,
 * has no pthreads; MinGW's would tie the module to libwinpthread's DLL), POSIX
 * elsewhere (Linux, macOS, the BSDs). C11 <threads.h> would be a third
 * spelling of the same, missing from macOS and older MSVC. No Python here: the
 * layer builds and is tested in C alone (c/tests/ext/test_ext_layers.c).
 *
 * Results never depend on the number of threads: the gufunc loops compute
 * every element from its own input alone, and the pieces of a parse are
 * stitched back into one thread's result by their caller.
 */
#include "threads.h"

#include <signal.h>

#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#include <process.h>
typedef HANDLE thread_handle;
typedef SRWLOCK thread_lock;
#else
#include <pthread.h>
typedef pthread_t thread_handle;
typedef pthread_mutex_t thread_lock;
#endif

/* written by set_num_threads under the GIL, read by loops that run without it */
static volatile sig_atomic_t num_threads = 1;

int qn_threads_default(void)
{
    return (int)num_threads;
}

void qn_threads_set(int n)
{
    num_threads = n < 1 ? 1 : n > QN_THREADS_MAX ? QN_THREADS_MAX : n;
}

/* ---- the platform's primitives ---- */

typedef struct {
    void (*fn)(void *ctx, int k);
    void *ctx;
    int k;
    thread_handle thread;
    int started;
} member;

#ifdef _WIN32
static unsigned __stdcall run_member(void *arg)
{
    member *m = arg;
    m->fn(m->ctx, m->k);
    return 0;
}

/* _beginthreadex rather than CreateThread: the C runtime set up for the thread */
static int thread_start(member *m)
{
    const uintptr_t h = _beginthreadex(NULL, 0, run_member, m, 0, NULL);
    m->thread = (HANDLE)h;
    return h != 0;
}

static void thread_join(member *m)
{
    WaitForSingleObject(m->thread, INFINITE);
    CloseHandle(m->thread);
}

/* an SRW lock needs no destroy and cannot fail to initialize */
static int lock_init(thread_lock *l)
{
    InitializeSRWLock(l);
    return 1;
}
static void lock_take(thread_lock *l)
{
    AcquireSRWLockExclusive(l);
}
static void lock_release(thread_lock *l)
{
    ReleaseSRWLockExclusive(l);
}
static void lock_destroy(thread_lock *l)
{
    (void)l;
}
#else
static void *run_member(void *arg)
{
    member *m = arg;
    m->fn(m->ctx, m->k);
    return NULL;
}

static int thread_start(member *m)
{
    return pthread_create(&m->thread, NULL, run_member, m) == 0;
}

static void thread_join(member *m)
{
    pthread_join(m->thread, NULL);
}

static int lock_init(thread_lock *l)
{
    return pthread_mutex_init(l, NULL) == 0;
}
static void lock_take(thread_lock *l)
{
    pthread_mutex_lock(l);
}
static void lock_release(thread_lock *l)
{
    pthread_mutex_unlock(l);
}
static void lock_destroy(thread_lock *l)
{
    pthread_mutex_destroy(l);
}
#endif

/* ---- fn(ctx, k) for k in [0, n) on n threads ---- */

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
        team[k].started = thread_start(&team[k]);
    }
    fn(ctx, 0);
    for (k = 1; k < n; k++) {
        if (team[k].started)
            thread_join(&team[k]);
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
    thread_lock lock;
} shared_pieces;

/* the next piece from the back or the front, or -1 when none is left */
static int take(shared_pieces *s, int from_back)
{
    int k;
    lock_take(&s->lock);
    k = s->next_front == s->end_back ? -1 : from_back ? --s->end_back : s->next_front++;
    lock_release(&s->lock);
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
    if (threads < 2 || !lock_init(&s.lock)) {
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
    lock_destroy(&s.lock);
    return s.next_front;
}
