/*
 * kernels_euler.h — the batch kernels of the Euler angles: quaternions to the
 * angles of any of the 24 sequences and back (c/src/attitude/euler.h), yaw,
 * pitch, roll as their z-y-x case, and 3-2-1 angles to and from DCMs
 * (c/src/attitude/conversions.h). Included at the end of kernels.h, after the
 * drivers, so in the same vector operations and under the same rule: each
 * kernel mirrors its single-value function operation for operation, and an
 * element that needs what the fast path leaves out goes to that function. Not
 * a public header.
 */

/* -a, exactly (a zero's sign too): the single-value functions' unary minus */
#define QN_V_NEG(a) V_MUL(a, QN_VC(-1))

/* mirrors euler_terms and euler_of_quat (Bernardes & Viollet 2022) for the intrinsic
 * axes i-j-k, which are constants where it is inlined, so that each sequence runs only its
 * own operations; the angles go out in the order of the extrinsic sequence k-j-i when
 * ext. Where |Z1|^2 |Z2|^2 is below the normal range the lane goes to euler_angles: the
 * exact locks (Z1 or Z2 zero, where only a -+ g is defined) and the products that would
 * underflow (components spanning the exponent range), which it rescales. */
QN_VFN void QN_V(quat_to_euler_block)(const QN_REAL *in, QN_REAL *out, int i, int j, int k,
                                      int ext)
{
    const VR two = QN_VC(2);
    const int m = 3 - i - j, cyclic = (j - i + 3) % 3 == 1;
    VR v[4], a, b, c, d, n1, n2, n12, p, t0, t1, t2;
    QN_EULER fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &v[0], &v[1], &v[2], &v[3]);
    if (i == k) { /* proper Euler */
        a = v[3];
        b = v[i];
        c = v[j];
        d = cyclic ? v[m] : QN_V_NEG(v[m]);
    } else { /* Tait-Bryan */
        VR sj = cyclic ? v[j] : QN_V_NEG(v[j]);
        a = V_ADD(v[3], sj);
        b = V_ADD(v[i], v[k]);
        c = V_SUB(v[3], sj);
        d = V_SUB(v[i], v[k]);
    }
    n1 = V_ADD(V_MUL(a, a), V_MUL(b, b));
    n2 = V_ADD(V_MUL(c, c), V_MUL(d, d));
    n12 = V_MUL(n1, n2);
    slow = QN_V_OFF_RANGE(V_ADD(V_ADD(V_ADD(V_MUL(v[0], v[0]), V_MUL(v[1], v[1])),
                                      V_MUL(v[2], v[2])),
                                V_MUL(v[3], v[3]))) |
           (M_BITS(V_GE(n12, QN_VC(QN_REAL_MIN))) ^ M_ALL_BITS);
    QN_V_FIX_IN(QN_S(euler_angles)(QN_V_AT(QN_QUAT, in), i, j, k, ext));
    /* the fast lanes' squared norms bound every operand far below QN_REAL_MAX / 4, and
     * their n12 is normal */
    p = V_SQRT(n12);
    if (i == k)
        t1 = QN_V(atan2_known)(V_MUL(two, p), V_SUB(n1, n2), QN_V_BOUNDED);
    else
        t1 = QN_V(atan2_known)(
            V_MUL(two, V_ADD(V_MUL(v[3], v[j]), V_MUL(v[i], cyclic ? v[k] : QN_V_NEG(v[k])))),
            p, QN_V_X_POSITIVE | QN_V_BOUNDED);
    t0 = QN_V(arg)(V_ADD(V_MUL(a, d), V_MUL(b, c)), V_SUB(V_MUL(a, c), V_MUL(b, d)),
                   QN_V_BOUNDED);
    t2 = QN_V(arg)(V_SUB(V_MUL(b, c), V_MUL(a, d)), V_ADD(V_MUL(a, c), V_MUL(b, d)),
                   QN_V_BOUNDED);
    if (ext)
        QN_V(store3)(out, 3, t2, t1, t0, V_NEXT(t2));
    else
        QN_V(store3)(out, 3, t0, t1, t2, V_NEXT(t0));
    QN_V_FIX_OUT(QN_EULER, out);
}

/* mirrors euler_quat and quat_of_euler: q = qi(t0) qj(t1) qk(t2) as p = qi qj, then p qk,
 * with w >= 0; the angles come in the order of the extrinsic sequence when ext */
