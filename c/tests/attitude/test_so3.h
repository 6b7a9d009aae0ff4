/*
 * test_so3.h — tests of the SO(3) Jacobians and of the yaw/pitch/roll covariance
 * conversions (c/src/attitude/so3.h, uncertainty.h), written once and included by
 * test_attitude.c for double and for float (QN_REAL, QN_S, QN_M, TOL, FD_H, FD_TOL).
 * The reference tables are tests/reference/data/so3_*.txt (generate_so3.py).
 */

#define S3_VEC QN_S(qn_vec3)
#define S3_MAT QN_S(qn_mat3)
#define S3_YPR QN_S(qn_ypr)
#define S3_IS_FLOAT (QN_MANT_DIG < 53)

static S3_VEC QN_S(s3_vec)(double x, double y, double z)
{
    S3_VEC v;
    v.x = (QN_REAL)x, v.y = (QN_REAL)y, v.z = (QN_REAL)z;
    return v;
}

static S3_MAT QN_S(s3_mul)(S3_MAT a, S3_MAT b)
{
    S3_MAT c;
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (c.m[i][j] = 0, k = 0; k < 3; k++)
                c.m[i][j] += a.m[i][k] * b.m[k][j];
    return c;
}

/* max |a - b| over the entries, relative to max(1, max |b|) */
static double QN_S(s3_dist)(S3_MAT a, const double *b)
{
    double d = 0, big = 1;
    int i;
    for (i = 0; i < 9; i++) {
        d = fmax(d, fabs((double)a.m[i / 3][i % 3] - b[i]));
        big = fmax(big, fabs(b[i]));
    }
    return isnan(d) ? INFINITY : d / big;
}

static double QN_S(s3_dist_m)(S3_MAT a, S3_MAT b)
{
    double v[9];
    int i;
    for (i = 0; i < 9; i++)
        v[i] = b.m[i / 3][i % 3];
    return QN_S(s3_dist)(a, v);
}

static int QN_S(s3_all_nan)(S3_MAT a)
{
    int i, n = 0;
    for (i = 0; i < 9; i++)
        n += isnan(a.m[i / 3][i % 3]) != 0;
    return n == 9;
}

static S3_MAT QN_S(s3_of)(const double *v)
{
    S3_MAT a;
    int i;
    for (i = 0; i < 9; i++)
        a.m[i / 3][i % 3] = (QN_REAL)v[i];
    return a;
}

/* the body-frame error of q against q0: quat_to_rotvec(multiply(q, conjugate(q0))) */
static S3_VEC QN_S(s3_body_error)(QN_S(qn_quat) q, QN_S(qn_quat) q0)
{
    return QN_S(qn_quat_to_rotvec)(QN_S(qn_multiply)(q, QN_S(qn_conjugate)(q0)));
}

