/*
 * kernels_motion.h — the batch kernels of motion: the rates of AN002 §5
 * (quat_rate, body_rate), one RK4 step (propagate_rk4), the distance and the
 * interpolation of two attitudes (angle_between, slerp) and the canonical
 * form (normalize_canonical), in the scheme of kernels.h (each mirrors its
 * single-value function of c/src/attitude/, operation for operation; the
 * lanes that need what it leaves out go to that function). Included at the
 * end of kernels.h, after the drivers. Not a public header.
 */

/* ---- helpers on registers ---------------------------------------------------- */

/* the lanes that are all zero */
#define QN_V_ZERO4(a, b, c, d)                                                                 \
    M_AND(M_AND(V_EQ(a, QN_VC(0)), V_EQ(b, QN_VC(0))), M_AND(V_EQ(c, QN_VC(0)), V_EQ(d, QN_VC(0))))
/* the lanes where a is finite */
#define QN_V_FINITE(a) V_LE(V_ABS(a), QN_VC(QN_REAL_MAX))

/* the lanes of q that qn_quat_rate rejects (a component not finite, or q = 0), as a mask */
QN_VFN VM QN_V(quat_rejected)(const VR q[4])
{
    VM finite = M_AND(M_AND(QN_V_FINITE(q[0]), QN_V_FINITE(q[1])),
                      M_AND(QN_V_FINITE(q[2]), QN_V_FINITE(q[3])));
    return M_OR(M_XOR(finite, V_EQ(QN_VC(0), QN_VC(0))), QN_V_ZERO4(q[0], q[1], q[2], q[3]));
}

/* qdot = 1/2 Xi(q) omega (AN002 §5) as qn_quat_rate computes it for valid input */
QN_VFN void QN_V(rate4)(const VR q[4], const VR w[3], VR k[4])
{
    const VR half = QN_VC(0.5);
    k[0] = V_MUL(half, V_ADD(V_SUB(V_MUL(q[3], w[0]), V_MUL(q[2], w[1])), V_MUL(q[1], w[2])));
    k[1] = V_MUL(half, V_SUB(V_ADD(V_MUL(q[2], w[0]), V_MUL(q[3], w[1])), V_MUL(q[0], w[2])));
    /* -y wx + x wy is x wy - y wx, bit for bit */
    k[2] = V_MUL(half, V_ADD(V_SUB(V_MUL(q[0], w[1]), V_MUL(q[1], w[0])), V_MUL(q[3], w[2])));
    k[3] = V_MUL(QN_VC(-0.5),
                 V_ADD(V_ADD(V_MUL(q[0], w[0]), V_MUL(q[1], w[1])), V_MUL(q[2], w[2])));
}

/* mirrors half_angle4 (c/src/attitude/operations.h) on unit a and b: b is negated where
 * a . b < 0 (where a . b = 0, where |a + b| < |a - b|), and *half = atan2(|a - b|,
 * |a + b|) of the b kept: the differences and sums of a and b swap where b is negated.
 * Returns the lanes whose |a - b|^2 scale_norm2 would rescale (a - b = 0 is not one: it
 * gives 0 either way) */
