/*
 * gufuncs.c — numpy generalized ufuncs over the C core (c/src), no math here.
 *
 * Every loop has the same shape: walk the outer dimension, load each operand's
 * core elements through its core strides into the core's value type, call the
 * core function, store the result. One macro per arity generates the loops for
 * float and double, as numpy-quaternion does for its ufuncs.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_22_API_VERSION
#define NO_IMPORT_ARRAY
#define PY_ARRAY_UNIQUE_SYMBOL quatnav_ARRAY_API
#include <numpy/arrayobject.h>
#include <numpy/ufuncobject.h>

#include <fenv.h>
#include <string.h>

#include "direct.h"
#include "module.h"
#include "quatnav.h"
#include "threads.h"

typedef double qn_real;
typedef float qn_realf;
typedef int qn_bool; /* a predicate's result, stored as numpy bool */
typedef int qn_boolf;

/* Element access: p plus a byte offset, read or written as T. numpy hands
 * gufunc loops aligned data. */
#define AT(T, p, off) (*(T *)((p) + (off)))

/* Load/store for each core value type; st points at the operand's core
 * strides (NCORE_x of them). S is the precision suffix ("" or f). */
#define NCORE_real 0
#define LOAD_real(S, T, p, st) ((void)(st), AT(T, p, 0))
#define STORE_real(T, p, st, v) ((void)(st), AT(T, p, 0) = (v))

