/*
 * common.h — what every attitude formula of this folder uses, for the
 * precision being instantiated: the short names of the value types, the NaN
 * results of invalid inputs, the power-of-two rescaling of squared norms, the
 * checks of DCMs, and atan2, sin and cos (the one-lane backend of
 * c/src/simd/scalar.h, the same text as the batch kernels' vector functions).
 *
 * Included by attitude.c once per precision, with QN_REAL = double or float;
 * QN_S(name) appends the precision's suffix to a type or function name (qn_quat /
 * qn_quatf), QN_M(fn) picks the <math.h> function (sqrt / sqrtf). Not a public
 * header.
 */

#define QN_QUAT QN_S(qn_quat)
#define QN_VEC3 QN_S(qn_vec3)
#define QN_YPR QN_S(qn_ypr)
#define QN_DCM QN_S(qn_dcm)
#define QN_MAT3 QN_S(qn_mat3)
#define QN_AXIS_ANGLE QN_S(qn_axis_angle)
#define QN_EULER QN_S(qn_euler)
#define QN_C(x) ((QN_REAL)(x))

/* atan2, sin and cos: the one-lane backend, and its FMA build where there is one */
#include "../simd/scalar.h"
#if defined(QN_SIMD_AVX2)
#define QN_ONE_LANE_FMA
#include "../simd/scalar.h"
#undef QN_ONE_LANE_FMA
#define QN_ONE_LANE(fn, args) (qn_have_fma() ? QN_S(fn##_1fma) args : QN_S(fn##_1) args)
#else
#define QN_ONE_LANE(fn, args) (QN_S(fn##_1) args)
#endif

static QN_REAL QN_S(qn_atan2)(QN_REAL y, QN_REAL x)
{
    return QN_ONE_LANE(atan2, (y, x));
}

/* atan2 with the result folded into (-pi, pi] */
static QN_REAL QN_S(arg)(QN_REAL im, QN_REAL re)
{
    return QN_ONE_LANE(arg, (im, re, 0));
}

static void QN_S(qn_sincos)(QN_REAL x, QN_REAL *s, QN_REAL *c)
{
    QN_ONE_LANE(sincos, (x, s, c));
}
#undef QN_ONE_LANE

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

static QN_MAT3 QN_S(nan_mat3)(void)
{
    QN_MAT3 J;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            J.m[i][j] = NAN;
    return J;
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

