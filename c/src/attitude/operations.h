/*
 * operations.h — composition, rotation of vectors, rotation vectors,
 * distances, interpolation, averaging and vector alignment, written once for
 * both precisions (included by attitude.c after conversions.h, whose helpers
 * it uses). Not a public header.
 */

QN_QUAT QN_S(qn_multiply)(QN_QUAT p, QN_QUAT q)
{
    /* quat_to_dcm(r) = quat_to_dcm(p) quat_to_dcm(q): in Hamilton's product r = q p */
    QN_QUAT r;
    r.x = q.w * p.x + p.w * q.x + (q.y * p.z - q.z * p.y);
    r.y = q.w * p.y + p.w * q.y + (q.z * p.x - q.x * p.z);
    r.z = q.w * p.z + p.w * q.z + (q.x * p.y - q.y * p.x);
    r.w = q.w * p.w - (q.x * p.x + q.y * p.y + q.z * p.z);
    return r;
}

QN_QUAT QN_S(qn_conjugate)(QN_QUAT q)
{
    q.x = -q.x;
    q.y = -q.y;
    q.z = -q.z;
    return q;
}

QN_QUAT QN_S(qn_normalize)(QN_QUAT q)
{
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    QN_REAL n2, k;
    int e;
    n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0)
        return QN_S(nan_quat);
    k = 1 / QN_M(sqrt)(n2); /* exactly 1 when |q|^2 rounds to 1: q is returned unchanged */
    q.x = v[0] * k;
    q.y = v[1] * k;
    q.z = v[2] * k;
    q.w = v[3] * k;
    return q;
}

/* q or -q: w > 0, or at w == 0 the first non-zero component positive (exact) */
static QN_QUAT QN_S(canonical_sign)(QN_QUAT q)
{
    if (q.w < 0 || (q.w == 0 && (q.x < 0 || (q.x == 0 && (q.y < 0 || (q.y == 0 && q.z < 0)))))) {
        q.x = -q.x;
        q.y = -q.y;
        q.z = -q.z;
        q.w = -q.w;
    }
    /* + 0 turns -0 into +0, so that each attitude has exactly one canonical form */
    q.x += 0;
    q.y += 0;
    q.z += 0;
    q.w += 0;
    return q;
}

QN_QUAT QN_S(qn_normalize_canonical)(QN_QUAT q)
{
    return QN_S(canonical_sign)(QN_S(qn_normalize)(q));
}

/* v rotated by the rotation matrix of q/|q| (to_ref) or its transpose (to_body),
 * without forming it: with u = (x, y, z), t = 2 u x v / |q|^2,
 * R v = v + w t + u x t (Rodrigues' formula in quaternion form). */
static QN_VEC3 QN_S(rotate)(QN_QUAT q, QN_VEC3 v, int transpose)
{
    QN_REAL a[4] = {q.x, q.y, q.z, q.w}, b[3] = {v.x, v.y, v.z};
    QN_REAL s, tx, ty, tz;
    QN_VEC3 r;
    int e, ev;
    QN_REAL n2 = QN_S(scale_norm2)(a, 4, &e);
    if (n2 == 0 || !(isfinite(v.x) && isfinite(v.y) && isfinite(v.z))) {
        r.x = r.y = r.z = NAN;
        return r;
    }
    /* the rotation is linear in v: a v far from 1 is scaled by a power of two and
     * back, so that subnormal or huge vectors keep their precision */
    if (QN_S(scale_norm2)(b, 3, &ev) == 0)
        return v; /* the zero vector */
    v.x = b[0];
    v.y = b[1];
    v.z = b[2];
    if (transpose) /* the transpose is the rotation of the conjugate */
        a[0] = -a[0], a[1] = -a[1], a[2] = -a[2];
    s = 2 / n2;
    tx = s * (a[1] * v.z - a[2] * v.y);
    ty = s * (a[2] * v.x - a[0] * v.z);
    tz = s * (a[0] * v.y - a[1] * v.x);
    r.x = v.x + a[3] * tx + (a[1] * tz - a[2] * ty);
    r.y = v.y + a[3] * ty + (a[2] * tx - a[0] * tz);
    r.z = v.z + a[3] * tz + (a[0] * ty - a[1] * tx);
    if (ev != 0) {
        r.x = QN_M(ldexp)(r.x, ev);
        r.y = QN_M(ldexp)(r.y, ev);
        r.z = QN_M(ldexp)(r.z, ev);
    }
    return r;
}

