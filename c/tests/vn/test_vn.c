/*
 * test_vn.c — tests of the VectorNav protocol code (c/src/vn/): checksums
 * against known values, ASCII messages from the manual, the protocol's
 * tables, binary packets, corrupted streams, where a sentence ends and why
 * one is rejected and, when a path is given as argv[1], every line of the
 * real VN-100 captures in vn100-rugged-ymr/ (the cut first and last lines of
 * 0513test.txt rejected), whose yaw, pitch and roll go to a quaternion and
 * back to the printed values, and log.txt in the shapes real files have (CSV
 * cells, no last line end, NMEA between, a logger's text, splices).
 */
#include "quatnav.h"
#include "quatnav_vn.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"
#include "test_binary.h"

static qn_vn_status parse(const char *s, unsigned flags, qn_vn_ascii *m)
{
    return qn_vn_parse_ascii(s, strlen(s), flags, m);
}

/* "$" + body + "*HH" (its XOR) parsed */
static qn_vn_status parse_xor(const char *body, qn_vn_ascii *m)
{
    char text[600];
    sprintf(text, "$%s*%02X", body, qn_vn_checksum8((const unsigned char *)body, strlen(body)));
    return parse(text, 0, m);
}

#include "test_ascii_messages.h"

/* The sensor's replies: $VNERR with its code, and register responses of
 * registers without a message of their own, read and written. */
static void test_replies(void)
{
    qn_vn_ascii m;
    size_t n, k;
    const qn_vn_code_name *e = qn_vn_errors(&n);
    char text[600];
    int len, i;
    CHECK(n == 13 && e[0].code == 1 && e[11].code == 12 && e[12].code == 255,
          "codes 1 to 12 and 255");
    for (k = 0; k < n; k++)
        CHECK(strcmp(qn_vn_error_meaning(e[k].code), e[k].name) == 0, "the look-up is the table");
    CHECK(qn_vn_error_meaning(0) == NULL && qn_vn_error_meaning(13) == NULL, "unlisted codes");
    CHECK(strcmp(qn_vn_ascii_header(QN_VN_ERR), "ERR") == 0 && qn_vn_ascii_fields(QN_VN_ERR) == 1 &&
              strcmp(qn_vn_ascii_header(QN_VN_RRG), "RRG") == 0 &&
              strcmp(qn_vn_ascii_header(QN_VN_WRG), "WRG") == 0 &&
              qn_vn_ascii_fields(QN_VN_RRG) == 0 && qn_vn_ascii_fields(QN_VN_WRG) == 0,
          "the replies' headers and values");
    CHECK(parse_xor("VNERR,03", &m) == QN_VN_OK && m.type == QN_VN_ERR && m.n == 1 &&
              m.v[0] == 3 && m.reg == 0 && strcmp(qn_vn_error_meaning(3), "invalid checksum") == 0,
          "error 3: invalid checksum");
    CHECK(parse_xor("VNERR,0C", &m) == QN_VN_OK && m.v[0] == 12, "the code is hex: 0C is 12");
    CHECK(parse_xor("VNERR,FF", &m) == QN_VN_OK && m.v[0] == 255, "FF: error buffer overflow");
    CHECK(parse_xor("VNERR,0D", &m) == QN_VN_OK && m.v[0] == 13, "a code no table lists");
    CHECK(parse_xor("VNERR,1FF", &m) == QN_VN_MALFORMED, "a code of 3 digits");
    CHECK(parse_xor("VNERR,0G", &m) == QN_VN_MALFORMED, "a code that is not hex");
    CHECK(parse_xor("VNERR,03,1", &m) == QN_VN_MALFORMED, "a value after the code");
    CHECK(parse_xor("VNERR,", &m) == QN_VN_MALFORMED && parse_xor("VNERR", &m) == QN_VN_MALFORMED,
          "no code");
    CHECK(parse("$VNERR,0C*00", 0, &m) == QN_VN_BAD_CHECKSUM, "an error with a bad checksum");
    CHECK(parse_xor("VNRRG,05,115200", &m) == QN_VN_OK && m.type == QN_VN_RRG && m.reg == 5 &&
              m.n == 1 && m.v[0] == 115200,
          "register 5 (baud rate) read");
    CHECK(parse_xor("VNRRG,21,+01.0000,-00.5000,+00.2500,+00.0000,+00.0000,-09.7930", &m) ==
                  QN_VN_OK &&
              m.type == QN_VN_RRG && m.reg == 21 && m.n == 6 && m.v[1] == -0.5 &&
              m.v[5] == -9.793,
          "register 21 (reference vectors): 6 fields");
    CHECK(parse_xor("VNRRG,99,1", &m) == QN_VN_OK && m.type == QN_VN_RRG && m.reg == 99,
          "a register no manual names is still a record");
    CHECK(parse_xor("VNRRG,01,VN-100T-CR", &m) == QN_VN_OK && m.n == 1 && isnan(m.v[0]),
          "text (the model) is NaN");
    CHECK(parse_xor("VNRRG,04,2.1.0.0,7", &m) == QN_VN_OK && m.n == 2 && isnan(m.v[0]) &&
              m.v[1] == 7,
          "a version is no number");
    CHECK(parse_xor("VNRRG,00", &m) == QN_VN_OK && m.type == QN_VN_RRG && m.reg == 0 && m.n == 0,
          "register 0, no fields");
    CHECK(parse_xor("VNRRG,06,,3", &m) == QN_VN_OK && m.n == 2 && isnan(m.v[0]) && m.v[1] == 3,
          "an empty field");
    CHECK(parse_xor("VNWRG,06,14", &m) == QN_VN_OK && m.type == QN_VN_WRG && m.reg == 6 &&
              m.n == 1 && m.v[0] == 14,
          "a write reply");
    CHECK(parse_xor("VNWRG,08,1,2,3", &m) == QN_VN_OK && m.type == QN_VN_WRG && m.reg == 8 &&
              m.n == 3,
          "a write reply to a measurement register is no measurement");
    CHECK(parse_xor("VNRRG,08,+010.071,+000.278,-002.026", &m) == QN_VN_OK &&
              m.type == QN_VN_YPR && m.reg == 8,
          "a read of register 8 is still YPR");
    CHECK(parse_xor("VNRRG,256,1", &m) == QN_VN_MALFORMED && parse_xor("VNWRG,x", &m) == QN_VN_MALFORMED,
          "no register id");
    len = sprintf(text, "VNRRG,30");
    for (i = 0; i < QN_VN_MAX_FIELDS; i++)
        len += sprintf(text + len, ",%d", i);
    CHECK(parse_xor(text, &m) == QN_VN_OK && m.n == QN_VN_MAX_FIELDS && m.v[15] == 15,
          "QN_VN_MAX_FIELDS fields");
    sprintf(text + len, ",16");
    CHECK(parse_xor(text, &m) == QN_VN_MALFORMED, "more fields than a record holds");
    CHECK(parse("$VNWRG,06,14*59", 0, &m) == QN_VN_OK && parse("$VNWRG,06,14*5F", 0, &m) ==
                                                             QN_VN_BAD_CHECKSUM,
          "a write reply with a wrong checksum (59 is right)");
}

