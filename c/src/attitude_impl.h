/*
 * attitude_impl.h — the attitude formulas, written once for both precisions.
 *
 * Included twice by attitude.c: once with QN_REAL = double and once with
 * QN_REAL = float. QN_S(name) appends the precision's suffix to a type or
 * function name (qn_quat / qn_quatf), QN_M(fn) picks the <math.h> function
 * (sqrt / sqrtf). Not a public header.
 */

#include "atan2_impl.h"

#define QN_QUAT QN_S(qn_quat)
#define QN_VEC3 QN_S(qn_vec3)
#define QN_YPR QN_S(qn_ypr)
#define QN_DCM QN_S(qn_dcm)
#define QN_AXIS_ANGLE QN_S(qn_axis_angle)
#define QN_EULER QN_S(qn_euler)
#define QN_C(x) ((QN_REAL)(x))

static const QN_QUAT QN_S(nan_quat) = {NAN, NAN, NAN, NAN};
static const QN_YPR QN_S(nan_ypr) = {NAN, NAN, NAN};
static const QN_EULER QN_S(nan_euler) = {NAN, NAN, NAN};
static const QN_VEC3 QN_S(nan_vec3) = {NAN, NAN, NAN};

static QN_DCM QN_S(nan_dcm)(void)
{
    QN_DCM C;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C.m[i][j] = NAN;
    return C;
}

/* The squared norm of v[0..n-1] * 2^-*e. When the squares would overflow, or
 * underflow far enough to cost digits, v is scaled in place by the exact power
 * of two 2^-*e (every conversion is scale-invariant, so results are unchanged);
 * otherwise *e = 0. Returns 0 for a zero or non-finite v. */
static QN_REAL QN_S(scale_norm2)(QN_REAL *v, int n, int *e)
{
    QN_REAL n2 = 0, m = 0;
    int i;
    *e = 0;
    for (i = 0; i < n; i++)
        n2 += v[i] * v[i];
    if (n2 >= QN_NORM2_LO && n2 <= QN_NORM2_HI) /* false for NaN */
        return n2;
    for (i = 0; i < n; i++) {
        if (!isfinite(v[i]))
            return 0;
        m = QN_M(fmax)(m, QN_M(fabs)(v[i]));
    }
    if (m == 0)
        return 0;
    QN_M(frexp)(m, e);
    n2 = 0;
    for (i = 0; i < n; i++) {
        v[i] = QN_M(ldexp)(v[i], -*e);
        n2 += v[i] * v[i];
    }
    return n2;
}

/* atan2 with the result folded into (-pi, pi]: atan2 gives -pi for a -0 or
 * vanishing negative imaginary part, the same angle as +pi. */
static QN_REAL QN_S(arg)(QN_REAL im, QN_REAL re)
{
    QN_REAL a = QN_S(fast_atan2)(im, re);
    return a <= -QN_C(QN_PI_LITERAL) ? QN_C(QN_PI_LITERAL) : a;
}

/* A DCM is accepted when det(C) is positive and finite; this rejects
 * non-finite entries, singular matrices and reflections in one test. */
static int QN_S(dcm_valid)(const QN_DCM *C)
{
    const QN_REAL(*m)[3] = C->m;
    QN_REAL det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                  m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                  m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    return det > 0 && det <= QN_REAL_MAX;
}

