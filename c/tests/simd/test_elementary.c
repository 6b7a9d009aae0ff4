/*
 * test_elementary.c — atan2, sin and cos of c/src/simd/elementary.h, in ulp,
 * for the one-lane backend (the single-value functions') and every vector
 * backend of the build that this CPU runs: against mpmath
 * (tests/reference/data/atan2.txt, sincos.txt and sincos_huge.txt, the last
 * beyond the Cody-Waite reduction; path as argv[1]) and against the C
 * library's long double functions over random inputs of their whole ranges
 * (sin and cos only where that library reduces their argument right: not
 * MinGW-w64's); C99's special values. The software FMA of the one-lane
 * backend (c/src/simd/soft_fma.h) bit for bit against the FMA instruction (or
 * a C library's fma() that rounds once), and the one-lane backend's two builds
 * against each other. The core is included whole (not linked), to reach its
 * static functions. Built with -std=c99 -pedantic under
 * ASan and UBSan by `make test-c`. argv[2], when given: the random inputs of
 * each of the sweeps' four rounds, at most 65536 (the default); the emulated
 * builds (qemu) take fewer.
 */
#include "../../src/attitude/attitude.c"
/* where the compiler makes fma() the instruction, the core does not include it */
#include "../../src/simd/soft_fma.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../reference_rows.h"

/* The stated accuracy (ARCHITECTURE.md), in ulp of the exact result. */
#define ATAN2_ULP 1.0
#define ATAN2F_ULP 1.0
#define SINCOS_ULP 1.0
#define SINCOSF_ULP 1.0

/* The functions of each backend in the build, QN_W lanes a call, and whether the CPU
 * runs them. */
typedef struct {
    const char *name;
    int lanes, lanesf;
    void (*atan2)(const double *y, const double *x, double *r);
    void (*atan2f)(const float *y, const float *x, float *r);
    void (*sincos)(const double *x, double *s, double *c);
    void (*sincosf)(const float *x, float *s, float *c);
    int (*runs)(void);
} isa;

static int always(void) { return 1; }

/* Whether the C library's fma() and fmaf() round once, as C99 asks: the reference of the
 * software FMA (c/src/simd/soft_fma.h) on a CPU without the instruction. MinGW-w64's do
 * not (its fma() rounds the product to 64 bits first, and its fmaf() is wrong in
 * cancellations). volatile: GCC would fold the calls at compile time. */
static int libm_fma_right(void)
{
    volatile double a = 1 + 0x1p-52, b = 1 - 0x1p-52, c = -1;
    volatile float af = -0x1.59ea7p+0f, bf = -0x1.bc3b26p+0f, cf = -0x1.2c2142p+1f;
    return fma(a, b, c) == -0x1p-104 && fmaf(af, bf, cf) == 0x1.504e5p-23f;
}

/* the one-lane backend (the single-value functions'), as FN##_1 or FN##_1fma */
#define ONE_LANE_FUNCTIONS(S)                                                                  \
    static void one_atan2##S(const double *y, const double *x, double *r)                      \
    {                                                                                          \
        *r = atan2##S(*y, *x);                                                                 \
    }                                                                                          \
    static void one_atan2f##S(const float *y, const float *x, float *r)                        \
    {                                                                                          \
        *r = atan2##S##f(*y, *x);                                                              \
    }                                                                                          \
    static void one_sincos##S(const double *x, double *s, double *c) { sincos##S(*x, s, c); }  \
    static void one_sincosf##S(const float *x, float *s, float *c) { sincos##S##f(*x, s, c); }
