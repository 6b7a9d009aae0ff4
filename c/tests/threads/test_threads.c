/*
 * test_threads.c — the core on several threads at once gives what it gives on
 * one: stream parsers, each its own qn_vn_stream, fed the same log in chunks of
 * different sizes, and the batch functions, each thread on its own slice of
 * one output (as the extension's gufunc loops share an array). Built with
 * ASan/UBSan in make test-c, and with TSan in make test-tsan where the
 * compiler has it: the core has no global state, so nothing here may race.
 */
#define _POSIX_C_SOURCE 200809L
#include "quatnav.h"
#include "quatnav_vn.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"

#define THREADS 4
#define LOG_BYTES 200000
#define BATCH 40000

static unsigned char log_bytes[LOG_BYTES];
static size_t log_length;

/* ASCII sentences with valid and bad checksums, binary packets, junk */
static void make_log(void)
{
    const size_t time_startup = (size_t)qn_vn_binary_index(QN_VN_GROUP_COMMON, 0);
    unsigned char packet[64];
    char body[96];
    unsigned long k;
    for (k = 0; log_length + 200 < LOG_BYTES; k++) {
        int n = snprintf(body, sizeof body, "VNYPR,%+08.3f,%+07.3f,%+08.3f", (double)(k % 360),
                         (double)(k % 90) / 3.0, -(double)(k % 177));
        unsigned sum = qn_vn_checksum8((const unsigned char *)body, (size_t)n) ^ (k % 11 == 0);
        log_length += (size_t)sprintf((char *)log_bytes + log_length, "$%s*%02X\r\n", body, sum);
        if (k % 3 == 0) {
            unsigned long long t = k * 10000000ull;
            size_t len = qn_vn_binary_write(&time_startup, 1, NULL, &t, packet, sizeof packet);
            if (len == 0)
                break;
            memcpy(log_bytes + log_length, packet, len);
            log_length += len;
        }
        if (k % 17 == 0)
            log_length += (size_t)sprintf((char *)log_bytes + log_length, "junk\n");
    }
}

/* FNV-1a over the parts of the events that a caller sees */
typedef struct {
    unsigned long long hash;
    unsigned long events, ascii, binary, rejected;
} digest;

static void mix(digest *d, const void *p, size_t n)
{
    const unsigned char *b = p;
    size_t i;
    for (i = 0; i < n; i++)
        d->hash = (d->hash ^ b[i]) * 1099511628211ull;
}

static void add_event(digest *d, const qn_vn_event *ev)
{
    mix(d, &ev->kind, sizeof ev->kind);
    mix(d, &ev->offset, sizeof ev->offset);
    mix(d, &ev->line, sizeof ev->line);
    mix(d, &ev->length, sizeof ev->length);
    mix(d, ev->bytes, ev->length);
    d->events++;
    if (ev->kind == QN_VN_EVENT_ASCII) {
        mix(d, ev->ascii.v, (size_t)ev->ascii.n * sizeof ev->ascii.v[0]);
        d->ascii++;
    } else if (ev->kind == QN_VN_EVENT_BINARY) {
        d->binary++;
    } else {
        mix(d, &ev->reason, sizeof ev->reason);
        d->rejected++;
    }
}

typedef struct {
    size_t chunk;
    digest d;
} parse_job;

static void *parse(void *arg)
{
    parse_job *job = arg;
    qn_vn_stream st;
    qn_vn_event ev;
    size_t pos = 0;
    memset(&job->d, 0, sizeof job->d);
    job->d.hash = 14695981039346656037ull;
    qn_vn_stream_init(&st, 0);
    while (pos < log_length) {
        size_t n = log_length - pos < job->chunk ? log_length - pos : job->chunk;
        pos += qn_vn_push(&st, log_bytes + pos, n);
        while (qn_vn_next(&st, &ev))
            add_event(&job->d, &ev);
    }
    qn_vn_finish(&st);
    while (qn_vn_next(&st, &ev))
        add_event(&job->d, &ev);
    return NULL;
}

