/*
 * elementary.h — atan2, sin and cos of each lane, written once over the
 * vector operations of a backend (V_*, M_*: lanes of QN_REAL and masks over
 * them) and included by every backend for each precision: the one-lane
 * backend (scalar.h), whose functions the single-value formulas call, and the
 * vector ones (avx2.h, avx512.h, neon.h), whose kernels (kernels.h) call them
 * in the batch functions. One text, so that a value and a batch give the same
 * bits: an FMA lane and C99's fma() both round once. Not a public header.
 *
 * Minimax polynomials fitted by tests/reference/minimax.py (Remez exchange in
 * mpmath, then rounded to the working precision); the error of each rounded
 * polynomial, relative to the function, is printed there and is below 0.05
 * ulp (double) and 0.07 ulp (float). c/tests/simd/test_elementary.c measures the
 * functions against mpmath (tests/reference/data/atan2.txt, sincos.txt) and
 * long double over their whole ranges and holds them to 1 ulp.
 */

#include "payne_hanek.h"

#define QN_VC(c) V_SET(QN_C(c))

#if QN_IS_FLOAT
/* atan(r) = r + r^3 P(r^2) for |r| <= 7/16 */
static const float QN_V(atan_poly)[] = {-0.333333045f, 0.199977383f, -0.142295823f, 0.104908057f,
                                        -0.0581909865f};
/* sin(r) = r + r^3 P(r^2), cos(r) = 1 - r^2/2 + r^4 P(r^2) for |r| <= pi/4 */
static const float QN_V(sin_poly)[] = {-0.166666552f, 0.0083321603f, -0.000195152825f};
static const float QN_V(cos_poly)[] = {0.0416666456f, -0.00138873165f, 2.44331568e-05f};
/* pi/2 as a sum of four floats, each the rounded rest (mpmath) */
#define QN_V_PIO2_1 1.5707963705062866f
#define QN_V_PIO2_2 (-4.371138828673793e-08f)
#define QN_V_PIO2_3 (-1.7151245100058819e-15f)
#define QN_V_PIO2_4 1.056299898220315e-23f
#define QN_V_TRIG_MAX 65536.0f /* beyond, Payne & Hanek's reduction */
#define QN_V_TINY 0x1p-100f /* atan2: inputs below are scaled by QN_V_UNTINY */
#define QN_V_UNTINY 0x1p+50f
#else
static const double QN_V(atan_poly)[] = {
    -0.33333333333332921,  0.19999999999873674,  -0.14285714272261657, 0.11111110395070896,
    -0.09090886875768929,  0.076918722440290924, -0.066610341582825985, 0.058333242279897141,
    -0.049759160285117454, 0.036510327262113798, -0.016265572383899755};
static const double QN_V(sin_poly)[] = {-0.1666666666666663,     0.0083333333333221182,
                                        -0.00019841269829589449, 2.7557313621353379e-06,
                                        -2.5050747757609362e-08, 1.5896229843100466e-10};
static const double QN_V(cos_poly)[] = {0.041666666666666595,   -0.0013888888888873056,
                                        2.4801587288851612e-05,  -2.7557314179269328e-07,
                                        2.0875700838154521e-09,  -1.1358536318705827e-11};
/* pi/2 as a sum of three doubles, each the rounded rest (mpmath) */
#define QN_V_PIO2_1 1.5707963267948966
#define QN_V_PIO2_2 6.123233995736766e-17
#define QN_V_PIO2_3 (-1.4973849048591698e-33)
#define QN_V_TRIG_MAX 1048576.0 /* beyond, Payne & Hanek's reduction */
#define QN_V_TINY 0x1p-960 /* atan2: inputs below are scaled by QN_V_UNTINY */
#define QN_V_UNTINY 0x1p+100
#endif
#define QN_V_COUNT(a) (sizeof(a) / sizeof((a)[0]))
/* Head (the double nearest, rounded to the working precision) and tail (the rest, from
 * mpmath at 50 digits, rounded once) of pi/2, atan(1/2) and atan(1): the tail takes what
 * the head's rounding lost, so that head + tail carries twice the working precision (pi
 * is twice pi/2's, exactly) */
