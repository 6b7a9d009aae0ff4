/*
 * kernels_vectors.h — the batch kernels of the three-component attitudes (axis and angle,
 * rotation vectors, MRPs, Gibbs vectors) and of propagate, with their drivers: the
 * single-value functions of c/src/attitude/conversions.h, operations.h and kinematics.h
 * operation for operation, in the scheme of kernels.h (which includes this file after its
 * drivers). Not a public header.
 */

/* ---- kernels --------------------------------------------------------------- */

/* [e sin(angle/2) / |e|, cos(angle/2)] as qn_axis_angle_to_quat computes it past its
 * checks, for an axis of squared norm n2 inside scale_norm2's range (e is not rescaled) */
QN_VFN void QN_V(axis_angle_quat)(VR ex, VR ey, VR ez, VR n2, VR angle, VR *x, VR *y, VR *z,
                                  VR *w)
{
    VR s, c;
    QN_V(sincos)(V_MUL(angle, QN_VC(0.5)), &s, &c); /* angle / 2, the same rounding */
    s = V_DIV(s, V_SQRT(n2));
    *x = V_MUL(ex, s);
    *y = V_MUL(ey, s);
    *z = V_MUL(ez, s);
    *w = c;
}

/* the squared norm of a 3-vector in scale_norm2's order of additions */
QN_VFN VR QN_V(norm2_3)(VR x, VR y, VR z)
{
    return V_ADD(V_ADD(V_MUL(x, x), V_MUL(y, y)), V_MUL(z, z));
}

/* mirrors qn_axis_angle_to_quat; a zero, non-finite or rescaled axis or a non-finite
 * angle goes to it */
QN_VFN void QN_V(axis_angle_to_quat_block)(const QN_REAL *axis, const QN_REAL *angle,
                                           QN_REAL *out)
{
    VR ex, ey, ez, t, n2, x, y, z, w;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load3)(axis, 3, &ex, &ey, &ez);
    t = V_LOADU(angle);
    n2 = QN_V(norm2_3)(ex, ey, ez);
    slow = QN_V_OFF_RANGE(n2) | (M_BITS(V_LE(V_ABS(t), QN_VC(QN_REAL_MAX))) ^ M_ALL_BITS);
    QN_V_FIX_IN(QN_S(qn_axis_angle_to_quat)(QN_V_AT(QN_VEC3, axis), QN_V_AT(QN_REAL, angle)));
    QN_V(axis_angle_quat)(ex, ey, ez, n2, t, &x, &y, &z, &w);
    QN_V(store4)(out, x, y, z, w);
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* qn_rotvec_to_quat on registers where scale_norm2 leaves r as it is (angle |r|); the
 * lanes it would not (zero, non-finite, rescaled) are returned as a bit mask */
QN_VFN int QN_V(rotvec4)(VR rx, VR ry, VR rz, VR *x, VR *y, VR *z, VR *w)
{
    VR n2 = QN_V(norm2_3)(rx, ry, rz);
    QN_V(axis_angle_quat)(rx, ry, rz, n2, V_SQRT(n2), x, y, z, w);
    return QN_V_OFF_RANGE(n2);
}

/* mirrors qn_rotvec_to_quat */
QN_VFN void QN_V(rotvec_to_quat_block)(const QN_REAL *in, QN_REAL *out)
{
    VR rx, ry, rz, x, y, z, w;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load3)(in, 3, &rx, &ry, &rz);
    slow = QN_V(rotvec4)(rx, ry, rz, &x, &y, &z, &w);
    QN_V_FIX_IN(QN_S(qn_rotvec_to_quat)(QN_V_AT(QN_VEC3, in)));
    QN_V(store4)(out, x, y, z, w);
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* qn_quat_to_axis_angle on registers where neither scale_norm2 rescales (q nor its vector
 * part): angle 2 atan2(|v|, |w|), axis v / (+-|v|); the lanes that need either rescaling
 * (tiny angles among them) or are invalid are returned as a bit mask */
