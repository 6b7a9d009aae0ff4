/*
 * test_align.h — qn_rotation_between, qn_power and the degenerate and primary-pair
 * cases of qn_align_*, written once over QN_REAL / QN_S / QN_M / TOL and included by
 * test_attitude.c for double and for float after test_attitude_impl.h (whose
 * QN_S(quat), QN_S(quat_dist) and QN_S(all_nan_quat) it uses).
 */

static QN_S(qn_vec3) QN_S(vec)(double x, double y, double z)
{
    QN_S(qn_vec3) v;
    v.x = (QN_REAL)x;
    v.y = (QN_REAL)y;
    v.z = (QN_REAL)z;
    return v;
}

static double QN_S(norm3)(QN_S(qn_vec3) v)
{
    return sqrt((double)v.x * v.x + (double)v.y * v.y + (double)v.z * v.z);
}

/* the largest component of |to_body(q, a/|a|) - b/|b|| */
static double QN_S(maps_err)(QN_S(qn_quat) q, QN_S(qn_vec3) a, QN_S(qn_vec3) b)
{
    QN_S(qn_vec3) r = QN_S(qn_to_body)(q, a);
    double na = QN_S(norm3)(a), nb = QN_S(norm3)(b);
    return fmax(fabs(r.x / na - b.x / nb), fmax(fabs(r.y / na - b.y / nb), fabs(r.z / na - b.z / nb)));
}