QN_VFN int QN_V(half_angle4)(const VR a[4], VR b[4], VR *half)
{
    VR d[4], s[4], d2, s2, dot, kept_d2, kept_s2;
    VM neg;
    int i;
    dot = V_ADD(V_ADD(V_ADD(V_MUL(a[0], b[0]), V_MUL(a[1], b[1])), V_MUL(a[2], b[2])),
                V_MUL(a[3], b[3]));
    for (i = 0; i < 4; i++) {
        d[i] = V_SUB(a[i], b[i]);
        s[i] = V_ADD(a[i], b[i]);
    }
    d2 = V_ADD(V_ADD(V_ADD(V_MUL(d[0], d[0]), V_MUL(d[1], d[1])), V_MUL(d[2], d[2])),
               V_MUL(d[3], d[3]));
    s2 = V_ADD(V_ADD(V_ADD(V_MUL(s[0], s[0]), V_MUL(s[1], s[1])), V_MUL(s[2], s[2])),
               V_MUL(s[3], s[3]));
    neg = V_LT(V_SEL(V_EQ(dot, QN_VC(0)), V_SUB(s2, d2), dot), QN_VC(0));
    for (i = 0; i < 4; i++) {
        b[i] = V_NEG_IF(neg, b[i]);
        d[i] = V_SEL(neg, s[i], d[i]); /* a - b of the b kept */
    }
    kept_d2 = V_SEL(neg, s2, d2);
    kept_s2 = V_SEL(neg, d2, s2);
    /* a . b >= 0 for unit a and b: |a + b| >= sqrt(2), |a - b| <= sqrt(2) */
    *half = QN_V(atan2_known)(V_SQRT(kept_d2), V_SQRT(kept_s2), QN_V_X_POSITIVE | QN_V_BOUNDED);
    return QN_V_OFF_RANGE(kept_d2) & (M_BITS(QN_V_ZERO4(d[0], d[1], d[2], d[3])) ^ M_ALL_BITS);
}

/* mirrors sinc (operations.h): sin(x)/x, 1 at 0 */
QN_VFN VR QN_V(sinc)(VR x)
{
    VR s, c;
    QN_V(sincos)(x, &s, &c);
    return V_SEL(V_EQ(x, QN_VC(0)), QN_VC(1), V_DIV(s, x));
}

/* ---- kernels ------------------------------------------------------------------ */

/* mirrors qn_quat_rate */
QN_VFN void QN_V(quat_rate_block)(const QN_REAL *qin, const QN_REAL *win, QN_REAL *out)
{
    VR q[4], w[3], k[4];
    VM bad;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load4)(qin, &q[0], &q[1], &q[2], &q[3]);
    QN_V(load3)(win, 3, &w[0], &w[1], &w[2]);
    bad = M_AND(M_AND(QN_V_FINITE(w[0]), QN_V_FINITE(w[1])), QN_V_FINITE(w[2]));
    bad = M_OR(QN_V(quat_rejected)(q), M_XOR(bad, V_EQ(QN_VC(0), QN_VC(0))));
    slow = M_BITS(bad);
    QN_V_FIX_IN(QN_S(qn_quat_rate)(QN_V_AT(QN_QUAT, qin), QN_V_AT(QN_VEC3, win)));
    QN_V(rate4)(q, w, k);
    QN_V(store4)(out, k[0], k[1], k[2], k[3]);
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* mirrors qn_body_rate where scale_norm2 leaves q as it is (and so qdot) */
QN_VFN void QN_V(body_rate_block)(const QN_REAL *qin, const QN_REAL *din, QN_REAL *out)
{
    VR v0, v1, v2, v3, d0, d1, d2, d3, s, wx;
    VM finite;
    QN_VEC3 fix[QN_W];
    int slow, l;
    QN_V(load4)(qin, &v0, &v1, &v2, &v3);
    QN_V(load4)(din, &d0, &d1, &d2, &d3);
    s = V_ADD(V_ADD(V_ADD(V_MUL(v0, v0), V_MUL(v1, v1)), V_MUL(v2, v2)), V_MUL(v3, v3));
    finite = M_AND(M_AND(QN_V_FINITE(d0), QN_V_FINITE(d1)),
                   M_AND(QN_V_FINITE(d2), QN_V_FINITE(d3)));
    slow = QN_V_OFF_RANGE(s) | (M_BITS(finite) ^ M_ALL_BITS);
    QN_V_FIX_IN(QN_S(qn_body_rate)(QN_V_AT(QN_QUAT, qin), QN_V_AT(QN_QUAT, din)));
    s = V_DIV(QN_VC(2), s);
    wx = V_MUL(s, V_SUB(V_SUB(V_MUL(v3, d0), V_SUB(V_MUL(v1, d2), V_MUL(v2, d1))), V_MUL(d3, v0)));
    QN_V(store3)(out, 3, wx,
                 V_MUL(s, V_SUB(V_SUB(V_MUL(v3, d1), V_SUB(V_MUL(v2, d0), V_MUL(v0, d2))),
                                V_MUL(d3, v1))),
                 V_MUL(s, V_SUB(V_SUB(V_MUL(v3, d2), V_SUB(V_MUL(v0, d1), V_MUL(v1, d0))),
                                V_MUL(d3, v2))),
                 V_NEXT(wx));
    QN_V_FIX_OUT(QN_VEC3, out);
}

