/*
 * euler.h — quaternions and DCMs to Euler angles of any of the 24 sequences
 * and back, and the gimbal-lock test; yaw, pitch, roll (3-2-1) as the
 * intrinsic z-y-x (included by attitude.c once per precision, after common.h).
 * Not a public header.
 */

/*
 * Quaternion to Euler angles, after Bernardes & Viollet 2022 ("Quaternion to
 * Euler angles conversion: a direct, general and computationally efficient
 * method", PLoS ONE 17(11)), worked out for this library's conventions; one
 * code path for all sequences. For the intrinsic sequence i-j-k with half
 * angles a, b, g (q = qi(2a) qj(2b) qk(2g), Hamilton products), let m be the
 * axis that is neither i nor j and s = +1 when (i, j, m) is cyclic (xyz, yzx,
 * zxy), else -1. Two complex numbers Z1, Z2 carry the outer angles:
 *   proper Euler (k == i)  Z1 = w + i v_i                 = cos b e^{i(a + g)}
 *                          Z2 = v_j + i s v_m             = sin b e^{i(a - g)}
 *   Tait-Bryan (k == m)    Z1 = (w + s v_j) + i(v_i + v_k) = (cos b + s sin b) e^{i(a + g)}
 *                          Z2 = (w - s v_j) + i(v_i - v_k) = (cos b - s sin b) e^{i(a - g)}
 * so the first angle is arg(Z1 Z2), the third arg(Z1 conj(Z2)), and the middle
 *   proper:     sin = 2 |Z1| |Z2|,           cos = |Z1|^2 - |Z2|^2
 *   Tait-Bryan: sin = 2 (w v_j + s v_i v_k), cos = |Z1| |Z2|
 * (for |q| = 1; every term has degree 2 in q, so atan2 takes any scale). Near
 * the lock one of Z1, Z2 is tiny, but it is made of input components or of a
 * difference of nearly equal ones, which is exact (Sterbenz): the angles stay
 * those of the exact input up to the lock. At the lock (Z1 or Z2 exactly 0)
 * only a - g or a + g is defined; it goes into the first angle, or, with
 * zero_first, into the third (the extrinsic sequences, which are intrinsic
 * ones reversed, keep scipy's rule of a zero third angle in their own order).
 *
 * euler_terms: Z1 = z[0] + i z[1] and Z2 = z[2] + i z[3] for q scaled by
 * scale_norm2, and for Tait-Bryan z[4] = the middle angle's sine term; returns
 * 0 for an invalid q.
 */
static inline int QN_S(euler_terms)(QN_QUAT q, int i, int j, int k, QN_REAL z[5])
{
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    const int m = 3 - i - j, cyclic = (j - i + 3) % 3 == 1;
    int e;
    if (QN_S(scale_norm2)(v, 4, &e) == 0)
        return 0;
    if (i == k) {
        z[0] = v[3];
        z[1] = v[i];
        z[2] = v[j];
        z[3] = cyclic ? v[m] : -v[m];
    } else {
        QN_REAL sj = cyclic ? v[j] : -v[j];
        z[0] = v[3] + sj;
        z[1] = v[i] + v[k];
        z[2] = v[3] - sj;
        z[3] = v[i] - v[k];
        z[4] = 2 * (v[3] * v[j] + v[i] * (cyclic ? v[k] : -v[k]));
    }
    return 1;
}

/* (x, y) times the power of two that brings the larger magnitude into [0.5, 1);
 * not both zero. */
static void QN_S(unit_exponent)(QN_REAL *x, QN_REAL *y)
{
    int e;
    QN_M(frexp)(QN_M(fmax)(QN_M(fabs)(*x), QN_M(fabs)(*y)), &e);
    *x = QN_M(ldexp)(*x, -e);
    *y = QN_M(ldexp)(*y, -e);
}

/* The angles t[0..2] of the intrinsic sequence i-j-k (see above); returns 0 for
 * an invalid q. */