#define ONE_LANE(NAME, S, RUNS)                                                                \
    {NAME, 1, 1, one_atan2##S, one_atan2f##S, one_sincos##S, one_sincosf##S, RUNS}
ONE_LANE_FUNCTIONS(_1)

#if defined(QN_SIMD_AVX2)
ONE_LANE_FUNCTIONS(_1fma)
#define LANE_FUNCTIONS(ISA, TARGET, VD, VF)                                             \
    __attribute__((target(TARGET))) static void lanes_atan2_##ISA(const double *y, const double *x,    \
                                                            double *r)                         \
    {                                                                                          \
        VD##_storeu_pd(r, atan2_##ISA(VD##_loadu_pd(y), VD##_loadu_pd(x)));                    \
    }                                                                                          \
    __attribute__((target(TARGET))) static void lanes_atan2f_##ISA(const float *y, const float *x,     \
                                                             float *r)                         \
    {                                                                                          \
        VD##_storeu_ps(r, atan2_##ISA##f(VD##_loadu_ps(y), VD##_loadu_ps(x)));                 \
    }                                                                                          \
    __attribute__((target(TARGET))) static void lanes_sincos_##ISA(const double *x, double *s,         \
                                                             double *c)                        \
    {                                                                                          \
        VF##d vs, vc;                                                                          \
        sincos_##ISA(VD##_loadu_pd(x), &vs, &vc);                                              \
        VD##_storeu_pd(s, vs);                                                                 \
        VD##_storeu_pd(c, vc);                                                                 \
    }                                                                                          \
    __attribute__((target(TARGET))) static void lanes_sincosf_##ISA(const float *x, float *s,          \
                                                              float *c)                        \
    {                                                                                          \
        VF vs, vc;                                                                             \
        sincos_##ISA##f(VD##_loadu_ps(x), &vs, &vc);                                           \
        VD##_storeu_ps(s, vs);                                                                 \
        VD##_storeu_ps(c, vc);                                                                 \
    }
LANE_FUNCTIONS(avx2, "avx2,fma", _mm256, __m256)
#define ISA(NAME, ISA, W, WF, RUNS)                                                            \
    {NAME, W, WF, lanes_atan2_##ISA, lanes_atan2f_##ISA, lanes_sincos_##ISA, lanes_sincosf_##ISA, \
     RUNS}
#define X86_LIST                                                                               \
    ONE_LANE("one lane", _1, always),                                                  \
        ONE_LANE("one lane, fma", _1fma, qn_have_fma), ISA("avx2+fma", avx2, 4, 8, qn_have_avx2)
#if defined(QN_SIMD_AVX512)
LANE_FUNCTIONS(avx512, "avx512f,avx512dq,avx2,fma", _mm512, __m512)
#define ISA_LIST {X86_LIST, ISA("avx512", avx512, 8, 16, qn_have_avx512)}
#else
#define ISA_LIST {X86_LIST}
#endif
#elif defined(QN_SIMD_NEON)
static void atan2_lanes(const double *y, const double *x, double *r)
{
    vst1q_f64(r, atan2_neon(vld1q_f64(y), vld1q_f64(x)));
}
static void atan2_lanesf(const float *y, const float *x, float *r)
{
    vst1q_f32(r, atan2_neonf(vld1q_f32(y), vld1q_f32(x)));
}
static void sincos_lanes(const double *x, double *s, double *c)
{
    float64x2_t vs, vc;
    sincos_neon(vld1q_f64(x), &vs, &vc);
    vst1q_f64(s, vs);
    vst1q_f64(c, vc);
}
static void sincos_lanesf(const float *x, float *s, float *c)
{
    float32x4_t vs, vc;
    sincos_neonf(vld1q_f32(x), &vs, &vc);
    vst1q_f32(s, vs);
    vst1q_f32(c, vc);
}
#define ISA_LIST                                                                               \
    {ONE_LANE("one lane", _1, always),                                                 \
     {"neon", 2, 4, atan2_lanes, atan2_lanesf, sincos_lanes, sincos_lanesf, always}}
#else
#define ISA_LIST {ONE_LANE("one lane", _1, always)}
#endif

/* ulp of the exact value v in a format of `mant` bits and least exponent `emin` */
static double ulp_of(double v, int mant, int emin)
{
    int e = v == 0 ? emin : ilogb(v);
    return ldexp(1.0, (e < emin ? emin : e) - (mant - 1));
}

/* error in ulp of got against the exact value head + tail (head the nearest double) */
static double ulps(double got, double head, double tail, int is_float)
{
    if (isnan(got) || isnan(head))
        return isnan(got) && isnan(head) ? 0 : INFINITY;
    return fabs((got - head) - tail) /
           (is_float ? ulp_of(head, 24, -126) : ulp_of(head, 53, -1022));
}