/* Reference CRC-16/XMODEM, a bit at a time from the definition: the
 * message's bits (most significant first) divided by x^16 + x^12 + x^5 + 1. */
static unsigned reference_crc16(unsigned crc, const unsigned char *data, size_t n)
{
    size_t i;
    int bit;
    for (i = 0; i < n; i++) {
        crc ^= (unsigned)data[i] << 8;
        for (bit = 0; bit < 8; bit++)
            crc = (crc & 0x8000u ? crc << 1 ^ 0x1021u : crc << 1) & 0xFFFFu;
    }
    return crc;
}

static void test_checksums(void)
{
    const unsigned char check[] = "123456789";
    unsigned char packet[11];
    unsigned crc;
    /* the standard check value of CRC-16/XMODEM */
    CHECK(qn_vn_crc16(check, 9) == 0x31C3, "crc16 of 123456789 is 0x31C3");
    CHECK(qn_vn_crc16_update(qn_vn_crc16(check, 4), check + 4, 5) == 0x31C3, "crc16 continues");
    memcpy(packet, check, 9);
    crc = qn_vn_crc16(check, 9);
    packet[9] = (unsigned char)(crc >> 8);
    packet[10] = (unsigned char)(crc & 0xFF);
    CHECK(qn_vn_crc16(packet, 11) == 0, "crc16 residue of a packet with its crc is 0");
    {
        /* every entry of the core's tables: byte c at position j of 8 bytes,
         * zeros elsewhere, is the entry for c followed by 7 - j zero bytes */
        unsigned c, j, bad = 0;
        for (j = 0; j < 8; j++)
            for (c = 0; c < 256; c++) {
                unsigned char block[8] = {0};
                block[j] = (unsigned char)c;
                bad += qn_vn_crc16(block, 8) != reference_crc16(0, block, 8) ||
                       qn_vn_crc16(block + j, 1) != reference_crc16(0, block + j, 1);
            }
        CHECK(bad == 0, "crc16 of each byte at each position of a block equals the bitwise division");
    }
    {
        /* random bytes: every length 0..300 from every alignment, from a
         * nonzero start too, and split anywhere */
        static unsigned char data[8 + 300];
        unsigned long seed = 12345;
        size_t i, n, at, bad = 0;
        for (i = 0; i < sizeof data; i++) {
            seed = seed * 1103515245ul + 12345ul;
            data[i] = (unsigned char)(seed >> 16);
        }
        for (at = 0; at < 8; at++)
            for (n = 0; n <= 300; n++) {
                const unsigned char *d = data + at;
                const unsigned whole = reference_crc16(0, d, n);
                bad += qn_vn_crc16(d, n) != whole;
                bad += qn_vn_crc16_update(0xBEEF, d, n) != reference_crc16(0xBEEF, d, n);
                bad += qn_vn_crc16_update(qn_vn_crc16(d, n / 3), d + n / 3, n - n / 3) != whole;
            }
        CHECK(bad == 0, "crc16 equals the bitwise division on every length and alignment");
    }
    /* the manual's example command "$VNRRG,01*72" (read the model number register) */
    CHECK(qn_vn_checksum8((const unsigned char *)"VNRRG,01", 8) == 0x72, "xor checksum");
}

