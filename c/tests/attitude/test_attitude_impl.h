/*
 * test_attitude_impl.h — the C core's tests, written once and included by
 * test_attitude.c for double and for float (QN_REAL, QN_S, QN_M, TOL as in
 * c/src/attitude/common.h). Named nasty cases after Sophus' tests.
 */

#define QUAT QN_S(qn_quat)
#define VEC3 QN_S(qn_vec3)
#define YPR QN_S(qn_ypr)
#define DCM QN_S(qn_dcm)

static QUAT QN_S(quat)(double x, double y, double z, double w)
{
    QUAT q;
    q.x = (QN_REAL)x;
    q.y = (QN_REAL)y;
    q.z = (QN_REAL)z;
    q.w = (QN_REAL)w;
    return q;
}

/* distance between q/|q| and +-p/|p| */
static double QN_S(quat_dist)(QUAT q, QUAT p)
{
    double nq = sqrt((double)q.x * q.x + (double)q.y * q.y + (double)q.z * q.z + (double)q.w * q.w);
    double np = sqrt((double)p.x * p.x + (double)p.y * p.y + (double)p.z * p.z + (double)p.w * p.w);
    double dot = ((double)q.x * p.x + (double)q.y * p.y + (double)q.z * p.z + (double)q.w * p.w);
    double s = dot < 0 ? -1 : 1, d = 0;
    d = fmax(d, fabs(q.x / nq - s * p.x / np));
    d = fmax(d, fabs(q.y / nq - s * p.y / np));
    d = fmax(d, fabs(q.z / nq - s * p.z / np));
    d = fmax(d, fabs(q.w / nq - s * p.w / np));
    return d;
}

static double QN_S(dcm_dist)(DCM A, DCM B)
{
    double d = 0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            d = fmax(d, fabs((double)A.m[i][j] - B.m[i][j]));
    return d;
}

static int QN_S(all_nan_quat)(QUAT q) { return isnan(q.x) && isnan(q.y) && isnan(q.z) && isnan(q.w); }
static int QN_S(all_nan_ypr)(YPR r) { return isnan(r.yaw) && isnan(r.pitch) && isnan(r.roll); }
static int QN_S(all_nan_dcm)(DCM C)
{
    int i, j, n = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            n += isnan(C.m[i][j]) != 0;
    return n == 9;
}