/* v / |v| with the sign that makes the scalar part non-negative. */
static QN_QUAT QN_S(unit_positive)(const QN_REAL v[4])
{
    QN_QUAT q;
    QN_REAL k = 1 / QN_M(sqrt)(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (v[3] < 0)
        k = -k;
    q.x = v[0] * k;
    q.y = v[1] * k;
    q.z = v[2] * k;
    q.w = v[3] * k;
    return q;
}

QN_QUAT QN_S(qn_axis_angle_to_quat)(QN_VEC3 axis, QN_REAL angle)
{
    QN_QUAT q;
    QN_REAL e[3] = {axis.x, axis.y, axis.z};
    QN_REAL n2, s;
    int ex;
    /* e is scaled to a normal range, so e/|e| is exact to rounding even for a subnormal axis */
    n2 = QN_S(scale_norm2)(e, 3, &ex);
    if (n2 == 0 || !isfinite(angle))
        return QN_S(nan_quat);
    s = QN_M(sin)(angle / 2) / QN_M(sqrt)(n2);
    q.x = e[0] * s;
    q.y = e[1] * s;
    q.z = e[2] * s;
    q.w = QN_M(cos)(angle / 2);
    return q;
}

QN_AXIS_ANGLE QN_S(qn_quat_to_axis_angle)(QN_QUAT q)
{
    QN_AXIS_ANGLE r;
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    QN_REAL s, k, t;
    int ex;
    if (QN_S(scale_norm2)(v, 4, &ex) == 0) {
        r.axis.x = r.axis.y = r.axis.z = r.angle = NAN;
        return r;
    }
    /* the vector part alone may still be tiny next to w: scale it on its own, and undo
     * that scale only for the angle, 2 atan2(|v|, |w|), which keeps full relative
     * precision for tiny angles (2 acos(w) loses all of it); a subnormal |v| is not
     * rounded first: atan2 is |v|/|w| there (|w| is near 1) */
    s = QN_M(sqrt)(QN_S(scale_norm2)(v, 3, &ex));
    t = QN_M(ldexp)(s, ex);
    r.angle = t < QN_REAL_MIN ? QN_M(ldexp)(2 * s / QN_M(fabs)(v[3]), ex)
                              : 2 * QN_S(fast_atan2)(t, QN_M(fabs)(v[3]));
    if (s == 0) {
        r.axis.x = 0;
        r.axis.y = 0;
        r.axis.z = 1;
        return r;
    }
    k = v[3] < 0 ? -s : s;
    r.axis.x = v[0] / k;
    r.axis.y = v[1] / k;
    r.axis.z = v[2] / k;
    return r;
}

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
    t[1] = i == k ? QN_S(fast_atan2)(2 * p, n1 - n2) : QN_S(fast_atan2)(z[4], p);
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
    QN_REAL ca = QN_M(cos)(t[0] / 2), sa = QN_M(sin)(t[0] / 2);
    QN_REAL cb = QN_M(cos)(t[1] / 2), sb = QN_M(sin)(t[1] / 2);
    QN_REAL cg = QN_M(cos)(t[2] / 2), sg = QN_M(sin)(t[2] / 2);
    QN_REAL p[4], r[4];
    const int m = 3 - i - j, u = (k + 1) % 3, v = (k + 2) % 3;
    QN_QUAT q;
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
 * so the same bits, and as fast as a routine of its own: the helpers are inline
 * and the constant axes specialize them (measured at -O2 and -O3; -Os does not
 * inline them and costs ~15%). */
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

/* The public functions take any sequence: an extrinsic a0-a1-a2 is the intrinsic
 * a2-a1-a0 with the angles reversed (qn_seq_intrinsic, attitude.c). */
QN_EULER QN_S(qn_quat_to_euler)(QN_QUAT q, qn_euler_seq seq)
{
    QN_EULER r;
    QN_REAL t[3];
    int ax[3];
    const int ext = seq.extrinsic;
    if (!qn_seq_intrinsic(seq, ax) || !QN_S(euler_of_quat)(q, ax[0], ax[1], ax[2], ext, t))
        return QN_S(nan_euler);
    r.first = t[ext ? 2 : 0];
    r.second = t[1];
    r.third = t[ext ? 0 : 2];
    return r;
}

QN_QUAT QN_S(qn_euler_to_quat)(QN_EULER angles, qn_euler_seq seq)
{
    QN_REAL t[3];
    int ax[3];
    const int ext = seq.extrinsic;
    if (!qn_seq_intrinsic(seq, ax))
        return QN_S(nan_quat);
    t[0] = ext ? angles.third : angles.first;
    t[1] = angles.second;
    t[2] = ext ? angles.first : angles.third;
    return QN_S(quat_of_euler)(t, ax[0], ax[1], ax[2]);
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
    return 2 * QN_S(fast_atan2)(QN_M(fmin)(z1, z2), QN_M(fmax)(z1, z2)) <= tol;
}

/* Modified Rodrigues parameters and Gibbs vectors as in Shuster 1993 ("A survey
 * of attitude representations", J. Astronautical Sciences 41(4)). MRP p =
 * v / (|q| + |w|) on the side w >= 0: of p and its shadow -p/|p|^2 (Schaub &
 * Junkins 1996, J. Astronautical Sciences 44(1)) the one with |p| <= 1. */
QN_VEC3 QN_S(qn_quat_to_mrp)(QN_QUAT q)
{
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    QN_REAL n2, den;
    QN_VEC3 p;
    int e;
    n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0)
        return QN_S(nan_vec3);
    den = QN_M(sqrt)(n2) + QN_M(fabs)(v[3]);
    if (v[3] < 0)
        den = -den;
    p.x = v[0] / den;
    p.y = v[1] / den;
    p.z = v[2] / den;
    return p;
}