static void test_ascii(void)
{
    qn_vn_ascii m;
    /* from the VN-100 user manual, register 15 (QMR) */
    const char *qmr = "$VNRRG,15,-0.017057,-0.000767,+0.056534,+0.998255,+1.0670,-0.2568,+3.0696,"
                      "-00.019,+00.320,-09.802,-0.002801,-0.001186,-0.001582*65";
    CHECK(parse(qmr, 0, &m) == QN_VN_OK, "manual's register 15 example parses");
    CHECK(m.type == QN_VN_QMR && m.reg == 15 && m.n == 13, "register 15 is QMR content");
    CHECK(m.v[0] == -0.017057 && m.v[3] == 0.998255 && m.v[12] == -0.001582, "QMR values exact");
    CHECK(parse("$VNYMR,+123.456,-004.321,+010.500,-00.2000,+00.3000,+00.5000,-00.900,-02.100,"
                "-09.800,-00.050000,+00.600000,-01.250000*65",
                0, &m) == QN_VN_OK &&
              m.type == QN_VN_YMR && m.n == 12 && m.v[0] == 123.456 && m.v[11] == -1.25,
          "a $VNYMR line in the VN-100's number format");
    CHECK(parse("$VNYPR,+1.0,-2.5,3*XX", 0, &m) == QN_VN_NO_CHECKSUM, "*XX refused by default");
    CHECK(parse("$VNYPR,+1.0,-2.5,3*XX", QN_VN_ALLOW_NO_CHECKSUM, &m) == QN_VN_OK && m.n == 3 &&
              m.v[1] == -2.5,
          "*XX accepted when allowed");
    CHECK(parse("$VNYPR,+1.0,-2.5,3*00", 0, &m) == QN_VN_BAD_CHECKSUM, "wrong xor checksum");
    {
        char line[64];
        const char *body = "VNQTN,0.1,0.2,0.3,0.927362";
        unsigned crc = qn_vn_crc16((const unsigned char *)body, strlen(body));
        sprintf(line, "$%s*%04X", body, crc);
        CHECK(parse(line, 0, &m) == QN_VN_OK && m.type == QN_VN_QTN && m.v[3] == 0.927362,
              "crc16 checksum accepted");
        line[strlen(line) - 1] ^= 1;
        CHECK(parse(line, 0, &m) == QN_VN_BAD_CHECKSUM, "crc16 checksum checked");
    }
    CHECK(parse("$VNXYZ,1,2*5C", QN_VN_ALLOW_NO_CHECKSUM, &m) == QN_VN_UNKNOWN ||
              parse("$VNXYZ,1,2*5C", 0, &m) == QN_VN_BAD_CHECKSUM,
          "unknown header");
    CHECK(parse("$VNYPR,+1.0,-2.5*XX", QN_VN_ALLOW_NO_CHECKSUM, &m) == QN_VN_MALFORMED,
          "too few fields");
    CHECK(parse("$VNYPR,+1.0,-2.5,1,2*XX", QN_VN_ALLOW_NO_CHECKSUM, &m) == QN_VN_MALFORMED,
          "too many fields");
    CHECK(parse("$VNYPR,+1.0,-2.x,1*XX", QN_VN_ALLOW_NO_CHECKSUM, &m) == QN_VN_MALFORMED,
          "a field that is no number");
    CHECK(parse("$VNYPR,+1.0,,1*XX", QN_VN_ALLOW_NO_CHECKSUM, &m) == QN_VN_MALFORMED, "empty field");
    /* published lines (docs/VECTORNAV_PROTOCOL.md, vectors A6-A14) */
    CHECK(parse("$VNYPR,+010.071,+000.278,-002.026*60", 0, &m) == QN_VN_OK && m.v[2] == -2.026,
          "A6: VN-100 manual YPR");
    CHECK(parse("$VNYPR,+010.071,+000.278,-002.026,T1162704*2F", 0, &m) == QN_VN_OK && m.n == 3,
          "A7: a T (count) trailer");
    CHECK(parse("$VNYPR,+010.071,+000.278,-002.026,S0000*1F", 0, &m) == QN_VN_OK && m.n == 3,
          "A7: an S (status) trailer");
    CHECK(parse("$VNQMR,+0.021375,-0.049923,+0.797361,-0.601055,-0.2354,+0.8029,+1.8875,+00.795,"
                "-00.412,-09.709,-00.0201,-00.0055,-00.0149*76",
                0, &m) == QN_VN_OK &&
              m.type == QN_VN_QMR && m.v[3] == -0.601055,
          "A9: a VN-100 QMR line");
    CHECK(parse("$VNQMR,+0.004183,+0.001149,+0.089285,+0.995997,+00.0113,-00.2384,+00.1800,+00.020,"
                "-00.092,-09.683,-00.000272,+00.000824,+00.000073,T0000000543*3D",
                0, &m) == QN_VN_OK &&
              m.n == 13,
          "A10: QMR with a T trailer");
    CHECK(parse("$VNYBA,+059.745,+003.857,-004.949,+00.001,-00.008,+00.150,+00.000478,-00.000896,"
                "-00.001366*5B",
                0, &m) == QN_VN_OK &&
              m.type == QN_VN_YBA,
          "A11: YBA");
    CHECK(parse("$VNINS,224159.474991,2048,8085,-149.042,+013.639,+010.915,+40.09623362,"
                "-088.20139124,+00204.179,+000.023,+000.007,-000.248,20.5,02.5,0.20*6F",
                0, &m) == QN_VN_OK &&
              m.type == QN_VN_INS && m.n == 15 && m.v[0] == 224159.474991 && m.v[1] == 2048 &&
              m.v[2] == 0x8085 && m.v[6] == 40.09623362,
          "A13: VN-200 INS, status in hex");
    CHECK(parse("$VNYPR,+010.071,+000.278,-002.026,T1,S0000*XX", QN_VN_ALLOW_NO_CHECKSUM, &m) ==
              QN_VN_MALFORMED,
          "the status trailer comes before the count");
    CHECK(parse("$VNYPR,1e1,-0.5E-1,.5*XX", QN_VN_ALLOW_NO_CHECKSUM, &m) == QN_VN_OK &&
              m.v[0] == 10 && m.v[1] == -0.05 && m.v[2] == 0.5,
          "exponents and bare fractions");
}

/* Feeds data[0..n) in chunks of the given size; counts events (the rejected
 * runs also by reason) and checks that they tile the stream exactly. The
 * accepted ASCII messages go to msgs[0..max) when msgs is given. */
typedef struct {
    int accepted, rejected;
    int runs[QN_VN_TRUNCATED + 1]; /* by reason */
    unsigned long long covered;
    unsigned long long first_reject_offset, last_reject_offset;
} tally;

static tally stream_through(const unsigned char *data, size_t n, size_t chunk, qn_vn_ascii *msgs,
                            int max)
{
    static qn_vn_stream st;
    qn_vn_event ev;
    tally t;
    size_t pos = 0;
    memset(&t, 0, sizeof t);
    qn_vn_stream_init(&st, 0);
    for (;;) {
        if (pos < n) {
            size_t want = n - pos < chunk ? n - pos : chunk;
            pos += qn_vn_push(&st, data + pos, want);
        } else {
            qn_vn_finish(&st);
        }
        while (qn_vn_next(&st, &ev)) {
            CHECK(ev.offset == t.covered, "events tile the stream: no byte skipped or repeated");
            CHECK(ev.length > 0 && memcmp(ev.bytes, data + ev.offset, ev.length) == 0,
                  "an event's bytes are the stream's");
            t.covered += ev.length;
            if (ev.kind == QN_VN_EVENT_ASCII) {
                if (msgs != NULL && t.accepted < max)
                    msgs[t.accepted] = ev.ascii;
                t.accepted++;
            } else {
                t.runs[ev.reason]++;
                if (t.rejected == 0)
                    t.first_reject_offset = ev.offset;
                t.last_reject_offset = ev.offset;
                t.rejected++;
            }
        }
        if (pos == n && st.at_end)
            break;
    }
    CHECK(t.covered == n, "every byte is in an event");
    return t;
}

