/*
 * avx512.h — the AVX-512 backend (F and DQ, x86-64, GCC or Clang): the vector
 * operations of elementary.h and kernels.h for the precision being
 * instantiated, 8 doubles or 16 floats in a __m512d / __m512, masks in mask
 * registers. Included by c/src/attitude/batch.h after avx2.h, whose structure
 * loads and stores of vectors and DCM rows it uses on each 256-bit half;
 * called only when the CPU has AVX-512F and DQ. Not a public header.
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
#include "x86.h" /* the operations every x86 backend spells alike */
#define V_ROUND(a) QN_VP(roundscale)(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)
#define V_FLOOR(a) QN_VP(roundscale)(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)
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

/* lane i of the result is lane i + 1 of a (the last lane: any) */
#if QN_IS_FLOAT
#define V_NEXT(a)                                                                              \
    _mm512_permutexvar_ps(_mm512_set_epi32(0, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1), a)
#else
#define V_NEXT(a) _mm512_permutexvar_pd(_mm512_set_epi64(0, 7, 6, 5, 4, 3, 2, 1), a)
#endif

/* Quaternions to components and back in two steps of one-uop permutes: (a, b) of the
 * first QN_W / 2 elements and (c, d) by vpermt2 from two registers, then the halves of
 * the two sets by 128-bit blocks (a 4 x W transpose; 8 permutes, against 20 for the
 * AVX2 transposes on each half). QN_VLOAD_AB[l]: lane l of (a, b) in the pair of
 * input registers (element l % (W/2), component l / (W/2)); c, d: + 2. */
#if QN_IS_FLOAT
#define QN_VLOAD_AB                                                                            \
    _mm512_set_epi32(29, 25, 21, 17, 13, 9, 5, 1, 28, 24, 20, 16, 12, 8, 4, 0)
#define QN_VSTORE_Q0                                                                           \
    _mm512_set_epi32(27, 19, 11, 3, 26, 18, 10, 2, 25, 17, 9, 1, 24, 16, 8, 0)
#define QN_VBLOCKS(a, b, imm) _mm512_shuffle_f32x4(a, b, imm)
#else
#define QN_VLOAD_AB _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0)
#define QN_VSTORE_Q0 _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0)
#define QN_VBLOCKS(a, b, imm) _mm512_shuffle_f64x2(a, b, imm)
#endif
#define QN_VPERM2(a, idx, b) QN_VP(permutex2var)(a, idx, b)
#define QN_VPLUS(idx, k) QN_VI(add)(idx, QN_VI(set1)(k))

QN_VFN void QN_V(load4)(const QN_REAL *p, VR *a, VR *b, VR *c, VR *d)
{
    VR v0 = V_LOADU(p), v1 = V_LOADU(p + QN_W), v2 = V_LOADU(p + 2 * QN_W);
    VR v3 = V_LOADU(p + 3 * QN_W);
    VR t0 = QN_VPERM2(v0, QN_VLOAD_AB, v1), t1 = QN_VPERM2(v0, QN_VPLUS(QN_VLOAD_AB, 2), v1);
    VR t2 = QN_VPERM2(v2, QN_VLOAD_AB, v3), t3 = QN_VPERM2(v2, QN_VPLUS(QN_VLOAD_AB, 2), v3);
    *a = QN_VBLOCKS(t0, t2, 0x44), *b = QN_VBLOCKS(t0, t2, 0xEE);
    *c = QN_VBLOCKS(t1, t3, 0x44), *d = QN_VBLOCKS(t1, t3, 0xEE);
}

/* the inverse; QN_VSTORE_Q0[l]: lane l of the first output register in (a b | c d) of
 * the first half of the elements; the second register: + QN_W / 4 */
QN_VFN void QN_V(store4)(QN_REAL *p, VR a, VR b, VR c, VR d)
{
    VR t0 = QN_VBLOCKS(a, b, 0x44), t2 = QN_VBLOCKS(a, b, 0xEE);
    VR t1 = QN_VBLOCKS(c, d, 0x44), t3 = QN_VBLOCKS(c, d, 0xEE);
    V_STOREU(p, QN_VPERM2(t0, QN_VSTORE_Q0, t1));
    V_STOREU(p + QN_W, QN_VPERM2(t0, QN_VPLUS(QN_VSTORE_Q0, QN_W / 4), t1));
    V_STOREU(p + 2 * QN_W, QN_VPERM2(t2, QN_VSTORE_Q0, t3));
    V_STOREU(p + 3 * QN_W, QN_VPERM2(t2, QN_VPLUS(QN_VSTORE_Q0, QN_W / 4), t3));
}

/* Vectors and DCM rows: the AVX2 transposes on each half */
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

#include "elementary.h"
#include "kernels.h"
#include "end.h"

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
#undef QN_VLOAD_AB
#undef QN_VSTORE_Q0
#undef QN_VBLOCKS
#undef QN_VPERM2
#undef QN_VPLUS
#undef QN_VCMP