static void test_parsers_on_threads(void)
{
    static const size_t chunks[THREADS] = {1, 7, 4096, LOG_BYTES};
    parse_job alone, jobs[THREADS];
    pthread_t t[THREADS];
    int k, round;
    alone.chunk = 4096;
    for (k = 0; k < THREADS; k++)
        jobs[k].chunk = chunks[k];
    parse(&alone);
    CHECK(alone.d.ascii > 1000 && alone.d.binary > 500 && alone.d.rejected > 100,
          "the log has records of every kind");
    for (round = 0; round < 3; round++) {
        for (k = 0; k < THREADS; k++)
            CHECK(pthread_create(&t[k], NULL, parse, &jobs[k]) == 0, "a parser's thread");
        for (k = 0; k < THREADS; k++) {
            pthread_join(t[k], NULL);
            CHECK(jobs[k].d.hash == alone.d.hash && jobs[k].d.events == alone.d.events,
                  "a parser on a thread gives the single-thread events");
        }
    }
}

static qn_quat p[BATCH], q[BATCH];
static qn_quatf qf[BATCH];
static qn_ypr ypr_alone[BATCH], ypr[BATCH];
static qn_quat prod_alone[BATCH], prod[BATCH];
static qn_dcmf dcm_alone[BATCH], dcm[BATCH];

typedef struct {
    size_t begin, end;
} slice;

static void *batch(void *arg)
{
    const slice *s = arg;
    const size_t n = s->end - s->begin;
    qn_quat_to_ypr_n(q + s->begin, ypr + s->begin, n);
    qn_multiply_n(p + s->begin, q + s->begin, prod + s->begin, n);
    qn_quat_to_dcm_nf(qf + s->begin, dcm + s->begin, n);
    return NULL;
}

static void test_batches_on_threads(void)
{
    pthread_t t[THREADS];
    slice s[THREADS];
    size_t i;
    int k, round;
    /* a spread of attitudes, with the special cases the batch code hands to the
     * single-value functions: identity, zero, gimbal lock */
    for (i = 0; i < BATCH; i++) {
        const double a = 0.37 * (double)i, b = 0.011 * (double)i;
        q[i].x = sin(a) * cos(b);
        q[i].y = cos(a) * sin(3.0 * b);
        q[i].z = sin(b) * 0.5;
        q[i].w = cos(a + b);
        p[i].x = q[i].w, p[i].y = -q[i].z, p[i].z = q[i].x, p[i].w = q[i].y;
        qf[i].x = (float)q[i].x, qf[i].y = (float)q[i].y;
        qf[i].z = (float)q[i].z, qf[i].w = (float)q[i].w;
    }
    q[1].x = q[1].y = q[1].z = 0.0, q[1].w = 1.0;
    q[2].x = q[2].y = q[2].z = q[2].w = 0.0;
    q[3].x = 0.0, q[3].y = sqrt(0.5), q[3].z = 0.0, q[3].w = sqrt(0.5);
    qn_quat_to_ypr_n(q, ypr_alone, BATCH);
    qn_multiply_n(p, q, prod_alone, BATCH);
    qn_quat_to_dcm_nf(qf, dcm_alone, BATCH);
    for (round = 0; round < 3; round++) {
        /* uneven slices, a different cut each round */
        for (k = 0; k < THREADS; k++) {
            const size_t size = BATCH / THREADS + 37 * (size_t)round - 13 * (size_t)k;
            s[k].begin = k == 0 ? 0 : s[k - 1].end;
            s[k].end = k + 1 == THREADS ? BATCH : s[k].begin + size;
        }
        memset(ypr, 0, sizeof ypr);
        memset(prod, 0, sizeof prod);
        memset(dcm, 0, sizeof dcm);
        for (k = 0; k < THREADS; k++)
            CHECK(pthread_create(&t[k], NULL, batch, &s[k]) == 0, "a batch's thread");
        for (k = 0; k < THREADS; k++)
            pthread_join(t[k], NULL);
        CHECK(!memcmp(ypr, ypr_alone, sizeof ypr), "quat_to_ypr_n on threads, bit for bit");
        CHECK(!memcmp(prod, prod_alone, sizeof prod), "multiply_n on threads, bit for bit");
        CHECK(!memcmp(dcm, dcm_alone, sizeof dcm), "quat_to_dcm_nf on threads, bit for bit");
    }
}

int main(void)
{
    make_log();
    test_parsers_on_threads();
    test_batches_on_threads();
    printf("test_threads: %d checks, %d failures (%s batches)\n", checks, failures, qn_batch_isa());
    return failures != 0;
}