/* The tables of messages and reasons agree with the look-ups and the parser. */
static void test_tables(void)
{
    const int codes[] = {QN_VN_BAD_CHECKSUM, QN_VN_NO_CHECKSUM, QN_VN_MALFORMED, QN_VN_UNKNOWN,
                         QN_VN_FOREIGN,      QN_VN_GARBAGE,     QN_VN_TRUNCATED};
    size_t n, k, j;
    const qn_vn_message_info *m = qn_vn_ascii_messages(&n);
    const qn_vn_code_name *r;
    for (k = 0; k < n; k++) {
        char text[160];
        qn_vn_ascii msg;
        int len = sprintf(text, "$VN%s", m[k].header), i;
        for (i = 0; i < m[k].fields; i++)
            len += sprintf(text + len, ",%d", i);
        sprintf(text + len, "*XX");
        CHECK(qn_vn_ascii_fields(m[k].type) == m[k].fields &&
                  strcmp(qn_vn_ascii_header(m[k].type), m[k].header) == 0,
              "the message table is what the look-ups give");
        CHECK(parse(text, QN_VN_ALLOW_NO_CHECKSUM, &msg) == QN_VN_OK && msg.type == m[k].type &&
                  msg.n == m[k].fields,
              "each message of the table parses with its number of values");
    }
    r = qn_vn_reasons(&n);
    CHECK(n == sizeof codes / sizeof codes[0], "seven reasons");
    for (k = 0; k < n; k++) {
        CHECK(r[k].code == codes[k] && qn_vn_reason_name(codes[k]) == r[k].name,
              "each reason code has its name");
        for (j = 0; j < k; j++)
            CHECK(strcmp(r[j].name, r[k].name) != 0, "reason names differ");
    }
    CHECK(qn_vn_reason_name(QN_VN_OK) == NULL, "QN_VN_OK is no reason");
}

/* Every line of the real captures: complete ones accepted with 12 values, cut ones rejected. */
static void test_capture(const char *dir, const char *name, int expect_cut)
{
    char path[1024], line[512];
    FILE *f;
    int accepted = 0, rejected = 0, lineno = 0, first_rejected = 0, last_rejected = 0, total;
    double worst = 0; /* degrees */
    const double deg = 3.14159265358979323846 / 180;
    snprintf(path, sizeof path, "%s/vn100-rugged-ymr/%s", dir, name);
    f = fopen(path, "r");
    CHECK(f != NULL, path);
    if (f == NULL)
        return;
    while (fgets(line, sizeof line, f)) {
        size_t n = strlen(line);
        qn_vn_ascii m;
        while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r'))
            n--;
        lineno++;
        if (qn_vn_parse_ascii(line, n, 0, &m) == QN_VN_OK && m.type == QN_VN_YMR && m.n == 12) {
            qn_ypr printed, back;
            printed.yaw = m.v[0] * deg;
            printed.pitch = m.v[1] * deg;
            printed.roll = m.v[2] * deg;
            back = qn_quat_to_ypr(qn_ypr_to_quat(printed));
            worst = fmax(worst, fabs(remainder(back.yaw - printed.yaw, 2 * 180 * deg)) / deg);
            worst = fmax(worst, fabs(back.pitch - printed.pitch) / deg);
            worst = fmax(worst, fabs(remainder(back.roll - printed.roll, 2 * 180 * deg)) / deg);
            accepted++;
        } else {
            rejected++;
            last_rejected = lineno;
            if (first_rejected == 0)
                first_rejected = lineno;
        }
    }
    fclose(f);
    total = lineno;
    {
        static unsigned char bytes[1 << 20];
        size_t n;
        tally t;
        f = fopen(path, "rb");
        n = f ? fread(bytes, 1, sizeof bytes, f) : 0;
        if (f)
            fclose(f);
        t = stream_through(bytes, n, 1, NULL, 0);
        CHECK(t.accepted == accepted && t.rejected == rejected, "the stream agrees with the lines");
        if (expect_cut)
            CHECK(t.first_reject_offset == 0 && t.last_reject_offset > 0,
                  "the stream rejects the cut first and last lines");
    }
    printf("%s: %d lines, %d accepted, %d rejected; yaw/pitch/roll -> quaternion -> back within "
           "%.1e deg\n",
           name, total, accepted, rejected, worst);
    CHECK(worst <= 1e-12, "printed yaw, pitch, roll reproduced through a quaternion");
    if (expect_cut)
        CHECK(rejected == 2 && first_rejected == 1 && last_rejected == total,
              "only the cut first and last lines are rejected");
    else
        CHECK(rejected == 0, "every line accepted");
}

/* A generated stream of valid messages, some of them corrupted (a byte flipped,
 * inserted or deleted): every untouched message must come out, exactly. */
