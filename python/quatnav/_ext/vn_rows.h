/*
 * vn_rows.h — growable buffers of 8-byte cells (doubles and 64-bit integers)
 * that a parse fills without the GIL and numpy then owns without a copy
 * (vn_rows.c; handed over by rows_take of vn_records.c). Plain C, no Python:
 * the extension's one memory layer, built and tested in C alone. Appending is
 * inline: it runs for every record.
 */
#ifndef QUATNAV_VN_ROWS_H
#define QUATNAV_VN_ROWS_H
#include <stddef.h>
#include <string.h>

typedef struct {
    unsigned char *p;
    size_t n, cap; /* bytes */
    int mapped;    /* p is a mapping of cap bytes (Linux, large buffers) */
} rows;

/* r's capacity doubled as often as needed for `bytes` more; 0 when out of memory */
int rows_grow_for(rows *r, size_t bytes);

/* room in r for `bytes` more; 0 when out of memory */
static inline int rows_room(rows *r, size_t bytes)
{
    return r->n + bytes <= r->cap || rows_grow_for(r, bytes);
}

/* k cells appended; 0 when out of memory */
static inline int rows_put(rows *r, const void *cells, size_t k)
{
    if (!rows_room(r, 8 * k))
        return 0;
    memcpy(r->p + r->n, cells, 8 * k);
    r->n += 8 * k;
    return 1;
}

static inline int rows_put_int(rows *r, long long v)
{
    return rows_put(r, &v, 1);
}

/* r's capacity cut to about its n bytes (a page at most more, and never
 * below one byte), its bytes kept; 0 when out of memory (r is kept as it was) */
int rows_fit(rows *r);

/* r's memory returned (r's fields are left as they were) */
void rows_free(rows *r);
#endif
