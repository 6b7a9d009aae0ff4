/*
 * jacobians.h — analytic Jacobians of the conversions and operations: the plain
 * derivative in R^n of each function as this folder computes it, normalization of q
 * included (included by attitude.c once per precision, after the files whose
 * functions it differentiates, which it calls for their values). Not a public header.
 */

#define QN_MAT34 QN_S(qn_mat3x4)
#define QN_MAT43 QN_S(qn_mat4x3)
#define QN_MAT4 QN_S(qn_mat4)
#define QN_MAT334 QN_S(qn_mat3x3x4)

#define QN_FILL(a, rows, cols, value)                                                          \
    do {                                                                                       \
        int r_, c_;                                                                            \
        for (r_ = 0; r_ < (rows); r_++)                                                        \
            for (c_ = 0; c_ < (cols); c_++)                                                    \
                (a)[r_][c_] = (value);                                                         \
    } while (0)

static QN_MAT34 QN_S(nan_mat3x4)(void)
{
    QN_MAT34 J;
    QN_FILL(J.m, 3, 4, NAN);
    return J;
}

static QN_MAT43 QN_S(nan_mat4x3)(void)
{
    QN_MAT43 J;
    QN_FILL(J.m, 4, 3, NAN);
    return J;
}

/* Every entry times 2^-e (e from scale_norm2: J of a function of degree 0 in q has
 * degree -1, J(2^e v) = 2^-e J(v)). */
static void QN_S(unscale_rows)(QN_REAL (*m)[4], int rows, int e)
{
    int i, k;
    if (e != 0)
        for (i = 0; i < rows; i++)
            for (k = 0; k < 4; k++)
                m[i][k] = QN_M(ldexp)(m[i][k], -e);
}

/*
 * yaw = arg Z1 + arg Z2, roll = arg Z1 - arg Z2 and pitch = pi/2 - 2 atan2(|Z1|, |Z2|)
 * with the complex terms of euler.h for z-y-x, Z1 = (w - y) + i(z + x) and
 * Z2 = (w + y) + i(z - x): d arg Z = Im(conj(Z) dZ)/|Z|^2, and |Z1| |Z2| = |q|^2
 * cos(pitch). Each term is a unit direction of Z1 or Z2 over its modulus, so the
 * derivative keeps the precision that the angles keep up to the lock.
 */
QN_MAT34 QN_S(qn_quat_to_ypr_jacobian)(QN_QUAT q)
{
    QN_MAT34 J;
    QN_REAL v[4] = {q.x, q.y, q.z, q.w}, z[5], r1, r2, a, b, c, d, p1, p2, k;
    QN_REAL dt1[4], dt2[4];
    int e, i;
    QN_QUAT s;
    QN_S(scale_norm2)(v, 4, &e); /* q in range, so that euler_terms scales no further */
    s.x = v[0], s.y = v[1], s.z = v[2], s.w = v[3];
    if (!QN_S(euler_terms)(s, 2, 1, 0, z)) /* invalid q */
        return QN_S(nan_mat3x4)();
    r1 = QN_M(hypot)(z[0], z[1]);
    r2 = QN_M(hypot)(z[2], z[3]);
    if (r1 == 0 || r2 == 0) /* exact gimbal lock */
        return QN_S(nan_mat3x4)();
    a = z[0] / r1, b = z[1] / r1, c = z[2] / r2, d = z[3] / r2;
    /* d arg Z1 / d(x, y, z, w) and d arg Z2 / d(x, y, z, w) */
    dt1[0] = a / r1, dt1[1] = b / r1, dt1[2] = a / r1, dt1[3] = -b / r1;
    dt2[0] = -c / r2, dt2[1] = -d / r2, dt2[2] = c / r2, dt2[3] = -d / r2;
    /* d pitch = -2 (|Z2| d|Z1| - |Z1| d|Z2|) / (|Z1|^2 + |Z2|^2) */
    k = -2 / (r1 * r1 + r2 * r2);
    p1 = k * r2;
    p2 = -k * r1;
    for (i = 0; i < 4; i++) {
        J.m[0][i] = dt1[i] + dt2[i];
        J.m[2][i] = dt1[i] - dt2[i];
    }
    /* d|Z1| = (a, b) . d(Re, Im) Z1, d|Z2| = (c, d) . d(Re, Im) Z2 */
    J.m[1][0] = p1 * b - p2 * d;
    J.m[1][1] = -p1 * a + p2 * c;
    J.m[1][2] = p1 * b + p2 * d;
    J.m[1][3] = p1 * a + p2 * c;
    QN_S(unscale_rows)(J.m, 3, e);
    return J;
}

