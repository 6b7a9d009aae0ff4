/*
 * test_ext_layers.c — the extension's platform layers in C alone, as every
 * platform builds them (python/quatnav/_ext): the thread layer (threads.c:
 * Win32 threads on Windows, POSIX elsewhere) hands every element and every
 * piece to exactly one thread, and the memory layer (vn_rows.c: realloc, and
 * on Linux a mapping for large rows) keeps every byte through growth and
 * trimming, also on several threads at once. Built under ASan/UBSan and TSan
 * here, and cross-built for Windows (run under Wine) and AArch64 (qemu).
 */
#include "threads.h"
#include "vn_rows.h"

#include <stdio.h>
#include <string.h>

#include "../check.h"

#define PIECES_MAX 8

static void test_count(void)
{
    CHECK(qn_threads_default() == 1, "one thread until set");
    qn_threads_set(0);
    CHECK(qn_threads_default() == 1, "a count below 1 is 1");
    qn_threads_set(1000);
    CHECK(qn_threads_default() == QN_THREADS_MAX, "a count above the maximum is the maximum");
    qn_threads_set(3);
    CHECK(qn_threads_default() == 3, "the count set");
}

/* ---- qn_parallel_for: each element once, in the even split ---- */

static unsigned char hits[PIECES_MAX * QN_PARALLEL_MIN + 5];

typedef struct {
    size_t begin[PIECES_MAX + 1], end[PIECES_MAX + 1]; /* each piece's, by its start */
    size_t piece;                                      /* the size of a piece but the last */
    int calls;                                         /* of a loop that stays on one thread */
} pieces_seen;

static void mark(void *ctx, size_t begin, size_t end)
{
    pieces_seen *s = ctx;
    size_t i, k = s->piece ? begin / s->piece : 0;
    for (i = begin; i < end; i++)
        hits[i]++;
    if (k <= PIECES_MAX) { /* each piece writes only its own slot */
        s->begin[k] = begin;
        s->end[k] = end;
    }
    if (!s->piece)
        s->calls++;
}

static void test_parallel_for(void)
{
    /* (threads set, elements): more threads than the elements allow, a remainder, one thread */
    static const struct {
        int threads;
        size_t n;
    } cases[] = {
        {4, 4 * QN_PARALLEL_MIN + 5}, {8, 3 * QN_PARALLEL_MIN}, {3, 3 * QN_PARALLEL_MIN - 1},
        {1, 2 * QN_PARALLEL_MIN},     {5, 17},               {2, 0},
    };
    size_t c, i, k;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const size_t n = cases[c].n;
        size_t threads = (size_t)cases[c].threads, once = 0;
        pieces_seen s;
        if (threads > n / QN_PARALLEL_MIN)
            threads = n / QN_PARALLEL_MIN;
        memset(hits, 0, sizeof hits);
        memset(&s, 0, sizeof s);
        s.piece = threads >= 2 ? n / threads : 0;
        qn_threads_set(cases[c].threads);
        qn_parallel_for(n, mark, &s);
        for (i = 0; i < n; i++)
            once += hits[i] == 1;
        CHECK(once == n && hits[n] == 0, "qn_parallel_for: each element once, none past n");
        if (threads < 2) {
            CHECK(s.calls == 1, "qn_parallel_for: one piece below two threads' worth");
            continue;
        }
        for (k = 0; k < threads; k++) {
            const size_t end = k + 1 == threads ? n : (k + 1) * s.piece;
            CHECK(s.begin[k] == k * s.piece && s.end[k] == end,
                  "qn_parallel_for: contiguous pieces of n / threads, the rest in the last");
        }
    }
}

/* ---- qn_threads_share: each piece once, the front's in order ---- */

#define SHARED 40

typedef struct {
    int by[SHARED];    /* 1: front, 2: back; each piece writes only its own */
    int front_order[SHARED], front_taken; /* the calling thread's alone */
    int fail_at;       /* front returns 0 at this piece */
} shared_seen;

static int front(void *ctx, int k)
{
    shared_seen *s = ctx;
    s->by[k] += 1;
    s->front_order[s->front_taken++] = k;
    return k != s->fail_at;
}

