/*
 * dispatch.h — which vector backends the build has and which of them the CPU
 * runs: AVX-512 or AVX2+FMA on x86-64 with GCC or Clang, chosen at run time by
 * the CPU's features (QN_SIMD_AVX512, QN_SIMD_AVX2, qn_have_*()); NEON on
 * AArch64 (QN_SIMD_NEON). Define QN_NO_SIMD to build the portable loops only,
 * QN_NO_AVX512 to leave AVX-512 out. Included once by c/src/attitude/attitude.c,
 * before the batch functions (c/src/attitude/batch.h). Not a public header.
 */
#if !defined(QN_NO_SIMD) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define QN_SIMD_AVX2
#include <immintrin.h>
static int qn_have_fma(void)
{
    return __builtin_cpu_supports("fma");
}
static int qn_have_avx2(void)
{
    return __builtin_cpu_supports("avx2") && qn_have_fma();
}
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
