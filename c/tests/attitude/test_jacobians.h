/*
 * test_jacobians.h — the Jacobians of c/src/attitude/jacobians.h against central
 * differences of the functions they differentiate (step FD_H, tolerance FD_TOL
 * relative to the largest entry), their identities (J q = 0 where the function is
 * scale-invariant, r = J_p p = J_q q for the bilinear ones), their limits and their
 * NaN; written once and included by test_attitude.c for double and for float.
 */

/* a function and its Jacobian on flat arrays: the inputs in struct order (two inputs
 * one after the other), the Jacobian row-major with the inputs' columns side by side */
#define JQUAT QN_S(qn_quat)
#define JVEC3 QN_S(qn_vec3)
#define JYPR QN_S(qn_ypr)
#define JDCM QN_S(qn_dcm)

typedef struct {
    const char *name;
    int nin, nout, scale_invariant; /* scale_invariant: of the first four inputs, q */
    void (*f)(const QN_REAL *in, QN_REAL *out);
    void (*jac)(const QN_REAL *in, QN_REAL *J);
} QN_S(jac_case);

#define JQ(in) QN_S(quat)((in)[0], (in)[1], (in)[2], (in)[3])
#define JV(in) QN_S(jac_vec3)((in)[0], (in)[1], (in)[2])

static JVEC3 QN_S(jac_vec3)(QN_REAL x, QN_REAL y, QN_REAL z)
{
    JVEC3 v;
    v.x = x, v.y = y, v.z = z;
    return v;
}

static void QN_S(jac_put4)(JQUAT q, QN_REAL *o) { o[0] = q.x, o[1] = q.y, o[2] = q.z, o[3] = q.w; }
static void QN_S(jac_put3)(JVEC3 v, QN_REAL *o) { o[0] = v.x, o[1] = v.y, o[2] = v.z; }

/* the rows of a matrix of `cols` columns into columns [at, at + cols) of J's `width` */
static void QN_S(jac_place)(const QN_REAL *m, int rows, int cols, QN_REAL *J, int width, int at)
{
    int i, j;
    for (i = 0; i < rows; i++)
        for (j = 0; j < cols; j++)
            J[i * width + at + j] = m[i * cols + j];
}

