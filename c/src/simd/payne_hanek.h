/*
 * payne_hanek.h — the argument reduction of sin and cos for huge arguments
 * (elementary.h: |x| above QN_V_TRIG_MAX, where Cody & Waite's reduction runs
 * out of bits of pi/2), by Payne & Hanek ("Radian reduction for trigonometric
 * functions", SIGNUM Newsletter 18(1), 1983; Muller, "Elementary Functions",
 * ch. 11): x 2/pi is formed exactly in integers from the only bits of 2/pi that
 * matter to it modulo 4, from a table. Written once, for double; the float
 * functions reduce their argument as a double (exactly). Plain C99 integer
 * arithmetic (32-bit words multiplied in uint64_t), so that every target gives
 * the same bits. Included by elementary.h. Not a public header.
 */
#ifndef QN_PAYNE_HANEK_H
#define QN_PAYNE_HANEK_H

#include <stdint.h>
#include <string.h>

/* 2/pi in 40 words of 32 bits after 2 of zeros
 * (tests/reference/two_over_pi.py) */
static const uint32_t qn_two_over_pi[42] = {
    0x00000000, 0x00000000, 0xA2F9836E, 0x4E441529, 0xFC2757D1, 0xF534DDC0,
    0xDB629599, 0x3C439041, 0xFE5163AB, 0xDEBBC561, 0xB7246E3A, 0x424DD2E0,
    0x06492EEA, 0x09D1921C, 0xFE1DEB1C, 0xB129A73E, 0xE88235F5, 0x2EBB4484,
    0xE99C7026, 0xB45F7E41, 0x3991D639, 0x835339F4, 0x9C845F8B, 0xBDF9283B,
    0x1FF897FF, 0xDE05980F, 0xEF2F118B, 0x5A0A6D1F, 0x6D367ECF, 0x27CB09B7,
    0x4F463F66, 0x9E5FEA2D, 0x7527BAC7, 0xEBE5F17B, 0x3D0739F7, 0x8A5292EA,
    0x6BFB5FB1, 0x1F8D5D08, 0x56033046, 0xFC7B6BAB, 0xF0CFBC20, 0x9AF4361D};
/* pi/2 * 2^127, rounded, least significant word first */
static const uint32_t qn_pio2_fixed[4] = {0x80DC1CD1, 0xC4C6628B, 0x2168C234, 0xC90FDAA2};

/* the 32 bits b_p .. b_(p+31) of 2/pi = 0.b_1 b_2 ..., p >= -63 (b_p = 0 for p < 1) */
static uint32_t qn_two_over_pi_bits(int p)
{
    int j = (p + 63) >> 5, sh = (p + 63) & 31;
    return sh ? qn_two_over_pi[j] << sh | qn_two_over_pi[j + 1] >> (32 - sh) : qn_two_over_pi[j];
}

/* out[0 .. na + nb - 1] = a b, numbers of na and nb words, least significant first */
static void qn_mul_words(const uint32_t *a, int na, const uint32_t *b, int nb, uint32_t *out)
{
    int i, j;
    for (i = 0; i < na + nb; i++)
        out[i] = 0;
    for (i = 0; i < na; i++) {
        uint64_t carry = 0;
        for (j = 0; j < nb; j++) {
            /* at most (2^32 - 1)^2 + 2 (2^32 - 1) = 2^64 - 1 */
            uint64_t t = (uint64_t)a[i] * b[j] + out[i + j] + carry;
            out[i + j] = (uint32_t)t;
            carry = t >> 32;
        }
        out[i + nb] = (uint32_t)carry;
    }
}