QN_VFN int QN_V(axis_angle4)(VR x, VR y, VR z, VR w, VR *ax, VR *ay, VR *az, VR *angle)
{
    VR n3 = QN_V(norm2_3)(x, y, z), s = V_SQRT(n3), k;
    /* |v| and |w| are positive and bounded by sqrt(QN_NORM2_HI) in the fast lanes; |w|
     * has no sign bit: atan2 of the one lane */
    *angle = V_MUL(QN_VC(2), QN_V(atan2_known)(s, V_ABS(w), QN_V_X_POSITIVE | QN_V_BOUNDED));
    k = V_NEG_IF(V_LT(w, QN_VC(0)), s);
    *ax = V_DIV(x, k);
    *ay = V_DIV(y, k);
    *az = V_DIV(z, k);
    return QN_V_OFF_RANGE(V_ADD(n3, V_MUL(w, w))) | QN_V_OFF_RANGE(n3);
}

/* mirrors qn_quat_to_axis_angle: the axes to one array, the angles to another */
QN_VFN void QN_V(quat_to_axis_angle_block)(const QN_REAL *in, QN_REAL *axis, QN_REAL *angle)
{
    VR x, y, z, w, ax, ay, az, t;
    QN_AXIS_ANGLE fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    slow = QN_V(axis_angle4)(x, y, z, w, &ax, &ay, &az, &t);
    QN_V_FIX_IN(QN_S(qn_quat_to_axis_angle)(QN_V_AT(QN_QUAT, in)));
    QN_V(store3)(axis, 3, ax, ay, az, V_NEXT(ax));
    V_STOREU(angle, t);
    if (slow)
        for (l = 0; l < QN_W; l++)
            if (slow >> l & 1) {
                ((QN_VEC3 *)(void *)axis)[l] = fix[l].axis;
                angle[l] = fix[l].angle;
            }
}

/* mirrors qn_quat_to_rotvec: the axis times the angle */
QN_VFN void QN_V(quat_to_rotvec_block)(const QN_REAL *in, QN_REAL *out)
{
    VR x, y, z, w, ax, ay, az, t, rx;
    QN_VEC3 fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    slow = QN_V(axis_angle4)(x, y, z, w, &ax, &ay, &az, &t);
    QN_V_FIX_IN(QN_S(qn_quat_to_rotvec)(QN_V_AT(QN_QUAT, in)));
    rx = V_MUL(ax, t);
    QN_V(store3)(out, 3, rx, V_MUL(ay, t), V_MUL(az, t), V_NEXT(rx));
    QN_V_FIX_OUT(QN_VEC3, out);
}

/* mirrors qn_quat_to_mrp: v / (+-(|q| + |w|)), the sign of w */
QN_VFN void QN_V(quat_to_mrp_block)(const QN_REAL *in, QN_REAL *out)
{
    VR x, y, z, w, n2, den, px;
    QN_VEC3 fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    n2 = V_ADD(QN_V(norm2_3)(x, y, z), V_MUL(w, w));
    slow = QN_V_OFF_RANGE(n2);
    QN_V_FIX_IN(QN_S(qn_quat_to_mrp)(QN_V_AT(QN_QUAT, in)));
    den = V_NEG_IF(V_LT(w, QN_VC(0)), V_ADD(V_SQRT(n2), V_ABS(w)));
    px = V_DIV(x, den);
    QN_V(store3)(out, 3, px, V_DIV(y, den), V_DIV(z, den), V_NEXT(px));
    QN_V_FIX_OUT(QN_VEC3, out);
}

/* mirrors qn_mrp_to_quat; a non-finite p, or |p|^2 beyond the squares' range (a turn of
 * 360 degrees), goes to it */
QN_VFN void QN_V(mrp_to_quat_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR one = QN_VC(1);
    VR px, py, pz, n, d, k;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load3)(in, 3, &px, &py, &pz);
    n = QN_V(norm2_3)(px, py, pz);
    slow = M_BITS(V_LE(n, QN_VC(QN_REAL_MAX))) ^ M_ALL_BITS; /* NaN or inf */
    QN_V_FIX_IN(QN_S(qn_mrp_to_quat)(QN_V_AT(QN_VEC3, in)));
    d = V_ADD(one, n);
    k = V_DIV(QN_VC(2), d);
    QN_V(store4)(out, V_MUL(px, k), V_MUL(py, k), V_MUL(pz, k), V_DIV(V_SUB(one, n), d));
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* mirrors qn_quat_to_gibbs: v / w; w = 0 (180 degrees, infinite or zero components) goes
 * to it */
