/*
 * kernels.h — the batch kernels and their drivers, written once in vector
 * operations (V_*, M_*: lanes of QN_REAL and masks over them) for every
 * instruction set and precision; avx2.h, avx512.h and neon.h define those
 * operations and include this file after elementary.h. The kernels of a family
 * of functions may have a file of their own, included at the end (after the
 * drivers): kernels_vectors.h. Not a public header.
 *
 * The kernels are the single-value formulas of c/src/attitude/ applied to
 * QN_W elements at once, operation for operation (each says which function it
 * mirrors), with the same atan2, sin and cos (elementary.h), so that each
 * element has the bits of the single-value function. An element that needs
 * what the fast path leaves out (the power-of-two rescaling of scale_norm2, an
 * invalid input, an exact gimbal lock, a zero vector) is computed by the
 * single-value function itself, so that those rules exist in one place.
 * Whether an element goes that way depends on its own input only: every
 * result is a function of its own input, whatever n, the element's place in
 * the array or the number of threads.
 */

/* The lanes in the bit mask `slow`, by the single-value function: FIX_IN before the vector
 * stores (an output may be its input), FIX_OUT after them. */
#define QN_V_FIX_IN(call)                                                                      \
    if (slow)                                                                                  \
        for (l = 0; l < QN_W; l++)                                                             \
            if (slow >> l & 1)                                                                 \
                fix[l] = call
#define QN_V_FIX_OUT(T_OUT, out)                                                               \
    if (slow)                                                                                  \
        for (l = 0; l < QN_W; l++)                                                             \
            if (slow >> l & 1)                                                                 \
                ((T_OUT *)(void *)(out))[l] = fix[l]
#define QN_V_AT(T, p) (((const T *)(const void *)(p))[l])

/* The lanes that scale_norm2 would rescale or reject: squared norm outside
 * [QN_NORM2_LO, QN_NORM2_HI], or NaN. */
#define QN_V_OFF_RANGE(n2)                                                                     \
    (M_BITS(M_AND(V_GE(n2, QN_VC(QN_NORM2_LO)), V_LE(n2, QN_VC(QN_NORM2_HI)))) ^ M_ALL_BITS)

/* ---- kernels: one block of QN_W elements, packed reals in and out ---------- */

/* a block of DCMs row by row (each row's fourth lane: the next row's first entry) */
QN_VFN void QN_V(store9)(QN_REAL *p, const VR m[9])
{
    QN_V(store3)(p, 9, m[0], m[1], m[2], m[3]);
    QN_V(store3)(p + 3, 9, m[3], m[4], m[5], m[6]);
    QN_V(store3)(p + 6, 9, m[6], m[7], m[8], V_NEXT(m[0]));
}

/* mirrors qn_quat_to_dcm (AN002 §3) */
QN_VFN void QN_V(quat_to_dcm_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR one = QN_VC(1);
    VR x, y, z, w, n2, s, xs, ys, zs, wx, wy, wz, xx, xy, xz, yy, yz, zz, m[9];
    QN_DCM fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    n2 = V_ADD(V_ADD(V_ADD(V_MUL(x, x), V_MUL(y, y)), V_MUL(z, z)), V_MUL(w, w));
    slow = QN_V_OFF_RANGE(n2);
    QN_V_FIX_IN(QN_S(qn_quat_to_dcm)(QN_V_AT(QN_QUAT, in)));
    s = V_DIV(QN_VC(2), n2);
    xs = V_MUL(x, s);
    ys = V_MUL(y, s);
    zs = V_MUL(z, s);
    wx = V_MUL(w, xs);
    wy = V_MUL(w, ys);
    wz = V_MUL(w, zs);
    xx = V_MUL(x, xs);
    xy = V_MUL(x, ys);
    xz = V_MUL(x, zs);
    yy = V_MUL(y, ys);
    yz = V_MUL(y, zs);
    zz = V_MUL(z, zs);
    m[0] = V_SUB(one, V_ADD(yy, zz));
    m[1] = V_ADD(xy, wz);
    m[2] = V_SUB(xz, wy);
    m[3] = V_SUB(xy, wz);
    m[4] = V_SUB(one, V_ADD(xx, zz));
    m[5] = V_ADD(yz, wx);
    m[6] = V_ADD(xz, wy);
    m[7] = V_SUB(yz, wx);
    m[8] = V_SUB(one, V_ADD(xx, yy));
    QN_V(store9)(out, m);
    QN_V_FIX_OUT(QN_DCM, out);
}

