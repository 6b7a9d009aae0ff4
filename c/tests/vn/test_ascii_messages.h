/*
 * test_ascii_messages.h — the ASCII messages of the table one by one (from
 * test_vn.c, whose parse helpers it uses): the published sentences of the
 * manuals with their values, a sentence of every message and of its
 * register read built here with known values, integer and hex fields, the
 * trailers of register 30 in each combination, and wrong field counts.
 */

/* "$VN<header>" (or "$VNRRG,<reg>" when reg) with field k printed as k + 0.25,
 * an integer field as k + 1 (in hex where the table says), then extra */
static qn_vn_status build(const qn_vn_message_info *m, int reg, int fields, const char *extra,
                          qn_vn_ascii *out)
{
    char body[600];
    int len = reg ? sprintf(body, "VNRRG,%d", reg) : sprintf(body, "VN%s", m->header), k;
    for (k = 0; k < fields; k++) {
        if (m->hex >> k & 1u)
            len += sprintf(body + len, ",%04X", k + 1);
        else if (m->integers >> k & 1u)
            len += sprintf(body + len, ",%d", k + 1);
        else
            len += sprintf(body + len, ",%+.2f", k + 0.25);
    }
    sprintf(body + len, "%s", extra);
    return parse_xor(body, out);
}

/* msg holds the values build printed for m */
static int built_values(const qn_vn_message_info *m, const qn_vn_ascii *msg)
{
    int k;
    if (msg->type != m->type || msg->n != m->fields)
        return 0;
    for (k = 0; k < m->fields; k++)
        if (msg->v[k] != (m->integers >> k & 1u ? k + 1 : k + 0.25))
            return 0;
    return 1;
}