QN_MAT43 QN_S(qn_ypr_to_quat_jacobian)(QN_YPR ypr)
{
    QN_MAT43 J;
    QN_QUAT q = QN_S(qn_ypr_to_quat)(ypr);
    QN_REAL sy, cy, h = QN_C(0.5);
    if (isnan(q.w))
        return QN_S(nan_mat4x3)();
    QN_S(qn_sincos)(ypr.yaw, &sy, &cy);
    /* yaw: 1/2 e_z q */
    J.m[0][0] = -h * q.y, J.m[1][0] = h * q.x, J.m[2][0] = h * q.w, J.m[3][0] = -h * q.z;
    /* pitch: 1/2 u q, u = [-sin yaw, cos yaw, 0] the pitch axis in the reference frame */
    J.m[0][1] = h * (cy * q.z - sy * q.w);
    J.m[1][1] = h * (cy * q.w + sy * q.z);
    J.m[2][1] = -h * (sy * q.y + cy * q.x);
    J.m[3][1] = h * (sy * q.x - cy * q.y);
    /* roll: 1/2 q e_x */
    J.m[0][2] = h * q.w, J.m[1][2] = h * q.z, J.m[2][2] = -h * q.y, J.m[3][2] = -h * q.x;
    return J;
}

QN_MAT334 QN_S(qn_quat_to_dcm_jacobian)(QN_QUAT q)
{
    /* dR_ij/dq_k = 2 sign v[l] of the AN002 §3 matrix R(q) = |q|^2 C, coded +-(l + 1) */
    static const signed char dR[3][3][4] = {
        {{1, -2, -3, 4}, {2, 1, 4, 3}, {3, -4, 1, -2}},
        {{2, 1, -4, -3}, {-1, 2, -3, 4}, {4, 3, 2, 1}},
        {{3, 4, 1, 2}, {-4, 3, 2, -1}, {-1, -2, 3, 4}},
    };
    QN_MAT334 J;
    QN_REAL v[4] = {q.x, q.y, q.z, q.w}, n2, t;
    QN_DCM C;
    int e, i, j, k, l;
    n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0) {
        for (i = 0; i < 3; i++)
            QN_FILL(J.m[i], 3, 4, NAN);
        return J;
    }
    C = QN_S(qn_quat_to_dcm)(q);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 4; k++) {
                l = dR[i][j][k];
                t = l > 0 ? v[l - 1] : -v[-l - 1];
                J.m[i][j][k] = 2 * (t - v[k] * C.m[i][j]) / n2;
                if (e != 0)
                    J.m[i][j][k] = QN_M(ldexp)(J.m[i][j][k], -e);
            }
    return J;
}

/* to_body (C v) or, with transpose, to_ref (C^T v) */
static QN_S(qn_rotate_jacobians) QN_S(rotate_jacobians)(QN_QUAT q, QN_VEC3 v, int transpose)
{
    QN_S(qn_rotate_jacobians) J;
    QN_MAT334 D = QN_S(qn_quat_to_dcm_jacobian)(q);
    QN_DCM C = QN_S(qn_quat_to_dcm)(q);
    const QN_REAL u[3] = {v.x, v.y, v.z};
    int i, j, k;
    if (!(isfinite(v.x) && isfinite(v.y) && isfinite(v.z))) {
        QN_FILL(J.wrt_q.m, 3, 4, NAN);
        QN_FILL(J.wrt_v.m, 3, 3, NAN);
        return J;
    }
    for (i = 0; i < 3; i++) {
        for (k = 0; k < 4; k++) {
            J.wrt_q.m[i][k] = 0;
            for (j = 0; j < 3; j++)
                J.wrt_q.m[i][k] += (transpose ? D.m[j][i][k] : D.m[i][j][k]) * u[j];
        }
        for (j = 0; j < 3; j++)
            J.wrt_v.m[i][j] = transpose ? C.m[j][i] : C.m[i][j];
    }
    return J;
}

QN_S(qn_rotate_jacobians) QN_S(qn_to_body_jacobian)(QN_QUAT q, QN_VEC3 v_ref)
{
    return QN_S(rotate_jacobians)(q, v_ref, 0);
}

QN_S(qn_rotate_jacobians) QN_S(qn_to_ref_jacobian)(QN_QUAT q, QN_VEC3 v_body)
{
    return QN_S(rotate_jacobians)(q, v_body, 1);
}

