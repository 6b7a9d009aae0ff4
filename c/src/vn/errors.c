/*
 * errors.c — the table of the error codes a sensor sends in $VNERR, with
 * their meanings for people (quatnav.vn.ERROR_CODES is made from it).
 *
 * The codes and what they mean are those VectorNav's Programming Library
 * lists for a sensor's errors (PL 1.2.0.0, include/vn/types.h, enumeration
 * SensorError; the VN-100/VN-200/VN-300 manuals' $VNERR replies carry them,
 * UM004 p.37), restated here in our words; docs/VECTORNAV_PROTOCOL.md §2.1
 * has the table with the sources.
 */
#include "vn_private.h"

static const qn_vn_code_name errors[] = {
    {1, "hard fault"},              /* a processor fault; the sensor restarts */
    {2, "serial buffer overflow"},  /* commands came in faster than it reads them */
    {3, "invalid checksum"},        /* of the command it received */
    {4, "invalid command"},         /* a command header it does not know */
    {5, "not enough parameters"},   /* in the command */
    {6, "too many parameters"},     /* in the command */
    {7, "invalid parameter"},       /* a value out of its allowed range */
    {8, "invalid register"},        /* no register of that id */
    {9, "unauthorized access"},     /* e.g. a write to a read-only register */
    {10, "watchdog reset"},         /* the watchdog restarted the sensor */
    {11, "output buffer overflow"}, /* more output than the port could send */
    {12, "insufficient baud rate"}, /* too low for the output configured */
    {255, "error buffer overflow"}, /* more errors than it could queue */
};
#define N_ERRORS (sizeof errors / sizeof errors[0])

const qn_vn_code_name *qn_vn_errors(size_t *n)
{
    *n = N_ERRORS;
    return errors;
}

const char *qn_vn_error_meaning(int code)
{
    return qn_vn_name_of(errors, N_ERRORS, code);
}
