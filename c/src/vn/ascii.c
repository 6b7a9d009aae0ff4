/*
 * ascii.c — one ASCII message parsed: its checksum checked, its header (or
 * register) looked up, its comma-separated values read, the optional
 * trailers of register 30 read; the sensor's replies ($VNERR, register
 * responses without a message of their own) read as such.
 */
#include "vn_private.h"

#include <math.h>

/* Whether the body s[0..n) of a sentence whose checksum verified starts with
 * another talker's header: NMEA's address field (talker and sentence type,
 * "GPGGA", or a proprietary "PGRME"), 2 or more upper-case letters and digits
 * up to the first comma or the end. */
static int is_talker(const char *s, size_t n)
{
    size_t i;
    for (i = 0; i < n && s[i] != ','; i++)
        if (!((s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= '0' && s[i] <= '9')))
            return 0;
    return i >= 2 && s[0] >= 'A' && s[0] <= 'Z';
}

/* The checksum of the sentence text[0..n) with its '*' at star and x the XOR
 * of the bytes between: 2 hex digits (XOR), 4 (CRC-16) or XX (off). */
static qn_vn_status verify(const char *text, size_t n, size_t star, unsigned x, unsigned flags)
{
    unsigned long given;
    if (n - star - 1 == 2 && text[star + 1] == 'X' && text[star + 2] == 'X')
        return flags & QN_VN_ALLOW_NO_CHECKSUM ? QN_VN_OK : QN_VN_NO_CHECKSUM;
    if (!qn_vn_parse_hex(text + star + 1, n - star - 1, &given))
        return QN_VN_MALFORMED;
    if (n - star - 1 == 2)
        return given == x ? QN_VN_OK : QN_VN_BAD_CHECKSUM;
    if (n - star - 1 == 4)
        return given == qn_vn_crc16((const unsigned char *)text + 1, star - 1) ? QN_VN_OK
                                                                                : QN_VN_BAD_CHECKSUM;
    return QN_VN_MALFORMED;
}

/* "$VNERR,<code>": the code, 1 or 2 hex digits (the sensor prints it in hex:
 * "0C" for 12, "FF" for 255), and nothing after it. */
static qn_vn_status parse_error(const char *p, const char *end, qn_vn_ascii *msg)
{
    unsigned long code;
    if (end - p > 2 || !qn_vn_parse_hex(p, (size_t)(end - p), &code))
        return QN_VN_MALFORMED;
    msg->type = QN_VN_ERR;
    msg->reg = 0;
    msg->trailers = 0;
    msg->n = 1;
    msg->v[0] = (double)code;
    return QN_VN_OK;
}

/* The fields p[0..end) of a register response whose register has no message
 * of its own (any field, p == 0 for none): each a decimal number or NaN, as
 * registers also hold text (model, firmware version) the record cannot. */
static qn_vn_status parse_register(const char *p, const char *end, qn_vn_ascii_type type,
                                   unsigned long reg, qn_vn_ascii *msg)
{
    const char *q;
    int k = 0;
    for (; p != 0; p = q == end ? 0 : q + 1) {
        q = qn_vn_field_end(p, end);
        if (k == QN_VN_MAX_FIELDS)
            return QN_VN_MALFORMED;
        if (!qn_vn_parse_decimal(p, (size_t)(q - p), &msg->v[k]))
            msg->v[k] = NAN;
        k++;
    }
    msg->type = type;
    msg->reg = (int)reg;
    msg->n = k;
    msg->trailers = 0;
    return QN_VN_OK;
}

/* A field printed as an integer: hex digits or decimal ones, nothing else. */
static int parse_integer(const char *p, const char *q, int hex, double *out)
{
    unsigned long h;
    if (!hex)
        return qn_vn_parse_unsigned(p, (size_t)(q - p), out);
    if (!qn_vn_parse_hex(p, (size_t)(q - p), &h))
        return 0;
    *out = (double)h;
    return 1;
}

/* The optional trailers of register 30 in p[0..end), after the fields (msg's
 * trailers cleared before): ",S" +
 * 4 hex digits of status, then ",T" + a decimal count or time, each at most
 * once and in that order (the status first when both are on). */
