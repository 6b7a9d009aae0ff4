/*
 * binary_writer.c — binary packets written from values, as the sensor sends
 * them (the inverse of binary_values.c, for tests, simulators and tools).
 */
#include "vn_private.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* the bits of v as the wire's float (rounded to nearest) or double */
static unsigned long long to_bits(double v, qn_vn_wire_type type)
{
    const double rounds_to_inf = 0x1.ffffffp127; /* FLT_MAX + half its ulp */
    if (type == QN_VN_F32) {
        /* beyond the float range the conversion would be undefined: infinite */
        const float f = !(fabs(v) >= rounds_to_inf) ? (float)v : v > 0 ? INFINITY : -INFINITY;
        uint32_t u;
        memcpy(&u, &f, sizeof u);
        return u;
    } else {
        uint64_t u;
        memcpy(&u, &v, sizeof u);
        return u;
    }
}

size_t qn_vn_binary_write(const size_t *ks, size_t m, const double *floats,
                          const unsigned long long *integers, unsigned char *out, size_t cap)
{
    size_t nfields;
    const qn_vn_field_info *const binary_fields = qn_vn_binary_fields(&nfields);
    unsigned words[7] = {0};
    size_t j, n, first[QN_VN_N_BINARY_FIELDS], nf = 0, ni = 0;
    int g, b;
    unsigned crc;
    for (j = 0; j < nfields; j++)
        first[j] = (size_t)-1;
    for (j = 0; j < m; j++) { /* where each field's values start in floats[] or integers[] */
        const qn_vn_field_info *f;
        if (ks[j] >= nfields || first[ks[j]] != (size_t)-1)
            return 0;
        f = &binary_fields[ks[j]];
        if (qn_vn_is_integer(f->type)) {
            first[ks[j]] = ni++; /* integer fields hold one value */
            if (f->type != QN_VN_U64 &&
                integers[first[ks[j]]] >> (8 * qn_vn_wire_width[f->type]) != 0)
                return 0;
        } else {
            first[ks[j]] = nf;
            nf += (size_t)f->count;
        }
        words[f->group] |= 1u << f->bit;
    }
    n = 2;
    for (g = 0; g < 7; g++)
        n += words[g] ? 2 : 0;
    for (j = 0; j < m; j++)
        n += qn_vn_field_size[binary_fields[ks[j]].group][binary_fields[ks[j]].bit];
    if (m == 0 || cap < n + 2)
        return 0;
    out[0] = QN_VN_SYNC;
    out[1] = 0;
    n = 2;
    for (g = 0; g < 7; g++) {
        if (!words[g])
            continue;
        out[1] |= (unsigned char)(1u << g);
        out[n++] = (unsigned char)(words[g] & 0xFFu);
        out[n++] = (unsigned char)(words[g] >> 8);
    }
    for (g = 0; g < 7; g++) /* the payload in group and bit order */
        for (b = 0; b < 15; b++) {
            const qn_vn_field_info *f;
            int i, byte, width;
            if (!((words[g] >> b) & 1u))
                continue;
            for (j = 0; binary_fields[j].group != g || binary_fields[j].bit != b; j++)
                ;
            f = &binary_fields[j];
            width = qn_vn_wire_width[f->type];
            for (i = 0; i < f->count; i++) {
                /* the DCM goes by column */
                const size_t at = first[j] + (size_t)(f->count == 9 ? 3 * (i % 3) + i / 3 : i);
                const unsigned long long bits =
                    qn_vn_is_integer(f->type) ? integers[at] : to_bits(floats[at], f->type);
                for (byte = 0; byte < width; byte++)
                    out[n++] = (unsigned char)(bits >> (8 * byte) & 0xFFu);
            }
        }
    crc = qn_vn_crc16(out + 1, n - 1);
    out[n++] = (unsigned char)(crc >> 8); /* most significant byte first */
    out[n++] = (unsigned char)(crc & 0xFFu);
    return n;
}
