/*
 * test_attitude.c — tests of the C core without Python: named cases and
 * identities (test_attitude_impl.h, in double and float), and the committed
 * mpmath reference data (tests/reference/data, path given as argv[1]).
 * Built with -std=c99 -pedantic under ASan and UBSan by `make test-c`.
 * argv[2], when given: the random inputs of each kind that every batch
 * function is compared on (test_scalar_batch.h), a million by default; the
 * emulated builds (qemu, Wine) take fewer.
 */
#include "quatnav.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define QN_PI 3.14159265358979323846

#include "../check.h"
#include "../reference_rows.h"

static long random_inputs = 1000000;

#define QN_REAL double
#define QN_S(name) name
#define QN_M(fn) fn
#define QN_MANT_DIG 53
#define QN_REAL_MAX DBL_MAX
#define QN_AXIS_ANGLE_T qn_axis_angle
#define TOL 1e-15
#define FD_H 1e-6
#define FD_TOL 1e-8
#include "test_attitude_impl.h"
#include "test_align.h"
#include "test_euler_dcm.h"
#include "test_scalar_batch.h"
#include "test_so3.h"
#include "test_jacobians.h"
#undef QN_REAL
#undef QN_S
#undef QN_M
#undef QN_MANT_DIG
#undef QN_REAL_MAX
#undef QN_AXIS_ANGLE_T
#undef TOL
#undef FD_H
#undef FD_TOL

#define QN_REAL float
#define QN_S(name) name##f
#define QN_M(fn) fn##f
#define QN_MANT_DIG 24
#define QN_REAL_MAX FLT_MAX
#define QN_AXIS_ANGLE_T qn_axis_anglef
#define TOL 1e-6
#define FD_H 1e-2
#define FD_TOL 1e-2
#include "test_attitude_impl.h"
#include "test_align.h"
#include "test_euler_dcm.h"
#include "test_scalar_batch.h"
#include "test_so3.h"
#include "test_jacobians.h"

/* ---- reference data: "label in... out..." per line, '#' comments ---- */

enum kind { ANGLES3, QUAT4, DCM9, AXIS_ANGLE4, RATE4, EULER3, LOCK, ABS, REL, EULER_BACK };

typedef struct {
    const char *file;
    int nin, nout;
    enum kind kind;
    int exact_input; /* 1: the function assumes an exact rotation matrix, so rows rounded
                        to float32 (not orthonormal to 1e-8) are no float64 test of it */
    void (*run)(const double *in, double *out); /* in: the row, inputs then references */
    void (*runf)(const float *in, float *out);
} ref_spec;

#define Q(T, a) ((T){(a)[0], (a)[1], (a)[2], (a)[3]})
#define V3(T, a) ((T){(a)[0], (a)[1], (a)[2]})

static void put_ypr(qn_ypr r, double *o) { o[0] = r.yaw, o[1] = r.pitch, o[2] = r.roll; }
static void put_yprf(qn_yprf r, float *o) { o[0] = r.yaw, o[1] = r.pitch, o[2] = r.roll; }
static void put_quat(qn_quat q, double *o) { o[0] = q.x, o[1] = q.y, o[2] = q.z, o[3] = q.w; }
static void put_quatf(qn_quatf q, float *o) { o[0] = q.x, o[1] = q.y, o[2] = q.z, o[3] = q.w; }
static void put_dcm(qn_dcm C, double *o) { memcpy(o, C.m, sizeof C.m); }
static void put_dcmf(qn_dcmf C, float *o) { memcpy(o, C.m, sizeof C.m); }
static void put_aa(qn_axis_angle r, double *o)
{
    o[0] = r.axis.x, o[1] = r.axis.y, o[2] = r.axis.z, o[3] = r.angle;
}
static void put_aaf(qn_axis_anglef r, float *o)
{
    o[0] = r.axis.x, o[1] = r.axis.y, o[2] = r.axis.z, o[3] = r.angle;
}
static qn_dcm get_dcm(const double *a) { qn_dcm C; memcpy(C.m, a, sizeof C.m); return C; }
static qn_dcmf get_dcmf(const float *a) { qn_dcmf C; memcpy(C.m, a, sizeof C.m); return C; }