typedef struct {
    double worst;
    double at[2];
} worst_case;

static void note(worst_case *w, double e, double a, double b)
{
    if (e > w->worst || (isnan(e) && !isnan(w->worst))) {
        w->worst = isnan(e) ? INFINITY : e;
        w->at[0] = a, w->at[1] = b;
    }
}

/* n inputs (y, x) or (x) through isa v, padded to whole vectors */
enum { MAX_LANES = 16 };
static const isa *v;

/* eval_atan2 and eval_sincos, and their float versions (suffix f) */
#define EVAL_FNS(F, T, LANES)                                                                  \
    static void eval_atan2##F(const T *y, const T *x, T *r, int n)                             \
    {                                                                                          \
        T by[MAX_LANES], bx[MAX_LANES], br[MAX_LANES];                                         \
        int i, k;                                                                              \
        for (i = 0; i < n; i += v->LANES) {                                                    \
            for (k = 0; k < v->LANES; k++)                                                     \
                by[k] = y[i + k < n ? i + k : i], bx[k] = x[i + k < n ? i + k : i];            \
            v->atan2##F(by, bx, br);                                                           \
            for (k = 0; k < v->LANES && i + k < n; k++)                                        \
                r[i + k] = br[k];                                                              \
        }                                                                                      \
    }                                                                                          \
    static void eval_sincos##F(const T *x, T *s, T *c, int n)                                  \
    {                                                                                          \
        T bx[MAX_LANES], bs[MAX_LANES], bc[MAX_LANES];                                         \
        int i, k;                                                                              \
        for (i = 0; i < n; i += v->LANES) {                                                    \
            for (k = 0; k < v->LANES; k++)                                                     \
                bx[k] = x[i + k < n ? i + k : i];                                              \
            v->sincos##F(bx, bs, bc);                                                          \
            for (k = 0; k < v->LANES && i + k < n; k++)                                        \
                s[i + k] = bs[k], c[i + k] = bc[k];                                            \
        }                                                                                      \
    }
EVAL_FNS(, double, lanes)
EVAL_FNS(f, float, lanesf)
#undef EVAL_FNS

/* ---- mpmath tables: "label in... out..." with outputs as head and tail --- */

enum { MAX_ROWS = 8192 };

typedef struct {
    int n, is32[MAX_ROWS];
    double v[MAX_ROWS][6];
} table;

static int read_table(const char *dir, const char *name, int cols, table *t)
{
    t->n = read_rows(dir, name, cols, 6, t->v[0], t->is32, MAX_ROWS);
    return t->n;
}

/* sin and cos of every row of dir/name.txt ("label x sin_head sin_tail cos_head cos_tail") */
static void test_sincos_table(const char *dir, const char *name)
{
    static table t;
    static double a[MAX_ROWS], s[MAX_ROWS], c[MAX_ROWS];
    static float af[MAX_ROWS], sf[MAX_ROWS], cf[MAX_ROWS];
    worst_case ws = {0, {0, 0}}, wsf = {0, {0, 0}};
    int i, nf = 0;
    if (!read_table(dir, name, 5, &t))
        return;
    for (i = 0; i < t.n; i++) {
        a[i] = t.v[i][0];
        if (t.is32[i])
            af[nf++] = (float)a[i];
    }
    eval_sincos(a, s, c, t.n);
    eval_sincosf(af, sf, cf, nf);
    for (i = 0, nf = 0; i < t.n; i++) {
        note(&ws, ulps(s[i], t.v[i][1], t.v[i][2], 0), a[i], 0);
        note(&ws, ulps(c[i], t.v[i][3], t.v[i][4], 0), a[i], 1);
        if (t.is32[i]) {
            note(&wsf, ulps(sf[nf], t.v[i][1], t.v[i][2], 1), a[i], 0);
            note(&wsf, ulps(cf[nf], t.v[i][3], t.v[i][4], 1), a[i], 1);
            nf++;
        }
    }
    printf("sin, cos vs mpmath (%s), %d rows: %.3f ulp (double, %s at %.17g), %d rows: "
           "%.3f ulp (float, %s at %.9g)\n",
           name, t.n, ws.worst, ws.at[1] ? "cos" : "sin", ws.at[0], nf, wsf.worst,
           wsf.at[1] ? "cos" : "sin", wsf.at[0]);
    CHECK(ws.worst <= SINCOS_ULP, "sin, cos (double) within their ulp of mpmath");
    CHECK(wsf.worst <= SINCOSF_ULP, "sin, cos (float) within their ulp of mpmath");
}

