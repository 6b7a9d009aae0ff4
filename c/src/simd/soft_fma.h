/*
 * soft_fma.h — a b + c rounded once (to nearest, ties to even) in integer
 * arithmetic: qn_soft_fma (double) and qn_soft_fmaf (float), the FMA of the
 * one-lane backend (scalar.h) where the compiler does not target the FMA
 * instruction. The C library's fma() cannot stand in there: MinGW-w64's rounds
 * the product to 64 bits first and its fmaf() is wrong in cancellations; these
 * give a hardware FMA's bits with every C library and compiler. Strict C99:
 * 64-bit integers, the product in 32-bit limbs, no libm, no floating-point
 * environment (the rounding mode is to nearest, as everywhere in the core).
 *
 * Method (the textbook one: Muller et al., Handbook of Floating-Point
 * Arithmetic, 2nd ed. 2018, ch. 7): the exact 106-bit product of the
 * significands and c's significand in 128-bit integers, the smaller aligned
 * to the larger with the bits it loses ORed into its last bit, added or
 * subtracted, then rounded once to the format's precision at its exponent
 * (fewer bits below the normal range). The lost bits so kept round the
 * aligned operand to odd, which leaves the one rounding after the sum exact
 * as long as at least two more bits than the result's are kept (Boldo and
 * Melquiond, "Emulation of a FMA and correctly rounded sums: proved algorithms
 * using rounding to odd", IEEE Trans. Computers 57(4), 2008); here they are
 * 70 or more. The float version rounds the same exact sum to 24 bits, its
 * operands and result held exactly in doubles. Included by scalar.h only
 * where it needs it. Not a public header.
 */
#ifndef QN_SOFT_FMA_H
#define QN_SOFT_FMA_H

#include <stdint.h>
#include <string.h>

#include "payne_hanek.h" /* qn_pow2 */

typedef struct {
    uint64_t hi, lo;
} qn_u128;

/* the number of significant bits of x (0 for 0) */
static inline int qn_bit_length(uint64_t x)
{
    int n = 0, s;
    for (s = 32; s > 0; s >>= 1)
        if (x >> s) {
            x >>= s;
            n += s;
        }
    return n + (int)x;
}

static inline int qn_u128_bit_length(qn_u128 x)
{
    return x.hi ? 64 + qn_bit_length(x.hi) : qn_bit_length(x.lo);
}

/* x >> n, 0 <= n < 128 */
static inline qn_u128 qn_u128_shr(qn_u128 x, int n)
{
    qn_u128 r;
    if (n == 0)
        return x;
    if (n < 64) {
        r.lo = x.lo >> n | x.hi << (64 - n);
        r.hi = x.hi >> n;
    } else {
        r.lo = x.hi >> (n - 64);
        r.hi = 0;
    }
    return r;
}

/* whether the n lowest bits of x are not all zero, n >= 0 */
static inline int qn_u128_low_bits(qn_u128 x, int n)
{
    if (n >= 128)
        return (x.hi | x.lo) != 0;
    if (n >= 64)
        return x.lo != 0 || (n > 64 && x.hi << (128 - n) != 0);
    return n > 0 && x.lo << (64 - n) != 0;
}

/* x >> n with the bits lost ORed into the last one (x rounded to odd), n >= 0 */
static inline qn_u128 qn_u128_shr_sticky(qn_u128 x, int n)
{
    qn_u128 r = {0, 0};
    int lost = qn_u128_low_bits(x, n);
    if (n < 128)
        r = qn_u128_shr(x, n);
    r.lo |= (uint64_t)lost;
    return r;
}

/* the product of two significands below 2^53, exact, from 32-bit limbs */
static inline qn_u128 qn_mul_significands(uint64_t a, uint64_t b)
{
    const uint64_t low = 0xffffffffu;
    uint64_t a0 = a & low, a1 = a >> 32, b0 = b & low, b1 = b >> 32;
    uint64_t p00 = a0 * b0, mid = a1 * b0 + a0 * b1; /* mid < 2^54: a1, b1 < 2^21 */
    qn_u128 r;
    r.lo = p00 + (mid << 32);
    r.hi = a1 * b1 + (mid >> 32) + (r.lo < p00);
    return r;
}

static inline uint64_t qn_double_bits(double x)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    return bits;
}

