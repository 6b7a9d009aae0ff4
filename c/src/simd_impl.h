/*
 * simd_impl.h — the batch kernels, written once in vector operations (V_*,
 * M_*: lanes of QN_REAL and masks over them) for every instruction set and
 * precision; simd_avx2.h, simd_avx512.h and simd_neon.h define those
 * operations and include this file. Not a public header.
 *
 * The kernels are the single-value formulas of attitude_impl.h and
 * operations_impl.h applied to QN_W elements at once, operation for
 * operation (each says which function it mirrors). Two things differ: atan2,
 * sin and cos are vector functions of their own (below), and an element that
 * needs what the fast path leaves out (the power-of-two rescaling of
 * scale_norm2, an invalid input, an exact gimbal lock, a zero vector) is
 * computed by the single-value function itself, so that those rules exist in
 * one place. Whether an element goes that way depends on its own input only:
 * every result is a function of its own input, whatever n, the element's
 * place in the array or the number of threads.
 */

#define QN_VC(c) V_SET(QN_C(c))

/* ---- vector atan2, sin, cos ------------------------------------------------
 *
 * Minimax polynomials fitted by tests/reference/minimax.py (Remez exchange in
 * mpmath, then rounded to the working precision); the error of each rounded
 * polynomial, relative to the function, is printed there and is below 0.05
 * ulp (double) and 0.07 ulp (float). c/tests/test_simd.c measures the
 * functions against mpmath (tests/reference/data/atan2.txt, sincos.txt) and
 * long double over their whole ranges and holds them to 1 ulp; measured:
 * atan2 0.66 ulp (double) and 0.75 ulp (float), sin and cos 0.76 and 0.79. */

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
#define QN_V_TRIG_MAX 65536.0f /* beyond, the C library's sinf and cosf */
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
#define QN_V_TRIG_MAX 1048576.0 /* beyond, the C library's sin and cos */
#define QN_V_TINY 0x1p-960 /* atan2: inputs below are scaled by QN_V_UNTINY */
#define QN_V_UNTINY 0x1p+100
#endif
#define QN_V_COUNT(a) (sizeof(a) / sizeof((a)[0]))
/* pi/2 in head and tail, as in atan2_impl.h (pi is twice each, exactly) */
#define QN_V_PIO2_H 1.5707963267948966
#define QN_V_PIO2_T (1.5707963267948966 - (double)QN_C(1.5707963267948966) + 6.123233995736766e-17)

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
 * atan2(y, x) in each lane, the steps of the scalar fast_atan2 (atan2_impl.h)
 * with a three-entry table: t = num/den in [0, 1] (the smaller of |x|, |y| over
 * the larger) is reduced with c = 0, 1/2 or 1 (t below 7/16, below 11/16,
 * above: the breakpoints of Cody & Waite, "Software Manual for the Elementary
 * Functions", 1980, ch. 11) to u = (num - c den)/(den + c num), |u| <= 7/16,
 * where the numerator is exact (Sterbenz); atan(t) = atan(c) + atan(u), with
 * atan(c) in head and tail from the scalar table, and the quadrants as there.
 * Unlike the scalar, u is carried to twice the working precision and the
 * large terms are added exactly, so the result is rounded once (measured
 * <= 0.66 ulp double, 0.75 ulp float, against 1 ulp for the scalar).
 * C99's signed zeros and infinities as there; a NaN input gives a NaN.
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
    /* the angle q + s (atan(c) + u + p), q = 0, pi/2 or pi by the quadrant as in the scalar
     * (pi/2 + r, pi - r, pi/2 - r), s = +-1; the large parts added exactly (Dekker's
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
    /* atan(1/2) and atan(1) are entries 8 and 16 of the scalar table of atan(k/16); hi
     * implies mid, and the difference of the heads is exact (Sterbenz) */
    ch = V_ADD(V_MASKED(mid, V_SET(QN_S(atan_head)[8])),
               V_MASKED(hi, V_SET(QN_S(atan_head)[16] - QN_S(atan_head)[8])));
    ch = V_NEG_IF(neg, ch);
    ct = V_ADD(V_MASKED(mid, V_SET(QN_S(atan_tail)[8])),
               V_MASKED(hi, V_SET(QN_S(atan_tail)[16] - QN_S(atan_tail)[8])));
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
 * into the polynomials. Lanes with |x| above QN_V_TRIG_MAX, or not finite, are
 * given the C library's sin and cos.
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
    big = M_BITS(V_LE(V_ABS(x), QN_VC(QN_V_TRIG_MAX))) ^ M_ALL_BITS;
    if (big) {
        QN_REAL xs[QN_W], ss[QN_W], cs[QN_W];
        int l;
        V_STOREU(xs, x);
        V_STOREU(ss, *s);
        V_STOREU(cs, *c);
        for (l = 0; l < QN_W; l++)
            if (big >> l & 1) {
                ss[l] = QN_M(sin)(xs[l]);
                cs[l] = QN_M(cos)(xs[l]);
            }
        *s = V_LOADU(ss);
        *c = V_LOADU(cs);
    }
}