static void test_mpmath(const char *dir)
{
    static table t;
    static double a[MAX_ROWS], b[MAX_ROWS], s[MAX_ROWS];
    static float af[MAX_ROWS], bf[MAX_ROWS], sf[MAX_ROWS];
    worst_case wa = {0, {0, 0}}, waf = {0, {0, 0}};
    int i, nf = 0;
    if (read_table(dir, "atan2", 4, &t)) {
        for (i = 0; i < t.n; i++) {
            a[i] = t.v[i][0], b[i] = t.v[i][1];
            if (t.is32[i])
                af[nf] = (float)a[i], bf[nf++] = (float)b[i];
        }
        eval_atan2(a, b, s, t.n);
        eval_atan2f(af, bf, sf, nf);
        for (i = 0, nf = 0; i < t.n; i++) {
            note(&wa, ulps(s[i], t.v[i][2], t.v[i][3], 0), a[i], b[i]);
            if (t.is32[i]) {
                note(&waf, ulps(sf[nf], t.v[i][2], t.v[i][3], 1), a[i], b[i]);
                nf++;
            }
        }
        printf("atan2 vs mpmath, %d rows: %.3f ulp (double, at %.17g, %.17g), %d rows: "
               "%.3f ulp (float, at %.9g, %.9g)\n",
               t.n, wa.worst, wa.at[0], wa.at[1], nf, waf.worst, waf.at[0], waf.at[1]);
        CHECK(wa.worst <= ATAN2_ULP, "atan2 (double) within its stated ulp of mpmath");
        CHECK(waf.worst <= ATAN2F_ULP, "atan2 (float) within its stated ulp of mpmath");
    }
    test_sincos_table(dir, "sincos");
    test_sincos_table(dir, "sincos_huge");
}

/* ---- random inputs of the whole range against long double ---------------- */

static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;

static unsigned long long next_random(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return rng_state >> 11;
}

/* a random double: sign, exponent uniform in [emin, emax], mantissa uniform */
static double wide(int emin, int emax)
{
    double m = 1 + (double)next_random() / 9007199254740992.0;
    double v = ldexp(m, emin + (int)(next_random() % (unsigned long long)(emax - emin + 1)));
    return next_random() & 1 ? -v : v;
}

/* the error of a float or double result against a long double reference, in ulp */
static double ulps_ld(double got, long double ref, int is_float)
{
    double head = (double)ref;
    return ulps(got, head, (double)(ref - head), is_float);
}

enum { SWEEP = 65536 };
static int sweep = SWEEP;

/* Whether the C library's sinl and cosl reduce their argument right (MinGW-w64's use a
 * pi/2 of 64 bits: thousands of ulp off near the zeros of sin and cos beyond a few turns,
 * and sinl(1e22) = 0.46); if not, sin and cos are checked against mpmath only (sincos.txt,
 * sincos_huge.txt). The true values from mpmath; volatile: GCC would fold the calls at
 * compile time. */
static volatile long double probe_1e22 = 1e22L;
static int trig_ld_right(void)
{
    return ulps_ld(-0.8522008497671888, sinl(probe_1e22), 0) < 1 &&
           ulps_ld(0.5232147853951389, cosl(probe_1e22), 0) < 1;
}