QN_S(qn_multiply_jacobians) QN_S(qn_multiply_jacobian)(QN_QUAT p, QN_QUAT q)
{
    /* the derivatives of qn_multiply's four lines, r = q p (Hamilton) */
    QN_S(qn_multiply_jacobians) J;
    const QN_MAT4 Lq = {{{q.w, -q.z, q.y, q.x},
                         {q.z, q.w, -q.x, q.y},
                         {-q.y, q.x, q.w, q.z},
                         {-q.x, -q.y, -q.z, q.w}}};
    const QN_MAT4 Rp = {{{p.w, p.z, -p.y, p.x},
                         {-p.z, p.w, p.x, p.y},
                         {p.y, -p.x, p.w, p.z},
                         {-p.x, -p.y, -p.z, p.w}}};
    if (!(isfinite(p.x) && isfinite(p.y) && isfinite(p.z) && isfinite(p.w) && isfinite(q.x) &&
          isfinite(q.y) && isfinite(q.z) && isfinite(q.w))) {
        QN_FILL(J.wrt_p.m, 4, 4, NAN);
        QN_FILL(J.wrt_q.m, 4, 4, NAN);
        return J;
    }
    J.wrt_p = Lq;
    J.wrt_q = Rp;
    return J;
}

QN_S(qn_quat_rate_jacobians) QN_S(qn_quat_rate_jacobian)(QN_QUAT q, QN_VEC3 omega_body)
{
    QN_S(qn_quat_rate_jacobians) J;
    const QN_REAL h = QN_C(0.5), x = h * omega_body.x, y = h * omega_body.y, z = h * omega_body.z;
    const QN_MAT4 dq = {{{0, z, -y, x}, {-z, 0, x, y}, {y, -x, 0, z}, {-x, -y, -z, 0}}};
    /* 1/2 Xi(q) */
    const QN_MAT43 dw = {{{h * q.w, -h * q.z, h * q.y},
                          {h * q.z, h * q.w, -h * q.x},
                          {-h * q.y, h * q.x, h * q.w},
                          {-h * q.x, -h * q.y, -h * q.z}}};
    /* qn_quat_rate's rule of invalid input */
    if (!(isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w) &&
          isfinite(omega_body.x) && isfinite(omega_body.y) && isfinite(omega_body.z)) ||
        (q.x == 0 && q.y == 0 && q.z == 0 && q.w == 0)) {
        QN_FILL(J.wrt_q.m, 4, 4, NAN);
        QN_FILL(J.wrt_omega.m, 4, 3, NAN);
        return J;
    }
    J.wrt_q = dq;
    J.wrt_omega = dw;
    return J;
}

/*
 * Rotation vector r = k u of q on the side w > 0, k = theta/|u| with theta =
 * 2 atan2(|u|, w): dr/du = k I + m u u^T with m = (2w/|q|^2 - k)/|u|^2, and
 * dr/dw = -2u/|q|^2. With t = |u|/w, k = (2/w) atan(t)/t and
 * m = (2/w^3) sum_{n>=1} (-1)^n 2n/(2n+1) t^(2n-2) (the series of 1/(1+t^2) and
 * atan(t)/t), which is used for t < 0.1, where m's formula cancels.
 */
QN_MAT34 QN_S(qn_quat_to_rotvec_jacobian)(QN_QUAT q)
{
    QN_MAT34 J;
    QN_REAL v[4] = {q.x, q.y, q.z, q.w}, n2, s2, t2, w, k, m, sign;
    int e, i, j, n;
    n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0 || v[3] == 0) /* invalid, or 180 degrees: r jumps to -r */
        return QN_S(nan_mat3x4)();
    sign = v[3] < 0 ? -1 : 1;
    for (i = 0; i < 4; i++)
        v[i] *= sign;
    w = v[3];
    s2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    t2 = s2 / (w * w);
    if (t2 < QN_C(0.01)) {
        /* 9 terms: t^18 < 1e-18 */
        k = 0;
        m = 0;
        for (n = 9; n >= 1; n--) {
            k = k * -t2 + QN_C(1) / (2 * n + 1);
            m = m * -t2 + QN_C(2 * n) / (2 * n + 1);
        }
        k = 2 * (1 - t2 * k) / w;
        m = -2 * m / (w * w * w);
    } else {
        QN_REAL s = QN_M(sqrt)(s2);
        k = 2 * QN_S(qn_atan2)(s, w) / s;
        m = (2 * w / n2 - k) / s2;
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            J.m[i][j] = sign * ((i == j ? k : 0) + m * v[i] * v[j]);
        J.m[i][3] = sign * -2 * v[i] / n2;
    }
    QN_S(unscale_rows)(J.m, 3, e);
    return J;
}