static inline int QN_S(euler_of_quat)(QN_QUAT q, int i, int j, int k, int zero_first, QN_REAL t[3])
{
    QN_REAL z[5], a, b, c, d, n1, n2, p, lock;
    if (!QN_S(euler_terms)(q, i, j, k, z))
        return 0;
    a = z[0];
    b = z[1];
    c = z[2];
    d = z[3];
    n1 = a * a + b * b;
    n2 = c * c + d * d;
    p = QN_M(sqrt)(n1 * n2);
    t[1] = i == k ? QN_S(qn_atan2)(2 * p, n1 - n2) : QN_S(qn_atan2)(z[4], p);
    if (a == 0 && b == 0) { /* only a - g: arg(Z2^2) */
        lock = 2 * c * d;
        lock = QN_S(arg)(zero_first ? -lock : lock, c * c - d * d);
    } else if (c == 0 && d == 0) { /* only a + g: arg(Z1^2) */
        lock = QN_S(arg)(2 * a * b, a * a - b * b);
    } else {
        if (!(n1 * n2 >= QN_REAL_MIN)) {
            /* |Z1| |Z2| so small that the products below would underflow (q's
             * components spanning most of the exponent range): scale Z1 and Z2 by
             * powers of two, which changes no argument, and no bit where nothing
             * underflows */
            QN_S(unit_exponent)(&a, &b);
            QN_S(unit_exponent)(&c, &d);
        }
        t[0] = QN_S(arg)(a * d + b * c, a * c - b * d);
        t[2] = QN_S(arg)(b * c - a * d, a * c + b * d);
        return 1;
    }
    t[0] = zero_first ? 0 : lock;
    t[2] = zero_first ? lock : 0;
    return 1;
}

/* Euler angles of the intrinsic sequence i-j-k to quaternion: the Hamilton
 * product qi(t0) qj(t1) qk(t2), formed as p = qi qj and then p qk, with w >= 0. */
static inline QN_QUAT QN_S(quat_of_euler)(const QN_REAL t[3], int i, int j, int k)
{
    QN_REAL ca, sa, cb, sb, cg, sg, p[4], r[4];
    const int m = 3 - i - j, u = (k + 1) % 3, v = (k + 2) % 3;
    QN_QUAT q;
    /* the NaN of an invalid input, not one of the products' (whose sign is the operation
     * order's): the same bits as the batch kernel */
    if (!(isfinite(t[0]) && isfinite(t[1]) && isfinite(t[2])))
        return QN_S(nan_quat);
    QN_S(qn_sincos)(t[0] / 2, &sa, &ca);
    QN_S(qn_sincos)(t[1] / 2, &sb, &cb);
    QN_S(qn_sincos)(t[2] / 2, &sg, &cg);
    /* p = qi(t0) qj(t1): e_i e_j = +-e_m, + when (i, j, m) is cyclic */
    p[3] = ca * cb;
    p[i] = sa * cb;
    p[j] = ca * sb;
    p[m] = (j - i + 3) % 3 == 1 ? sa * sb : -(sa * sb);
    /* r = p qk(t2), with e_u e_k = -e_v and e_v e_k = e_u for the cyclic (k, u, v) */
    r[3] = p[3] * cg - p[k] * sg;
    r[k] = p[k] * cg + p[3] * sg;
    r[u] = p[u] * cg + p[v] * sg;
    r[v] = p[v] * cg - p[u] * sg;
    if (r[3] < 0) {
        r[0] = -r[0];
        r[1] = -r[1];
        r[2] = -r[2];
        r[3] = -r[3];
    }
    q.x = r[0];
    q.y = r[1];
    q.z = r[2];
    q.w = r[3];
    return q;
}

/* 3-2-1 is the intrinsic sequence z-y-x: the same code as qn_quat_to_euler(q, "ZYX"),
 * so the same bits, and as fast as a routine of its own where the compiler inlines the
 * helpers (-O2, -O3; not -Os) and the constant axes specialize them. */
QN_YPR QN_S(qn_quat_to_ypr)(QN_QUAT q)
{
    QN_YPR r;
    QN_REAL t[3];
    if (!QN_S(euler_of_quat)(q, 2, 1, 0, 0, t))
        return QN_S(nan_ypr);
    r.yaw = t[0];
    r.pitch = t[1];
    r.roll = t[2];
    return r;
}

QN_QUAT QN_S(qn_ypr_to_quat)(QN_YPR ypr)
{
    /* q = qz(yaw) qy(pitch) qx(roll) */
    const QN_REAL t[3] = {ypr.yaw, ypr.pitch, ypr.roll};
    return QN_S(quat_of_euler)(t, 2, 1, 0);
}

/* The angles of the intrinsic sequence i-j-k in the order of the sequence asked for: the
 * intrinsic one (ext = 0), or the extrinsic one that is it reversed (ext = 1); NaN for an
 * invalid q. The single-value and the batch functions (their lanes that need it) alike. */
