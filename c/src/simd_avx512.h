/*
 * simd_avx512.h — the vector operations of simd_impl.h for AVX-512 (F and DQ,
 * x86-64, GCC or Clang), for the precision being instantiated: 8 doubles or
 * 16 floats in a __m512d / __m512, masks in mask registers. Included by
 * batch_impl.h after simd_avx2.h, whose structure loads and stores it uses on
 * each 256-bit half; called only when the CPU has AVX-512F and DQ. Not a
 * public header.
 */

#define QN_V(name) QN_S(name##_avx512)
#define QN_VTARGET target("avx512f,avx512dq,avx2,fma")
#define QN_VFN static inline __attribute__((QN_VTARGET, always_inline))
#define QN_VENTRY static __attribute__((QN_VTARGET))

#if QN_IS_FLOAT
#define QN_W 16
#define VR __m512
#define VM __mmask16
#define QN_VH __m256
#define QN_VP(fn) _mm512_##fn##_ps
#define QN_VI(fn) _mm512_##fn##_epi32
#define QN_VCAST_I _mm512_castps_si512
#define QN_VCAST_R _mm512_castsi512_ps
#define QN_VSIGNBITS _mm512_set1_epi32((int)0x80000000u)
#define QN_VLO(v) _mm512_castps512_ps256(v)
#define QN_VHI(v) _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1))
#define QN_VJOIN(lo, hi)                                                                       \
    _mm512_castpd_ps(_mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_castps_pd(lo)),          \
                                        _mm256_castps_pd(hi), 1))
#define QN_VHALF(name) QN_S(name##_avx2)
#define QN_VCMP(a, b, op) _mm512_cmp_ps_mask(a, b, op)
#define V_SIGNMASK(a) _mm512_cmplt_epi32_mask(_mm512_castps_si512(a), _mm512_setzero_si512())
#else
#define QN_W 8
#define VR __m512d
#define VM __mmask8
#define QN_VH __m256d
#define QN_VP(fn) _mm512_##fn##_pd
#define QN_VI(fn) _mm512_##fn##_epi64
#define QN_VCAST_I _mm512_castpd_si512
#define QN_VCAST_R _mm512_castsi512_pd
#define QN_VSIGNBITS _mm512_set1_epi64((long long)0x8000000000000000ull)
#define QN_VLO(v) _mm512_castpd512_pd256(v)
#define QN_VHI(v) _mm512_extractf64x4_pd(v, 1)
#define QN_VJOIN(lo, hi) _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1)
#define QN_VHALF(name) QN_S(name##_avx2)
#define QN_VCMP(a, b, op) _mm512_cmp_pd_mask(a, b, op)
#define V_SIGNMASK(a) _mm512_cmplt_epi64_mask(_mm512_castpd_si512(a), _mm512_setzero_si512())
#endif
#define QN_VHW (QN_W / 2) /* elements in a half */

#define V_SET(c) QN_VP(set1)(c)
#define V_LOADU(p) QN_VP(loadu)(p)
#define V_STOREU(p, v) QN_VP(storeu)(p, v)
#define V_LOAD(p) QN_VP(load)(p) /* p aligned to the vector */
#define V_STREAM(p, v) QN_VP(stream)(p, v) /* non-temporal; p aligned to the vector */
#define V_STREAM_FENCE() _mm_sfence()
#define V_ADD(a, b) QN_VP(add)(a, b)
#define V_SUB(a, b) QN_VP(sub)(a, b)
#define V_MUL(a, b) QN_VP(mul)(a, b)
#define V_DIV(a, b) QN_VP(div)(a, b)
#define V_SQRT(a) QN_VP(sqrt)(a)
#define V_FMA(a, b, c) QN_VP(fmadd)(a, b, c)   /* a b + c, rounded once */
#define V_FNMA(a, b, c) QN_VP(fnmadd)(a, b, c) /* c - a b, rounded once */
#define V_FMS(a, b, c) QN_VP(fmsub)(a, b, c)   /* a b - c, rounded once */
#define V_ROUND(a) QN_VP(roundscale)(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)
#define V_FLOOR(a) QN_VP(roundscale)(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)
#define V_MIN(a, b) QN_VP(min)(a, b) /* b if either is NaN */
#define V_MAX(a, b) QN_VP(max)(a, b) /* b if either is NaN */
#define V_ABS(a) QN_VP(abs)(a)
#define V_COPYSIGN(mag, s)                                                                     \
    QN_VCAST_R(_mm512_or_si512(_mm512_andnot_si512(QN_VSIGNBITS, QN_VCAST_I(mag)),            \
                               _mm512_and_si512(QN_VSIGNBITS, QN_VCAST_I(s))))
