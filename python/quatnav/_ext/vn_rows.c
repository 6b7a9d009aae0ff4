/*
 * vn_rows.c — the row buffers of vn_rows.h: 8-byte cells in the layout of
 * the structured arrays quatnav.vn returns, handed to numpy without a copy.
 *
 * They grow with realloc, everywhere. On Linux, from MAPPED_ROWS bytes on,
 * they get a mapping of their own instead, for speed alone (the bytes are the
 * same): mremap grows it without moving a byte (glibc's realloc copies: once
 * a large buffer has been freed it keeps buffers up to 32 MB in the heap),
 * and it is asked for transparent huge pages as numpy asks for its arrays of
 * 4 MB and more (numpy/_core/src/multiarray/alloc.c): fresh pages then fault
 * in 2 MB at a time instead of 4 kB, and first writes to the rows are a large
 * part of a parse. Elsewhere (Windows, macOS) there is no mremap to grow a
 * block in place, and realloc is the whole story.
 */
#if defined(__linux__) && !defined(_GNU_SOURCE)
#define _GNU_SOURCE /* mremap */
#endif
#include "vn_rows.h"

#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#include <unistd.h>
#endif

/* not under ThreadSanitizer, which does not follow mremap (google/sanitizers#1099): a
 * mapping that moved leaves its old pages' history behind, reported as races */
#if defined(__SANITIZE_THREAD__) /* gcc */
#define UNDER_TSAN
#elif defined(__has_feature) /* clang */
#if __has_feature(thread_sanitizer)
#define UNDER_TSAN
#endif
#endif
#if defined(__linux__) && defined(MREMAP_MAYMOVE) && !defined(UNDER_TSAN)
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
            free(r->p);
        }
        r->p = p;
        r->cap = cap;
        r->mapped = 1;
        return 1;
    }
#endif
    p = realloc(r->p, cap);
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
    free(r->p);
}

int rows_fit(rows *r)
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
    p = realloc(r->p, r->n ? r->n : 1);
    if (p == NULL)
        return 0;
    r->p = p;
    r->cap = r->n ? r->n : 1;
    return 1;
}