QN_VFN void QN_V(quat_to_gibbs_block)(const QN_REAL *in, QN_REAL *out)
{
    VR x, y, z, w, gx;
    QN_VEC3 fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    slow = QN_V_OFF_RANGE(V_ADD(QN_V(norm2_3)(x, y, z), V_MUL(w, w))) |
           M_BITS(V_EQ(w, QN_VC(0)));
    QN_V_FIX_IN(QN_S(qn_quat_to_gibbs)(QN_V_AT(QN_QUAT, in)));
    gx = V_DIV(x, w);
    QN_V(store3)(out, 3, gx, V_DIV(y, w), V_DIV(z, w), V_NEXT(gx));
    QN_V_FIX_OUT(QN_VEC3, out);
}

/* mirrors qn_gibbs_to_quat: [g, 1] / |[g, 1]| (unit_positive; w = 1 > 0); a NaN, infinite
 * or rescaled g goes to it */
QN_VFN void QN_V(gibbs_to_quat_block)(const QN_REAL *in, QN_REAL *out)
{
    VR gx, gy, gz, n2, k;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load3)(in, 3, &gx, &gy, &gz);
    n2 = V_ADD(QN_V(norm2_3)(gx, gy, gz), QN_VC(1)); /* >= 1: never below the range */
    slow = M_BITS(V_LE(n2, QN_VC(QN_NORM2_HI))) ^ M_ALL_BITS;
    QN_V_FIX_IN(QN_S(qn_gibbs_to_quat)(QN_V_AT(QN_VEC3, in)));
    k = V_DIV(QN_VC(1), V_SQRT(n2));
    QN_V(store4)(out, V_MUL(gx, k), V_MUL(gy, k), V_MUL(gz, k), k); /* 1 k == k */
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* mirrors qn_propagate: normalize(multiply(rotvec_to_quat(omega dt), q)), in registers;
 * the lanes that any of the three leaves to its single-value function go to qn_propagate */
QN_VFN void QN_V(propagate_block)(const QN_REAL *qin, const QN_REAL *win, const QN_REAL *dtin,
                                  QN_REAL *out)
{
    VR qx, qy, qz, qw, wx, wy, wz, dt, px, py, pz, pw, r[4];
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load4)(qin, &qx, &qy, &qz, &qw);
    QN_V(load3)(win, 3, &wx, &wy, &wz);
    dt = V_LOADU(dtin);
    slow = QN_V(rotvec4)(V_MUL(wx, dt), V_MUL(wy, dt), V_MUL(wz, dt), &px, &py, &pz, &pw);
    QN_V(multiply4)(px, py, pz, pw, qx, qy, qz, qw, r);
    slow |= QN_V(unit4)(&r[0], &r[1], &r[2], &r[3]);
    QN_V_FIX_IN(QN_S(qn_propagate)(QN_V_AT(QN_QUAT, qin), QN_V_AT(QN_VEC3, win),
                                   QN_V_AT(QN_REAL, dtin)));
    QN_V(store4)(out, r[0], r[1], r[2], r[3]);
    QN_V_FIX_OUT(QN_QUAT, out);
}

QN_V_DRIVER2(axis_angle_to_quat_n, QN_V(axis_angle_to_quat_block), 3, 1, 4)
QN_V_DRIVER12(quat_to_axis_angle_n, QN_V(quat_to_axis_angle_block), 4, 3, 1)
QN_V_DRIVER1(rotvec_to_quat_n, QN_V(rotvec_to_quat_block), 3, 4)
QN_V_DRIVER1(quat_to_rotvec_n, QN_V(quat_to_rotvec_block), 4, 3)
QN_V_DRIVER1(quat_to_mrp_n, QN_V(quat_to_mrp_block), 4, 3)
QN_V_DRIVER1(mrp_to_quat_n, QN_V(mrp_to_quat_block), 3, 4)
QN_V_DRIVER1(quat_to_gibbs_n, QN_V(quat_to_gibbs_block), 4, 3)
QN_V_DRIVER1(gibbs_to_quat_n, QN_V(gibbs_to_quat_block), 3, 4)
QN_V_DRIVER3(propagate_n, QN_V(propagate_block), 4, 3, 1, 4)
