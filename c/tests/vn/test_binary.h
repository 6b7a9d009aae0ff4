/*
 * test_binary.h — the binary protocol of every group (included by test_vn.c):
 * the table against the layout sizes, each field written and read back, the
 * GNSS3 group byte and extension words, the variable-length GNSS fields,
 * fields no source settles, and the stream's events whatever the chunking.
 */
#ifndef QN_TEST_BINARY_H
#define QN_TEST_BINARY_H

#include "../../src/vn/vn_private.h" /* the layout sizes the table must fill */

/* value j of a test field: a float exact in float32, or an integer in range
 * for its type (signed ones negative) */
static void sample_value(qn_vn_wire_type t, int j, double *f, unsigned long long *u)
{
    if (t == QN_VN_F32 || t == QN_VN_F64)
        *f = (t == QN_VN_F64 ? 1e-9 : 0.0) - 1.25 + 0.5 * j; /* f64 keeps the 1e-9 */
    else if (t == QN_VN_I8 || t == QN_VN_I16)
        *u = (unsigned long long)(-1 - j); /* two's complement */
    else
        *u = t == QN_VN_U64 ? 0xF000000000000001ull + (unsigned)j : (unsigned long long)(3 + j);
}

/* the events of data[0..n) pushed chunk bytes at a time, as one number per
 * event (kind, reason, length) into digest; returns the number of events */
static size_t binary_events(const unsigned char *data, size_t n, size_t chunk,
                            unsigned long long *digest, int *kinds)
{
    static qn_vn_stream st;
    qn_vn_event ev;
    size_t pos = 0, count = 0;
    *digest = 0;
    qn_vn_stream_init(&st, 0);
    for (;;) {
        while (qn_vn_next(&st, &ev)) {
            *digest = *digest * 1000003u + (unsigned long long)ev.kind * 1000u +
                      (unsigned long long)ev.reason * 100000u + ev.length + ev.offset;
            if (kinds != NULL && count < 64)
                kinds[count] = ev.kind == QN_VN_EVENT_BINARY ? 0 : ev.reason;
            count++;
        }
        if (pos == n)
            break;
        pos += qn_vn_push(&st, data + pos, n - pos < chunk ? n - pos : chunk);
    }
    qn_vn_finish(&st);
    while (qn_vn_next(&st, &ev)) {
        *digest = *digest * 1000003u + (unsigned long long)ev.kind * 1000u + ev.length;
        if (kinds != NULL && count < 64)
            kinds[count] = ev.kind == QN_VN_EVENT_BINARY ? 0 : ev.reason;
        count++;
    }
    return count;
}

/* a hand-made packet: header bytes h[0..nh), payload of np zero bytes, CRC */
static size_t raw_packet(const unsigned char *h, size_t nh, size_t np, unsigned char *out)
{
    unsigned crc;
    memcpy(out, h, nh);
    memset(out + nh, 0, np);
    crc = qn_vn_crc16(out + 1, nh + np - 1);
    out[nh + np] = (unsigned char)(crc >> 8);
    out[nh + np + 1] = (unsigned char)(crc & 0xFFu);
    return nh + np + 2;
}

static void test_binary_table(void)
{
    size_t nf, k, j;
    const qn_vn_field_info *t = qn_vn_binary_fields(&nf);
    int groups_seen = 0;
    for (k = 0; k < nf; k++) {
        qn_vn_slot s[16];
        const int n = qn_vn_binary_plan(k, s);
        size_t end = 0;
        int i;
        for (i = 0; i < n; i++)
            if (s[i].at + (size_t)qn_vn_wire_bytes(s[i].type) > end)
                end = s[i].at + (size_t)qn_vn_wire_bytes(s[i].type);
        CHECK(n == t[k].count, t[k].name);
        CHECK(qn_vn_binary_index(t[k].group, t[k].bit) == (long)k, "index of (group, bit)");
        if (t[k].entries == NULL) {
            CHECK(end == qn_vn_field_size[t[k].group][t[k].bit], "values fill the field's size");
        } else {
            const qn_vn_variable *v = qn_vn_variable_of(t[k].group, t[k].bit);
            size_t e = 0;
            int m = qn_vn_binary_entry_plan(k, s);
            CHECK(v != NULL && end <= v->fixed, "the fixed part holds the values");
            for (i = 0; i < m; i++)
                e += (size_t)qn_vn_wire_bytes(s[i].type);
            CHECK(v != NULL && e == v->entry, "an entry's values fill its size");
            CHECK(v != NULL && s[0].at == 0, "entries start at their first byte");
        }
        for (j = 0; j < k; j++)
            CHECK(strcmp(t[j].name, t[k].name) != 0, "names are unique");
        groups_seen |= 1 << t[k].group;
    }
    CHECK(nf == 113 && groups_seen == 0xFF, "113 fields in all 8 groups");
}

