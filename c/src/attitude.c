/*
 * attitude.c — the AN002 conversions in double and in float.
 *
 * The formulas are written once, in attitude_impl.h, and instantiated here for
 * each precision (no allocation, no global state; only <math.h> and <float.h>).
 */
#include "quatnav.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

#define QN_PI_LITERAL 3.14159265358979323846264338327950288

int qn_euler_seq_parse(const char *name, qn_euler_seq *seq)
{
    qn_euler_seq s;
    int n, upper = 0, lower = 0;
    if (name == 0)
        return 0;
    for (n = 0; n < 3; n++) {
        char ch = name[n];
        if (ch >= 'x' && ch <= 'z') {
            s.axis[n] = ch - 'x';
            lower++;
        } else if (ch >= 'X' && ch <= 'Z') {
            s.axis[n] = ch - 'X';
            upper++;
        } else {
            return 0; /* also the end of a shorter string */
        }
    }
    if (name[3] != '\0' || (upper != 3 && lower != 3) || s.axis[1] == s.axis[0] ||
        s.axis[2] == s.axis[1])
        return 0;
    s.extrinsic = lower == 3;
    *seq = s;
    return 1;
}

/* The intrinsic axes equivalent to seq in ax[0..2] (an extrinsic a0-a1-a2 is the
 * intrinsic a2-a1-a0 with the angles reversed); 0 for an invalid seq. */
static int qn_seq_intrinsic(qn_euler_seq seq, int ax[3])
{
    const int *a = seq.axis;
    int n;
    for (n = 0; n < 3; n++)
        if (a[n] < 0 || a[n] > 2)
            return 0;
    if (a[1] == a[0] || a[2] == a[1] || (seq.extrinsic != 0 && seq.extrinsic != 1))
        return 0;
    ax[0] = a[seq.extrinsic ? 2 : 0];
    ax[1] = a[1];
    ax[2] = a[seq.extrinsic ? 0 : 2];
    return 1;
}

/* Vector code for the batch functions (batch_impl.h): AVX-512 or AVX2+FMA on
 * x86-64 with GCC or Clang, chosen at run time by the CPU's features; NEON on
 * AArch64. Define QN_NO_SIMD to build the portable loops only. */
#if !defined(QN_NO_SIMD) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define QN_SIMD_AVX2
#include <immintrin.h>
static int qn_have_avx2(void)
{
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
/* and AVX-512 (F, DQ) where the CPU has it; QN_NO_AVX512 leaves it out */
#ifndef QN_NO_AVX512
#define QN_SIMD_AVX512
static int qn_have_avx512(void)
{
    return qn_have_avx2() && __builtin_cpu_supports("avx512f") &&
           __builtin_cpu_supports("avx512dq");
}
#endif
#elif !defined(QN_NO_SIMD) && defined(__aarch64__) && defined(__ARM_NEON)
#define QN_SIMD_NEON
#include <arm_neon.h>
#endif

/* the batch code reads arrays of the value types as packed reals */
#define QN_PACKED(T, R, n) (sizeof(T) == (n) * sizeof(R))
typedef char qn_value_types_are_packed
    [QN_PACKED(qn_quat, double, 4) && QN_PACKED(qn_quatf, float, 4) &&
             QN_PACKED(qn_vec3, double, 3) && QN_PACKED(qn_vec3f, float, 3) &&
             QN_PACKED(qn_ypr, double, 3) && QN_PACKED(qn_yprf, float, 3) &&
             QN_PACKED(qn_dcm, double, 9) && QN_PACKED(qn_dcmf, float, 9)
         ? 1
         : -1];
#undef QN_PACKED

/* double */
#define QN_REAL double
#define QN_IS_FLOAT 0
#define QN_S(name) name
#define QN_M(fn) fn
#define QN_REAL_MAX DBL_MAX
#define QN_REAL_MIN DBL_MIN
#define QN_EPSILON DBL_EPSILON
/* squared norms kept here so that products of two of them stay normal */
#define QN_NORM2_LO 1e-140
#define QN_NORM2_HI 1e140
#include "attitude_impl.h"
#include "operations_impl.h"
#include "kinematics_impl.h"
#include "batch_impl.h"
#undef QN_REAL
#undef QN_IS_FLOAT
#undef QN_S
#undef QN_M
#undef QN_REAL_MAX
#undef QN_REAL_MIN
#undef QN_EPSILON
#undef QN_NORM2_LO
#undef QN_NORM2_HI

/* float */
#define QN_REAL float
#define QN_IS_FLOAT 1
#define QN_S(name) name##f
#define QN_M(fn) fn##f
#define QN_REAL_MAX FLT_MAX
#define QN_REAL_MIN FLT_MIN
#define QN_EPSILON FLT_EPSILON
#define QN_NORM2_LO 1e-15f
#define QN_NORM2_HI 1e15f
#include "attitude_impl.h"
#include "operations_impl.h"
#include "kinematics_impl.h"
#include "batch_impl.h"

const char *qn_batch_isa(void)
{
#if defined(QN_SIMD_AVX512)
    return qn_have_avx512() ? "avx512" : qn_have_avx2() ? "avx2+fma" : "scalar";
#elif defined(QN_SIMD_AVX2)
    return qn_have_avx2() ? "avx2+fma" : "scalar";
#elif defined(QN_SIMD_NEON)
    return "neon";
#else
    return "scalar";
#endif
}
