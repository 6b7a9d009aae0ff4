/*
 * x86.h — the vector operations that AVX2 and AVX-512 spell alike, by the
 * backend's intrinsic prefix QN_VP and its width QN_W: included by avx2.h and
 * avx512.h after they define those (and undefined with theirs by end.h). Not a
 * public header.
 */
#define V_LOADU(p) QN_VP(loadu)(p)
#define V_STOREU(p, v) QN_VP(storeu)(p, v)
#define V_ADD(a, b) QN_VP(add)(a, b)
#define V_SUB(a, b) QN_VP(sub)(a, b)
#define V_MUL(a, b) QN_VP(mul)(a, b)
#define V_DIV(a, b) QN_VP(div)(a, b)
#define V_SQRT(a) QN_VP(sqrt)(a)
#define V_FMA(a, b, c) QN_VP(fmadd)(a, b, c)   /* a b + c, rounded once */
#define V_FNMA(a, b, c) QN_VP(fnmadd)(a, b, c) /* c - a b, rounded once */
#define V_FMS(a, b, c) QN_VP(fmsub)(a, b, c)   /* a b - c, rounded once */
#define V_MIN(a, b) QN_VP(min)(a, b) /* b if either is NaN */
#define V_MAX(a, b) QN_VP(max)(a, b) /* b if either is NaN */
#define M_ALL_BITS ((1 << QN_W) - 1)