static int QN_S(same_quat)(QN_S(qn_quat) a, QN_S(qn_quat) b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

static void QN_S(test_rotation_between)(void)
{
    const double h = sqrt(0.5);
    QN_S(qn_vec3) z = QN_S(vec)(0, 0, 1), a, b;
    QN_S(qn_quat) q, id = QN_S(quat)(0, 0, 0, 1);
    const double tiny = QN_MANT_DIG > 24 ? 1e-10 : 1e-4, small = QN_MANT_DIG > 24 ? 1e-300 : 1e-35;
    int k;

    q = QN_S(qn_rotation_between)(z, QN_S(vec)(0, 1, 0));
    CHECK(QN_S(quat_dist)(q, QN_S(quat)(h, 0, 0, h)) <= TOL, "rotation_between: down to east");
    CHECK(QN_S(same_quat)(QN_S(qn_rotation_between)(z, QN_S(vec)(0, 0, 3)), id),
          "rotation_between of parallel vectors is exactly the identity");
    /* exactly 180 degrees: axis unit(a x e_k), k of a's first smallest |component| */
    CHECK(QN_S(same_quat)(QN_S(qn_rotation_between)(z, QN_S(vec)(0, 0, -2)), QN_S(quat)(0, 1, 0, 0)),
          "rotation_between(down, up) is 180 degrees about [0, 1, 0], exactly");
    CHECK(QN_S(same_quat)(QN_S(qn_rotation_between)(QN_S(vec)(-3, 0, 0), QN_S(vec)(1, 0, 0)),
                          QN_S(quat)(0, 0, 1, 0)),
          "rotation_between(-x, x) is 180 degrees about [0, 0, 1], exactly");
    q = QN_S(qn_rotation_between)(QN_S(vec)(1, 1, 0), QN_S(vec)(-1, -1, 0));
    CHECK(QN_S(quat_dist)(q, QN_S(quat)(h, -h, 0, 0)) <= TOL && q.x > 0 && q.w == 0,
          "rotation_between at 180 degrees: the axis of the first smallest component");
    CHECK(QN_S(same_quat)(q, QN_S(qn_rotation_between)(QN_S(vec)(-1, -1, 0), QN_S(vec)(1, 1, 0))),
          "rotation_between at 180 degrees: a and -a give one axis");

    /* nearly parallel and nearly antiparallel: the small parts keep their digits */
    q = QN_S(qn_rotation_between)(QN_S(vec)(1, 0, 0), QN_S(vec)(1, tiny, 0));
    CHECK(fabs(-q.z / (tiny / 2) - 1) <= 4 * TOL && q.x == 0 && q.y == 0,
          "rotation_between nearly parallel: relative precision of the small angle");
    q = QN_S(qn_rotation_between)(QN_S(vec)(1, 0, 0), QN_S(vec)(-1, tiny, 0));
    CHECK(fabs(q.w / (tiny / 2) - 1) <= 4 * TOL && fabs(q.z + 1) <= 2 * TOL,
          "rotation_between nearly antiparallel: relative precision of the scalar part");

    /* the defining identity, over directions all around, lengths far from 1 */
    for (k = 0; k < 200; k++) {
        double t = 0.37 * k, s = 0.11 * k + 0.2;
        a = QN_S(vec)(cos(t) * sin(s), sin(t) * sin(s), cos(s));
        b = QN_S(vec)(-sin(2.1 * t) * 7, cos(0.7 * s) * 7, sin(1.3 * t + s) * 7);
        if (k % 5 == 0)
            b = QN_S(vec)(-a.x * 1e-3, -a.y * 1e-3, (-a.z + tiny) * 1e-3);
        q = QN_S(qn_rotation_between)(a, b);
        CHECK(QN_S(maps_err)(q, a, b) <= 8 * TOL, "rotation_between: to_body(q, a/|a|) == b/|b|");
        CHECK(q.w >= 0, "rotation_between: w >= 0");
    }

    /* scale: only the directions matter, for subnormal and huge lengths too */
    a = QN_S(vec)(0.3, -0.2, 0.9);
    b = QN_S(vec)(-0.5, 0.4, 0.1);
    q = QN_S(qn_rotation_between)(a, b);
    CHECK(QN_S(quat_dist)(QN_S(qn_rotation_between)(QN_S(vec)(a.x * small, a.y * small, a.z * small),
                                                    QN_S(vec)(b.x / small, b.y / small, b.z / small)),
                          q) <= 2 * TOL,
          "rotation_between: the same for tiny and huge lengths");

    CHECK(QN_S(all_nan_quat)(QN_S(qn_rotation_between)(QN_S(vec)(0, 0, 0), z)),
          "rotation_between: a zero vector is NaN");
    CHECK(QN_S(all_nan_quat)(QN_S(qn_rotation_between)(z, QN_S(vec)(INFINITY, 0, 0))),
          "rotation_between: an infinite vector is NaN");
    CHECK(QN_S(all_nan_quat)(QN_S(qn_rotation_between)(QN_S(vec)(NAN, 0, 1), z)),
          "rotation_between: a NaN vector is NaN");
}

/* sum of w |b/|b| - to_body(q, r/|r|)|^2 over the pairs */
static double QN_S(wahba_loss)(QN_S(qn_quat) q, const QN_S(qn_vec3) *r, const QN_S(qn_vec3) *b,
                               const double *w, int n)
{
    double loss = 0;
    int i;
    for (i = 0; i < n; i++) {
        QN_S(qn_vec3) t = QN_S(qn_to_body)(q, r[i]);
        double nr = QN_S(norm3)(r[i]), nb = QN_S(norm3)(b[i]);
        double dx = t.x / nr - b[i].x / nb, dy = t.y / nr - b[i].y / nb, dz = t.z / nr - b[i].z / nb;
        loss += w[i] * (dx * dx + dy * dy + dz * dz);
    }
    return loss;
}

static void QN_S(test_align_cases)(void)
{
    QN_S(qn_align_acc) acc;
    QN_S(qn_vec3) r[3], b[3];
    QN_S(qn_quat) truth = QN_S(qn_normalize)(QN_S(quat)(0.1, -0.3, 0.2, 0.9)), q, p;
    double w[3] = {0, 1, 2}, best;
    int i, k;

    /* one pair, and pairs along one line: the smallest rotation */
    r[0] = QN_S(vec)(0, 0, 9.81);
    b[0] = QN_S(vec)(0.3, -0.4, 2);
    QN_S(qn_align_init)(&acc);
    QN_S(qn_align_add)(&acc, r[0], b[0], 1);
    q = QN_S(qn_align_result)(&acc);
    CHECK(QN_S(quat_dist)(q, QN_S(qn_rotation_between)(r[0], b[0])) <= 4 * TOL,
          "align with one pair is rotation_between");
    QN_S(qn_align_add)(&acc, QN_S(vec)(0, 0, -1), QN_S(vec)(-0.6, 0.8, -4), 3);
    QN_S(qn_align_add)(&acc, QN_S(vec)(1, 2, 3), QN_S(vec)(4, 5, 6), 0);
    CHECK(QN_S(quat_dist)(QN_S(qn_align_result)(&acc), QN_S(qn_rotation_between)(r[0], b[0])) <=
              4 * TOL,
          "align with pairs along one line (and a zero weight) is rotation_between");
    QN_S(qn_align_init)(&acc);
    QN_S(qn_align_add)(&acc, r[0], QN_S(vec)(0, 0, -1), 1);
    CHECK(QN_S(same_quat)(QN_S(qn_align_result)(&acc), QN_S(quat)(0, 1, 0, 0)),
          "align with one antiparallel pair: 180 degrees about rotation_between's axis");
    QN_S(qn_align_init)(&acc);
    QN_S(qn_align_add)(&acc, r[0], b[0], 1);
    QN_S(qn_align_add)(&acc, QN_S(vec)(0, 0, -1), b[0], 1);
    CHECK(QN_S(all_nan_quat)(QN_S(qn_align_result)(&acc)), "align of pairs that cancel is NaN");
    QN_S(qn_align_init)(&acc);
    CHECK(QN_S(all_nan_quat)(QN_S(qn_align_result)(&acc)), "align of no pairs is NaN");

    /* one infinite weight: the primary pair exactly, the others fitted about it */
    r[0] = QN_S(vec)(0, 0, 9.81);
    r[1] = QN_S(vec)(0.2, 0.01, 0.45);
    r[2] = QN_S(vec)(-0.5, 0.3, 0.1);
    for (i = 0; i < 3; i++)
        b[i] = QN_S(qn_to_body)(truth, r[i]);
    b[1].x += (QN_REAL)0.01;
    b[2].y -= (QN_REAL)0.02;
    QN_S(qn_align_init)(&acc);
    QN_S(qn_align_add)(&acc, r[1], b[1], 1);
    QN_S(qn_align_add)(&acc, r[0], b[0], INFINITY);
    QN_S(qn_align_add)(&acc, r[2], b[2], w[2]);
    q = QN_S(qn_align_result)(&acc);
    CHECK(QN_S(maps_err)(q, r[0], b[0]) <= 8 * TOL, "align: the primary pair is matched exactly");
    CHECK(QN_S(qn_angle_between)(q, truth) <= 0.05, "align with a primary pair: near the truth");
    best = QN_S(wahba_loss)(q, r, b, w, 3);
    for (k = -1; k <= 1; k += 2) {
        p = QN_S(qn_multiply)(QN_S(qn_axis_angle_to_quat)(b[0], (QN_REAL)(k * 1e-2)), q);
        CHECK(QN_S(wahba_loss)(p, r, b, w, 3) > best,
              "align with a primary pair: no rotation about it fits the others better");
    }
    QN_S(qn_align_init)(&acc); /* the same pairs in another order: the same result */
    QN_S(qn_align_add)(&acc, r[0], b[0], INFINITY);
    QN_S(qn_align_add)(&acc, r[2], b[2], 2);
    QN_S(qn_align_add)(&acc, r[1], b[1], 1);
    CHECK(QN_S(quat_dist)(QN_S(qn_align_result)(&acc), q) <= 4 * TOL,
          "align with a primary pair: independent of the order");
    QN_S(qn_align_init)(&acc); /* alone, or with others along it: the smallest rotation */
    QN_S(qn_align_add)(&acc, r[0], b[0], INFINITY);
    QN_S(qn_align_add)(&acc, QN_S(vec)(0, 0, 2), b[0], 5);
    CHECK(QN_S(same_quat)(QN_S(qn_align_result)(&acc), QN_S(qn_rotation_between)(r[0], b[0])),
          "align with a primary pair that the others leave free is rotation_between");
    QN_S(qn_align_add)(&acc, r[1], b[1], INFINITY);
    CHECK(QN_S(all_nan_quat)(QN_S(qn_align_result)(&acc)), "align with two infinite weights is NaN");
    QN_S(qn_align_init)(&acc);
    QN_S(qn_align_add)(&acc, r[0], b[0], 1);
    QN_S(qn_align_add)(&acc, r[1], b[1], -INFINITY);
    CHECK(QN_S(all_nan_quat)(QN_S(qn_align_result)(&acc)), "align with a weight of -inf is NaN");
    QN_S(qn_align_init)(&acc);
    QN_S(qn_align_add)(&acc, r[0], b[0], INFINITY);
    QN_S(qn_align_add)(&acc, r[1], b[1], NAN);
    CHECK(QN_S(all_nan_quat)(QN_S(qn_align_result)(&acc)), "align with a NaN weight is NaN");
}

static void QN_S(test_power)(void)
{
    const double h = sqrt(0.5);
    QN_S(qn_quat) q = QN_S(quat)(0.1, -0.2, 0.3, 0.9), n = QN_S(qn_normalize_canonical)(q), r;
    QN_S(qn_quat) minus = QN_S(quat)(-q.x, -q.y, -q.z, -q.w), id = QN_S(quat)(0, 0, 0, 1);
    const double tiny = QN_MANT_DIG > 24 ? 1e-20 : 1e-10;

    CHECK(QN_S(same_quat)(QN_S(qn_power)(q, 0), id), "power(q, 0) is exactly the identity");
    CHECK(QN_S(quat_dist)(QN_S(qn_power)(q, 1), n) <= TOL, "power(q, 1) == normalize_canonical(q)");
    CHECK(QN_S(quat_dist)(QN_S(qn_power)(q, -1), QN_S(qn_conjugate)(n)) <= 2 * TOL,
          "power(q, -1) == conjugate");
    r = QN_S(qn_power)(q, (QN_REAL)0.5);
    CHECK(QN_S(quat_dist)(QN_S(qn_multiply)(r, r), q) <= 2 * TOL, "power(q, 0.5) squared is q");
    CHECK(fabs(QN_S(qn_angle_between)(id, QN_S(qn_power)(q, 3)) - 3 * QN_S(qn_angle_between)(id, q)) <=
              8 * TOL,
          "power(q, 3) has three times the angle");
    CHECK(QN_S(same_quat)(QN_S(qn_power)(minus, (QN_REAL)0.3), QN_S(qn_power)(q, (QN_REAL)0.3)),
          "power: q and -q give the same bits");
    CHECK(QN_S(same_quat)(QN_S(qn_power)(q, (QN_REAL)0.3), QN_S(qn_slerp)(id, q, (QN_REAL)0.3)),
          "power(q, t) == slerp(identity, q, t), bit for bit");
    CHECK(QN_S(same_quat)(QN_S(qn_power)(minus, (QN_REAL)1.7), QN_S(qn_slerp)(id, minus, (QN_REAL)1.7)),
          "power(q, t) == slerp(identity, q, t), bit for bit, for w < 0");
    /* 180 degrees: q and -q rotate about the canonical axis */
    r = QN_S(qn_power)(QN_S(quat)(-1, 0, 0, 0), (QN_REAL)0.5);
    CHECK(QN_S(quat_dist)(r, QN_S(quat)(h, 0, 0, h)) <= TOL && r.x > 0,
          "power at 180 degrees: the canonical axis");
    CHECK(QN_S(same_quat)(r, QN_S(qn_power)(QN_S(quat)(1, 0, 0, -0.0), (QN_REAL)0.5)),
          "power at 180 degrees: q and -q give the same bits");
    /* tiny angles keep their digits */
    r = QN_S(qn_power)(QN_S(quat)(tiny, 0, 0, 1), (QN_REAL)0.5);
    CHECK(fabs(r.x / (tiny / 2) - 1) <= 2 * TOL && r.w == 1, "power of a tiny rotation is exact");
    r = QN_S(qn_power)(QN_S(quat)(0, 0, tiny, -1), 4);
    CHECK(fabs(r.z / (-4 * tiny) - 1) <= 2 * TOL, "power of a tiny rotation, w < 0");
    CHECK(QN_S(all_nan_quat)(QN_S(qn_power)(QN_S(quat)(0, 0, 0, 0), 1)), "power of zero is NaN");
    CHECK(QN_S(all_nan_quat)(QN_S(qn_power)(q, NAN)), "power with a NaN t is NaN");
    CHECK(QN_S(all_nan_quat)(QN_S(qn_power)(q, INFINITY)), "power with an infinite t is NaN");
}

static void QN_S(test_align)(void)
{
    QN_S(test_rotation_between)();
    QN_S(test_align_cases)();
    QN_S(test_power)();
}
