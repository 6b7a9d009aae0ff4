/*
 * test_euler_dcm.h — tests of qn_dcm_to_euler and qn_euler_to_dcm, written once
 * and included by test_attitude.c for double and for float after
 * test_attitude_impl.h (whose helpers it uses): agreement with the quaternion
 * path and with yaw, pitch, roll, backward stability near and at the lock of
 * every sequence, the lock rule, the batch functions, invalid input.
 */

#define EULER QN_S(qn_euler)
#define DCM_T QN_S(qn_dcm)

/* |a - b| of angles, modulo 2 pi */
static double QN_S(angle_gap)(double a, double b) { return fabs(remainder(a - b, 2 * QN_PI)); }

/* first, third in (-pi, pi], second in [-pi/2, pi/2] or [0, pi], pi as rounded to the
 * precision (quatnav.h) */
static int QN_S(in_range)(EULER a, int proper)
{
    const QN_REAL pi = (QN_REAL)QN_PI, half_pi = (QN_REAL)(QN_PI / 2);
    return a.first > -pi && a.first <= pi && a.third > -pi && a.third <= pi &&
           (proper ? a.second >= 0 && a.second <= pi : fabs(a.second) <= half_pi);
}

static int QN_S(all_nan_euler)(EULER e)
{
    return isnan(e.first) && isnan(e.second) && isnan(e.third);
}

/* C with the entries that rounding left about ulp-sized made exact zeros: the
 * exact lock of a matrix built from angles at the lock */
static DCM_T QN_S(exact_zeros)(DCM_T C)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            if (fabs(C.m[i][j]) < 1e-5)
                C.m[i][j] = 0;
    return C;
}