QN_VFN VR QN_V(atan2)(VR y, VR x)
{
    return QN_V(atan2_known)(y, x, 0);
}

/* atan2 folded into (-pi, pi], as the scalar arg(): -pi (the least atan2 gives) to pi */
QN_VFN VR QN_V(arg)(VR im, VR re, int known)
{
    VR a = QN_V(atan2_known)(im, re, known);
    return V_NEG_IF(V_LE(a, QN_VC(-QN_PI_LITERAL)), a);
}

/* The lanes in the bit mask `slow`, by the single-value function: FIX_IN before the vector
 * stores (an output may be its input), FIX_OUT after them. */
#define QN_V_FIX_IN(call)                                                                      \
    if (slow)                                                                                  \
        for (l = 0; l < QN_W; l++)                                                             \
            if (slow >> l & 1)                                                                 \
                fix[l] = call
#define QN_V_FIX_OUT(T_OUT, out)                                                               \
    if (slow)                                                                                  \
        for (l = 0; l < QN_W; l++)                                                             \
            if (slow >> l & 1)                                                                 \
                ((T_OUT *)(void *)(out))[l] = fix[l]
#define QN_V_AT(T, p) (((const T *)(const void *)(p))[l])

/* The lanes that scale_norm2 would rescale or reject: squared norm outside
 * [QN_NORM2_LO, QN_NORM2_HI], or NaN. */
#define QN_V_OFF_RANGE(n2)                                                                     \
    (M_BITS(M_AND(V_GE(n2, QN_VC(QN_NORM2_LO)), V_LE(n2, QN_VC(QN_NORM2_HI)))) ^ M_ALL_BITS)

/* ---- kernels: one block of QN_W elements, packed reals in and out ---------- */

/* mirrors qn_quat_to_ypr (Bernardes & Viollet 2022); where |Z1|^2 |Z2|^2 is below the
 * normal range it goes to it too: the exact locks (a = b = 0 or c = d = 0, where only
 * yaw -+ roll is defined) and the products that would underflow (components spanning
 * the exponent range), which the single-value function rescales */
