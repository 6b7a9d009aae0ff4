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
 * SDK Registers.hpp). Sorted by header; qn_vn_find_header names each row. */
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

/* three header letters as one number */
#define KEY(a, b, c) ((unsigned long)(a) << 16 | (unsigned long)(b) << 8 | (unsigned long)(c))

/* A switch on the three letters, which the compiler makes a jump table or a
 * search of integers: every line pays the same few comparisons whatever its
 * message, where a search of the table row by row cost the YMR lines of a log
 * a measurable share of their parse. Each case is its row of the table; the
 * tests parse every row by its header. */
const qn_vn_message_info *qn_vn_find_header(const char *s, size_t n)
{
    if (n != 3)
        return 0;
    switch (KEY((unsigned char)s[0], (unsigned char)s[1], (unsigned char)s[2])) {
    case KEY('A', 'C', 'C'):
        return &messages[0];
    case KEY('D', 'T', 'V'):
        return &messages[1];
    case KEY('G', '2', 'E'):
        return &messages[2];
    case KEY('G', '2', 'S'):
        return &messages[3];
    case KEY('G', 'P', 'E'):
        return &messages[4];
    case KEY('G', 'P', 'S'):
        return &messages[5];
    case KEY('G', 'Y', 'R'):
        return &messages[6];
    case KEY('H', 'V', 'E'):
        return &messages[7];
    case KEY('I', 'M', 'U'):
        return &messages[8];
    case KEY('I', 'N', 'E'):
        return &messages[9];
    case KEY('I', 'N', 'S'):
        return &messages[10];
    case KEY('I', 'S', 'E'):
        return &messages[11];
    case KEY('I', 'S', 'L'):
        return &messages[12];
    case KEY('M', 'A', 'G'):
        return &messages[13];
    case KEY('M', 'A', 'R'):
        return &messages[14];
    case KEY('Q', 'M', 'R'):
        return &messages[15];
    case KEY('Q', 'T', 'N'):
        return &messages[16];
    case KEY('Y', 'B', 'A'):
        return &messages[17];
    case KEY('Y', 'I', 'A'):
        return &messages[18];
    case KEY('Y', 'M', 'R'):
        return &messages[19];
    case KEY('Y', 'P', 'R'):
        return &messages[20];
    default:
        return 0;
    }
}

const qn_vn_message_info *qn_vn_find_register(unsigned long reg)
{
    size_t k;
    for (k = 0; k < N_MESSAGES; k++)
        if ((unsigned long)messages[k].reg == reg)
            return &messages[k];
    return 0;
}