static qn_vn_status parse_trailers(const char *p, const char *end, qn_vn_ascii *msg)
{
    const char *q;
    unsigned long h;
    for (; p != end; p = q) {
        size_t len;
        p++; /* the comma */
        q = qn_vn_field_end(p, end);
        len = (size_t)(q - p);
        if (msg->trailers == 0 && len == 5 && p[0] == 'S' && qn_vn_parse_hex(p + 1, 4, &h)) {
            msg->status = (unsigned)h;
            msg->trailers = QN_VN_TRAILER_STATUS;
        } else if (!(msg->trailers & QN_VN_TRAILER_COUNT) && len >= 2 && p[0] == 'T' &&
                   qn_vn_parse_unsigned(p + 1, len - 1, &msg->count)) {
            msg->trailers |= QN_VN_TRAILER_COUNT;
        } else {
            return QN_VN_MALFORMED;
        }
    }
    return QN_VN_OK;
}

/* The header and fields of a VectorNav sentence whose checksum verified. */
static qn_vn_status parse_fields(const char *text, size_t star, qn_vn_ascii *msg)
{
    const qn_vn_message_info *spec;
    const char *p, *q, *const end = text + star;
    size_t i;
    unsigned long reg = 0;
    unsigned integers;
    int is_register, is_write, k;
    /* the header ends at the first comma */
    for (i = 3; i < star && text[i] != ','; i++)
        ;
    if (i == star)
        return QN_VN_MALFORMED;
    if (i - 3 == 3 && text[3] == 'E' && text[4] == 'R' && text[5] == 'R')
        return parse_error(text + i + 1, end, msg);
    is_write = i - 3 == 3 && text[3] == 'W' && text[4] == 'R' && text[5] == 'G';
    is_register = is_write || (i - 3 == 3 && text[3] == 'R' && text[4] == 'R' && text[5] == 'G');
    spec = is_register ? 0 : qn_vn_find_header(text + 3, i - 3);
    if (!is_register && spec == 0)
        return QN_VN_UNKNOWN;
    /* the fields, split on commas (their widths differ between firmware versions) */
    p = text + i + 1;
    if (is_register) {
        double v;
        q = qn_vn_field_end(p, end);
        if (!qn_vn_parse_decimal(p, (size_t)(q - p), &v) || v < 0 || v > 255 || v != (int)v)
            return QN_VN_MALFORMED;
        reg = (unsigned long)v;
        /* a write reply echoes what was written: never a measurement */
        spec = is_write ? 0 : qn_vn_find_register(reg);
        if (spec == 0)
            return parse_register(q == end ? 0 : q + 1, end, is_write ? QN_VN_WRG : QN_VN_RRG,
                                  reg, msg);
        if (q == end)
            return QN_VN_MALFORMED;
        p = q + 1;
    }
    integers = spec->integers;
    for (k = 0;; p = q + 1) {
        if (integers >> k & 1u) {
            q = qn_vn_field_end(p, end);
            if (!parse_integer(p, q, (int)(spec->hex >> k & 1u), &msg->v[k]))
                return QN_VN_MALFORMED;
        } else {
            q = qn_vn_parse_number(p, end, &msg->v[k]);
            if (q == 0 || (q != end && *q != ','))
                return QN_VN_MALFORMED;
        }
        if (++k == spec->fields)
            break;
        if (q == end)
            return QN_VN_MALFORMED; /* too few values */
    }
    msg->trailers = 0;
    if (q != end && parse_trailers(q, end, msg) != QN_VN_OK)
        return QN_VN_MALFORMED;
    msg->n = spec->fields;
    msg->type = spec->type;
    msg->reg = (int)reg;
    return QN_VN_OK;
}

/* The checksum first, for any talker: a well-formed one that does not match
 * says the bytes were damaged, whatever else is wrong with them; then whose
 * sentence it is. */
qn_vn_status qn_vn_parse_line(const char *text, size_t n, size_t star, unsigned x, unsigned flags,
                               qn_vn_ascii *msg)
{
    qn_vn_status status;
    if (n == 0 || text[0] != '$' || star == n)
        return QN_VN_MALFORMED;
    status = verify(text, n, star, x, flags);
    if (status != QN_VN_OK)
        return status;
    if (star < 3 || text[1] != 'V' || text[2] != 'N')
        return is_talker(text + 1, star - 1) ? QN_VN_FOREIGN : QN_VN_MALFORMED;
    return parse_fields(text, star, msg);
}

qn_vn_status qn_vn_parse_ascii(const char *text, size_t n, unsigned flags, qn_vn_ascii *msg)
{
    size_t star;
    unsigned x;
    if (n == 0 || text[0] != '$' || qn_vn_scan_line((const unsigned char *)text, n, &star, &x) != n)
        return QN_VN_MALFORMED;
    return qn_vn_parse_line(text, n, star, x, flags, msg);
}