static QN_EULER QN_S(euler_angles)(QN_QUAT q, int i, int j, int k, int ext)
{
    QN_EULER r;
    QN_REAL t[3];
    if (!QN_S(euler_of_quat)(q, i, j, k, ext, t))
        return QN_S(nan_euler);
    r.first = t[ext ? 2 : 0];
    r.second = t[1];
    r.third = t[ext ? 0 : 2];
    return r;
}

/* The quaternion of angles a[0..2] in the order of the sequence asked for (as
 * euler_angles) */
static QN_QUAT QN_S(euler_quat)(const QN_REAL a[3], int i, int j, int k, int ext)
{
    const QN_REAL t[3] = {a[ext ? 2 : 0], a[1], a[ext ? 0 : 2]};
    return QN_S(quat_of_euler)(t, i, j, k);
}

/* The public functions take any sequence: an extrinsic a0-a1-a2 is the intrinsic
 * a2-a1-a0 with the angles reversed (qn_seq_intrinsic, euler_seq.h). */
QN_EULER QN_S(qn_quat_to_euler)(QN_QUAT q, qn_euler_seq seq)
{
    int ax[3];
    if (!qn_seq_intrinsic(seq, ax))
        return QN_S(nan_euler);
    return QN_S(euler_angles)(q, ax[0], ax[1], ax[2], seq.extrinsic);
}

QN_QUAT QN_S(qn_euler_to_quat)(QN_EULER angles, qn_euler_seq seq)
{
    const QN_REAL a[3] = {angles.first, angles.second, angles.third};
    int ax[3];
    if (!qn_seq_intrinsic(seq, ax))
        return QN_S(nan_quat);
    return QN_S(euler_quat)(a, ax[0], ax[1], ax[2], seq.extrinsic);
}

int QN_S(qn_gimbal_locked)(QN_QUAT q, qn_euler_seq seq, QN_REAL tol)
{
    QN_REAL z[5], z1, z2;
    int ax[3];
    if (!qn_seq_intrinsic(seq, ax) || !QN_S(euler_terms)(q, ax[0], ax[1], ax[2], z))
        return 0;
    /* |Z1|, |Z2| are cos b +- sin b (Tait-Bryan) or cos b, sin b (proper) times |q|:
     * the distance of the middle angle to the lock is 2 atan2(smaller, larger),
     * and hypot keeps it non-zero unless Z1 or Z2 is exactly zero, which is
     * where qn_quat_to_euler applies its lock rule */
    z1 = QN_M(hypot)(z[0], z[1]);
    z2 = QN_M(hypot)(z[2], z[3]);
    return 2 * QN_S(qn_atan2)(QN_M(fmin)(z1, z2), QN_M(fmax)(z1, z2)) <= tol;
}

/*
 * DCMs to Euler angles and back, directly: through the quaternion, the angles
 * near the lock would lose the conditioning that the entries of C give them.
 * A permutation argument (as Bernardes & Viollet 2022 use for quaternions)
 * maps every intrinsic sequence i-j-k onto 3-2-1 (z-y-x, Tait-Bryan) or 3-2-3
 * (z-y-z, proper Euler): with m the axis that is neither i nor j and P the
 * permutation matrix with P e_z = e_i, P e_y = e_j, P e_x = e_m, the matrix
 * M = P^T C P, M[a][b] = C[p[a]][p[b]] with p = {m, j, i}, is the DCM of the
 * canonical sequence for the same angles when det P = +1 ((i, j, m) not
 * cyclic, as z-y-x) and for the negated angles when det P = -1 (flip), since
 * P^T R_{P a}(t) P = R_a(det(P) t) for the elementary rotations of quatnav.h.
 * Solving M for a negated Tait-Bryan triple, which is still in range, negates
 * the sine terms of each atan2; for proper Euler -(a, b, g) is the rotation
 * (pi - a, b, pi - g) with the middle angle in [0, pi], so the cosine terms of
 * the outer angles change sign instead (and at the lock, where only a +- g is
 * left, the sine term again).
 *
 * 3-2-1 (qn_ypr_to_dcm): row 0 of M is cos b [cos a, sin a] and -sin b, which
 * gives b and a; rows 1 and 2 contain
 *     (M11 + M20) + i(M10 - M21) = (1 + sin b) e^{i(g - a)}
 *     (M11 - M20) - i(M10 + M21) = (1 - sin b) e^{i(g + a)}
 * 3-2-3: M = [[cg cb ca - sg sa, cg cb sa + sg ca, -cg sb],
 *             [-sg cb ca - cg sa, cg ca - sg cb sa, sg sb],
 *             [sb ca, sb sa, cb]]; row 2 gives b and a, and the upper block
 *     (M11 + M00) + i(M01 - M10) = (1 + cos b) e^{i(a + g)}
 *     (M11 - M00) - i(M01 + M10) = (1 - cos b) e^{i(a - g)}.
 * Of each pair the one on the side of b has modulus >= 1 and so a
 * well-conditioned argument; multiplied by e^{-+ia} (from row 0 or row 2) it
 * gives g in one atan2. Near the lock a and g are then individually as
 * uncertain as C makes them, but g -+ a is exact, so the DCM of the result
 * reproduces C to rounding. At the exact lock (the two entries that are
 * multiples of cos b in row 0, or of sin b in row 2, exactly 0) row 1 holds
 * the whole heading: it goes into the first angle, or with zero_first into
 * the third (as euler_of_quat).
 */
