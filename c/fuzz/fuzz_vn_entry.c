/*
 * fuzz_vn_entry.c — libFuzzer target: the input's bytes, as they come, into
 * each C entry point that takes bytes from outside besides the stream
 * (fuzz_vn.c): the number parsers against the C library's (in the "C"
 * locale, which a libFuzzer binary keeps), qn_vn_parse_ascii (an accepted
 * message re-parsed from a copy, against its table), and the binary
 * look-ups: qn_vn_binary_kind, locate, field, decode and entries on a packet
 * of any bytes, which agree with each other and tile what they accept.
 */
#include "fuzz_vn_checks.h"

#include "../src/vn/vn_private.h"

#include <errno.h>
#include <float.h>
#include <math.h>

static char text[4096 + 2];

static int close_to(double a, double b)
{
    return a == b || fabs(a - b) <= 8 * DBL_EPSILON * fabs(b) || fabs(a - b) < DBL_MIN;
}

/* whether s[0..n) is [+-]digits[.digits][(e|E)[+-]digits], digits around
 * the dot on at least one side */
static int is_decimal(const char *s, size_t n)
{
    size_t i = 0, digits = 0, e = 0;
    if (i < n && (s[i] == '+' || s[i] == '-'))
        i++;
    for (; i < n && s[i] >= '0' && s[i] <= '9'; i++)
        digits++;
    if (i < n && s[i] == '.')
        for (i++; i < n && s[i] >= '0' && s[i] <= '9'; i++)
            digits++;
    if (digits == 0)
        return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-'))
            i++;
        for (; i < n && s[i] >= '0' && s[i] <= '9'; i++)
            e++;
        if (e == 0)
            return 0;
    }
    return i == n;
}

/* text[0..n) (NUL after it) through the number parsers */
static void check_numbers(size_t n)
{
    double d, fast;
    unsigned long h;
    size_t i, hex = 0, dec = 0;
    const char *q;
    for (i = 0; i < n; i++) {
        const char c = text[i];
        dec += c >= '0' && c <= '9';
        hex += (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
    }
    if (qn_vn_parse_hex(text, n, &h) != (n >= 1 && n <= 8 && hex == n) ||
        (hex == n && n >= 1 && n <= 8 && h != strtoul(text, NULL, 16)))
        abort();
    if (qn_vn_parse_unsigned(text, n, &d) != (n >= 1 && n <= 15 && dec == n) ||
        (dec == n && n >= 1 && n <= 15 && d != (double)strtoull(text, NULL, 10)))
        abort();
    if (qn_vn_parse_decimal(text, n, &d) != is_decimal(text, n))
        abort();
    if (is_decimal(text, n)) { /* strtod, correctly rounded, within a few ulp */
        const double want = strtod(text, NULL);
        if (!close_to(d, want) && !(isinf(want) && isinf(d) && (want > 0) == (d > 0)) &&
            !(fabs(want) <= DBL_MIN && fabs(d) <= DBL_MIN))
            abort();
    }
    /* the per-field reader stops at the '*' after the text, and agrees */
    text[n] = '*';
    q = qn_vn_parse_number(text, text + n, &fast);
    if (q != NULL &&
        (q < text || q > text + n || !qn_vn_parse_decimal(text, (size_t)(q - text), &d) ||
         (d != fast && !(d != d && fast != fast))))
        abort();
    text[n] = '\0';
}

/* data[0..n) as a binary packet: the look-ups agree */
static void check_binary(const unsigned char *p, size_t n)
{
    qn_vn_located at[QN_VN_MAX_LOCATED];
    char kind[512];
    double values[16];
    size_t nfields, k, m, size;
    const qn_vn_field_info *table = qn_vn_binary_fields(&nfields);
    const size_t len = qn_vn_binary_kind(p, n, kind, sizeof kind);
    if (len != 0 && (strlen(kind) != len || qn_vn_binary_kind(p, n, kind, len) != 0))
        abort();
    m = qn_vn_binary_locate(p, n, at, QN_VN_MAX_LOCATED);
    if (m == 0)
        return;
    if (len == 0)
        abort();
    check_located(p, n); /* the header and fields tile the packet */
    for (k = 0; k < m; k++)
        if (qn_vn_binary_field(p, n, at[k].group, at[k].bit, &size) != p + at[k].at ||
            size != at[k].size)
            abort();
    for (k = 0; k < nfields; k++) {
        const unsigned char *field = qn_vn_binary_field(p, n, table[k].group, table[k].bit, &size);
        if (qn_vn_binary_decode(p, n, k, values) != (field != NULL))
            abort();
        if (field != NULL && table[k].entries != NULL) {
            qn_vn_value entry[16];
            const size_t entries = qn_vn_binary_entries(k, field);
            if (entries > 0)
                qn_vn_binary_entry(k, field, entries - 1, entry);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    qn_vn_ascii msg, again;
    if (size > sizeof text - 2)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    check_numbers(size);
    if (qn_vn_parse_ascii(text, size, QN_VN_ALLOW_NO_CHECKSUM, &msg) == QN_VN_OK) {
        if (qn_vn_parse_ascii((const char *)data, size, QN_VN_ALLOW_NO_CHECKSUM, &again) !=
                QN_VN_OK ||
            msg.n < 0 || msg.n > QN_VN_MAX_FIELDS || msg.reg < 0 || msg.reg > 255)
            abort();
        check_message(&msg, &again);
    }
    check_binary(data, size);
    return 0;
}