static void test_sweeps(int n)
{
    static double y[SWEEP], x[SWEEP], r[SWEEP], s[SWEEP], c[SWEEP];
    static float yf[SWEEP], xf[SWEEP], rf[SWEEP], sf[SWEEP], cf[SWEEP];
    worst_case wa = {0, {0, 0}}, waf = {0, {0, 0}}, ws = {0, {0, 0}}, wsf = {0, {0, 0}};
    int round, i, trig_ld = trig_ld_right();
    for (round = 0; round < 4; round++) {
        /* atan2: the whole range, then ratios within 2^+-8 (every reduction interval) */
        for (i = 0; i < n; i++) {
            y[i] = round < 2 ? wide(-1074, 1023) : wide(-8, 8);
            x[i] = round < 2 ? wide(-1074, 1023) : wide(-8, 8);
            yf[i] = (float)(round < 2 ? wide(-149, 127) : wide(-8, 8));
            xf[i] = (float)(round < 2 ? wide(-149, 127) : wide(-8, 8));
        }
        eval_atan2(y, x, r, n);
        eval_atan2f(yf, xf, rf, n);
        for (i = 0; i < n; i++) {
            note(&wa, ulps_ld(r[i], atan2l(y[i], x[i]), 0), y[i], x[i]);
            note(&waf, ulps_ld(rf[i], atan2l(yf[i], xf[i]), 1), yf[i], xf[i]);
        }
        if (!trig_ld)
            continue;
        /* sin, cos: within a few turns, up to the Cody-Waite reduction's limit, everywhere */
        for (i = 0; i < n; i++) {
            x[i] = round == 0 ? wide(-3, 2) : round == 1 ? wide(-30, 20) : wide(-1074, 1023);
            xf[i] = (float)(round == 0   ? wide(-3, 2)
                            : round == 1 ? wide(-30, 16)
                                         : wide(-149, 127));
        }
        eval_sincos(x, s, c, n);
        eval_sincosf(xf, sf, cf, n);
        for (i = 0; i < n; i++) {
            note(&ws, ulps_ld(s[i], sinl(x[i]), 0), x[i], 0);
            note(&ws, ulps_ld(c[i], cosl(x[i]), 0), x[i], 1);
            note(&wsf, ulps_ld(sf[i], sinl(xf[i]), 1), xf[i], 0);
            note(&wsf, ulps_ld(cf[i], cosl(xf[i]), 1), xf[i], 1);
        }
    }
    printf("atan2 vs long double, %d pairs: %.3f ulp (double, at %.17g, %.17g), "
           "%.3f ulp (float, at %.9g, %.9g)\n",
           4 * n, wa.worst, wa.at[0], wa.at[1], waf.worst, waf.at[0], waf.at[1]);
    CHECK(wa.worst <= ATAN2_ULP && waf.worst <= ATAN2F_ULP, "atan2 within its ulp, sweep");
    if (!trig_ld) {
        printf("sin, cos vs long double: not run, the C library's sinl(1e22) = %.17g and "
               "cosl(1e22) = %.17g are wrong\n",
               (double)sinl(probe_1e22), (double)cosl(probe_1e22));
        return;
    }
    printf("sin, cos vs long double, %d inputs: %.3f ulp (double, %s at %.17g), "
           "%.3f ulp (float, %s at %.9g)\n",
           4 * n, ws.worst, ws.at[1] ? "cos" : "sin", ws.at[0], wsf.worst,
           wsf.at[1] ? "cos" : "sin", wsf.at[0]);
    CHECK(ws.worst <= SINCOS_ULP && wsf.worst <= SINCOSF_ULP,
          "sin, cos within their ulp, sweep");
}

/* ---- C99's special values, bit for bit as the C library ------------------ */

static int same(double a, double b)
{
    return (isnan(a) && isnan(b)) || (a == b && !signbit(a) == !signbit(b));
}