/*
 * q = [f r, cos(theta/2)] with theta = |r|, f = sin(theta/2)/theta: dq_v/dr =
 * f I + (cos(theta/2)/2 - f) e e^T with e = r/theta, dq_w/dr = -sin(theta/2)/2 e^T.
 * For theta/2 = x < 0.1, where cos(x)/2 - f cancels, g r r^T with g =
 * (cos(x)/2 - f)/theta^2 = sum_{n>=1} (-1)^n n/(4 (2n+1)!) x^(2n-2).
 */
QN_MAT43 QN_S(qn_rotvec_to_quat_jacobian)(QN_VEC3 r)
{
    static const QN_REAL g_series[6] = {
        QN_C(-1.0 / 24), QN_C(1.0 / 240), QN_C(-1.0 / 6720),
        QN_C(1.0 / 362880), QN_C(-1.0 / 31933440), QN_C(1.0 / 4151347200.0),
    };
    QN_MAT43 J;
    QN_REAL v[3] = {r.x, r.y, r.z}, rr[3] = {r.x, r.y, r.z}, n2, theta, x, s, c, f, g;
    int e, i, j;
    if (!(isfinite(r.x) && isfinite(r.y) && isfinite(r.z)))
        return QN_S(nan_mat4x3)();
    n2 = QN_S(scale_norm2)(v, 3, &e);
    if (n2 == 0) {
        QN_FILL(J.m, 4, 3, 0);
        J.m[0][0] = J.m[1][1] = J.m[2][2] = QN_C(0.5);
        return J;
    }
    theta = QN_M(ldexp)(QN_M(sqrt)(n2), e);
    x = theta / 2;
    QN_S(qn_sincos)(x, &s, &c);
    f = s / theta;
    if (x < QN_C(0.1)) {
        g = 0;
        for (i = 5; i >= 0; i--)
            g = g * x * x + g_series[i];
    } else { /* in units of e e^T */
        g = c / 2 - f;
        for (i = 0; i < 3; i++)
            rr[i] = v[i] / QN_M(sqrt)(n2);
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            J.m[i][j] = (i == j ? f : 0) + g * rr[i] * rr[j];
        J.m[3][i] = -s / 2 * (v[i] / QN_M(sqrt)(n2));
    }
    return J;
}

/* p = u/(N + w), N = |q|, on the side w > 0: dp/du = I/D - u u^T/(N D^2) and
 * dp/dw = -u/(N D) with D = N + w. */
QN_MAT34 QN_S(qn_quat_to_mrp_jacobian)(QN_QUAT q)
{
    QN_MAT34 J;
    QN_REAL v[4] = {q.x, q.y, q.z, q.w}, n2, N, D, sign;
    int e, i, j;
    n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0 || v[3] == 0) /* invalid, or 180 degrees: the shadow switch, p jumps to -p */
        return QN_S(nan_mat3x4)();
    sign = v[3] < 0 ? -1 : 1;
    N = QN_M(sqrt)(n2);
    D = N + QN_M(fabs)(v[3]);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            J.m[i][j] = sign * ((i == j ? 1 / D : 0) - v[i] * v[j] / (N * D * D));
        J.m[i][3] = -v[i] / (N * D); /* the sign of u and of dw cancel */
    }
    QN_S(unscale_rows)(J.m, 3, e);
    return J;
}

/* q = [k p, k - 1] with k = 2/(1 + |p|^2): dq_v/dp = k I - (k p)(k p)^T and
 * dq_w/dp = -k (k p)^T, formed from k p so that a |p|^2 beyond the range gives 0. */
QN_MAT43 QN_S(qn_mrp_to_quat_jacobian)(QN_VEC3 p)
{
    QN_MAT43 J;
    QN_REAL k, kp[3];
    int i, j;
    if (!(isfinite(p.x) && isfinite(p.y) && isfinite(p.z)))
        return QN_S(nan_mat4x3)();
    k = 2 / (1 + (p.x * p.x + p.y * p.y + p.z * p.z));
    kp[0] = k * p.x, kp[1] = k * p.y, kp[2] = k * p.z;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            J.m[i][j] = (i == j ? k : 0) - kp[i] * kp[j];
        J.m[3][i] = -k * kp[i];
    }
    return J;
}

#undef QN_FILL