#define NCORE_quat 1
#define LOAD_quat(S, T, p, st)                                                                 \
    ((qn_quat##S){AT(T, p, 0), AT(T, p, (st)[0]), AT(T, p, 2 * (st)[0]), AT(T, p, 3 * (st)[0])})
#define STORE_quat(T, p, st, v)                                                                \
    (AT(T, p, 0) = (v).x, AT(T, p, (st)[0]) = (v).y, AT(T, p, 2 * (st)[0]) = (v).z,           \
     AT(T, p, 3 * (st)[0]) = (v).w)

#define NCORE_vec3 1
#define LOAD_vec3(S, T, p, st) ((qn_vec3##S){AT(T, p, 0), AT(T, p, (st)[0]), AT(T, p, 2 * (st)[0])})
#define STORE_vec3(T, p, st, v)                                                                \
    (AT(T, p, 0) = (v).x, AT(T, p, (st)[0]) = (v).y, AT(T, p, 2 * (st)[0]) = (v).z)

#define NCORE_ypr 1
#define LOAD_ypr(S, T, p, st) ((qn_ypr##S){AT(T, p, 0), AT(T, p, (st)[0]), AT(T, p, 2 * (st)[0])})
#define STORE_ypr(T, p, st, v)                                                                 \
    (AT(T, p, 0) = (v).yaw, AT(T, p, (st)[0]) = (v).pitch, AT(T, p, 2 * (st)[0]) = (v).roll)

#define NCORE_bool 0
#define STORE_bool(T, p, st, v) ((void)(st), AT(npy_bool, p, 0) = (npy_bool)((v) != 0))

#define NCORE_euler 1
#define LOAD_euler(S, T, p, st)                                                                \
    ((qn_euler##S){AT(T, p, 0), AT(T, p, (st)[0]), AT(T, p, 2 * (st)[0])})
#define STORE_euler(T, p, st, v)                                                               \
    (AT(T, p, 0) = (v).first, AT(T, p, (st)[0]) = (v).second, AT(T, p, 2 * (st)[0]) = (v).third)

#define NCORE_dcm 2
#define DCM_AT(T, p, st, i, j) AT(T, p, (i) * (st)[0] + (j) * (st)[1])
#define LOAD_dcm(S, T, p, st)                                                                  \
    ((qn_dcm##S){{{DCM_AT(T, p, st, 0, 0), DCM_AT(T, p, st, 0, 1), DCM_AT(T, p, st, 0, 2)},     \
                  {DCM_AT(T, p, st, 1, 0), DCM_AT(T, p, st, 1, 1), DCM_AT(T, p, st, 1, 2)},     \
                  {DCM_AT(T, p, st, 2, 0), DCM_AT(T, p, st, 2, 1), DCM_AT(T, p, st, 2, 2)}}})
#define STORE_dcm(T, p, st, v)                                                                 \
    do {                                                                                       \
        int i_, j_;                                                                            \
        for (i_ = 0; i_ < 3; i_++)                                                             \
            for (j_ = 0; j_ < 3; j_++)                                                         \
                DCM_AT(T, p, st, i_, j_) = (v).m[i_][j_];                                      \
    } while (0)

/* a 3x3 matrix that is no rotation (a Jacobian, a covariance): the layout of a DCM */
#define NCORE_mat3 2
#define LOAD_mat3(S, T, p, st)                                                                 \
    ((qn_mat3##S){{{DCM_AT(T, p, st, 0, 0), DCM_AT(T, p, st, 0, 1), DCM_AT(T, p, st, 0, 2)},    \
                   {DCM_AT(T, p, st, 1, 0), DCM_AT(T, p, st, 1, 1), DCM_AT(T, p, st, 1, 2)},    \
                   {DCM_AT(T, p, st, 2, 0), DCM_AT(T, p, st, 2, 1), DCM_AT(T, p, st, 2, 2)}}})
#define STORE_mat3 STORE_dcm

/* the Jacobians' matrices (outputs only), named by shape (rows x columns), and the
 * DCM's (3,3,4) */
#define STORE_MAT(T, p, st, v, rows, cols)                                                     \
    do {                                                                                       \
        int i_, j_;                                                                            \
        for (i_ = 0; i_ < (rows); i_++)                                                        \
            for (j_ = 0; j_ < (cols); j_++)                                                    \
                DCM_AT(T, p, st, i_, j_) = (v).m[i_][j_];                                      \
    } while (0)
#define NCORE_mat3x4 2
#define STORE_mat3x4(T, p, st, v) STORE_MAT(T, p, st, v, 3, 4)
#define NCORE_mat4x3 2
#define STORE_mat4x3(T, p, st, v) STORE_MAT(T, p, st, v, 4, 3)
#define NCORE_mat4 2
#define STORE_mat4(T, p, st, v) STORE_MAT(T, p, st, v, 4, 4)
#define NCORE_mat3x3x4 3
#define T334_AT(T, p, st, i, j, k) AT(T, p, (i) * (st)[0] + (j) * (st)[1] + (k) * (st)[2])
#define STORE_mat3x3x4(T, p, st, v)                                                            \
    do {                                                                                       \
        int i_, j_, k_;                                                                        \
        for (i_ = 0; i_ < 3; i_++)                                                             \
            for (j_ = 0; j_ < 3; j_++)                                                         \
                for (k_ = 0; k_ < 4; k_++)                                                     \
                    T334_AT(T, p, st, i_, j_, k_) = (v).m[i_][j_][k_];                         \
    } while (0)

/* The core reports invalid input as NaN; the floating-point flags it raises on
 * the way (e.g. for a NaN input) would only make numpy warn about it again. So
 * each loop clears the flags numpy warns of that it raised itself, keeping those
 * raised before it. Testing the flags is cheap; saving and restoring them all
 * (fegetexceptflag, fesetexceptflag) costs more than a small call's whole loop. */
#define FP_WARNED (FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW | FE_UNDERFLOW)
#define BEGIN_LOOP const int fp_before_ = fetestexcept(FP_WARNED)
#define END_LOOP                                                                               \
    do {                                                                                       \
        const int fp_raised_ = fetestexcept(FP_WARNED) & ~fp_before_;                          \
        if (fp_raised_)                                                                        \
            feclearexcept(fp_raised_);                                                         \
    } while (0)

/* one input -> one output */
#define LOOP_1_1(NAME, FN, IN, OUT)                                                            \
    LOOP_1_1_T(NAME##_d, FN, , double, IN, OUT)                                                \
    LOOP_1_1_T(NAME##_f, FN##f, f, float, IN, OUT)
#define LOOP_1_1_T(NAME, FN, S, T, IN, OUT)                                                    \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        const npy_intp *core = steps + 2;                                                      \
        npy_intp i;                                                                            \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            qn_##OUT##S r = FN(LOAD_##IN(S, T, args[0] + i * steps[0], core));                 \
            STORE_##OUT(T, args[1] + i * steps[1], core + NCORE_##IN, r);                      \
        }                                                                                      \
        END_LOOP;                                                                              \
    }

/* two inputs -> one output */
#define LOOP_2_1(NAME, FN, IN0, IN1, OUT)                                                      \
    LOOP_2_1_T(NAME##_d, FN, , double, IN0, IN1, OUT)                                          \
    LOOP_2_1_T(NAME##_f, FN##f, f, float, IN0, IN1, OUT)
#define LOOP_2_1_T(NAME, FN, S, T, IN0, IN1, OUT)                                              \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        const npy_intp *core0 = steps + 3, *core1 = core0 + NCORE_##IN0;                       \
        const npy_intp *core2 = core1 + NCORE_##IN1;                                           \
        npy_intp i;                                                                            \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            qn_##OUT##S r = FN(LOAD_##IN0(S, T, args[0] + i * steps[0], core0),                \
                               LOAD_##IN1(S, T, args[1] + i * steps[1], core1));               \
            STORE_##OUT(T, args[2] + i * steps[2], core2, r);                                  \
        }                                                                                      \
        END_LOOP;                                                                              \
    }

/* two inputs -> two outputs: FN returns the struct PAIR of the two, fields F0 and F1 */
#define LOOP_2_2(NAME, FN, IN0, IN1, PAIR, OUT0, F0, OUT1, F1)                                \
    LOOP_2_2_T(NAME##_d, FN, , double, IN0, IN1, PAIR, OUT0, F0, OUT1, F1)                     \
    LOOP_2_2_T(NAME##_f, FN##f, f, float, IN0, IN1, PAIR, OUT0, F0, OUT1, F1)
#define LOOP_2_2_T(NAME, FN, S, T, IN0, IN1, PAIR, OUT0, F0, OUT1, F1)                         \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        const npy_intp *core0 = steps + 4, *core1 = core0 + NCORE_##IN0;                       \
        const npy_intp *core2 = core1 + NCORE_##IN1, *core3 = core2 + NCORE_##OUT0;            \
        npy_intp i;                                                                            \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            qn_##PAIR##S r = FN(LOAD_##IN0(S, T, args[0] + i * steps[0], core0),               \
                                LOAD_##IN1(S, T, args[1] + i * steps[1], core1));              \
            STORE_##OUT0(T, args[2] + i * steps[2], core2, r.F0);                              \
            STORE_##OUT1(T, args[3] + i * steps[3], core3, r.F1);                              \
        }                                                                                      \
        END_LOOP;                                                                              \
    }

/* Batch loops: the core's batch functions (qn_*_n, vector code inside) over
 * pieces of the outer dimension, on qn_parallel_for's threads. An operand that
 * is a packed array of its value type (NREAL_x reals an element, PACKED_x core
 * strides) is passed as it is; any other goes through a buffer of BATCH_BUF
 * elements by the load/store macros above. Each element's result depends on
 * its own input alone, so every layout and number of threads gives the same
 * bits. */
#define NREAL_quat 4
#define NREAL_vec3 3
#define NREAL_ypr 3
#define NREAL_dcm 9
#define NREAL_mat3 9
#define NREAL_euler 3
#define NREAL_real 1
#define PACKED_quat(T, st) ((st)[0] == (npy_intp)sizeof(T))
#define PACKED_vec3 PACKED_quat
#define PACKED_ypr PACKED_quat
#define PACKED_euler PACKED_quat
#define PACKED_dcm(T, st) ((st)[0] == (npy_intp)(3 * sizeof(T)) && (st)[1] == (npy_intp)sizeof(T))
#define PACKED_mat3 PACKED_dcm
#define PACKED_real(T, st) 1 /* no core dimensions: the outer step alone decides */
#define IS_PACKED(X, T, step, st) ((step) == (npy_intp)(NREAL_##X * sizeof(T)) && PACKED_##X(T, st))
#define BATCH_BUF 256

/* A gufunc's static data (numpy's per-loop data pointer): the Euler sequence of
 * the 24-sequence gufuncs, and which operands are angles in degrees: bit K for
 * operand K, inputs first, in the "_degrees" twin of a gufunc (see DEGREES below). */
typedef struct {
    qn_euler_seq seq; /* first: the Euler loops read the data pointer as a sequence */
    unsigned degrees;
} loop_data;

typedef struct {
    char **args;
    const npy_intp *steps;
    const loop_data *data; /* NULL, or the sequence and the degrees */
    unsigned degrees;
} batch_ctx;

/* Angles in degrees are converted a block (BATCH_BUF elements) at a time inside the
 * loop, while the block is in cache: input K into its buffer, output K where it was
 * written, by the products of numpy's radians and degrees (the same bits). */
#define RAD_PER_DEG_ NPY_PI / 180.0
#define RAD_PER_DEG_f NPY_PIf / 180.0f
#define DEG_PER_RAD_ 180.0 / NPY_PI
#define DEG_PER_RAD_f 180.0f / NPY_PIf
#define SCALE_REALS(T, p, count, factor)                                                       \
    do {                                                                                       \
        T *r_ = (T *)(void *)(p);                                                              \
        npy_intp i_;                                                                           \
        for (i_ = 0; i_ < (npy_intp)(count); i_++)                                             \
            r_[i_] *= (T)(factor);                                                             \
    } while (0)
/* after BATCH_IN of input K into buffer B (a degrees input is never passed packed) */
#define DEGREES_IN(X, S, T, K, B)                                                              \
    if (c->degrees >> (K) & 1)                                                                 \
    SCALE_REALS(T, B, m * NREAL_##X, RAD_PER_DEG_##S)
/* after the batch function wrote output K at p */
#define DEGREES_OUT(X, S, T, K, p)                                                             \
    if (c->degrees >> (K) & 1)                                                                 \
    SCALE_REALS(T, p, m * NREAL_##X, DEG_PER_RAD_##S)
/* whether operand K may be passed to the batch function as it is */
#define PASS_AS_IS(X, T, K, core) (IS_PACKED(X, T, st[K], core) && !(c->degrees >> (K) & 1))

/* input K of kind X from element j of the piece on: p##K, its own memory or buffer B */
#define BATCH_AT(K) (c->args[K] + ((npy_intp)begin + j) * st[K]) /* steps may be negative */
#define BATCH_IN(X, S, T, K, B)                                                                \
    if (!packed[K])                                                                            \
        for (k = 0; k < m; k++)                                                                \
            B[k] = LOAD_##X(S, T, BATCH_AT(K) + k * st[K], core##K);                           \
    const qn_##X##S *p##K = packed[K] ? (const qn_##X##S *)(void *)BATCH_AT(K) : B
/* output K of kind X, when it went to buffer B */
#define BATCH_OUT(X, T, K, B)                                                                  \
    if (!packed[K])                                                                            \
        for (k = 0; k < m; k++)                                                                \
            STORE_##X(T, BATCH_AT(K) + k * st[K], core##K, B[k])

#define BATCH_LOOP(NAME)                                                                       \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        batch_ctx c;                                                                           \
        BEGIN_LOOP;                                                                            \
        c.args = args;                                                                         \
        c.steps = steps;                                                                       \
        c.data = data;                                                                         \
        c.degrees = data != NULL ? ((const loop_data *)data)->degrees : 0;                      \
        qn_parallel_for((size_t)dims[0], NAME##_piece, &c);                                    \
        END_LOOP;                                                                              \
    }

/* one input -> one output, FN(const in *, out *, n) */
#define BATCH_1_1(NAME, FN, IN, OUT)                                                           \
    BATCH_1_1_T(NAME##_d, FN, , double, IN, OUT)                                               \
    BATCH_1_1_T(NAME##_f, FN##f, f, float, IN, OUT)
#define BATCH_1_1_T(NAME, FN, S, T, IN, OUT)                                                   \
    static void NAME##_piece(void *ctx, size_t begin, size_t end)                              \
    {                                                                                          \
        const batch_ctx *c = ctx;                                                              \
        const npy_intp *st = c->steps, *core0 = st + 2, *core1 = core0 + NCORE_##IN;           \
        const int packed[2] = {PASS_AS_IS(IN, T, 0, core0), IS_PACKED(OUT, T, st[1], core1)};  \
        const npy_intp n = (npy_intp)(end - begin);                                            \
        const npy_intp run = packed[0] && packed[1] && !c->degrees ? n : BATCH_BUF;            \
        qn_##IN##S b0[BATCH_BUF];                                                              \
        qn_##OUT##S b1[BATCH_BUF];                                                             \
        npy_intp j, k, m;                                                                      \
        for (j = 0; j < n; j += m) {                                                           \
            m = n - j < run ? n - j : run;                                                     \
            BATCH_IN(IN, S, T, 0, b0);                                                         \
            DEGREES_IN(IN, S, T, 0, b0);                                                       \
            qn_##OUT##S *p1 = packed[1] ? (qn_##OUT##S *)(void *)BATCH_AT(1) : b1;            \
            FN(p0, p1, (size_t)m);                                                             \
            DEGREES_OUT(OUT, S, T, 1, p1);                                                     \
            BATCH_OUT(OUT, T, 1, b1);                                                          \
        }                                                                                      \
    }                                                                                          \
    BATCH_LOOP(NAME)

/* two inputs -> one output, FN(const in0 *, const in1 *, out *, n) */
#define BATCH_2_1(NAME, FN, IN0, IN1, OUT)                                                     \
    BATCH_2_1_T(NAME##_d, FN, , double, IN0, IN1, OUT)                                         \
    BATCH_2_1_T(NAME##_f, FN##f, f, float, IN0, IN1, OUT)
#define BATCH_2_1_T(NAME, FN, S, T, IN0, IN1, OUT)                                             \
    static void NAME##_piece(void *ctx, size_t begin, size_t end)                              \
    {                                                                                          \
        const batch_ctx *c = ctx;                                                              \
        const npy_intp *st = c->steps, *core0 = st + 3, *core1 = core0 + NCORE_##IN0;          \
        const npy_intp *core2 = core1 + NCORE_##IN1;                                           \
        const int packed[3] = {PASS_AS_IS(IN0, T, 0, core0), PASS_AS_IS(IN1, T, 1, core1),     \
                               IS_PACKED(OUT, T, st[2], core2)};                               \
        const npy_intp n = (npy_intp)(end - begin);                                            \
        const npy_intp run = packed[0] && packed[1] && packed[2] && !c->degrees ? n : BATCH_BUF; \
        qn_##IN0##S b0[BATCH_BUF];                                                             \
        qn_##IN1##S b1[BATCH_BUF];                                                             \
        qn_##OUT##S b2[BATCH_BUF];                                                             \
        npy_intp j, k, m;                                                                      \
        for (j = 0; j < n; j += m) {                                                           \
            m = n - j < run ? n - j : run;                                                     \
            BATCH_IN(IN0, S, T, 0, b0);                                                        \
            BATCH_IN(IN1, S, T, 1, b1);                                                        \
            DEGREES_IN(IN0, S, T, 0, b0);                                                      \
            DEGREES_IN(IN1, S, T, 1, b1);                                                      \
            qn_##OUT##S *p2 = packed[2] ? (qn_##OUT##S *)(void *)BATCH_AT(2) : b2;            \
            FN(p0, p1, p2, (size_t)m);                                                         \
            DEGREES_OUT(OUT, S, T, 2, p2);                                                     \
            BATCH_OUT(OUT, T, 2, b2);                                                          \
        }                                                                                      \
    }                                                                                          \
    BATCH_LOOP(NAME)

/* one input -> two outputs, FN(const in *, out0 *, out1 *, n) */
#define BATCH_1_2(NAME, FN, IN, OUT0, OUT1)                                                    \
    BATCH_1_2_T(NAME##_d, FN, , double, IN, OUT0, OUT1)                                        \
    BATCH_1_2_T(NAME##_f, FN##f, f, float, IN, OUT0, OUT1)
#define BATCH_1_2_T(NAME, FN, S, T, IN, OUT0, OUT1)                                            \
    static void NAME##_piece(void *ctx, size_t begin, size_t end)                              \
    {                                                                                          \
        const batch_ctx *c = ctx;                                                              \
        const npy_intp *st = c->steps, *core0 = st + 3, *core1 = core0 + NCORE_##IN;           \
        const npy_intp *core2 = core1 + NCORE_##OUT0;                                          \
        const int packed[3] = {PASS_AS_IS(IN, T, 0, core0), IS_PACKED(OUT0, T, st[1], core1),  \
                               IS_PACKED(OUT1, T, st[2], core2)};                              \
        const npy_intp n = (npy_intp)(end - begin);                                            \
        const npy_intp run = packed[0] && packed[1] && packed[2] && !c->degrees ? n : BATCH_BUF; \
        qn_##IN##S b0[BATCH_BUF];                                                              \
        qn_##OUT0##S b1[BATCH_BUF];                                                            \
        qn_##OUT1##S b2[BATCH_BUF];                                                            \
        npy_intp j, k, m;                                                                      \
        for (j = 0; j < n; j += m) {                                                           \
            m = n - j < run ? n - j : run;                                                     \
            BATCH_IN(IN, S, T, 0, b0);                                                         \
            DEGREES_IN(IN, S, T, 0, b0);                                                       \
            qn_##OUT0##S *p1 = packed[1] ? (qn_##OUT0##S *)(void *)BATCH_AT(1) : b1;          \
            qn_##OUT1##S *p2 = packed[2] ? (qn_##OUT1##S *)(void *)BATCH_AT(2) : b2;          \
            FN(p0, p1, p2, (size_t)m);                                                         \
            DEGREES_OUT(OUT0, S, T, 1, p1);                                                    \
            DEGREES_OUT(OUT1, S, T, 2, p2);                                                    \
            BATCH_OUT(OUT0, T, 1, b1);                                                         \
            BATCH_OUT(OUT1, T, 2, b2);                                                         \
        }                                                                                      \
    }                                                                                          \
    BATCH_LOOP(NAME)

/* three inputs -> one output, FN(const in0 *, const in1 *, const in2 *, out *, n) */
#define BATCH_3_1(NAME, FN, IN0, IN1, IN2, OUT)                                                \
    BATCH_3_1_T(NAME##_d, FN, , double, IN0, IN1, IN2, OUT)                                    \
    BATCH_3_1_T(NAME##_f, FN##f, f, float, IN0, IN1, IN2, OUT)
#define BATCH_3_1_T(NAME, FN, S, T, IN0, IN1, IN2, OUT)                                        \
    static void NAME##_piece(void *ctx, size_t begin, size_t end)                              \
    {                                                                                          \
        const batch_ctx *c = ctx;                                                              \
        const npy_intp *st = c->steps, *core0 = st + 4, *core1 = core0 + NCORE_##IN0;          \
        const npy_intp *core2 = core1 + NCORE_##IN1, *core3 = core2 + NCORE_##IN2;             \
        const int packed[4] = {PASS_AS_IS(IN0, T, 0, core0), PASS_AS_IS(IN1, T, 1, core1),     \
                               PASS_AS_IS(IN2, T, 2, core2), IS_PACKED(OUT, T, st[3], core3)};  \
        const npy_intp n = (npy_intp)(end - begin);                                            \
        const npy_intp run =                                                                   \
            packed[0] && packed[1] && packed[2] && packed[3] && !c->degrees ? n : BATCH_BUF;   \
        qn_##IN0##S b0[BATCH_BUF];                                                             \
        qn_##IN1##S b1[BATCH_BUF];                                                             \
        qn_##IN2##S b2[BATCH_BUF];                                                             \
        qn_##OUT##S b3[BATCH_BUF];                                                             \
        npy_intp j, k, m;                                                                      \
        for (j = 0; j < n; j += m) {                                                           \
            m = n - j < run ? n - j : run;                                                     \
            BATCH_IN(IN0, S, T, 0, b0);                                                        \
            BATCH_IN(IN1, S, T, 1, b1);                                                        \
            BATCH_IN(IN2, S, T, 2, b2);                                                        \
            DEGREES_IN(IN0, S, T, 0, b0);                                                      \
            DEGREES_IN(IN1, S, T, 1, b1);                                                      \
            DEGREES_IN(IN2, S, T, 2, b2);                                                      \
            qn_##OUT##S *p3 = packed[3] ? (qn_##OUT##S *)(void *)BATCH_AT(3) : b3;            \
            FN(p0, p1, p2, p3, (size_t)m);                                                     \
            DEGREES_OUT(OUT, S, T, 3, p3);                                                     \
            BATCH_OUT(OUT, T, 3, b3);                                                          \
        }                                                                                      \
    }                                                                                          \
    BATCH_LOOP(NAME)

/* Reductions over the core dimension n (dims[1]) through the core's
 * accumulators. mean: (n,4),(n)->(4); align: (n,3),(n,3),(n)->(4). Core strides
 * follow the outer ones, each operand's n-stride first. */
#define MEAN_LOOP_T(NAME, S, T)                                                                \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        npy_intp i, j;                                                                         \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            char *q = args[0] + i * steps[0], *w = args[1] + i * steps[1];                     \
            qn_mean_acc##S acc;                                                                \
            qn_mean_init##S(&acc);                                                             \
            for (j = 0; j < dims[1]; j++)                                                      \
                qn_mean_add##S(&acc, LOAD_quat(S, T, q + j * steps[3], steps + 4),             \
                               AT(T, w, j * steps[5]));                                        \
            STORE_quat(T, args[2] + i * steps[2], steps + 6, qn_mean_result##S(&acc));         \
        }                                                                                      \
        END_LOOP;                                                                              \
    }
#define ALIGN_LOOP_T(NAME, S, T)                                                               \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        npy_intp i, j;                                                                         \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            char *r = args[0] + i * steps[0], *b = args[1] + i * steps[1];                     \
            char *w = args[2] + i * steps[2];                                                  \
            qn_align_acc##S acc;                                                               \
            qn_align_init##S(&acc);                                                            \
            for (j = 0; j < dims[1]; j++)                                                      \
                qn_align_add##S(&acc, LOAD_vec3(S, T, r + j * steps[4], steps + 5),            \
                                LOAD_vec3(S, T, b + j * steps[6], steps + 7),                  \
                                AT(T, w, j * steps[8]));                                       \
            STORE_quat(T, args[3] + i * steps[3], steps + 9, qn_align_result##S(&acc));        \
        }                                                                                      \
        END_LOOP;                                                                              \
    }
MEAN_LOOP_T(mean_d, , double)
MEAN_LOOP_T(mean_f, f, float)
ALIGN_LOOP_T(align_d, , double)
ALIGN_LOOP_T(align_f, f, float)

/* The series functions of the core take contiguous arrays of its value types,
 * laid out as numpy's (n, ncomp) C-order arrays. */
typedef char vec3_is_3_doubles[sizeof(qn_vec3) == 3 * sizeof(double) ? 1 : -1];
typedef char quat_is_4_floats[sizeof(qn_quatf) == 4 * sizeof(float) ? 1 : -1];

static int is_contiguous(npy_intp n, npy_intp ns, npy_intp cs, int ncomp, size_t elsize)
{
    return (n <= 1 || ns == (npy_intp)(ncomp * elsize)) && (ncomp == 1 || cs == (npy_intp)elsize);
}

/* The (n, ncomp) core operand at base as a contiguous array: base itself, or a
 * copy owned by the caller (*owned, to PyMem_RawFree); NULL when out of memory.
 * With copy_in = 0 the copy is left uninitialized (for outputs). */
static char *contiguous(char *base, npy_intp n, npy_intp ns, npy_intp cs, int ncomp,
                        size_t elsize, int copy_in, char **owned)
{
    npy_intp j;
    int c;
    *owned = NULL;
    if (is_contiguous(n, ns, cs, ncomp, elsize))
        return base;
    *owned = PyMem_RawMalloc((size_t)n * ncomp * elsize + 1);
    if (*owned != NULL && copy_in)
        for (j = 0; j < n; j++)
            for (c = 0; c < ncomp; c++)
                memcpy(*owned + (j * ncomp + c) * elsize, base + j * ns + c * cs, elsize);
    return *owned;
}

/* Copies a contiguous result back into the strided output (when it was a copy). */
static void scatter(char *base, npy_intp n, npy_intp ns, npy_intp cs, int ncomp, size_t elsize,
                    const char *owned)
{
    npy_intp j;
    int c;
    if (owned != NULL)
        for (j = 0; j < n; j++)
            for (c = 0; c < ncomp; c++)
                memcpy(base + j * ns + c * cs, owned + (j * ncomp + c) * elsize, elsize);
}

/* (4),(n,3),(n)->(n,4): dims[1] = 4, dims[2] = n (core dimensions in the order
 * of first appearance); times are double in both precisions. */
#define INTEGRATE_LOOP_T(NAME, S, T)                                                           \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        npy_intp i, j, n = dims[2];                                                            \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            char *own_w, *own_t, *own_q, *qo = args[3] + i * steps[3];                         \
            qn_quat##S q0 = LOAD_quat(S, T, args[0] + i * steps[0], steps + 4);                \
            char *w = contiguous(args[1] + i * steps[1], n, steps[5], steps[6], 3, sizeof(T),  \
                                 1, &own_w);                                                   \
            char *t = contiguous(args[2] + i * steps[2], n, steps[7], 0, 1, sizeof(double), 1, \
                                 &own_t);                                                      \
            char *q = contiguous(qo, n, steps[8], steps[9], 4, sizeof(T), 0, &own_q);          \
            if (w != NULL && t != NULL && q != NULL) {                                         \
                qn_integrate_rk4##S(q0, (const qn_vec3##S *)(void *)w,                         \
                                    (const double *)(void *)t, (size_t)n,                      \
                                    (qn_quat##S *)(void *)q);                                  \
                scatter(qo, n, steps[8], steps[9], 4, sizeof(T), own_q);                       \
            } else { /* out of memory: no result, said as NaN */                               \
                for (j = 0; j < n; j++)                                                        \
                    STORE_quat(T, qo + j * steps[8], steps + 9, NAN_QUAT(S));                  \
            }                                                                                  \
            PyMem_RawFree(own_w);                                                              \
            PyMem_RawFree(own_t);                                                              \
            PyMem_RawFree(own_q);                                                              \
        }                                                                                      \
        END_LOOP;                                                                              \
    }
/* (4),(n,3)->(n,4), with or without the coning correction */
#define DELTA_THETA_LOOP_T(NAME, S, T, CONING)                                                 \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        npy_intp i, j, n = dims[2];                                                            \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            char *own_d, *own_q, *qo = args[2] + i * steps[2];                                 \
            qn_quat##S q0 = LOAD_quat(S, T, args[0] + i * steps[0], steps + 3);                \
            char *d = contiguous(args[1] + i * steps[1], n, steps[4], steps[5], 3, sizeof(T),  \
                                 1, &own_d);                                                   \
            char *q = contiguous(qo, n, steps[6], steps[7], 4, sizeof(T), 0, &own_q);          \
            if (d != NULL && q != NULL) {                                                      \
                qn_apply_delta_theta##S(q0, (const qn_vec3##S *)(void *)d, (size_t)n, CONING,  \
                                        (qn_quat##S *)(void *)q);                              \
                scatter(qo, n, steps[6], steps[7], 4, sizeof(T), own_q);                       \
            } else {                                                                           \
                for (j = 0; j < n; j++)                                                        \
                    STORE_quat(T, qo + j * steps[6], steps + 7, NAN_QUAT(S));                  \
            }                                                                                  \
            PyMem_RawFree(own_d);                                                              \
            PyMem_RawFree(own_q);                                                              \
        }                                                                                      \
        END_LOOP;                                                                              \
    }
/* (n,4),(n),(m)->(m,4): dims[1] = n, dims[3] = m; the new times in pieces on
 * qn_parallel_for's threads, each piece searching on its own (every result is that of
 * its own time alone) */
typedef struct {
    const char *q, *t, *t_new;
    char *out;
    size_t n;
} resample_ctx;
#define RESAMPLE_LOOP_T(NAME, S, T)                                                            \
    static void NAME##_piece(void *ctx, size_t begin, size_t end)                              \
    {                                                                                          \
        const resample_ctx *c = ctx;                                                           \
        qn_resample##S((const qn_quat##S *)(const void *)c->q,                                 \
                       (const double *)(const void *)c->t, c->n,                               \
                       (const double *)(const void *)c->t_new + begin, end - begin,            \
                       (qn_quat##S *)(void *)c->out + begin);                                  \
    }                                                                                          \
    static void NAME(char **args, npy_intp const *dims, npy_intp const *steps, void *data)     \
    {                                                                                          \
        npy_intp i, j, n = dims[1], m = dims[3];                                               \
        BEGIN_LOOP;                                                                            \
        (void)data;                                                                            \
        for (i = 0; i < dims[0]; i++) {                                                        \
            char *own_q, *own_t, *own_x, *own_o, *qo = args[3] + i * steps[3];                 \
            char *q = contiguous(args[0] + i * steps[0], n, steps[4], steps[5], 4, sizeof(T),  \
                                 1, &own_q);                                                   \
            char *t = contiguous(args[1] + i * steps[1], n, steps[6], 0, 1, sizeof(double), 1, \
                                 &own_t);                                                      \
            char *x = contiguous(args[2] + i * steps[2], m, steps[7], 0, 1, sizeof(double), 1, \
                                 &own_x);                                                      \
            char *o = contiguous(qo, m, steps[8], steps[9], 4, sizeof(T), 0, &own_o);          \
            if (q != NULL && t != NULL && x != NULL && o != NULL) {                            \
                resample_ctx c = {q, t, x, o, (size_t)n};                                      \
                qn_parallel_for((size_t)m, NAME##_piece, &c);                                  \
                scatter(qo, m, steps[8], steps[9], 4, sizeof(T), own_o);                       \
            } else {                                                                           \
                for (j = 0; j < m; j++)                                                        \
                    STORE_quat(T, qo + j * steps[8], steps + 9, NAN_QUAT(S));                  \
            }                                                                                  \
            PyMem_RawFree(own_q);                                                              \
            PyMem_RawFree(own_t);                                                              \
            PyMem_RawFree(own_x);                                                              \
            PyMem_RawFree(own_o);                                                              \
        }                                                                                      \
        END_LOOP;                                                                              \
    }
#define NAN_QUAT(S) ((qn_quat##S){NAN, NAN, NAN, NAN})
RESAMPLE_LOOP_T(resample_d, , double)
RESAMPLE_LOOP_T(resample_f, f, float)
INTEGRATE_LOOP_T(integrate_rk4_d, , double)
INTEGRATE_LOOP_T(integrate_rk4_f, f, float)
DELTA_THETA_LOOP_T(apply_delta_theta_d, , double, 1)
DELTA_THETA_LOOP_T(apply_delta_theta_f, f, float, 1)
DELTA_THETA_LOOP_T(apply_delta_theta_plain_d, , double, 0)
DELTA_THETA_LOOP_T(apply_delta_theta_plain_f, f, float, 0)

BATCH_2_1(axis_angle_to_quat, qn_axis_angle_to_quat_n, vec3, real, quat)
BATCH_1_2(quat_to_axis_angle, qn_quat_to_axis_angle_n, quat, vec3, real)
BATCH_1_1(quat_to_ypr, qn_quat_to_ypr_n, quat, ypr)
BATCH_1_1(ypr_to_quat, qn_ypr_to_quat_n, ypr, quat)
BATCH_1_1(quat_to_dcm, qn_quat_to_dcm_n, quat, dcm)
BATCH_1_1(dcm_to_quat, qn_dcm_to_quat_n, dcm, quat)
LOOP_1_1(dcm_to_quat_nearest, qn_dcm_to_quat_nearest, dcm, quat)
BATCH_1_1(ypr_to_dcm, qn_ypr_to_dcm_n, ypr, dcm)
BATCH_1_1(dcm_to_ypr, qn_dcm_to_ypr_n, dcm, ypr)
BATCH_2_1(quat_rate, qn_quat_rate_n, quat, vec3, quat)
BATCH_2_1(multiply, qn_multiply_n, quat, quat, quat)
BATCH_1_1(conjugate, qn_conjugate_n, quat, quat)
BATCH_1_1(normalize, qn_normalize_n, quat, quat)
BATCH_1_1(normalize_canonical, qn_normalize_canonical_n, quat, quat)
BATCH_2_1(to_body, qn_to_body_n, quat, vec3, vec3)
BATCH_2_1(to_ref, qn_to_ref_n, quat, vec3, vec3)
BATCH_1_1(rotvec_to_quat, qn_rotvec_to_quat_n, vec3, quat)
BATCH_1_1(quat_to_rotvec, qn_quat_to_rotvec_n, quat, vec3)
BATCH_2_1(angle_between, qn_angle_between_n, quat, quat, real)
BATCH_3_1(slerp, qn_slerp_n, quat, quat, real, quat)
BATCH_2_1(body_rate, qn_body_rate_n, quat, quat, vec3)
BATCH_3_1(propagate, qn_propagate_n, quat, vec3, real, quat)
BATCH_3_1(propagate_rk4, qn_propagate_rk4_n, quat, vec3, real, quat)
BATCH_1_1(quat_to_mrp, qn_quat_to_mrp_n, quat, vec3)
BATCH_1_1(mrp_to_quat, qn_mrp_to_quat_n, vec3, quat)
BATCH_1_1(quat_to_gibbs, qn_quat_to_gibbs_n, quat, vec3)
BATCH_1_1(gibbs_to_quat, qn_gibbs_to_quat_n, vec3, quat)
/* the smallest rotation between two directions, and fractional rotation */
LOOP_2_1(rotation_between, qn_rotation_between, vec3, vec3, quat)
LOOP_2_1(power, qn_power, quat, real, quat)

/* The Euler-sequence functions: one gufunc per sequence, made by the same loop
 * macros. The sequence is the loop's data pointer (numpy's per-loop static
 * data), passed to the core by these adapters, which the loop bodies expand
 * where `data` (LOOP_*) or the batch context `c` (BATCH_*) is in scope. */
#define SEQ (*(const qn_euler_seq *)data)
#define BATCH_SEQ (c->data->seq)
#define quat_to_euler_seq_n(q, a, n) qn_quat_to_euler_n(q, BATCH_SEQ, a, n)
#define quat_to_euler_seq_nf(q, a, n) qn_quat_to_euler_nf(q, BATCH_SEQ, a, n)
#define euler_to_quat_seq_n(a, q, n) qn_euler_to_quat_n(a, BATCH_SEQ, q, n)
#define euler_to_quat_seq_nf(a, q, n) qn_euler_to_quat_nf(a, BATCH_SEQ, q, n)
#define gimbal_locked_seq(q, tol) qn_gimbal_locked(q, SEQ, tol)
#define gimbal_locked_seqf(q, tol) qn_gimbal_lockedf(q, SEQ, tol)
BATCH_1_1(quat_to_euler, quat_to_euler_seq_n, quat, euler)
BATCH_1_1(euler_to_quat, euler_to_quat_seq_n, euler, quat)
LOOP_2_1(gimbal_locked, gimbal_locked_seq, quat, real, bool)
/* DCM and Euler angles of any sequence, directly */
#define dcm_to_euler_seq_n(C, a, n) qn_dcm_to_euler_n(C, BATCH_SEQ, a, n)
#define dcm_to_euler_seq_nf(C, a, n) qn_dcm_to_euler_nf(C, BATCH_SEQ, a, n)
#define euler_to_dcm_seq_n(a, C, n) qn_euler_to_dcm_n(a, BATCH_SEQ, C, n)
#define euler_to_dcm_seq_nf(a, C, n) qn_euler_to_dcm_nf(a, BATCH_SEQ, C, n)
BATCH_1_1(dcm_to_euler, dcm_to_euler_seq_n, dcm, euler)
BATCH_1_1(euler_to_dcm, euler_to_dcm_seq_n, euler, dcm)

/* SO(3) Jacobians and attitude uncertainty */
LOOP_1_1(so3_right_jacobian, qn_so3_right_jacobian, vec3, mat3)
LOOP_1_1(so3_left_jacobian, qn_so3_left_jacobian, vec3, mat3)
LOOP_1_1(so3_right_jacobian_inverse, qn_so3_right_jacobian_inverse, vec3, mat3)
LOOP_1_1(so3_left_jacobian_inverse, qn_so3_left_jacobian_inverse, vec3, mat3)
LOOP_1_1(ypr_error_jacobian, qn_ypr_error_jacobian, ypr, mat3)
LOOP_2_1(ypr_cov_to_error_cov, qn_ypr_cov_to_error_cov, ypr, mat3, mat3)
LOOP_2_1(error_cov_to_ypr_cov, qn_error_cov_to_ypr_cov, ypr, mat3, mat3)
LOOP_2_1(ypr_std_to_error_cov, qn_ypr_std_to_error_cov, ypr, ypr, mat3)

/* Jacobians: per-element loops (no batch kernels) */
LOOP_1_1(quat_to_ypr_jacobian, qn_quat_to_ypr_jacobian, quat, mat3x4)
LOOP_1_1(ypr_to_quat_jacobian, qn_ypr_to_quat_jacobian, ypr, mat4x3)
LOOP_1_1(quat_to_dcm_jacobian, qn_quat_to_dcm_jacobian, quat, mat3x3x4)
LOOP_1_1(quat_to_rotvec_jacobian, qn_quat_to_rotvec_jacobian, quat, mat3x4)
LOOP_1_1(rotvec_to_quat_jacobian, qn_rotvec_to_quat_jacobian, vec3, mat4x3)
LOOP_1_1(quat_to_mrp_jacobian, qn_quat_to_mrp_jacobian, quat, mat3x4)
LOOP_1_1(mrp_to_quat_jacobian, qn_mrp_to_quat_jacobian, vec3, mat4x3)
LOOP_2_2(to_body_jacobian, qn_to_body_jacobian, quat, vec3, rotate_jacobians, mat3x4, wrt_q,
         mat3, wrt_v)
LOOP_2_2(to_ref_jacobian, qn_to_ref_jacobian, quat, vec3, rotate_jacobians, mat3x4, wrt_q, mat3,
         wrt_v)
LOOP_2_2(multiply_jacobian, qn_multiply_jacobian, quat, quat, multiply_jacobians, mat4, wrt_p,
         mat4, wrt_q)
LOOP_2_2(quat_rate_jacobian, qn_quat_rate_jacobian, quat, vec3, quat_rate_jacobians, mat4, wrt_q,
         mat4x3, wrt_omega)

/* float loop first: numpy picks the first loop the inputs cast to safely */
#define LOOPS(NAME) {NAME##_f, NAME##_d}
#define TYPES2 {NPY_FLOAT, NPY_FLOAT, NPY_DOUBLE, NPY_DOUBLE}
#define TYPES3 {NPY_FLOAT, NPY_FLOAT, NPY_FLOAT, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE}
#define TYPES4 {NPY_FLOAT, NPY_FLOAT, NPY_FLOAT, NPY_FLOAT, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE}
/* times stay double in the float loop */
#define TYPES_SERIES {NPY_FLOAT, NPY_FLOAT, NPY_DOUBLE, NPY_FLOAT, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE}
#define TYPES_RESAMPLE {NPY_FLOAT, NPY_DOUBLE, NPY_DOUBLE, NPY_FLOAT, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE}

typedef struct {
    const char *name;
    PyUFuncGenericFunction loops[2];
    char types[8];
    int nin, nout;
    const char *signature;
    /* the operands that are angles (bit K: operand K, inputs first): the gufunc is made
     * a second time as "<name>_degrees", which takes and gives them in degrees (batch
     * loops only: DEGREES_IN, DEGREES_OUT) */
    unsigned angles;
} gufunc_spec;

static gufunc_spec specs[] = {
    {"axis_angle_to_quat", LOOPS(axis_angle_to_quat), TYPES3, 2, 1, "(3),()->(4)", 1u << 1},
    {"quat_to_axis_angle", LOOPS(quat_to_axis_angle), TYPES3, 1, 2, "(4)->(3),()", 1u << 2},
    {"quat_to_ypr", LOOPS(quat_to_ypr), TYPES2, 1, 1, "(4)->(3)", 1u << 1},
    {"ypr_to_quat", LOOPS(ypr_to_quat), TYPES2, 1, 1, "(3)->(4)", 1u << 0},
    {"quat_to_dcm", LOOPS(quat_to_dcm), TYPES2, 1, 1, "(4)->(3,3)", 0},
    {"dcm_to_quat", LOOPS(dcm_to_quat), TYPES2, 1, 1, "(3,3)->(4)", 0},
    {"dcm_to_quat_nearest", LOOPS(dcm_to_quat_nearest), TYPES2, 1, 1, "(3,3)->(4)", 0},
    {"ypr_to_dcm", LOOPS(ypr_to_dcm), TYPES2, 1, 1, "(3)->(3,3)", 1u << 0},
    {"dcm_to_ypr", LOOPS(dcm_to_ypr), TYPES2, 1, 1, "(3,3)->(3)", 1u << 1},
    {"quat_rate", LOOPS(quat_rate), TYPES3, 2, 1, "(4),(3)->(4)", 0},
    {"multiply", LOOPS(multiply), TYPES3, 2, 1, "(4),(4)->(4)", 0},
    {"conjugate", LOOPS(conjugate), TYPES2, 1, 1, "(4)->(4)", 0},
    {"normalize", LOOPS(normalize), TYPES2, 1, 1, "(4)->(4)", 0},
    {"normalize_canonical", LOOPS(normalize_canonical), TYPES2, 1, 1, "(4)->(4)", 0},
    {"to_body", LOOPS(to_body), TYPES3, 2, 1, "(4),(3)->(3)", 0},
    {"to_ref", LOOPS(to_ref), TYPES3, 2, 1, "(4),(3)->(3)", 0},
    {"rotvec_to_quat", LOOPS(rotvec_to_quat), TYPES2, 1, 1, "(3)->(4)", 1u << 0},
    {"quat_to_rotvec", LOOPS(quat_to_rotvec), TYPES2, 1, 1, "(4)->(3)", 1u << 1},
    {"angle_between", LOOPS(angle_between), TYPES3, 2, 1, "(4),(4)->()", 1u << 2},
    {"slerp", LOOPS(slerp), TYPES4, 3, 1, "(4),(4),()->(4)", 0},
    {"mean", LOOPS(mean), TYPES3, 2, 1, "(n,4),(n)->(4)", 0},
    {"align", LOOPS(align), TYPES4, 3, 1, "(n,3),(n,3),(n)->(4)", 0},
    {"body_rate", LOOPS(body_rate), TYPES3, 2, 1, "(4),(4)->(3)", 0},
    {"propagate", LOOPS(propagate), TYPES4, 3, 1, "(4),(3),()->(4)", 0},
    {"propagate_rk4", LOOPS(propagate_rk4), TYPES4, 3, 1, "(4),(3),()->(4)", 0},
    {"integrate_rk4", LOOPS(integrate_rk4), TYPES_SERIES, 3, 1, "(4),(n,3),(n)->(n,4)", 0},
    {"resample", LOOPS(resample), TYPES_RESAMPLE, 3, 1, "(n,4),(n),(m)->(m,4)", 0},
    {"apply_delta_theta", LOOPS(apply_delta_theta), TYPES3, 2, 1, "(4),(n,3)->(n,4)", 0},
    {"apply_delta_theta_plain", LOOPS(apply_delta_theta_plain), TYPES3, 2, 1, "(4),(n,3)->(n,4)",
     0},
    {"quat_to_mrp", LOOPS(quat_to_mrp), TYPES2, 1, 1, "(4)->(3)", 0},
    {"mrp_to_quat", LOOPS(mrp_to_quat), TYPES2, 1, 1, "(3)->(4)", 0},
    {"quat_to_gibbs", LOOPS(quat_to_gibbs), TYPES2, 1, 1, "(4)->(3)", 0},
    {"gibbs_to_quat", LOOPS(gibbs_to_quat), TYPES2, 1, 1, "(3)->(4)", 0},
    /* SO(3) Jacobians and attitude uncertainty; degrees are
     * converted by the Python wrappers (plain loops) */
    {"so3_right_jacobian", LOOPS(so3_right_jacobian), TYPES2, 1, 1, "(3)->(3,3)", 0},
    {"so3_left_jacobian", LOOPS(so3_left_jacobian), TYPES2, 1, 1, "(3)->(3,3)", 0},
    {"so3_right_jacobian_inverse", LOOPS(so3_right_jacobian_inverse), TYPES2, 1, 1,
     "(3)->(3,3)", 0},
    {"so3_left_jacobian_inverse", LOOPS(so3_left_jacobian_inverse), TYPES2, 1, 1, "(3)->(3,3)",
     0},
    {"ypr_error_jacobian", LOOPS(ypr_error_jacobian), TYPES2, 1, 1, "(3)->(3,3)", 0},
    {"ypr_cov_to_error_cov", LOOPS(ypr_cov_to_error_cov), TYPES3, 2, 1, "(3),(3,3)->(3,3)", 0},
    {"error_cov_to_ypr_cov", LOOPS(error_cov_to_ypr_cov), TYPES3, 2, 1, "(3),(3,3)->(3,3)", 0},
    {"ypr_std_to_error_cov", LOOPS(ypr_std_to_error_cov), TYPES3, 2, 1, "(3),(3)->(3,3)", 0},
    /* Jacobians: no degrees twins (see _jacobians.py) */
    {"quat_to_ypr_jacobian", LOOPS(quat_to_ypr_jacobian), TYPES2, 1, 1, "(4)->(3,4)", 0},
    {"ypr_to_quat_jacobian", LOOPS(ypr_to_quat_jacobian), TYPES2, 1, 1, "(3)->(4,3)", 0},
    {"quat_to_dcm_jacobian", LOOPS(quat_to_dcm_jacobian), TYPES2, 1, 1, "(4)->(3,3,4)", 0},
    {"quat_to_rotvec_jacobian", LOOPS(quat_to_rotvec_jacobian), TYPES2, 1, 1, "(4)->(3,4)", 0},
    {"rotvec_to_quat_jacobian", LOOPS(rotvec_to_quat_jacobian), TYPES2, 1, 1, "(3)->(4,3)", 0},
    {"quat_to_mrp_jacobian", LOOPS(quat_to_mrp_jacobian), TYPES2, 1, 1, "(4)->(3,4)", 0},
    {"mrp_to_quat_jacobian", LOOPS(mrp_to_quat_jacobian), TYPES2, 1, 1, "(3)->(4,3)", 0},
    {"to_body_jacobian", LOOPS(to_body_jacobian), TYPES4, 2, 2, "(4),(3)->(3,4),(3,3)", 0},
    {"to_ref_jacobian", LOOPS(to_ref_jacobian), TYPES4, 2, 2, "(4),(3)->(3,4),(3,3)", 0},
    {"multiply_jacobian", LOOPS(multiply_jacobian), TYPES4, 2, 2, "(4),(4)->(4,4),(4,4)", 0},
    {"quat_rate_jacobian", LOOPS(quat_rate_jacobian), TYPES4, 2, 2, "(4),(3)->(4,4),(4,3)", 0},
    /* the smallest rotation between two directions, and fractional rotation */
    {"rotation_between", LOOPS(rotation_between), TYPES3, 2, 1, "(3),(3)->(4)", 0},
    {"power", LOOPS(power), TYPES3, 2, 1, "(4),()->(4)", 0},
};

/* Made once per Euler sequence; the module attribute of each name is a dict
 * from the sequence ("ZYX", "xyz", ...) to its gufunc. */
static gufunc_spec seq_specs[] = {
    {"quat_to_euler", LOOPS(quat_to_euler), TYPES2, 1, 1, "(4)->(3)", 1u << 1},
    {"euler_to_quat", LOOPS(euler_to_quat), TYPES2, 1, 1, "(3)->(4)", 1u << 0},
    {"gimbal_locked", LOOPS(gimbal_locked),
     {NPY_FLOAT, NPY_FLOAT, NPY_BOOL, NPY_DOUBLE, NPY_DOUBLE, NPY_BOOL}, 2, 1, "(4),()->()", 0},
    /* DCM and Euler angles of any sequence, directly */
    {"dcm_to_euler", LOOPS(dcm_to_euler), TYPES2, 1, 1, "(3,3)->(3)", 1u << 1},
    {"euler_to_dcm", LOOPS(euler_to_dcm), TYPES2, 1, 1, "(3)->(3,3)", 1u << 0},
};

static void *no_data[2] = {NULL, NULL};
/* the data of the "_degrees" twins, by spec */
static loop_data spec_degrees[sizeof specs / sizeof specs[0]];
static void *spec_degrees_data[sizeof specs / sizeof specs[0]][2];

static PyObject *make_gufunc(gufunc_spec *s, void **data, const char *name)
{
    return qn_direct_wrap(
        PyUFunc_FromFuncAndDataAndSignature(
            s->loops, data, s->types, 2, s->nin, s->nout, PyUFunc_None, name,
            "quatnav core gufunc; see the function of the same name in quatnav.", 0, s->signature),
        s->loops, data, s->types, s->nin, s->nout, s->signature);
}

/* The gufuncs of the 24 sequences, filled in by add_seq_gufuncs, in radians and, for
 * the specs with angles, in degrees: numpy keeps the pointers to the loop data and to
 * the names. */
#define N_SEQ_SPECS (sizeof seq_specs / sizeof seq_specs[0])
static loop_data seq_loops[24][N_SEQ_SPECS][2];
static void *seq_data[24][N_SEQ_SPECS][2][2];
static char seq_names[24][N_SEQ_SPECS][2][40];

/* One dict per name of seq_specs, {sequence: gufunc}, for the 12 intrinsic ("ZYX") and
 * 12 extrinsic ("xyz") sequences, each parsed by the core; and "<name>_degrees" for the
 * specs with angles. */
static int add_seq_gufuncs(PyObject *m)
{
    PyObject *dicts[N_SEQ_SPECS][2];
    size_t f;
    int n = 0, ext, i, j, k, deg, ok = 1;
    for (f = 0; f < N_SEQ_SPECS; f++)
        for (deg = 0; deg < 2; deg++)
            dicts[f][deg] = deg && !seq_specs[f].angles ? NULL : PyDict_New();
    for (ext = 0; ext < 2; ext++)
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                for (k = 0; k < 3; k++) {
                    char seq[4];
                    qn_euler_seq parsed;
                    if (j == i || k == j)
                        continue;
                    seq[0] = (char)((ext ? 'x' : 'X') + i);
                    seq[1] = (char)((ext ? 'x' : 'X') + j);
                    seq[2] = (char)((ext ? 'x' : 'X') + k);
                    seq[3] = '\0';
                    ok = ok && qn_euler_seq_parse(seq, &parsed);
                    for (f = 0; f < N_SEQ_SPECS && ok; f++)
                        for (deg = 0; deg < 2 && ok; deg++) {
                            loop_data *d = &seq_loops[n][f][deg];
                            char *name = seq_names[n][f][deg];
                            PyObject *u;
                            if (dicts[f][deg] == NULL && deg)
                                continue;
                            d->seq = parsed;
                            d->degrees = deg ? seq_specs[f].angles : 0;
                            seq_data[n][f][deg][0] = seq_data[n][f][deg][1] = d;
                            PyOS_snprintf(name, sizeof seq_names[n][f][deg],
                                          deg ? "%s_degrees_%s" : "%s_%s", seq_specs[f].name, seq);
                            u = make_gufunc(&seq_specs[f], seq_data[n][f][deg], name);
                            ok = dicts[f][deg] != NULL && u != NULL &&
                                 PyDict_SetItemString(dicts[f][deg], seq, u) == 0;
                            Py_XDECREF(u);
                        }
                    n++;
                }
    for (f = 0; f < N_SEQ_SPECS; f++)
        for (deg = 0; deg < 2; deg++) {
            char name[40];
            if (dicts[f][deg] == NULL && deg)
                continue;
            PyOS_snprintf(name, sizeof name, deg ? "%s_degrees" : "%s", seq_specs[f].name);
            if (ok && PyModule_AddObject(m, name, dicts[f][deg]) == 0)
                continue;
            ok = 0;
            Py_XDECREF(dicts[f][deg]);
        }
    if (!ok && !PyErr_Occurred())
        PyErr_SetString(PyExc_RuntimeError, "quatnav: Euler sequence gufuncs not made");
    return ok ? 0 : -1;
}

static PyObject *qn_py_batch_isa(PyObject *self, PyObject *args)
{
    (void)self;
    (void)args;
    return PyUnicode_FromString(qn_batch_isa());
}

static PyMethodDef methods[] = {
    {"batch_isa", qn_py_batch_isa, METH_NOARGS,
     "Which code the batch loops run: 'avx512', 'avx2+fma', 'neon' or 'scalar'."},
    {NULL, NULL, 0, NULL},
};

int qn_py_add_gufuncs(PyObject *m)
{
    size_t k;
    import_umath1(-1);
    if (qn_direct_init() < 0 || PyModule_AddFunctions(m, methods) < 0)
        return -1;
    for (k = 0; k < sizeof specs / sizeof specs[0]; k++) {
        gufunc_spec *s = &specs[k];
        PyObject *f = make_gufunc(s, no_data, s->name);
        if (f == NULL || PyModule_AddObject(m, s->name, f) < 0) {
            Py_XDECREF(f);
            return -1;
        }
        if (s->angles) {
            static char names[sizeof specs / sizeof specs[0]][48]; /* numpy keeps the name */
            PyOS_snprintf(names[k], sizeof names[k], "%s_degrees", s->name);
            spec_degrees[k].degrees = s->angles;
            spec_degrees_data[k][0] = spec_degrees_data[k][1] = &spec_degrees[k];
            f = make_gufunc(s, spec_degrees_data[k], names[k]);
            if (f == NULL || PyModule_AddObject(m, names[k], f) < 0) {
                Py_XDECREF(f);
                return -1;
            }
        }
    }
    if (add_seq_gufuncs(m) < 0)
        return -1;
    return 0;
}
