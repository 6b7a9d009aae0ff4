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

/* whether v, given as a u64 (signed values as two's complement), fits type */
static int fits(unsigned long long v, qn_vn_wire_type type)
{
    const int bits = 8 * qn_vn_wire_bytes(type);
    if (type == QN_VN_U64)
        return 1;
    if (type == QN_VN_I8 || type == QN_VN_I16) { /* v + 2^(bits-1) below 2^bits */
        return ((v + (1ull << (bits - 1))) >> bits) == 0;
    }
    return v >> bits == 0;
}

/* the values types[0..count) (or count of type) at out, taken from
 * floats[*nf..] and integers[*ni..]; the bytes written, 0 if an integer does
 * not fit */
static size_t put_values(const qn_vn_wire_type *types, qn_vn_wire_type type, int count,
                         const double *floats, size_t *nf, const unsigned long long *integers,
                         size_t *ni, const int *order, unsigned char *out)
{
    size_t n = 0;
    int j, byte, fi = 0; /* fi: the float values so far */
    for (j = 0; j < count; j++) {
        const qn_vn_wire_type t = types ? types[j] : type;
        const int width = qn_vn_wire_bytes(t);
        unsigned long long bits;
        if (qn_vn_is_integer(t)) {
            bits = integers[(*ni)++];
            if (!fits(bits, t))
                return 0;
        } else {
            bits = to_bits(floats[*nf + (size_t)(order ? order[fi] : fi)], t);
            fi++;
        }
        for (byte = 0; byte < width; byte++)
            out[n++] = (unsigned char)(bits >> (8 * byte) & 0xFFu);
    }
    *nf += (size_t)fi;
    return n;
}

/* the DCM's values in wire order (by column) from its row-major values */
static const int by_column[9] = {0, 3, 6, 1, 4, 7, 2, 5, 8};

size_t qn_vn_binary_write(const size_t *ks, size_t m, const double *floats,
                          const unsigned long long *integers, unsigned char *out, size_t cap)
{
    size_t nfields;
    const qn_vn_field_info *const fields = qn_vn_binary_fields(&nfields);
    unsigned words[QN_VN_N_GROUPS][2] = {{0}};
    size_t j, n, nf = 0, ni = 0, fl[QN_VN_N_BINARY_FIELDS], in[QN_VN_N_BINARY_FIELDS];
    int g, w, b;
    unsigned crc;
    for (j = 0; j < nfields; j++)
        fl[j] = (size_t)-1;
    for (j = 0; j < m; j++) { /* where each field's values start in floats[] and integers[] */
        const qn_vn_field_info *f;
        int v;
        if (ks[j] >= nfields || fl[ks[j]] != (size_t)-1)
            return 0;
        f = &fields[ks[j]];
        fl[ks[j]] = nf;
        in[ks[j]] = ni;
        for (v = 0; v < f->count; v++)
            qn_vn_is_integer(qn_vn_value_type(f, v)) ? ni++ : nf++;
        if (f->entries) { /* the entries' values follow, as many as the count value says */
            size_t at = in[ks[j]];
            unsigned long long count;
            for (v = 0; v < f->entries->count_value; v++)
                at += qn_vn_is_integer(qn_vn_value_type(f, v));
            count = integers[at];
            if (count > qn_vn_variable_of(f->group, f->bit)->max)
                return 0;
            for (v = 0; v < f->entries->count; v++)
                qn_vn_is_integer(f->entries->types[v]) ? (ni += count) : (nf += count);
        }
        words[f->group][f->bit / 16] |= 1u << (f->bit % 16);
    }
    if (m == 0 || cap < 3)
        return 0;
    out[0] = QN_VN_SYNC;
    out[1] = 0;
    n = 2;
    if (words[QN_VN_GROUP_GNSS3][0] | words[QN_VN_GROUP_GNSS3][1]) {
        out[1] = 0x80u;
        out[n++] = 0x10u;
    }
    for (g = 0; g < QN_VN_N_GROUPS; g++) {
        if (words[g][1])
            words[g][0] |= 0x8000u;
        if (!words[g][0])
            continue;
        if (g < QN_VN_GROUP_GNSS3)
            out[1] |= (unsigned char)(1u << g);
        for (w = 0; w < 1 + (words[g][1] != 0); w++) {
            if (n + 2 > cap)
                return 0;
            out[n++] = (unsigned char)(words[g][w] & 0xFFu);
            out[n++] = (unsigned char)(words[g][w] >> 8);
        }
    }
    for (g = 0; g < QN_VN_N_GROUPS; g++) /* the payload in group and field order */
        for (b = 0; b < QN_VN_MAX_BIT; b++) {
            const qn_vn_field_info *f;
            const qn_vn_variable *var;
            size_t k, size, put, fnext, inext;
            if (b == 15 || !((words[g][b / 16] >> (b % 16)) & 1u))
                continue;
            k = (size_t)qn_vn_binary_index(g, b);
            f = &fields[k];
            var = qn_vn_variable_of(g, b);
            size = var ? var->fixed : qn_vn_field_size[g][b];
            if (n + size + 2 > cap)
                return 0;
            fnext = fl[k];
            inext = in[k];
            memset(out + n, 0, size);
            put = put_values(f->types, f->type, f->count, floats, &fnext, integers, &inext,
                             f->count == 9 ? by_column : 0, out + n);
            if (put == 0)
                return 0;
            n += size;
            if (var) {
                const size_t count = out[n - size + var->count_at];
                size_t e;
                if (n + count * var->entry + 2 > cap)
                    return 0;
                for (e = 0; e < count; e++, n += var->entry)
                    if (put_values(f->entries->types, QN_VN_U8, f->entries->count, floats, &fnext,
                                   integers, &inext, 0, out + n) != var->entry)
                        return 0;
            }
        }
    crc = qn_vn_crc16(out + 1, n - 1);
    out[n++] = (unsigned char)(crc >> 8); /* most significant byte first */
    out[n++] = (unsigned char)(crc & 0xFFu);
    return n;
}