#define QN_V_CHEAD(h) QN_C(h)
#define QN_V_CTAIL(h, l) QN_C((h) - (double)QN_C(h) + (l))
#define QN_V_PIO2_H 1.5707963267948966
#define QN_V_PIO2_T QN_V_CTAIL(1.5707963267948966, 6.123233995736766e-17)
#define QN_V_ATAN_HALF_H QN_V_CHEAD(0.4636476090008061)
#define QN_V_ATAN_HALF_T QN_V_CTAIL(0.4636476090008061, 2.2698777452961687e-17)
#define QN_V_ATAN_ONE_H QN_V_CHEAD(0.7853981633974483)
#define QN_V_ATAN_ONE_T QN_V_CTAIL(0.7853981633974483, 3.061616997868383e-17)

/* p[0] + z p[1] + ... by Horner's rule, one FMA a term */
QN_VFN VR QN_V(horner)(const QN_REAL *p, int n, VR z)
{
    VR acc = V_SET(p[n - 1]);
    int i;
    for (i = n - 2; i >= 0; i--)
        acc = V_FMA(acc, z, V_SET(p[i]));
    return acc;
}

/*
 * atan2(y, x) in each lane, by the table-driven reduction of Gal & Bachelis
 * 1991 ("An accurate elementary mathematical library for the IEEE floating
 * point standard", ACM TOMS 17(1)) with a three-entry table: t = num/den in
 * [0, 1] (the smaller of |x|, |y| over the larger) is reduced with c = 0, 1/2
 * or 1 (t below 7/16, below 11/16, above: the breakpoints of Cody & Waite,
 * "Software Manual for the Elementary Functions", 1980, ch. 11) to
 * u = (num - c den)/(den + c num), |u| <= 7/16, where the numerator is exact
 * (Sterbenz); atan(t) = atan(c) + atan(u), with atan(c) in head and tail, and
 * the quadrants pi/2 + r, pi - r, pi/2 - r. u is carried to twice the working
 * precision and the large terms are added exactly, so that the result is
 * rounded once. C99's signed zeros and infinities; a NaN input gives a NaN.
 *
 * atan2_known is the same function for a caller that knows more of its
 * operands (QN_V_X_POSITIVE, QN_V_BOUNDED below, or'ed; a constant, so that
 * the compiler leaves out the work it makes moot: the same bits, fewer
 * operations).
 */