static void test_ascii_messages(void)
{
    size_t n, k;
    const qn_vn_message_info *m = qn_vn_ascii_messages(&n);
    qn_vn_ascii msg;
    const char *const trailer_forms[] = {",S00A5", ",T123", ",S00A5,T123", ""};
    const char *const bad_trailers[] = {",T123,S00A5", ",S00A5,S00A5", ",S0A5",  ",T+12",
                                        ",T1.5",       ",T",           ",S00G5", ",X12",
                                        ",T12,T12",    ",",            ",S00A5,"};
    CHECK(n == 21, "21 async output types");
    for (k = 0; k < n; k++) {
        size_t j;
        CHECK(k == 0 || strcmp(m[k - 1].header, m[k].header) < 0,
              "the table is sorted by header (its look-up is a binary search)");
        for (j = 0; j < k; j++)
            CHECK(m[j].reg != m[k].reg, "each message has a register of its own");
        CHECK((m[k].hex & ~m[k].integers) == 0 && m[k].fields <= QN_VN_MAX_FIELDS && m[k].reg > 0,
              "hex fields are integer fields; a register for each");
        CHECK(build(&m[k], 0, m[k].fields, "", &msg) == QN_VN_OK && built_values(&m[k], &msg) &&
                  msg.reg == 0 && msg.trailers == 0,
              "each message with its values, no trailers");
        CHECK(build(&m[k], m[k].reg, m[k].fields, "", &msg) == QN_VN_OK &&
                  built_values(&m[k], &msg) && msg.reg == m[k].reg,
              "each register read is its message, register set");
        CHECK(build(&m[k], 0, m[k].fields - 1, "", &msg) == QN_VN_MALFORMED &&
                  build(&m[k], 0, m[k].fields + 1, "", &msg) == QN_VN_MALFORMED &&
                  build(&m[k], m[k].reg, m[k].fields - 1, "", &msg) == QN_VN_MALFORMED &&
                  build(&m[k], m[k].reg, m[k].fields + 1, "", &msg) == QN_VN_MALFORMED,
              "one field too few or too many is malformed");
        for (j = 0; j < sizeof trailer_forms / sizeof trailer_forms[0]; j++) {
            const char *t = trailer_forms[j];
            const unsigned want = (strchr(t, 'S') ? QN_VN_TRAILER_STATUS : 0u) |
                                  (strchr(t, 'T') ? QN_VN_TRAILER_COUNT : 0u);
            CHECK(build(&m[k], 0, m[k].fields, t, &msg) == QN_VN_OK && built_values(&m[k], &msg) &&
                      msg.trailers == want &&
                      (!(want & QN_VN_TRAILER_STATUS) || msg.status == 0xA5u) &&
                      (!(want & QN_VN_TRAILER_COUNT) || msg.count == 123.0),
                  "trailers: none, status, count, both; their values");
        }
        for (j = 0; j < sizeof bad_trailers / sizeof bad_trailers[0]; j++)
            CHECK(build(&m[k], 0, m[k].fields, bad_trailers[j], &msg) == QN_VN_MALFORMED,
                  "trailers out of order, repeated, of the wrong width or form: malformed");
    }
    {
        /* before, between and after the rows of the binary search, and near misses */
        const char *const unknown[] = {"VNAAA,1", "VNABC,1", "VNYPQ,1", "VNZZZ,1",
                                       "VNGP2,1", "VNG2,1",  "VNYPRX,1", "VNypr,1"};
        for (k = 0; k < sizeof unknown / sizeof unknown[0]; k++)
            CHECK(parse_xor(unknown[k], &msg) == QN_VN_UNKNOWN,
                  "a header outside the table is unknown");
    }

    /* published sentences (docs/VECTORNAV_PROTOCOL.md 2.2) */
    CHECK(parse("$VNRRG,58,333733.000159,1694,3,05,+32.95622080,-096.71415970,+00169.457,"
                "-000.850,-000.580,-002.860,+005.573,+003.644,+009.760,+003.320,2.00E-08*0E",
                0, &msg) == QN_VN_OK &&
              msg.type == QN_VN_GPS && msg.reg == 58 && msg.n == 15 &&
              msg.v[0] == 333733.000159 && msg.v[1] == 1694 && msg.v[2] == 3 && msg.v[3] == 5 &&
              msg.v[4] == 32.95622080 && msg.v[5] == -96.71415970 && msg.v[6] == 169.457 &&
              msg.v[9] == -2.860 && msg.v[12] == 9.760 && msg.v[13] == 3.320 &&
              msg.v[14] == 2.00E-08,
          "A16: VN-200 register 58, GPS solution LLA (UM004 p.44)");
    CHECK(parse("$VNRRG,63,333811.902862,1694,0004,+009.500,-004.754,-000.225,+32.95602815,"
                "-096.71424297,+00171.195,-000.840,-000.396,-000.109,07.8,01.6,0.23*5F",
                0, &msg) == QN_VN_OK &&
              msg.type == QN_VN_INS && msg.reg == 63 && msg.v[2] == 4 && msg.v[3] == 9.5 &&
              msg.v[7] == -96.71424297 && msg.v[14] == 0.23,
          "A12: register 63, INS solution LLA");
    CHECK(parse("$VNRRG,80,+0.665016,-000.119,-000.409,-000.025,+000.011,-000.084,-006.702*6A", 0,
                &msg) == QN_VN_OK &&
              msg.type == QN_VN_DTV && msg.reg == 80 && msg.v[0] == 0.665016 &&
              msg.v[1] == -0.119 && msg.v[6] == -6.702,
          "A17: register 80, delta theta and velocity");
    CHECK(parse("$VNYBA,+059.745,+003.857,-004.949,+00.001,-00.008,+00.150,+00.000478,-00.000896,"
                "-00.001366*5B",
                0, &msg) == QN_VN_OK &&
              msg.type == QN_VN_YBA && msg.v[0] == 59.745 && msg.v[5] == 0.150 &&
              msg.v[8] == -0.001366 && msg.trailers == 0,
          "A11: YBA");
    CHECK(parse("$VNQMR,+0.004183,+0.001149,+0.089285,+0.995997,+00.0113,-00.2384,+00.1800,+00.020,"
                "-00.092,-09.683,-00.000272,+00.000824,+00.000073,T0000000543*3D",
                0, &msg) == QN_VN_OK &&
              msg.type == QN_VN_QMR && msg.v[3] == 0.995997 && msg.v[12] == 0.000073 &&
              msg.trailers == QN_VN_TRAILER_COUNT && msg.count == 543,
          "A10: QMR with a count trailer");
    CHECK(parse("$VNYPR,+010.071,+000.278,-002.026,T1162704*2F", 0, &msg) == QN_VN_OK &&
              msg.trailers == QN_VN_TRAILER_COUNT && msg.count == 1162704 && msg.v[2] == -2.026 &&
              parse("$VNYPR,+010.071,+000.278,-002.026,S0000*1F", 0, &msg) == QN_VN_OK &&
              msg.trailers == QN_VN_TRAILER_STATUS && msg.status == 0,
          "A7: YPR with the count, and with the status (UM001 p.69)");

    /* integer fields hold integers, the hex ones hex digits */
    CHECK(parse_xor("VNGPS,1.5,2048.0,3,05,1,2,3,4,5,6,7,8,9,10,11", &msg) == QN_VN_MALFORMED &&
              parse_xor("VNGPS,1.5,2048,-3,05,1,2,3,4,5,6,7,8,9,10,11", &msg) == QN_VN_MALFORMED &&
              parse_xor("VNGPS,1.5,2048,3,,1,2,3,4,5,6,7,8,9,10,11", &msg) == QN_VN_MALFORMED &&
              parse_xor("VNGPS,1.5,2048,3,05,1,2,3,4,5,6,7,8,9,10,11", &msg) == QN_VN_OK &&
              msg.v[1] == 2048 && msg.v[3] == 5,
          "GPS week, fix and satellites: unsigned decimal integers");
    CHECK(parse_xor("VNINE,1.5,2048,80G5,1,2,3,4,5,6,7,8,9,10,11,12", &msg) == QN_VN_MALFORMED &&
              parse_xor("VNINE,1.5,2048,+805,1,2,3,4,5,6,7,8,9,10,11,12", &msg) == QN_VN_MALFORMED &&
              parse_xor("VNINE,1.5,2048,80a5,1,2,3,4,5,6,7,8,9,10,11,12", &msg) == QN_VN_OK &&
              msg.type == QN_VN_INE && msg.v[2] == 0x80A5 && msg.v[14] == 12,
          "INS status: hex digits only");
}