QN_VFN void QN_V(quat_to_ypr_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR two = QN_VC(2);
    VR x, y, z, w, a, b, c, d, n12, pitch, yaw;
    QN_YPR fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    a = V_SUB(w, y);
    b = V_ADD(x, z);
    c = V_ADD(w, y);
    d = V_SUB(z, x);
    n12 = V_MUL(V_ADD(V_MUL(a, a), V_MUL(b, b)), V_ADD(V_MUL(c, c), V_MUL(d, d)));
    slow = QN_V_OFF_RANGE(V_ADD(V_ADD(V_ADD(V_MUL(x, x), V_MUL(y, y)), V_MUL(z, z)), V_MUL(w, w))) |
           (M_BITS(V_GE(n12, QN_VC(QN_REAL_MIN))) ^ M_ALL_BITS);
    QN_V_FIX_IN(QN_S(qn_quat_to_ypr)(QN_V_AT(QN_QUAT, in)));
    /* the fast lanes' squared norms bound every operand far below QN_REAL_MAX / 4, and
     * their n12 is normal */
    pitch = QN_V(atan2_known)(V_MUL(two, V_SUB(V_MUL(w, y), V_MUL(x, z))), V_SQRT(n12),
                              QN_V_X_POSITIVE | QN_V_BOUNDED);
    yaw = QN_V(arg)(V_ADD(V_MUL(a, d), V_MUL(b, c)), V_SUB(V_MUL(a, c), V_MUL(b, d)),
                    QN_V_BOUNDED);
    QN_V(store3)(out, 3, yaw, pitch,
                 QN_V(arg)(V_SUB(V_MUL(b, c), V_MUL(a, d)), V_ADD(V_MUL(a, c), V_MUL(b, d)),
                           QN_V_BOUNDED),
                 V_NEXT(yaw));
    QN_V_FIX_OUT(QN_YPR, out);
}

/* mirrors qn_ypr_to_quat */
QN_VFN void QN_V(ypr_to_quat_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR half = QN_VC(0.5);
    VR yaw, pitch, roll, ca, sa, cb, sb, cr, sr, x, y, z, w, ccb, scb, csb, ssb;
    VM neg;
    QN_V(load3)(in, 3, &yaw, &pitch, &roll);
    QN_V(sincos)(V_MUL(yaw, half), &sa, &ca);
    QN_V(sincos)(V_MUL(pitch, half), &sb, &cb);
    QN_V(sincos)(V_MUL(roll, half), &sr, &cr);
    /* q = qz(yaw) qy(pitch) qx(roll), Hamilton product */
    ccb = V_MUL(ca, cb);
    ssb = V_MUL(sa, sb);
    csb = V_MUL(ca, sb);
    scb = V_MUL(sa, cb);
    x = V_SUB(V_MUL(ccb, sr), V_MUL(ssb, cr));
    y = V_ADD(V_MUL(csb, cr), V_MUL(scb, sr));
    z = V_SUB(V_MUL(scb, cr), V_MUL(csb, sr));
    w = V_ADD(V_MUL(ccb, cr), V_MUL(ssb, sr));
    neg = V_LT(w, QN_VC(0));
    QN_V(store4)(out, V_NEG_IF(neg, x), V_NEG_IF(neg, y), V_NEG_IF(neg, z), V_NEG_IF(neg, w));
}

#ifndef QN_V_STORE9
/* a block of DCMs row by row (each row's fourth lane: the next row's first entry) */
QN_VFN void QN_V(store9)(QN_REAL *p, const VR m[9])
{
    QN_V(store3)(p, 9, m[0], m[1], m[2], m[3]);
    QN_V(store3)(p + 3, 9, m[3], m[4], m[5], m[6]);
    QN_V(store3)(p + 6, 9, m[6], m[7], m[8], V_NEXT(m[0]));
}
#endif