QN_VFN void QN_V(euler_to_quat_block)(const QN_REAL *in, QN_REAL *out, int i, int j, int k,
                                      int ext)
{
    const VR half = QN_VC(0.5);
    const int m = 3 - i - j, u = (k + 1) % 3, v = (k + 2) % 3;
    VR a0, a1, a2, ca, sa, cb, sb, cg, sg, p[4], r[4];
    VM neg;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load3)(in, 3, &a0, &a1, &a2);
    /* a non-finite angle: the single-value function's NaN */
    slow = M_BITS(M_AND(M_AND(V_LE(V_ABS(a0), QN_VC(QN_REAL_MAX)),
                              V_LE(V_ABS(a1), QN_VC(QN_REAL_MAX))),
                        V_LE(V_ABS(a2), QN_VC(QN_REAL_MAX)))) ^
           M_ALL_BITS;
    QN_V_FIX_IN(QN_S(euler_quat)(in + 3 * l, i, j, k, ext));
    QN_V(sincos)(V_MUL(ext ? a2 : a0, half), &sa, &ca);
    QN_V(sincos)(V_MUL(a1, half), &sb, &cb);
    QN_V(sincos)(V_MUL(ext ? a0 : a2, half), &sg, &cg);
    /* p = qi(t0) qj(t1): e_i e_j = +-e_m, + when (i, j, m) is cyclic */
    p[3] = V_MUL(ca, cb);
    p[i] = V_MUL(sa, cb);
    p[j] = V_MUL(ca, sb);
    p[m] = (j - i + 3) % 3 == 1 ? V_MUL(sa, sb) : QN_V_NEG(V_MUL(sa, sb));
    /* r = p qk(t2), with e_u e_k = -e_v and e_v e_k = e_u for the cyclic (k, u, v) */
    r[3] = V_SUB(V_MUL(p[3], cg), V_MUL(p[k], sg));
    r[k] = V_ADD(V_MUL(p[k], cg), V_MUL(p[3], sg));
    r[u] = V_ADD(V_MUL(p[u], cg), V_MUL(p[v], sg));
    r[v] = V_SUB(V_MUL(p[v], cg), V_MUL(p[u], sg));
    neg = V_LT(r[3], QN_VC(0));
    QN_V(store4)(out, V_NEG_IF(neg, r[0]), V_NEG_IF(neg, r[1]), V_NEG_IF(neg, r[2]),
                 V_NEG_IF(neg, r[3]));
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* yaw, pitch, roll: the intrinsic z-y-x (as qn_quat_to_ypr and qn_ypr_to_quat are) */
QN_VFN void QN_V(quat_to_ypr_block)(const QN_REAL *in, QN_REAL *out)
{
    QN_V(quat_to_euler_block)(in, out, 2, 1, 0, 0);
}

QN_VFN void QN_V(ypr_to_quat_block)(const QN_REAL *in, QN_REAL *out)
{
    QN_V(euler_to_quat_block)(in, out, 2, 1, 0, 0);
}

/* mirrors qn_ypr_to_dcm: C = R1(roll) R2(pitch) R3(yaw) */
QN_VFN void QN_V(ypr_to_dcm_block)(const QN_REAL *in, QN_REAL *out)
{
    VR yaw, pitch, roll, cy, sy, cp, sp, cr, sr, srsp, crsp, m[9];
    QN_DCM fix[QN_W];
    int slow, l;
    QN_V(load3)(in, 3, &yaw, &pitch, &roll);
    slow = M_BITS(M_AND(M_AND(V_LE(V_ABS(yaw), QN_VC(QN_REAL_MAX)),
                              V_LE(V_ABS(pitch), QN_VC(QN_REAL_MAX))),
                        V_LE(V_ABS(roll), QN_VC(QN_REAL_MAX)))) ^
           M_ALL_BITS;
    QN_V_FIX_IN(QN_S(qn_ypr_to_dcm)(QN_V_AT(QN_YPR, in)));
    QN_V(sincos)(yaw, &sy, &cy);
    QN_V(sincos)(pitch, &sp, &cp);
    QN_V(sincos)(roll, &sr, &cr);
    srsp = V_MUL(sr, sp);
    crsp = V_MUL(cr, sp);
    m[0] = V_MUL(cp, cy);
    m[1] = V_MUL(cp, sy);
    m[2] = QN_V_NEG(sp);
    m[3] = V_SUB(V_MUL(srsp, cy), V_MUL(cr, sy));
    m[4] = V_ADD(V_MUL(srsp, sy), V_MUL(cr, cy));
    m[5] = V_MUL(sr, cp);
    m[6] = V_ADD(V_MUL(crsp, cy), V_MUL(sr, sy));
    m[7] = V_SUB(V_MUL(crsp, sy), V_MUL(sr, cy));
    m[8] = V_MUL(cr, cp);
    QN_V(store9)(out, m);
    QN_V_FIX_OUT(QN_DCM, out);
}

/* mirrors qn_dcm_to_ypr; the exact lock (C00 = C01 = 0) and invalid matrices go to it.
 * Its two branches for roll differ only in signs, taken here by the mask of C02 > 0:
 * x + (-y) is x - y and (-x) y is -(x y), exactly. */