QN_VEC3 QN_S(qn_to_body)(QN_QUAT q, QN_VEC3 v_ref)
{
    return QN_S(rotate)(q, v_ref, 1);
}

QN_VEC3 QN_S(qn_to_ref)(QN_QUAT q, QN_VEC3 v_body)
{
    return QN_S(rotate)(q, v_body, 0);
}

QN_QUAT QN_S(qn_rotvec_to_quat)(QN_VEC3 r)
{
    QN_REAL v[3] = {r.x, r.y, r.z};
    int e;
    QN_REAL n2 = QN_S(scale_norm2)(v, 3, &e);
    QN_QUAT q;
    if (!(isfinite(r.x) && isfinite(r.y) && isfinite(r.z)))
        return QN_S(nan_quat);
    if (n2 == 0) {
        q.x = q.y = q.z = 0;
        q.w = 1;
        return q;
    }
    return QN_S(qn_axis_angle_to_quat)(r, QN_M(ldexp)(QN_M(sqrt)(n2), e));
}

QN_VEC3 QN_S(qn_quat_to_rotvec)(QN_QUAT q)
{
    QN_AXIS_ANGLE aa = QN_S(qn_quat_to_axis_angle)(q);
    aa.axis.x *= aa.angle;
    aa.axis.y *= aa.angle;
    aa.axis.z *= aa.angle;
    return aa.axis;
}

/* Half the 4-D angle between unit a and b, taken on the side of a . b >= 0 (so
 * b may be negated in place), as atan2(|a - b|, |a + b|): differences of nearly
 * equal components are exact, so small angles keep their digits. */