#define M(a, b) c[p[a]][p[b]]

/* The angles t[0..2] of the intrinsic sequence i-j-k of C; 0 for an invalid C. */
static inline int QN_S(euler_of_dcm)(QN_DCM C, int i, int j, int k, int zero_first, QN_REAL t[3])
{
    const int p[3] = {3 - i - j, j, i}, flip = (j - i + 3) % 3 == 1;
    QN_REAL(*c)[3] = C.m; /* C is a copy: no const, no casts */
    QN_REAL re, im, x, y, lock;
    if (!QN_S(dcm_valid)(&C))
        return 0;
    if (i != k) {
        t[1] = QN_S(qn_atan2)(flip ? M(0, 2) : -M(0, 2),
                              QN_M(sqrt)(M(0, 0) * M(0, 0) + M(0, 1) * M(0, 1)));
        if (M(0, 0) == 0 && M(0, 1) == 0) { /* M = R1(g) R2(+-pi/2) R3(a): row 1 has g -+ a */
            im = zero_first && M(0, 2) <= 0 ? M(1, 0) : -M(1, 0);
            lock = QN_S(arg)(flip ? -im : im, M(1, 1));
        } else {
            t[0] = QN_S(arg)(flip ? -M(0, 1) : M(0, 1), M(0, 0));
            if (M(0, 2) <= 0) {
                re = M(1, 1) + M(2, 0);
                im = M(1, 0) - M(2, 1);
                y = re * M(0, 1) + im * M(0, 0);
                x = re * M(0, 0) - im * M(0, 1);
            } else {
                re = M(1, 1) - M(2, 0);
                im = -(M(1, 0) + M(2, 1));
                y = im * M(0, 0) - re * M(0, 1);
                x = re * M(0, 0) + im * M(0, 1);
            }
            t[2] = QN_S(arg)(flip ? -y : y, x);
            return 1;
        }
    } else {
        t[1] = QN_S(qn_atan2)(QN_M(sqrt)(M(2, 0) * M(2, 0) + M(2, 1) * M(2, 1)), M(2, 2));
        if (M(2, 0) == 0 && M(2, 1) == 0) { /* M = R3(a +- g) up to signs: row 1 */
            im = zero_first && M(2, 2) < 0 ? M(1, 0) : -M(1, 0);
            lock = QN_S(arg)(flip ? -im : im, M(1, 1));
        } else {
            t[0] = QN_S(arg)(M(2, 1), flip ? -M(2, 0) : M(2, 0));
            if (M(2, 2) >= 0) { /* g = arg of (1 + cos b) e^{i(a + g)} e^{-ia} */
                re = M(1, 1) + M(0, 0);
                im = M(0, 1) - M(1, 0);
                y = im * M(2, 0) - re * M(2, 1);
                x = re * M(2, 0) + im * M(2, 1);
            } else { /* g = arg of e^{ia} conj((1 - cos b) e^{i(a - g)}) */
                re = M(1, 1) - M(0, 0);
                im = -(M(0, 1) + M(1, 0));
                y = M(2, 1) * re - M(2, 0) * im;
                x = M(2, 0) * re + M(2, 1) * im;
            }
            t[2] = QN_S(arg)(y, flip ? -x : x);
            return 1;
        }
    }
    t[0] = zero_first ? 0 : lock;
    t[2] = zero_first ? lock : 0;
    return 1;
}