static void QN_S(test_named_cases)(void)
{
    const double h = sqrt(0.5);
    QUAT id = QN_S(quat)(0, 0, 0, 1);
    YPR r;
    DCM C;
    int axis;

    /* identity */
    r = QN_S(qn_quat_to_ypr)(id);
    CHECK(r.yaw == 0 && r.pitch == 0 && r.roll == 0, "identity -> ypr 0");
    C = QN_S(qn_quat_to_dcm)(id);
    CHECK(C.m[0][0] == 1 && C.m[1][1] == 1 && C.m[2][2] == 1 && C.m[0][1] == 0, "identity -> I");

    /* 180 degrees about each axis: AN002's trace formula divides by zero here */
    for (axis = 0; axis < 3; axis++) {
        QUAT q = QN_S(quat)(axis == 0, axis == 1, axis == 2, 0);
        QUAT back = QN_S(qn_dcm_to_quat)(QN_S(qn_quat_to_dcm)(q));
        CHECK(QN_S(quat_dist)(back, q) == 0, "180 deg about an axis: dcm -> quat exact");
        back = QN_S(qn_dcm_to_quat_nearest)(QN_S(qn_quat_to_dcm)(q));
        CHECK(QN_S(quat_dist)(back, q) <= TOL, "180 deg about an axis: nearest");
    }

    /* w = 1e-12: almost 180 degrees about a random axis */
    {
        QUAT q = QN_S(quat)(0.48, -0.6, 0.64, 1e-12);
        QUAT back = QN_S(qn_dcm_to_quat)(QN_S(qn_quat_to_dcm)(q));
        CHECK(QN_S(quat_dist)(back, q) <= TOL, "w = 1e-12: dcm round trip");
        CHECK(back.w >= 0, "dcm_to_quat: w >= 0");
    }

    /* exact gimbal lock: w == y and x == -z exactly (+90), w == -y, x == z (-90) */
    {
        QUAT up = QN_S(quat)(0.3, 0.5, -0.3, 0.5), down = QN_S(quat)(0.3, -0.5, 0.3, 0.5);
        YPR ru = QN_S(qn_quat_to_ypr)(up), rd = QN_S(qn_quat_to_ypr)(down);
        CHECK(ru.roll == 0 && fabs(ru.pitch - QN_PI / 2) <= TOL, "lock +90: roll 0, pitch +90");
        CHECK(rd.roll == 0 && fabs(rd.pitch + QN_PI / 2) <= TOL, "lock -90: roll 0, pitch -90");
        CHECK(QN_S(quat_dist)(QN_S(qn_ypr_to_quat)(ru), up) <= TOL, "lock +90: heading all in yaw");
        CHECK(QN_S(quat_dist)(QN_S(qn_ypr_to_quat)(rd), down) <= TOL, "lock -90: heading all in yaw");
        ru = QN_S(qn_dcm_to_ypr)(QN_S(qn_quat_to_dcm)(QN_S(quat)(0, h, 0, h)));
        CHECK(ru.roll == 0 && ru.yaw == 0 && fabs(ru.pitch - QN_PI / 2) <= TOL, "dcm lock +90");
    }

    /* a 1e-5 rotation and a 1e-12 rotation keep their relative precision */
    {
        QN_AXIS_ANGLE_T aa = QN_S(qn_quat_to_axis_angle)(QN_S(quat)(0, 0, sin(0.5e-12), cos(0.5e-12)));
        CHECK(fabs(aa.angle - 1e-12) <= 1e-12 * TOL, "1e-12 rad: angle to relative precision");
        /* a subnormal vector part: 2 |v| / w, not 2 round(|v|) / w (subnormal steps of 41%) */
        {
            const double tiny = ldexp(1, (sizeof(QN_REAL) == 8 ? DBL_MIN_EXP : FLT_MIN_EXP) - QN_MANT_DIG);
            aa = QN_S(qn_quat_to_axis_angle)(QN_S(quat)(tiny, tiny, 0, 0.0625));
            CHECK(fabs(aa.angle - 32 * sqrt(2) * tiny) <= tiny, "subnormal vector part: angle to its step");
        }
        r = QN_S(qn_quat_to_ypr)(QN_S(quat)(sin(0.5e-5), 0, 0, cos(0.5e-5)));
        CHECK(fabs(r.roll - 1e-5) <= 1e-5 * TOL && r.yaw == 0, "1e-5 rad roll");
    }

    /* non-unit quaternions are q/|q|, also far outside the squares' range */
    {
        QUAT q = QN_S(quat)(0.1, -0.2, 0.3, 0.9);
        YPR r0 = QN_S(qn_quat_to_ypr)(q);
        double scales[] = {1e-3, 7.5, 1e5, 1e-30, 1e30};
        unsigned k;
        for (k = 0; k < sizeof scales / sizeof scales[0]; k++) {
            QUAT s = QN_S(quat)(0.1 * scales[k], -0.2 * scales[k], 0.3 * scales[k], 0.9 * scales[k]);
            YPR rs = QN_S(qn_quat_to_ypr)(s);
            CHECK(fabs(rs.yaw - r0.yaw) + fabs(rs.pitch - r0.pitch) + fabs(rs.roll - r0.roll) <= 4 * TOL,
                  "scaled quaternion gives the same angles");
            CHECK(QN_S(dcm_dist)(QN_S(qn_quat_to_dcm)(s), QN_S(qn_quat_to_dcm)(q)) <= 4 * TOL,
                  "scaled quaternion gives the same DCM");
        }
    }

    /* invalid input: NaN out, never a finite value */
    {
        QN_REAL bad[] = {0, NAN, INFINITY, -INFINITY};
        unsigned k;
        DCM Z;
        int i, j;
        for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            QUAT q = QN_S(quat)(bad[k], 0, 0, k == 0 ? 0 : 1);
            VEC3 v;
            CHECK(QN_S(all_nan_ypr)(QN_S(qn_quat_to_ypr)(q)), "invalid q -> NaN ypr");
            CHECK(QN_S(all_nan_dcm)(QN_S(qn_quat_to_dcm)(q)), "invalid q -> NaN DCM");
            CHECK(isnan(QN_S(qn_quat_to_axis_angle)(q).angle), "invalid q -> NaN angle");
            v.x = bad[k];
            v.y = v.z = 0;
            CHECK(QN_S(all_nan_quat)(QN_S(qn_axis_angle_to_quat)(v, 1)), "invalid axis -> NaN");
            CHECK(QN_S(all_nan_quat)(QN_S(qn_quat_rate)(q, v)), "invalid rate input -> NaN");
            if (k > 0) {
                YPR bad_ypr;
                bad_ypr.yaw = bad_ypr.pitch = 0;
                bad_ypr.roll = bad[k];
                CHECK(QN_S(all_nan_dcm)(QN_S(qn_ypr_to_dcm)(bad_ypr)), "non-finite roll -> NaN DCM");
                CHECK(QN_S(all_nan_quat)(QN_S(qn_ypr_to_quat)(bad_ypr)), "non-finite roll -> NaN q");
            }
        }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                Z.m[i][j] = 0;
        CHECK(QN_S(all_nan_quat)(QN_S(qn_dcm_to_quat)(Z)), "zero DCM -> NaN");
        CHECK(QN_S(all_nan_ypr)(QN_S(qn_dcm_to_ypr)(Z)), "zero DCM -> NaN ypr");
        Z.m[0][0] = Z.m[1][1] = 1;
        Z.m[2][2] = -1;
        CHECK(QN_S(all_nan_quat)(QN_S(qn_dcm_to_quat_nearest)(Z)), "reflection -> NaN");
    }
}