static void test_corruption(void)
{
    static unsigned char stream[3000 * 200];
    static unsigned long long starts[3000];
    static int intact[3000];
    static qn_vn_stream st;
    unsigned long long seed = 42; /* 64 bits on Windows too, where a long has 32 */
    size_t n = 0, pos = 0;
    int k, count = 0, found = 0, expected = 0, accepted = 0;
    qn_vn_event ev;
    for (k = 0; k < 3000; k++) {
        char body[160], line[200];
        int len, damage;
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        sprintf(body, "VNYMR,%+08.3f,%+08.3f,%+08.3f,%+08.4f,%+08.4f,%+08.4f,%+07.3f,%+07.3f,"
                      "%+07.3f,%+010.6f,%+010.6f,%+010.6f",
                (double)(seed % 36000) / 100 - 180, -1.5, 2.25, 0.1, -0.2, 0.3, -0.5, 0.25,
                -9.81, 0.001, -0.002, (double)(seed % 1000) / 1e4);
        if (k % 2)
            len = sprintf(line, "$%s*%02X\r\n", body,
                          qn_vn_checksum8((const unsigned char *)body, strlen(body)));
        else
            len = sprintf(line, "$%s*%04X\r\n", body,
                          qn_vn_crc16((const unsigned char *)body, strlen(body)));
        damage = (int)((seed >> 33) % 5); /* 0: flip, 1: insert, 2: delete, else intact */
        starts[k] = n;
        intact[k] = damage > 2;
        if (damage <= 2) {
            /* a byte of the checksummed text, between '$' and '*' */
            size_t at = 1 + (size_t)((seed >> 20) % (unsigned long long)strlen(body));
            if (damage == 0) {
                line[at] ^= (char)(1 + (seed >> 40) % 255);
            } else if (damage == 1) {
                memmove(line + at + 1, line + at, (size_t)len - at);
                line[at] = (char)((seed >> 44) & 0xFF);
                len++;
            } else {
                memmove(line + at, line + at + 1, (size_t)len - at - 1);
                len--;
            }
        }
        memcpy(stream + n, line, (size_t)len);
        n += (size_t)len;
        expected += intact[k];
    }
    qn_vn_stream_init(&st, 0);
    for (;;) {
        if (pos < n)
            pos += qn_vn_push(&st, stream + pos, n - pos < 97 ? n - pos : 97);
        else
            qn_vn_finish(&st);
        while (qn_vn_next(&st, &ev)) {
            if (ev.kind == QN_VN_EVENT_ASCII) {
                accepted++;
                while (count < 3000 && starts[count] < ev.offset)
                    count++;
                if (count < 3000 && starts[count] == ev.offset && intact[count])
                    found++;
            }
        }
        if (pos == n && st.at_end)
            break;
    }
    printf("corruption: %d of %d untouched messages recovered\n", found, expected);
    CHECK(found == expected, "every untouched message recovered next to corrupted ones");
    CHECK(accepted == expected, "no damaged message accepted (one changed byte always changes "
                                "the checksum)");
    {
        size_t chunks[] = {1, 3, 64, 1000, sizeof stream};
        unsigned c;
        tally ref = stream_through(stream, n, sizeof stream, NULL, 0);
        for (c = 0; c < sizeof chunks / sizeof chunks[0]; c++) {
            tally t = stream_through(stream, n, chunks[c], NULL, 0);
            CHECK(t.accepted == ref.accepted && t.rejected == ref.rejected,
                  "the same events whatever the chunk size");
        }
    }
}

/* The stream's events for data[0..n), in chunks of 1, 61 and all bytes: the
 * accepted messages are exactly ref[want[0..m)] (every value equal) and the
 * rejected runs are runs[reason] of each reason, whatever the chunking. */
static tally check_framed(const char *what, const unsigned char *data, size_t n,
                          const qn_vn_ascii *ref, const int *want, int m, const int *runs)
{
    static qn_vn_ascii got[4096];
    const size_t chunks[] = {1, 61, 0};
    unsigned c;
    tally t;
    for (c = 0; c < sizeof chunks / sizeof chunks[0]; c++) {
        int k, r, same, counted = 1;
        t = stream_through(data, n, chunks[c] ? chunks[c] : n + 1, got, 4096);
        same = t.accepted == m;
        for (k = 0; same && k < m; k++)
            same = got[k].type == ref[want[k]].type && got[k].n == ref[want[k]].n &&
                   memcmp(got[k].v, ref[want[k]].v, sizeof got[k].v[0] * (size_t)got[k].n) == 0;
        for (r = 0; r <= QN_VN_TRUNCATED; r++)
            counted &= t.runs[r] == runs[r];
        CHECK(same, what);
        CHECK(counted, what);
    }
    return t;
}

/* Where a sentence ends: right after its checksum field, whatever follows,
 * unless that byte could continue the field ("*60" then "AB" is a "*60AB");
 * and the reasons of what is not accepted, from the manual's YPR line (A6). */
static void test_framing(void)
{
    static const struct {
        const char *after;
        size_t len;
        int accepted, reason, garbage; /* the reason of a rejected sentence (or 0), garbage runs */
    } cases[] = {
        {"", 0, 1, 0, 0},     {"\r\n", 2, 1, 0, 0}, {"\"", 1, 1, 0, 1},   {",", 1, 1, 0, 1},
        {"\t", 1, 1, 0, 1},   {" ", 1, 1, 0, 1},     {"\0", 1, 1, 0, 1},   {"G", 1, 1, 0, 1},
        {"\"\r\n", 3, 1, 0, 1},
        {"A\"", 2, 0, QN_VN_TRUNCATED, 1}, /* "*60A": no checksum field has 3 digits */
        {"X", 1, 0, QN_VN_TRUNCATED, 0},
        {"AB\"", 3, 0, QN_VN_BAD_CHECKSUM, 1}, /* "*60AB": a CRC-16, and not this one */
    };
    const char *a6 = "$VNYPR,+010.071,+000.278,-002.026*60";
    const char *gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
    const char *rmc = "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A";
    unsigned char data[128];
    qn_vn_ascii m;
    unsigned k;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        size_t n = strlen(a6);
        char what[96];
        int runs[QN_VN_TRUNCATED + 1] = {0}, want = 0;
        memcpy(data, a6, n);
        memcpy(data + n, cases[k].after, cases[k].len);
        if (cases[k].reason)
            runs[cases[k].reason] = 1;
        runs[QN_VN_GARBAGE] = cases[k].garbage;
        sprintf(what, "A6 followed by %u bytes from '%c'", (unsigned)cases[k].len,
                cases[k].len && cases[k].after[0] >= ' ' ? cases[k].after[0] : '.');
        parse(a6, 0, &m);
        check_framed(what, data, n + cases[k].len, &m, &want, cases[k].accepted, runs);
    }
    {
        /* a CRC-16 sentence inside quotes, then the same cut to "*HHH" */
        char line[64];
        const char *body = "VNQTN,0.1,0.2,0.3,0.927362";
        int runs[QN_VN_TRUNCATED + 1] = {0}, want = 0;
        size_t n = (size_t)sprintf(line, "\"$%s*%04X\"", body,
                                   qn_vn_crc16((const unsigned char *)body, strlen(body)));
        runs[QN_VN_GARBAGE] = 2;
        line[n - 1] = 0;
        parse(line + 1, 0, &m);
        line[n - 1] = '"';
        check_framed("a CRC-16 sentence in quotes", (const unsigned char *)line, n, &m, &want, 1,
                     runs);
        memmove(line + n - 2, line + n - 1, 1);
        runs[QN_VN_TRUNCATED] = 1;
        check_framed("a CRC-16 sentence cut to 3 digits", (const unsigned char *)line, n - 1, &m,
                     &want, 0, runs);
    }
    CHECK(parse(gga, 0, &m) == QN_VN_FOREIGN && parse(rmc, 0, &m) == QN_VN_FOREIGN,
          "NMEA GGA and RMC with good checksums are foreign");
    CHECK(parse("$PGRME,15.0,M,45.0,M,25.0,M*1C", 0, &m) == QN_VN_FOREIGN,
          "a proprietary NMEA sentence is foreign");
    CHECK(parse("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*46", 0, &m) ==
              QN_VN_BAD_CHECKSUM,
          "another talker's sentence with a wrong checksum: bad checksum");
    CHECK(parse("$,+010.071,+000.278,-002.026*60", 0, &m) == QN_VN_BAD_CHECKSUM,
          "spliced, the header lost: bad checksum");
    CHECK(parse("$VNYPR,+010.078,-002.026*60", 0, &m) == QN_VN_BAD_CHECKSUM,
          "spliced, bytes of the middle lost: bad checksum");
    CHECK(parse("$12,3*1C", 0, &m) == QN_VN_MALFORMED, "a good checksum, but no talker's header");
    CHECK(parse("$VNYPR,+010.071,+000.278,-002.026*60\"", 0, &m) == QN_VN_MALFORMED,
          "one message: nothing may follow its checksum");
}