QN_QUAT QN_S(qn_mrp_to_quat)(QN_VEC3 p)
{
    QN_QUAT q;
    QN_REAL n, k;
    if (!(isfinite(p.x) && isfinite(p.y) && isfinite(p.z)))
        return QN_S(nan_quat);
    n = p.x * p.x + p.y * p.y + p.z * p.z; /* inf for |p| beyond the squares' range */
    k = 2 / (1 + n);
    q.x = p.x * k;
    q.y = p.y * k;
    q.z = p.z * k;
    q.w = isinf(n) ? -1 : (1 - n) / (1 + n); /* |p| -> inf is a turn of 360 degrees */
    return q;
}

QN_VEC3 QN_S(qn_quat_to_gibbs)(QN_QUAT q)
{
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    QN_VEC3 g;
    int e;
    if (QN_S(scale_norm2)(v, 4, &e) == 0)
        return QN_S(nan_vec3);
    /* the ratio of the given components (scaling them could only lose bits);
     * at w == 0, +-inf where v is non-zero and 0 (not 0/0) where it is zero */
    g.x = q.w == 0 && q.x == 0 ? 0 : q.x / q.w;
    g.y = q.w == 0 && q.y == 0 ? 0 : q.y / q.w;
    g.z = q.w == 0 && q.z == 0 ? 0 : q.z / q.w;
    return g;
}

QN_QUAT QN_S(qn_gibbs_to_quat)(QN_VEC3 g)
{
    QN_REAL v[4] = {g.x, g.y, g.z, 1};
    int e, i;
    if (isnan(g.x) || isnan(g.y) || isnan(g.z))
        return QN_S(nan_quat);
    if (isinf(g.x) || isinf(g.y) || isinf(g.z)) { /* 180 degrees */
        for (i = 0; i < 3; i++)
            v[i] = isinf(v[i]) ? QN_M(copysign)(1, v[i]) : 0;
        v[3] = 0;
    }
    QN_S(scale_norm2)(v, 4, &e); /* [g, 1] scaled so that |g|^2 cannot overflow */
    return QN_S(unit_positive)(v);
}

QN_DCM QN_S(qn_quat_to_dcm)(QN_QUAT q)
{
    QN_DCM C;
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    QN_REAL n2, s, xs, ys, zs, wx, wy, wz, xx, xy, xz, yy, yz, zz;
    int e;
    n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0)
        return QN_S(nan_dcm)();
    s = 2 / n2; /* AN002 §3 for q/|q| */
    xs = v[0] * s;
    ys = v[1] * s;
    zs = v[2] * s;
    wx = v[3] * xs;
    wy = v[3] * ys;
    wz = v[3] * zs;
    xx = v[0] * xs;
    xy = v[0] * ys;
    xz = v[0] * zs;
    yy = v[1] * ys;
    yz = v[1] * zs;
    zz = v[2] * zs;
    C.m[0][0] = 1 - (yy + zz);
    C.m[0][1] = xy + wz;
    C.m[0][2] = xz - wy;
    C.m[1][0] = xy - wz;
    C.m[1][1] = 1 - (xx + zz);
    C.m[1][2] = yz + wx;
    C.m[2][0] = xz + wy;
    C.m[2][1] = yz - wx;
    C.m[2][2] = 1 - (xx + yy);
    return C;
}