/* One adapter pair per function: flat arrays in, flat arrays out. */
#define ADAPT(NAME, BODY_D, BODY_F)                                                            \
    static void NAME(const double *in, double *out) { BODY_D; }                                \
    static void NAME##f(const float *in, float *out) { BODY_F; }
ADAPT(r_quat_to_ypr, put_ypr(qn_quat_to_ypr(Q(qn_quat, in)), out),
      put_yprf(qn_quat_to_yprf(Q(qn_quatf, in)), out))
ADAPT(r_ypr_to_quat, put_quat(qn_ypr_to_quat(V3(qn_ypr, in)), out),
      put_quatf(qn_ypr_to_quatf(V3(qn_yprf, in)), out))
ADAPT(r_quat_to_dcm, put_dcm(qn_quat_to_dcm(Q(qn_quat, in)), out),
      put_dcmf(qn_quat_to_dcmf(Q(qn_quatf, in)), out))
ADAPT(r_dcm_to_quat, put_quat(qn_dcm_to_quat(get_dcm(in)), out),
      put_quatf(qn_dcm_to_quatf(get_dcmf(in)), out))
ADAPT(r_dcm_to_quat_nearest, put_quat(qn_dcm_to_quat_nearest(get_dcm(in)), out),
      put_quatf(qn_dcm_to_quat_nearestf(get_dcmf(in)), out))
ADAPT(r_ypr_to_dcm, put_dcm(qn_ypr_to_dcm(V3(qn_ypr, in)), out),
      put_dcmf(qn_ypr_to_dcmf(V3(qn_yprf, in)), out))
ADAPT(r_dcm_to_ypr, put_ypr(qn_dcm_to_ypr(get_dcm(in)), out),
      put_yprf(qn_dcm_to_yprf(get_dcmf(in)), out))
ADAPT(r_axis_angle_to_quat, put_quat(qn_axis_angle_to_quat(V3(qn_vec3, in), in[3]), out),
      put_quatf(qn_axis_angle_to_quatf(V3(qn_vec3f, in), in[3]), out))
ADAPT(r_quat_to_axis_angle, put_aa(qn_quat_to_axis_angle(Q(qn_quat, in)), out),
      put_aaf(qn_quat_to_axis_anglef(Q(qn_quatf, in)), out))
ADAPT(r_quat_rate, put_quat(qn_quat_rate(Q(qn_quat, in), V3(qn_vec3, in + 4)), out),
      put_quatf(qn_quat_ratef(Q(qn_quatf, in), V3(qn_vec3f, in + 4)), out))

/* Euler rows start with the sequence: axis indices and the extrinsic flag */
static qn_euler_seq seq_of(const double *in)
{
    qn_euler_seq s;
    s.axis[0] = (int)in[0], s.axis[1] = (int)in[1], s.axis[2] = (int)in[2];
    s.extrinsic = (int)in[3];
    return s;
}
static qn_euler_seq seq_off(const float *in)
{
    double d[4] = {in[0], in[1], in[2], in[3]};
    return seq_of(d);
}
static void put_euler(qn_euler r, double *o) { o[0] = r.first, o[1] = r.second, o[2] = r.third; }
static void put_eulerf(qn_eulerf r, float *o) { o[0] = r.first, o[1] = r.second, o[2] = r.third; }
static void put_vec3(qn_vec3 v, double *o) { o[0] = v.x, o[1] = v.y, o[2] = v.z; }
static void put_vec3f(qn_vec3f v, float *o) { o[0] = v.x, o[1] = v.y, o[2] = v.z; }
ADAPT(r_quat_to_euler, put_euler(qn_quat_to_euler(Q(qn_quat, in + 4), seq_of(in)), out),
      put_eulerf(qn_quat_to_eulerf(Q(qn_quatf, in + 4), seq_off(in)), out))
ADAPT(r_euler_to_quat, put_quat(qn_euler_to_quat((qn_euler){in[4], in[5], in[6]}, seq_of(in)), out),
      put_quatf(qn_euler_to_quatf((qn_eulerf){in[4], in[5], in[6]}, seq_off(in)), out))