static void QN_S(f_quat_to_ypr)(const QN_REAL *in, QN_REAL *o)
{
    JYPR r = QN_S(qn_quat_to_ypr)(JQ(in));
    o[0] = r.yaw, o[1] = r.pitch, o[2] = r.roll;
}
static void QN_S(j_quat_to_ypr)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_mat3x4) m = QN_S(qn_quat_to_ypr_jacobian)(JQ(in));
    QN_S(jac_place)(&m.m[0][0], 3, 4, J, 4, 0);
}
static void QN_S(f_ypr_to_quat)(const QN_REAL *in, QN_REAL *o)
{
    JYPR a;
    a.yaw = in[0], a.pitch = in[1], a.roll = in[2];
    QN_S(jac_put4)(QN_S(qn_ypr_to_quat)(a), o);
}
static void QN_S(j_ypr_to_quat)(const QN_REAL *in, QN_REAL *J)
{
    JYPR a;
    QN_S(qn_mat4x3) m;
    a.yaw = in[0], a.pitch = in[1], a.roll = in[2];
    m = QN_S(qn_ypr_to_quat_jacobian)(a);
    QN_S(jac_place)(&m.m[0][0], 4, 3, J, 3, 0);
}
static void QN_S(f_quat_to_dcm)(const QN_REAL *in, QN_REAL *o)
{
    JDCM C = QN_S(qn_quat_to_dcm)(JQ(in));
    QN_S(jac_place)(&C.m[0][0], 9, 1, o, 1, 0);
}
static void QN_S(j_quat_to_dcm)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_mat3x3x4) m = QN_S(qn_quat_to_dcm_jacobian)(JQ(in));
    QN_S(jac_place)(&m.m[0][0][0], 9, 4, J, 4, 0);
}
static void QN_S(f_quat_to_rotvec)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put3)(QN_S(qn_quat_to_rotvec)(JQ(in)), o);
}
static void QN_S(j_quat_to_rotvec)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_mat3x4) m = QN_S(qn_quat_to_rotvec_jacobian)(JQ(in));
    QN_S(jac_place)(&m.m[0][0], 3, 4, J, 4, 0);
}
static void QN_S(f_rotvec_to_quat)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put4)(QN_S(qn_rotvec_to_quat)(JV(in)), o);
}
static void QN_S(j_rotvec_to_quat)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_mat4x3) m = QN_S(qn_rotvec_to_quat_jacobian)(JV(in));
    QN_S(jac_place)(&m.m[0][0], 4, 3, J, 3, 0);
}
static void QN_S(f_quat_to_mrp)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put3)(QN_S(qn_quat_to_mrp)(JQ(in)), o);
}
static void QN_S(j_quat_to_mrp)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_mat3x4) m = QN_S(qn_quat_to_mrp_jacobian)(JQ(in));
    QN_S(jac_place)(&m.m[0][0], 3, 4, J, 4, 0);
}
static void QN_S(f_mrp_to_quat)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put4)(QN_S(qn_mrp_to_quat)(JV(in)), o);
}
static void QN_S(j_mrp_to_quat)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_mat4x3) m = QN_S(qn_mrp_to_quat_jacobian)(JV(in));
    QN_S(jac_place)(&m.m[0][0], 4, 3, J, 3, 0);
}
static void QN_S(f_to_body)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put3)(QN_S(qn_to_body)(JQ(in), JV(in + 4)), o);
}
static void QN_S(j_to_body)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_rotate_jacobians) m = QN_S(qn_to_body_jacobian)(JQ(in), JV(in + 4));
    QN_S(jac_place)(&m.wrt_q.m[0][0], 3, 4, J, 7, 0);
    QN_S(jac_place)(&m.wrt_v.m[0][0], 3, 3, J, 7, 4);
}
static void QN_S(f_to_ref)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put3)(QN_S(qn_to_ref)(JQ(in), JV(in + 4)), o);
}
static void QN_S(j_to_ref)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_rotate_jacobians) m = QN_S(qn_to_ref_jacobian)(JQ(in), JV(in + 4));
    QN_S(jac_place)(&m.wrt_q.m[0][0], 3, 4, J, 7, 0);
    QN_S(jac_place)(&m.wrt_v.m[0][0], 3, 3, J, 7, 4);
}
static void QN_S(f_multiply)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put4)(QN_S(qn_multiply)(JQ(in), JQ(in + 4)), o);
}
static void QN_S(j_multiply)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_multiply_jacobians) m = QN_S(qn_multiply_jacobian)(JQ(in), JQ(in + 4));
    QN_S(jac_place)(&m.wrt_p.m[0][0], 4, 4, J, 8, 0);
    QN_S(jac_place)(&m.wrt_q.m[0][0], 4, 4, J, 8, 4);
}
static void QN_S(f_quat_rate)(const QN_REAL *in, QN_REAL *o)
{
    QN_S(jac_put4)(QN_S(qn_quat_rate)(JQ(in), JV(in + 4)), o);
}
static void QN_S(j_quat_rate)(const QN_REAL *in, QN_REAL *J)
{
    QN_S(qn_quat_rate_jacobians) m = QN_S(qn_quat_rate_jacobian)(JQ(in), JV(in + 4));
    QN_S(jac_place)(&m.wrt_q.m[0][0], 4, 4, J, 7, 0);
    QN_S(jac_place)(&m.wrt_omega.m[0][0], 4, 3, J, 7, 4);
}

static const QN_S(jac_case) QN_S(jac_cases)[] = {
    {"quat_to_ypr", 4, 3, 1, QN_S(f_quat_to_ypr), QN_S(j_quat_to_ypr)},
    {"ypr_to_quat", 3, 4, 0, QN_S(f_ypr_to_quat), QN_S(j_ypr_to_quat)},
    {"quat_to_dcm", 4, 9, 1, QN_S(f_quat_to_dcm), QN_S(j_quat_to_dcm)},
    {"quat_to_rotvec", 4, 3, 1, QN_S(f_quat_to_rotvec), QN_S(j_quat_to_rotvec)},
    {"rotvec_to_quat", 3, 4, 0, QN_S(f_rotvec_to_quat), QN_S(j_rotvec_to_quat)},
    {"quat_to_mrp", 4, 3, 1, QN_S(f_quat_to_mrp), QN_S(j_quat_to_mrp)},
    {"mrp_to_quat", 3, 4, 0, QN_S(f_mrp_to_quat), QN_S(j_mrp_to_quat)},
    {"to_body", 7, 3, 0, QN_S(f_to_body), QN_S(j_to_body)},
    {"to_ref", 7, 3, 0, QN_S(f_to_ref), QN_S(j_to_ref)},
    {"multiply", 8, 4, 0, QN_S(f_multiply), QN_S(j_multiply)},
    {"quat_rate", 7, 4, 0, QN_S(f_quat_rate), QN_S(j_quat_rate)},
};