/* mirrors qn_quat_to_dcm (AN002 §3) */
QN_VFN void QN_V(quat_to_dcm_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR one = QN_VC(1);
    VR x, y, z, w, n2, s, xs, ys, zs, wx, wy, wz, xx, xy, xz, yy, yz, zz, m[9];
    QN_DCM fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    n2 = V_ADD(V_ADD(V_ADD(V_MUL(x, x), V_MUL(y, y)), V_MUL(z, z)), V_MUL(w, w));
    slow = QN_V_OFF_RANGE(n2);
    QN_V_FIX_IN(QN_S(qn_quat_to_dcm)(QN_V_AT(QN_QUAT, in)));
    s = V_DIV(QN_VC(2), n2);
    xs = V_MUL(x, s);
    ys = V_MUL(y, s);
    zs = V_MUL(z, s);
    wx = V_MUL(w, xs);
    wy = V_MUL(w, ys);
    wz = V_MUL(w, zs);
    xx = V_MUL(x, xs);
    xy = V_MUL(x, ys);
    xz = V_MUL(x, zs);
    yy = V_MUL(y, ys);
    yz = V_MUL(y, zs);
    zz = V_MUL(z, zs);
    m[0] = V_SUB(one, V_ADD(yy, zz));
    m[1] = V_ADD(xy, wz);
    m[2] = V_SUB(xz, wy);
    m[3] = V_SUB(xy, wz);
    m[4] = V_SUB(one, V_ADD(xx, zz));
    m[5] = V_ADD(yz, wx);
    m[6] = V_ADD(xz, wy);
    m[7] = V_SUB(yz, wx);
    m[8] = V_SUB(one, V_ADD(xx, yy));
    QN_V(store9)(out, m);
    QN_V_FIX_OUT(QN_DCM, out);
}

/* mirrors qn_dcm_to_quat (largest pivot: Shepperd 1978, Markley 2008) and unit_positive */
QN_VFN void QN_V(dcm_to_quat_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR one = QN_VC(1);
    VR m00, m01, m02, m10, m11, m12, m20, m21, m22, det, tr, d0, d1, d2, s0, s1, s2;
    VR tw, tx, ty, tz, best, vx, vy, vz, vw, k;
    VM more;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load3)(in, 9, &m00, &m01, &m02);
    QN_V(load3)(in + 3, 9, &m10, &m11, &m12);
    QN_V(load3)(in + 6, 9, &m20, &m21, &m22);
    /* dcm_valid: det(C) positive and finite */
    det = V_ADD(V_SUB(V_MUL(m00, V_SUB(V_MUL(m11, m22), V_MUL(m12, m21))),
                      V_MUL(m01, V_SUB(V_MUL(m10, m22), V_MUL(m12, m20)))),
                V_MUL(m02, V_SUB(V_MUL(m10, m21), V_MUL(m11, m20))));
    slow = M_BITS(M_AND(V_GT(det, QN_VC(0)), V_LE(det, QN_VC(QN_REAL_MAX)))) ^ M_ALL_BITS;
    QN_V_FIX_IN(QN_S(qn_dcm_to_quat)(QN_V_AT(QN_DCM, in)));
    tr = V_ADD(V_ADD(m00, m11), m22);
    d0 = V_SUB(m12, m21);
    d1 = V_SUB(m20, m02);
    d2 = V_SUB(m01, m10);
    s0 = V_ADD(m12, m21);
    s1 = V_ADD(m20, m02);
    s2 = V_ADD(m01, m10);
    tw = V_ADD(one, tr);
    tx = V_SUB(V_SUB(V_ADD(one, m00), m11), m22);
    ty = V_SUB(V_ADD(V_SUB(one, m00), m11), m22);
    tz = V_ADD(V_SUB(V_SUB(one, m00), m11), m22);
    /* the column of 4 q q^T of the largest of 4w^2, 4x^2, 4y^2, 4z^2 (first on ties) */
    best = tw;
    vx = d0, vy = d1, vz = d2, vw = tw;
    more = V_GT(tx, best);
    best = V_SEL(more, tx, best);
    vx = V_SEL(more, tx, vx), vy = V_SEL(more, s2, vy), vz = V_SEL(more, s1, vz);
    vw = V_SEL(more, d0, vw);
    more = V_GT(ty, best);
    best = V_SEL(more, ty, best);
    vx = V_SEL(more, s2, vx), vy = V_SEL(more, ty, vy), vz = V_SEL(more, s0, vz);
    vw = V_SEL(more, d1, vw);
    more = V_GT(tz, best);
    vx = V_SEL(more, s1, vx), vy = V_SEL(more, s0, vy), vz = V_SEL(more, tz, vz);
    vw = V_SEL(more, d2, vw);
    k = V_DIV(one, V_SQRT(V_ADD(V_ADD(V_ADD(V_MUL(vx, vx), V_MUL(vy, vy)), V_MUL(vz, vz)),
                                V_MUL(vw, vw))));
    k = V_NEG_IF(V_LT(vw, QN_VC(0)), k);
    QN_V(store4)(out, V_MUL(vx, k), V_MUL(vy, k), V_MUL(vz, k), V_MUL(vw, k));
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* mirrors qn_multiply */
QN_VFN void QN_V(multiply_block)(const QN_REAL *pin, const QN_REAL *qin, QN_REAL *out)
{
    VR px, py, pz, pw, qx, qy, qz, qw;
    QN_V(load4)(pin, &px, &py, &pz, &pw);
    QN_V(load4)(qin, &qx, &qy, &qz, &qw);
    QN_V(store4)(out,
                 V_ADD(V_ADD(V_MUL(qw, px), V_MUL(pw, qx)), V_SUB(V_MUL(qy, pz), V_MUL(qz, py))),
                 V_ADD(V_ADD(V_MUL(qw, py), V_MUL(pw, qy)), V_SUB(V_MUL(qz, px), V_MUL(qx, pz))),
                 V_ADD(V_ADD(V_MUL(qw, pz), V_MUL(pw, qz)), V_SUB(V_MUL(qx, py), V_MUL(qy, px))),
                 V_SUB(V_MUL(qw, pw), V_ADD(V_ADD(V_MUL(qx, px), V_MUL(qy, py)), V_MUL(qz, pz))));
}