/* a block of DCMs, row by row; returns the lanes that dcm_valid rejects (det(C) not
 * positive and finite) as a bit mask */
QN_VFN int QN_V(load_dcm)(const QN_REAL *in, VR *m00, VR *m01, VR *m02, VR *m10, VR *m11,
                          VR *m12, VR *m20, VR *m21, VR *m22)
{
    VR det;
    QN_V(load3)(in, 9, m00, m01, m02);
    QN_V(load3)(in + 3, 9, m10, m11, m12);
    QN_V(load3)(in + 6, 9, m20, m21, m22);
    det = V_ADD(V_SUB(V_MUL(*m00, V_SUB(V_MUL(*m11, *m22), V_MUL(*m12, *m21))),
                      V_MUL(*m01, V_SUB(V_MUL(*m10, *m22), V_MUL(*m12, *m20)))),
                V_MUL(*m02, V_SUB(V_MUL(*m10, *m21), V_MUL(*m11, *m20))));
    return M_BITS(M_AND(V_GT(det, QN_VC(0)), V_LE(det, QN_VC(QN_REAL_MAX)))) ^ M_ALL_BITS;
}

/* mirrors qn_dcm_to_quat (largest pivot: Shepperd 1978, Markley 2008) and unit_positive */
QN_VFN void QN_V(dcm_to_quat_block)(const QN_REAL *in, QN_REAL *out)
{
    const VR one = QN_VC(1);
    VR m00, m01, m02, m10, m11, m12, m20, m21, m22, tr, d0, d1, d2, s0, s1, s2;
    VR tw, tx, ty, tz, best, vx, vy, vz, vw, k;
    VM more;
    QN_QUAT fix[QN_W];
    int slow, l;
    slow = QN_V(load_dcm)(in, &m00, &m01, &m02, &m10, &m11, &m12, &m20, &m21, &m22);
    QN_V_FIX_IN(QN_S(qn_dcm_to_quat)(QN_V_AT(QN_DCM, in)));
    tr = V_ADD(V_ADD(m00, m11), m22);
    d0 = V_SUB(m12, m21);
    d1 = V_SUB(m20, m02);
    d2 = V_SUB(m01, m10);
    s0 = V_ADD(m12, m21);
    s1 = V_ADD(m20, m02);
    s2 = V_ADD(m01, m10);
    tw = V_ADD(one, tr);
    tx = V_SUB(V_SUB(V_ADD(one, m00), m11), m22);
    ty = V_SUB(V_ADD(V_SUB(one, m00), m11), m22);
    tz = V_ADD(V_SUB(V_SUB(one, m00), m11), m22);
    /* the column of 4 q q^T of the largest of 4w^2, 4x^2, 4y^2, 4z^2 (first on ties) */
    best = tw;
    vx = d0, vy = d1, vz = d2, vw = tw;
    more = V_GT(tx, best);
    best = V_SEL(more, tx, best);
    vx = V_SEL(more, tx, vx), vy = V_SEL(more, s2, vy), vz = V_SEL(more, s1, vz);
    vw = V_SEL(more, d0, vw);
    more = V_GT(ty, best);
    best = V_SEL(more, ty, best);
    vx = V_SEL(more, s2, vx), vy = V_SEL(more, ty, vy), vz = V_SEL(more, s0, vz);
    vw = V_SEL(more, d1, vw);
    more = V_GT(tz, best);
    vx = V_SEL(more, s1, vx), vy = V_SEL(more, s0, vy), vz = V_SEL(more, tz, vz);
    vw = V_SEL(more, d2, vw);
    k = V_DIV(one, V_SQRT(V_ADD(V_ADD(V_ADD(V_MUL(vx, vx), V_MUL(vy, vy)), V_MUL(vz, vz)),
                                V_MUL(vw, vw))));
    k = V_NEG_IF(V_LT(vw, QN_VC(0)), k);
    QN_V(store4)(out, V_MUL(vx, k), V_MUL(vy, k), V_MUL(vz, k), V_MUL(vw, k));
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* q/|q| in each lane, as qn_normalize computes it where scale_norm2 leaves q as it is; the
 * lanes it would rescale or reject are returned as a bit mask (for the single-value
 * function) */
QN_VFN int QN_V(unit4)(VR *x, VR *y, VR *z, VR *w)
{
    VR n2 = V_ADD(V_ADD(V_ADD(V_MUL(*x, *x), V_MUL(*y, *y)), V_MUL(*z, *z)), V_MUL(*w, *w));
    VR k = V_DIV(QN_VC(1), V_SQRT(n2));
    *x = V_MUL(*x, k);
    *y = V_MUL(*y, k);
    *z = V_MUL(*z, k);
    *w = V_MUL(*w, k);
    return QN_V_OFF_RANGE(n2);
}

/* mirrors qn_normalize */
QN_VFN void QN_V(normalize_block)(const QN_REAL *in, QN_REAL *out)
{
    VR x, y, z, w;
    QN_QUAT fix[QN_W];
    int slow, l;
    QN_V(load4)(in, &x, &y, &z, &w);
    slow = QN_V(unit4)(&x, &y, &z, &w);
    QN_V_FIX_IN(QN_S(qn_normalize)(QN_V_AT(QN_QUAT, in)));
    QN_V(store4)(out, x, y, z, w);
    QN_V_FIX_OUT(QN_QUAT, out);
}

/* mirrors qn_conjugate: the sign of x, y, z flipped (of a NaN too) */
QN_VFN void QN_V(conjugate_block)(const QN_REAL *in, QN_REAL *out)
{
    const VM all = V_EQ(QN_VC(0), QN_VC(0));
    VR x, y, z, w;
    QN_V(load4)(in, &x, &y, &z, &w);
    QN_V(store4)(out, V_NEG_IF(all, x), V_NEG_IF(all, y), V_NEG_IF(all, z), w);
}

/* qn_multiply(p, q) on registers */
QN_VFN void QN_V(multiply4)(VR px, VR py, VR pz, VR pw, VR qx, VR qy, VR qz, VR qw, VR r[4])
{
    r[0] = V_ADD(V_ADD(V_MUL(qw, px), V_MUL(pw, qx)), V_SUB(V_MUL(qy, pz), V_MUL(qz, py)));
    r[1] = V_ADD(V_ADD(V_MUL(qw, py), V_MUL(pw, qy)), V_SUB(V_MUL(qz, px), V_MUL(qx, pz)));
    r[2] = V_ADD(V_ADD(V_MUL(qw, pz), V_MUL(pw, qz)), V_SUB(V_MUL(qx, py), V_MUL(qy, px)));
    r[3] = V_SUB(V_MUL(qw, pw), V_ADD(V_ADD(V_MUL(qx, px), V_MUL(qy, py)), V_MUL(qz, pz)));
}

/* mirrors qn_multiply */
QN_VFN void QN_V(multiply_block)(const QN_REAL *pin, const QN_REAL *qin, QN_REAL *out)
{
    VR px, py, pz, pw, qx, qy, qz, qw, r[4];
    QN_V(load4)(pin, &px, &py, &pz, &pw);
    QN_V(load4)(qin, &qx, &qy, &qz, &qw);
    QN_V(multiply4)(px, py, pz, pw, qx, qy, qz, qw, r);
    QN_V(store4)(out, r[0], r[1], r[2], r[3]);
}

/* mirrors rotate (c/src/attitude/operations.h): to_body (transpose = 1) and to_ref */
QN_VFN void QN_V(rotate_block)(const QN_REAL *qin, const QN_REAL *vin, QN_REAL *out, int transpose)
{
    VR a0, a1, a2, a3, vx, vy, vz, n2, s, tx, ty, tz, rx;
    QN_VEC3 fix[QN_W];
    int slow, l;
    QN_V(load4)(qin, &a0, &a1, &a2, &a3);
    QN_V(load3)(vin, 3, &vx, &vy, &vz);
    /* rescaling of q or of v (or a zero v, which comes back as it is), or invalid */
    n2 = V_ADD(V_ADD(V_ADD(V_MUL(a0, a0), V_MUL(a1, a1)), V_MUL(a2, a2)), V_MUL(a3, a3));
    slow = QN_V_OFF_RANGE(n2) |
           QN_V_OFF_RANGE(V_ADD(V_ADD(V_MUL(vx, vx), V_MUL(vy, vy)), V_MUL(vz, vz)));
    QN_V_FIX_IN(QN_S(rotate)(QN_V_AT(QN_QUAT, qin), QN_V_AT(QN_VEC3, vin), transpose));
    s = V_DIV(QN_VC(2), n2);
    if (transpose) { /* the transpose is the rotation of the conjugate */
        a0 = V_MUL(a0, QN_VC(-1));
        a1 = V_MUL(a1, QN_VC(-1));
        a2 = V_MUL(a2, QN_VC(-1));
    }
    tx = V_MUL(s, V_SUB(V_MUL(a1, vz), V_MUL(a2, vy)));
    ty = V_MUL(s, V_SUB(V_MUL(a2, vx), V_MUL(a0, vz)));
    tz = V_MUL(s, V_SUB(V_MUL(a0, vy), V_MUL(a1, vx)));
    rx = V_ADD(V_ADD(vx, V_MUL(a3, tx)), V_SUB(V_MUL(a1, tz), V_MUL(a2, ty)));
    QN_V(store3)(out, 3, rx, V_ADD(V_ADD(vy, V_MUL(a3, ty)), V_SUB(V_MUL(a2, tx), V_MUL(a0, tz))),
                 V_ADD(V_ADD(vz, V_MUL(a3, tz)), V_SUB(V_MUL(a0, ty), V_MUL(a1, tx))), V_NEXT(rx));
    QN_V_FIX_OUT(QN_VEC3, out);
}

/* ---- drivers: blocks of QN_W elements in place, the last, partial one through a buffer
 * padded with copies of its last element (so the tail runs the same code); one call of the
 * kernel, so that it is inlined once. Inputs and outputs of NA, NB, ... reals an element.
 * -------------------------------------------------------------------------------------- */

#define QN_V_TAIL_N(src, dst, i, n, k, N)                                                     \
    do {                                                                                       \
        size_t e_ = (i) + ((i) + (k) < (n) ? (k) : (n) - (i) - 1), j_;                          \
        for (j_ = 0; j_ < (size_t)(N); j_++)                                                   \
            (dst)[(k) * (N) + j_] = (src)[e_ * (N) + j_];                                       \
    } while (0)
/* the block of input x at element i: in place, or padded into tx */
#define QN_V_IN(x, tx, N) (tail ? tx : (x) + i * (N))
#define QN_V_PAD(x, tx, N)                                                                     \
    for (k = 0; k < QN_W; k++)                                                                 \
    QN_V_TAIL_N(x, tx, i, n, k, N)
#define QN_V_OUT(x, tx, N)                                                                     \
    if (tail)                                                                                  \
    QN_V(copy_out)((x) + i * (N), tx, (n - i) * (N))

QN_VFN void QN_V(copy_out)(QN_REAL *dst, const QN_REAL *src, size_t count)
{
    size_t j;
    for (j = 0; j < count; j++)
        dst[j] = src[j];
}

#define QN_V_DRIVER1(NAME, BLOCK, NA, NO)                                                     \
    QN_VENTRY void QN_V(NAME)(const QN_REAL *a, QN_REAL *out, size_t n)                        \
    {                                                                                          \
        QN_REAL ta[QN_W * (NA)], tout[QN_W * (NO)];                                            \
        size_t i, k;                                                                           \
        for (i = 0; i < n; i += QN_W) {                                                        \
            const int tail = i + QN_W > n;                                                     \
            if (tail)                                                                          \
                QN_V_PAD(a, ta, NA);                                                           \
            BLOCK(QN_V_IN(a, ta, NA), QN_V_IN(out, tout, NO));                                 \
            QN_V_OUT(out, tout, NO);                                                           \
        }                                                                                      \
    }

#define QN_V_DRIVER2(NAME, BLOCK, NA, NB, NO)                                                 \
    QN_VENTRY void QN_V(NAME)(const QN_REAL *a, const QN_REAL *b, QN_REAL *out, size_t n)      \
    {                                                                                          \
        QN_REAL ta[QN_W * (NA)], tb[QN_W * (NB)], tout[QN_W * (NO)];                           \
        size_t i, k;                                                                           \
        for (i = 0; i < n; i += QN_W) {                                                        \
            const int tail = i + QN_W > n;                                                     \
            if (tail) {                                                                        \
                QN_V_PAD(a, ta, NA);                                                           \
                QN_V_PAD(b, tb, NB);                                                           \
            }                                                                                  \
            BLOCK(QN_V_IN(a, ta, NA), QN_V_IN(b, tb, NB), QN_V_IN(out, tout, NO));             \
            QN_V_OUT(out, tout, NO);                                                           \
        }                                                                                      \
    }

/* one input, two outputs */
#define QN_V_DRIVER12(NAME, BLOCK, NA, NO, NP)                                                 \
    QN_VENTRY void QN_V(NAME)(const QN_REAL *a, QN_REAL *o, QN_REAL *p, size_t n)              \
    {                                                                                          \
        QN_REAL ta[QN_W * (NA)], to[QN_W * (NO)], tp[QN_W * (NP)];                             \
        size_t i, k;                                                                           \
        for (i = 0; i < n; i += QN_W) {                                                        \
            const int tail = i + QN_W > n;                                                     \
            if (tail)                                                                          \
                QN_V_PAD(a, ta, NA);                                                           \
            BLOCK(QN_V_IN(a, ta, NA), QN_V_IN(o, to, NO), QN_V_IN(p, tp, NP));                 \
            QN_V_OUT(o, to, NO);                                                               \
            QN_V_OUT(p, tp, NP);                                                               \
        }                                                                                      \
    }

#define QN_V_DRIVER3(NAME, BLOCK, NA, NB, NC, NO)                                              \
    QN_VENTRY void QN_V(NAME)(const QN_REAL *a, const QN_REAL *b, const QN_REAL *c,            \
                              QN_REAL *out, size_t n)                                          \
    {                                                                                          \
        QN_REAL ta[QN_W * (NA)], tb[QN_W * (NB)], tc[QN_W * (NC)], tout[QN_W * (NO)];          \
        size_t i, k;                                                                           \
        for (i = 0; i < n; i += QN_W) {                                                        \
            const int tail = i + QN_W > n;                                                     \
            if (tail) {                                                                        \
                QN_V_PAD(a, ta, NA);                                                           \
                QN_V_PAD(b, tb, NB);                                                           \
                QN_V_PAD(c, tc, NC);                                                           \
            }                                                                                  \
            BLOCK(QN_V_IN(a, ta, NA), QN_V_IN(b, tb, NB), QN_V_IN(c, tc, NC),                  \
                  QN_V_IN(out, tout, NO));                                                     \
            QN_V_OUT(out, tout, NO);                                                           \
        }                                                                                      \
    }

QN_V_DRIVER1(quat_to_dcm_n, QN_V(quat_to_dcm_block), 4, 9)
QN_V_DRIVER1(dcm_to_quat_n, QN_V(dcm_to_quat_block), 9, 4)
QN_V_DRIVER1(normalize_n, QN_V(normalize_block), 4, 4)
QN_V_DRIVER1(conjugate_n, QN_V(conjugate_block), 4, 4)

QN_VFN void QN_V(to_body_block)(const QN_REAL *q, const QN_REAL *v, QN_REAL *out)
{
    QN_V(rotate_block)(q, v, out, 1);
}

QN_VFN void QN_V(to_ref_block)(const QN_REAL *q, const QN_REAL *v, QN_REAL *out)
{
    QN_V(rotate_block)(q, v, out, 0);
}

QN_V_DRIVER2(multiply_n, QN_V(multiply_block), 4, 4, 4)
QN_V_DRIVER2(to_body_n, QN_V(to_body_block), 4, 3, 3)
QN_V_DRIVER2(to_ref_n, QN_V(to_ref_block), 4, 3, 3)

/* the families of kernels, after the drivers, which they use */
#include "kernels_vectors.h"
#include "kernels_euler.h"
#include "kernels_motion.h"