#define QN_V_X_POSITIVE 1 /* x > 0: the quadrant is never pi */
#define QN_V_BOUNDED 2    /* |x|, |y| <= QN_REAL_MAX / 4: only tiny inputs are rescaled */
QN_VFN VR QN_V(atan2_known)(VR y, VR x, int known)
{
    const VR one = QN_VC(1), zero = QN_VC(0);
    VR ax = V_ABS(x), ay = V_ABS(y);
    VM swap = V_GT(ay, ax), mid, hi, neg, rare;
    /* the order of the operands keeps a NaN input in num or den (V_MIN, V_MAX) */
    VR num = V_MIN(ax, ay), den = V_MAX(ay, ax);
    VR c, nn, dn, inv, u, ul, z, p, qh, qt, ch, ct, s1, e, r;
    rare = V_LT(num, QN_VC(QN_V_TINY));
    if (!(known & QN_V_BOUNDED))
        rare = M_OR(V_GT(den, QN_VC(QN_REAL_MAX / 4)), rare);
    if (M_BITS(rare)) {
        const VR inf = QN_VC(INFINITY);
        /* inf/inf is atan(1), finite/inf is 0; keep den + c num finite; scale tiny inputs
         * by an exact power of two, so that num - c den and the residual below are exact
         * (no subnormals); 0/0: u = 0 */
        VM dinf = V_EQ(den, inf);
        VM up = M_AND(V_LT(num, QN_VC(QN_V_TINY)), V_LT(den, QN_VC(QN_REAL_MAX / QN_V_UNTINY)));
        VR scale = V_SEL(V_GT(den, QN_VC(QN_REAL_MAX / 4)), QN_VC(0.25),
                         V_SEL(up, QN_VC(QN_V_UNTINY), one));
        num = V_SEL(dinf, V_SEL(V_EQ(num, inf), one, V_MUL(num, zero)), V_MUL(num, scale));
        den = V_SEL(dinf, one, V_MUL(den, scale));
        den = V_SEL(V_EQ(den, zero), one, den);
    }
    mid = V_GT(num, V_MUL(den, QN_VC(0.4375)));
    hi = V_GT(num, V_MUL(den, QN_VC(0.6875)));
    /* c = 0, 1/2, 1; u + ul = (num - c den)/(den + c num) to twice the precision (the
     * numerator is exact, and so is the residual of the quotient, by FMA) */
    c = V_ADD(V_MASKED(mid, QN_VC(0.5)), V_MASKED(hi, QN_VC(0.5)));
    nn = V_FNMA(c, den, num);
    dn = V_FMA(c, num, den);
    inv = V_DIV(QN_VC(1), dn);
    u = V_MUL(nn, inv);
    ul = V_MUL(V_FNMA(u, dn, nn), inv);
    /* atan(u + ul) = u + p: p = u^3 P(u^2) + ul/(1 + u^2) to the precision needed */
    z = V_MUL(u, u);
    p = V_FMA(V_MUL(u, z), QN_V(horner)(QN_V(atan_poly), (int)QN_V_COUNT(QN_V(atan_poly)), z),
              V_FNMA(z, ul, ul));
    /* the angle q + s (atan(c) + u + p), q = 0, pi/2 or pi by the quadrant, s = +-1; the large parts added exactly (Dekker's
     * Fast2Sum), so that the result is rounded once */
    if (known & QN_V_X_POSITIVE) {
        neg = swap;
        qh = V_MASKED(swap, QN_VC(QN_V_PIO2_H));
        qt = V_MASKED(swap, QN_VC(QN_V_PIO2_T));
    } else { /* q = k pi/2, k = 0, 1, 2: exact products */
        VM xneg = V_SIGNMASK(x);
        VR k = V_SEL(swap, one, V_MASKED(xneg, QN_VC(2)));
        neg = M_XOR(xneg, swap);
        qh = V_MUL(k, QN_VC(QN_V_PIO2_H));
        qt = V_MUL(k, QN_VC(QN_V_PIO2_T));
    }
    /* atan(c) in head and tail: hi implies mid, and the difference of the heads is exact
     * (Sterbenz) */
    ch = V_ADD(V_MASKED(mid, V_SET(QN_V_ATAN_HALF_H)),
               V_MASKED(hi, V_SET(QN_V_ATAN_ONE_H - QN_V_ATAN_HALF_H)));
    ch = V_NEG_IF(neg, ch);
    ct = V_ADD(V_MASKED(mid, V_SET(QN_V_ATAN_HALF_T)),
               V_MASKED(hi, V_SET(QN_V_ATAN_ONE_T - QN_V_ATAN_HALF_T)));
    u = V_NEG_IF(neg, u);
    s1 = V_ADD(qh, ch);
    e = V_ADD(V_SUB(qh, s1), ch);
    r = V_ADD(s1, u);
    e = V_ADD(e, V_ADD(V_SUB(s1, r), u));
    r = V_ADD(r, V_ADD(e, V_ADD(qt, V_NEG_IF(neg, V_ADD(ct, p)))));
    return V_COPYSIGN(r, y); /* a NaN input has made r NaN on the way */
}

/*
 * sin and cos of each lane. x = k pi/2 + r, |r| <= pi/4, by Cody & Waite's
 * reduction (1980, ch. 8) with FMA: x - k C1 is exact for the C1 nearest
 * pi/2, and the next parts of pi/2 are taken in a head-tail pair (Knuth's
 * TwoSum, TAOCP vol. 2, 4.2.2), so r carries twice the working precision
 * into the polynomials. Lanes with |x| above QN_V_TRIG_MAX (where k C1 would
 * lose bits) are reduced one at a time by Payne & Hanek's method instead
 * (payne_hanek.h; float lanes as doubles), into the same polynomials; lanes
 * not finite give NaN by the way.
 */