static void test_special_values(void)
{
    const double sp[] = {0.0, -0.0, 1.0, -1.0, INFINITY, -INFINITY, NAN, 4.9e-324, -1e308};
    enum { NS = sizeof sp / sizeof sp[0] };
    double y[NS * NS], x[NS * NS], r[NS * NS], s[NS], c[NS];
    float yf[NS * NS], xf[NS * NS], rf[NS * NS], sf[NS], cf[NS], tf[NS];
    int i, j, ok = 1, okf = 1;
    for (i = 0; i < NS; i++)
        for (j = 0; j < NS; j++) {
            y[i * NS + j] = sp[i], x[i * NS + j] = sp[j];
            yf[i * NS + j] = (float)sp[i], xf[i * NS + j] = (float)sp[j];
        }
    eval_atan2(y, x, r, NS * NS);
    eval_atan2f(yf, xf, rf, NS * NS);
    for (i = 0; i < NS * NS; i++) {
        if (fabs(x[i]) < 1e-300 || isinf(x[i]) || isinf(y[i]) || y[i] == 0 || isnan(x[i] + y[i])) {
            if (!same(r[i], atan2(y[i], x[i])))
                fprintf(stderr, "  atan2(%g, %g) = %.17g, expected %.17g\n", y[i], x[i], r[i],
                        atan2(y[i], x[i]));
            ok &= same(r[i], atan2(y[i], x[i]));
            okf &= same(rf[i], atan2f(yf[i], xf[i]));
        }
    }
    CHECK(ok && okf, "atan2: zeros, infinities, NaN as C99 (bit for bit)");
    for (i = 0; i < NS; i++)
        tf[i] = (float)sp[i];
    eval_sincos(sp, s, c, NS);
    eval_sincosf(tf, sf, cf, NS);
    ok = 1;
    for (i = 0; i < NS; i++)
        if (sp[i] == 0 || isinf(sp[i]) || isnan(sp[i]))
            ok &= same(s[i], sin(sp[i])) && same(c[i], cos(sp[i])) && same(sf[i], sinf(tf[i])) &&
                  same(cf[i], cosf(tf[i]));
    CHECK(ok, "sin, cos: +-0, infinities, NaN as C99 (bit for bit)");
}

/* ---- the software FMA (c/src/simd/soft_fma.h), bit for bit -------------- */

/* the reference: the FMA instruction where the CPU has it, else the C library's fma() and
 * fmaf() where they round once (fma_reference() says which, or 0 for none) */
#if defined(QN_SIMD_AVX2)
__attribute__((target("fma"))) static double fma_instruction(double a, double b, double c)
{
    return __builtin_fma(a, b, c);
}
__attribute__((target("fma"))) static float fma_instructionf(float a, float b, float c)
{
    return __builtin_fmaf(a, b, c);
}
#define FMA_INSTRUCTION_RUNS qn_have_fma()
#else
#define fma_instruction fma
#define fma_instructionf fmaf
#define FMA_INSTRUCTION_RUNS 0
#endif
static const char *fma_reference(void)
{
    return FMA_INSTRUCTION_RUNS ? "the FMA instruction"
           : libm_fma_right()   ? "the C library's fma()"
                                : 0;
}
static double reference_fma(double a, double b, double c)
{
    return FMA_INSTRUCTION_RUNS ? fma_instruction(a, b, c) : fma(a, b, c);
}
static float reference_fmaf(float a, float b, float c)
{
    return FMA_INSTRUCTION_RUNS ? fma_instructionf(a, b, c) : fmaf(a, b, c);
}

/* a random real of exponent e (clamped to the format's range: subnormal below emin once
 * rounded to the format) and `digits` significand bits: uniform, or (one time in two) cut
 * to a random number of top bits, or those all ones, for exact products, ties and carries */
static double random_real(int e, int digits, int emin, int emax)
{
    unsigned long long frac = next_random() & ((1ULL << (digits - 1)) - 1);
    int keep = (int)(next_random() % (unsigned)digits), kind = (int)(next_random() % 4);
    if (kind >= 2)
        frac &= ~((1ULL << (digits - 1 - keep)) - 1);
    if (kind == 3)
        frac |= ((1ULL << keep) - 1) << (digits - 1 - keep);
    e = e < emin - digits + 1 ? emin - digits + 1 : e > emax ? emax : e;
    return ldexp(((double)frac / (double)(1ULL << (digits - 1)) + 1) *
                     (next_random() & 1 ? -1 : 1),
                 e);
}

static int same_fma(double got, double want)
{
    return (isnan(got) && isnan(want)) || memcmp(&got, &want, sizeof got) == 0;
}

/* n random triples of one format (digits, emin, emax) through the software FMA and the
 * reference: products of exponents over the whole range, at the subnormal boundary, at the
 * largest finite and in the middle; addends of exponents within 3 of the product's
 * (cancellation) or within 3 times the format's digits (overlap, far apart), or one time
 * in eight the rounded product negated, or moved by one ulp (cancellation to the last
 * bits, exact where the product is). counts: the triples whose reference is an exact
 * cancellation, subnormal, infinite, and those that differ. */