/* The largest |J - central difference| over the largest |J|, at `in`. */
static double QN_S(jac_fd_error)(const QN_S(jac_case) * c, const QN_REAL *in, QN_REAL *J)
{
    QN_REAL x[8], fp[9], fm[9];
    double err = 0, big = 0;
    int i, k;
    c->jac(in, J);
    for (k = 0; k < c->nin; k++) {
        for (i = 0; i < c->nin; i++)
            x[i] = in[i];
        x[k] = in[k] + (QN_REAL)FD_H;
        c->f(x, fp);
        x[k] = in[k] - (QN_REAL)FD_H;
        c->f(x, fm);
        for (i = 0; i < c->nout; i++) {
            double fd = ((double)fp[i] - fm[i]) / (2 * FD_H);
            err = fmax(err, fabs(J[i * c->nin + k] - fd));
            big = fmax(big, fabs(J[i * c->nin + k]));
        }
    }
    return err / big;
}

static void QN_S(test_jacobians)(void)
{
    /* away from every singularity (no lock, no 180 degrees, no wrap of yaw or roll);
     * q not unit, so that the normalization is differentiated too */
    static const double inputs[3][8] = {
        {0.13, -0.91, 0.26, 0.78, 0.4, -1.1, 0.7, -0.2},
        {-0.39, 0.52, 0.65, 0.26, -2.0, 0.3, 1.5, 0.9},
        {0.05, 0.02, -0.11, -1.7, 0.1, 0.05, -0.3, 1.2},
    };
    const size_t n = sizeof QN_S(jac_cases) / sizeof QN_S(jac_cases)[0];
    QN_REAL in[8], J[9 * 8], fq[9], scaled[8];
    size_t c, t;
    int i, k, nan_everywhere;
    for (c = 0; c < n; c++) {
        const QN_S(jac_case) *jc = &QN_S(jac_cases)[c];
        for (t = 0; t < 3; t++) {
            double err;
            for (i = 0; i < 8; i++)
                in[i] = (QN_REAL)inputs[t][i];
            err = QN_S(jac_fd_error)(jc, in, J);
            if (!(err <= FD_TOL))
                fprintf(stderr, "%s at input %d: %.3g from central differences\n", jc->name,
                        (int)t, err);
            CHECK(err <= FD_TOL, "Jacobian == central differences of its function");
            if (jc->scale_invariant) {
                double worst = 0, big = 0;
                for (i = 0; i < jc->nout; i++) {
                    double s = 0;
                    for (k = 0; k < 4; k++) {
                        s += (double)J[i * 4 + k] * in[k];
                        big = fmax(big, fabs(J[i * 4 + k] * in[k]));
                    }
                    worst = fmax(worst, fabs(s));
                }
                CHECK(worst <= 16 * TOL * big, "J q == 0 for a scale-invariant function");
                /* J(s q) == J(q) / s, also where s q needs the power-of-two rescaling */
                for (i = 0; i < 4; i++)
                    scaled[i] = QN_M(ldexp)(in[i], -70);
                jc->jac(scaled, J + 36);
                for (i = 0, worst = 0; i < 4 * jc->nout; i++)
                    worst = fmax(worst, fabs(ldexp(J[36 + i], -70) - J[i]));
                CHECK(worst <= 16 * TOL * big, "J(s q) == J(q) / s");
            }
            if (jc->nin == 8 || jc->nin == 7) { /* bilinear: J_a a == f == J_b b */
                int na = 4, nb = jc->nin - 4;
                jc->f(in, fq);
                for (i = 0, k = 1; i < jc->nout; i++) {
                    double sa = 0, sb = 0;
                    int j;
                    for (j = 0; j < na; j++)
                        sa += (double)J[i * jc->nin + j] * in[j];
                    for (j = 0; j < nb; j++)
                        sb += (double)J[i * jc->nin + na + j] * in[na + j];
                    if (jc->f == QN_S(f_multiply) || jc->f == QN_S(f_quat_rate))
                        k = k && fabs(sa - fq[i]) <= 8 * TOL && fabs(sb - fq[i]) <= 8 * TOL;
                    else /* to_body, to_ref: linear in v only */
                        k = k && fabs(sb - fq[i]) <= 8 * TOL * 4;
                }
                CHECK(k, "J_v v == f(q, v), and J_p p == J_q q == f(p, q) where bilinear");
            }
        }
        /* NaN input: NaN in every entry */
        for (i = 0; i < 8; i++)
            in[i] = (QN_REAL)inputs[0][i];
        for (k = 0; k < jc->nin; k++) {
            QN_REAL keep = in[k];
            in[k] = (QN_REAL)NAN;
            jc->jac(in, J);
            for (i = 0, nan_everywhere = 1; i < jc->nout * jc->nin; i++)
                nan_everywhere = nan_everywhere && isnan(J[i]);
            CHECK(nan_everywhere, "a NaN input gives a NaN Jacobian");
            in[k] = keep;
        }
    }
    {
        /* singularities: NaN where no derivative exists, limits where one does */
        const JQUAT lock = QN_S(quat)(0.5, 0.5, -0.5, 0.5), rot180 = QN_S(quat)(0.6, 0, -0.8, 0);
        const JQUAT neg180 = QN_S(quat)(0.6, 0, -0.8, -0.0), id = QN_S(quat)(0, 0, 0, -2);
        QN_S(qn_mat3x4) a = QN_S(qn_quat_to_ypr_jacobian)(lock);
        QN_S(qn_mat3x4) b = QN_S(qn_quat_to_rotvec_jacobian)(rot180);
        QN_S(qn_mat3x4) b2 = QN_S(qn_quat_to_rotvec_jacobian)(neg180);
        QN_S(qn_mat3x4) m = QN_S(qn_quat_to_mrp_jacobian)(rot180);
        QN_S(qn_mat3x4) r0 = QN_S(qn_quat_to_rotvec_jacobian)(id);
        QN_S(qn_mat4x3) v0 = QN_S(qn_rotvec_to_quat_jacobian)(QN_S(jac_vec3)(0, 0, 0));
        QN_S(qn_mat4x3) p0 = QN_S(qn_mrp_to_quat_jacobian)(QN_S(jac_vec3)(0, 0, 0));
        QN_S(qn_mat4x3) pinf = QN_S(qn_mrp_to_quat_jacobian)(QN_S(jac_vec3)(0, QN_REAL_MAX / 4, 0));
        int all_nan = 1, limit = 1;
        for (i = 0; i < 3; i++)
            for (k = 0; k < 4; k++) {
                all_nan = all_nan && isnan(a.m[i][k]) && isnan(b.m[i][k]) && isnan(m.m[i][k]) &&
                          isnan(b2.m[i][k]);
                /* q = -2 identity: r = 2 atan2(|u|, |w|) sign(w) u/|u|, dr/du = 2/w I = -I */
                limit = limit && r0.m[i][k] == (i == k ? (QN_REAL)-1 : 0);
            }
        CHECK(all_nan, "gimbal lock (ypr), 180 degrees (rotvec, mrp): NaN");
        CHECK(limit, "quat_to_rotvec_jacobian at angle 0: [2/w I, 0]");
        for (i = 0, limit = 1; i < 4; i++)
            for (k = 0; k < 3; k++)
                limit = limit && v0.m[i][k] == (i == k ? (QN_REAL)0.5 : 0) &&
                        p0.m[i][k] == (i == k ? (QN_REAL)2 : 0) && pinf.m[i][k] == 0;
        CHECK(limit, "rotvec_to_quat_jacobian(0) == [I/2; 0]; mrp_to_quat_jacobian: 2I, 0 at inf");
    }
}

#undef JQ
#undef JV
#undef JQUAT
#undef JVEC3
#undef JYPR
#undef JDCM