/* every field alone in a packet, written from its sample values and read back */
static void test_binary_round_trips(void)
{
    size_t nf, k;
    const qn_vn_field_info *t = qn_vn_binary_fields(&nf);
    for (k = 0; k < nf; k++) {
        double floats[64], back[16];
        unsigned long long ints[64];
        qn_vn_value v[16];
        unsigned char out[512];
        size_t nfl = 0, ni = 0, len, size, e;
        const unsigned char *field;
        int j, entries = t[k].entries ? 2 : 0;
        qn_vn_slot s[16];
        const int m = qn_vn_binary_entry_plan(k, s);
        for (j = 0; j < t[k].count; j++) {
            const qn_vn_wire_type ty = qn_vn_value_type(&t[k], j);
            double f = 0;
            unsigned long long u = 0;
            sample_value(ty, j, &f, &u);
            if (t[k].entries && j == t[k].entries->count_value)
                u = (unsigned)entries;
            if (ty == QN_VN_F32 || ty == QN_VN_F64)
                floats[nfl++] = f;
            else
                ints[ni++] = u;
        }
        for (e = 0; e < (size_t)entries; e++)
            for (j = 0; j < m; j++) {
                double f = 0;
                unsigned long long u = 0;
                sample_value(s[j].type, j + (int)e, &f, &u);
                if (s[j].type == QN_VN_F32 || s[j].type == QN_VN_F64)
                    floats[nfl++] = f;
                else
                    ints[ni++] = u;
            }
        len = qn_vn_binary_write(&k, 1, floats, ints, out, sizeof out);
        field = qn_vn_binary_field(out, len, t[k].group, t[k].bit, &size);
        CHECK(len > 0 && qn_vn_crc16(out + 1, len - 1) == 0 && field != NULL, t[k].name);
        if (field == NULL)
            continue;
        qn_vn_binary_values(k, field, v);
        nfl = ni = 0;
        for (j = 0; j < t[k].count; j++) {
            const qn_vn_wire_type ty = qn_vn_value_type(&t[k], j);
            if (ty == QN_VN_F32 || ty == QN_VN_F64)
                CHECK(v[j].f == floats[nfl++], t[k].name);
            else
                CHECK(v[j].i == (long long)ints[ni++], t[k].name);
        }
        CHECK(qn_vn_binary_entries(k, field) == (size_t)entries, "the entries written");
        for (e = 0; e < (size_t)entries; e++) {
            qn_vn_binary_entry(k, field, e, v);
            for (j = 0; j < m; j++) {
                if (s[j].type == QN_VN_F32 || s[j].type == QN_VN_F64)
                    CHECK(v[j].f == floats[nfl++], "an entry's float");
                else
                    CHECK(v[j].i == (long long)ints[ni++], "an entry's integer");
            }
        }
        CHECK(qn_vn_binary_decode(out, len, k, back), "decoded as doubles");
    }
}

