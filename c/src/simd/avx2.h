/*
 * avx2.h — the AVX2+FMA backend (x86-64, GCC or Clang): the vector operations
 * of elementary.h and kernels.h for the precision being instantiated, 4
 * doubles or 8 floats in a __m256d / __m256, and the structure loads and
 * stores. Included by c/src/attitude/batch.h, which calls these kernels
 * only when the CPU has AVX2 and FMA; each function carries the target
 * attribute, so the rest of the core stays baseline x86-64. Not a public header.
 */

#define QN_V(name) QN_S(name##_avx2)
/* helpers are inlined into the kernels (always: vector arguments in registers); the
 * drivers are the entry points, called from code without the target */
#define QN_VFN static inline __attribute__((target("avx2,fma"), always_inline))
#define QN_VENTRY static __attribute__((target("avx2,fma")))

#if QN_IS_FLOAT
#define QN_W 8
#define VR __m256
#define VM __m256
#define QN_VP(fn) _mm256_##fn##_ps
#define QN_VI(fn) _mm256_##fn##_epi32
#define QN_VCAST_I _mm256_castps_si256
#define QN_VCAST_R _mm256_castsi256_ps
#define V_SET _mm256_set1_ps
#define M_BITS _mm256_movemask_ps
#else
#define QN_W 4
#define VR __m256d
#define VM __m256d
#define QN_VP(fn) _mm256_##fn##_pd
#define QN_VI(fn) _mm256_##fn##_epi64
#define QN_VCAST_I _mm256_castpd_si256
#define QN_VCAST_R _mm256_castsi256_pd
#define V_SET(c) _mm256_set1_pd(c)
#define M_BITS _mm256_movemask_pd
#endif

#include "x86.h" /* the operations every x86 backend spells alike */
#define V_ROUND(a) QN_VP(round)(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)
#define V_FLOOR(a) QN_VP(floor)(a)
#define QN_VSIGN V_SET(-(QN_REAL)0)
#define V_ABS(a) QN_VP(andnot)(QN_VSIGN, a)
#define V_COPYSIGN(mag, s) QN_VP(or)(V_ABS(mag), QN_VP(and)(QN_VSIGN, s))
#define V_NEG_IF(m, a) QN_VP(xor)(a, QN_VP(and)(m, QN_VSIGN)) /* -a where m */
#define V_EQ(a, b) QN_VP(cmp)(a, b, _CMP_EQ_OQ)
#define V_LT(a, b) QN_VP(cmp)(a, b, _CMP_LT_OQ)
#define V_LE(a, b) QN_VP(cmp)(a, b, _CMP_LE_OQ)
#define V_GT(a, b) QN_VP(cmp)(a, b, _CMP_GT_OQ)
#define V_GE(a, b) QN_VP(cmp)(a, b, _CMP_GE_OQ)
/* signbit(a) as a mask: the integer lanes below zero */
#define V_SIGNMASK(a) QN_VCAST_R(QN_VI(cmpgt)(_mm256_setzero_si256(), QN_VCAST_I(a)))
/* m ? a : b by three one-cycle logic operations rather than blendv (whole-lane masks) */
#define V_SEL(m, a, b) QN_VP(or)(QN_VP(and)(m, a), QN_VP(andnot)(m, b))
#define V_MASKED(m, a) QN_VP(and)(m, a)        /* m ? a : 0 */
#define M_AND(a, b) QN_VP(and)(a, b)
#define M_OR(a, b) QN_VP(or)(a, b)
#define M_XOR(a, b) QN_VP(xor)(a, b)

/* Structures in memory (AoS) to one vector per component (SoA) and back: W
 * elements of 4 components (quaternions), or of 3 components every s reals
 * (vectors: s = 3; a row of a DCM: s = 9). V_STORE3 writes the fourth lane d
 * after each element's three components, except after the last: d carries
 * the value that belongs there (the next row's first entry, the next
 * element's), so that every store but the last is one full-width store. */
#if QN_IS_FLOAT

/* element i of 8 in the 128-bit lane i / 4 of r[i % 4]: a 4x4 transpose per lane */
QN_VFN void QN_V(transpose4)(__m256 r0, __m256 r1, __m256 r2, __m256 r3, __m256 *a, __m256 *b,
                             __m256 *c, __m256 *d)
{
    __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
    __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
    *a = _mm256_shuffle_ps(t0, t2, 0x44);
    *b = _mm256_shuffle_ps(t0, t2, 0xEE);
    *c = _mm256_shuffle_ps(t1, t3, 0x44);
    *d = _mm256_shuffle_ps(t1, t3, 0xEE);
}

#define QN_V_PAIR(p, s, i)                                                                     \
    _mm256_set_m128(_mm_loadu_ps((p) + ((i) + 4) * (s)), _mm_loadu_ps((p) + (i) * (s)))

QN_VFN void QN_V(load4)(const float *p, __m256 *a, __m256 *b, __m256 *c, __m256 *d)
{
    QN_V(transpose4)(QN_V_PAIR(p, 4, 0), QN_V_PAIR(p, 4, 1), QN_V_PAIR(p, 4, 2),
                     QN_V_PAIR(p, 4, 3), a, b, c, d);
}