/* gimbal_locked at the reference distance d (in[11]) times 1 +- 1e-12 (float: 1e-5)
 * and at 0: must give 1, 0 (for d > 0) and (d == 0) */
#define LOCK_AT(FN, T, QT, SEQ, REL)                                                          \
    do {                                                                                       \
        T d = in[11];                                                                          \
        out[0] = (T)FN(Q(QT, in + 4), SEQ(in), d * (1 + (T)REL));                              \
        out[1] = d > 0 ? (T)FN(Q(QT, in + 4), SEQ(in), d * (1 - (T)REL)) : 0;                  \
        out[2] = (T)FN(Q(QT, in + 4), SEQ(in), 0);                                             \
    } while (0)
ADAPT(r_dcm_to_euler, put_euler(qn_dcm_to_euler(get_dcm(in + 4), seq_of(in)), out),
      put_eulerf(qn_dcm_to_eulerf(get_dcmf(in + 4), seq_off(in)), out))
ADAPT(r_euler_to_dcm, put_dcm(qn_euler_to_dcm((qn_euler){in[4], in[5], in[6]}, seq_of(in)), out),
      put_dcmf(qn_euler_to_dcmf((qn_eulerf){in[4], in[5], in[6]}, seq_off(in)), out))
ADAPT(r_gimbal_locked, LOCK_AT(qn_gimbal_locked, double, qn_quat, seq_of, 1e-12),
      LOCK_AT(qn_gimbal_lockedf, float, qn_quatf, seq_off, 1e-5))
ADAPT(r_quat_to_mrp, put_vec3(qn_quat_to_mrp(Q(qn_quat, in)), out),
      put_vec3f(qn_quat_to_mrpf(Q(qn_quatf, in)), out))
ADAPT(r_mrp_to_quat, put_quat(qn_mrp_to_quat(V3(qn_vec3, in)), out),
      put_quatf(qn_mrp_to_quatf(V3(qn_vec3f, in)), out))
ADAPT(r_quat_to_gibbs, put_vec3(qn_quat_to_gibbs(Q(qn_quat, in)), out),
      put_vec3f(qn_quat_to_gibbsf(Q(qn_quatf, in)), out))
ADAPT(r_gibbs_to_quat, put_quat(qn_gibbs_to_quat(V3(qn_vec3, in)), out),
      put_quatf(qn_gibbs_to_quatf(V3(qn_vec3f, in)), out))

/* the batch functions, one element at a time: the vector code, padded as for a tail */
#define BATCH1(NAME, IN_T, OUT_T, GET, PUT, S)                                                \
    {                                                                                          \
        IN_T a_ = GET;                                                                         \
        OUT_T r_;                                                                              \
        qn_##NAME##_n##S(&a_, &r_, 1);                                                         \
        PUT(r_, out);                                                                          \
    }
ADAPT(b_quat_to_ypr, BATCH1(quat_to_ypr, qn_quat, qn_ypr, Q(qn_quat, in), put_ypr, ),
      BATCH1(quat_to_ypr, qn_quatf, qn_yprf, Q(qn_quatf, in), put_yprf, f))
ADAPT(b_ypr_to_quat, BATCH1(ypr_to_quat, qn_ypr, qn_quat, V3(qn_ypr, in), put_quat, ),
      BATCH1(ypr_to_quat, qn_yprf, qn_quatf, V3(qn_yprf, in), put_quatf, f))
ADAPT(b_quat_to_dcm, BATCH1(quat_to_dcm, qn_quat, qn_dcm, Q(qn_quat, in), put_dcm, ),
      BATCH1(quat_to_dcm, qn_quatf, qn_dcmf, Q(qn_quatf, in), put_dcmf, f))
ADAPT(b_dcm_to_quat, BATCH1(dcm_to_quat, qn_dcm, qn_quat, get_dcm(in), put_quat, ),
      BATCH1(dcm_to_quat, qn_dcmf, qn_quatf, get_dcmf(in), put_quatf, f))