/* The real VN-100 capture log.txt in the shapes real files have, each built
 * here from its lines: every sentence comes out with the values of its line,
 * and the runs between them are counted with their reasons. */
static void test_capture_shapes(const char *dir)
{
    static char lines[1000][256];
    static qn_vn_ascii ref[1000];
    static int want[1000];
    static unsigned char data[1 << 19];
    const char *gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n";
    const char *rmc = "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\r\n";
    char path[1024];
    int count = 0, k, m, shape, ok = 1;
    FILE *f;
    tally t;
    snprintf(path, sizeof path, "%s/vn100-rugged-ymr/log.txt", dir);
    f = fopen(path, "r");
    CHECK(f != NULL, path);
    if (f == NULL)
        return;
    while (count < 1000 && fgets(lines[count], sizeof lines[count], f)) {
        lines[count][strcspn(lines[count], "\r\n")] = 0;
        ok &= parse(lines[count], 0, &ref[count]) == QN_VN_OK;
        count++;
    }
    fclose(f);
    CHECK(ok && count == 975, "log.txt: 975 lines, each a sentence");
    for (shape = 0; shape < 6; shape++) {
        static const char *names[] = {
            "log.txt in quoted CSV cells",      "log.txt in CSV cells with CR LF in the quotes",
            "log.txt without the last line end", "log.txt with NMEA GGA and RMC between",
            "log.txt after a logger's own text", "log.txt with spliced sentences",
        };
        int runs[QN_VN_TRUNCATED + 1] = {0};
        size_t n = 0;
        m = 0;
        if (shape < 2)
            n += (size_t)sprintf((char *)data, "index,time,raw\n");
        for (k = 0; k < count; k++) {
            char *out = (char *)data + n;
            if (shape == 0)
                n += (size_t)sprintf(out, "%d,%.3f,\"%s\"\n", k, 0.05 * k, lines[k]);
            else if (shape == 1)
                n += (size_t)sprintf(out, "%d,%.3f,\"%s\r\n\"\n", k, 0.05 * k, lines[k]);
            else if (shape == 2)
                n += (size_t)sprintf(out, k + 1 < count ? "%s\r\n" : "%s", lines[k]);
            else if (shape == 3)
                n += (size_t)sprintf(out, k % 4 ? "%s\r\n" : "%s\r\n%s%s", lines[k], gga, rmc);
            else if (shape == 4)
                n += (size_t)sprintf(out, k % 100 ? "[%09.3f] rx: %s\r\n"
                                                  : "# log rotated, 115200 baud\n[%09.3f] rx: %s\r\n",
                                     0.05 * k, lines[k]);
            else if (k % 10 == 5 && k + 1 < count &&
                     qn_vn_checksum8((const unsigned char *)lines[k], 40) !=
                         qn_vn_checksum8((const unsigned char *)lines[k + 1], 40)) {
                /* bytes lost across a line end (where the XOR can tell) */
                n += (size_t)sprintf(out, "%.40s%s\r\n", lines[k], lines[k + 1] + 40);
                k++;
                runs[QN_VN_BAD_CHECKSUM]++;
                continue;
            } else {
                n += (size_t)sprintf(out, "%s\r\n", lines[k]);
            }
            want[m++] = k;
        }
        if (shape < 2)
            runs[QN_VN_GARBAGE] = count + 1; /* before each cell's sentence, and the last '"' */
        else if (shape == 3)
            runs[QN_VN_FOREIGN] = 2 * ((count + 3) / 4);
        else if (shape == 4)
            runs[QN_VN_GARBAGE] = count;
        t = check_framed(names[shape], data, n, ref, want, m, runs);
        printf("%s: %d of %d sentences, %d rejected runs (%d garbage, %d foreign, %d bad "
               "checksum)\n",
               names[shape], t.accepted, m, t.rejected, t.runs[QN_VN_GARBAGE],
               t.runs[QN_VN_FOREIGN], t.runs[QN_VN_BAD_CHECKSUM]);
    }
}

static float le_float(const unsigned char *p)
{
    unsigned long u = p[0] | (unsigned long)p[1] << 8 | (unsigned long)p[2] << 16 |
                      (unsigned long)p[3] << 24;
    float f;
    memcpy(&f, &u, sizeof f); /* IEEE single on every target of this test */
    return f;
}

/* The published binary vectors B1 and B2 (docs/VECTORNAV_PROTOCOL.md §4). */
static const unsigned char b1[] = {0xFA, 0x01, 0x08, 0x00, 0x93, 0x50, 0x2E, 0x42, 0x83,
                                   0x3E, 0xF1, 0x3F, 0x48, 0xB5, 0x04, 0xBB, 0x92, 0x88};
static const unsigned char b2[] = {0xFA, 0x01, 0x09, 0x00, 0x70, 0x05, 0x00, 0x03, 0x0A,
                                   0x00, 0x00, 0x00, 0x48, 0x0E, 0x2C, 0x42, 0x08, 0x4C,
                                   0x37, 0xC1, 0x10, 0x38, 0x8B, 0xC2, 0xD4, 0xCB};

