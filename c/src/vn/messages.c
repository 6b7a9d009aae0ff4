/*
 * messages.c — the table of the ASCII messages the parser knows (header,
 * number of values, the register whose read carries the same content, which
 * fields are integers), the sensor's replies outside it (errors, register
 * responses) and the look-ups.
 */
#include "vn_private.h"

/* the GNSS solutions: time of week, then week, fix and satellites as integers */
#define GNSS_INTEGERS (1u << 1 | 1u << 2 | 1u << 3)
/* the INS solutions: time of week, then week and the status word in hex */
#define INS_INTEGERS (1u << 1 | 1u << 2)
#define INS_HEX (1u << 2)

/* Every async output type of register 6 (VectorNav Programming Library 1.2
 * AsciiAsync, SDK v0.99 AsyncOutputType) with its field count (SDK
 * _getNumAsciiParameters) and the register of the same content (PL genRead*,
 * SDK Registers.hpp). Sorted by header, for the binary search of
 * qn_vn_find_header; a test checks the order. */
static const qn_vn_message_info messages[] = {
    {"ACC", QN_VN_ACC, 3, 18, 0, 0},
    {"DTV", QN_VN_DTV, 7, 80, 0, 0},
    {"G2E", QN_VN_G2E, 15, 104, GNSS_INTEGERS, 0},
    {"G2S", QN_VN_G2S, 15, 103, GNSS_INTEGERS, 0},
    {"GPE", QN_VN_GPE, 15, 59, GNSS_INTEGERS, 0},
    {"GPS", QN_VN_GPS, 15, 58, GNSS_INTEGERS, 0},
    {"GYR", QN_VN_GYR, 3, 19, 0, 0},
    {"HVE", QN_VN_HVE, 3, 115, 0, 0},
    {"IMU", QN_VN_IMU, 11, 54, 0, 0},
    {"INE", QN_VN_INE, 15, 64, INS_INTEGERS, INS_HEX},
    {"INS", QN_VN_INS, 15, 63, INS_INTEGERS, INS_HEX},
    {"ISE", QN_VN_ISE, 15, 73, 0, 0},
    {"ISL", QN_VN_ISL, 15, 72, 0, 0},
    {"MAG", QN_VN_MAG, 3, 17, 0, 0},
    {"MAR", QN_VN_MAR, 9, 20, 0, 0},
    {"QMR", QN_VN_QMR, 13, 15, 0, 0},
    {"QTN", QN_VN_QTN, 4, 9, 0, 0},
    {"YBA", QN_VN_YBA, 9, 239, 0, 0},
    {"YIA", QN_VN_YIA, 9, 240, 0, 0},
    {"YMR", QN_VN_YMR, 12, 27, 0, 0},
    {"YPR", QN_VN_YPR, 3, 8, 0, 0},
};
#define N_MESSAGES (sizeof messages / sizeof messages[0])

/* replies, not output: kept out of the table of messages, whose rows are
 * content of a fixed number of values; a register's fields vary with the
 * register (0 here) */
static const qn_vn_message_info replies[] = {
    {"ERR", QN_VN_ERR, 1, 0, 0, 0}, {"RRG", QN_VN_RRG, 0, 0, 0, 0}, {"WRG", QN_VN_WRG, 0, 0, 0, 0}};

const qn_vn_message_info *qn_vn_ascii_messages(size_t *n)
{
    *n = N_MESSAGES;
    return messages;
}

static const qn_vn_message_info *find_type(qn_vn_ascii_type type)
{
    size_t k;
    for (k = 0; k < N_MESSAGES; k++)
        if (messages[k].type == type)
            return &messages[k];
    for (k = 0; k < sizeof replies / sizeof replies[0]; k++)
        if (replies[k].type == type)
            return &replies[k];
    return 0;
}

int qn_vn_ascii_fields(qn_vn_ascii_type type)
{
    const qn_vn_message_info *m = find_type(type);
    return m ? m->fields : 0;
}

const char *qn_vn_ascii_header(qn_vn_ascii_type type)
{
    const qn_vn_message_info *m = find_type(type);
    return m ? m->header : 0;
}

/* three header letters as one number, ordered as the strings are */
static unsigned long header_key(const char *s)
{
    return (unsigned long)(unsigned char)s[0] << 16 | (unsigned long)(unsigned char)s[1] << 8 |
           (unsigned long)(unsigned char)s[2];
}

/* a binary search of the sorted table: five comparisons of integers per line,
 * whatever the message */
const qn_vn_message_info *qn_vn_find_header(const char *s, size_t n)
{
    size_t lo = 0, hi = N_MESSAGES;
    unsigned long key;
    if (n != 3)
        return 0;
    key = header_key(s);
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        unsigned long at = header_key(messages[mid].header);
        if (at == key)
            return &messages[mid];
        if (at < key)
            lo = mid + 1;
        else
            hi = mid;
    }
    return 0;
}

const qn_vn_message_info *qn_vn_find_register(unsigned long reg)
{
    size_t k;
    for (k = 0; k < N_MESSAGES; k++)
        if ((unsigned long)messages[k].reg == reg)
            return &messages[k];
    return 0;
}