/* The DCM of the angles t[0..2] of the intrinsic sequence i-j-k,
 * C = Rk(t2) Rj(t1) Ri(t0), as the canonical M above. */
static inline QN_DCM QN_S(dcm_of_euler)(const QN_REAL t[3], int i, int j, int k)
{
    const int p[3] = {3 - i - j, j, i}, flip = (j - i + 3) % 3 == 1;
    QN_DCM C;
    QN_REAL(*c)[3] = C.m;
    QN_REAL ca, sa, cb, sb, cg, sg;
    /* row 0 of 3-2-1 lacks g and M02 lacks a: a non-finite angle must not leave them finite */
    if (!(isfinite(t[0]) && isfinite(t[1]) && isfinite(t[2])))
        return QN_S(nan_dcm)();
    QN_S(qn_sincos)(t[0], &sa, &ca);
    QN_S(qn_sincos)(t[1], &sb, &cb);
    QN_S(qn_sincos)(t[2], &sg, &cg);
    if (flip) {
        sa = -sa;
        sb = -sb;
        sg = -sg;
    }
    if (i != k) {
        M(0, 0) = cb * ca;
        M(0, 1) = cb * sa;
        M(0, 2) = -sb;
        M(1, 0) = sg * sb * ca - cg * sa;
        M(1, 1) = sg * sb * sa + cg * ca;
        M(1, 2) = sg * cb;
        M(2, 0) = cg * sb * ca + sg * sa;
        M(2, 1) = cg * sb * sa - sg * ca;
        M(2, 2) = cg * cb;
    } else {
        M(0, 0) = cg * cb * ca - sg * sa;
        M(0, 1) = cg * cb * sa + sg * ca;
        M(0, 2) = -(cg * sb);
        M(1, 0) = -(sg * cb * ca) - cg * sa;
        M(1, 1) = cg * ca - sg * cb * sa;
        M(1, 2) = sg * sb;
        M(2, 0) = sb * ca;
        M(2, 1) = sb * sa;
        M(2, 2) = cb;
    }
    return C;
}
#undef M

/* 3-2-1 is the intrinsic z-y-x, as for quaternions: the same code as
 * qn_dcm_to_euler(C, "ZYX") and qn_euler_to_dcm(ypr, "ZYX"), so the same bits. */
QN_DCM QN_S(qn_ypr_to_dcm)(QN_YPR ypr)
{
    const QN_REAL t[3] = {ypr.yaw, ypr.pitch, ypr.roll};
    return QN_S(dcm_of_euler)(t, 2, 1, 0);
}

QN_YPR QN_S(qn_dcm_to_ypr)(QN_DCM C)
{
    QN_YPR r;
    QN_REAL t[3];
    if (!QN_S(euler_of_dcm)(C, 2, 1, 0, 0, t))
        return QN_S(nan_ypr);
    r.yaw = t[0];
    r.pitch = t[1];
    r.roll = t[2];
    return r;
}

/* Any sequence, as qn_quat_to_euler and qn_euler_to_quat: an extrinsic one is the
 * reversed intrinsic one with the angles reversed, and its own third angle is the
 * one set to 0 at the lock. */
QN_EULER QN_S(qn_dcm_to_euler)(QN_DCM C, qn_euler_seq seq)
{
    QN_EULER r;
    QN_REAL t[3];
    int ax[3];
    if (!qn_seq_intrinsic(seq, ax) ||
        !QN_S(euler_of_dcm)(C, ax[0], ax[1], ax[2], seq.extrinsic, t))
        return QN_S(nan_euler);
    r.first = t[seq.extrinsic ? 2 : 0];
    r.second = t[1];
    r.third = t[seq.extrinsic ? 0 : 2];
    return r;
}

QN_DCM QN_S(qn_euler_to_dcm)(QN_EULER angles, qn_euler_seq seq)
{
    int ax[3];
    const int ext = seq.extrinsic;
    const QN_REAL t[3] = {ext ? angles.third : angles.first, angles.second,
                          ext ? angles.first : angles.third};
    if (!qn_seq_intrinsic(seq, ax))
        return QN_S(nan_dcm)();
    return QN_S(dcm_of_euler)(t, ax[0], ax[1], ax[2]);
}