ADAPT(b_ypr_to_dcm, BATCH1(ypr_to_dcm, qn_ypr, qn_dcm, V3(qn_ypr, in), put_dcm, ),
      BATCH1(ypr_to_dcm, qn_yprf, qn_dcmf, V3(qn_yprf, in), put_dcmf, f))
ADAPT(b_dcm_to_ypr, BATCH1(dcm_to_ypr, qn_dcm, qn_ypr, get_dcm(in), put_ypr, ),
      BATCH1(dcm_to_ypr, qn_dcmf, qn_yprf, get_dcmf(in), put_yprf, f))
#define BATCH_SEQ1(NAME, IN_T, OUT_T, GET, SEQ, PUT, S)                                       \
    {                                                                                          \
        IN_T a_ = GET;                                                                         \
        OUT_T r_;                                                                              \
        qn_##NAME##_n##S(&a_, SEQ(in), &r_, 1);                                                \
        PUT(r_, out);                                                                          \
    }
ADAPT(b_quat_to_euler,
      BATCH_SEQ1(quat_to_euler, qn_quat, qn_euler, Q(qn_quat, in + 4), seq_of, put_euler, ),
      BATCH_SEQ1(quat_to_euler, qn_quatf, qn_eulerf, Q(qn_quatf, in + 4), seq_off, put_eulerf,
                 f))
ADAPT(b_euler_to_quat,
      BATCH_SEQ1(euler_to_quat, qn_euler, qn_quat, ((qn_euler){in[4], in[5], in[6]}), seq_of,
                 put_quat, ),
      BATCH_SEQ1(euler_to_quat, qn_eulerf, qn_quatf, ((qn_eulerf){in[4], in[5], in[6]}),
                 seq_off, put_quatf, f))

static const ref_spec refs[] = {
    {"quat_to_ypr", 4, 3, ANGLES3, 0, r_quat_to_ypr, r_quat_to_yprf},
    {"ypr_to_quat", 3, 4, QUAT4, 0, r_ypr_to_quat, r_ypr_to_quatf},
    {"quat_to_dcm", 4, 9, DCM9, 0, r_quat_to_dcm, r_quat_to_dcmf},
    {"dcm_to_quat", 9, 4, QUAT4, 1, r_dcm_to_quat, r_dcm_to_quatf},
    {"dcm_to_quat", 9, 4, QUAT4, 0, r_dcm_to_quat_nearest, r_dcm_to_quat_nearestf},
    {"ypr_to_dcm", 3, 9, DCM9, 0, r_ypr_to_dcm, r_ypr_to_dcmf},
    {"dcm_to_ypr", 9, 3, ANGLES3, 1, r_dcm_to_ypr, r_dcm_to_yprf},
    {"axis_angle_to_quat", 4, 4, QUAT4, 0, r_axis_angle_to_quat, r_axis_angle_to_quatf},
    {"quat_to_axis_angle", 4, 4, AXIS_ANGLE4, 0, r_quat_to_axis_angle, r_quat_to_axis_anglef},
    {"quat_rate", 7, 4, RATE4, 0, r_quat_rate, r_quat_ratef},
    {"quat_to_euler", 8, 4, EULER3, 0, r_quat_to_euler, r_quat_to_eulerf},
    {"quat_to_euler", 8, 4, LOCK, 0, r_gimbal_locked, r_gimbal_lockedf},
    {"euler_to_quat", 7, 4, QUAT4, 0, r_euler_to_quat, r_euler_to_quatf},
    {"quat_to_mrp", 4, 3, ABS, 0, r_quat_to_mrp, r_quat_to_mrpf},
    {"mrp_to_quat", 3, 4, ABS, 0, r_mrp_to_quat, r_mrp_to_quatf},
    {"quat_to_gibbs", 4, 3, REL, 0, r_quat_to_gibbs, r_quat_to_gibbsf},
    {"gibbs_to_quat", 3, 4, ABS, 0, r_gibbs_to_quat, r_gibbs_to_quatf},
    {"euler_dcm", 13, 3, EULER_BACK, 1, r_dcm_to_euler, r_dcm_to_eulerf},
    {"euler_dcm_matrix", 7, 9, DCM9, 0, r_euler_to_dcm, r_euler_to_dcmf},

    {"quat_to_ypr", 4, 3, ANGLES3, 0, b_quat_to_ypr, b_quat_to_yprf},
    {"ypr_to_quat", 3, 4, QUAT4, 0, b_ypr_to_quat, b_ypr_to_quatf},
    {"quat_to_dcm", 4, 9, DCM9, 0, b_quat_to_dcm, b_quat_to_dcmf},
    {"dcm_to_quat", 9, 4, QUAT4, 1, b_dcm_to_quat, b_dcm_to_quatf},
    {"ypr_to_dcm", 3, 9, DCM9, 0, b_ypr_to_dcm, b_ypr_to_dcmf},
    {"dcm_to_ypr", 9, 3, ANGLES3, 1, b_dcm_to_ypr, b_dcm_to_yprf},
    {"quat_to_euler", 8, 4, EULER3, 0, b_quat_to_euler, b_quat_to_eulerf},
    {"euler_to_quat", 7, 4, QUAT4, 0, b_euler_to_quat, b_euler_to_quatf},
};