/* Binary packets: the published vectors (docs/VECTORNAV_PROTOCOL.md §4) framed
 * by their header, checked by CRC, their fields found; amid ASCII and garbage. */
static void test_binary(void)
{
    static const unsigned char b3[] = {0xFA, 0x05, 0x08, 0x00, 0x20, 0x00, 0xA4, 0x15,
                                       0x02, 0x42, 0x4D, 0xDF, 0xEB, 0x3F, 0xF6, 0x1A,
                                       0x36, 0xBE, 0xBF, 0x2D, 0xA4, 0x41, 0xA8, 0x3A};
    const char *ypr = "$VNYPR,+010.071,+000.278,-002.026*60\r\n";
    unsigned char stream[256], bad[sizeof b2];
    size_t n = 0, size;
    const unsigned char *f;
    static qn_vn_stream st;
    qn_vn_event ev;
    int kinds[8] = {0}, k = 0;
    f = qn_vn_binary_field(b1, sizeof b1, QN_VN_GROUP_COMMON, 3, &size);
    CHECK(f != NULL && size == 12 && fabs(le_float(f) - 43.578686) < 1e-5 &&
              fabs(le_float(f + 8) + 2.0249654e-3) < 1e-9,
          "B1: common yaw, pitch, roll of the manual's example");
    f = qn_vn_binary_field(b2, sizeof b2, QN_VN_GROUP_COMMON, 3, &size);
    CHECK(f != NULL && fabs(le_float(f + 4) + 11.456062) < 1e-5, "B2: after TimeStartup");
    CHECK(qn_vn_binary_field(b2, sizeof b2, QN_VN_GROUP_ATTITUDE, 1, &size) == NULL,
          "a group the packet does not hold");
    CHECK(qn_vn_binary_header_length(b1) == 4 && qn_vn_binary_header_length(b3) == 6,
          "header: sync, group byte, a field word per group");
    f = qn_vn_binary_field(b3, sizeof b3, QN_VN_GROUP_IMU, 5, &size);
    CHECK(f != NULL && size == 4 && fabs(le_float(f) - 20.522337) < 1e-5, "B3: two groups");
    {
        /* constructed (docs/VECTORNAV_PROTOCOL.md §4): attitude YPR, quaternion, DCM of yaw 90 */
        static const unsigned char att[] = {
            0xFA, 0x10, 0x0E, 0x00, 0x00, 0x00, 0xB4, 0x42, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
            0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF3, 0x04, 0x35, 0x3F,
            0xF3, 0x04, 0x35, 0x3F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0xBF, 0x00, 0x00,
            0x00, 0x00, 0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
            0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3F, 0x84, 0x53};
        size_t nf, k, dcm = 0, quat = 0, ypr = 0, t0 = 0, cypr = 0;
        const qn_vn_field_info *table = qn_vn_binary_fields(&nf);
        double v[9];
        unsigned long long t;
        qn_quat q;
        qn_dcm C;
        for (k = 0; k < nf; k++) {
            dcm = strcmp(table[k].name, "attitude.dcm") == 0 ? k : dcm;
            quat = strcmp(table[k].name, "attitude.quaternion") == 0 ? k : quat;
            ypr = strcmp(table[k].name, "attitude.yaw_pitch_roll") == 0 ? k : ypr;
            t0 = strcmp(table[k].name, "common.time_startup") == 0 ? k : t0;
            cypr = strcmp(table[k].name, "common.yaw_pitch_roll") == 0 ? k : cypr;
        }
        CHECK(qn_vn_crc16(att + 1, sizeof att - 1) == 0, "constructed packet's CRC");
        CHECK(qn_vn_binary_decode(att, sizeof att, ypr, v) && v[0] == 90 && v[1] == 0,
              "attitude yaw 90");
        CHECK(qn_vn_binary_decode(att, sizeof att, quat, v), "attitude quaternion present");
        q.x = v[0], q.y = v[1], q.z = v[2], q.w = v[3];
        CHECK(qn_vn_binary_decode(att, sizeof att, dcm, v), "attitude DCM present");
        C = qn_quat_to_dcm(q);
        CHECK(fabs(v[1] - C.m[0][1]) < 1e-7 && fabs(v[3] - C.m[1][0]) < 1e-7 && v[1] == 1 &&
                  v[3] == -1 && v[8] == 1,
              "the wire's column-major DCM comes out row-major, equal to quat_to_dcm");
        CHECK(!qn_vn_binary_decode(att, sizeof att, t0, v), "a field the packet lacks");
        CHECK(qn_vn_binary_decode_u64(b2, sizeof b2, t0, &t) && t == 43000006000ull &&
                  qn_vn_binary_decode(b2, sizeof b2, t0, v) && v[0] == 43000006000.0,
              "B2: TimeStartup in ns");
        {
            /* the writer gives back the published and constructed packets byte for
             * byte from their decoded values (fields listed out of wire order) */
            const size_t ks_b2[] = {cypr, t0}, ks_att[] = {dcm, ypr, quat};
            double vals[16];
            unsigned long long ints[1] = {43000006000ull};
            unsigned char out[128];
            size_t len;
            qn_vn_binary_decode(b2, sizeof b2, ks_b2[0], vals);
            len = qn_vn_binary_write(ks_b2, 2, vals, ints, out, sizeof out);
            CHECK(len == sizeof b2 && memcmp(out, b2, len) == 0, "writer: B2 byte for byte");
            qn_vn_binary_decode(att, sizeof att, dcm, vals);
            qn_vn_binary_decode(att, sizeof att, ypr, vals + 9);
            qn_vn_binary_decode(att, sizeof att, quat, vals + 12);
            len = qn_vn_binary_write(ks_att, 3, vals, ints, out, sizeof out);
            CHECK(len == sizeof att && memcmp(out, att, len) == 0,
                  "writer: the attitude packet byte for byte (DCM row-major in, by column out)");
            CHECK(qn_vn_binary_write(ks_att, 3, vals, ints, out, sizeof att - 1) == 0,
                  "writer: 0 when the packet does not fit");
            ints[0] = 0xFFFFFFFFFFFFFFFFull; /* beyond 2^53: exact through the integer path */
            len = qn_vn_binary_write(ks_b2 + 1, 1, vals, ints, out, sizeof out);
            CHECK(len > 0 && qn_vn_binary_decode_u64(out, len, t0, &t) && t == ints[0],
                  "writer: a 64-bit time exactly");
            vals[0] = 1e39, vals[1] = -1e-45, vals[2] = NAN;
            len = qn_vn_binary_write(ks_b2, 1, vals, ints, out, sizeof out);
            qn_vn_binary_decode(out, len, ks_b2[0], vals + 3);
            CHECK(len == 18 && qn_vn_crc16(out + 1, len - 1) == 0 && isinf(vals[3]) &&
                      vals[4] == -0x1p-149 && isnan(vals[5]),
                  "writer: float overflow to inf, rounding to the smallest subnormal, NaN");
        }
        {
            /* integer fields must fit: common.ins_status is 16 bits */
            size_t k16 = 0, k;
            unsigned long long big = 1u << 16;
            unsigned char out[32];
            for (k = 0; k < nf; k++)
                k16 = strcmp(table[k].name, "common.ins_status") == 0 ? k : k16;
            CHECK(qn_vn_binary_write(&k16, 1, v, &big, out, sizeof out) == 0,
                  "writer: 2^16 does not fit a 16-bit field");
            big--;
            CHECK(qn_vn_binary_write(&k16, 1, v, &big, out, sizeof out) == 8 &&
                      qn_vn_binary_decode_u64(out, 8, k16, &t) && t == 0xFFFF,
                  "writer: 0xFFFF does");
        }
    }
    memcpy(bad, b2, sizeof b2);
    bad[10] ^= 0x40;
    /* stream: B1, ASCII, garbage, corrupted B2, B2, cut B3 at the end */
    memcpy(stream + n, b1, sizeof b1), n += sizeof b1;
    memcpy(stream + n, ypr, strlen(ypr)), n += strlen(ypr);
    memcpy(stream + n, "xyz", 3), n += 3;
    memcpy(stream + n, bad, sizeof bad), n += sizeof bad;
    memcpy(stream + n, b2, sizeof b2), n += sizeof b2;
    memcpy(stream + n, b3, 10), n += 10;
    qn_vn_stream_init(&st, 0);
    CHECK(qn_vn_push(&st, stream, n) == n, "all pushed");
    qn_vn_finish(&st);
    while (qn_vn_next(&st, &ev) && k < 8)
        kinds[k++] = ev.kind == QN_VN_EVENT_REJECTED ? 100 + ev.reason : (int)ev.kind;
    CHECK(k == 6, "six events");
    CHECK(kinds[0] == QN_VN_EVENT_BINARY && kinds[1] == QN_VN_EVENT_ASCII &&
              kinds[2] == 100 + QN_VN_GARBAGE && kinds[3] == 100 + QN_VN_BAD_CHECKSUM &&
              kinds[4] == QN_VN_EVENT_BINARY && kinds[5] == 100 + QN_VN_TRUNCATED,
          "binary, ASCII, garbage, bad CRC, binary, truncated");
}