/* mirrors qn_propagate_rk4 (qn_rk4_step with one rate): the lanes where qn_quat_rate
 * rejects q, an intermediate state or the rate, with a non-finite dt, or where the final
 * qn_normalize would rescale or reject, go to it */
QN_VFN void QN_V(propagate_rk4_block)(const QN_REAL *qin, const QN_REAL *win,
                                      const QN_REAL *dtin, QN_REAL *out)
{
    VR q[4], w[3], k1[4], k2[4], k3[4], k4[4], y[4], dt, h2, h3, h6;
    VM bad;
    QN_QUAT fix[QN_W];
    int slow, l, i;
    QN_V(load4)(qin, &q[0], &q[1], &q[2], &q[3]);
    QN_V(load3)(win, 3, &w[0], &w[1], &w[2]);
    dt = V_LOADU(dtin);
    bad = M_AND(M_AND(QN_V_FINITE(w[0]), QN_V_FINITE(w[1])),
                M_AND(QN_V_FINITE(w[2]), QN_V_FINITE(dt)));
    bad = M_OR(QN_V(quat_rejected)(q), M_XOR(bad, V_EQ(QN_VC(0), QN_VC(0))));
    h2 = V_DIV(dt, QN_VC(2));
    h3 = V_DIV(dt, QN_VC(3));
    h6 = V_DIV(dt, QN_VC(6));
    QN_V(rate4)(q, w, k1);
    for (i = 0; i < 4; i++)
        y[i] = V_ADD(q[i], V_MUL(h2, k1[i]));
    bad = M_OR(bad, QN_V(quat_rejected)(y));
    QN_V(rate4)(y, w, k2);
    for (i = 0; i < 4; i++)
        y[i] = V_ADD(q[i], V_MUL(h2, k2[i]));
    bad = M_OR(bad, QN_V(quat_rejected)(y));
    QN_V(rate4)(y, w, k3);
    for (i = 0; i < 4; i++)
        y[i] = V_ADD(q[i], V_MUL(dt, k3[i]));
    bad = M_OR(bad, QN_V(quat_rejected)(y));
    QN_V(rate4)(y, w, k4);
    for (i = 0; i < 4; i++) {
        y[i] = V_ADD(q[i], V_MUL(h6, k1[i]));
        y[i] = V_ADD(y[i], V_MUL(h3, k2[i]));
        y[i] = V_ADD(y[i], V_MUL(h3, k3[i]));
        y[i] = V_ADD(y[i], V_MUL(h6, k4[i]));
    }
    slow = M_BITS(bad) | QN_V(unit4)(&y[0], &y[1], &y[2], &y[3]);
    QN_V_FIX_IN(QN_S(qn_propagate_rk4)(QN_V_AT(QN_QUAT, qin), QN_V_AT(QN_VEC3, win),
                                       QN_V_AT(QN_REAL, dtin)));
    QN_V(store4)(out, y[0], y[1], y[2], y[3]);
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* mirrors qn_angle_between */
QN_VFN void QN_V(angle_between_block)(const QN_REAL *pin, const QN_REAL *qin, QN_REAL *out)
{
    VR a[4], b[4], half;
    QN_REAL fix[QN_W];
    int slow, l;
    QN_V(load4)(pin, &a[0], &a[1], &a[2], &a[3]);
    QN_V(load4)(qin, &b[0], &b[1], &b[2], &b[3]);
    slow = QN_V(unit4)(&a[0], &a[1], &a[2], &a[3]) | QN_V(unit4)(&b[0], &b[1], &b[2], &b[3]);
    slow |= QN_V(half_angle4)(a, b, &half);
    QN_V_FIX_IN(QN_S(qn_angle_between)(QN_V_AT(QN_QUAT, pin), QN_V_AT(QN_QUAT, qin)));
    V_STOREU(out, V_MUL(QN_VC(4), half));
    QN_V_FIX_OUT(QN_REAL, out);
}

/* mirrors qn_slerp: the same sinc quotients, so that t = 0 and t = 1 give exactly 1 and
 * 0 (and 0 and 1), and phi = 0 no 0/0 */
QN_VFN void QN_V(slerp_block)(const QN_REAL *pin, const QN_REAL *qin, const QN_REAL *tin,
                              QN_REAL *out)
{
    const VR one = QN_VC(1);
    VR a[4], b[4], t, u, phi, sp, ca, cb;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load4)(pin, &a[0], &a[1], &a[2], &a[3]);
    QN_V(load4)(qin, &b[0], &b[1], &b[2], &b[3]);
    t = V_LOADU(tin);
    slow = QN_V(unit4)(&a[0], &a[1], &a[2], &a[3]) | QN_V(unit4)(&b[0], &b[1], &b[2], &b[3]) |
           (M_BITS(QN_V_FINITE(t)) ^ M_ALL_BITS);
    slow |= QN_V(half_angle4)(a, b, &phi);
    QN_V_FIX_IN(QN_S(qn_slerp)(QN_V_AT(QN_QUAT, pin), QN_V_AT(QN_QUAT, qin),
                               QN_V_AT(QN_REAL, tin)));
    phi = V_MUL(QN_VC(2), phi);
    sp = QN_V(sinc)(phi);
    u = V_SUB(one, t);
    ca = V_DIV(V_MUL(u, QN_V(sinc)(V_MUL(u, phi))), sp);
    cb = V_DIV(V_MUL(t, QN_V(sinc)(V_MUL(t, phi))), sp);
    QN_V(store4)(out, V_ADD(V_MUL(ca, a[0]), V_MUL(cb, b[0])),
                 V_ADD(V_MUL(ca, a[1]), V_MUL(cb, b[1])), V_ADD(V_MUL(ca, a[2]), V_MUL(cb, b[2])),
                 V_ADD(V_MUL(ca, a[3]), V_MUL(cb, b[3])));
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* mirrors qn_normalize_canonical */
QN_VFN void QN_V(normalize_canonical_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR zero = QN_VC(0);
    VR x, y, z, w;
    VM neg;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    slow = QN_V(unit4)(&x, &y, &z, &w);
    QN_V_FIX_IN(QN_S(qn_normalize_canonical)(QN_V_AT(QN_QUAT, in)));
    /* the first non-zero of w, x, y, z is made positive */
    neg = M_OR(V_LT(y, zero), M_AND(V_EQ(y, zero), V_LT(z, zero)));
    neg = M_OR(V_LT(x, zero), M_AND(V_EQ(x, zero), neg));
    neg = M_OR(V_LT(w, zero), M_AND(V_EQ(w, zero), neg));
    /* + 0 turns -0 into +0 */
    QN_V(store4)(out, V_ADD(V_NEG_IF(neg, x), zero), V_ADD(V_NEG_IF(neg, y), zero),
                 V_ADD(V_NEG_IF(neg, z), zero), V_ADD(V_NEG_IF(neg, w), zero));
    QN_V_FIX_OUT(QN_QUAT, out);
}

QN_V_DRIVER1(normalize_canonical_n, QN_V(normalize_canonical_block), 4, 4)
QN_V_DRIVER2(quat_rate_n, QN_V(quat_rate_block), 4, 3, 4)
QN_V_DRIVER2(body_rate_n, QN_V(body_rate_block), 4, 4, 3)
QN_V_DRIVER2(angle_between_n, QN_V(angle_between_block), 4, 4, 1)
QN_V_DRIVER3(slerp_n, QN_V(slerp_block), 4, 4, 1, 4)
QN_V_DRIVER3(propagate_rk4_n, QN_V(propagate_rk4_block), 4, 3, 1, 4)