/* Identities on pseudo-random attitudes (deterministic generator). */
static void QN_S(test_identities)(void)
{
    unsigned long seed = 12345;
    int n;
    for (n = 0; n < 20000; n++) {
        double u[4], norm = 0;
        int k;
        QUAT q, back;
        YPR r;
        DCM C, Cy;
        VEC3 w;
        for (k = 0; k < 4; k++) {
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            u[k] = (double)((seed >> 11) & 0xFFFFFFFFUL) / 4294967296.0 * 2 - 1;
            norm += u[k] * u[k];
        }
        q = QN_S(quat)(u[0], u[1], u[2], u[3]);
        C = QN_S(qn_quat_to_dcm)(q);
        back = QN_S(qn_dcm_to_quat)(C);
        CHECK(QN_S(quat_dist)(back, q) <= 2 * TOL, "dcm_to_quat(quat_to_dcm(q)) == +-q/|q|");
        CHECK(QN_S(quat_dist)(QN_S(qn_dcm_to_quat_nearest)(C), q) <= 4 * TOL, "nearest == +-q/|q|");
        r = QN_S(qn_quat_to_ypr)(q);
        CHECK(r.yaw > -QN_PI && r.yaw <= QN_PI && r.roll > -QN_PI && r.roll <= QN_PI &&
                  fabs(r.pitch) <= QN_PI / 2,
              "ypr in range");
        CHECK(QN_S(quat_dist)(QN_S(qn_ypr_to_quat)(r), q) <= 2 * TOL, "ypr_to_quat(quat_to_ypr(q))");
        Cy = QN_S(qn_ypr_to_dcm)(r);
        CHECK(QN_S(dcm_dist)(Cy, C) <= 4 * TOL, "ypr_to_dcm(quat_to_ypr(q)) == quat_to_dcm(q)");
        CHECK(QN_S(dcm_dist)(QN_S(qn_ypr_to_dcm)(QN_S(qn_dcm_to_ypr)(C)), C) <= 4 * TOL,
              "ypr_to_dcm(dcm_to_ypr(C)) == C");
        {
            QN_AXIS_ANGLE_T aa = QN_S(qn_quat_to_axis_angle)(q);
            CHECK(aa.angle >= 0 && aa.angle <= QN_PI, "angle in [0, pi]");
            CHECK(QN_S(quat_dist)(QN_S(qn_axis_angle_to_quat)(aa.axis, aa.angle), q) <= 2 * TOL,
                  "axis-angle round trip");
        }
        /* q_dot . q = 0 for unit q, and d/dt C = -[w x] C by a central difference */
        w.x = (QN_REAL)(u[1] * 3);
        w.y = (QN_REAL)(u[2] * 3);
        w.z = (QN_REAL)(u[0] * 3);
        {
            QUAT qu = QN_S(quat)(u[0] / sqrt(norm), u[1] / sqrt(norm), u[2] / sqrt(norm), u[3] / sqrt(norm));
            QUAT qd = QN_S(qn_quat_rate)(qu, w);
            double dot = (double)qd.x * qu.x + (double)qd.y * qu.y + (double)qd.z * qu.z + (double)qd.w * qu.w;
            QUAT qp = qu, qm = qu;
            DCM Cp, Cm, Cu = QN_S(qn_quat_to_dcm)(qu);
            double err = 0;
            int i;
            CHECK(fabs(dot) <= 8 * TOL, "quat_rate is orthogonal to unit q");
            qp.x += FD_H * qd.x, qp.y += FD_H * qd.y, qp.z += FD_H * qd.z, qp.w += FD_H * qd.w;
            qm.x -= FD_H * qd.x, qm.y -= FD_H * qd.y, qm.z -= FD_H * qd.z, qm.w -= FD_H * qd.w;
            Cp = QN_S(qn_quat_to_dcm)(qp);
            Cm = QN_S(qn_quat_to_dcm)(qm);
            for (i = 0; i < 3; i++) { /* column i of -[w x] C is -(w x C[:, i]) */
                double c0 = Cu.m[0][i], c1 = Cu.m[1][i], c2 = Cu.m[2][i];
                double e0 = -(w.y * c2 - w.z * c1), e1 = -(w.z * c0 - w.x * c2), e2 = -(w.x * c1 - w.y * c0);
                err = fmax(err, fabs((Cp.m[0][i] - Cm.m[0][i]) / (2 * FD_H) - e0));
                err = fmax(err, fabs((Cp.m[1][i] - Cm.m[1][i]) / (2 * FD_H) - e1));
                err = fmax(err, fabs((Cp.m[2][i] - Cm.m[2][i]) / (2 * FD_H) - e2));
            }
            CHECK(err <= FD_TOL, "quat_rate: d/dt quat_to_dcm(q) == -[w x] quat_to_dcm(q)");
        }
    }
}

static DCM QN_S(dcm_product)(DCM A, DCM B)
{
    DCM P;
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            P.m[i][j] = 0;
            for (k = 0; k < 3; k++)
                P.m[i][j] += A.m[i][k] * B.m[k][j];
        }
    return P;
}