static double wrap_pi(double a) { return fabs(remainder(a, 2 * QN_PI)); }

/* error of got against the reference ref, as README.md (Accuracy) defines it per kind; pi is the
 * working precision's (float pi is above the real one) */
static double ref_error(enum kind kind, int nout, double pi, const double *in, const double *got,
                        const double *ref)
{
    double e = 0, dot = 0, s;
    int i;
    switch (kind) {
    case ANGLES3:
        for (i = 0; i < 3; i++)
            e = fmax(e, wrap_pi(got[i] - ref[i]));
        if (!(got[0] > -pi && got[0] <= pi && got[2] > -pi && got[2] <= pi &&
              fabs(got[1]) <= pi / 2))
            e = INFINITY;
        return e;
    case QUAT4:
        for (i = 0; i < 4; i++)
            dot += got[i] * ref[i];
        s = dot < 0 ? -1 : 1;
        for (i = 0; i < 4; i++)
            e = fmax(e, fabs(got[i] - s * ref[i]));
        return e;
    case DCM9:
        for (i = 0; i < 9; i++)
            e = fmax(e, fabs(got[i] - ref[i]));
        return e;
    case AXIS_ANGLE4:
        e = fabs(got[3] - ref[3]);
        if (ref[3] != 0) { /* the axis is undefined at angle 0 and signless at pi */
            for (i = 0; i < 3; i++)
                dot += got[i] * ref[i];
            s = dot < 0 && fabs(ref[3] - QN_PI) < 1e-6 ? -1 : 1;
            for (i = 0; i < 3; i++)
                e = fmax(e, fabs(got[i] - s * ref[i]));
        }
        return e;
    case EULER3: /* in: the sequence, then q; middle in [0, pi] when first == third axis */
        for (i = 0; i < 3; i++)
            e = fmax(e, wrap_pi(got[i] - ref[i]));
        if (!(got[0] > -pi && got[0] <= pi && got[2] > -pi && got[2] <= pi &&
              (in[0] == in[2] ? got[1] >= 0 && got[1] <= pi : fabs(got[1]) <= pi / 2)))
            e = INFINITY;
        return e;
    case EULER_BACK: /* in: the sequence, then C; near the lock the first and third angles
                      * are ill-conditioned: the middle one, the backward error, the lock rule */
    {
        qn_euler a;
        qn_dcm B;
        a.first = got[0], a.second = got[1], a.third = got[2];
        B = qn_euler_to_dcm(a, seq_of(in));
        e = fabs(got[1] - ref[1]);
        for (i = 0; i < 9; i++)
            e = fmax(e, fabs(B.m[i / 3][i % 3] - in[4 + i]));
        if ((ref[2] == 0 && got[2] != 0) ||
            !(got[0] > -pi && got[0] <= pi && got[2] > -pi && got[2] <= pi &&
              (in[0] == in[2] ? got[1] >= 0 && got[1] <= pi : fabs(got[1]) <= pi / 2)))
            e = INFINITY;
        return e;
    }
    case LOCK: /* see r_gimbal_locked */
        return got[0] == 1 && got[1] == 0 && got[2] == (ref[3] == 0) ? 0 : INFINITY;
    case ABS: /* no sign freedom (MRP, mrp_to_quat; gibbs_to_quat has w > 0) */
        for (i = 0; i < nout; i++)
            e = fmax(e, fabs(got[i] - ref[i]));
        return e;
    case REL: /* relative to max(1, |ref|); infinities exactly */
        for (i = 0; i < nout; i++)
            dot += ref[i] * ref[i];
        for (i = 0; i < nout; i++)
            e = fmax(e, isinf(ref[i]) ? (got[i] == ref[i] ? 0 : INFINITY)
                                      : fabs(got[i] - ref[i]) / fmax(1, sqrt(dot)));
        return isnan(e) ? INFINITY : e;
    case RATE4:
        s = sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2] + in[3] * in[3]) *
            sqrt(in[4] * in[4] + in[5] * in[5] + in[6] * in[6]);
        for (i = 0; i < 4; i++)
            e = fmax(e, fabs(got[i] - ref[i]));
        return e / fmax(s, 1e-300);
    }
    return INFINITY;
}