/*
 * Largest-pivot DCM to quaternion (Shepperd 1978, "Quaternion from rotation
 * matrix", J. Guidance 1(3); Markley 2008, "Unit quaternion from rotation
 * matrix", J. Guidance 31(2)): of 4w^2 = 1 + tr, 4x^2 = 1 + 2 C00 - tr, ...
 * take the largest (at least 1), build that column of 4 q q^T from sums and
 * differences of C, and normalize it.
 */
QN_QUAT QN_S(qn_dcm_to_quat)(QN_DCM C)
{
    /* the ten sums and differences that make up the four columns of 4 q q^T:
     * 4w(x, y, z, w) = (d0, d1, d2, tw), 4x(x, y, z, w) = (tx, s2, s1, d0), ... */
    static const unsigned char column[4][4] = {{0, 1, 2, 6}, {7, 5, 4, 0}, {5, 8, 3, 1}, {4, 3, 9, 2}};
    QN_REAL(*m)[3] = C.m; /* C is a copy: no const, no casts */
    QN_REAL tr = m[0][0] + m[1][1] + m[2][2];
    QN_REAL t[10], v[4];
    int pivot, i;
    if (!QN_S(dcm_valid)(&C))
        return QN_S(nan_quat);
    t[0] = m[1][2] - m[2][1]; /* d0 = 4wx */
    t[1] = m[2][0] - m[0][2]; /* d1 = 4wy */
    t[2] = m[0][1] - m[1][0]; /* d2 = 4wz */
    t[3] = m[1][2] + m[2][1]; /* s0 = 4yz */
    t[4] = m[2][0] + m[0][2]; /* s1 = 4xz */
    t[5] = m[0][1] + m[1][0]; /* s2 = 4xy */
    t[6] = 1 + tr;            /* tw = 4w^2 */
    t[7] = 1 + m[0][0] - m[1][1] - m[2][2];
    t[8] = 1 - m[0][0] + m[1][1] - m[2][2];
    t[9] = 1 - m[0][0] - m[1][1] + m[2][2];
    /* the largest of 4w^2, 4x^2, 4y^2, 4z^2, chosen without branches: in a batch
     * of unrelated matrices the pivot is unpredictable */
    pivot = t[7] > t[6] ? 1 : 0;
    pivot = t[8] > t[6 + pivot] ? 2 : pivot;
    pivot = t[9] > t[6 + pivot] ? 3 : pivot;
    for (i = 0; i < 4; i++)
        v[i] = t[column[pivot][i]];
    return QN_S(unit_positive)(v);
}

/*
 * The eigenvector of a symmetric 4x4 matrix K for its largest eigenvalue, by
 * cyclic Jacobi rotations (Golub & Van Loan, Matrix Computations, §8.5), as a
 * unit quaternion with w >= 0. Returns NaN when that eigenvalue is not simple
 * to working precision (then the eigenvector, and the attitude, is not unique).
 */