static void test_binary_headers(void)
{
    unsigned char out[256], raw[64];
    char kind[64];
    double f[8] = {0};
    unsigned long long u[8] = {0x1122334455667788ull, 0x8001};
    size_t len, size, n;
    const size_t tow3 = (size_t)qn_vn_binary_index(QN_VN_GROUP_GNSS3, 1);
    const size_t status1 = (size_t)qn_vn_binary_index(QN_VN_GROUP_GNSS1, 17);
    const size_t both[2] = {status1, tow3};
    const unsigned char *p;
    /* GNSS3: the second group byte, bit 4 */
    len = qn_vn_binary_write(&tow3, 1, f, u, out, sizeof out);
    CHECK(len == 15 && out[1] == 0x80 && out[2] == 0x10 && out[3] == 0x02 && out[4] == 0,
          "GNSS3 in the second group byte");
    CHECK(qn_vn_binary_header_length(out) == 5, "GNSS3 header: sync, 2 group bytes, a word");
    CHECK(qn_vn_binary_kind(out, len, kind, sizeof kind) == 10 && !strcmp(kind, "gnss3.0002"),
          "GNSS3 kind");
    p = qn_vn_binary_field(out, len, QN_VN_GROUP_GNSS3, 1, &size);
    CHECK(p != NULL && p == out + 5 && size == 8 && p[0] == 0x88 && p[7] == 0x11, "GNSS3 Tow");
    /* GNSS1 Status: extension word bit 1 (field 17) */
    u[0] = 0x8001;
    len = qn_vn_binary_write(&status1, 1, f, u, out, sizeof out);
    CHECK(len == 10 && out[1] == 0x08 && out[2] == 0x00 && out[3] == 0x80 && out[4] == 0x02 &&
              out[5] == 0x00 && out[6] == 0x01 && out[7] == 0x80,
          "an extension word after 0x8000");
    CHECK(qn_vn_binary_kind(out, len, kind, sizeof kind) && !strcmp(kind, "gnss1.8000.0002"),
          "extension word in the kind");
    u[1] = 7;
    len = qn_vn_binary_write(both, 2, f, u, out, sizeof out);
    CHECK(len > 0 && qn_vn_binary_kind(out, len, kind, sizeof kind) &&
              !strcmp(kind, "gnss1.8000.0002+gnss3.0002"),
          "groups in wire order, GNSS3 last");
    CHECK(qn_vn_binary_kind(out, len, kind, 10) == 0, "a kind that does not fit");
    /* fields no source settles, groups no source defines: unknown layout */
    {
        static const unsigned char time10[] = {0xFA, 0x02, 0x00, 0x04};   /* Time bit 10 */
        static const unsigned char common_ext[] = {0xFA, 0x01, 0x00, 0x80, 0x01, 0x00};
        static const unsigned char group_byte2[] = {0xFA, 0x81, 0x01, 0x01, 0x00, 0x01, 0x00};
        static const unsigned char third_word[] = {0xFA, 0x08, 0x00, 0x80, 0x00, 0x80, 0x01, 0x00};
        static const unsigned char zero_ext[] = {0xFA, 0x08, 0x00, 0x80, 0x00, 0x00};
        static const unsigned char imu12[] = {0xFA, 0x04, 0x00, 0x10}; /* 40 bytes, unnamed */
        unsigned long long d;
        int kinds[8];
        n = raw_packet(time10, sizeof time10, 1, raw);
        CHECK(binary_events(raw, n, n, &d, kinds) >= 1 && kinds[0] == QN_VN_UNKNOWN,
              "Time bit 10: unknown layout");
        n = raw_packet(common_ext, sizeof common_ext, 8, raw);
        CHECK(binary_events(raw, n, n, &d, kinds) >= 1 && kinds[0] == QN_VN_UNKNOWN,
              "an extension word of the common group: unknown layout");
        n = raw_packet(group_byte2, sizeof group_byte2, 8, raw);
        CHECK(binary_events(raw, n, n, &d, kinds) >= 1 && kinds[0] == QN_VN_UNKNOWN,
              "a second group byte's bit 0: unknown layout");
        n = raw_packet(third_word, sizeof third_word, 8, raw);
        CHECK(binary_events(raw, n, n, &d, kinds) >= 1 && kinds[0] == QN_VN_UNKNOWN,
              "a third field word: unknown layout");
        n = raw_packet(zero_ext, sizeof zero_ext, 8, raw);
        CHECK(binary_events(raw, n, n, &d, kinds) >= 1 && kinds[0] == QN_VN_MALFORMED,
              "a zero extension word: malformed");
        n = raw_packet(imu12, sizeof imu12, 40, raw);
        CHECK(binary_events(raw, n, n, &d, kinds) == 1 && kinds[0] == 0,
              "IMU bit 12 (40 bytes by UM001 and the SDK): accepted");
        CHECK(qn_vn_binary_field(raw, n, QN_VN_GROUP_IMU, 12, &size) == raw + 4 && size == 40 &&
                  qn_vn_binary_index(QN_VN_GROUP_IMU, 12) == -1,
              "located, not decoded");
    }
}

/* SatInfo with 0..3 satellites then Status: the length found by walking the
 * count, the field after it decoded wherever it falls */
