/*
 * neon.h — the AArch64 NEON backend: the vector operations of elementary.h
 * and kernels.h for the precision being instantiated, 2 doubles or 4 floats
 * in a q register. Included by c/src/attitude/batch.h on AArch64, where NEON
 * is always present. Tested under qemu-user by `make test-neon` where an
 * AArch64 cross compiler is installed. Not a public header.
 */

#define QN_V(name) QN_S(name##_neon)
/* helpers and kernels are always inlined, as on x86: so that constant arguments (the
 * Euler axes, atan2_known's flags) specialize them */
#define QN_VFN static inline __attribute__((always_inline))
#define QN_VENTRY static

#if QN_IS_FLOAT
#define QN_W 4
#define VR float32x4_t
#define VM uint32x4_t
#define QN_NV(fn) fn##q_f32
#define QN_NM(fn) fn##q_u32
#define QN_NBITS(v) vreinterpretq_u32_f32(v)
#define QN_NREAL(m) vreinterpretq_f32_u32(m)
#define QN_NSIGN vdupq_n_u32(0x80000000u)
#define V_SIGNMASK(a) vcltzq_s32(vreinterpretq_s32_f32(a))
#define V_SET(c) vdupq_n_f32(c)
#define QN_NONES vdupq_n_u32(~0u)
#else
#define QN_W 2
#define VR float64x2_t
#define VM uint64x2_t
#define QN_NV(fn) fn##q_f64
#define QN_NM(fn) fn##q_u64
#define QN_NBITS(v) vreinterpretq_u64_f64(v)
#define QN_NREAL(m) vreinterpretq_f64_u64(m)
#define QN_NSIGN vdupq_n_u64(0x8000000000000000u)
#define V_SIGNMASK(a) vcltzq_s64(vreinterpretq_s64_f64(a))
#define V_SET(c) vdupq_n_f64(c)
#define QN_NONES vdupq_n_u64(~(uint64_t)0)
#endif

#define V_LOADU(p) QN_NV(vld1)(p)
#define V_STOREU(p, v) QN_NV(vst1)(p, v)
#define V_ADD(a, b) QN_NV(vadd)(a, b)
#define V_SUB(a, b) QN_NV(vsub)(a, b)
#define V_MUL(a, b) QN_NV(vmul)(a, b)
#define V_DIV(a, b) QN_NV(vdiv)(a, b)
#define V_SQRT(a) QN_NV(vsqrt)(a)
#define V_FMA(a, b, c) QN_NV(vfma)(c, a, b)             /* a b + c, rounded once */
#define V_FNMA(a, b, c) QN_NV(vfms)(c, a, b)            /* c - a b, rounded once */
#define V_FMS(a, b, c) QN_NV(vneg)(QN_NV(vfms)(c, a, b)) /* a b - c, rounded once */
#define V_ROUND(a) QN_NV(vrndn)(a)
#define V_FLOOR(a) QN_NV(vrndm)(a)
#define V_MIN(a, b) QN_NV(vmin)(a, b) /* NaN if either is */
#define V_MAX(a, b) QN_NV(vmax)(a, b)
#define V_ABS(a) QN_NV(vabs)(a)
#define V_COPYSIGN(mag, s) QN_NV(vbsl)(QN_NSIGN, s, mag)
#define V_NEG_IF(m, a) QN_NREAL(QN_NM(veor)(QN_NBITS(a), QN_NM(vand)(m, QN_NSIGN)))
#define V_EQ(a, b) QN_NV(vceq)(a, b)
#define V_LT(a, b) QN_NV(vclt)(a, b)
#define V_LE(a, b) QN_NV(vcle)(a, b)
#define V_GT(a, b) QN_NV(vcgt)(a, b)
#define V_GE(a, b) QN_NV(vcge)(a, b)
#define V_SEL(m, a, b) QN_NV(vbsl)(m, a, b)
#define V_MASKED(m, a) QN_NREAL(QN_NM(vand)(m, QN_NBITS(a)))
#define M_AND(a, b) QN_NM(vand)(a, b)
#define M_OR(a, b) QN_NM(vorr)(a, b)
#define M_XOR(a, b) QN_NM(veor)(a, b)
#define M_ALL_BITS ((1 << QN_W) - 1)
#define V_NEXT(a) QN_NV(vext)(a, a, 1) /* unused by store3 here */

/* lane i of the mask as bit i */
QN_VFN int QN_V(bits)(VM m)
{
    QN_REAL t[QN_W];
    int i, b = 0;
    V_STOREU(t, V_MASKED(m, V_SET(1)));
    for (i = 0; i < QN_W; i++)
        b |= (t[i] != 0) << i;
    return b;
}
#define M_BITS(m) QN_V(bits)(m)

/* Quaternions by the de-interleaving loads and stores; vectors and DCM rows
 * (3 reals every s) through the lanes. */
QN_VFN void QN_V(load4)(const QN_REAL *p, VR *a, VR *b, VR *c, VR *d)
{
#if QN_IS_FLOAT
    float32x4x4_t v = vld4q_f32(p);
#else
    float64x2x4_t v = vld4q_f64(p);
#endif
    *a = v.val[0], *b = v.val[1], *c = v.val[2], *d = v.val[3];
}

QN_VFN void QN_V(store4)(QN_REAL *p, VR a, VR b, VR c, VR d)
{
#if QN_IS_FLOAT
    float32x4x4_t v;
    v.val[0] = a, v.val[1] = b, v.val[2] = c, v.val[3] = d;
    vst4q_f32(p, v);
#else
    float64x2x4_t v;
    v.val[0] = a, v.val[1] = b, v.val[2] = c, v.val[3] = d;
    vst4q_f64(p, v);
#endif
}

QN_VFN void QN_V(load3)(const QN_REAL *p, size_t s, VR *a, VR *b, VR *c)
{
    QN_REAL t[3][QN_W];
    int i;
    for (i = 0; i < QN_W; i++)
        t[0][i] = p[i * s], t[1][i] = p[i * s + 1], t[2][i] = p[i * s + 2];
    *a = V_LOADU(t[0]), *b = V_LOADU(t[1]), *c = V_LOADU(t[2]);
}

QN_VFN void QN_V(store3)(QN_REAL *p, size_t s, VR a, VR b, VR c, VR d)
{
    QN_REAL t[3][QN_W];
    int i;
    (void)d; /* lane stores need no fourth value */
    V_STOREU(t[0], a), V_STOREU(t[1], b), V_STOREU(t[2], c);
    for (i = 0; i < QN_W; i++)
        p[i * s] = t[0][i], p[i * s + 1] = t[1][i], p[i * s + 2] = t[2][i];
}

#include "elementary.h"
#include "kernels.h"
#include "end.h"

#undef QN_NV
#undef QN_NM
#undef QN_NBITS
#undef QN_NREAL
#undef QN_NSIGN
#undef QN_NONES
