/*
 * messages.c — the table of the ASCII messages the parser knows (header,
 * number of values, the register whose read carries the same content), the
 * sensor's replies outside it (errors, register responses) and the look-ups.
 */
#include "vn_private.h"

/* $VNINS: time [s], week, status (hex), yaw, pitch, roll [deg], latitude,
 * longitude [deg], altitude [m], velocity NED [m/s], attitude, position and
 * velocity uncertainty */
static const qn_vn_message_info messages[] = {
    {"YPR", QN_VN_YPR, 3, 8},   {"QTN", QN_VN_QTN, 4, 9}, {"QMR", QN_VN_QMR, 13, 15},
    {"YMR", QN_VN_YMR, 12, 27}, {"MAR", QN_VN_MAR, 9, 0}, {"YBA", QN_VN_YBA, 9, 0},
    {"YIA", QN_VN_YIA, 9, 0},   {"INS", QN_VN_INS, 15, 0},
};
#define N_MESSAGES (sizeof messages / sizeof messages[0])

/* replies, not output: kept out of the table of messages, whose rows are
 * attitude content of a fixed number of values; a register's fields vary
 * with the register (0 here) */
static const qn_vn_message_info replies[] = {
    {"ERR", QN_VN_ERR, 1, 0}, {"RRG", QN_VN_RRG, 0, 0}, {"WRG", QN_VN_WRG, 0, 0}};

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

const qn_vn_message_info *qn_vn_find_header(const char *s, size_t n)
{
    size_t k;
    if (n != 3)
        return 0;
    for (k = 0; k < N_MESSAGES; k++)
        if (s[0] == messages[k].header[0] && s[1] == messages[k].header[1] &&
            s[2] == messages[k].header[2])
            return &messages[k];
    return 0;
}

const qn_vn_message_info *qn_vn_find_register(unsigned long reg)
{
    size_t k;
    for (k = 0; k < N_MESSAGES; k++)
        if (messages[k].reg != 0 && (unsigned long)messages[k].reg == reg)
            return &messages[k];
    return 0;
}