static double tolerance(enum kind kind, int is_float)
{
    if (is_float)
        return 1e-6;
    return kind == ANGLES3 || kind == EULER3 || kind == EULER_BACK ? 2e-15 : kind == AXIS_ANGLE4 ? 2e-15 : 1e-15;
}

static void test_reference_file(const char *dir, const ref_spec *spec)
{
    char path[1024], line[8192];
    FILE *f;
    int rows = 0, rows_f = 0;
    double worst = 0, worst_f = 0;
    snprintf(path, sizeof path, "%s/%s.txt", dir, spec->file);
    f = fopen(path, "r");
    CHECK(f != NULL, path);
    if (f == NULL)
        return;
    while (fgets(line, sizeof line, f)) {
        double v[32], got[16], gotd[16];
        float vf[32], gf[16];
        char *p = line, *end, *label;
        int n = 0, i, is_f32;
        double e;
        if (line[0] == '#' || line[0] == '\n')
            continue;
        label = strtok(p, " ");
        p = label + strlen(label) + 1;
        while (n < 32) {
            v[n] = strtod(p, &end);
            if (end == p)
                break;
            p = end;
            n++;
        }
        CHECK(n == spec->nin + spec->nout, "reference row has the file's column count");
        if (n != spec->nin + spec->nout)
            continue;
        is_f32 = strncmp(label, "f32_", 4) == 0;
        if (!(is_f32 && spec->exact_input)) {
            spec->run(v, got);
            e = ref_error(spec->kind, spec->nout, QN_PI, v, got, v + spec->nin);
            rows++;
            worst = fmax(worst, e);
            if (!(e <= tolerance(spec->kind, 0)) && failures < 20)
                fprintf(stderr, "  %s %s double: error %.3g\n", spec->file, label, e);
            CHECK(e <= tolerance(spec->kind, 0), "double within the reference tolerance");
        }
        if (!is_f32)
            continue;
        for (i = 0; i < spec->nin + spec->nout; i++) /* the references too, for LOCK */
            vf[i] = (float)v[i];
        spec->runf(vf, gf);
        for (i = 0; i < spec->nout; i++)
            gotd[i] = gf[i];
        e = ref_error(spec->kind, spec->nout, (float)QN_PI, v, gotd, v + spec->nin);
        rows_f++;
        worst_f = fmax(worst_f, e);
        if (!(e <= tolerance(spec->kind, 1)) && failures < 20)
            fprintf(stderr, "  %s %s float: error %.3g\n", spec->file, label, e);
        CHECK(e <= tolerance(spec->kind, 1), "float within the reference tolerance");
    }
    fclose(f);
    CHECK(rows > 0, "reference file has rows");
    printf("reference %-20s %-6s %4d rows, max error %.2e (double), %4d rows %.2e (float)\n",
           spec->file, spec->run == b_quat_to_ypr || spec->run == b_ypr_to_quat ||
                               spec->run == b_quat_to_dcm || spec->run == b_dcm_to_quat ||
                               spec->run == b_ypr_to_dcm || spec->run == b_dcm_to_ypr ||
                               spec->run == b_quat_to_euler || spec->run == b_euler_to_quat
                           ? "batch"
                           : "",
           rows, worst, rows_f, worst_f);
}

