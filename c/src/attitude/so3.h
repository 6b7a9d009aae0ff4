/*
 * so3.h — the right and left Jacobians of the rotation-vector exponential and
 * their inverses, for error-state filters, written once for both precisions
 * (included by attitude.c after operations.h). Not a public header.
 *
 * Closed forms of Barfoot, "State Estimation for Robotics" (2017), §7.1.3, and
 * Sola, Deray & Atchuthan, "A micro Lie theory for state estimation in robotics"
 * (2018), eqs. 143-146, as Sophus and PX4 also provide them. With theta = |phi|,
 * u = phi / theta and [u x]^2 = u u^T - I, every one of them is
 *   I + a [u x] + b [u x]^2,
 * written with the unit axis so that no power of theta can overflow:
 *   J_r:    a = -(1 - cos theta) / theta,  b = 1 - sin theta / theta
 *   J_r^-1: a = theta / 2,                 b = 1 - (theta / 2) cot(theta / 2)
 * and the left ones are the right ones at -phi (a changes sign).
 */

/* I + a [u x] + b (u u^T - I) */
static QN_MAT3 QN_S(so3_combine)(const QN_REAL u[3], QN_REAL a, QN_REAL b)
{
    QN_MAT3 J;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            J.m[i][j] = b * u[i] * u[j] + (i == j ? 1 - b : 0);
    J.m[0][1] -= a * u[2], J.m[1][0] += a * u[2];
    J.m[0][2] += a * u[1], J.m[2][0] -= a * u[1];
    J.m[1][2] -= a * u[0], J.m[2][1] += a * u[0];
    return J;
}

/* The angle and unit axis of phi; 0 for phi == 0 (any axis), NaN if non-finite. */
static QN_REAL QN_S(so3_angle_axis)(QN_VEC3 phi, QN_REAL u[3])
{
    int e;
    QN_REAL n2, n;
    u[0] = phi.x, u[1] = phi.y, u[2] = phi.z;
    if (!(isfinite(phi.x) && isfinite(phi.y) && isfinite(phi.z)))
        return NAN;
    n2 = QN_S(scale_norm2)(u, 3, &e);
    if (n2 == 0)
        return 0;
    n = QN_M(sqrt)(n2);
    u[0] /= n, u[1] /= n, u[2] /= n;
    return QN_M(ldexp)(n, e);
}

/* Below this angle the b of J_r and J_r^-1 come from their series: the closed
 * forms cancel (b ~ theta^2 / 6 and theta^2 / 12), and the series' first
 * omitted terms are below 1e-17 of b here. */
#define QN_SO3_SERIES QN_C(0.5)

/* J_r(phi) (sign = 1) or J_l(phi) = J_r(-phi) (sign = -1) */
static QN_MAT3 QN_S(so3_jacobian)(QN_VEC3 phi, QN_REAL sign)
{
    QN_REAL u[3], t = QN_S(so3_angle_axis)(phi, u), s, c, sinc_half, t2, b;
    if (isnan(t))
        return QN_S(nan_mat3)();
    if (t == 0)
        return QN_S(so3_combine)(u, 0, 0);
    QN_S(qn_sincos)(t / 2, &s, &c);
    sinc_half = s / (t / 2);
    if (t < QN_SO3_SERIES) { /* sum_k (-1)^k t^(2k+2) / (2k+3)!, by the ratios of its terms */
        t2 = t * t;
        b = t2 / 6 *
            (1 - t2 / 20 *
                     (1 - t2 / 42 *
                              (1 - t2 / 72 *
                                       (1 - t2 / 110 * (1 - t2 / 156 * (1 - t2 / 210))))));
    } else {
        b = 1 - 2 * s * c / t;
    }
    /* (1 - cos t) / t = 2 sin^2(t/2) / t = (t/2) (sin(t/2) / (t/2))^2: no cancellation */
    return QN_S(so3_combine)(u, -sign * (t / 2) * sinc_half * sinc_half, b);
}

/* J_r^-1(phi) (sign = 1) or J_l^-1(phi) = J_r^-1(-phi) (sign = -1) */
static QN_MAT3 QN_S(so3_jacobian_inverse)(QN_VEC3 phi, QN_REAL sign)
{
    QN_REAL u[3], t = QN_S(so3_angle_axis)(phi, u), s, c, b;
    if (isnan(t))
        return QN_S(nan_mat3)();
    if (t < QN_SO3_SERIES) {
        /* 1 - x cot x at x = t/2 is sum_n |B_2n| / (2n)! t^(2n) (Bernoulli numbers B_2n),
         * the coefficients of the series of cot */
        QN_REAL t2 = t * t;
        b = t2 * (QN_C(8.33333333333333333333e-2) +
                  t2 * (QN_C(1.38888888888888888889e-3) +
                        t2 * (QN_C(3.30687830687830687831e-5) +
                              t2 * (QN_C(8.26719576719576719577e-7) +
                                    t2 * (QN_C(2.08767569878680989792e-8) +
                                          t2 * (QN_C(5.28419013868749318485e-10) +
                                                t2 * (QN_C(1.33825365306846788328e-11) +
                                                      t2 * QN_C(3.38968029632258286683e-13))))))));
    } else {
        /* (1 + cos t) / sin t written as cot(t/2): exact as t approaches pi, where the
         * textbook form is 0/0; singular only where sin(t/2) = 0, at 2 pi */
        QN_S(qn_sincos)(t / 2, &s, &c);
        b = 1 - (t / 2) * c / s;
    }
    return QN_S(so3_combine)(u, sign * t / 2, b);
}
#undef QN_SO3_SERIES

QN_MAT3 QN_S(qn_so3_right_jacobian)(QN_VEC3 phi)
{
    return QN_S(so3_jacobian)(phi, 1);
}

QN_MAT3 QN_S(qn_so3_left_jacobian)(QN_VEC3 phi)
{
    return QN_S(so3_jacobian)(phi, -1);
}

QN_MAT3 QN_S(qn_so3_right_jacobian_inverse)(QN_VEC3 phi)
{
    return QN_S(so3_jacobian_inverse)(phi, 1);
}

QN_MAT3 QN_S(qn_so3_left_jacobian_inverse)(QN_VEC3 phi)
{
    return QN_S(so3_jacobian_inverse)(phi, -1);
}
