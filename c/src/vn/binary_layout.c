/*
 * binary_layout.c — the layout of binary packets: the groups and field words
 * of a header, the size of every field (the variable-length GNSS fields by
 * their count byte), the length a packet implies, where each field sits, and
 * the name of a layout.
 */
#include "vn_private.h"

#include <string.h>

/*
 * Binary packets (docs/VECTORNAV_PROTOCOL.md §3): sync 0xFA, one or two group
 * bytes (bit 7 = another follows), per group present one little-endian field
 * word (bit 15 = an extension word follows), the fields in group and bit
 * order, and the CRC-16 (most significant byte first) over all after the
 * sync byte, so that the CRC of bytes 1..end is 0. There is no length field:
 * the length follows from the field sizes below, by group (GNSS3 is bit 4 of
 * the second group byte) and field (16 x word + bit, as the SDK numbers
 * them), from the SDK's getStaticBinaryTypeSize, which agrees with UM001 and
 * PL 1.2 where they have the field. 0 marks fields no source settles: such a
 * packet is reported as of unknown layout rather than guessed. VAR marks the
 * GNSS SatInfo and RawMeas fields, sized by their count byte.
 */
#define VAR 255
#define GNSS_SIZES {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, VAR, 0, VAR, 2, 8}
const unsigned char qn_vn_field_size[QN_VN_N_GROUPS][QN_VN_MAX_BIT] = {
    {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8},      /* common */
    {8, 8, 8, 2, 8, 8, 8, 4, 4, 1},                              /* time */
    {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 2, 40},            /* IMU */
    GNSS_SIZES,                                                  /* GNSS1 */
    {2, 12, 16, 36, 12, 12, 12, 12, 12, 12, 28, 24, 12, 4},      /* attitude */
    {2, 24, 24, 12, 12, 12, 12, 12, 12, 4, 4, 68, 64},           /* INS */
    GNSS_SIZES,                                                  /* GNSS2 */
    GNSS_SIZES,                                                  /* GNSS3 */
};

/* The variable-length fields (SDK FaPacketProtocol.cpp,
 * _calculateBinaryMeasurementTypeSize, and FaPacketExtractor::extract): a
 * fixed part whose byte count_at holds the number of entries, then the
 * entries. The SDK refuses more entries than its arrays hold (max). */
static const qn_vn_variable variables[2] = {
    {14, 2, 0, 8, 35},  /* SatInfo: u8 count, u8 reserved; 8 bytes a satellite */
    {16, 12, 10, 28, 55}, /* RawMeas: f64 tow, u16 week, u8 count, u8 reserved; 28 bytes each */
};

const qn_vn_variable *qn_vn_variable_of(int group, int bit)
{
    int k;
    if (group != QN_VN_GROUP_GNSS1 && group != QN_VN_GROUP_GNSS2 && group != QN_VN_GROUP_GNSS3)
        return 0;
    for (k = 0; k < 2; k++)
        if (variables[k].bit == bit)
            return &variables[k];
    return 0;
}

/* The groups and field words of a header: 1 and *h when p[0..held) holds a
 * header of known groups, 0 when more bytes are needed, -1 for groups or
 * extension words no source defines, -2 for a malformed header (no group,
 * a zero word). */
static int parse_header(const unsigned char *p, size_t held, qn_vn_header *h)
{
    size_t at;
    int g, j;
    if (held < 2)
        return 0;
    h->groups = p[1] & 0x7Fu;
    at = 2;
    if (p[1] & 0x80u) {
        if (held < 3)
            return 0;
        if (p[2] & ~0x10u) /* only GNSS3 (bit 4) is defined in the second byte */
            return p[2] == 0 ? -2 : -1;
        h->groups |= 1u << QN_VN_GROUP_GNSS3;
        at = 3;
    }
    if (h->groups == 0)
        return -2;
    for (g = 0; g < QN_VN_N_GROUPS; g++) {
        h->nwords[g] = 0;
        if (!((h->groups >> g) & 1u))
            continue;
        for (j = 0; j < 2; j++) {
            unsigned word;
            if (held < at + 2)
                return 0;
            word = p[at] | (unsigned)p[at + 1] << 8;
            at += 2;
            if (word == 0)
                return -2;
            h->words[g][j] = word;
            h->nwords[g] = j + 1;
            if (!(word & 0x8000u))
                break;
            if (j == 1) /* a third word: no source defines its fields */
                return -1;
        }
    }
    h->length = at;
    return 1;
}