/* mirrors rotate (operations_impl.h): to_body (transpose = 1) and to_ref */
QN_VFN void QN_V(rotate_block)(const QN_REAL *qin, const QN_REAL *vin, QN_REAL *out, int transpose)
{
    VR a0, a1, a2, a3, vx, vy, vz, n2, s, tx, ty, tz, rx;
    QN_VEC3 fix[QN_W];
    int slow, l;
    QN_V(load4)(qin, &a0, &a1, &a2, &a3);
    QN_V(load3)(vin, 3, &vx, &vy, &vz);
    /* rescaling of q or of v (or a zero v, which comes back as it is), or invalid */
    n2 = V_ADD(V_ADD(V_ADD(V_MUL(a0, a0), V_MUL(a1, a1)), V_MUL(a2, a2)), V_MUL(a3, a3));
    slow = QN_V_OFF_RANGE(n2) |
           QN_V_OFF_RANGE(V_ADD(V_ADD(V_MUL(vx, vx), V_MUL(vy, vy)), V_MUL(vz, vz)));
    QN_V_FIX_IN(QN_S(rotate)(QN_V_AT(QN_QUAT, qin), QN_V_AT(QN_VEC3, vin), transpose));
    s = V_DIV(QN_VC(2), n2);
    if (transpose) { /* the transpose is the rotation of the conjugate */
        a0 = V_MUL(a0, QN_VC(-1));
        a1 = V_MUL(a1, QN_VC(-1));
        a2 = V_MUL(a2, QN_VC(-1));
    }
    tx = V_MUL(s, V_SUB(V_MUL(a1, vz), V_MUL(a2, vy)));
    ty = V_MUL(s, V_SUB(V_MUL(a2, vx), V_MUL(a0, vz)));
    tz = V_MUL(s, V_SUB(V_MUL(a0, vy), V_MUL(a1, vx)));
    rx = V_ADD(V_ADD(vx, V_MUL(a3, tx)), V_SUB(V_MUL(a1, tz), V_MUL(a2, ty)));
    QN_V(store3)(out, 3, rx, V_ADD(V_ADD(vy, V_MUL(a3, ty)), V_SUB(V_MUL(a2, tx), V_MUL(a0, tz))),
                 V_ADD(V_ADD(vz, V_MUL(a3, tz)), V_SUB(V_MUL(a0, ty), V_MUL(a1, tx))), V_NEXT(rx));
    QN_V_FIX_OUT(QN_VEC3, out);
}