/* every row of the table within tol (double), tol_f (float rows, in float) */
static void QN_S(s3_reference)(const char *dir)
{
    enum { MAX_ROWS = 400 };
    static double v[MAX_ROWS * 39];
    static int is32[MAX_ROWS];
    S3_MAT (*const fn[4])(S3_VEC) = {QN_S(qn_so3_right_jacobian), QN_S(qn_so3_left_jacobian),
                                      QN_S(qn_so3_right_jacobian_inverse),
                                      QN_S(qn_so3_left_jacobian_inverse)};
    const double tol = S3_IS_FLOAT ? 2e-6 : 1e-14;
    double worst[4] = {0, 0, 0, 0}, worst_m = 0, worst_cov = 0;
    int n, r, k, tested = 0;
    n = read_rows(dir, "so3_jacobians", 39, 39, v, is32, MAX_ROWS);
    for (r = 0; r < n; r++) {
        const double *row = v + 39 * r;
        if (S3_IS_FLOAT && !is32[r])
            continue;
        tested++;
        for (k = 0; k < 4; k++)
            worst[k] = fmax(worst[k], QN_S(s3_dist)(fn[k](QN_S(s3_vec)(row[0], row[1], row[2])),
                                                    row + 3 + 9 * k));
    }
    CHECK(tested > 0, "so3_jacobians: rows of this precision");
    for (k = 0; k < 4; k++)
        CHECK(worst[k] <= tol, "so3 Jacobians within 1e-14 (float 2e-6) of mpmath");
    n = read_rows(dir, "so3_ypr_error_jacobian", 12, 12, v, is32, MAX_ROWS);
    for (r = 0; r < n; r++) {
        const double *row = v + 12 * r;
        S3_YPR a;
        if (S3_IS_FLOAT && !is32[r])
            continue;
        a.yaw = (QN_REAL)row[0], a.pitch = (QN_REAL)row[1], a.roll = (QN_REAL)row[2];
        worst_m = fmax(worst_m, QN_S(s3_dist)(QN_S(qn_ypr_error_jacobian)(a), row + 3));
    }
    CHECK(worst_m <= tol, "ypr_error_jacobian within 1e-14 (float 2e-6) of mpmath");
    n = read_rows(dir, "so3_ypr_cov", 30, 30, v, is32, MAX_ROWS);
    for (r = 0; r < n; r++) {
        const double *row = v + 30 * r;
        S3_YPR a;
        S3_MAT cov = QN_S(s3_of)(row + 3);
        if (S3_IS_FLOAT && !is32[r])
            continue;
        a.yaw = (QN_REAL)row[0], a.pitch = (QN_REAL)row[1], a.roll = (QN_REAL)row[2];
        worst_cov = fmax(worst_cov, QN_S(s3_dist)(QN_S(qn_ypr_cov_to_error_cov)(a, cov), row + 12));
        worst_cov = fmax(worst_cov, QN_S(s3_dist)(QN_S(qn_error_cov_to_ypr_cov)(a, cov), row + 21));
    }
    CHECK(worst_cov <= (S3_IS_FLOAT ? 1e-5 : 1e-14), "covariance conversions against mpmath");
    printf("reference so3 (%s): J_r %.2e, J_l %.2e, J_r^-1 %.2e, J_l^-1 %.2e, M %.2e, "
           "covariances %.2e\n",
           S3_IS_FLOAT ? "float" : "double", worst[0], worst[1], worst[2], worst[3], worst_m,
           worst_cov);
}

static void QN_S(test_so3_identities)(void)
{
    /* named: a 1e-8 rotation, a moderate one, near pi, pi, just beyond pi */
    static const double phis[][3] = {{1e-8, -2e-8, 0.5e-8}, {0.3, -0.2, 0.9},
                                     {-1.2, 2.0, 0.4},      {0, 3.14159255358979, 0},
                                     {0, 0, -3.14159265358979}, {1.9, -1.9, 1.9 - 1e-6}};
    const double tol = 64 * TOL;
    size_t k;
    int i, j, sgn;
    for (k = 0; k < sizeof phis / sizeof phis[0]; k++) {
        S3_VEC phi = QN_S(s3_vec)(phis[k][0], phis[k][1], phis[k][2]);
        S3_VEC neg = QN_S(s3_vec)(-phis[k][0], -phis[k][1], -phis[k][2]);
        S3_MAT jr = QN_S(qn_so3_right_jacobian)(phi), jl = QN_S(qn_so3_left_jacobian)(phi);
        S3_MAT jri = QN_S(qn_so3_right_jacobian_inverse)(phi);
        S3_MAT jli = QN_S(qn_so3_left_jacobian_inverse)(phi), id, R, jrt;
        QN_S(qn_quat) q0 = QN_S(qn_rotvec_to_quat)(phi);
        QN_S(qn_dcm) C = QN_S(qn_quat_to_dcm)(q0);
        double fd = 0;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                id.m[i][j] = i == j;
                R.m[i][j] = C.m[j][i]; /* body to reference */
                jrt.m[i][j] = jr.m[j][i];
            }
        CHECK(QN_S(s3_dist_m)(QN_S(s3_mul)(jr, jri), id) <= tol, "J_r J_r^-1 == I");
        CHECK(QN_S(s3_dist_m)(QN_S(s3_mul)(jl, jli), id) <= tol, "J_l J_l^-1 == I");
        CHECK(QN_S(s3_dist_m)(jl, QN_S(qn_so3_right_jacobian)(neg)) == 0, "J_l(phi) == J_r(-phi)");
        CHECK(QN_S(s3_dist_m)(jli, QN_S(qn_so3_right_jacobian_inverse)(neg)) == 0,
              "J_l^-1(phi) == J_r^-1(-phi)");
        CHECK(QN_S(s3_dist_m)(jl, jrt) <= tol, "J_l == J_r^T");
        CHECK(QN_S(s3_dist_m)(jl, QN_S(s3_mul)(R, jr)) <= tol,
              "J_l == R J_r, R = quat_to_dcm(rotvec_to_quat(phi))^T");
        /* central differences of the exponential: the body-frame error of Exp(phi +- h e_j)
         * is +-h J_r e_j, the reference-frame one +-h J_l e_j */
        for (j = 0; j < 3; j++)
            for (sgn = 0; sgn < 2; sgn++) {
                S3_VEC p = phi, m = phi, ep, em;
                QN_REAL *pj = j == 0 ? &p.x : j == 1 ? &p.y : &p.z;
                QN_REAL *mj = j == 0 ? &m.x : j == 1 ? &m.y : &m.z;
                const S3_MAT *J = sgn ? &jl : &jr;
                *pj += (QN_REAL)FD_H, *mj -= (QN_REAL)FD_H;
                if (sgn) { /* multiply(Exp(phi), Exp(e)): e = rotvec(conj(q0) q) */
                    ep = QN_S(qn_quat_to_rotvec)(
                        QN_S(qn_multiply)(QN_S(qn_conjugate)(q0), QN_S(qn_rotvec_to_quat)(p)));
                    em = QN_S(qn_quat_to_rotvec)(
                        QN_S(qn_multiply)(QN_S(qn_conjugate)(q0), QN_S(qn_rotvec_to_quat)(m)));
                } else {
                    ep = QN_S(s3_body_error)(QN_S(qn_rotvec_to_quat)(p), q0);
                    em = QN_S(s3_body_error)(QN_S(qn_rotvec_to_quat)(m), q0);
                }
                fd = fmax(fd, fabs((ep.x - em.x) / (2 * FD_H) - J->m[0][j]));
                fd = fmax(fd, fabs((ep.y - em.y) / (2 * FD_H) - J->m[1][j]));
                fd = fmax(fd, fabs((ep.z - em.z) / (2 * FD_H) - J->m[2][j]));
            }
        CHECK(fd <= FD_TOL, "finite differences of the exponential give J_r, J_l");
    }
}