/* Operations and kinematics: their defining identities and the coning test. */
static void QN_S(test_operations)(void)
{
    QUAT p = QN_S(qn_normalize)(QN_S(quat)(0.1, -0.7, 0.2, 0.6));
    QUAT q = QN_S(qn_normalize)(QN_S(quat)(-0.3, 0.4, 0.5, -0.2));
    QUAT id = QN_S(quat)(0, 0, 0, 1), r;
    VEC3 v, b;
    int k;
    v.x = (QN_REAL)0.3;
    v.y = (QN_REAL)-1.2;
    v.z = (QN_REAL)2.0;

    r = QN_S(qn_multiply)(p, q);
    CHECK(QN_S(dcm_dist)(QN_S(qn_quat_to_dcm)(r),
                         QN_S(dcm_product)(QN_S(qn_quat_to_dcm)(p), QN_S(qn_quat_to_dcm)(q))) <= 8 * TOL,
          "multiply: dcm(p q) == dcm(p) dcm(q)");
    CHECK(QN_S(quat_dist)(QN_S(qn_multiply)(q, QN_S(qn_conjugate)(q)), id) <= 4 * TOL,
          "multiply(q, conjugate(q)) == identity");
    b = QN_S(qn_to_body)(q, v);
    {
        DCM C = QN_S(qn_quat_to_dcm)(q);
        double e = fabs(b.x - (C.m[0][0] * v.x + C.m[0][1] * v.y + C.m[0][2] * v.z)) +
                   fabs(b.y - (C.m[1][0] * v.x + C.m[1][1] * v.y + C.m[1][2] * v.z)) +
                   fabs(b.z - (C.m[2][0] * v.x + C.m[2][1] * v.y + C.m[2][2] * v.z));
        VEC3 back = QN_S(qn_to_ref)(q, b);
        CHECK(e <= 16 * TOL, "to_body(q, v) == quat_to_dcm(q) v");
        CHECK(fabs(back.x - v.x) + fabs(back.y - v.y) + fabs(back.z - v.z) <= 16 * TOL,
              "to_ref(q, to_body(q, v)) == v");
    }
    r = QN_S(qn_normalize_canonical)(QN_S(quat)(-0.0, -3, 0, -0.0));
    CHECK(r.y == 1 && r.x == 0 && !signbit(r.x) && r.w == 0 && !signbit(r.w), "canonical at w = 0");

    /* rotation vectors: tiny and 180 degrees */
    v.x = (QN_REAL)1e-30;
    v.y = 0;
    v.z = 0;
    b = QN_S(qn_quat_to_rotvec)(QN_S(qn_rotvec_to_quat)(v));
    CHECK(fabs(b.x - v.x) <= 1e-30 * TOL && b.y == 0 && b.z == 0, "rotvec 1e-30 round trip");
    r = QN_S(qn_rotvec_to_quat)(QN_S(qn_quat_to_rotvec)(QN_S(quat)(0.6, 0, 0.8, 0)));
    CHECK(QN_S(quat_dist)(r, QN_S(quat)(0.6, 0, 0.8, 0)) <= 4 * TOL, "rotvec at 180 degrees");

    /* angles and interpolation */
    CHECK(QN_S(qn_angle_between)(p, QN_S(quat)(-p.x, -p.y, -p.z, -p.w)) == 0, "angle to -p is 0");
    {
        /* a . b = 0 exactly (180 degrees): the same bits for either sign of either, in
         * the single-value function and in every lane of the batch function */
        QUAT a[16], b[16];
        QN_REAL batch[16], angle;
        int k, same = 1;
        for (k = 0; k < 16; k++) {
            QN_REAL sa = k & 1 ? -1 : 1, sb = k & 2 ? -1 : 1;
            a[k] = QN_S(quat)(sa, sa, sa, sa);
            b[k] = QN_S(quat)(-sb, 0, 0, sb);
        }
        angle = QN_S(qn_angle_between)(a[0], b[0]);
        QN_S(qn_angle_between_n)(a, b, batch, 16);
        for (k = 0; k < 16; k++)
            same &= QN_S(qn_angle_between)(a[k], b[k]) == angle && batch[k] == angle;
        CHECK(same, "angle_between at 180 degrees does not depend on the signs");
        CHECK(fabs(angle - (QN_REAL)QN_PI) <= 2 * TOL, "that angle is pi");
    }
    {
        QUAT raw = QN_S(quat)(0.1, -0.7, 0.2, 0.6), n = QN_S(qn_normalize)(raw);
        r = QN_S(qn_slerp)(raw, q, 0);
        CHECK(r.x == n.x && r.y == n.y && r.z == n.z && r.w == n.w,
              "slerp(p, q, 0) == normalize(p) exactly");
    }
    r = QN_S(qn_slerp)(p, p, (QN_REAL)0.3);
    CHECK(QN_S(quat_dist)(r, p) <= 2 * TOL, "slerp(p, p, t) == p, no 0/0");
    r = QN_S(qn_slerp)(p, q, (QN_REAL)0.25);
    CHECK(fabs(QN_S(qn_angle_between)(p, r) - 0.25 * QN_S(qn_angle_between)(p, q)) <= 16 * TOL,
          "slerp moves at constant angular rate");

    /* mean: sign-independent; align: gravity and magnetic field recover the attitude */
    {
        QN_S(qn_mean_acc) acc;
        QN_S(qn_align_acc) al;
        VEC3 g, m;
        QN_S(qn_mean_init)(&acc);
        QN_S(qn_mean_add)(&acc, p, 1);
        QN_S(qn_mean_add)(&acc, QN_S(quat)(-p.x, -p.y, -p.z, -p.w), 1);
        CHECK(QN_S(quat_dist)(QN_S(qn_mean_result)(&acc), p) <= 4 * TOL, "mean of p and -p is p");
        g.x = 0, g.y = 0, g.z = (QN_REAL)9.81;
        m.x = (QN_REAL)0.2, m.y = (QN_REAL)0.01, m.z = (QN_REAL)0.45;
        QN_S(qn_align_init)(&al);
        QN_S(qn_align_add)(&al, g, QN_S(qn_to_body)(q, g), 1);
        QN_S(qn_align_add)(&al, m, QN_S(qn_to_body)(q, m), 1);
        CHECK(QN_S(quat_dist)(QN_S(qn_align_result)(&al), q) <= 64 * TOL, "align recovers q");
        QN_S(qn_align_init)(&al);
        QN_S(qn_align_add)(&al, g, QN_S(qn_to_body)(q, g), 1);
        CHECK(QN_S(quat_dist)(QN_S(qn_align_result)(&al),
                              QN_S(qn_rotation_between)(g, QN_S(qn_to_body)(q, g))) <= 4 * TOL,
              "align with one pair is the smallest rotation");
    }

    /* kinematics */
    v.x = (QN_REAL)0.4, v.y = (QN_REAL)-1.1, v.z = (QN_REAL)2.5;
    b = QN_S(qn_body_rate)(q, QN_S(qn_quat_rate)(q, v));
    CHECK(fabs(b.x - v.x) + fabs(b.y - v.y) + fabs(b.z - v.z) <= 32 * TOL, "body_rate inverts quat_rate");
    r = p;
    for (k = 0; k < 1000; k++)
        r = QN_S(qn_propagate)(r, v, (QN_REAL)0.001);
    {
        VEC3 total;
        total.x = v.x * 1, total.y = v.y * 1, total.z = v.z * 1;
        CHECK(QN_S(qn_angle_between)(r, QN_S(qn_multiply)(QN_S(qn_rotvec_to_quat)(total), p)) <=
                  1e3 * TOL,
              "propagate: 1000 exact steps == one rotation by the total angle");
    }
}

/* The 24 sequences by name, parsed once (precision-independent: defined once). */
#ifndef QN_TEST_SEQS
#define QN_TEST_SEQS
static const char *const seq_names[24] = {"XYX", "XYZ", "XZX", "XZY", "YXY", "YXZ", "YZX", "YZY",
                                          "ZXY", "ZXZ", "ZYX", "ZYZ", "xyx", "xyz", "xzx", "xzy",
                                          "yxy", "yxz", "yzx", "yzy", "zxy", "zxz", "zyx", "zyz"};
static qn_euler_seq seq_named(const char *name)
{
    qn_euler_seq s = {{-1, -1, -1}, -1};
    CHECK(qn_euler_seq_parse(name, &s), "qn_euler_seq_parse accepts the 24 sequences");
    return s;
}
static int same_bits(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }
#endif

static QN_S(qn_euler) QN_S(euler)(double a, double b, double c)
{
    QN_S(qn_euler) r;
    r.first = (QN_REAL)a;
    r.second = (QN_REAL)b;
    r.third = (QN_REAL)c;
    return r;
}