static void back(void *ctx, int k)
{
    shared_seen *s = ctx;
    s->by[k] += 2;
}

static void test_share(void)
{
    static const int threads[] = {1, 2, 4};
    int t, k, fail;
    for (t = 0; t < 3; t++)
        for (fail = 0; fail < 2; fail++) {
            shared_seen s;
            int taken, in_order = 1, split = 1;
            memset(&s, 0, sizeof s);
            s.fail_at = fail ? 5 : -1;
            taken = qn_threads_share(SHARED, threads[t], front, back, &s);
            for (k = 0; k < s.front_taken; k++)
                in_order &= s.front_order[k] == k;
            CHECK(in_order && taken == s.front_taken, "qn_threads_share: the front's in order");
            for (k = 0; k < SHARED; k++)
                split &= s.by[k] == (k < taken ? 1 : fail && threads[t] < 2 ? 0 : 2);
            CHECK(split, "qn_threads_share: pieces before the count by front, after it by back");
            CHECK(!fail || taken <= 6, "qn_threads_share: the front stops at its failure");
            if (threads[t] < 2)
                CHECK(taken == (fail ? 6 : SHARED), "qn_threads_share: on one thread, front alone");
        }
}

/* ---- the rows: every byte kept through growth (into a mapping on Linux) and fit ---- */

static int rows_hold(const rows *r, long long first, size_t cells)
{
    size_t i;
    long long v;
    if (r->n != 8 * cells || r->cap < r->n)
        return 0;
    for (i = 0; i < cells; i++) {
        memcpy(&v, r->p + 8 * i, 8);
        if (v != first + (long long)i)
            return 0;
    }
    return 1;
}

static int rows_fill(rows *r, long long first, size_t cells)
{
    size_t i;
    for (i = 0; i < cells; i++)
        if (!rows_put_int(r, first + (long long)i))
            return 0;
    return 1;
}

static void test_rows(void)
{
    /* empty, smaller than the first growth, across many doublings (past 4 MB) */
    static const size_t sizes[] = {0, 10, 1u << 20};
    size_t k;
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        rows r;
        memset(&r, 0, sizeof r);
        CHECK(rows_fill(&r, 7, sizes[k]) && rows_hold(&r, 7, sizes[k]), "rows: every cell put");
        CHECK(rows_fit(&r) && rows_hold(&r, 7, sizes[k]) && r.cap >= 1, "rows: kept by rows_fit");
        CHECK(r.mapped ? r.cap - r.n < 1u << 16 : r.cap == (r.n ? r.n : 1),
              "rows: rows_fit leaves less than a page spare");
        CHECK(rows_fill(&r, 7 + (long long)sizes[k], 3) && rows_hold(&r, 7, sizes[k] + 3),
              "rows: growth after rows_fit");
        rows_free(&r);
    }
}

typedef struct {
    rows r[PIECES_MAX + 1];
    size_t piece;
    int ok[PIECES_MAX + 1];
} rows_job;

static void fill_piece(void *ctx, size_t begin, size_t end)
{
    rows_job *j = ctx;
    const size_t k = begin / j->piece;
    memset(&j->r[k], 0, sizeof j->r[k]);
    j->ok[k] = rows_fill(&j->r[k], (long long)begin, end - begin) &&
               rows_fit(&j->r[k]) && rows_hold(&j->r[k], (long long)begin, end - begin);
}

/* rows of their own on each thread, as the pieces of a parallel parse */
static void test_rows_on_threads(void)
{
    static rows_job j;
    const size_t n = 4 * (size_t)(640 * 1024); /* 5 MB of cells a thread: a mapping on Linux */
    size_t k;
    int ok = 1;
    qn_threads_set(4);
    j.piece = n / 4;
    qn_parallel_for(n, fill_piece, &j);
    printf("rows of 5 MB: %s\n", j.r[0].mapped ? "a mapping (mremap)" : "realloc");
    for (k = 0; k < 4; k++) {
        ok &= j.ok[k];
        rows_free(&j.r[k]);
    }
    CHECK(ok, "rows: filled on four threads at once, every cell kept");
}

int main(void)
{
    test_count();
    test_parallel_for();
    test_share();
    test_rows();
    test_rows_on_threads();
    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures != 0;
}