/* 2^e for -1022 <= e <= 1023, by its bits (no libm: the same on every target) */
static double qn_pow2(int e)
{
    uint64_t bits = (uint64_t)(e + 1023) << 52;
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

/*
 * x = k pi/2 + rh + rl for a finite x with |x| >= 1: returns k modulo 4 with
 * the sign of x (-3 .. 3), and r = rh + rl, |r| <= pi/4, |rl| <= ulp(rh)/2,
 * within 2^-100 |r| (rh is the double nearest r).
 *
 * |x| = m 2^e (m < 2^53 an integer, e >= -52); 2/pi = sum b_i 2^-i. In x 2/pi
 * the bits b_i with i <= e - 2 give multiples of 4, which drop out modulo 4
 * (four quarter turns), so the product is formed from the 256 bits from b_(e-1)
 * on: m W / 2^254 with W that window as an integer, of which the lowest 256
 * bits carry k mod 4 (two bits) and the fraction (254 bits). The bits beyond
 * the window add less than 2^-199 to that fraction, whose size is at least
 * 2^-63 for every double (the double nearest a multiple of pi/2 is
 * 6381956970095103 2^797, 2^-61.5 from it in quarter turns: Muller, ch. 11), so
 * the 128 bits from its leading one are right to 2^-136 relative; their product
 * with pi/2 gives r.
 */
static int qn_reduce_huge(double x, double *rh, double *rl)
{
    uint64_t bits, mant;
    uint32_t m[2], w[8], p[10], u[8], f[4], r[8];
    int e, i, top, lz, shift, k, neg = 0;
    double h, l, s;
    memcpy(&bits, &x, sizeof bits);
    mant = (bits & 0xFFFFFFFFFFFFFull) | 0x10000000000000ull;
    e = (int)(bits >> 52 & 0x7FF) - 1075;
    m[0] = (uint32_t)mant, m[1] = (uint32_t)(mant >> 32);
    for (i = 0; i < 8; i++)
        w[7 - i] = qn_two_over_pi_bits(e - 1 + 32 * i);
    qn_mul_words(m, 2, w, 8, p); /* p[8], p[9]: multiples of 4, dropped */
    /* k = the two integer bits; u = the fraction, 256 bits, rounded to the nearest k */
    k = (int)(p[7] >> 30);
    for (i = 7; i > 0; i--)
        u[i] = p[i] << 2 | p[i - 1] >> 30;
    u[0] = p[0] << 2;
    if (u[7] >> 31) { /* fraction >= 1/2: k + 1, and the fraction 1 - u */
        uint32_t borrow = 1;
        k++;
        neg = 1;
        for (i = 0; i < 8; i++) {
            u[i] = ~u[i] + borrow;
            borrow = borrow && u[i] == 0;
        }
    }
    /* f = the 128 bits from u's leading one, u = f 2^(128 + lz) / 2^256 */
    for (top = 7; top > 4 && u[top] == 0; top--)
        ;
    for (shift = 0; shift < 31 && !(u[top] << shift >> 31); shift++)
        ;
    lz = 32 * (7 - top) + shift;
    for (i = 0; i < 4; i++) {
        f[3 - i] = u[top - i] << shift;
        if (shift)
            f[3 - i] |= u[top - i - 1] >> (32 - shift);
    }
    /* r = f pi/2 / 2^(128 + lz): its top 128 bits (r[4..7], at least 2^126) in two doubles,
     * 53 bits and the next 64 (each conversion exact or rounded once), then Fast2Sum */
    qn_mul_words(f, 4, qn_pio2_fixed, 4, r);
    h = (double)(((uint64_t)r[7] << 32 | r[6]) >> 11) * qn_pow2(-52 - lz);
    l = (double)((uint64_t)(r[6] & 0x7FF) << 53 | (uint64_t)r[5] << 21 | r[4] >> 11) *
        qn_pow2(-116 - lz);
    s = h + l;
    l -= s - h;
    h = s;
    if (neg)
        h = -h, l = -l;
    *rh = x < 0 ? -h : h;
    *rl = x < 0 ? -l : l;
    return x < 0 ? -(k & 3) : k & 3;
}

#endif
