/*
 * kinematics.h — AN002 §5 put to use: body rate from q-dot, one-step
 * propagation, integration of a recorded rate series and of angle increments,
 * written once for both precisions (included by attitude.c after
 * operations.h). Not a public header.
 */

QN_VEC3 QN_S(qn_body_rate)(QN_QUAT q, QN_QUAT qdot)
{
    /* the inverse of qdot = 1/2 Xi(q) omega, with Xi^T Xi = |q|^2 I:
     * omega = 2 Xi(q)^T qdot / |q|^2 = 2 (w qdot_v - v x qdot_v - qdot_w v) / |q|^2,
     * unchanged when q and qdot are scaled alike */
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    QN_REAL d[4] = {qdot.x, qdot.y, qdot.z, qdot.w};
    QN_VEC3 w;
    QN_REAL n2, s;
    int e, i;
    n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0 || !(isfinite(d[0]) && isfinite(d[1]) && isfinite(d[2]) && isfinite(d[3]))) {
        w.x = w.y = w.z = NAN;
        return w;
    }
    for (i = 0; i < 4; i++)
        d[i] = QN_M(ldexp)(d[i], -e);
    s = 2 / n2;
    w.x = s * (v[3] * d[0] - (v[1] * d[2] - v[2] * d[1]) - d[3] * v[0]);
    w.y = s * (v[3] * d[1] - (v[2] * d[0] - v[0] * d[2]) - d[3] * v[1]);
    w.z = s * (v[3] * d[2] - (v[0] * d[1] - v[1] * d[0]) - d[3] * v[2]);
    return w;
}

/* With a constant body rate, d/dt C = -[w x] C gives C(t + dt) = exp(-[w dt x]) C(t),
 * and exp(-[r x]) is the DCM of the rotation vector r: the step is exact. */
QN_QUAT QN_S(qn_propagate)(QN_QUAT q, QN_VEC3 omega_body, QN_REAL dt)
{
    QN_VEC3 r;
    r.x = omega_body.x * dt;
    r.y = omega_body.y * dt;
    r.z = omega_body.z * dt;
    return QN_S(qn_normalize)(QN_S(qn_multiply)(QN_S(qn_rotvec_to_quat)(r), q));
}

static QN_QUAT QN_S(axpy)(QN_REAL a, QN_QUAT x, QN_QUAT y)
{
    y.x += a * x.x;
    y.y += a * x.y;
    y.z += a * x.z;
    y.w += a * x.w;
    return y;
}

QN_QUAT QN_S(qn_rk4_step)(QN_QUAT q, QN_VEC3 omega_start, QN_VEC3 omega_mid, QN_VEC3 omega_end,
                          QN_REAL dt)
{
    QN_QUAT k1 = QN_S(qn_quat_rate)(q, omega_start);
    QN_QUAT k2 = QN_S(qn_quat_rate)(QN_S(axpy)(dt / 2, k1, q), omega_mid);
    QN_QUAT k3 = QN_S(qn_quat_rate)(QN_S(axpy)(dt / 2, k2, q), omega_mid);
    QN_QUAT k4 = QN_S(qn_quat_rate)(QN_S(axpy)(dt, k3, q), omega_end);
    QN_QUAT r = QN_S(axpy)(dt / 6, k1, q);
    r = QN_S(axpy)(dt / 3, k2, r);
    r = QN_S(axpy)(dt / 3, k3, r);
    r = QN_S(axpy)(dt / 6, k4, r);
    return QN_S(qn_normalize)(r);
}

QN_QUAT QN_S(qn_propagate_rk4)(QN_QUAT q, QN_VEC3 omega_body, QN_REAL dt)
{
    return QN_S(qn_rk4_step)(q, omega_body, omega_body, omega_body, dt);
}

/* The rate at time tau from the polynomial through the QN_RATE_NODES samples
 * around interval k (Lagrange form), one-sided at the ends, of lower degree when
 * the series is shorter. Degree 5: with a cubic (error ~ 0.023 (h d/dt)^4 w at the
 * mid-step), the mid-step rate of a 2 Hz coning motion sampled at 100 Hz is 6e-6
 * short, which alone costs RK4 1e-5 rad in 10 s; the quintic's error is 300x smaller. */
#define QN_RATE_NODES 6
static QN_VEC3 QN_S(rate_at)(const QN_VEC3 *omega, const double *t, size_t n, size_t k,
                             double tau)
{
    size_t m = n < QN_RATE_NODES ? n : QN_RATE_NODES, i, j;
    size_t first = k >= QN_RATE_NODES / 2 - 1 ? k - (QN_RATE_NODES / 2 - 1) : 0;
    QN_VEC3 r;
    if (first + m > n)
        first = n - m;
    r.x = r.y = r.z = 0;
    for (i = first; i < first + m; i++) {
        double l = 1;
        for (j = first; j < first + m; j++)
            if (j != i)
                l *= (tau - t[j]) / (t[i] - t[j]);
        r.x += (QN_REAL)l * omega[i].x;
        r.y += (QN_REAL)l * omega[i].y;
        r.z += (QN_REAL)l * omega[i].z;
    }
    return r;
}