/* ---- drivers: whole blocks in place, the rest through a buffer padded with
 * copies of the last element (so the tail runs the same code) ------------- */

#define QN_V_TAIL_N(src, dst, i, n, k, N)                                                     \
    do {                                                                                       \
        size_t e_ = (i) + ((i) + (k) < (n) ? (k) : (n) - (i) - 1), j_;                          \
        for (j_ = 0; j_ < (size_t)(N); j_++)                                                   \
            (dst)[(k) * (N) + j_] = (src)[e_ * (N) + j_];                                       \
    } while (0)
#define QN_V_TAIL(src, dst, i, n, k) QN_V_TAIL_N(src, dst, i, n, k, NI)
#define QN_V_TAIL4(src, dst, i, n, k) QN_V_TAIL_N(src, dst, i, n, k, 4)

QN_VFN void QN_V(copy_out)(QN_REAL *dst, const QN_REAL *src, size_t count)
{
    size_t j;
    for (j = 0; j < count; j++)
        dst[j] = src[j];
}

#ifdef V_STREAM
/* Large outputs by non-temporal stores: an ordinary store first reads the line it
 * writes (read for ownership), so a DCM from a quaternion moves 176 bytes instead
 * of 104. Blocks of QN_V_GROUP elements are written to a buffer (in L1) whose offset
 * in a 64-byte line is the output's, and every output line they complete goes out by
 * aligned streaming stores; the partial lines at both ends by ordinary ones. Only for
 * outputs of QN_STREAM_MIN bytes or more: below, the output would still be in cache
 * for its reader. The values are those of the blocks, whichever way they are written. */
#define QN_V_LINE (64 / (int)sizeof(QN_REAL)) /* reals in a line */
#define QN_V_GROUP 64 /* elements: a multiple of QN_W, and of a line for any element size */

/* stage[0, a) are the reals of the output line before out + done, stage[a, a + len) the
 * new ones (len a multiple of QN_V_LINE); writes the lines they complete and carries the
 * rest to stage[0, a) */
QN_VFN void QN_V(stream_lines)(QN_REAL *out, size_t done, QN_REAL *stage, size_t a, size_t len)
{
    size_t j = 0, k;
    if (done == 0 && a > 0) { /* the first line: only from out on */
        QN_V(copy_out)(out, stage + a, QN_V_LINE - a);
        j = QN_V_LINE;
    }
    for (; j < len; j += QN_V_LINE)
        for (k = 0; k < (size_t)QN_V_LINE; k += QN_W)
            V_STREAM(out + (done + j + k - a), V_LOAD(stage + j + k));
    QN_V(copy_out)(stage, stage + len, a);
}

/* whether out[0, n NO) goes by streaming stores (out aligned to its reals, as the value
 * types are; the check keeps a misaligned caller on the ordinary path) */
#define QN_V_STREAMS(out, n, NO)                                                               \
    ((n) >= QN_V_GROUP && (n) * ((NO) * sizeof(QN_REAL)) >= QN_STREAM_MIN &&                   \
     (uintptr_t)(out) % sizeof(QN_REAL) == 0)

/* The driver's first element not done: after the whole groups of [0, n) through the
 * stage where QN_V_STREAMS, by QN_V(NAME##_groups), which runs BLOCK_CALL on element
 * i + k writing to dst + k NO; 0 for STREAM = QN_V_ORDINARY. */