QN_VFN void QN_V(load3)(const float *p, size_t s, __m256 *a, __m256 *b, __m256 *c)
{
    __m256 junk;
    /* the last element's three floats without reading past them */
    __m128 last = _mm_maskload_ps(p + 7 * s, _mm_set_epi32(0, -1, -1, -1));
    QN_V(transpose4)(QN_V_PAIR(p, s, 0), QN_V_PAIR(p, s, 1), QN_V_PAIR(p, s, 2),
                     _mm256_set_m128(last, _mm_loadu_ps(p + 3 * s)), a, b, c, &junk);
}

/* (the 4x4 transpose per lane is its own inverse: r[i] holds elements i and i + 4) */
QN_VFN void QN_V(store4)(float *p, __m256 a, __m256 b, __m256 c, __m256 d)
{
    __m256 r[4];
    int i;
    QN_V(transpose4)(a, b, c, d, &r[0], &r[1], &r[2], &r[3]);
    for (i = 0; i < 4; i++) {
        _mm_storeu_ps(p + 4 * i, _mm256_castps256_ps128(r[i]));
        _mm_storeu_ps(p + 4 * (i + 4), _mm256_extractf128_ps(r[i], 1));
    }
}

QN_VFN void QN_V(store3)(float *p, size_t s, __m256 a, __m256 b, __m256 c, __m256 d)
{
    __m256 r[4];
    int i;
    QN_V(transpose4)(a, b, c, d, &r[0], &r[1], &r[2], &r[3]);
    for (i = 0; i < 4; i++)
        _mm_storeu_ps(p + i * s, _mm256_castps256_ps128(r[i]));
    for (i = 4; i < 7; i++)
        _mm_storeu_ps(p + i * s, _mm256_extractf128_ps(r[i - 4], 1));
    _mm_maskstore_ps(p + 7 * s, _mm_set_epi32(0, -1, -1, -1), _mm256_extractf128_ps(r[3], 1));
}

/* lane i of the result is lane i + 1 of a (the last lane: any) */
#define V_NEXT(a) _mm256_permutevar8x32_ps(a, _mm256_set_epi32(0, 7, 6, 5, 4, 3, 2, 1))
#undef QN_V_PAIR

#else /* double */

QN_VFN void QN_V(transpose4)(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d *a,
                             __m256d *b, __m256d *c, __m256d *d)
{
    __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    *a = _mm256_permute2f128_pd(t0, t2, 0x20);
    *b = _mm256_permute2f128_pd(t1, t3, 0x20);
    *c = _mm256_permute2f128_pd(t0, t2, 0x31);
    *d = _mm256_permute2f128_pd(t1, t3, 0x31);
}

QN_VFN void QN_V(load4)(const double *p, __m256d *a, __m256d *b, __m256d *c, __m256d *d)
{
    QN_V(transpose4)(_mm256_loadu_pd(p), _mm256_loadu_pd(p + 4), _mm256_loadu_pd(p + 8),
                     _mm256_loadu_pd(p + 12), a, b, c, d);
}

QN_VFN void QN_V(load3)(const double *p, size_t s, __m256d *a, __m256d *b, __m256d *c)
{
    __m256d junk;
    __m256d last = _mm256_maskload_pd(p + 3 * s, _mm256_set_epi64x(0, -1, -1, -1));
    QN_V(transpose4)(_mm256_loadu_pd(p), _mm256_loadu_pd(p + s), _mm256_loadu_pd(p + 2 * s), last,
                     a, b, c, &junk);
}

QN_VFN void QN_V(store4)(double *p, __m256d a, __m256d b, __m256d c, __m256d d)
{
    __m256d r0, r1, r2, r3;
    QN_V(transpose4)(a, b, c, d, &r0, &r1, &r2, &r3); /* a 4x4 transpose is its own inverse */
    _mm256_storeu_pd(p, r0);
    _mm256_storeu_pd(p + 4, r1);
    _mm256_storeu_pd(p + 8, r2);
    _mm256_storeu_pd(p + 12, r3);
}

QN_VFN void QN_V(store3)(double *p, size_t s, __m256d a, __m256d b, __m256d c, __m256d d)
{
    __m256d r0, r1, r2, r3;
    QN_V(transpose4)(a, b, c, d, &r0, &r1, &r2, &r3);
    _mm256_storeu_pd(p, r0);
    _mm256_storeu_pd(p + s, r1);
    _mm256_storeu_pd(p + 2 * s, r2);
    _mm256_maskstore_pd(p + 3 * s, _mm256_set_epi64x(0, -1, -1, -1), r3);
}

#define V_NEXT(a) _mm256_permute4x64_pd(a, 0x39)

#endif

#include "elementary.h"
#include "kernels.h"
#include "end.h"

#undef QN_VP
#undef QN_VI
#undef QN_VCAST_I
#undef QN_VCAST_R
#undef QN_VSIGN