static QN_QUAT QN_S(top_eigenvector)(QN_REAL K[4][4])
{
    QN_REAL V[4][4], col[4], gap;
    int i, j, p, r, sweep, best;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            V[i][j] = (i == j);
    for (sweep = 0; sweep < 32; sweep++) {
        QN_REAL off = 0, diag = 0;
        for (i = 0; i < 4; i++) {
            diag += K[i][i] * K[i][i];
            for (j = i + 1; j < 4; j++)
                off += K[i][j] * K[i][j];
        }
        if (off <= QN_EPSILON * QN_EPSILON * QN_EPSILON * QN_EPSILON * diag) /* below rounding */
            break;
        for (p = 0; p < 3; p++) {
            for (r = p + 1; r < 4; r++) {
                QN_REAL theta, t, c, s, tau;
                int k;
                if (K[p][r] == 0)
                    continue;
                /* the rotation that zeroes K[p][r], with |angle| <= pi/4 */
                theta = (K[r][r] - K[p][p]) / (2 * K[p][r]);
                t = 1 / (QN_M(fabs)(theta) + QN_M(sqrt)(theta * theta + 1));
                if (theta < 0)
                    t = -t;
                c = 1 / QN_M(sqrt)(t * t + 1);
                s = t * c;
                tau = s / (1 + c);
                K[p][p] -= t * K[p][r];
                K[r][r] += t * K[p][r];
                K[p][r] = K[r][p] = 0;
                for (k = 0; k < 4; k++) {
                    QN_REAL kp, kr;
                    if (k != p && k != r) {
                        kp = K[k][p];
                        kr = K[k][r];
                        K[k][p] = K[p][k] = kp - s * (kr + tau * kp);
                        K[k][r] = K[r][k] = kr + s * (kp - tau * kr);
                    }
                    kp = V[k][p];
                    kr = V[k][r];
                    V[k][p] = kp - s * (kr + tau * kp);
                    V[k][r] = kr + s * (kp - tau * kr);
                }
            }
        }
    }
    best = 0;
    for (i = 1; i < 4; i++)
        if (K[i][i] > K[best][best])
            best = i;
    gap = QN_C(INFINITY);
    for (i = 0; i < 4; i++)
        if (i != best)
            gap = QN_M(fmin)(gap, K[best][best] - K[i][i]);
    if (!(gap > 8 * QN_EPSILON * QN_M(fabs)(K[best][best])))
        return QN_S(nan_quat);
    for (i = 0; i < 4; i++)
        col[i] = V[i][best];
    return QN_S(unit_positive)(col);
}

/*
 * The attitude q maximizing tr(A(q) B^T), A(q) = qn_quat_to_dcm(q): the
 * solution of Wahba's problem for B = sum w b r^T (Davenport's q-method), and
 * for B = C the nearest rotation to C. Davenport's matrix, scalar last:
 *     K = [[B + B^T - tr(B) I, z], [z^T, tr(B)]],  z = [B12 - B21, B20 - B02, B01 - B10].
 */
static QN_QUAT QN_S(davenport)(QN_REAL B[3][3])
{
    QN_REAL K[4][4];
    QN_REAL tr = B[0][0] + B[1][1] + B[2][2];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            K[i][j] = B[i][j] + B[j][i] - (i == j ? tr : 0);
    K[0][3] = K[3][0] = B[1][2] - B[2][1];
    K[1][3] = K[3][1] = B[2][0] - B[0][2];
    K[2][3] = K[3][2] = B[0][1] - B[1][0];
    K[3][3] = tr;
    return QN_S(top_eigenvector)(K);
}

/* Nearest rotation (Frobenius norm) to C: Bar-Itzhack 2000, "New method for
 * extracting the quaternion from a rotation matrix", J. Guidance 23(6), which is
 * Davenport's q-method with B = C; det(C) > 0 makes the eigenvalue simple. */
QN_QUAT QN_S(qn_dcm_to_quat_nearest)(QN_DCM C)
{
    if (!QN_S(dcm_valid)(&C))
        return QN_S(nan_quat);
    return QN_S(davenport)(C.m);
}

