/*
 * test_scalar_batch.h — every batch function (qn_*_n) against its
 * single-value function, bit for bit: over the inputs of the mpmath reference
 * data (tests/reference/data, when its folder is given) and a million seeded
 * random inputs of each kind (non-unit, rounded to float32, next to the gimbal
 * lock, tiny and huge, invalid; random_inputs of test_attitude.c: fewer in the emulated
 * builds, still a chunk of each Euler sequence). Written once and included by test_attitude.c
 * for double and for float (QN_REAL, QN_S as in c/src/attitude/common.h), so
 * that it runs in every build of that test: the vector backend of the CPU,
 * AVX2 alone, the portable loops, NEON.
 */

#define SB_QUAT QN_S(qn_quat)
#define SB_VEC3 QN_S(qn_vec3)
#define SB_YPR QN_S(qn_ypr)
#define SB_DCM QN_S(qn_dcm)
#define SB_EULER QN_S(qn_euler)
#define SB_CHUNK 4096 /* elements a batch call: whole vectors and a tail */
/* the elements a chunk is drawn for: SB_CHUNK, fewer when random_inputs is too few for 24
 * chunks of it (a chunk for each Euler sequence in turn) */
#define SB_DRAWN                                                                               \
    ((size_t)(random_inputs >= 24L * SB_CHUNK ? SB_CHUNK                                       \
              : random_inputs / 24 > 64       ? random_inputs / 24                             \
                                              : 64))

typedef struct {
    SB_QUAT q[SB_CHUNK], p[SB_CHUNK];
    SB_YPR a[SB_CHUNK];
    SB_DCM C[SB_CHUNK];
    SB_VEC3 v[SB_CHUNK];
    SB_QUAT e[SB_CHUNK]; /* for the Euler sequences: next to and at their locks */
    SB_EULER t[SB_CHUNK];
    QN_REAL tau[SB_CHUNK]; /* slerp's fraction, propagate_rk4's step */
} QN_S(sb_inputs);

/* the first differences found, per function */
static const char *const QN_S(sb_names)[] = {
    "quat_to_ypr_n", "ypr_to_quat_n", "quat_to_dcm_n", "dcm_to_quat_n",   "multiply_n",
    "to_body_n",     "to_ref_n",      "normalize_n",   "conjugate_n",     "ypr_to_dcm_n",
    "dcm_to_ypr_n",  "quat_to_euler_n", "euler_to_quat_n"};
#define SB_FUNCTIONS ((int)(sizeof QN_S(sb_names) / sizeof QN_S(sb_names)[0]))
static long QN_S(sb_mismatch)[SB_FUNCTIONS];

#define SB_COMPARE(K, T, batch, single, n)                                                    \
    SB_COMPARE_IN(QN_S(sb_names), QN_S(sb_mismatch), K, T, batch, single, n)
#define SB_COMPARE_IN(NAMES, MISMATCH, K, T, batch, single, n)                                \
    do {                                                                                       \
        static T got_[SB_CHUNK];                                                               \
        size_t i_;                                                                             \
        batch;                                                                                 \
        for (i_ = 0; i_ < (n); i_++) {                                                         \
            T one_ = single;                                                                   \
            if (memcmp(&one_, &got_[i_], sizeof one_) != 0 && MISMATCH[K]++ < 3)              \
                fprintf(stderr, "  %s (%s) element %lu: batch and single value differ\n",      \
                        NAMES[K], sizeof(QN_REAL) == 8 ? "double" : "float",                   \
                        (unsigned long)i_);                                                    \
        }                                                                                      \
    } while (0)

static void QN_S(sb_motion_run)(const QN_S(sb_inputs) * in, size_t n); /* below */

/* the batch functions without a sequence over the first n inputs of in */
static void QN_S(sb_run)(const QN_S(sb_inputs) * in, size_t n)
{
    SB_COMPARE(0, SB_YPR, QN_S(qn_quat_to_ypr_n)(in->q, got_, n), QN_S(qn_quat_to_ypr)(in->q[i_]),
               n);
    SB_COMPARE(1, SB_QUAT, QN_S(qn_ypr_to_quat_n)(in->a, got_, n), QN_S(qn_ypr_to_quat)(in->a[i_]),
               n);
    SB_COMPARE(2, SB_DCM, QN_S(qn_quat_to_dcm_n)(in->q, got_, n), QN_S(qn_quat_to_dcm)(in->q[i_]),
               n);
    SB_COMPARE(3, SB_QUAT, QN_S(qn_dcm_to_quat_n)(in->C, got_, n), QN_S(qn_dcm_to_quat)(in->C[i_]),
               n);
    SB_COMPARE(4, SB_QUAT, QN_S(qn_multiply_n)(in->p, in->q, got_, n),
               QN_S(qn_multiply)(in->p[i_], in->q[i_]), n);
    SB_COMPARE(5, SB_VEC3, QN_S(qn_to_body_n)(in->q, in->v, got_, n),
               QN_S(qn_to_body)(in->q[i_], in->v[i_]), n);
    SB_COMPARE(6, SB_VEC3, QN_S(qn_to_ref_n)(in->q, in->v, got_, n),
               QN_S(qn_to_ref)(in->q[i_], in->v[i_]), n);
    SB_COMPARE(7, SB_QUAT, QN_S(qn_normalize_n)(in->q, got_, n), QN_S(qn_normalize)(in->q[i_]), n);
    SB_COMPARE(8, SB_QUAT, QN_S(qn_conjugate_n)(in->q, got_, n), QN_S(qn_conjugate)(in->q[i_]), n);
    SB_COMPARE(9, SB_DCM, QN_S(qn_ypr_to_dcm_n)(in->a, got_, n), QN_S(qn_ypr_to_dcm)(in->a[i_]),
               n);
    SB_COMPARE(10, SB_YPR, QN_S(qn_dcm_to_ypr_n)(in->C, got_, n), QN_S(qn_dcm_to_ypr)(in->C[i_]),
               n);
    QN_S(sb_motion_run)(in, n);
}