static QN_REAL QN_S(half_angle4)(const QN_QUAT *a, QN_QUAT *b)
{
    QN_REAL d[4], sx, sy, sz, sw, d2;
    QN_REAL dot = a->x * b->x + a->y * b->y + a->z * b->z + a->w * b->w;
    int e;
    if (dot == 0) {
        /* a turn of 180 degrees, where b and -b are equally near: the nearer as rounded,
         * so that -a and -b give the same bits */
        d[0] = a->x - b->x, d[1] = a->y - b->y, d[2] = a->z - b->z, d[3] = a->w - b->w;
        sx = a->x + b->x, sy = a->y + b->y, sz = a->z + b->z, sw = a->w + b->w;
        dot = (sx * sx + sy * sy + sz * sz + sw * sw) -
              (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
    }
    if (dot < 0)
        b->x = -b->x, b->y = -b->y, b->z = -b->z, b->w = -b->w;
    d[0] = a->x - b->x, d[1] = a->y - b->y, d[2] = a->z - b->z, d[3] = a->w - b->w;
    sx = a->x + b->x, sy = a->y + b->y, sz = a->z + b->z, sw = a->w + b->w;
    d2 = QN_S(scale_norm2)(d, 4, &e); /* |a - b| may be far below the squares' range */
    return QN_S(qn_atan2)(QN_M(ldexp)(QN_M(sqrt)(d2), e),
                            QN_M(sqrt)(sx * sx + sy * sy + sz * sz + sw * sw));
}

QN_REAL QN_S(qn_angle_between)(QN_QUAT p, QN_QUAT q)
{
    QN_QUAT a = QN_S(qn_normalize)(p), b = QN_S(qn_normalize)(q);
    /* the rotation angle is twice the 4-D angle, which is twice the half angle */
    return 4 * QN_S(half_angle4)(&a, &b);
}

/* sin(x)/x, 1 at 0 */
static QN_REAL QN_S(sinc)(QN_REAL x)
{
    QN_REAL s, c;
    if (x == 0)
        return 1;
    QN_S(qn_sincos)(x, &s, &c);
    return s / x;
}

QN_QUAT QN_S(qn_slerp)(QN_QUAT p, QN_QUAT q, QN_REAL t)
{
    QN_QUAT a = QN_S(qn_normalize)(p), b = QN_S(qn_normalize)(q), r;
    QN_REAL phi, ca, cb;
    if (!isfinite(t))
        return QN_S(nan_quat);
    phi = 2 * QN_S(half_angle4)(&a, &b);
    /* sin((1-t) phi)/sin(phi) and sin(t phi)/sin(phi) through sinc: no 0/0 at
     * phi = 0, and exactly 1 and 0 at t = 0 (and 0 and 1 at t = 1) */
    ca = (1 - t) * QN_S(sinc)((1 - t) * phi) / QN_S(sinc)(phi);
    cb = t * QN_S(sinc)(t * phi) / QN_S(sinc)(phi);
    r.x = ca * a.x + cb * b.x;
    r.y = ca * a.y + cb * b.y;
    r.z = ca * a.z + cb * b.z;
    r.w = ca * a.w + cb * b.w;
    return r;
}

QN_QUAT QN_S(qn_power)(QN_QUAT q, QN_REAL t)
{
    static const QN_QUAT identity = {0, 0, 0, 1};
    /* slerp from the identity is the rotation by t times the angle about the same axis,
     * on the shorter arc; the canonical sign changes nothing where w != 0 (slerp takes
     * the side w > 0 itself) and gives q and -q one axis at 180 degrees */
    return QN_S(qn_slerp)(identity, QN_S(canonical_sign)(q), t);
}

/* x y exactly, as p + e with p = x y rounded: Dekker's product with Veltkamp's splitting
 * (T. J. Dekker, "A floating-point technique for extending the available precision",
 * Numer. Math. 18, 1971). No fma: a C library's fma() need not round once (MinGW-w64's
 * does not), and this gives the same bits on every IEEE platform. */
static void QN_S(two_product)(QN_REAL x, QN_REAL y, QN_REAL *p, QN_REAL *e)
{
    const QN_REAL split = QN_IS_FLOAT ? 4097 : 134217729; /* 2^ceil(digits / 2) + 1 */
    QN_REAL t, xh, xl, yh, yl;
    *p = x * y;
    t = split * x;
    xh = t - (t - x);
    xl = x - xh;
    t = split * y;
    yh = t - (t - y);
    yl = y - yh;
    *e = ((xh * yh - *p) + xh * yl + xl * yh) + xl * yl;
}

/* a b - c d within 2 ulp from the exact products, so that the cross product of nearly
 * parallel or antiparallel vectors keeps its digits (where a b and c d nearly cancel,
 * their difference is exact) */
static QN_REAL QN_S(diff_of_products)(QN_REAL a, QN_REAL b, QN_REAL c, QN_REAL d)
{
    QN_REAL ab, ab_err, cd, cd_err;
    QN_S(two_product)(a, b, &ab, &ab_err);
    QN_S(two_product)(c, d, &cd, &cd_err);
    return (ab - cd) + (ab_err - cd_err);
}

/*
 * The smallest rotation taking direction v_ref to direction v_body. Its active rotation
 * takes b to a (to_body applies the transpose), so q = [b x a, |a||b| + a.b] up to its
 * norm (the half-way quaternion). Beyond 90 degrees the scalar part is taken as
 * |b x a|^2 / (|a||b| - a.b), the same number without the cancellation; the cross
 * product is exact to rounding (diff_of_products), so both ends keep full precision.
 */
QN_QUAT QN_S(qn_rotation_between)(QN_VEC3 v_ref, QN_VEC3 v_body)
{
    QN_REAL a[3] = {v_ref.x, v_ref.y, v_ref.z}, b[3] = {v_body.x, v_body.y, v_body.z};
    QN_REAL c[4], na2, nb2, nc2, nab, dot;
    QN_QUAT q;
    int ea, eb, ec, k;
    na2 = QN_S(scale_norm2)(a, 3, &ea);
    nb2 = QN_S(scale_norm2)(b, 3, &eb);
    if (na2 == 0 || nb2 == 0)
        return QN_S(nan_quat);
    c[0] = QN_S(diff_of_products)(b[1], a[2], b[2], a[1]);
    c[1] = QN_S(diff_of_products)(b[2], a[0], b[0], a[2]);
    c[2] = QN_S(diff_of_products)(b[0], a[1], b[1], a[0]);
    nab = QN_M(sqrt)(na2 * nb2);
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    if (dot >= 0) {
        c[3] = nab + dot;
    } else {
        /* c scaled by 2^-ec (exact), the scalar part with it: |c|^2 may underflow */
        nc2 = QN_S(scale_norm2)(c, 3, &ec);
        if (nc2 == 0) {
            /* 180 degrees: about v_ref x e_k, k the axis of v_ref's smallest component
             * (the first of equal ones), perpendicular to both directions */
            k = QN_M(fabs)(a[1]) < QN_M(fabs)(a[0]) ? 1 : 0;
            k = QN_M(fabs)(a[2]) < QN_M(fabs)(a[k]) ? 2 : k;
            c[k] = 0;
            c[(k + 1) % 3] = a[(k + 2) % 3];
            c[(k + 2) % 3] = -a[(k + 1) % 3];
            c[3] = 0;
        } else {
            c[3] = QN_M(ldexp)(nc2 / (nab - dot), ec);
        }
    }
    q.x = c[0];
    q.y = c[1];
    q.z = c[2];
    q.w = c[3];
    /* w >= 0 already; canonical also makes the 180-degree result depend on the line of
     * v_ref alone (v_ref and -v_ref give one axis), as align's rank-one case needs */
    return QN_S(qn_normalize_canonical)(q);
}

void QN_S(qn_mean_init)(QN_S(qn_mean_acc) * acc)
{
    int i, j;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            acc->m[i][j] = 0;
    acc->weight = 0;
    acc->invalid = 0;
}

void QN_S(qn_mean_add)(QN_S(qn_mean_acc) * acc, QN_QUAT q, QN_REAL weight)
{
    QN_REAL v[4] = {q.x, q.y, q.z, q.w};
    int i, j, e;
    QN_REAL n2 = QN_S(scale_norm2)(v, 4, &e);
    if (n2 == 0 || !(weight >= 0 && weight <= QN_REAL_MAX)) {
        acc->invalid = 1;
        return;
    }
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            acc->m[i][j] += weight * v[i] * v[j] / n2;
    acc->weight += weight;
}

/*
 * Markley, Cheng, Crassidis, Oshman 2007, "Averaging quaternions", J. Guidance
 * 30(4): the unit q minimizing sum w |A(q) - A(q_i)|_F^2 is the eigenvector of
 * M = sum w q_i q_i^T for its largest eigenvalue; q_i and -q_i give the same M.
 */
QN_QUAT QN_S(qn_mean_result)(const QN_S(qn_mean_acc) * acc)
{
    QN_REAL M[4][4];
    int i, j;
    if (acc->invalid || !(acc->weight > 0))
        return QN_S(nan_quat);
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            M[i][j] = acc->m[i][j];
    return QN_S(top_eigenvector)(M);
}

void QN_S(qn_align_init)(QN_S(qn_align_acc) * acc)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            acc->b[i][j] = 0;
    acc->primary_ref.x = acc->primary_ref.y = acc->primary_ref.z = 0;
    acc->primary_body = acc->primary_ref;
    acc->primaries = 0;
    acc->weight = 0;
    acc->invalid = 0;
}