static void test_binary_variable(void)
{
    const size_t sat = (size_t)qn_vn_binary_index(QN_VN_GROUP_GNSS2, 14);
    const size_t raw_k = (size_t)qn_vn_binary_index(QN_VN_GROUP_GNSS2, 16);
    const size_t status = (size_t)qn_vn_binary_index(QN_VN_GROUP_GNSS2, 17);
    const size_t ks[3] = {status, sat, raw_k};
    unsigned char stream[4096], out[1024];
    size_t total = 0, count, len, size, c;
    unsigned long long d1, d2;
    for (count = 0; count < 4; count++) {
        unsigned long long ints[64];
        double floats[16];
        size_t ni = 0, nfl = 0, e;
        const unsigned char *p;
        qn_vn_value v[16];
        ints[ni++] = 0x1234 + count; /* status */
        ints[ni++] = count;          /* satellites */
        for (e = 0; e < count; e++) {
            int j;
            for (j = 0; j < 6; j++)
                ints[ni++] = j == 5 ? (unsigned long long)-(long long)(10 * e + 5) : 10 * e + (unsigned)j;
            ints[ni++] = (unsigned long long)(-(long long)(100 + e)); /* azimuth, i16 */
        }
        floats[nfl++] = 345600.5; /* RawMeas tow [s] */
        ints[ni++] = 2165;        /* week */
        ints[ni++] = 1;           /* one measurement */
        for (e = 0; e < 7; e++)
            ints[ni++] = e == 4 ? (unsigned long long)-7 : e + 1;
        floats[nfl++] = 2.1e7 + 0.125;
        floats[nfl++] = -1.5e8;
        floats[nfl++] = -1234.5;
        len = qn_vn_binary_write(ks, 3, floats, ints, out, sizeof out);
        CHECK(len == 1 + 1 + 4 + (2 + 8 * count) + (12 + 28) + 2 + 2, "SatInfo 2 + 8 N bytes");
        p = qn_vn_binary_field(out, len, QN_VN_GROUP_GNSS2, 17, &size);
        CHECK(p != NULL && p == out + len - 4 && p[0] == 0x34 + count, "Status after the entries");
        p = qn_vn_binary_field(out, len, QN_VN_GROUP_GNSS2, 14, &size);
        CHECK(p != NULL && qn_vn_binary_entries(sat, p) == count && size == 2 + 8 * count,
              "the satellites counted");
        for (e = 0; p != NULL && e < count; e++) {
            qn_vn_binary_entry(sat, p, e, v);
            CHECK(v[0].i == (long long)(10 * e) && v[5].i == -(long long)(10 * e + 5) &&
                      v[6].i == -(long long)(100 + e),
                  "a satellite's values, elevation and azimuth signed");
        }
        p = qn_vn_binary_field(out, len, QN_VN_GROUP_GNSS2, 16, &size);
        CHECK(p != NULL && size == 40, "RawMeas 12 + 28 N bytes");
        if (p != NULL) {
            qn_vn_binary_values(raw_k, p, v);
            CHECK(v[0].f == 345600.5 && v[1].i == 2165 && v[2].i == 1, "RawMeas tow, week, N");
            qn_vn_binary_entry(raw_k, p, 0, v);
            CHECK(v[4].i == -7 && v[6].i == 7 && v[7].f == 2.1e7 + 0.125 && v[8].f == -1.5e8 &&
                      v[9].f == -1234.5,
                  "a measurement's values");
        }
        memcpy(stream + total, out, len);
        total += len;
        stream[total++] = 'x'; /* a logger's own byte between packets */
    }
    {
        int kinds[64];
        const size_t n = binary_events(stream, total, total, &d1, kinds);
        CHECK(n == 8 && kinds[0] == 0 && kinds[1] == QN_VN_GARBAGE && kinds[6] == 0,
              "packets of 0..3 satellites accepted, the bytes between rejected");
        for (c = 1; c <= 17; c += 4) {
            binary_events(stream, total, c, &d2, NULL);
            CHECK(d1 == d2, "the same events whatever the chunk size");
        }
    }
    /* a count beyond the SDK's arrays (35 satellites): malformed, whatever the CRC */
    {
        static const unsigned char h[] = {0xFA, 0x40, 0x00, 0x40}; /* GNSS2 SatInfo */
        unsigned char big[400];
        int kinds[8];
        const size_t n = raw_packet(h, sizeof h, 2 + 8 * 36, big);
        big[4] = 36;
        CHECK(binary_events(big, n, n, &d1, kinds) >= 1 && kinds[0] == QN_VN_MALFORMED,
              "36 satellites: malformed");
    }
}

static void test_binary_groups(void)
{
    test_binary_table();
    test_binary_round_trips();
    test_binary_headers();
    test_binary_variable();
}
#endif
