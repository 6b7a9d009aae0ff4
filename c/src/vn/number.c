/*
 * number.c — the numbers of ASCII messages read without the C library (strtod
 * depends on the locale): hex status words and checksums, and decimals of any
 * form (the common ones take the fast path in vn_private.h first), and the
 * integers of fields and trailers.
 */
#include "vn_private.h"

/* value of a hex digit, or -1 */
static int hex_digit(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

int qn_vn_parse_hex(const char *s, size_t n, unsigned long *out)
{
    size_t i;
    unsigned long v = 0;
    if (n == 0 || n > 8)
        return 0;
    for (i = 0; i < n; i++) {
        int d = hex_digit(s[i]);
        if (d < 0)
            return 0;
        v = v * 16 + (unsigned long)d;
    }
    *out = v;
    return 1;
}

int qn_vn_parse_unsigned(const char *s, size_t n, double *out)
{
    size_t i;
    unsigned long long v = 0;
    if (n == 0 || n > 15)
        return 0;
    for (i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9')
            return 0;
        v = v * 10 + (unsigned long long)(s[i] - '0');
    }
    *out = (double)v;
    return 1;
}

/*
 * s[0..n-1] as a decimal number [+-]digits[.digits][(e|E)[+-]digits]. The
 * digits, up to 19 significant ones, make an integer m scaled by powers of
 * ten; when m < 2^53 and the scale is 10^-22..10^22 (VectorNav prints far
 * fewer digits) that is one correctly rounded operation on exact values
 * (Clinger 1990, "How to read floating point numbers accurately", the fast
 * path), otherwise within a few ulp. Returns 0 if s is not such a number.
 */
int qn_vn_parse_decimal(const char *s, size_t n, double *out)
{
    static const double pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    size_t i = 0;
    int negative = 0, digits = 0, significant = 0, exp10 = 0, exp_sign = 1, e = 0;
    unsigned long long m = 0; /* C99 guarantees 64 bits */
    double v;
    if (i < n && (s[i] == '+' || s[i] == '-'))
        negative = s[i++] == '-';
    for (; i < n && s[i] >= '0' && s[i] <= '9'; i++, digits++) {
        if (significant < 19) {
            m = m * 10 + (unsigned long long)(s[i] - '0');
            significant += m != 0;
        } else {
            exp10++; /* digits beyond 19 only scale */
        }
    }
    if (i < n && s[i] == '.') {
        for (i++; i < n && s[i] >= '0' && s[i] <= '9'; i++, digits++) {
            if (significant < 19) {
                m = m * 10 + (unsigned long long)(s[i] - '0');
                significant += m != 0;
                exp10--;
            }
        }
    }
    if (digits == 0)
        return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        int edigits = 0;
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-'))
            exp_sign = s[i++] == '-' ? -1 : 1;
        for (; i < n && s[i] >= '0' && s[i] <= '9'; i++, edigits++)
            if (e < 10000)
                e = e * 10 + (s[i] - '0');
        if (edigits == 0)
            return 0;
        exp10 += exp_sign * e;
    }
    if (i != n)
        return 0;
    v = (double)m;
    if (exp10 < 0) {
        for (; exp10 < -22; exp10 += 22)
            v /= pow10[22];
        v /= pow10[-exp10];
    } else {
        for (; exp10 > 22; exp10 -= 22)
            v *= pow10[22];
        v *= pow10[exp10];
    }
    *out = negative ? -v : v;
    return 1;
}