void QN_S(qn_align_add)(QN_S(qn_align_acc) * acc, QN_VEC3 v_ref, QN_VEC3 v_body, QN_REAL weight)
{
    QN_REAL r[3] = {v_ref.x, v_ref.y, v_ref.z}, b[3] = {v_body.x, v_body.y, v_body.z};
    int i, j, e;
    QN_REAL nr = QN_S(scale_norm2)(r, 3, &e), nb = QN_S(scale_norm2)(b, 3, &e);
    QN_REAL k;
    if (nr == 0 || nb == 0 || !(weight >= 0)) {
        acc->invalid = 1;
        return;
    }
    if (weight > QN_REAL_MAX) { /* +inf: the primary pair, kept as given */
        acc->primary_ref = v_ref;
        acc->primary_body = v_body;
        acc->primaries++;
        return;
    }
    /* unit directions: only the directions of the pairs matter */
    k = weight / QN_M(sqrt)(nr * nb);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            acc->b[i][j] += k * b[i] * r[j];
    acc->weight += weight;
}

/* The attitude with to_body(q, r_p) parallel to b_p that maximizes tr(A(q) B^T): the
 * smallest rotation q0 taking r_p to b_p, then the rotation by phi about b_p in body
 * axes, A(q) = A(phi) A(q0). With r' = A(q0) r, M = B A(q0)^T = sum w b r'^T and n the
 * unit b_p, tr(A(phi) M^T) = const + (tr M - n.M n) cos(phi) + n.z sin(phi), z the
 * vector of M's antisymmetric part as in Davenport's K (the "align-constrain" solution
 * of scipy's Rotation.align_vectors for an infinite weight). */