static void QN_S(test_euler_dcm)(void)
{
    unsigned long seed = 171717;
    const double lock_eps[] = {1e-3, 1e-6, 1e-9, 1e-12, 0};
    int n, k, e;
    qn_euler_seq seqs[24], zyx = seq_named("ZYX"), bad = {{0, 0, 1}, 0};
    double worst_back = 0, worst_quat = 0;
    for (k = 0; k < 24; k++)
        seqs[k] = seq_named(seq_names[k]);

    for (n = 0; n < 5000; n++) {
        double u[4];
        QN_S(qn_quat) q;
        DCM_T C;
        QN_S(qn_ypr) r;
        EULER a;
        for (k = 0; k < 4; k++) {
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            u[k] = (double)((seed >> 11) & 0xFFFFFFFFUL) / 4294967296.0 * 2 - 1;
        }
        q = QN_S(quat)(u[0], u[1], u[2], u[3]);
        C = QN_S(qn_quat_to_dcm)(q);
        r = QN_S(qn_dcm_to_ypr)(C);
        a = QN_S(qn_dcm_to_euler)(C, zyx);
        CHECK(same_bits(&a.first, &r.yaw, sizeof r.yaw) &&
                  same_bits(&a.second, &r.pitch, sizeof r.pitch) &&
                  same_bits(&a.third, &r.roll, sizeof r.roll),
              "dcm_to_euler(C, ZYX) == dcm_to_ypr(C) bit for bit");
        {
            DCM_T A = QN_S(qn_euler_to_dcm)(a, zyx), B = QN_S(qn_ypr_to_dcm)(r);
            CHECK(same_bits(&A, &B, sizeof A), "euler_to_dcm(., ZYX) == ypr_to_dcm bit for bit");
        }
        for (k = 0; k < 24; k++) {
            qn_euler_seq s = seqs[k];
            const int proper = s.axis[0] == s.axis[2];
            EULER b = QN_S(qn_quat_to_euler)(q, s);
            DCM_T back, b_dcm;
            a = QN_S(qn_dcm_to_euler)(C, s);
            CHECK(QN_S(in_range)(a, proper), "dcm_to_euler: angles in range");
            back = QN_S(qn_euler_to_dcm)(a, s);
            worst_back = fmax(worst_back, QN_S(dcm_dist)(back, C));
            b_dcm = QN_S(qn_quat_to_dcm)(QN_S(qn_euler_to_quat)(a, s));
            worst_quat = fmax(worst_quat, QN_S(dcm_dist)(back, b_dcm));
            if (!QN_S(qn_gimbal_locked)(q, s, (QN_REAL)0.1)) /* the angles are well-conditioned */
                CHECK(QN_S(angle_gap)(a.first, b.first) <= 200 * TOL &&
                          fabs(a.second - b.second) <= 200 * TOL &&
                          QN_S(angle_gap)(a.third, b.third) <= 200 * TOL,
                      "dcm_to_euler(quat_to_dcm(q)) == quat_to_euler(q) away from the lock");
            {
                /* 2 C: every term scales by a power of 2, which atan2 does not see */
                DCM_T C2 = C;
                EULER a2;
                int i, j;
                for (i = 0; i < 3; i++)
                    for (j = 0; j < 3; j++)
                        C2.m[i][j] *= 2;
                a2 = QN_S(qn_dcm_to_euler)(C2, s);
                CHECK(same_bits(&a, &a2, sizeof a), "dcm_to_euler(2 C) == dcm_to_euler(C)");
            }
        }
    }
    printf("euler_to_dcm(dcm_to_euler(C)) - C: %.2e; euler_to_dcm vs the quaternion's: %.2e (%s)\n",
           worst_back, worst_quat, sizeof(QN_REAL) == sizeof(double) ? "double" : "float");
    CHECK(worst_back <= 8 * TOL, "euler_to_dcm(dcm_to_euler(C)) == C");
    CHECK(worst_quat <= 8 * TOL, "euler_to_dcm == quat_to_dcm(euler_to_quat)");

    /* near and at the lock of every sequence, both sides: the angles are ill-conditioned,
     * the backward error is not; at the exact lock the third angle is 0 */
    for (k = 0; k < 24; k++) {
        qn_euler_seq s = seqs[k];
        const int proper = s.axis[0] == s.axis[2];
        int side;
        for (side = 0; side < 2; side++) {
            const double lock = proper ? (side ? QN_PI : 0) : (side ? -QN_PI / 2 : QN_PI / 2);
            for (e = 0; e < (int)(sizeof lock_eps / sizeof lock_eps[0]); e++) {
                double mid = lock + (lock > 0 ? -lock_eps[e] : lock_eps[e]);
                DCM_T C = QN_S(qn_euler_to_dcm)(QN_S(euler)(0.7, mid, -2.9), s), back;
                EULER a;
                if (lock_eps[e] == 0)
                    C = QN_S(exact_zeros)(C);
                a = QN_S(qn_dcm_to_euler)(C, s);
                back = QN_S(qn_euler_to_dcm)(a, s);
                CHECK(QN_S(dcm_dist)(back, C) <= 8 * TOL, "near the lock: the angles reproduce C");
                CHECK(QN_S(in_range)(a, proper), "near the lock: angles in range");
                if (lock_eps[e] == 0) {
                    CHECK(a.third == 0 && fabs(a.second - lock) <= 4 * TOL,
                          "exact lock: third angle 0");
                } else if (lock_eps[e] >= (sizeof(QN_REAL) == sizeof(double) ? 1e-6 : 1e-3)) {
                    /* far enough that the angles are still those they were built from */
                    CHECK(QN_S(angle_gap)(a.first, 0.7) <= 1e-6 &&
                              QN_S(angle_gap)(a.third, -2.9) <= 1e-6,
                          "near the lock: the first and third angles");
                }
            }
        }
        /* invalid input */
        {
            DCM_T C = QN_S(qn_euler_to_dcm)(QN_S(euler)(0.3, 0.2, 0.1), s), R = C;
            CHECK(!QN_S(all_nan_dcm)(C), "euler_to_dcm: finite");
            C.m[1][2] = NAN;
            CHECK(QN_S(all_nan_euler)(QN_S(qn_dcm_to_euler)(C, s)), "dcm_to_euler: NaN entry");
            C.m[1][2] = (QN_REAL)INFINITY;
            CHECK(QN_S(all_nan_euler)(QN_S(qn_dcm_to_euler)(C, s)), "dcm_to_euler: inf entry");
            R.m[0][0] = -R.m[0][0];
            R.m[0][1] = -R.m[0][1];
            R.m[0][2] = -R.m[0][2];
            CHECK(QN_S(all_nan_euler)(QN_S(qn_dcm_to_euler)(R, s)), "dcm_to_euler: reflection");
            CHECK(QN_S(all_nan_dcm)(QN_S(qn_euler_to_dcm)(QN_S(euler)(0, 0, NAN), s)) &&
                      QN_S(all_nan_dcm)(QN_S(qn_euler_to_dcm)(QN_S(euler)(INFINITY, 0, 0), s)),
                  "euler_to_dcm: non-finite angle -> NaN matrix");
        }
    }
    {
        DCM_T I = QN_S(qn_quat_to_dcm)(QN_S(quat)(0, 0, 0, 1));
        CHECK(QN_S(all_nan_euler)(QN_S(qn_dcm_to_euler)(I, bad)) &&
                  QN_S(all_nan_dcm)(QN_S(qn_euler_to_dcm)(QN_S(euler)(0, 0, 0), bad)),
              "invalid seq -> NaN");
    }

    /* the batch functions: each element the single-value function's bits */
    {
        DCM_T Cs[7], back[7];
        EULER a[7], one;
        for (k = 0; k < 24; k++) {
            for (n = 0; n < 7; n++)
                Cs[n] = QN_S(qn_euler_to_dcm)(
                    QN_S(euler)(0.5 * n - 1.2, n == 3 ? QN_PI / 2 : 0.3 * n, 0.2), seqs[k]);
            Cs[5].m[0][0] = NAN;
            QN_S(qn_dcm_to_euler_n)(Cs, seqs[k], a, 7);
            QN_S(qn_euler_to_dcm_n)(a, seqs[k], back, 7);
            for (n = 0; n < 7; n++) {
                DCM_T b1;
                one = QN_S(qn_dcm_to_euler)(Cs[n], seqs[k]);
                b1 = QN_S(qn_euler_to_dcm)(one, seqs[k]);
                CHECK(same_bits(&one, &a[n], sizeof one) && same_bits(&b1, &back[n], sizeof b1),
                      "qn_dcm_to_euler_n, qn_euler_to_dcm_n: the single-value bits");
            }
        }
        QN_S(qn_dcm_to_euler_n)(Cs, bad, a, 2);
        CHECK(QN_S(all_nan_euler)(a[0]) && QN_S(all_nan_euler)(a[1]), "batch, invalid seq -> NaN");
    }
}

#undef EULER
#undef DCM_T
