/*
 * uncertainty.h — attitude covariances between yaw/pitch/roll and the body-frame
 * rotation-vector error of error-state filters, written once for both precisions
 * (included by attitude.c after so3.h). Not a public header.
 *
 * The body-frame error delta_theta of an estimate q_est is defined by
 * q_true = qn_multiply(qn_rotvec_to_quat(delta_theta), q_est), the rotation that a
 * body rate omega makes in dt (qn_propagate: delta_theta = omega dt). Moving the
 * angles by d(ypr) moves the attitude by delta_theta = M d(ypr) to first order, with
 * M the matrix that maps yaw/pitch/roll rates to body rates (3-2-1 kinematics):
 *   omega = [droll - dyaw sin(pitch),
 *            dpitch cos(roll) + dyaw cos(pitch) sin(roll),
 *            dyaw cos(pitch) cos(roll) - dpitch sin(roll)].
 */

static int QN_S(mat3_finite)(const QN_MAT3 *A)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            if (!isfinite(A->m[i][j]))
                return 0;
    return 1;
}

QN_MAT3 QN_S(qn_ypr_error_jacobian)(QN_YPR ypr)
{
    QN_MAT3 M;
    QN_REAL sp, cp, sr, cr;
    if (!(isfinite(ypr.yaw) && isfinite(ypr.pitch) && isfinite(ypr.roll)))
        return QN_S(nan_mat3)();
    QN_S(qn_sincos)(ypr.pitch, &sp, &cp);
    QN_S(qn_sincos)(ypr.roll, &sr, &cr);
    M.m[0][0] = -sp, M.m[0][1] = 0, M.m[0][2] = 1;
    M.m[1][0] = cp * sr, M.m[1][1] = cr, M.m[1][2] = 0;
    M.m[2][0] = cp * cr, M.m[2][1] = -sr, M.m[2][2] = 0;
    return M;
}

/* M (S + S^T)/2 M^T, symmetric to the last bit; NaN if M or S has a non-finite entry */
static QN_MAT3 QN_S(congruence)(const QN_MAT3 *M, const QN_MAT3 *S)
{
    QN_MAT3 A, P;
    int i, j, k;
    if (!QN_S(mat3_finite)(M) || !QN_S(mat3_finite)(S))
        return QN_S(nan_mat3)();
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            A.m[i][j] = M->m[i][0] * S->m[0][j] + M->m[i][1] * S->m[1][j] +
                        M->m[i][2] * S->m[2][j];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (P.m[i][j] = 0, k = 0; k < 3; k++)
                P.m[i][j] += A.m[i][k] * M->m[j][k];
    for (i = 0; i < 3; i++)
        for (j = 0; j < i; j++)
            P.m[i][j] = P.m[j][i] = (P.m[i][j] + P.m[j][i]) / 2;
    return P;
}

QN_MAT3 QN_S(qn_ypr_cov_to_error_cov)(QN_YPR ypr, QN_MAT3 cov_ypr)
{
    QN_MAT3 M = QN_S(qn_ypr_error_jacobian)(ypr);
    return QN_S(congruence)(&M, &cov_ypr);
}

QN_MAT3 QN_S(qn_ypr_std_to_error_cov)(QN_YPR ypr, QN_YPR std_ypr)
{
    QN_MAT3 cov;
    int i, j;
    if (!(std_ypr.yaw >= 0 && std_ypr.pitch >= 0 && std_ypr.roll >= 0))
        return QN_S(nan_mat3)();
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            cov.m[i][j] = 0;
    cov.m[0][0] = std_ypr.yaw * std_ypr.yaw;
    cov.m[1][1] = std_ypr.pitch * std_ypr.pitch;
    cov.m[2][2] = std_ypr.roll * std_ypr.roll;
    return QN_S(qn_ypr_cov_to_error_cov)(ypr, cov);
}

/* M^-1 (yaw/pitch/roll rates from body rates): singular at cos(pitch) = 0, so a pitch
 * outside (-pi/2, pi/2), pi/2 as rounded to the precision, gives NaN */
QN_MAT3 QN_S(qn_error_cov_to_ypr_cov)(QN_YPR ypr, QN_MAT3 cov_error)
{
    QN_MAT3 Minv;
    QN_REAL sp, cp, sr, cr, tp;
    if (!(QN_M(fabs)(ypr.pitch) < QN_C(QN_PI_LITERAL / 2) && isfinite(ypr.yaw) &&
          isfinite(ypr.roll)))
        return QN_S(nan_mat3)();
    QN_S(qn_sincos)(ypr.pitch, &sp, &cp);
    QN_S(qn_sincos)(ypr.roll, &sr, &cr);
    tp = sp / cp;
    Minv.m[0][0] = 0, Minv.m[0][1] = sr / cp, Minv.m[0][2] = cr / cp;
    Minv.m[1][0] = 0, Minv.m[1][1] = cr, Minv.m[1][2] = -sr;
    Minv.m[2][0] = 1, Minv.m[2][1] = sr * tp, Minv.m[2][2] = cr * tp;
    return QN_S(congruence)(&Minv, &cov_error);
}