/* the Euler functions of sequence number s of 24 (0..11 intrinsic, in the order of
 * sb_axes; 12..23 extrinsic) over the first ne quaternions of in->e and nt angles of
 * in->t; an invalid sequence too, which must give NaN */
static const int QN_S(sb_axes)[12][3] = {{0, 1, 0}, {0, 2, 0}, {1, 0, 1}, {1, 2, 1},
                                        {2, 0, 2}, {2, 1, 2}, {0, 1, 2}, {0, 2, 1},
                                        {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
static qn_euler_seq QN_S(sb_seq)(int s)
{
    qn_euler_seq seq;
    seq.axis[0] = QN_S(sb_axes)[s % 12][0], seq.axis[1] = QN_S(sb_axes)[s % 12][1];
    seq.axis[2] = QN_S(sb_axes)[s % 12][2], seq.extrinsic = s >= 12;
    return seq;
}
static void QN_S(sb_run_seq)(const QN_S(sb_inputs) * in, size_t ne, size_t nt, int s)
{
    qn_euler_seq seq = QN_S(sb_seq)(s), bad = seq;
    SB_COMPARE(11, SB_EULER, QN_S(qn_quat_to_euler_n)(in->e, seq, got_, ne),
               QN_S(qn_quat_to_euler)(in->e[i_], seq), ne);
    SB_COMPARE(12, SB_QUAT, QN_S(qn_euler_to_quat_n)(in->t, seq, got_, nt),
               QN_S(qn_euler_to_quat)(in->t[i_], seq), nt);
    if (s % 3 == 0) /* an axis twice in a row, no such axis, no such flag */
        bad.axis[1] = bad.axis[0];
    else if (s % 3 == 1)
        bad.axis[2] = 3;
    else
        bad.extrinsic = 2;
    SB_COMPARE(11, SB_EULER, QN_S(qn_quat_to_euler_n)(in->e, bad, got_, 5),
               QN_S(qn_quat_to_euler)(in->e[i_], bad), 5);
    SB_COMPARE(12, SB_QUAT, QN_S(qn_euler_to_quat_n)(in->t, bad, got_, 5),
               QN_S(qn_euler_to_quat)(in->t[i_], bad), 5);
}

/* ---- random inputs ---------------------------------------------------------- */

static unsigned long long QN_S(sb_state) = 0x2545F4914F6CDD1DULL;

static double QN_S(sb_uniform)(void) /* in [-1, 1) */
{
    QN_S(sb_state) = QN_S(sb_state) * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(QN_S(sb_state) >> 11) / 4503599627370496.0 - 1;
}

static unsigned QN_S(sb_pick)(unsigned n)
{
    return (unsigned)((QN_S(sb_uniform)() + 1) / 2 * n) % n;
}

/* a power of two for tiny and huge inputs, over most of the exponent range */
static QN_REAL QN_S(sb_scale)(void)
{
    const int range = sizeof(QN_REAL) == 8 ? 1000 : 120;
    return (QN_REAL)ldexp(1.0, (int)QN_S(sb_pick)(2 * range + 1) - range);
}

/* one quaternion of a random kind */
static SB_QUAT QN_S(sb_quat)(void)
{
    SB_QUAT q;
    double v[4], n = 0, s;
    unsigned kind = QN_S(sb_pick)(8), i;
    for (i = 0; i < 4; i++) {
        v[i] = QN_S(sb_uniform)();
        n += v[i] * v[i];
    }
    switch (kind) {
    case 0: /* unit, rounded to float32 */
    case 1:
        for (i = 0; i < 4; i++)
            v[i] = (float)(v[i] / sqrt(n));
        break;
    case 2: /* next to the lock of 3-2-1: w - y or w + y and x -+ z small */
        s = QN_S(sb_pick)(2) ? 1 : -1;
        v[1] = s * (v[3] + ldexp(v[1], -(int)QN_S(sb_pick)(60)));
        v[2] = -s * (v[0] + ldexp(v[2], -(int)QN_S(sb_pick)(60)));
        break;
    case 3: /* exactly at the lock */
        v[1] = v[3], v[2] = -v[0];
        break;
    case 4: /* tiny or huge, and components of very different sizes */
        s = (double)QN_S(sb_scale)();
        for (i = 0; i < 4; i++)
            v[i] *= i == QN_S(sb_pick)(4) ? (double)QN_S(sb_scale)() : s;
        break;
    case 5: /* invalid now and then */
        if (QN_S(sb_pick)(16) == 0)
            v[QN_S(sb_pick)(4)] = QN_S(sb_pick)(2) ? NAN : INFINITY;
        else if (QN_S(sb_pick)(16) == 0)
            v[0] = v[1] = v[2] = v[3] = 0;
        break;
    default: /* non-unit */
        break;
    }
    q.x = (QN_REAL)v[0], q.y = (QN_REAL)v[1], q.z = (QN_REAL)v[2], q.w = (QN_REAL)v[3];
    return q;
}

static QN_REAL QN_S(sb_angle)(void)
{
    double a = 4 * QN_S(sb_uniform)();
    switch (QN_S(sb_pick)(8)) {
    case 0: /* next to a quarter turn: pitch at the lock */
        return (QN_REAL)(QN_PI / 2 * (a > 0 ? 1 : -1) + ldexp(a, -(int)QN_S(sb_pick)(50)));
    case 1: /* tiny */
        return (QN_REAL)(a * (double)QN_S(sb_scale)() * 1e-3);
    case 2: /* large, past the vector argument reduction now and then */
        return (QN_REAL)(a * ldexp(1.0, (int)QN_S(sb_pick)(sizeof(QN_REAL) == 8 ? 40 : 24)));
    case 3:
        return QN_S(sb_pick)(64) == 0 ? (QN_REAL)NAN : (QN_REAL)(float)a;
    default:
        return (QN_REAL)a;
    }
}

/* the pairs and fractions of motion: p the same attitude as q (equal, opposite, scaled,
 * an ulp or a tiny rotation away), t at the ends, the middle, outside [0, 1], huge, tiny,
 * not finite; huge rates */
static void QN_S(sb_motion_random)(QN_S(sb_inputs) * in, size_t i)
{
    static const double ts[] = {0, 1, 0.5, -0.0, 2, -1, 1e10, 1e-30, NAN, INFINITY, -INFINITY};
    SB_QUAT *p = &in->p[i], q = in->q[i];
    QN_REAL s;
    /* (of a finite q only: multiply_n, given NaNs of both signs in one element, may keep
     * either, as the single-value function's compiled operand order may) */
    unsigned kind = isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w)
                        ? QN_S(sb_pick)(12)
                        : 12;
    switch (kind) {
    case 0:
        *p = q;
        break;
    case 1:
        p->x = -q.x, p->y = -q.y, p->z = -q.z, p->w = -q.w;
        break;
    case 2:
        s = QN_S(sb_scale)();
        p->x = q.x * s, p->y = q.y * s, p->z = q.z * s, p->w = q.w * s;
        break;
    case 3:
        *p = q;
        p->w = QN_M(nextafter)(q.w, 2);
        break;
    case 4: /* a rotation of 1e-3 .. 1e-13 rad */
        s = (QN_REAL)ldexp(1.0, -10 - (int)QN_S(sb_pick)(sizeof(QN_REAL) == 8 ? 34 : 14));
        p->x = s * (QN_REAL)QN_S(sb_uniform)(), p->y = s * (QN_REAL)QN_S(sb_uniform)();
        p->z = s * (QN_REAL)QN_S(sb_uniform)(), p->w = 1;
        *p = QN_S(qn_multiply)(*p, q);
        break;
    default:
        break;
    }
    in->tau[i] = QN_S(sb_pick)(2) ? (QN_REAL)ts[QN_S(sb_pick)(sizeof ts / sizeof ts[0])]
                                : (QN_REAL)(QN_S(sb_uniform)() + 0.5);
    if (QN_S(sb_pick)(16) == 0) { /* huge rates */
        s = (QN_REAL)ldexp(1.0, (int)QN_S(sb_pick)(sizeof(QN_REAL) == 8 ? 1000 : 120));
        in->v[i].x *= s, in->v[i].y *= s, in->v[i].z *= s;
    }
}

static void QN_S(sb_random)(QN_S(sb_inputs) * in, size_t m)
{
    size_t i;
    for (i = 0; i < m; i++) {
        unsigned kind = QN_S(sb_pick)(4);
        in->q[i] = QN_S(sb_quat)();
        in->p[i] = QN_S(sb_quat)();
        in->a[i].yaw = QN_S(sb_angle)(), in->a[i].pitch = QN_S(sb_angle)();
        in->a[i].roll = QN_S(sb_angle)();
        in->C[i] = QN_S(qn_quat_to_dcm)(QN_S(sb_quat)());
        if (kind == 0) /* not orthonormal */
            in->C[i].m[QN_S(sb_pick)(3)][QN_S(sb_pick)(3)] += (QN_REAL)QN_S(sb_uniform)();
        else if (kind == 1) /* a reflection, or degenerate */
            in->C[i].m[1][0] = -in->C[i].m[1][0], in->C[i].m[1][1] = -in->C[i].m[1][1],
            in->C[i].m[1][2] = -in->C[i].m[1][2];
        in->v[i].x = (QN_REAL)QN_S(sb_uniform)(), in->v[i].y = (QN_REAL)QN_S(sb_uniform)();
        in->v[i].z = (QN_REAL)QN_S(sb_uniform)();
        if (kind == 2) { /* tiny or huge, or zero */
            QN_REAL s = QN_S(sb_pick)(16) ? QN_S(sb_scale)() : 0;
            in->v[i].x *= s, in->v[i].y *= s, in->v[i].z *= s;
        }
        QN_S(sb_motion_random)(in, i);
    }
}

/* ---- motion: rates, RK4, distance, slerp, canonical form ------------------ */

static const char *const QN_S(sb_motion_names)[] = {"quat_rate_n",     "body_rate_n",
                                                    "propagate_rk4_n", "angle_between_n",
                                                    "slerp_n",         "normalize_canonical_n",
                                                    "resample",
                                                    "slerp_n in place",
                                                    "propagate_rk4_n in place",
                                                    "normalize_canonical_n in place"};
#define SB_MOTION ((int)(sizeof QN_S(sb_motion_names) / sizeof QN_S(sb_motion_names)[0]))
static long QN_S(sb_motion_mismatch)[SB_MOTION];
#define SB_MOTION_COMPARE(K, T, batch, single, n)                                             \
    SB_COMPARE_IN(QN_S(sb_motion_names), QN_S(sb_motion_mismatch), K, T, batch, single, n)

/* the sample times of the series in->q for resample: uneven, strictly increasing */
static double QN_S(sb_times)[SB_CHUNK], QN_S(sb_new)[SB_CHUNK];

/* qn_resample of element k, by bisection over the whole series */
static SB_QUAT QN_S(sb_resample_one)(const SB_QUAT *q, size_t n, double x)
{
    const double *t = QN_S(sb_times);
    size_t lo = 0, hi = n - 2;
    if (!(x >= t[0] && x <= t[n - 1]))
        return QN_S(qn_slerp)(q[0], q[1], (QN_REAL)NAN);
    while (lo < hi) {
        size_t mid = (lo + hi + 1) / 2;
        if (t[mid] <= x)
            lo = mid;
        else
            hi = mid - 1;
    }
    return QN_S(qn_slerp)(q[lo], q[lo + 1], (QN_REAL)((x - t[lo]) / (t[lo + 1] - t[lo])));
}

/* new times: the samples' own, between them (sorted, faster and slower than the samples,
 * and in random order), the ends, outside, not finite */
static void QN_S(sb_new_times)(size_t n)
{
    const double *t = QN_S(sb_times);
    double *x = QN_S(sb_new);
    size_t k;
    for (k = 0; k < n; k++) {
        unsigned kind = QN_S(sb_pick)(8);
        size_t j = kind == 0 ? (size_t)QN_S(sb_pick)((unsigned)n) : k * (kind + 1) / 4 % n;
        x[k] = t[j];
        if (kind >= 2 && j + 1 < n)
            x[k] += (t[j + 1] - t[j]) * (QN_S(sb_uniform)() + 1) / 2;
        if (kind == 1) {
            static const double odd[] = {-1e300, -1, 1e300, NAN, INFINITY, -INFINITY};
            x[k] = QN_S(sb_pick)(2) ? odd[QN_S(sb_pick)(6)] : t[QN_S(sb_pick)(2) ? 0 : n - 1];
        }
    }
}

/* p as the rate of q (qdot), q's partner of angle_between and slerp, v as the rate, t as
 * the fraction and the step; q as the series of resample */
static void QN_S(sb_motion_run)(const QN_S(sb_inputs) * in, size_t n)
{
    SB_MOTION_COMPARE(0, SB_QUAT, QN_S(qn_quat_rate_n)(in->q, in->v, got_, n),
                      QN_S(qn_quat_rate)(in->q[i_], in->v[i_]), n);
    SB_MOTION_COMPARE(1, SB_VEC3, QN_S(qn_body_rate_n)(in->q, in->p, got_, n),
                      QN_S(qn_body_rate)(in->q[i_], in->p[i_]), n);
    SB_MOTION_COMPARE(2, SB_QUAT, QN_S(qn_propagate_rk4_n)(in->q, in->v, in->tau, got_, n),
                      QN_S(qn_propagate_rk4)(in->q[i_], in->v[i_], in->tau[i_]), n);
    SB_MOTION_COMPARE(3, QN_REAL, QN_S(qn_angle_between_n)(in->p, in->q, got_, n),
                      QN_S(qn_angle_between)(in->p[i_], in->q[i_]), n);
    SB_MOTION_COMPARE(4, SB_QUAT, QN_S(qn_slerp_n)(in->p, in->q, in->tau, got_, n),
                      QN_S(qn_slerp)(in->p[i_], in->q[i_], in->tau[i_]), n);
    SB_MOTION_COMPARE(5, SB_QUAT, QN_S(qn_normalize_canonical_n)(in->q, got_, n),
                      QN_S(qn_normalize_canonical)(in->q[i_]), n);
    /* in place: the output is the first input's array */
    SB_MOTION_COMPARE(7, SB_QUAT,
                      (memcpy(got_, in->p, n * sizeof got_[0]),
                       QN_S(qn_slerp_n)(got_, in->q, in->tau, got_, n)),
                      QN_S(qn_slerp)(in->p[i_], in->q[i_], in->tau[i_]), n);
    SB_MOTION_COMPARE(8, SB_QUAT,
                      (memcpy(got_, in->q, n * sizeof got_[0]),
                       QN_S(qn_propagate_rk4_n)(got_, in->v, in->tau, got_, n)),
                      QN_S(qn_propagate_rk4)(in->q[i_], in->v[i_], in->tau[i_]), n);
    SB_MOTION_COMPARE(9, SB_QUAT,
                      (memcpy(got_, in->q, n * sizeof got_[0]),
                       QN_S(qn_normalize_canonical_n)(got_, got_, n)),
                      QN_S(qn_normalize_canonical)(in->q[i_]), n);
    if (n >= 2) {
        size_t k;
        QN_S(sb_times)[0] = QN_S(sb_uniform)();
        for (k = 1; k < n; k++)
            QN_S(sb_times)[k] = QN_S(sb_times)[k - 1] + ldexp(QN_S(sb_uniform)() + 1.5,
                                                              -(int)QN_S(sb_pick)(20));
        QN_S(sb_new_times)(n);
        SB_MOTION_COMPARE(6, SB_QUAT,
                          QN_S(qn_resample)(in->q, QN_S(sb_times), n, QN_S(sb_new), n, got_),
                          QN_S(sb_resample_one)(in->q, n, QN_S(sb_new)[i_]), n);
    }
}

/* a quaternion next to or at a lock of the intrinsic axes ax (euler.h: Z1 or Z2 small or
 * zero), or one of sb_quat's kinds */
static SB_QUAT QN_S(sb_lock_quat)(const int ax[3])
{
    const int i = ax[0], j = ax[1], m = 3 - ax[0] - ax[1];
    const double s = (j - i + 3) % 3 == 1 ? 1 : -1;
    SB_QUAT q = QN_S(sb_quat)();
    double v[4], z = QN_S(sb_pick)(2) ? 1 : -1, d[2];
    unsigned kind = QN_S(sb_pick)(4), n;
    if (kind == 0)
        return q;
    v[0] = q.x, v[1] = q.y, v[2] = q.z, v[3] = q.w;
    for (n = 0; n < 2; n++) /* kind 1: next to the lock; 2: at it; 3: tiny or huge next to it */
        d[n] = kind == 2 ? 0 : ldexp(QN_S(sb_uniform)(), -(int)QN_S(sb_pick)(60));
    if (ax[2] == i) { /* proper: Z1 = w + i v_i or Z2 = v_j + i s v_m */
        if (z > 0)
            v[3] = d[0], v[i] = d[1];
        else
            v[j] = d[0], v[m] = d[1];
    } else { /* Tait-Bryan: w = -+s v_j, v_k = -+v_i */
        v[3] = -z * s * v[j] + d[0];
        v[ax[2]] = -z * v[i] + d[1];
    }
    if (kind == 3) {
        double e = (double)QN_S(sb_scale)();
        for (n = 0; n < 4; n++)
            v[n] *= e;
    }
    q.x = (QN_REAL)v[0], q.y = (QN_REAL)v[1], q.z = (QN_REAL)v[2], q.w = (QN_REAL)v[3];
    return q;
}

/* inputs of the Euler functions for sequence number s: the middle angle at and next to
 * the lock values (+-pi/2, or 0 and pi for proper Euler) now and then */
static void QN_S(sb_random_seq)(QN_S(sb_inputs) * in, size_t m, int s)
{
    int ax[3];
    size_t i;
    qn_euler_seq seq = QN_S(sb_seq)(s);
    ax[0] = seq.axis[seq.extrinsic ? 2 : 0], ax[1] = seq.axis[1];
    ax[2] = seq.axis[seq.extrinsic ? 0 : 2];
    for (i = 0; i < m; i++) {
        in->e[i] = QN_S(sb_lock_quat)(ax);
        in->t[i].first = QN_S(sb_angle)(), in->t[i].second = QN_S(sb_angle)();
        in->t[i].third = QN_S(sb_angle)();
        if (QN_S(sb_pick)(4) == 0 && ax[0] == ax[2])
            in->t[i].second = (QN_REAL)(QN_S(sb_pick)(2) * QN_PI +
                                        ldexp(QN_S(sb_uniform)(), -(int)QN_S(sb_pick)(60)));
    }
}

/* DCMs of dcm_to_ypr's cases: at the exact lock (C00 = C01 = 0), next to it, C02 = +-0 (the
 * branch for roll), scaled by a power of two */
static void QN_S(sb_random_dcm)(QN_S(sb_inputs) * in, size_t m)
{
    size_t i;
    int r, c;
    for (i = 0; i < m; i++) {
        SB_YPR a;
        switch (QN_S(sb_pick)(8)) {
        case 0:
            in->C[i].m[0][0] = 0, in->C[i].m[0][1] = QN_S(sb_pick)(2) ? 0 : -(QN_REAL)0;
            in->C[i].m[0][2] = QN_S(sb_pick)(2) ? 1 : -1;
            break;
        case 1:
        case 2:
            a.yaw = QN_S(sb_angle)(), a.roll = QN_S(sb_angle)();
            a.pitch = (QN_REAL)(QN_PI / 2 * (QN_S(sb_pick)(2) ? 1 : -1) +
                                ldexp(QN_S(sb_uniform)(), -(int)QN_S(sb_pick)(60)));
            if (QN_S(sb_pick)(4) == 0)
                a.pitch = QN_S(sb_pick)(2) ? 0 : -(QN_REAL)0;
            in->C[i] = QN_S(qn_ypr_to_dcm)(a);
            break;
        case 3: {
            QN_REAL e = (QN_REAL)ldexp(1.0, (int)QN_S(sb_pick)(201) - 100);
            for (r = 0; r < 3; r++)
                for (c = 0; c < 3; c++)
                    in->C[i].m[r][c] *= e;
            break;
        }
        default:
            break;
        }
    }
}

/* ---- the reference data's inputs ------------------------------------------- */

/* the nin numbers after the first skip of each row of dir/name.txt into out (up to max
 * rows) */
static size_t QN_S(sb_read)(const char *dir, const char *name, int skip, int nin, QN_REAL *out,
                            size_t max)
{
    static double v[SB_CHUNK * 9];
    int rows = read_rows(dir, name, skip + nin, skip + nin, v, NULL, (int)max), r, k;
    for (r = 0; r < rows; r++)
        for (k = 0; k < nin; k++)
            out[r * nin + k] = (QN_REAL)v[r * (skip + nin) + skip + k];
    return (size_t)rows;
}
#define SB_READ(dir, name, skip, nin, array, at)                                              \
    QN_S(sb_read)(dir, name, skip, nin, (QN_REAL *)(void *)((array) + (at)), SB_CHUNK - (at))

static void QN_S(sb_reference)(const char *dir, QN_S(sb_inputs) * in)
{
    size_t nq = SB_READ(dir, "quat_to_ypr", 0, 4, in->q, 0);
    size_t na = SB_READ(dir, "ypr_to_quat", 0, 3, in->a, 0);
    size_t nc = SB_READ(dir, "dcm_to_quat", 0, 9, in->C, 0);
    size_t n = nq < na ? nq : na, i, ne, nt;
    int s;
    n = n < nc ? n : nc;
    CHECK(n > 0, "reference inputs for the scalar == batch test");
    for (i = 0; i < n; i++) { /* second operands: other rows of the same files */
        in->p[i] = in->q[nq - 1 - i];
        in->v[i].x = in->a[na - 1 - i].yaw, in->v[i].y = in->a[na - 1 - i].pitch;
        in->v[i].z = in->a[na - 1 - i].roll;
        in->tau[i] = in->a[i].yaw / 4;
    }
    QN_S(sb_run)(in, n);
    /* the DCM functions' own tables; every sequence over the Euler tables' inputs (after
     * the sequence: a0 a1 a2 extrinsic) */
    nc = SB_READ(dir, "dcm_to_ypr", 0, 9, in->C, 0);
    nc += SB_READ(dir, "dcm_to_ypr_lock", 0, 9, in->C, nc);
    na = SB_READ(dir, "ypr_to_dcm", 0, 3, in->a, 0);
    QN_S(sb_run)(in, na < nc ? na : nc);
    ne = SB_READ(dir, "quat_to_euler", 4, 4, in->e, 0);
    nt = SB_READ(dir, "euler_to_quat", 4, 3, in->t, 0);
    for (s = 0; s < 24; s++)
        QN_S(sb_run_seq)(in, ne, nt, s);
}

static void QN_S(test_scalar_batch)(const char *dir)
{
    static QN_S(sb_inputs) in;
    const size_t m = SB_DRAWN;
    long done;
    int k, s, same = 1;
    if (dir != NULL)
        QN_S(sb_reference)(dir, &in);
    for (done = 0, s = 0; done < random_inputs; done += (long)m, s = (s + 1) % 24) {
        size_t n = m - (size_t)(done / (long)m % 7); /* tails of each length */
        QN_S(sb_random)(&in, m);
        QN_S(sb_random_dcm)(&in, m);
        QN_S(sb_random_seq)(&in, m, s); /* a sequence a chunk, each about 40000 times */
        QN_S(sb_run)(&in, n);
        QN_S(sb_run_seq)(&in, n, n, s);
    }
    for (k = 0; k < SB_FUNCTIONS; k++)
        same &= QN_S(sb_mismatch)[k] == 0;
    for (k = 0; k < SB_MOTION; k++)
        same &= QN_S(sb_motion_mismatch)[k] == 0;
    printf("scalar == batch (%s, %s): %s over the reference inputs and %ld random ones\n",
           qn_batch_isa(), sizeof(QN_REAL) == 8 ? "double" : "float",
           same ? "the same bits" : "DIFFERENT", random_inputs);
    for (k = 0; k < SB_FUNCTIONS; k++)
        CHECK(QN_S(sb_mismatch)[k] == 0, QN_S(sb_names)[k]);
    for (k = 0; k < SB_MOTION; k++)
        CHECK(QN_S(sb_motion_mismatch)[k] == 0, QN_S(sb_motion_names)[k]);
}

/* ---- the three-component attitudes and propagate ---------------------------- */

/* axis and angle, rotation vectors, MRPs and Gibbs vectors both ways, and propagate: their
 * inputs (q: quaternions, v: axes, rotation vectors, MRPs, Gibbs vectors and rates, s:
 * angles and time steps), names and differences of their own */
typedef struct {
    SB_QUAT q[SB_CHUNK];
    SB_VEC3 v[SB_CHUNK];
    QN_REAL s[SB_CHUNK];
} QN_S(sbv_inputs);

static const char *const QN_S(sbv_names)[] = {
    "axis_angle_to_quat_n", "quat_to_axis_angle_n", "rotvec_to_quat_n",
    "quat_to_rotvec_n",     "quat_to_mrp_n",        "mrp_to_quat_n",
    "quat_to_gibbs_n",      "gibbs_to_quat_n",      "propagate_n"};
#define SBV_FUNCTIONS ((int)(sizeof QN_S(sbv_names) / sizeof QN_S(sbv_names)[0]))
static long QN_S(sbv_mismatch)[SBV_FUNCTIONS];

#define SBV_COMPARE(K, T, batch, single, n)                                                   \
    SB_COMPARE_IN(QN_S(sbv_names), QN_S(sbv_mismatch), K, T, batch, single, n)

/* quat_to_axis_angle_n's two arrays as the single-value function's structures */
static void QN_S(sbv_axis_angle_n)(const SB_QUAT *q, QN_AXIS_ANGLE_T *out, size_t n)
{
    static SB_VEC3 axis[SB_CHUNK];
    static QN_REAL angle[SB_CHUNK];
    size_t i;
    QN_S(qn_quat_to_axis_angle_n)(q, axis, angle, n);
    for (i = 0; i < n; i++)
        out[i].axis = axis[i], out[i].angle = angle[i];
}

static void QN_S(sbv_run)(const QN_S(sbv_inputs) * in, size_t n)
{
    SBV_COMPARE(0, SB_QUAT, QN_S(qn_axis_angle_to_quat_n)(in->v, in->s, got_, n),
                QN_S(qn_axis_angle_to_quat)(in->v[i_], in->s[i_]), n);
    SBV_COMPARE(1, QN_AXIS_ANGLE_T, QN_S(sbv_axis_angle_n)(in->q, got_, n),
                QN_S(qn_quat_to_axis_angle)(in->q[i_]), n);
    SBV_COMPARE(2, SB_QUAT, QN_S(qn_rotvec_to_quat_n)(in->v, got_, n),
                QN_S(qn_rotvec_to_quat)(in->v[i_]), n);
    SBV_COMPARE(3, SB_VEC3, QN_S(qn_quat_to_rotvec_n)(in->q, got_, n),
                QN_S(qn_quat_to_rotvec)(in->q[i_]), n);
    SBV_COMPARE(4, SB_VEC3, QN_S(qn_quat_to_mrp_n)(in->q, got_, n), QN_S(qn_quat_to_mrp)(in->q[i_]),
                n);
    SBV_COMPARE(5, SB_QUAT, QN_S(qn_mrp_to_quat_n)(in->v, got_, n), QN_S(qn_mrp_to_quat)(in->v[i_]),
                n);
    SBV_COMPARE(6, SB_VEC3, QN_S(qn_quat_to_gibbs_n)(in->q, got_, n),
                QN_S(qn_quat_to_gibbs)(in->q[i_]), n);
    SBV_COMPARE(7, SB_QUAT, QN_S(qn_gibbs_to_quat_n)(in->v, got_, n),
                QN_S(qn_gibbs_to_quat)(in->v[i_]), n);
    SBV_COMPARE(8, SB_QUAT, QN_S(qn_propagate_n)(in->q, in->v, in->s, got_, n),
                QN_S(qn_propagate)(in->q[i_], in->v[i_], in->s[i_]), n);
}

/* a quaternion of sb_quat's kinds or of the cases of these functions: exactly 180 degrees
 * (w = +-0), next to it, w < 0, tiny angles down to the subnormals, an exact identity */
static SB_QUAT QN_S(sbv_quat)(void)
{
    SB_QUAT q = QN_S(sb_quat)();
    QN_REAL tiny = (QN_REAL)ldexp(1.0, -(int)QN_S(sb_pick)(sizeof(QN_REAL) == 8 ? 1070 : 148));
    switch (QN_S(sb_pick)(8)) {
    case 0:
        q.w = QN_S(sb_pick)(2) ? 0 : -(QN_REAL)0;
        break;
    case 1:
        q.w *= tiny;
        break;
    case 2:
        q.w = -QN_M(fabs)(q.w);
        break;
    case 3:
        q.x *= tiny, q.y *= tiny, q.z *= QN_S(sb_pick)(2) ? tiny : 0;
        break;
    case 4:
        q.x = q.y = q.z = 0, q.w = QN_S(sb_pick)(2) ? 1 : -1;
        break;
    default:
        break;
    }
    return q;
}

/* a 3-vector: within a few turns (an MRP beyond 1, a shadow, now and then), zero, tiny or
 * huge, components of very different sizes, beyond the vector sincos range, infinite in
 * one component (a Gibbs vector at 180 degrees), NaN */
static SB_VEC3 QN_S(sbv_vec3)(void)
{
    QN_REAL c[3];
    int i;
    unsigned kind = QN_S(sb_pick)(10), which = QN_S(sb_pick)(3);
    for (i = 0; i < 3; i++)
        c[i] = (QN_REAL)(4 * QN_S(sb_uniform)());
    switch (kind) {
    case 0:
        c[0] = c[1] = c[2] = 0;
        break;
    case 1: {
        QN_REAL s = QN_S(sb_scale)();
        for (i = 0; i < 3; i++)
            c[i] *= s;
        break;
    }
    case 2:
        c[which] *= QN_S(sb_scale)();
        break;
    case 3:
        for (i = 0; i < 3; i++)
            c[i] *= (QN_REAL)ldexp(1.0, (int)QN_S(sb_pick)(sizeof(QN_REAL) == 8 ? 40 : 24));
        break;
    case 4:
        c[which] = QN_S(sb_pick)(2) ? (QN_REAL)INFINITY : -(QN_REAL)INFINITY;
        if (QN_S(sb_pick)(2))
            c[(which + 1) % 3] = 0;
        break;
    case 5:
        c[which] = QN_S(sb_pick)(4) ? (QN_REAL)NAN : (QN_REAL)INFINITY;
        c[(which + 1) % 3] = (QN_REAL)NAN;
        break;
    case 6:
        c[which] = (QN_REAL)NAN;
        break;
    default:
        break;
    }
    {
        SB_VEC3 v;
        v.x = c[0], v.y = c[1], v.z = c[2];
        return v;
    }
}

static void QN_S(sbv_random)(QN_S(sbv_inputs) * in, size_t m)
{
    size_t i;
    for (i = 0; i < m; i++) {
        in->q[i] = QN_S(sbv_quat)();
        in->v[i] = QN_S(sbv_vec3)();
        switch (QN_S(sb_pick)(8)) {
        case 0: /* a time step or an angle of zero, or infinite */
            in->s[i] = QN_S(sb_pick)(4) ? 0 : (QN_REAL)INFINITY;
            break;
        case 1: /* a time step */
            in->s[i] = (QN_REAL)(0.01 * (QN_S(sb_uniform)() + 1));
            break;
        default:
            in->s[i] = QN_S(sb_angle)();
            break;
        }
    }
}

/* the reference tables' inputs: the quaternions of each quat_to_* table beside the
 * vectors of the way back (axis_angle_to_quat: axes and angles), cycled to the longer */
static void QN_S(sbv_reference)(const char *dir, const char *quats, const char *vecs, int nv,
                                QN_S(sbv_inputs) * in)
{
    static QN_REAL r[SB_CHUNK * 4];
    size_t nq = SB_READ(dir, quats, 0, 4, in->q, 0);
    size_t n3 = QN_S(sb_read)(dir, vecs, 0, nv, r, SB_CHUNK), n = nq > n3 ? nq : n3, i;
    CHECK(nq > 0 && n3 > 0, "reference inputs for the scalar == batch test");
    if (nq == 0 || n3 == 0)
        return;
    for (i = 0; i < n; i++) {
        const QN_REAL *row = r + i % n3 * (size_t)nv;
        in->q[i] = in->q[i % nq];
        in->v[i].x = row[0], in->v[i].y = row[1], in->v[i].z = row[2];
        in->s[i] = nv > 3 ? row[3] : (QN_REAL)0.01;
    }
    QN_S(sbv_run)(in, n);
}

static void QN_S(test_scalar_batch_vectors)(const char *dir)
{
    static QN_S(sbv_inputs) in;
    const size_t m = SB_DRAWN;
    long done;
    int k, same = 1;
    if (dir != NULL) {
        QN_S(sbv_reference)(dir, "quat_to_axis_angle", "axis_angle_to_quat", 4, &in);
        QN_S(sbv_reference)(dir, "quat_to_mrp", "mrp_to_quat", 3, &in);
        QN_S(sbv_reference)(dir, "quat_to_gibbs", "gibbs_to_quat", 3, &in);
    }
    for (done = 0; done < random_inputs; done += (long)m) {
        QN_S(sbv_random)(&in, m);
        QN_S(sbv_run)(&in, m - (size_t)(done / (long)m % 7)); /* tails of each length */
    }
    for (k = 0; k < SBV_FUNCTIONS; k++)
        same &= QN_S(sbv_mismatch)[k] == 0;
    printf("scalar == batch, vectors and propagate (%s, %s): %s over the reference inputs and "
           "%ld random ones\n",
           qn_batch_isa(), sizeof(QN_REAL) == 8 ? "double" : "float",
           same ? "the same bits" : "DIFFERENT", random_inputs);
    for (k = 0; k < SBV_FUNCTIONS; k++)
        CHECK(QN_S(sbv_mismatch)[k] == 0, QN_S(sbv_names)[k]);
}

#undef SBV_FUNCTIONS
#undef SBV_COMPARE

#undef SB_QUAT
#undef SB_VEC3
#undef SB_YPR
#undef SB_DCM
#undef SB_EULER
#undef SB_READ
#undef SB_CHUNK
#undef SB_FUNCTIONS
#undef SB_DRAWN
#undef SB_COMPARE
#undef SB_COMPARE_IN
#undef SB_MOTION
#undef SB_MOTION_COMPARE