QN_VFN void QN_V(sincos)(VR x, VR *s, VR *c)
{
    const VR one = QN_VC(1);
    VR k = V_ROUND(V_MUL(x, QN_VC(0.63661977236758134308)));
    VR r1 = V_FNMA(k, QN_VC(QN_V_PIO2_1), x);
    VR p = V_MUL(k, QN_VC(QN_V_PIO2_2)), pe = V_FMS(k, QN_VC(QN_V_PIO2_2), p);
    VR rh = V_SUB(r1, p), bb = V_SUB(rh, r1);
    VR rl = V_SUB(V_SUB(r1, V_SUB(rh, bb)), V_ADD(p, bb)); /* rh + rl == r1 - p exactly */
    VR z, hz, w, sr, cr, m;
    VM odd, neg;
    int big;
    rl = V_FNMA(k, QN_VC(QN_V_PIO2_3), V_SUB(rl, pe));
#if QN_IS_FLOAT
    rl = V_FNMA(k, QN_VC(QN_V_PIO2_4), rl);
#endif
    big = M_BITS(V_LE(V_ABS(x), QN_VC(QN_V_TRIG_MAX))) ^ M_ALL_BITS;
    if (big) {
        QN_REAL xs[QN_W], ks[QN_W], hs[QN_W], ls[QN_W];
        int l;
        V_STOREU(xs, x);
        V_STOREU(ks, k);
        V_STOREU(hs, rh);
        V_STOREU(ls, rl);
        for (l = 0; l < QN_W; l++)
            if ((big >> l & 1) && QN_M(fabs)(xs[l]) <= QN_REAL_MAX) {
#if QN_IS_FLOAT
                double h, lo;
                ks[l] = (float)qn_reduce_huge(xs[l], &h, &lo);
                hs[l] = (float)h;
                ls[l] = (float)(h - hs[l] + lo); /* h - hs[l] is exact */
#else
                ks[l] = qn_reduce_huge(xs[l], &hs[l], &ls[l]);
#endif
            }
        k = V_LOADU(ks);
        rh = V_LOADU(hs);
        rl = V_LOADU(ls);
    }
    z = V_MUL(rh, rh);
    hz = V_MUL(QN_VC(0.5), z);
    w = V_SUB(one, hz);
    /* sin(rh + rl) = sin(rh) + rl cos(rh), cos(rh + rl) = cos(rh) - rl sin(rh), to the
     * precision needed; (1 - w) - hz is the rounding error of w */
    sr = V_FMA(V_MUL(rh, z), QN_V(horner)(QN_V(sin_poly), (int)QN_V_COUNT(QN_V(sin_poly)), z),
               V_FNMA(hz, rl, rl));
    sr = V_ADD(rh, sr);
    cr = V_FMS(V_MUL(z, z), QN_V(horner)(QN_V(cos_poly), (int)QN_V_COUNT(QN_V(cos_poly)), z),
               V_MUL(rh, rl));
    cr = V_ADD(w, V_ADD(V_SUB(V_SUB(one, w), hz), cr));
    /* the quadrant k mod 4: sin, cos = (s, c), (c, -s), (-s, -c), (-c, s) */
    m = V_FNMA(QN_VC(4), V_FLOOR(V_MUL(k, QN_VC(0.25))), k);
    odd = M_OR(V_EQ(m, one), V_EQ(m, QN_VC(3)));
    neg = V_GE(m, QN_VC(2));
    *s = V_NEG_IF(neg, V_SEL(odd, cr, sr));
    *c = V_NEG_IF(M_XOR(odd, neg), V_SEL(odd, sr, cr));
    *s = V_SEL(V_EQ(x, QN_VC(0)), x, *s); /* sin(-0) = -0 */
}

QN_VFN VR QN_V(atan2)(VR y, VR x)
{
    return QN_V(atan2_known)(y, x, 0);
}

/* atan2 folded into (-pi, pi]: -pi (the least atan2 gives, for a -0 or vanishing negative
 * imaginary part) is the same angle as pi */
QN_VFN VR QN_V(arg)(VR im, VR re, int known)
{
    VR a = QN_V(atan2_known)(im, re, known);
    return V_NEG_IF(V_LE(a, QN_VC(-QN_PI_LITERAL)), a);
}