QN_VFN void QN_V(dcm_to_ypr_block)(const QN_REAL *in, QN_REAL *out)
{
    VR m00, m01, m02, m10, m11, m12, m20, m21, m22, re, im, yaw;
    VM pos, le;
    QN_YPR fix[QN_W];
    int slow, l;
    slow = QN_V(load_dcm)(in, &m00, &m01, &m02, &m10, &m11, &m12, &m20, &m21, &m22) |
           M_BITS(M_AND(V_EQ(m00, QN_VC(0)), V_EQ(m01, QN_VC(0))));
    QN_V_FIX_IN(QN_S(qn_dcm_to_ypr)(QN_V_AT(QN_DCM, in)));
    yaw = QN_V(arg)(m01, m00, 0);
    /* C02 <= 0: re = C11 + C20, im = C10 - C21, roll = arg(re C01 + im C00, re C00 - im C01);
     * else re = C11 - C20, im = -(C10 + C21), roll = arg(im C00 - re C01, re C00 + im C01) */
    pos = V_GT(m02, QN_VC(0));
    le = V_LE(m02, QN_VC(0));
    re = V_ADD(m11, V_NEG_IF(pos, m20));
    im = V_NEG_IF(pos, V_ADD(m10, V_NEG_IF(le, m21)));
    QN_V(store3)(out, 3, yaw,
                 QN_V(atan2_known)(QN_V_NEG(m02),
                                   V_SQRT(V_ADD(V_MUL(m00, m00), V_MUL(m01, m01))),
                                   QN_V_X_POSITIVE),
                 QN_V(arg)(V_ADD(V_MUL(im, m00), V_NEG_IF(pos, V_MUL(re, m01))),
                           V_ADD(V_MUL(re, m00), V_NEG_IF(le, V_MUL(im, m01))), 0),
                 V_NEXT(yaw));
    QN_V_FIX_OUT(QN_YPR, out);
}

QN_V_DRIVER1(quat_to_ypr_n, QN_V(quat_to_ypr_block), 4, 3)
QN_V_DRIVER1(ypr_to_quat_n, QN_V(ypr_to_quat_block), 3, 4)
QN_V_DRIVER1(ypr_to_dcm_n, QN_V(ypr_to_dcm_block), 3, 9)
QN_V_DRIVER1(dcm_to_ypr_n, QN_V(dcm_to_ypr_block), 9, 3)

/* The Euler kernels over n elements for the intrinsic axes i-j-k, inlined with constant
 * axes, and the entry that picks one of the 12 axis triples (the caller has checked them:
 * qn_seq_intrinsic), in QN_V_DRIVER1's loop with the axes passed on */
#define QN_V_DRIVER_AXES(NAME, BLOCK, NI_, NO_)                                               \
    QN_VFN void QN_V(NAME##_axes)(const QN_REAL *in, QN_REAL *out, size_t n, int i, int j,     \
                                  int k, int ext)                                              \
    {                                                                                          \
        enum { NI = NI_, NO = NO_ };                                                           \
        QN_REAL tin[QN_W * NI], tout[QN_W * NO];                                               \
        size_t e, l;                                                                           \
        for (e = 0; e < n; e += QN_W) {                                                        \
            const int tail = e + QN_W > n;                                                     \
            if (tail)                                                                          \
                for (l = 0; l < QN_W; l++)                                                     \
                    QN_V_TAIL_N(in, tin, e, n, l, NI);                                         \
            BLOCK(tail ? tin : in + e * NI, tail ? tout : out + e * NO, i, j, k, ext);         \
            if (tail)                                                                          \
                QN_V(copy_out)(out + e * NO, tout, (n - e) * NO);                              \
        }                                                                                      \
    }                                                                                          \
    QN_VENTRY void QN_V(NAME)(const QN_REAL *in, int i, int j, int k, int ext, QN_REAL *out,   \
                              size_t n)                                                        \
    {                                                                                          \
        switch (9 * i + 3 * j + k) {                                                           \
            QN_V_AXES(NAME, 0, 1, 0)                                                           \
            QN_V_AXES(NAME, 0, 2, 0)                                                           \
            QN_V_AXES(NAME, 1, 0, 1)                                                           \
            QN_V_AXES(NAME, 1, 2, 1)                                                           \
            QN_V_AXES(NAME, 2, 0, 2)                                                           \
            QN_V_AXES(NAME, 2, 1, 2)                                                           \
            QN_V_AXES(NAME, 0, 1, 2)                                                           \
            QN_V_AXES(NAME, 0, 2, 1)                                                           \
            QN_V_AXES(NAME, 1, 0, 2)                                                           \
            QN_V_AXES(NAME, 1, 2, 0)                                                           \
            QN_V_AXES(NAME, 2, 0, 1)                                                           \
            QN_V_AXES(NAME, 2, 1, 0)                                                           \
        default:                                                                               \
            break;                                                                             \
        }                                                                                      \
    }
#define QN_V_AXES(NAME, i, j, k)                                                               \
    case 9 * i + 3 * j + k:                                                                    \
        QN_V(NAME##_axes)(in, out, n, i, j, k, ext);                                           \
        break;

QN_V_DRIVER_AXES(quat_to_euler_n, QN_V(quat_to_euler_block), 4, 3)
QN_V_DRIVER_AXES(euler_to_quat_n, QN_V(euler_to_quat_block), 3, 4)