#define V_NEG_IF(m, a) QN_VCAST_R(QN_VI(mask_xor)(QN_VCAST_I(a), m, QN_VCAST_I(a), QN_VSIGNBITS))
#define V_EQ(a, b) QN_VCMP(a, b, _CMP_EQ_OQ)
#define V_LT(a, b) QN_VCMP(a, b, _CMP_LT_OQ)
#define V_LE(a, b) QN_VCMP(a, b, _CMP_LE_OQ)
#define V_GT(a, b) QN_VCMP(a, b, _CMP_GT_OQ)
#define V_GE(a, b) QN_VCMP(a, b, _CMP_GE_OQ)
#define V_SEL(m, a, b) QN_VP(mask_blend)(m, b, a) /* m ? a : b */
#define V_MASKED(m, a) QN_VP(maskz_mov)(m, a)     /* m ? a : 0 */
#define M_AND(a, b) ((VM)((a) & (b)))
#define M_OR(a, b) ((VM)((a) | (b)))
#define M_XOR(a, b) ((VM)((a) ^ (b)))
#define M_BITS(m) ((int)(m))
#define M_ALL_BITS ((1 << QN_W) - 1)

/* lane i of the result is lane i + 1 of a (the last lane: any) */
#if QN_IS_FLOAT
#define V_NEXT(a)                                                                              \
    _mm512_permutexvar_ps(_mm512_set_epi32(0, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1), a)
#else
#define V_NEXT(a) _mm512_permutexvar_pd(_mm512_set_epi64(0, 7, 6, 5, 4, 3, 2, 1), a)
#endif

/* Structures to components and back: the AVX2 transposes on each half */
QN_VFN void QN_V(load4)(const QN_REAL *p, VR *a, VR *b, VR *c, VR *d)
{
    QN_VH a0, b0, c0, d0, a1, b1, c1, d1;
    QN_VHALF(load4)(p, &a0, &b0, &c0, &d0);
    QN_VHALF(load4)(p + 4 * QN_VHW, &a1, &b1, &c1, &d1);
    *a = QN_VJOIN(a0, a1), *b = QN_VJOIN(b0, b1), *c = QN_VJOIN(c0, c1), *d = QN_VJOIN(d0, d1);
}

QN_VFN void QN_V(store4)(QN_REAL *p, VR a, VR b, VR c, VR d)
{
    QN_VHALF(store4)(p, QN_VLO(a), QN_VLO(b), QN_VLO(c), QN_VLO(d));
    QN_VHALF(store4)(p + 4 * QN_VHW, QN_VHI(a), QN_VHI(b), QN_VHI(c), QN_VHI(d));
}

QN_VFN void QN_V(load3)(const QN_REAL *p, size_t s, VR *a, VR *b, VR *c)
{
    QN_VH a0, b0, c0, a1, b1, c1;
    QN_VHALF(load3)(p, s, &a0, &b0, &c0);
    QN_VHALF(load3)(p + QN_VHW * s, s, &a1, &b1, &c1);
    *a = QN_VJOIN(a0, a1), *b = QN_VJOIN(b0, b1), *c = QN_VJOIN(c0, c1);
}

QN_VFN void QN_V(store3)(QN_REAL *p, size_t s, VR a, VR b, VR c, VR d)
{
    QN_VHALF(store3)(p, s, QN_VLO(a), QN_VLO(b), QN_VLO(c), QN_VLO(d));
    QN_VHALF(store3)(p + QN_VHW * s, s, QN_VHI(a), QN_VHI(b), QN_VHI(c), QN_VHI(d));
}

#include "simd_impl.h"

#undef QN_VTARGET
#undef QN_VH
#undef QN_VP
#undef QN_VI
#undef QN_VCAST_I
#undef QN_VCAST_R
#undef QN_VSIGNBITS
#undef QN_VLO
#undef QN_VHI
#undef QN_VJOIN
#undef QN_VHALF
#undef QN_VHW
#undef QN_VCMP