static QN_QUAT QN_S(align_primary)(QN_REAL B[3][3], QN_REAL weight, QN_VEC3 r_p, QN_VEC3 b_p)
{
    QN_QUAT q0 = QN_S(qn_rotation_between)(r_p, b_p), r;
    QN_DCM C0 = QN_S(qn_quat_to_dcm)(q0);
    QN_REAL M[3][3], n[3] = {b_p.x, b_p.y, b_p.z}, v[4], z[3], Mn[3], cosine, sine, k;
    int i, j, l, e;
    k = 1 / QN_M(sqrt)(QN_S(scale_norm2)(n, 3, &e));
    for (i = 0; i < 3; i++)
        n[i] *= k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            M[i][j] = 0;
            for (l = 0; l < 3; l++)
                M[i][j] += B[i][l] * C0.m[j][l];
        }
    z[0] = M[1][2] - M[2][1];
    z[1] = M[2][0] - M[0][2];
    z[2] = M[0][1] - M[1][0];
    for (i = 0; i < 3; i++)
        Mn[i] = M[i][0] * n[0] + M[i][1] * n[1] + M[i][2] * n[2];
    cosine = M[0][0] + M[1][1] + M[2][2] - (n[0] * Mn[0] + n[1] * Mn[1] + n[2] * Mn[2]);
    sine = n[0] * z[0] + n[1] * z[1] + n[2] * z[2];
    /* the others leave the angle free (none, all along b_p, or cancelling) to working
     * precision of their weights: the smallest rotation */
    if (!(QN_M(hypot)(cosine, sine) > 64 * QN_EPSILON * weight))
        return q0;
    r = QN_S(qn_multiply)(QN_S(qn_axis_angle_to_quat)(b_p, QN_S(qn_atan2)(sine, cosine)), q0);
    v[0] = r.x, v[1] = r.y, v[2] = r.z, v[3] = r.w;
    return QN_S(unit_positive)(v);
}

/* B = s u v^T (one pair, or all pairs along one line in each frame): the fit fixes only
 * A(q) v = u, and the result is the smallest such rotation. With B scaled by its
 * largest entry B_pq, E = B / B_pq is the product of its column q and its row p
 * when B has rank one (to 1024 epsilon in every 2x2 minor); otherwise, or when the
 * pairs cancel (B_pq within 1024 epsilon of the sum of the weights), NaN. */
static QN_QUAT QN_S(align_rank_one)(QN_REAL B[3][3], QN_REAL weight)
{
    QN_REAL E[3][3], m = 0;
    QN_VEC3 row, col;
    int i, j, p = 0, q = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            if (QN_M(fabs)(B[i][j]) > m)
                m = QN_M(fabs)(B[i][j]), p = i, q = j;
    if (!(m > 1024 * QN_EPSILON * weight && m <= QN_REAL_MAX))
        return QN_S(nan_quat);
    m = B[p][q];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            E[i][j] = B[i][j] / m;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            if (!(QN_M(fabs)(E[i][j] - E[i][q] * E[p][j]) <= 1024 * QN_EPSILON))
                return QN_S(nan_quat);
    /* B = |m| col row^T for the row of B_p over |m| */
    row.x = B[p][0] / QN_M(fabs)(m), row.y = B[p][1] / QN_M(fabs)(m), row.z = B[p][2] / QN_M(fabs)(m);
    col.x = E[0][q], col.y = E[1][q], col.z = E[2][q];
    return QN_S(qn_rotation_between)(row, col);
}

QN_QUAT QN_S(qn_align_result)(const QN_S(qn_align_acc) * acc)
{
    QN_REAL B[3][3];
    QN_QUAT q;
    int i, j;
    if (acc->invalid || acc->primaries > 1)
        return QN_S(nan_quat);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            B[i][j] = acc->b[i][j];
    if (acc->primaries == 1)
        return QN_S(align_primary)(B, acc->weight, acc->primary_ref, acc->primary_body);
    q = QN_S(davenport)(B);
    /* a top eigenvalue that is not simple: unique only as the smallest rotation of B's
     * one direction pair */
    return isnan(q.w) ? QN_S(align_rank_one)(B, acc->weight) : q;
}