void QN_S(qn_integrate_rk4)(QN_QUAT q0, const QN_VEC3 *omega_body, const double *t, size_t n,
                            QN_QUAT *q_out)
{
    size_t k;
    QN_QUAT q = QN_S(qn_normalize)(q0);
    if (n == 0)
        return;
    q_out[0] = q;
    for (k = 0; k + 1 < n; k++) {
        double h = t[k + 1] - t[k];
        if (!(h > 0 && h <= QN_REAL_MAX)) /* time must increase: the rest is undefined */
            q = QN_S(nan_quat);
        else
            q = QN_S(qn_rk4_step)(q, omega_body[k], QN_S(rate_at)(omega_body, t, n, k, t[k] + h / 2),
                                  omega_body[k + 1], (QN_REAL)h);
        q_out[k + 1] = q;
    }
}

/* The last i <= n - 2 with t[i] <= x, for t[0] <= x, searched from i (the answer for the
 * previous time): sorted times at about the samples' rate are within the next four
 * samples, compared at once (t increases, so the true comparisons come first and their
 * count is the step: no branch to mispredict); the rest by bisection. */
static size_t QN_S(interval)(const double *t, size_t n, size_t i, double x)
{
    size_t lo = x < t[i] ? 0 : i, hi = x < t[i] ? i : n - 2;
    /* t[lo] <= x, the answer in [lo, hi] */
    if (lo + 4 <= hi) {
        size_t k = (size_t)(t[lo + 1] <= x) + (size_t)(t[lo + 2] <= x) +
                   (size_t)(t[lo + 3] <= x) + (size_t)(t[lo + 4] <= x);
        if (k < 4)
            return lo + k;
        lo += 4;
    }
    while (lo < hi) {
        size_t mid = lo + (hi - lo + 1) / 2;
        if (t[mid] <= x)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

void QN_S(qn_resample)(const QN_QUAT *q, const double *t, size_t n, const double *t_new,
                       size_t m, QN_QUAT *out)
{
    enum { CHUNK = 256 }; /* the pairs gathered for one call of the batch slerp */
    QN_QUAT a[CHUNK], b[CHUNK];
    QN_REAL f[CHUNK];
    size_t k, j, c, i = 0;
    if (n < 2) {
        for (k = 0; k < m; k++)
            out[k] = QN_S(nan_quat);
        return;
    }
    for (k = 0; k < m; k += c) {
        c = m - k < CHUNK ? m - k : CHUNK;
        for (j = 0; j < c; j++) {
            double x = t_new[k + j], frac = NAN;
            if (x >= t[0] && x <= t[n - 1]) {
                i = QN_S(interval)(t, n, i, x);
                frac = (x - t[i]) / (t[i + 1] - t[i]);
            }
            a[j] = q[i];
            b[j] = q[i + 1];
            f[j] = (QN_REAL)frac; /* NaN: slerp's NaN */
        }
        QN_S(qn_slerp_n)(a, b, f, out + k, c);
    }
}

/*
 * Angle increments to attitudes. An increment is the integral of the body rate
 * over a sample interval; taken as a rotation vector it misses the rotation of
 * the rate's axis within the interval (coning), whose second-order part is
 * 1/2 of the integral of theta x omega (the Bortz equation). It is estimated from
 * cross products of the increment with its neighbours, after Ignagni 1996
 * ("Efficient class of optimized coning compensation algorithms", J. Guidance
 * 19(2)), with coefficients that reproduce a linearly changing rate exactly and
 * the coning drift (1/2) sin^2(a) (x - sin x), x = cone rate * interval, of
 * pure coning to fifth order in x:
 *     phi_k = dtheta_k + (7/60) dtheta_{k-1} x dtheta_k - (1/60) dtheta_{k-2} x dtheta_k.
 * The first two intervals use the following increments instead, which the same
 * coefficients fit (the products depend only on the order and separation);
 * series of two use the two-sample 1/12 (Savage 1998).
 */
static QN_VEC3 QN_S(cross_add)(QN_VEC3 acc, QN_REAL c, QN_VEC3 a, QN_VEC3 b)
{
    acc.x += c * (a.y * b.z - a.z * b.y);
    acc.y += c * (a.z * b.x - a.x * b.z);
    acc.z += c * (a.x * b.y - a.y * b.x);
    return acc;
}

void QN_S(qn_apply_delta_theta)(QN_QUAT q0, const QN_VEC3 *dtheta, size_t n, int coning,
                                QN_QUAT *q_out)
{
    size_t k;
    QN_QUAT q = QN_S(qn_normalize)(q0);
    for (k = 0; k < n; k++) {
        QN_VEC3 phi = dtheta[k];
        if (coning && n >= 3) {
            if (k >= 2) {
                phi = QN_S(cross_add)(phi, QN_C(7.0 / 60), dtheta[k - 1], dtheta[k]);
                phi = QN_S(cross_add)(phi, QN_C(-1.0 / 60), dtheta[k - 2], dtheta[k]);
            } else {
                phi = QN_S(cross_add)(phi, QN_C(7.0 / 60), dtheta[k], dtheta[k + 1]);
                phi = QN_S(cross_add)(phi, QN_C(-1.0 / 60), dtheta[k], dtheta[k + 2]);
            }
        } else if (coning && n == 2) {
            phi = QN_S(cross_add)(phi, QN_C(1.0 / 12), dtheta[0], dtheta[1]);
        }
        q = QN_S(qn_normalize)(QN_S(qn_multiply)(QN_S(qn_rotvec_to_quat)(phi), q));
        q_out[k] = q;
    }
}