/* Euler sequences: ranges, round trips, the identities with quat_to_ypr and
 * between intrinsic and extrinsic, gimbal lock; MRP and Gibbs vectors. */
static void QN_S(test_euler)(void)
{
    unsigned long seed = 424242;
    int n, k;
    QUAT zx = QN_S(quat)(0, 0, 0, 0);
    qn_euler_seq seqs[24], zyx = seq_named("ZYX"), xyz = seq_named("xyz");
    for (k = 0; k < 24; k++)
        seqs[k] = seq_named(seq_names[k]);
    for (n = 0; n < 20000; n++) {
        double u[4];
        QUAT q, back;
        YPR r;
        QN_S(qn_euler) e, ex;
        for (k = 0; k < 4; k++) {
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            u[k] = (double)((seed >> 11) & 0xFFFFFFFFUL) / 4294967296.0 * 2 - 1;
        }
        q = QN_S(quat)(u[0], u[1], u[2], u[3]);
        r = QN_S(qn_quat_to_ypr)(q);
        e = QN_S(qn_quat_to_euler)(q, zyx);
        CHECK(same_bits(&e.first, &r.yaw, sizeof r.yaw) && same_bits(&e.second, &r.pitch, sizeof r.pitch) &&
                  same_bits(&e.third, &r.roll, sizeof r.roll),
              "quat_to_euler(q, ZYX) == quat_to_ypr(q) bit for bit");
        {
            QUAT a = QN_S(qn_euler_to_quat)(e, zyx), b = QN_S(qn_ypr_to_quat)(r);
            CHECK(same_bits(&a, &b, sizeof a), "euler_to_quat(., ZYX) == ypr_to_quat bit for bit");
        }
        for (k = 0; k < 24; k++) {
            qn_euler_seq s = seqs[k], rev = s;
            int proper = s.axis[0] == s.axis[2];
            e = QN_S(qn_quat_to_euler)(q, s);
            CHECK(e.first > -QN_PI && e.first <= QN_PI && e.third > -QN_PI && e.third <= QN_PI &&
                      (proper ? e.second >= 0 && e.second <= QN_PI : fabs(e.second) <= QN_PI / 2),
                  "Euler angles in range");
            back = QN_S(qn_euler_to_quat)(e, s);
            CHECK(QN_S(quat_dist)(back, q) <= 4 * TOL, "euler_to_quat(quat_to_euler(q, s), s) == +-q/|q|");
            CHECK(back.w >= 0, "euler_to_quat: w >= 0");
            /* the reversed sequence of the other kind has the reversed angles, exactly */
            rev.axis[0] = s.axis[2];
            rev.axis[2] = s.axis[0];
            rev.extrinsic = !s.extrinsic;
            ex = QN_S(qn_quat_to_euler)(q, rev);
            CHECK(ex.first == e.third && ex.second == e.second && ex.third == e.first,
                  "extrinsic a-b-c == intrinsic C-B-A with the angles reversed");
        }
    }

    /* exact gimbal lock of every sequence, built from the components (angles would
     * round): with the composing axes i, j, c (an extrinsic sequence reversed),
     * m = 3 - i - j and sg = +1 for a cyclic (i, j, m), Tait-Bryan is locked where
     * w = +-sg v_j and v_i = +-v_c (second angle +-sg pi/2), proper Euler where
     * v_j = v_m = 0 (second 0) or w = v_i = 0 (second pi) */
    for (k = 0; k < 24; k++) {
        qn_euler_seq s = seqs[k];
        const int ext = s.extrinsic, i = s.axis[ext ? 2 : 0], j = s.axis[1], c = s.axis[ext ? 0 : 2];
        const int m = 3 - i - j, proper = i == c;
        const QN_REAL sg = (j - i + 3) % 3 == 1 ? 1 : -1, lock_mid[2] = {0, (QN_REAL)QN_PI};
        int side;
        for (side = 0; side < 2; side++) {
            QN_REAL v[4] = {0, 0, 0, 0};
            QUAT q;
            QN_S(qn_euler) e;
            if (proper) {
                v[side ? j : 3] = (QN_REAL)0.6;
                v[side ? m : i] = (QN_REAL)-0.8;
            } else { /* any scale: non-unit on purpose */
                v[3] = (QN_REAL)0.6;
                v[i] = (QN_REAL)-0.8;
                v[j] = side ? -sg * v[3] : sg * v[3];
                v[c] = side ? -v[i] : v[i];
            }
            q = QN_S(quat)(v[0], v[1], v[2], v[3]);
            e = QN_S(qn_quat_to_euler)(q, s);
            CHECK(QN_S(qn_gimbal_locked)(q, s, 0) && e.third == 0, "exact lock: third angle 0");
            CHECK(proper ? e.second == lock_mid[side]
                         : fabs(fabs(e.second) - QN_PI / 2) <= TOL && (e.second > 0) == (side == (sg < 0)),
                  "exact lock: the middle angle at the lock");
            CHECK(QN_S(quat_dist)(QN_S(qn_euler_to_quat)(e, s), q) <= 4 * TOL,
                  "exact lock: the angles still give q");
            v[proper ? (side ? i : m) : 3] += (QN_REAL)1e-3; /* off the lock */
            q = QN_S(quat)(v[0], v[1], v[2], v[3]);
            CHECK(!QN_S(qn_gimbal_locked)(q, s, 0) && QN_S(qn_gimbal_locked)(q, s, (QN_REAL)0.01) &&
                      QN_S(qn_quat_to_euler)(q, s).third != 0,
                  "1e-3 off the lock: near, not at it");
            q = QN_S(qn_euler_to_quat)(QN_S(euler)(0.7, proper ? 1 : 0.5, -0.4), s);
            CHECK(!QN_S(qn_gimbal_locked)(q, s, (QN_REAL)0.1), "gimbal_locked: false away from it");
        }
        /* the proper sequences' lock at second = 0 is exact also from angles */
        if (proper) {
            QUAT q = QN_S(qn_euler_to_quat)(QN_S(euler)(0.7, 0, -0.4), s);
            QN_S(qn_euler) e = QN_S(qn_quat_to_euler)(q, s);
            CHECK(QN_S(qn_gimbal_locked)(q, s, 0) && e.third == 0 && e.second == 0 &&
                      fabs(e.first - 0.3) <= 4 * TOL,
                  "proper Euler at second = 0: (first + third, 0, 0)");
        }
        CHECK(!QN_S(qn_gimbal_locked)(zx, s, 1) && QN_S(all_nan_quat)(QN_S(qn_euler_to_quat)(
                                                       QN_S(euler)(NAN, 0, 0), s)),
              "invalid input: not locked, NaN");
        {
            QN_S(qn_euler) e = QN_S(qn_quat_to_euler)(zx, s);
            CHECK(isnan(e.first) && isnan(e.second) && isnan(e.third), "zero q -> NaN angles");
        }
    }
    /* components spanning the exponent range: |Z1| |Z2| (about 1e-345, float 1e-46) is
     * below the floats, yet the angles are those of the exact input, (-90, 90, 90) deg */
    {
        const int dbl = sizeof(QN_REAL) == sizeof(double);
        QUAT q = QN_S(quat)(dbl ? 1e-45 : 1e-7, dbl ? 3e-300 : 3e-39, dbl ? -1e-45 : -1e-7,
                            dbl ? 4e-300 : 4e-39);
        YPR r = QN_S(qn_quat_to_ypr)(q);
        CHECK(fabs(r.yaw + QN_PI / 2) <= TOL && fabs(r.pitch - QN_PI / 2) <= TOL &&
                  fabs(r.roll - QN_PI / 2) <= TOL,
              "quat_to_ypr: no underflow when q spans the exponent range");
        for (k = 0; k < 24; k++)
            CHECK(QN_S(quat_dist)(QN_S(qn_euler_to_quat)(QN_S(qn_quat_to_euler)(q, seqs[k]), seqs[k]), q) <=
                      4 * TOL,
                  "quat_to_euler round trip when q spans the exponent range");
    }

    /* ZYX's exact lock is quat_to_ypr's: w == y, x == -z; the xyz one keeps the heading first */
    {
        QUAT up = QN_S(quat)(0.3, 0.5, -0.3, 0.5);
        QN_S(qn_euler) e = QN_S(qn_quat_to_euler)(up, zyx);
        QN_S(qn_euler) x = QN_S(qn_quat_to_euler)(up, xyz);
        CHECK(e.third == 0 && x.third == 0 && x.first == -e.first && x.second == e.second,
              "lock: ZYX (yaw - roll, 90, 0), xyz (roll - yaw, 90, 0)");
        CHECK(QN_S(qn_gimbal_locked)(up, zyx, 0) && QN_S(qn_gimbal_locked)(up, xyz, 0) &&
                  !QN_S(qn_gimbal_locked)(up, seqs[1], (QN_REAL)0.1) &&
                  !QN_S(qn_gimbal_locked)(up, zyx, (QN_REAL)NAN),
              "gimbal_locked: the same set for ZYX and xyz, another for XYZ; NaN tol is false");
    }
    /* invalid sequences */
    {
        qn_euler_seq s = zyx, bad[3];
        const char *names[] = {"", "zy", "zyxz", "ZyX", "ZZX", "XYY", "abc", "ZYx", "XY1"};
        unsigned i;
        for (i = 0; i < sizeof names / sizeof names[0]; i++) {
            qn_euler_seq t = s;
            CHECK(!qn_euler_seq_parse(names[i], &t) && same_bits(&t, &s, sizeof s),
                  "qn_euler_seq_parse rejects a bad name and leaves seq alone");
        }
        CHECK(!qn_euler_seq_parse(NULL, &s), "qn_euler_seq_parse rejects NULL");
        bad[0] = bad[1] = bad[2] = s;
        bad[0].axis[1] = 3;
        bad[1].axis[1] = bad[1].axis[0];
        bad[2].extrinsic = 2;
        for (i = 0; i < 3; i++) {
            QN_S(qn_euler) e = QN_S(qn_quat_to_euler)(QN_S(quat)(0, 0, 0, 1), bad[i]);
            CHECK(isnan(e.first) && isnan(e.second) && isnan(e.third) &&
                      QN_S(all_nan_quat)(QN_S(qn_euler_to_quat)(QN_S(euler)(0, 0, 0), bad[i])) &&
                      !QN_S(qn_gimbal_locked)(QN_S(quat)(0, 0, 0, 1), bad[i], 10),
                  "invalid seq struct: NaN, not locked");
        }
    }

    /* MRP: shadow set, 180 degrees, round trips, p = e tan(theta/4) */
    {
        VEC3 p = QN_S(qn_quat_to_mrp)(QN_S(quat)(0.6, 0, 0.8, 0));
        VEC3 pn = QN_S(qn_quat_to_mrp)(QN_S(quat)(-0.6, -0.0, -0.8, -0.0));
        QUAT q = QN_S(qn_normalize)(QN_S(quat)(0.1, -0.7, 0.2, -0.6)), qs;
        QN_AXIS_ANGLE_T aa = QN_S(qn_quat_to_axis_angle)(q);
        VEC3 m = QN_S(qn_quat_to_mrp)(q), sh;
        double n2 = (double)m.x * m.x + (double)m.y * m.y + (double)m.z * m.z;
        CHECK(p.x == (QN_REAL)0.6 && p.y == 0 && p.z == (QN_REAL)0.8, "MRP at 180 degrees: |p| == 1");
        CHECK(pn.x == -p.x && pn.z == -p.z, "MRP at w = -0: -p (w = -0 counts as +0)");
        CHECK(n2 <= 1, "MRP: |p| <= 1 also for w < 0");
        CHECK(fabs(m.x - aa.axis.x * tan(aa.angle / 4)) + fabs(m.y - aa.axis.y * tan(aa.angle / 4)) +
                      fabs(m.z - aa.axis.z * tan(aa.angle / 4)) <= 8 * TOL,
              "MRP == e tan(theta/4)");
        CHECK(QN_S(quat_dist)(QN_S(qn_mrp_to_quat)(m), q) <= 4 * TOL, "mrp_to_quat(quat_to_mrp(q)) == +-q");
        sh.x = (QN_REAL)(-m.x / n2), sh.y = (QN_REAL)(-m.y / n2), sh.z = (QN_REAL)(-m.z / n2);
        qs = QN_S(qn_mrp_to_quat)(sh);
        CHECK(qs.w < 0 && QN_S(quat_dist)(qs, q) <= 8 * TOL, "the shadow -p/|p|^2 gives -q");
        sh.x = (QN_REAL)1e30, sh.y = 0, sh.z = (QN_REAL)QN_REAL_MAX;
        qs = QN_S(qn_mrp_to_quat)(sh);
        CHECK(qs.x == 0 && qs.z == 0 && qs.w == -1, "huge MRP: 360 degrees, no NaN");
        sh.z = (QN_REAL)INFINITY;
        CHECK(QN_S(all_nan_quat)(QN_S(qn_mrp_to_quat)(sh)), "infinite MRP -> NaN");
        p = QN_S(qn_quat_to_mrp)(zx);
        CHECK(isnan(p.x) && isnan(p.y) && isnan(p.z), "zero q -> NaN MRP");
    }

    /* Gibbs: infinite at 180 degrees (not NaN), q and -q agree, back from inf */
    {
        VEC3 g = QN_S(qn_quat_to_gibbs)(QN_S(quat)(1, 0, 0, 0));
        VEC3 gn = QN_S(qn_quat_to_gibbs)(QN_S(quat)(-1, -0.0, -0.0, -0.0)), gi;
        QUAT q = QN_S(qn_normalize)(QN_S(quat)(0.1, -0.7, 0.2, -0.6)), b;
        QN_AXIS_ANGLE_T aa = QN_S(qn_quat_to_axis_angle)(q);
        double t = tan(aa.angle / 2);
        CHECK(isinf(g.x) && g.x > 0 && g.y == 0 && g.z == 0, "Gibbs at 180 about x: (inf, 0, 0)");
        CHECK(gn.x == g.x && gn.y == 0 && gn.z == 0, "Gibbs: -q gives the same infinite vector");
        g = QN_S(qn_quat_to_gibbs)(q);
        CHECK(fabs(g.x - aa.axis.x * t) + fabs(g.y - aa.axis.y * t) + fabs(g.z - aa.axis.z * t) <= 16 * TOL,
              "Gibbs == e tan(theta/2)");
        CHECK(QN_S(quat_dist)(QN_S(qn_gibbs_to_quat)(g), q) <= 4 * TOL, "gibbs_to_quat(quat_to_gibbs(q))");
        gi.x = (QN_REAL)INFINITY, gi.y = -(QN_REAL)INFINITY, gi.z = 5;
        b = QN_S(qn_gibbs_to_quat)(gi);
        CHECK(fabs(b.x - sqrt(0.5)) <= TOL && fabs(b.y + sqrt(0.5)) <= TOL && b.z == 0 && b.w == 0,
              "infinite Gibbs components: the axis of their signs, w = 0");
        gi.x = (QN_REAL)1e30, gi.y = (QN_REAL)QN_REAL_MAX, gi.z = 0;
        b = QN_S(qn_gibbs_to_quat)(gi);
        CHECK(b.y == 1 && b.w >= 0 && b.w < (QN_REAL)1e-30, "huge Gibbs vector: unit, no overflow");
        gi.z = (QN_REAL)NAN;
        CHECK(QN_S(all_nan_quat)(QN_S(qn_gibbs_to_quat)(gi)), "NaN Gibbs -> NaN");
        g = QN_S(qn_quat_to_gibbs)(QN_S(quat)(0, (QN_REAL)INFINITY, 0, 1));
        CHECK(isnan(g.x) && isnan(g.y) && isnan(g.z), "infinite q -> NaN Gibbs");
    }
}

