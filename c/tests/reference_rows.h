/* reference_rows.h — the rows of a table of tests/reference/data for the C tests
 * ("label in... out..." a line, '#' comments): the first numbers of each row, and
 * whether its label marks a row rounded to float32. */
#ifndef QN_TEST_REFERENCE_ROWS_H
#define QN_TEST_REFERENCE_ROWS_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* The first cols numbers of each row of dir/name.txt into v[row * stride + k] (at most
 * max rows), is32[row] (unless NULL) whether it is a float32 row; the rows read. */
static int read_rows(const char *dir, const char *name, int cols, int stride, double *v,
                     int *is32, int max)
{
    char path[1024], line[8192];
    int n = 0;
    FILE *f;
    snprintf(path, sizeof path, "%s/%s.txt", dir, name);
    f = fopen(path, "r");
    CHECK(f != NULL, path);
    if (f == NULL)
        return 0;
    while (n < max && fgets(line, sizeof line, f)) {
        char *p = strchr(line, ' '), *end;
        int k;
        if (line[0] == '#' || p == NULL)
            continue;
        if (is32 != NULL)
            is32[n] = strncmp(line, "f32_", 4) == 0;
        for (k = 0; k < cols; k++, p = end)
            v[n * stride + k] = strtod(p, &end);
        n++;
    }
    fclose(f);
    CHECK(n > 0, "reference table has rows");
    return n;
}
#endif