QN_DCM QN_S(qn_ypr_to_dcm)(QN_YPR ypr)
{
    QN_DCM C;
    QN_REAL cy = QN_M(cos)(ypr.yaw), sy = QN_M(sin)(ypr.yaw);
    QN_REAL cp = QN_M(cos)(ypr.pitch), sp = QN_M(sin)(ypr.pitch);
    QN_REAL cr = QN_M(cos)(ypr.roll), sr = QN_M(sin)(ypr.roll);
    /* row 0 lacks roll and C02 lacks yaw: a non-finite angle must not leave them finite */
    if (!(isfinite(ypr.yaw) && isfinite(ypr.pitch) && isfinite(ypr.roll)))
        return QN_S(nan_dcm)();
    C.m[0][0] = cp * cy;
    C.m[0][1] = cp * sy;
    C.m[0][2] = -sp;
    C.m[1][0] = sr * sp * cy - cr * sy;
    C.m[1][1] = sr * sp * sy + cr * cy;
    C.m[1][2] = sr * cp;
    C.m[2][0] = cr * sp * cy + sr * sy;
    C.m[2][1] = cr * sp * sy - sr * cy;
    C.m[2][2] = cr * cp;
    return C;
}

/*
 * DCM to 3-2-1 angles. Row 0 of C is cos(pitch) [cos yaw, sin yaw] and
 * -sin(pitch), which gives pitch and yaw. For roll, rows 1 and 2 contain
 *     (C11 + C20) + i(C10 - C21) = (1 + sin pitch) e^{i(roll - yaw)}
 *     (C11 - C20) - i(C10 + C21) = (1 - sin pitch) e^{i(roll + yaw)}
 * of which the one on the side of the pitch has modulus >= 1 and so a
 * well-conditioned argument; multiplied by e^{+-i yaw} (row 0) it gives roll in
 * one atan2. Near the lock yaw and roll are then individually as uncertain as
 * C makes them, but roll -+ yaw is exact, so ypr_to_dcm(result) reproduces C.
 */
QN_YPR QN_S(qn_dcm_to_ypr)(QN_DCM C)
{
    QN_REAL(*m)[3] = C.m; /* C is a copy: no const, no casts */
    QN_YPR r;
    QN_REAL re, im;
    if (!QN_S(dcm_valid)(&C))
        return QN_S(nan_ypr);
    r.pitch = QN_S(fast_atan2)(-m[0][2], QN_M(sqrt)(m[0][0] * m[0][0] + m[0][1] * m[0][1]));
    if (m[0][0] == 0 && m[0][1] == 0) { /* exact lock: C = R2(+-90) R3(yaw) */
        r.roll = 0;
        r.yaw = QN_S(arg)(-m[1][0], m[1][1]);
        return r;
    }
    r.yaw = QN_S(arg)(m[0][1], m[0][0]);
    if (m[0][2] <= 0) {
        re = m[1][1] + m[2][0];
        im = m[1][0] - m[2][1];
        r.roll = QN_S(arg)(re * m[0][1] + im * m[0][0], re * m[0][0] - im * m[0][1]);
    } else {
        re = m[1][1] - m[2][0];
        im = -(m[1][0] + m[2][1]);
        r.roll = QN_S(arg)(im * m[0][0] - re * m[0][1], re * m[0][0] + im * m[0][1]);
    }
    return r;
}

QN_QUAT QN_S(qn_quat_rate)(QN_QUAT q, QN_VEC3 omega_body)
{
    QN_QUAT qdot;
    const QN_REAL wx = omega_body.x, wy = omega_body.y, wz = omega_body.z;
    if (!(isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w) && isfinite(wx) &&
          isfinite(wy) && isfinite(wz)) ||
        (q.x == 0 && q.y == 0 && q.z == 0 && q.w == 0))
        return QN_S(nan_quat);
    /* AN002 §5: qdot = 1/2 Xi(q) omega */
    qdot.x = QN_C(0.5) * (q.w * wx - q.z * wy + q.y * wz);
    qdot.y = QN_C(0.5) * (q.z * wx + q.w * wy - q.x * wz);
    qdot.z = QN_C(0.5) * (-q.y * wx + q.x * wy + q.w * wz);
    qdot.w = QN_C(-0.5) * (q.x * wx + q.y * wy + q.z * wz);
    return qdot;
}