static void sweep_fma(int n, int digits, int emin, int emax, int is_float, int counts[4])
{
    int i, least = emin - digits + 1;
    for (i = 0; i < n; i++) {
        int pe, ea, lo, hi;
        double a, b, c, got, want;
        switch (i % 4) {
        case 0:
            pe = 2 * least + (int)(next_random() % (unsigned)(2 * (emax - least) + 1));
            break;
        case 1:
            pe = least - 8 + (int)(next_random() % (unsigned)(digits + 16));
            break;
        case 2:
            pe = emax - 4 + (int)(next_random() % 8);
            break;
        default:
            pe = -40 + (int)(next_random() % 80);
            break;
        }
        lo = pe - emax > least ? pe - emax : least;
        hi = pe - least < emax ? pe - least : emax;
        ea = lo + (int)(next_random() % (unsigned)(hi - lo + 1));
        a = random_real(ea, digits, emin, emax);
        b = random_real(pe - ea, digits, emin, emax);
        if (is_float)
            a = (float)a, b = (float)b;
        if (next_random() % 8 == 0) {
            c = is_float ? (double)-(float)(a * b) : -(a * b);
            if (next_random() & 1)
                c = is_float ? nextafterf((float)c, next_random() & 1 ? INFINITY : -INFINITY)
                             : nextafter(c, next_random() & 1 ? INFINITY : -INFINITY);
        } else {
            int spread = next_random() & 1 ? 3 : 3 * digits;
            c = random_real(pe + (int)(next_random() % (unsigned)(2 * spread + 1)) - spread,
                            digits, emin, emax);
            if (is_float)
                c = (float)c;
        }
        if (is_float) {
            got = qn_soft_fmaf((float)a, (float)b, (float)c);
            want = reference_fmaf((float)a, (float)b, (float)c);
        } else {
            got = qn_soft_fma(a, b, c);
            want = reference_fma(a, b, c);
        }
        if (!same_fma(got, want) && counts[3]++ < 5)
            fprintf(stderr, "  fma%s(%a, %a, %a) = %a, expected %a\n", is_float ? "f" : "", a,
                    b, c, got, want);
        counts[0] += want == 0 && a * b != 0;
        counts[1] += want != 0 && fabs(want) < (is_float ? FLT_MIN : DBL_MIN);
        counts[2] += isinf(want) != 0;
    }
}

static void test_soft_fma(void)
{
    static const double sp[] = {0.0,     -0.0,         1.0,          -1.0,     INFINITY,
                                -INFINITY, NAN,        DBL_MIN,      4.9e-324, DBL_MAX,
                                -DBL_MAX, 1 + 0x1p-52, 1 - 0x1p-53, 0x1p-537, -0x1p-512,
                                3.0,     0.1,          -0x1.8p-1022, 0x1p1023};
    static const float spf[] = {0.0f,     -0.0f,           1.0f,           -1.0f,    INFINITY,
                                -INFINITY, NAN,            FLT_MIN,        1e-45f,   FLT_MAX,
                                -FLT_MAX, 1 + 0x1p-23f,    1 - 0x1p-24f,   0x1p-75f, -0x1p-63f,
                                3.0f,     0.1f,            -0x1.8p-126f,   0x1p127f};
    enum { NS = sizeof sp / sizeof sp[0] };
    int i, j, k, ok = 1, okf = 1, counts[4] = {0, 0, 0, 0}, countsf[4] = {0, 0, 0, 0};
    const char *ref = fma_reference();
    if (!ref) {
        printf("soft fma: not compared, as this CPU has no FMA instruction and the C "
               "library's fma() or fmaf() rounds twice\n");
        return;
    }
    for (i = 0; i < NS; i++)
        for (j = 0; j < NS; j++)
            for (k = 0; k < NS; k++) {
                ok &= same_fma(qn_soft_fma(sp[i], sp[j], sp[k]),
                               reference_fma(sp[i], sp[j], sp[k]));
                okf &= same_fma(qn_soft_fmaf(spf[i], spf[j], spf[k]),
                                reference_fmaf(spf[i], spf[j], spf[k]));
            }
    /* the probes of libm_fma_right: a product's last bits, a cancellation */
    ok &= same_fma(qn_soft_fma(1 + 0x1p-52, 1 - 0x1p-52, -1), -0x1p-104);
    okf &= same_fma(qn_soft_fmaf(-0x1.59ea7p+0f, -0x1.bc3b26p+0f, -0x1.2c2142p+1f),
                    0x1.504e5p-23f);
    CHECK(ok && okf, "soft fma: zeros and their signs, infinities, NaN, boundaries as the "
                     "reference (bit for bit)");
    sweep_fma(16 * sweep, 53, -1022, 1023, 0, counts);
    sweep_fma(16 * sweep, 24, -126, 127, 1, countsf);
    printf("soft fma vs %s, %d triples each: %d (double), %d (float) differ; they have "
           "%d, %d exact cancellations, %d, %d subnormal results, %d, %d overflows\n",
           ref, 16 * sweep, counts[3], countsf[3], counts[0], countsf[0], counts[1], countsf[1],
           counts[2], countsf[2]);
    CHECK(counts[3] == 0 && countsf[3] == 0,
          "soft fma: the bits of the reference over random triples (double, float)");
}