/* max |a - b| over k reals relative to max(1, max |b|) (products of huge inputs are
 * huge), NaN equal to NaN and to nothing else */
static double QN_S(max_diff)(const QN_REAL *a, const QN_REAL *b, int k)
{
    double e = 0, scale = 1;
    int i;
    for (i = 0; i < k; i++) {
        e = fmax(e, isnan(a[i]) || isnan(b[i]) ? (isnan(a[i]) && isnan(b[i]) ? 0 : INFINITY)
                                               : fabs((double)a[i] - b[i]));
        scale = isnan(b[i]) ? scale : fmax(scale, fabs((double)b[i]));
    }
    return e / scale;
}

/* The batch functions: every element is the function of its own input alone
 * (the whole array, the element alone and in place give the same bits) and
 * agrees with the single-value function to a few ulp, also next to invalid
 * elements and elements that need rescaling or the huge-argument reduction of
 * sin and cos. */
#define BATCH_N 37
#define QN_R(p) ((QN_REAL *)(void *)(p))
#define BATCH_CHECK(what, call1, got, ref, k)                                                  \
    do {                                                                                       \
        double e_ = 0;                                                                         \
        int i_, same_ = 1;                                                                     \
        for (i_ = 0; i_ < BATCH_N; i_++) {                                                     \
            call1;                                                                             \
            same_ &= memcmp(&one_, &(got)[i_], sizeof one_) == 0;                              \
            e_ = fmax(e_, QN_S(max_diff)(QN_R(&(got)[i_]), QN_R(&(ref)[i_]), k));              \
        }                                                                                      \
        CHECK(same_, what ": each element alone gives the same bits");                         \
        CHECK(e_ <= 4 * TOL, what ": within a few ulp of the single-value function");          \
    } while (0)