static inline double qn_double_of_bits(uint64_t bits)
{
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* the biased exponent of a double's bits */
static inline int qn_exponent_field(uint64_t bits)
{
    return (int)(bits >> 52 & 0x7ff);
}

/* a finite nonzero double of these bits as m 2^e, the integer m with its top bit at bit 52 */
static inline uint64_t qn_significand(uint64_t bits, int *e)
{
    uint64_t m = bits & ((UINT64_C(1) << 52) - 1);
    int biased = qn_exponent_field(bits), shift;
    if (biased) {
        *e = biased - 1075;
        return m | UINT64_C(1) << 52;
    }
    shift = 53 - qn_bit_length(m);
    *e = -1074 - shift;
    return m << shift;
}

/* a b + c rounded once to `digits` significand bits, emin the least normal exponent and emax
 * the greatest: (53, -1022, 1023) for double; (24, -126, 127) for float, whose operands and
 * result are then floats held exactly in doubles */
static inline double qn_fma_rounded(double a, double b, double c, int digits, int emin, int emax)
{
    qn_u128 p, x, y, r;
    uint64_t ba = qn_double_bits(a), bb = qn_double_bits(b), bc = qn_double_bits(c), ma, mb, mc, m;
    double v;
    int ea, eb, ec, e, neg, neg_y, lsb, s;
    if (qn_exponent_field(ba) == 0x7ff || qn_exponent_field(bb) == 0x7ff)
        return a * b + c; /* inf or NaN, exact: inf 0 and inf - inf give NaN */
    if (qn_exponent_field(bc) == 0x7ff)
        return c;
    if (a == 0 || b == 0)
        return a * b + c; /* an exact zero product: c, or the sign rule of a sum of zeros */
    if (c == 0)
        return a * b; /* one rounding, which keeps the product's sign when it underflows */
    ma = qn_significand(ba, &ea);
    mb = qn_significand(bb, &eb);
    mc = qn_significand(bc, &ec);
    /* the product's top bit to bit 124 or 125, c's to 124: room for the carry of the sum */
    p = qn_mul_significands(ma, mb);
    p.hi = p.hi << 20 | p.lo >> 44;
    p.lo <<= 20;
    ea += eb - 20;
    y.hi = mc << 8;
    y.lo = 0;
    ec -= 72;
    /* x the operand of the larger exponent (so the larger, but for a tie), with sign neg */
    if (ea >= ec) {
        x = p;
        y = qn_u128_shr_sticky(y, ea - ec);
        e = ea;
        neg = (a < 0) != (b < 0), neg_y = c < 0;
    } else {
        x = y;
        y = qn_u128_shr_sticky(p, ec - ea);
        e = ec;
        neg = c < 0, neg_y = (a < 0) != (b < 0);
    }
    if (neg == neg_y) {
        r.lo = x.lo + y.lo;
        r.hi = x.hi + y.hi + (r.lo < x.lo);
    } else {
        if (x.hi < y.hi || (x.hi == y.hi && x.lo < y.lo)) {
            r = x, x = y, y = r;
            neg = !neg;
        }
        r.lo = x.lo - y.lo;
        r.hi = x.hi - y.hi - (x.lo < y.lo);
    }
    if (r.hi == 0 && r.lo == 0)
        return 0; /* exact cancellation: +0 when rounding to nearest */
    /* the exponent of the result's last bit, and the bits of r below it */
    lsb = e + qn_u128_bit_length(r) - digits;
    if (lsb < emin - digits + 1)
        lsb = emin - digits + 1;
    s = lsb - e;
    if (s <= 0) {
        m = r.lo << -s; /* exact: r has at most `digits` bits */
    } else {
        int half = s <= 128 && (qn_u128_shr(r, s - 1).lo & 1);
        m = s < 128 ? qn_u128_shr(r, s).lo : 0;
        m += half && (qn_u128_low_bits(r, s - 1) || (m & 1));
    }
    if (lsb + qn_bit_length(m) - 1 > emax)
        return qn_double_of_bits((uint64_t)neg << 63 | UINT64_C(0x7ff) << 52); /* +-inf */
    /* m 2^lsb, exact (m <= 2^53); below 2^-1022 in two steps, each exact */
    v = (double)(int64_t)m;
    v = lsb >= -1022 ? v * qn_pow2(lsb) : v * qn_pow2(lsb + 64) * qn_pow2(-64);
    return neg ? -v : v; /* a result rounded to zero keeps its sign */
}

static inline double qn_soft_fma(double a, double b, double c)
{
    return qn_fma_rounded(a, b, c, 53, -1022, 1023);
}

static inline float qn_soft_fmaf(float a, float b, float c)
{
    return (float)qn_fma_rounded(a, b, c, 24, -126, 127);
}

#endif
