/*
 * attitude.c — the attitude core's one compilation unit: the Euler-sequence
 * parser, the CPU dispatch of the vector backends, and the formulas of this
 * folder instantiated for double and for float (no allocation, no global
 * state; only <math.h> and <float.h>). Each formula is written once, over
 * QN_REAL; each precision includes the headers again with its own macros.
 */
#include "quatnav.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

#define QN_PI_LITERAL 3.14159265358979323846264338327950288

#include "euler_seq.h"
#include "../simd/dispatch.h"

/* the batch code reads arrays of the value types as packed reals */
#define QN_PACKED(T, R, n) (sizeof(T) == (n) * sizeof(R))
typedef char qn_value_types_are_packed
    [QN_PACKED(qn_quat, double, 4) && QN_PACKED(qn_quatf, float, 4) &&
             QN_PACKED(qn_vec3, double, 3) && QN_PACKED(qn_vec3f, float, 3) &&
             QN_PACKED(qn_ypr, double, 3) && QN_PACKED(qn_yprf, float, 3) &&
             QN_PACKED(qn_dcm, double, 9) && QN_PACKED(qn_dcmf, float, 9) &&
             QN_PACKED(qn_mat3, double, 9) && QN_PACKED(qn_mat3f, float, 9) &&
             QN_PACKED(qn_mat3x4, double, 12) && QN_PACKED(qn_mat3x4f, float, 12) &&
             QN_PACKED(qn_mat4x3, double, 12) && QN_PACKED(qn_mat4x3f, float, 12) &&
             QN_PACKED(qn_mat4, double, 16) && QN_PACKED(qn_mat4f, float, 16) &&
             QN_PACKED(qn_mat3x3x4, double, 36) && QN_PACKED(qn_mat3x3x4f, float, 36) &&
             QN_PACKED(qn_euler, double, 3) && QN_PACKED(qn_eulerf, float, 3)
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
#include "common.h"
#include "conversions.h"
#include "euler.h"
#include "operations.h"
#include "kinematics.h"
#include "so3.h"
#include "uncertainty.h"
#include "jacobians.h"
#include "batch.h"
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
#include "common.h"
#include "conversions.h"
#include "euler.h"
#include "operations.h"
#include "kinematics.h"
#include "so3.h"
#include "uncertainty.h"
#include "jacobians.h"
#include "batch.h"
