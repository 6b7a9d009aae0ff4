/*
 * binary_layout.c — the layout of binary packets: the size of every field,
 * the length a packet's header implies, and where a field sits in a packet.
 */
#include "vn_private.h"

/*
 * Binary packets (docs/VECTORNAV_PROTOCOL.md §3): sync 0xFA, a group byte, one
 * little-endian field word per group present, the fields in group and bit
 * order, and the CRC-16 (most significant byte first) over all after the sync
 * byte, so that the CRC of bytes 1..end is 0. There is no length field: the
 * length follows from the field sizes below (bits 0-14 of each group's word).
 * 0 marks fields whose size no source settles (unnamed, contested or of
 * variable length) and the extension bits: such a packet is reported as of
 * unknown layout rather than guessed.
 */
const unsigned char qn_vn_field_size[7][15] = {
    {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8},   /* common */
    {8, 8, 8, 2, 8, 8, 8, 4, 4, 1, 0, 0, 0, 0, 0},            /* time */
    {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 2, 0, 0, 0},    /* IMU */
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, 0},      /* GNSS1 */
    {2, 12, 16, 36, 12, 12, 12, 12, 12, 0, 0, 0, 0, 0, 0},    /* attitude */
    {2, 24, 24, 12, 12, 12, 12, 12, 12, 4, 4, 0, 0, 0, 0},    /* INS */
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, 0},      /* GNSS2 */
};

size_t qn_vn_binary_header_length(const unsigned char *packet)
{
    size_t words = 0;
    int g;
    for (g = 0; g < 7; g++)
        words += (packet[1] >> g) & 1u;
    return 2 + 2 * words;
}

long qn_vn_walk_header(const unsigned char *p, size_t held, int group, int bit, size_t *pos)
{
    size_t k = 0;
    unsigned groups;
    long length;
    int g, b;
    if (held < 2)
        return 0;
    groups = p[1];
    if (groups == 0)
        return -2;
    if (groups & 0x80u) /* a second group byte */
        return -1;
    if (held < qn_vn_binary_header_length(p))
        return 0;
    length = (long)qn_vn_binary_header_length(p);
    for (g = 0; g < 7; g++) {
        unsigned word;
        if (!((groups >> g) & 1u))
            continue;
        word = p[2 + 2 * k] | (unsigned)p[3 + 2 * k] << 8;
        k++;
        if (word == 0)
            return -2;
        if (word & 0x8000u) /* an extension word */
            return -1;
        for (b = 0; word >> b; b++) { /* up to the highest field selected */
            if (!((word >> b) & 1u))
                continue;
            if (qn_vn_field_size[g][b] == 0)
                return -1;
            if (g == group && b == bit)
                *pos = (size_t)length;
            length += qn_vn_field_size[g][b];
        }
    }
    return length + 2; /* the CRC */
}

const unsigned char *qn_vn_binary_field(const unsigned char *packet, size_t n, int group, int field,
                                        size_t *size)
{
    size_t pos = 0;
    if (n < 1 || packet[0] != QN_VN_SYNC || group < 0 || group > 6 || field < 0 || field > 14 ||
        qn_vn_walk_header(packet, n, group, field, &pos) != (long)n || pos == 0)
        return 0;
    *size = qn_vn_field_size[group][field];
    return packet + pos;
}
