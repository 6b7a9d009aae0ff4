/*
 * end.h — the end of a backend: undefines the macros of elementary.h,
 * kernels.h and kernels_euler.h and the vector types and operations every
 * backend defines, so that the next backend or precision can define them anew.
 * Included last by each backend (scalar.h, avx2.h, avx512.h, neon.h). Not a
 * public header.
 */

/* elementary.h, kernels.h and kernels_vectors.h */
#undef QN_VC
#undef QN_V_PIO2_1
#undef QN_V_PIO2_2
#undef QN_V_PIO2_3
#undef QN_V_PIO2_4
#undef QN_V_TRIG_MAX
#undef QN_V_TINY
#undef QN_V_UNTINY
#undef QN_V_COUNT
#undef QN_V_PIO2_H
#undef QN_V_PIO2_T
#undef QN_V_CHEAD
#undef QN_V_CTAIL
#undef QN_V_ATAN_HALF_H
#undef QN_V_ATAN_HALF_T
#undef QN_V_ATAN_ONE_H
#undef QN_V_ATAN_ONE_T
#undef QN_V_X_POSITIVE
#undef QN_V_BOUNDED
#undef QN_V_OFF_RANGE
#undef QN_V_FIX_IN
#undef QN_V_FIX_OUT
#undef QN_V_AT
#undef QN_V_TAIL_N
#undef QN_V_IN
#undef QN_V_PAD
#undef QN_V_OUT
#undef QN_V_DRIVER1
#undef QN_V_DRIVER2
#undef QN_V_DRIVER12
#undef QN_V_DRIVER3
/* kernels_euler.h */
#undef QN_V_NEG
#undef QN_V_DRIVER_AXES
#undef QN_V_AXES
/* kernels_motion.h */
#undef QN_V_ZERO4
#undef QN_V_FINITE

/* the vector types and operations every backend defines, for the next backend or precision */
#undef QN_V
#undef QN_VENTRY
#undef QN_VFN
#undef QN_W
#undef VM
#undef VR
#undef M_ALL_BITS
#undef M_AND
#undef M_BITS
#undef M_OR
#undef M_XOR
#undef V_ABS
#undef V_ADD
#undef V_COPYSIGN
#undef V_DIV
#undef V_EQ
#undef V_FLOOR
#undef V_FMA
#undef V_FMS
#undef V_FNMA
#undef V_GE
#undef V_GT
#undef V_LE
#undef V_LOADU
#undef V_LT
#undef V_MASKED
#undef V_MAX
#undef V_MIN
#undef V_MUL
#undef V_NEG_IF
#undef V_NEXT
#undef V_ROUND
#undef V_SEL
#undef V_SET
#undef V_SIGNMASK
#undef V_SQRT
#undef V_STOREU
#undef V_SUB