/* The stream remembers the length of the last binary header it walked: the
 * events must be those of a walk each time, for packets of the same header,
 * of a header that differs in a field word, damaged or cut ones, pushed whole
 * and a byte at a time. */
static void test_remembered_header(void)
{
    /* B1, B2 (same group byte, another field word), B1, B1 with a bad CRC, B1
     * cut after 10 bytes by B2, B1, B1, B1 cut by the end of the stream */
    static const struct {
        const unsigned char *bytes;
        size_t n;
        int kind;
    } parts[] = {
        {b1, sizeof b1, QN_VN_EVENT_BINARY}, {b2, sizeof b2, QN_VN_EVENT_BINARY},
        {b1, sizeof b1, QN_VN_EVENT_BINARY}, {NULL, sizeof b1, 100 + QN_VN_BAD_CHECKSUM},
        {b1, 10, 100 + QN_VN_BAD_CHECKSUM},  {b2, sizeof b2, QN_VN_EVENT_BINARY},
        {b1, sizeof b1, QN_VN_EVENT_BINARY}, {b1, sizeof b1, QN_VN_EVENT_BINARY},
        {b1, 10, 100 + QN_VN_TRUNCATED},
    };
    const size_t np = sizeof parts / sizeof parts[0];
    unsigned char stream[256];
    size_t n = 0, k, chunk;
    static qn_vn_stream st;
    qn_vn_event ev;
    for (k = 0; k < np; k++) {
        memcpy(stream + n, parts[k].bytes ? parts[k].bytes : b1, parts[k].n);
        if (parts[k].bytes == NULL)
            stream[n + parts[k].n - 1] ^= 0x01;
        n += parts[k].n;
    }
    for (chunk = 1; chunk <= n; chunk += n - 1) {
        size_t pos = 0, got = 0, bad = 0;
        qn_vn_stream_init(&st, 0);
        for (;;) {
            if (pos < n)
                pos += qn_vn_push(&st, stream + pos, pos + chunk <= n ? chunk : n - pos);
            else
                qn_vn_finish(&st);
            while (qn_vn_next(&st, &ev)) {
                const int kind = ev.kind == QN_VN_EVENT_REJECTED ? 100 + ev.reason : (int)ev.kind;
                bad += got >= np || kind != parts[got].kind || ev.length != parts[got].n;
                got++;
            }
            if (st.at_end)
                break;
        }
        CHECK(got == np && bad == 0, "remembered binary header: the events of a walk each time");
    }
}

int main(int argc, char **argv)
{
    test_checksums();
    test_ascii();
    test_replies();
    test_tables();
    test_ascii_messages();
    test_binary();
    test_binary_groups();
    test_corruption();
    test_framing();
    test_remembered_header();
    if (argc > 1) {
        test_capture(argv[1], "log.txt", 0);
        test_capture(argv[1], "0513test.txt", 1);
        test_capture_shapes(argv[1]);
    } else {
        printf("test_vn: no data folder given, the VN-100 capture tests are skipped\n");
    }
    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures != 0;
}