size_t qn_vn_binary_header_length(const unsigned char *packet)
{
    qn_vn_header h;
    return parse_header(packet, (size_t)-1, &h) == 1 ? h.length : 0;
}

int qn_vn_length_is_fixed(const unsigned char *p)
{
    qn_vn_header h;
    int g, j, b;
    if (parse_header(p, (size_t)-1, &h) != 1)
        return 0;
    for (g = 0; g < QN_VN_N_GROUPS; g++)
        for (j = 0; j < h.nwords[g]; j++)
            for (b = 0; b < 15; b++)
                if ((h.words[g][j] >> b) & 1u && qn_vn_field_size[g][16 * j + b] == VAR)
                    return 0;
    return 1;
}

long qn_vn_walk(const unsigned char *p, size_t held, qn_vn_located *out, size_t cap, size_t *nout)
{
    qn_vn_header h;
    size_t length, n = 0;
    int g, j, b, r = parse_header(p, held, &h);
    if (r <= 0)
        return r;
    length = h.length;
    for (g = 0; g < QN_VN_N_GROUPS; g++)
        for (j = 0; j < h.nwords[g]; j++)
            for (b = 0; b < 15; b++) {
                const int bit = 16 * j + b;
                size_t size;
                if (!((h.words[g][j] >> b) & 1u))
                    continue;
                size = qn_vn_field_size[g][bit];
                if (size == 0)
                    return -1;
                if (size == VAR) {
                    const qn_vn_variable *v = qn_vn_variable_of(g, bit);
                    unsigned count;
                    if (held <= length + v->count_at)
                        return 0;
                    count = p[length + v->count_at];
                    if (count > v->max)
                        return -2;
                    size = v->fixed + v->entry * count;
                }
                if (out != 0 && n < cap) {
                    out[n].group = g;
                    out[n].bit = bit;
                    out[n].at = length;
                    out[n].size = size;
                }
                n++;
                length += size;
            }
    if (nout != 0)
        *nout = n;
    return (long)length + 2; /* the CRC */
}

long qn_vn_walk_header(const unsigned char *p, size_t held, int group, int bit, size_t *pos)
{
    qn_vn_located at[QN_VN_MAX_LOCATED];
    size_t n = 0, k;
    long length = qn_vn_walk(p, held, group < 0 ? 0 : at, QN_VN_MAX_LOCATED, &n);
    for (k = 0; length > 0 && group >= 0 && k < n && k < QN_VN_MAX_LOCATED; k++)
        if (at[k].group == group && at[k].bit == bit)
            *pos = at[k].at;
    return length;
}

size_t qn_vn_binary_locate(const unsigned char *packet, size_t n, qn_vn_located *out, size_t cap)
{
    size_t count = 0;
    if (n < 1 || packet[0] != QN_VN_SYNC || qn_vn_walk(packet, n, out, cap, &count) != (long)n)
        return 0;
    return count < cap ? count : cap;
}

const unsigned char *qn_vn_binary_field(const unsigned char *packet, size_t n, int group, int field,
                                        size_t *size)
{
    qn_vn_located at[QN_VN_MAX_LOCATED];
    size_t m = qn_vn_binary_locate(packet, n, at, QN_VN_MAX_LOCATED), k;
    for (k = 0; k < m; k++)
        if (at[k].group == group && at[k].bit == field) {
            *size = at[k].size;
            return packet + at[k].at;
        }
    return 0;
}

static const char *const group_names[QN_VN_N_GROUPS] = {
    "common", "time", "imu", "gnss1", "attitude", "ins", "gnss2", "gnss3",
};

size_t qn_vn_binary_kind(const unsigned char *packet, size_t n, char *out, size_t cap)
{
    static const char hex[] = "0123456789abcdef";
    qn_vn_header h;
    size_t len = 0;
    int g, j, first = 1;
    if (n < 2 || parse_header(packet, n, &h) != 1)
        return 0;
    for (g = 0; g < QN_VN_N_GROUPS; g++) {
        const size_t name = strlen(group_names[g]);
        if (!((h.groups >> g) & 1u))
            continue;
        if (len + 1 + name + 5 * (size_t)h.nwords[g] + 1 > cap)
            return 0;
        if (!first)
            out[len++] = '+';
        first = 0;
        memcpy(out + len, group_names[g], name);
        len += name;
        for (j = 0; j < h.nwords[g]; j++) {
            int d;
            out[len++] = '.';
            for (d = 3; d >= 0; d--)
                out[len++] = hex[(h.words[g][j] >> (4 * d)) & 0xFu];
        }
    }
    out[len] = '\0';
    return len;
}
