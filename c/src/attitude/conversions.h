/*
 * conversions.h — quaternions to and from axis-angle, DCMs (AN002 §3), MRPs
 * and Gibbs vectors, the nearest rotation to a matrix, and AN002 §5's
 * quaternion rate (included by attitude.c once per precision, after
 * common.h). Not a public header.
 */

QN_QUAT QN_S(qn_axis_angle_to_quat)(QN_VEC3 axis, QN_REAL angle)
{
    QN_QUAT q;
    QN_REAL e[3] = {axis.x, axis.y, axis.z};
    QN_REAL n2, s, c;
    int ex;
    /* e is scaled to a normal range, so e/|e| is exact to rounding even for a subnormal axis */
    n2 = QN_S(scale_norm2)(e, 3, &ex);
    if (n2 == 0 || !isfinite(angle))
        return QN_S(nan_quat);
    QN_S(qn_sincos)(angle / 2, &s, &c);
    s /= QN_M(sqrt)(n2);
    q.x = e[0] * s;
    q.y = e[1] * s;
    q.z = e[2] * s;
    q.w = c;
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
                              : 2 * QN_S(qn_atan2)(t, QN_M(fabs)(v[3]));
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