static void QN_S(test_batch)(void)
{
    static QUAT q[BATCH_N], p[BATCH_N], m[BATCH_N], m1[BATCH_N];
    static YPR a[BATCH_N], a1[BATCH_N];
    static DCM C[BATCH_N], C1[BATCH_N];
    static VEC3 v[BATCH_N], r[BATCH_N], r1[BATCH_N];
    const QN_REAL big = (QN_REAL)(sizeof(QN_REAL) == 8 ? 1e100 : 1e20);
    unsigned long seed = 20240613;
    int i, j;
    for (i = 0; i < BATCH_N; i++) {
        QN_REAL u[14];
        for (j = 0; j < 14; j++) {
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            u[j] = (QN_REAL)((double)(seed >> 11) / 9007199254740992.0 * 2 - 1);
        }
        q[i] = QN_S(quat)(u[0], u[1], u[2], u[3]);
        p[i] = QN_S(quat)(u[4], u[5], u[6], u[7]);
        v[i].x = u[8], v[i].y = u[9], v[i].z = u[10];
        a[i].yaw = 4 * u[11], a[i].pitch = 2 * u[12], a[i].roll = 4 * u[13];
    }
    q[3] = QN_S(quat)(0, 0, 0, 0);
    q[4] = QN_S(quat)(NAN, 0, 0, 1);
    q[5] = QN_S(quat)(big, -big, 0, big / 2); /* squares overflow: rescaled */
    q[6] = QN_S(quat)(0.5, 0.5, -0.5, 0.5);   /* exact lock */
    q[7] = QN_S(quat)(1 / big, 0, 0, 1 / big);
    a[3].yaw = (QN_REAL)1e7; /* beyond the vector argument reduction */
    a[4].pitch = NAN;
    a[5].roll = (QN_REAL)INFINITY;
    v[8].x = v[8].y = v[8].z = 0;
    v[9].x = 1 / big;
    for (i = 0; i < BATCH_N; i++)
        C[i] = QN_S(qn_quat_to_dcm)(q[i]);
    C[10].m[1][0] = -C[10].m[1][0], C[10].m[1][1] = -C[10].m[1][1], C[10].m[1][2] = -C[10].m[1][2];
    {
        YPR ref[BATCH_N], one_;
        for (i = 0; i < BATCH_N; i++)
            ref[i] = QN_S(qn_quat_to_ypr)(q[i]);
        QN_S(qn_quat_to_ypr_n)(q, a1, BATCH_N);
        BATCH_CHECK("quat_to_ypr_n", QN_S(qn_quat_to_ypr_n)(&q[i_], &one_, 1), a1, ref, 3);
    }
    {
        QUAT ref[BATCH_N], one_;
        for (i = 0; i < BATCH_N; i++)
            ref[i] = QN_S(qn_ypr_to_quat)(a[i]);
        QN_S(qn_ypr_to_quat_n)(a, m, BATCH_N);
        BATCH_CHECK("ypr_to_quat_n", QN_S(qn_ypr_to_quat_n)(&a[i_], &one_, 1), m, ref, 4);
        for (i = 0; i < BATCH_N; i++)
            ref[i] = QN_S(qn_dcm_to_quat)(C[i]);
        QN_S(qn_dcm_to_quat_n)(C, m, BATCH_N);
        BATCH_CHECK("dcm_to_quat_n", QN_S(qn_dcm_to_quat_n)(&C[i_], &one_, 1), m, ref, 4);
        for (i = 0; i < BATCH_N; i++)
            ref[i] = QN_S(qn_multiply)(p[i], q[i]);
        QN_S(qn_multiply_n)(p, q, m, BATCH_N);
        BATCH_CHECK("multiply_n", QN_S(qn_multiply_n)(&p[i_], &q[i_], &one_, 1), m, ref, 4);
        memcpy(m1, p, sizeof m1);
        QN_S(qn_multiply_n)(m1, q, m1, BATCH_N);
        CHECK(memcmp(m1, m, sizeof m) == 0, "multiply_n in place");
    }
    {
        DCM ref[BATCH_N], one_;
        for (i = 0; i < BATCH_N; i++)
            ref[i] = QN_S(qn_quat_to_dcm)(q[i]);
        QN_S(qn_quat_to_dcm_n)(q, C1, BATCH_N);
        BATCH_CHECK("quat_to_dcm_n", QN_S(qn_quat_to_dcm_n)(&q[i_], &one_, 1), C1, ref, 9);
    }
    {
        VEC3 ref[BATCH_N], one_;
        for (i = 0; i < BATCH_N; i++)
            ref[i] = QN_S(qn_to_body)(q[i], v[i]);
        QN_S(qn_to_body_n)(q, v, r, BATCH_N);
        BATCH_CHECK("to_body_n", QN_S(qn_to_body_n)(&q[i_], &v[i_], &one_, 1), r, ref, 3);
        memcpy(r1, v, sizeof r1);
        QN_S(qn_to_body_n)(q, r1, r1, BATCH_N);
        CHECK(memcmp(r1, r, sizeof r) == 0, "to_body_n in place");
        for (i = 0; i < BATCH_N; i++)
            ref[i] = QN_S(qn_to_ref)(q[i], v[i]);
        QN_S(qn_to_ref_n)(q, v, r, BATCH_N);
        BATCH_CHECK("to_ref_n", QN_S(qn_to_ref_n)(&q[i_], &v[i_], &one_, 1), r, ref, 3);
    }
}

static void QN_S(test_all)(void)
{
    QN_S(test_batch)();
    QN_S(test_operations)();
    QN_S(test_named_cases)();
    QN_S(test_identities)();
    QN_S(test_euler)();
}

#undef QN_R
#undef BATCH_N
#undef BATCH_CHECK
#undef QUAT
#undef VEC3
#undef YPR
#undef DCM
