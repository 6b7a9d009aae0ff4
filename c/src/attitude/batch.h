/*
 * batch.h — the batch functions of quatnav.h (qn_*_n), written once for both
 * precisions (included by attitude.c after the single-value functions). Each
 * runs the kernels of the vector backend the build and the CPU have
 * (c/src/simd/dispatch.h), and otherwise the single-value function over the
 * array: the same bits either way. Not a public header.
 */

#if defined(QN_SIMD_AVX512)
#include "../simd/avx2.h"
#include "../simd/avx512.h"
#define QN_BATCH_RUN(name, args)                                                               \
    if (qn_have_avx512()) {                                                                    \
        QN_S(name##_avx512) args;                                                              \
        return;                                                                                \
    }                                                                                          \
    if (qn_have_avx2()) {                                                                      \
        QN_S(name##_avx2) args;                                                                \
        return;                                                                                \
    }
#elif defined(QN_SIMD_AVX2)
#include "../simd/avx2.h"
#define QN_BATCH_RUN(name, args)                                                               \
    if (qn_have_avx2()) {                                                                      \
        QN_S(name##_avx2) args;                                                                \
        return;                                                                                \
    }
#elif defined(QN_SIMD_NEON)
#include "../simd/neon.h"
#define QN_BATCH_RUN(name, args)                                                               \
    {                                                                                          \
        QN_S(name##_neon) args;                                                                \
        return;                                                                                \
    }
#else
#define QN_BATCH_RUN(name, args)
#endif

/* the value types as the packed reals they are (checked in attitude.c) */
#define QN_IN(p) ((const QN_REAL *)(const void *)(p))
#define QN_OUT(p) ((QN_REAL *)(void *)(p))

#define QN_BATCH1(NAME, IN_T, OUT_T)                                                          \
    void QN_S(qn_##NAME##_n)(const IN_T *in, OUT_T *out, size_t n)                             \
    {                                                                                          \
        size_t i;                                                                              \
        QN_BATCH_RUN(NAME##_n, (QN_IN(in), QN_OUT(out), n))                                    \
        for (i = 0; i < n; i++)                                                                \
            out[i] = QN_S(qn_##NAME)(in[i]);                                                   \
    }
#define QN_BATCH2(NAME, A_T, B_T, OUT_T)                                                      \
    void QN_S(qn_##NAME##_n)(const A_T *a, const B_T *b, OUT_T *out, size_t n)                 \
    {                                                                                          \
        size_t i;                                                                              \
        QN_BATCH_RUN(NAME##_n, (QN_IN(a), QN_IN(b), QN_OUT(out), n))                           \
        for (i = 0; i < n; i++)                                                                \
            out[i] = QN_S(qn_##NAME)(a[i], b[i]);                                              \
    }
/* one input, two outputs: the members A and B of the single-value result (type RES_T) */
#define QN_BATCH1_2(NAME, IN_T, RES_T, OUT0_T, A, OUT1_T, B)                                   \
    void QN_S(qn_##NAME##_n)(const IN_T *in, OUT0_T *out0, OUT1_T *out1, size_t n)             \
    {                                                                                          \
        size_t i;                                                                              \
        QN_BATCH_RUN(NAME##_n, (QN_IN(in), QN_OUT(out0), QN_OUT(out1), n))                     \
        for (i = 0; i < n; i++) {                                                              \
            RES_T r_ = QN_S(qn_##NAME)(in[i]);                                                 \
            out0[i] = r_.A;                                                                    \
            out1[i] = r_.B;                                                                    \
        }                                                                                      \
    }
#define QN_BATCH3(NAME, A_T, B_T, C_T, OUT_T)                                                 \
    void QN_S(qn_##NAME##_n)(const A_T *a, const B_T *b, const C_T *c, OUT_T *out, size_t n)   \
    {                                                                                          \
        size_t i;                                                                              \
        QN_BATCH_RUN(NAME##_n, (QN_IN(a), QN_IN(b), QN_IN(c), QN_OUT(out), n))                 \
        for (i = 0; i < n; i++)                                                                \
            out[i] = QN_S(qn_##NAME)(a[i], b[i], c[i]);                                        \
    }

/* one input, one output, an Euler sequence: the kernels take its intrinsic axes (RUN is
 * QN_BATCH_RUN, or QN_NO_KERNELS for a function that has none) */
#define QN_NO_KERNELS(name, args)
#define QN_BATCH_SEQ(NAME, IN_T, OUT_T, NAN_OUT, RUN)                                         \
    void QN_S(qn_##NAME##_n)(const IN_T *in, qn_euler_seq seq, OUT_T *out, size_t n)           \
    {                                                                                          \
        size_t i;                                                                              \
        int ax[3];                                                                             \
        if (!qn_seq_intrinsic(seq, ax)) {                                                      \
            for (i = 0; i < n; i++)                                                            \
                out[i] = NAN_OUT;                                                              \
            return;                                                                            \
        }                                                                                      \
        RUN(NAME##_n, (QN_IN(in), ax[0], ax[1], ax[2], seq.extrinsic, QN_OUT(out), n))         \
        for (i = 0; i < n; i++)                                                                \
            out[i] = QN_S(qn_##NAME)(in[i], seq);                                              \
    }

QN_BATCH1(quat_to_ypr, QN_QUAT, QN_YPR)
QN_BATCH1(ypr_to_quat, QN_YPR, QN_QUAT)
QN_BATCH1(quat_to_dcm, QN_QUAT, QN_DCM)
QN_BATCH1(dcm_to_quat, QN_DCM, QN_QUAT)
QN_BATCH1(normalize, QN_QUAT, QN_QUAT)
QN_BATCH1(conjugate, QN_QUAT, QN_QUAT)
QN_BATCH1(ypr_to_dcm, QN_YPR, QN_DCM)
QN_BATCH1(dcm_to_ypr, QN_DCM, QN_YPR)
QN_BATCH_SEQ(quat_to_euler, QN_QUAT, QN_EULER, QN_S(nan_euler), QN_BATCH_RUN)
QN_BATCH_SEQ(euler_to_quat, QN_EULER, QN_QUAT, QN_S(nan_quat), QN_BATCH_RUN)
QN_BATCH_SEQ(dcm_to_euler, QN_DCM, QN_EULER, QN_S(nan_euler), QN_NO_KERNELS)
QN_BATCH_SEQ(euler_to_dcm, QN_EULER, QN_DCM, QN_S(nan_dcm)(), QN_NO_KERNELS)
QN_BATCH2(multiply, QN_QUAT, QN_QUAT, QN_QUAT)
QN_BATCH2(to_body, QN_QUAT, QN_VEC3, QN_VEC3)
QN_BATCH2(to_ref, QN_QUAT, QN_VEC3, QN_VEC3)
QN_BATCH2(axis_angle_to_quat, QN_VEC3, QN_REAL, QN_QUAT)
QN_BATCH1_2(quat_to_axis_angle, QN_QUAT, QN_AXIS_ANGLE, QN_VEC3, axis, QN_REAL, angle)
QN_BATCH1(rotvec_to_quat, QN_VEC3, QN_QUAT)
QN_BATCH1(quat_to_rotvec, QN_QUAT, QN_VEC3)
QN_BATCH1(quat_to_mrp, QN_QUAT, QN_VEC3)
QN_BATCH1(mrp_to_quat, QN_VEC3, QN_QUAT)
QN_BATCH1(quat_to_gibbs, QN_QUAT, QN_VEC3)
QN_BATCH1(gibbs_to_quat, QN_VEC3, QN_QUAT)
QN_BATCH3(propagate, QN_QUAT, QN_VEC3, QN_REAL, QN_QUAT)
QN_BATCH1(normalize_canonical, QN_QUAT, QN_QUAT)
QN_BATCH2(quat_rate, QN_QUAT, QN_VEC3, QN_QUAT)
QN_BATCH2(body_rate, QN_QUAT, QN_QUAT, QN_VEC3)
QN_BATCH2(angle_between, QN_QUAT, QN_QUAT, QN_REAL)
QN_BATCH3(slerp, QN_QUAT, QN_QUAT, QN_REAL, QN_QUAT)
QN_BATCH3(propagate_rk4, QN_QUAT, QN_VEC3, QN_REAL, QN_QUAT)

#undef QN_BATCH_RUN
#undef QN_IN
#undef QN_OUT
#undef QN_BATCH1
#undef QN_BATCH2
#undef QN_BATCH1_2
#undef QN_BATCH3
#undef QN_BATCH_SEQ
#undef QN_NO_KERNELS
