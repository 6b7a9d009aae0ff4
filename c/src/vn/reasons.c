/*
 * reasons.c — the table of the reasons a run of bytes is rejected, with the
 * names people read in reports (quatnav.vn.REASONS is made from it).
 */
#include "vn_private.h"

static const qn_vn_code_name reasons[] = {
    {QN_VN_BAD_CHECKSUM, "bad checksum"},
    {QN_VN_NO_CHECKSUM, "checksum off (*XX) not allowed"},
    {QN_VN_MALFORMED, "malformed"},
    {QN_VN_UNKNOWN, "unknown message or register"},
    {QN_VN_FOREIGN, "foreign sentence"},
    {QN_VN_GARBAGE, "garbage"},
    {QN_VN_TRUNCATED, "truncated"},
};
#define N_REASONS (sizeof reasons / sizeof reasons[0])

const qn_vn_code_name *qn_vn_reasons(size_t *n)
{
    *n = N_REASONS;
    return reasons;
}

const char *qn_vn_reason_name(int reason)
{
    return qn_vn_name_of(reasons, N_REASONS, reason);
}
