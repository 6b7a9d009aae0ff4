/*
 * scalar.h — the one-lane backend: the vector operations of elementary.h on a
 * single QN_REAL (masks are ints, lane 0 as bit 0), for the precision being
 * instantiated. It gives the single-value formulas of c/src/attitude/ their
 * atan2, sin and cos: QN_S(atan2_1), QN_S(arg_1), QN_S(sincos_1). An FMA
 * rounds once, as a hardware FMA lane does, so that each of these returns the
 * bits of every vector backend's lane for the same input. Plain C99, for every
 * target. Not a public header.
 *
 * The FMA is C99's fma() where the compiler makes it the instruction
 * (FP_FAST_FMA, FP_FAST_FMAF: AArch64, or x86-64 built for FMA); elsewhere
 * soft_fma.h's, in integers, as C libraries' fma() is not always rounded once
 * (MinGW-w64's is not). That is a score of calls in each atan2; so with
 * QN_ONE_LANE_FMA defined (x86-64 with GCC or Clang, c/src/attitude/common.h)
 * the functions are compiled a second time for FMA hardware, as
 * QN_S(atan2_1fma) etc., where fma() is one instruction; the same bits, for
 * common.h to call when the CPU has FMA.
 */

#ifdef QN_ONE_LANE_FMA
#define QN_V(name) QN_S(name##_1fma)
#define QN_VFN static __attribute__((target("fma")))
#else
#define QN_V(name) QN_S(name##_1)
#define QN_VFN static inline
#endif
#if defined(QN_ONE_LANE_FMA) || (QN_IS_FLOAT ? defined(FP_FAST_FMAF) : defined(FP_FAST_FMA))
#define QN_FMA QN_M(fma)
#else
#include "soft_fma.h"
#define QN_FMA QN_S(qn_soft_fma)
#endif
#define QN_W 1
#define VR QN_REAL
#define VM int

#define V_SET(c) ((QN_REAL)(c))
#define V_LOADU(p) (*(p))
#define V_STOREU(p, v) (*(p) = (v))
#define V_ADD(a, b) ((a) + (b))
#define V_SUB(a, b) ((a) - (b))
#define V_MUL(a, b) ((a) * (b))
#define V_DIV(a, b) ((a) / (b))
#define V_SQRT(a) QN_M(sqrt)(a)
#define V_FMA(a, b, c) QN_FMA(a, b, c)     /* a b + c, rounded once */
#define V_FNMA(a, b, c) QN_FMA(-(a), b, c) /* c - a b, rounded once */
#define V_FMS(a, b, c) QN_FMA(a, b, -(c))  /* a b - c, rounded once */
#define V_ROUND(a) QN_M(nearbyint)(a)         /* to nearest, ties to even */
#define V_FLOOR(a) QN_M(floor)(a)
#define V_MIN(a, b) ((a) < (b) ? (a) : (b)) /* b if either is NaN, as x86's min */
#define V_MAX(a, b) ((a) > (b) ? (a) : (b))
#define V_ABS(a) QN_M(fabs)(a)
#define V_COPYSIGN(mag, s) QN_M(copysign)(mag, s)
#define V_NEG_IF(m, a) ((m) ? -(a) : (a))
#define V_SIGNMASK(a) (signbit(a) != 0)
#define V_EQ(a, b) ((a) == (b))
#define V_LT(a, b) ((a) < (b))
#define V_LE(a, b) ((a) <= (b))
#define V_GT(a, b) ((a) > (b))
#define V_GE(a, b) ((a) >= (b))
#define V_SEL(m, a, b) ((m) ? (a) : (b))
#define V_MASKED(m, a) ((m) ? (a) : (QN_REAL)0)
#define M_AND(a, b) ((a) & (b))
#define M_OR(a, b) ((a) | (b))
#define M_XOR(a, b) ((a) ^ (b))
#define M_BITS(m) (m)
#define M_ALL_BITS 1

#include "elementary.h"
#include "end.h"
#undef QN_FMA