#define QN_V_STREAMING_FN(NAME, PARAMS, NO, BLOCK_CALL)                                        \
    QN_VFN size_t QN_V(NAME##_groups) PARAMS                                                   \
    {                                                                                          \
        QN_REAL raw[QN_V_GROUP * NO + 2 * QN_V_LINE];                                          \
        QN_REAL *stage = raw + (QN_V_LINE - (uintptr_t)raw / sizeof(QN_REAL) % QN_V_LINE);     \
        size_t off = (uintptr_t)out / sizeof(QN_REAL) % QN_V_LINE, i, k;                       \
        QN_REAL *dst = stage + off;                                                            \
        for (i = 0; i + QN_V_GROUP <= n; i += QN_V_GROUP) {                                    \
            for (k = 0; k < QN_V_GROUP; k += QN_W)                                             \
                BLOCK_CALL;                                                                    \
            QN_V(stream_lines)(out, i * NO, stage, off, QN_V_GROUP * NO);                      \
        }                                                                                      \
        QN_V(copy_out)(out + (i * NO - off), stage, off);                                      \
        V_STREAM_FENCE();                                                                      \
        return i;                                                                              \
    }
#define QN_V_STREAMING_START(NAME, ARGS, NO)                                                   \
    (QN_V_STREAMS(out, n, NO) ? QN_V(NAME##_groups) ARGS : 0)
#else
#define QN_V_STREAMING_FN(NAME, PARAMS, NO, BLOCK_CALL)
#define QN_V_STREAMING_START(NAME, ARGS, NO) 0
#endif
#define QN_V_ORDINARY_FN(NAME, PARAMS, NO, BLOCK_CALL)
#define QN_V_ORDINARY_START(NAME, ARGS, NO) 0

/* one input of NI reals, one output of NO reals per element; STREAM: QN_V_STREAMING or
 * QN_V_ORDINARY */
#define QN_V_DRIVER1(NAME, BLOCK, NI_, NO_, STREAM)                                           \
    STREAM##_FN(NAME, (const QN_REAL *in, QN_REAL *out, size_t n), NO_,                        \
                BLOCK(in + (i + k) * NI_, dst + k * NO_))                                      \
    QN_VENTRY void QN_V(NAME)(const QN_REAL *in, QN_REAL *out, size_t n)                       \
    {                                                                                          \
        enum { NI = NI_, NO = NO_ };                                                           \
        QN_REAL tin[QN_W * NI], tout[QN_W * NO];                                               \
        size_t i = STREAM##_START(NAME, (in, out, n), NO), k;                                  \
        in += i * NI, out += i * NO, n -= i, i = 0; /* loops from 0: AVX2 quat_to_dcm 4% */   \
        for (; i + QN_W <= n; i += QN_W)                                                       \
            BLOCK(in + i * NI, out + i * NO);                                                  \
        if (i < n) {                                                                           \
            for (k = 0; k < QN_W; k++)                                                         \
                QN_V_TAIL(in, tin, i, n, k);                                                   \
            BLOCK(tin, tout);                                                                  \
            QN_V(copy_out)(out + i * NO, tout, (n - i) * NO);                                  \
        }                                                                                      \
    }

/* streaming where it measured faster (quatnav.h); the others are bound by their arithmetic
 * or write less than they read */
QN_V_DRIVER1(quat_to_ypr_n, QN_V(quat_to_ypr_block), 4, 3, QN_V_ORDINARY)
QN_V_DRIVER1(ypr_to_quat_n, QN_V(ypr_to_quat_block), 3, 4, QN_V_ORDINARY)
QN_V_DRIVER1(quat_to_dcm_n, QN_V(quat_to_dcm_block), 4, 9, QN_V_STREAMING)
QN_V_DRIVER1(dcm_to_quat_n, QN_V(dcm_to_quat_block), 9, 4, QN_V_ORDINARY)

/* two inputs of 4 and NI reals, an output of NO reals per element */
#define QN_V_DRIVER2(NAME, BLOCK, NI_, NO_, STREAM)                                           \
    STREAM##_FN(NAME, (const QN_REAL *a, const QN_REAL *b, QN_REAL *out, size_t n), NO_,       \
                BLOCK(a + (i + k) * 4, b + (i + k) * NI_, dst + k * NO_))                      \
    QN_VENTRY void QN_V(NAME)(const QN_REAL *a, const QN_REAL *b, QN_REAL *out, size_t n)      \
    {                                                                                          \
        enum { NI = NI_, NO = NO_ };                                                           \
        QN_REAL ta[QN_W * 4], tb[QN_W * NI], tout[QN_W * NO];                                  \
        size_t i = STREAM##_START(NAME, (a, b, out, n), NO), k;                                \
        a += i * 4, b += i * NI, out += i * NO, n -= i, i = 0;                                 \
        for (; i + QN_W <= n; i += QN_W)                                                       \
            BLOCK(a + i * 4, b + i * NI, out + i * NO);                                        \
        if (i < n) {                                                                           \
            for (k = 0; k < QN_W; k++) {                                                       \
                QN_V_TAIL(b, tb, i, n, k);                                                     \
                QN_V_TAIL4(a, ta, i, n, k);                                                    \
            }                                                                                  \
            BLOCK(ta, tb, tout);                                                               \
            QN_V(copy_out)(out + i * NO, tout, (n - i) * NO);                                  \
        }                                                                                      \
    }

QN_VFN void QN_V(to_body_block)(const QN_REAL *q, const QN_REAL *v, QN_REAL *out)
{
    QN_V(rotate_block)(q, v, out, 1);
}

QN_VFN void QN_V(to_ref_block)(const QN_REAL *q, const QN_REAL *v, QN_REAL *out)
{
    QN_V(rotate_block)(q, v, out, 0);
}

QN_V_DRIVER2(multiply_n, QN_V(multiply_block), 4, 4, QN_V_STREAMING)
QN_V_DRIVER2(to_body_n, QN_V(to_body_block), 3, 3, QN_V_ORDINARY)
QN_V_DRIVER2(to_ref_n, QN_V(to_ref_block), 3, 3, QN_V_ORDINARY)

#undef QN_VC
#undef QN_V_PIO2_1
#undef QN_V_PIO2_2
#undef QN_V_PIO2_3
#undef QN_V_PIO2_4
#undef QN_V_TRIG_MAX
#undef QN_V_TINY
#undef QN_V_UNTINY
#undef QN_V_COUNT
#undef QN_V_PIO2_H
#undef QN_V_PIO2_T
#undef QN_V_STORE9
#undef QN_V_X_POSITIVE
#undef QN_V_BOUNDED
#undef QN_V_OFF_RANGE
#undef QN_V_FIX_IN
#undef QN_V_FIX_OUT
#undef QN_V_AT
#undef QN_V_TAIL_N
#undef QN_V_TAIL
#undef QN_V_TAIL4
#undef QN_V_DRIVER1
#undef QN_V_DRIVER2
#undef QN_V_STREAMING_FN
#undef QN_V_STREAMING_START
#undef QN_V_ORDINARY_FN
#undef QN_V_ORDINARY_START
#ifdef V_STREAM
#undef QN_V_LINE
#undef QN_V_GROUP
#undef QN_V_STREAMS
#endif

/* the vector types and operations every backend defines, for the next backend or precision */
#undef QN_V
#undef QN_VENTRY
#undef QN_VFN
#undef QN_W
#undef VM
#undef VR
#undef M_ALL_BITS
#undef M_AND
#undef M_BITS
#undef M_OR
#undef M_XOR
#undef V_ABS
#undef V_ADD
#undef V_COPYSIGN
#undef V_DIV
#undef V_EQ
#undef V_FLOOR
#undef V_FMA
#undef V_FMS
#undef V_FNMA
#undef V_GE
#undef V_GT
#undef V_LE
#undef V_LOADU
#undef V_LOAD
#undef V_STREAM
#undef V_STREAM_FENCE
#undef V_LT
#undef V_MASKED
#undef V_MAX
#undef V_MIN
#undef V_MUL
#undef V_NEG_IF
#undef V_NEXT
#undef V_ROUND
#undef V_SEL
#undef V_SET
#undef V_SIGNMASK
#undef V_SQRT
#undef V_STOREU
#undef V_SUB