/* Coning motion (cone half-angle a, rate W): q(t) = [0, sin(a/2) cos Wt, sin(a/2) sin Wt,
 * cos(a/2)], body rate [-2W sin^2(a/2), -W sin a sin Wt, W sin a cos Wt] (docs/CONVENTIONS.md).
 * 10 degrees at 2 Hz for 10 s at 100 Hz: RK4 on the sampled rates and the coning-corrected
 * increments must both stay within 2e-6 rad of it. */
enum { CONE_N = 1001 };
static void test_coning(void)
{
    static qn_vec3 omega[CONE_N], dtheta[CONE_N - 1];
    static double t[CONE_N];
    static qn_quat q_rk4[CONE_N], q_dt[CONE_N - 1];
    const double a = 10 * QN_PI / 180, W = 2 * QN_PI * 2, dt = 0.01, s = sin(a / 2);
    double worst_rk4 = 0, worst_dt = 0;
    qn_quat q0 = {0, s, 0, cos(a / 2)};
    int k;
    for (k = 0; k < CONE_N; k++) {
        t[k] = k * dt;
        omega[k].x = -2 * W * s * s;
        omega[k].y = -W * sin(a) * sin(W * t[k]);
        omega[k].z = W * sin(a) * cos(W * t[k]);
        if (k > 0) {
            dtheta[k - 1].x = -2 * W * s * s * dt;
            dtheta[k - 1].y = sin(a) * (cos(W * t[k]) - cos(W * t[k - 1]));
            dtheta[k - 1].z = sin(a) * (sin(W * t[k]) - sin(W * t[k - 1]));
        }
    }
    qn_integrate_rk4(q0, omega, t, CONE_N, q_rk4);
    qn_apply_delta_theta(q0, dtheta, CONE_N - 1, 1, q_dt);
    for (k = 0; k < CONE_N; k++) {
        qn_quat exact = {0, s * cos(W * t[k]), s * sin(W * t[k]), cos(a / 2)};
        worst_rk4 = fmax(worst_rk4, qn_angle_between(q_rk4[k], exact));
        if (k > 0)
            worst_dt = fmax(worst_dt, qn_angle_between(q_dt[k - 1], exact));
    }
    printf("coning 10 deg, 2 Hz, 10 s at 100 Hz: rk4 %.2e rad, delta-theta %.2e rad\n", worst_rk4,
           worst_dt);
    CHECK(worst_rk4 <= 2e-6, "coning: integrate_rk4 within 2e-6 rad");
    CHECK(worst_dt <= 2e-6, "coning: apply_delta_theta within 2e-6 rad");
}

int main(int argc, char **argv)
{
    size_t k;
    char *end;
    if (argc > 2) {
        random_inputs = strtol(argv[2], &end, 10);
        if (*end != '\0' || random_inputs < 1) {
            fprintf(stderr, "usage: test_attitude [REFERENCE_DIR [RANDOM_INPUTS >= 1]]\n");
            return 2;
        }
    }
    test_all();
    test_allf();
    test_align();
    test_alignf();
    test_euler_dcm();
    test_euler_dcmf();
    test_coning();
    test_so3(argc > 1 ? argv[1] : NULL);
    test_so3f(argc > 1 ? argv[1] : NULL);
    test_jacobians();
    test_jacobiansf();
    test_scalar_batch(argc > 1 ? argv[1] : NULL);
    test_scalar_batchf(argc > 1 ? argv[1] : NULL);
    test_scalar_batch_vectors(argc > 1 ? argv[1] : NULL);
    test_scalar_batch_vectorsf(argc > 1 ? argv[1] : NULL);
    if (argc > 1)
        for (k = 0; k < sizeof refs / sizeof refs[0]; k++)
            test_reference_file(argv[1], &refs[k]);
    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures != 0;
}