#if defined(QN_SIMD_AVX2)
/* The two builds of the one-lane backend, by the software FMA and by the FMA instruction,
 * give the same bits, over inputs of the whole range. */
static void test_one_lane_builds(void)
{
    int i, same_bits = 1;
    for (i = 0; i < 2 * sweep && qn_have_fma(); i++) {
        double y = wide(-1074, 1023), x = i % 2 ? wide(-1074, 1023) : wide(-8, 8), s[2], c[2];
        float yf = (float)wide(-149, 127), xf = (float)wide(-8, 8), sf[2], cf[2];
        double r[2] = {atan2_1(y, x), atan2_1fma(y, x)};
        float rf[2] = {atan2_1f(yf, xf), atan2_1fmaf(yf, xf)};
        sincos_1(x, &s[0], &c[0]), sincos_1fma(x, &s[1], &c[1]);
        sincos_1f(xf, &sf[0], &cf[0]), sincos_1fmaf(xf, &sf[1], &cf[1]);
#define SAME_BITS(p) (memcmp(&(p)[0], &(p)[1], sizeof(p)[0]) == 0)
        same_bits &= SAME_BITS(r) && SAME_BITS(rf) && SAME_BITS(s) && SAME_BITS(c) &&
                     SAME_BITS(sf) && SAME_BITS(cf);
#undef SAME_BITS
    }
    CHECK(same_bits, "one lane: the software FMA and the FMA instruction give the same bits");
}
#define ONE_LANE_BUILDS_COMPARED qn_have_fma()
#else
static void test_one_lane_builds(void) {}
#define ONE_LANE_BUILDS_COMPARED 0
#endif

int main(int argc, char **argv)
{
    static const isa isas[] = ISA_LIST;
    size_t k;
    char *end;
    if (argc > 2) {
        long n = strtol(argv[2], &end, 10);
        if (*end != '\0' || n < 1 || n > SWEEP) {
            fprintf(stderr, "usage: test_elementary [REFERENCE_DIR [SWEEP_INPUTS 1..65536]]\n");
            return 2;
        }
        sweep = (int)n;
    }
    for (k = 0; k < sizeof isas / sizeof isas[0]; k++) {
        v = &isas[k];
        if (!v->runs()) {
            printf("test_elementary: this CPU lacks them; the functions of %s are not tested "
                   "here\n",
                   v->name);
            continue;
        }
        printf("backend: %s\n", v->name);
        test_special_values();
        /* the one-lane build by the software FMA, slow under the sanitizers, on fewer
         * inputs where test_one_lane_builds compares its bits with the FMA build's */
        test_sweeps(v->atan2 == one_atan2_1 && ONE_LANE_BUILDS_COMPARED ? (sweep + 7) / 8
                                                                        : sweep);
        if (argc > 1)
            test_mpmath(argv[1]);
    }
    test_soft_fma();
    test_one_lane_builds();
    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures != 0;
}