static void QN_S(test_so3_uncertainty)(void)
{
    const QN_REAL half_pi = (QN_REAL)(QN_PI / 2);
    S3_YPR a, lock, std;
    S3_MAT cov, back, M, Mi;
    static const double cov_v[9] = {4e-4, 1e-5, -2e-5, 1e-5, 1e-4, 3e-6, -2e-5, 3e-6, 9e-4};
    double d;
    int i;
    a.yaw = (QN_REAL)0.4, a.pitch = (QN_REAL)-1.2, a.roll = (QN_REAL)2.9;
    cov = QN_S(s3_of)(cov_v);
    back = QN_S(qn_error_cov_to_ypr_cov)(a, QN_S(qn_ypr_cov_to_error_cov)(a, cov));
    CHECK(QN_S(s3_dist_m)(back, cov) <= 64 * TOL * 1e-3, "ypr cov -> error cov -> ypr cov");
    back = QN_S(qn_ypr_cov_to_error_cov)(a, QN_S(qn_error_cov_to_ypr_cov)(a, cov));
    CHECK(QN_S(s3_dist_m)(back, cov) <= 64 * TOL * 1e-3, "error cov -> ypr cov -> error cov");
    for (i = 0; i < 9; i++)
        CHECK(back.m[i / 3][i % 3] == back.m[i % 3][i / 3], "covariance exactly symmetric");
    /* through the identity: M^-1 (M I M^T) M^-T == I */
    Mi = QN_S(qn_error_cov_to_ypr_cov)(a, QN_S(qn_ypr_cov_to_error_cov)(a, QN_S(s3_of)(
                                                 (const double[9]){1, 0, 0, 0, 1, 0, 0, 0, 1})));
    d = QN_S(s3_dist)(Mi, (const double[9]){1, 0, 0, 0, 1, 0, 0, 0, 1});
    CHECK(d <= 64 * TOL, "M^-1 M M^T M^-T == I");
    /* YprU: diagonal */
    std.yaw = (QN_REAL)0.02, std.pitch = (QN_REAL)0.01, std.roll = (QN_REAL)0.03;
    cov = QN_S(qn_ypr_cov_to_error_cov)(
        a, QN_S(s3_of)((const double[9]){(double)std.yaw * std.yaw, 0, 0, 0,
                                         (double)std.pitch * std.pitch, 0, 0, 0,
                                         (double)std.roll * std.roll}));
    CHECK(QN_S(s3_dist_m)(QN_S(qn_ypr_std_to_error_cov)(a, std), cov) <= TOL,
          "ypr_std_to_error_cov == ypr_cov_to_error_cov of diag(std^2)");
    /* at the lock and for invalid input: NaN everywhere */
    lock = a;
    lock.pitch = half_pi;
    CHECK(QN_S(s3_all_nan)(QN_S(qn_error_cov_to_ypr_cov)(lock, cov)), "pitch +90 deg: NaN");
    lock.pitch = -half_pi;
    CHECK(QN_S(s3_all_nan)(QN_S(qn_error_cov_to_ypr_cov)(lock, cov)), "pitch -90 deg: NaN");
    CHECK(!QN_S(s3_all_nan)(QN_S(qn_ypr_cov_to_error_cov)(lock, cov)), "forward defined at lock");
    lock.pitch = QN_M(nextafter)(half_pi, 0);
    CHECK(!QN_S(s3_all_nan)(QN_S(qn_error_cov_to_ypr_cov)(lock, cov)), "just inside the lock");
    std.pitch = -std.pitch;
    CHECK(QN_S(s3_all_nan)(QN_S(qn_ypr_std_to_error_cov)(a, std)), "negative std: NaN");
    std.pitch = NAN;
    CHECK(QN_S(s3_all_nan)(QN_S(qn_ypr_std_to_error_cov)(a, std)), "NaN std: NaN");
    cov.m[1][2] = INFINITY;
    CHECK(QN_S(s3_all_nan)(QN_S(qn_ypr_cov_to_error_cov)(a, cov)), "infinite cov: NaN");
    CHECK(QN_S(s3_all_nan)(QN_S(qn_error_cov_to_ypr_cov)(a, cov)), "infinite cov: NaN back");
    a.roll = NAN;
    CHECK(QN_S(s3_all_nan)(QN_S(qn_ypr_error_jacobian)(a)), "NaN angle: NaN M");
    CHECK(QN_S(s3_all_nan)(QN_S(qn_ypr_cov_to_error_cov)(a, QN_S(s3_of)(cov_v))), "NaN angle");
    CHECK(QN_S(s3_all_nan)(QN_S(qn_error_cov_to_ypr_cov)(a, QN_S(s3_of)(cov_v))), "NaN angle");
    CHECK(QN_S(s3_all_nan)(QN_S(qn_so3_right_jacobian)(QN_S(s3_vec)(0, NAN, 0))), "NaN J_r");
    CHECK(QN_S(s3_all_nan)(QN_S(qn_so3_left_jacobian)(QN_S(s3_vec)(INFINITY, 0, 0))), "inf J_l");
    CHECK(QN_S(s3_all_nan)(QN_S(qn_so3_right_jacobian_inverse)(QN_S(s3_vec)(0, 0, NAN))),
          "NaN J_r^-1");
    CHECK(QN_S(s3_all_nan)(QN_S(qn_so3_left_jacobian_inverse)(QN_S(s3_vec)(0, -INFINITY, 0))),
          "inf J_l^-1");
    /* zero: identity; huge: finite */
    CHECK(QN_S(s3_dist)(QN_S(qn_so3_right_jacobian_inverse)(QN_S(s3_vec)(0, 0, 0)),
                        (const double[9]){1, 0, 0, 0, 1, 0, 0, 0, 1}) == 0,
          "J_r^-1(0) == I");
    M = QN_S(qn_so3_right_jacobian)(QN_S(s3_vec)(1e30, -1e30, 3e30));
    for (i = 0; i < 9; i++)
        CHECK(isfinite(M.m[i / 3][i % 3]), "J_r of a huge rotation vector is finite");
}

static void QN_S(test_so3)(const char *reference_dir)
{
    QN_S(test_so3_identities)();
    QN_S(test_so3_uncertainty)();
    if (reference_dir != NULL)
        QN_S(s3_reference)(reference_dir);
}

#undef S3_VEC
#undef S3_MAT
#undef S3_YPR
#undef S3_IS_FLOAT
