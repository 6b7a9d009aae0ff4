/*
 * vn_protocol.c — VectorNav checksums and ASCII messages (see quatnav_vn.h).
 * Formats from the VN-100 user manual (UM001), sections on the ASCII protocol
 * and the output registers; summarized in docs/VECTORNAV_PROTOCOL.md.
 */
#include "quatnav_vn.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

/* c in each of the 8 bytes of an unsigned long long (for the 8-bytes-at-a-time loops) */
#define BYTES(c) (0x0101010101010101ull * (c))

unsigned qn_vn_checksum8(const unsigned char *data, size_t n)
{
    unsigned x = 0;
    size_t i;
    for (i = 0; i < n; i++)
        x ^= data[i];
    return x;
}

/* CRC-16/CCITT with initial value 0, a byte at a time from a table: entry c
 * is the CRC of the byte c followed by zeros, i.e. c << 8 shifted through the
 * polynomial 0x1021 eight times (c/tests/test_vn.c recomputes every entry
 * bitwise, and the published vectors check the whole). */
static const unsigned short crc_table[256] = {
    0x0000, 0x1021, 0x2042, 0x3063, 0x4084, 0x50A5, 0x60C6, 0x70E7,
    0x8108, 0x9129, 0xA14A, 0xB16B, 0xC18C, 0xD1AD, 0xE1CE, 0xF1EF,
    0x1231, 0x0210, 0x3273, 0x2252, 0x52B5, 0x4294, 0x72F7, 0x62D6,
    0x9339, 0x8318, 0xB37B, 0xA35A, 0xD3BD, 0xC39C, 0xF3FF, 0xE3DE,
    0x2462, 0x3443, 0x0420, 0x1401, 0x64E6, 0x74C7, 0x44A4, 0x5485,
    0xA56A, 0xB54B, 0x8528, 0x9509, 0xE5EE, 0xF5CF, 0xC5AC, 0xD58D,
    0x3653, 0x2672, 0x1611, 0x0630, 0x76D7, 0x66F6, 0x5695, 0x46B4,
    0xB75B, 0xA77A, 0x9719, 0x8738, 0xF7DF, 0xE7FE, 0xD79D, 0xC7BC,
    0x48C4, 0x58E5, 0x6886, 0x78A7, 0x0840, 0x1861, 0x2802, 0x3823,
    0xC9CC, 0xD9ED, 0xE98E, 0xF9AF, 0x8948, 0x9969, 0xA90A, 0xB92B,
    0x5AF5, 0x4AD4, 0x7AB7, 0x6A96, 0x1A71, 0x0A50, 0x3A33, 0x2A12,
    0xDBFD, 0xCBDC, 0xFBBF, 0xEB9E, 0x9B79, 0x8B58, 0xBB3B, 0xAB1A,
    0x6CA6, 0x7C87, 0x4CE4, 0x5CC5, 0x2C22, 0x3C03, 0x0C60, 0x1C41,
    0xEDAE, 0xFD8F, 0xCDEC, 0xDDCD, 0xAD2A, 0xBD0B, 0x8D68, 0x9D49,
    0x7E97, 0x6EB6, 0x5ED5, 0x4EF4, 0x3E13, 0x2E32, 0x1E51, 0x0E70,
    0xFF9F, 0xEFBE, 0xDFDD, 0xCFFC, 0xBF1B, 0xAF3A, 0x9F59, 0x8F78,
    0x9188, 0x81A9, 0xB1CA, 0xA1EB, 0xD10C, 0xC12D, 0xF14E, 0xE16F,
    0x1080, 0x00A1, 0x30C2, 0x20E3, 0x5004, 0x4025, 0x7046, 0x6067,
    0x83B9, 0x9398, 0xA3FB, 0xB3DA, 0xC33D, 0xD31C, 0xE37F, 0xF35E,
    0x02B1, 0x1290, 0x22F3, 0x32D2, 0x4235, 0x5214, 0x6277, 0x7256,
    0xB5EA, 0xA5CB, 0x95A8, 0x8589, 0xF56E, 0xE54F, 0xD52C, 0xC50D,
    0x34E2, 0x24C3, 0x14A0, 0x0481, 0x7466, 0x6447, 0x5424, 0x4405,
    0xA7DB, 0xB7FA, 0x8799, 0x97B8, 0xE75F, 0xF77E, 0xC71D, 0xD73C,
    0x26D3, 0x36F2, 0x0691, 0x16B0, 0x6657, 0x7676, 0x4615, 0x5634,
    0xD94C, 0xC96D, 0xF90E, 0xE92F, 0x99C8, 0x89E9, 0xB98A, 0xA9AB,
    0x5844, 0x4865, 0x7806, 0x6827, 0x18C0, 0x08E1, 0x3882, 0x28A3,
    0xCB7D, 0xDB5C, 0xEB3F, 0xFB1E, 0x8BF9, 0x9BD8, 0xABBB, 0xBB9A,
    0x4A75, 0x5A54, 0x6A37, 0x7A16, 0x0AF1, 0x1AD0, 0x2AB3, 0x3A92,
    0xFD2E, 0xED0F, 0xDD6C, 0xCD4D, 0xBDAA, 0xAD8B, 0x9DE8, 0x8DC9,
    0x7C26, 0x6C07, 0x5C64, 0x4C45, 0x3CA2, 0x2C83, 0x1CE0, 0x0CC1,
    0xEF1F, 0xFF3E, 0xCF5D, 0xDF7C, 0xAF9B, 0xBFBA, 0x8FD9, 0x9FF8,
    0x6E17, 0x7E36, 0x4E55, 0x5E74, 0x2E93, 0x3EB2, 0x0ED1, 0x1EF0,
};

unsigned qn_vn_crc16_update(unsigned crc, const unsigned char *data, size_t n)
{
    size_t i;
    crc &= 0xFFFFu;
    for (i = 0; i < n; i++)
        crc = ((crc << 8) & 0xFFFFu) ^ crc_table[(crc >> 8) ^ data[i]];
    return crc;
}

unsigned qn_vn_crc16(const unsigned char *data, size_t n)
{
    return qn_vn_crc16_update(0, data, n);
}

/* value of a hex digit, or -1 */
static int hex_digit(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

/* s[0..n-1] as an unsigned hex number of 1..8 digits; 0 if it is not one */
static int parse_hex(const char *s, size_t n, unsigned long *out)
{
    size_t i;
    unsigned long v = 0;
    if (n == 0 || n > 8)
        return 0;
    for (i = 0; i < n; i++) {
        int d = hex_digit(s[i]);
        if (d < 0)
            return 0;
        v = v * 16 + (unsigned long)d;
    }
    *out = v;
    return 1;
}

/*
 * s[0..n-1] as a decimal number [+-]digits[.digits][(e|E)[+-]digits], without
 * the C library (strtod depends on the locale). The digits, up to 19
 * significant ones, make an integer m scaled by powers of ten; when m < 2^53
 * and the scale is 10^-22..10^22 (VectorNav prints far fewer digits) that is
 * one correctly rounded operation on exact values (Clinger 1990, "How to read
 * floating point numbers accurately", the fast path), otherwise within a few
 * ulp. Returns 0 if s is not such a number.
 */
static int parse_decimal(const char *s, size_t n, double *out)
{
    static const double pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    size_t i = 0;
    int negative = 0, digits = 0, significant = 0, exp10 = 0, exp_sign = 1, e = 0;
    unsigned long long m = 0; /* C99 guarantees 64 bits */
    double v;
    if (i < n && (s[i] == '+' || s[i] == '-'))
        negative = s[i++] == '-';
    for (; i < n && s[i] >= '0' && s[i] <= '9'; i++, digits++) {
        if (significant < 19) {
            m = m * 10 + (unsigned long long)(s[i] - '0');
            significant += m != 0;
        } else {
            exp10++; /* digits beyond 19 only scale */
        }
    }
    if (i < n && s[i] == '.') {
        for (i++; i < n && s[i] >= '0' && s[i] <= '9'; i++, digits++) {
            if (significant < 19) {
                m = m * 10 + (unsigned long long)(s[i] - '0');
                significant += m != 0;
                exp10--;
            }
        }
    }
    if (digits == 0)
        return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        int edigits = 0;
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-'))
            exp_sign = s[i++] == '-' ? -1 : 1;
        for (; i < n && s[i] >= '0' && s[i] <= '9'; i++, edigits++)
            if (e < 10000)
                e = e * 10 + (s[i] - '0');
        if (edigits == 0)
            return 0;
        exp10 += exp_sign * e;
    }
    if (i != n)
        return 0;
    v = (double)m;
    if (exp10 < 0) {
        for (; exp10 < -22; exp10 += 22)
            v /= pow10[22];
        v /= pow10[-exp10];
    } else {
        for (; exp10 > 22; exp10 -= 22)
            v *= pow10[22];
        v *= pow10[exp10];
    }
    *out = negative ? -v : v;
    return 1;
}

/* the end of the field that starts at s: the next comma, or end */
static const char *field_end(const char *s, const char *end)
{
    while (s < end && *s != ',')
        s++;
    return s;
}

/*
 * The number that starts at s, before end, which points at the line's '*'
 * (so that the digit loops need no bound: they stop there at the latest): its
 * value in *out and a pointer to the byte after it, or NULL if s does not
 * start one. The numbers VectorNav prints ([+-]digits.digits, at most 19
 * digits, below 2^53 as an integer) are read here in one pass, as the
 * division m / 10^k of parse_decimal's fast path (the same value); any other
 * (an exponent, more digits) goes to parse_decimal over the whole field.
 */
static const char *parse_number(const char *s, const char *end, double *out)
{
    static const double pow10[20] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,
                                     1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19};
    const char *p = s, *digits, *dot = 0;
    unsigned long long m = 0; /* wraps beyond 19 digits, which go to parse_decimal */
    unsigned d;
    int negative = 0;
    size_t count, frac;
    if (*p == '+' || *p == '-')
        negative = *p++ == '-';
    digits = p;
    for (; (d = (unsigned)(*p - '0')) < 10u; p++)
        m = m * 10 + d;
    if (*p == '.')
        for (dot = p++; (d = (unsigned)(*p - '0')) < 10u; p++)
            m = m * 10 + d;
    count = (size_t)(p - digits) - (dot != 0);
    frac = dot ? (size_t)(p - dot - 1) : 0;
    if (count == 0)
        return 0;
    if (count > 19 || m > 1ull << 53 || *p == 'e' || *p == 'E' || *p == '.') {
        const char *q = field_end(s, end);
        return parse_decimal(s, (size_t)(q - s), out) ? q : 0;
    }
    *out = negative ? -((double)m / pow10[frac]) : (double)m / pow10[frac];
    return p;
}

typedef struct {
    const char *header; /* after "$VN" */
    qn_vn_ascii_type type;
    int fields;
    int reg; /* the register read ($VNRRG) with the same content, or 0 */
} message_spec;

/* $VNINS: time [s], week, status (hex), yaw, pitch, roll [deg], latitude,
 * longitude [deg], altitude [m], velocity NED [m/s], attitude, position and
 * velocity uncertainty */
static const message_spec messages[] = {
    {"YPR", QN_VN_YPR, 3, 8},   {"QTN", QN_VN_QTN, 4, 9}, {"QMR", QN_VN_QMR, 13, 15},
    {"YMR", QN_VN_YMR, 12, 27}, {"MAR", QN_VN_MAR, 9, 0}, {"YBA", QN_VN_YBA, 9, 0},
    {"YIA", QN_VN_YIA, 9, 0},   {"INS", QN_VN_INS, 15, 0},
};
#define N_MESSAGES (sizeof messages / sizeof messages[0])
#define INS_STATUS_FIELD 2

int qn_vn_ascii_fields(qn_vn_ascii_type type)
{
    size_t k;
    for (k = 0; k < N_MESSAGES; k++)
        if (messages[k].type == type)
            return messages[k].fields;
    return 0;
}

const char *qn_vn_ascii_header(qn_vn_ascii_type type)
{
    size_t k;
    for (k = 0; k < N_MESSAGES; k++)
        if (messages[k].type == type)
            return messages[k].header;
    return 0;
}

static const message_spec *find_header(const char *s, size_t n)
{
    size_t k;
    if (n != 3)
        return 0;
    for (k = 0; k < N_MESSAGES; k++)
        if (s[0] == messages[k].header[0] && s[1] == messages[k].header[1] &&
            s[2] == messages[k].header[2])
            return &messages[k];
    return 0;
}

static const message_spec *find_register(unsigned long reg)
{
    size_t k;
    for (k = 0; k < N_MESSAGES; k++)
        if (messages[k].reg != 0 && (unsigned long)messages[k].reg == reg)
            return &messages[k];
    return 0;
}

static int line_byte(unsigned char c)
{
    return c >= ' ' && c <= '~' && c != '$';
}

/*
 * scan_line's bulk, a word at a time: from text[1], the index of the first byte
 * that cannot be in the line or is '*' (or where less than a word is left),
 * with *acc the XOR of the bytes before it in 8-byte lanes. 16 bytes at a time
 * with SSE2 (every x86-64 has it); elsewhere, or with -DQN_NO_SIMD (which the C
 * tests and the fuzzer build too), 8 at a time in portable C.
 */
#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QN_NO_SIMD)
#include <emmintrin.h>

static size_t scan_words(const unsigned char *text, size_t n, unsigned long long *acc)
{
    const __m128i lane = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    __m128i x = _mm_setzero_si128();
    unsigned long long lo, hi;
    size_t i = 1;
    for (; i + 16 <= n; i += 16) {
        const __m128i v = _mm_loadu_si128((const __m128i *)(const void *)(text + i));
        /* a signed compare: control bytes and those above 0x7F are below ' ' */
        const __m128i special = _mm_or_si128(
            _mm_or_si128(_mm_cmplt_epi8(v, _mm_set1_epi8(' ')), _mm_cmpeq_epi8(v, _mm_set1_epi8(0x7F))),
            _mm_or_si128(_mm_cmpeq_epi8(v, _mm_set1_epi8('$')), _mm_cmpeq_epi8(v, _mm_set1_epi8('*'))));
        const int bits = _mm_movemask_epi8(special);
        if (bits != 0) { /* the bytes before the first special one */
            const int j = __builtin_ctz((unsigned)bits);
            x = _mm_xor_si128(x, _mm_and_si128(v, _mm_cmplt_epi8(lane, _mm_set1_epi8((char)j))));
            i += (size_t)j;
            break;
        }
        x = _mm_xor_si128(x, v);
    }
    memcpy(&lo, &x, 8);
    memcpy(&hi, (const unsigned char *)&x + 8, 8);
    *acc = lo ^ hi;
    return i;
}
#else
/* 8 bytes at a time (SWAR, portable C99: memcpy into an integer, so the byte
 * order does not matter): bit 7 of byte j of the result is set when byte j of
 * w is a control byte, above '~', '$' or '*'. Each test adds to bytes below
 * 0x80 only, so no carry crosses into the next byte and every bit is exact. */
static unsigned long long special_bytes(unsigned long long w)
{
    const unsigned long long v = w & BYTES(0x7F);
    return (w | ~(v + BYTES(0x60)) | (v + BYTES(0x01)) | ~((v ^ BYTES('$')) + BYTES(0x7F)) |
            ~((v ^ BYTES('*')) + BYTES(0x7F))) &
           BYTES(0x80);
}

static size_t scan_words(const unsigned char *text, size_t n, unsigned long long *acc)
{
    unsigned long long w, x = 0;
    size_t i = 1;
    for (; i + 8 <= n; i += 8) {
        memcpy(&w, text + i, 8);
        if (special_bytes(w))
            break;
        x ^= w;
    }
    *acc = x;
    return i;
}
#endif

/* How far a line from text[0] == '$' can go in text[0..n): the index of the
 * first byte that cannot be in it (a control byte, a byte above '~' or another
 * '$'), or n. *star is the first '*' before that (or that index), and *x the
 * XOR of the bytes text[1..star). The line is read once for its end and its
 * checksum, mostly a word at a time. */
static size_t scan_line(const unsigned char *text, size_t n, size_t *star, unsigned *x)
{
    unsigned long long acc;
    size_t i = scan_words(text, n, &acc);
    for (; i < n && line_byte(text[i]) && text[i] != '*'; i++)
        acc ^= text[i];
    *star = i;
    for (; i < n && line_byte(text[i]); i++) /* the checksum after the '*' */
        ;
    acc ^= acc >> 32;
    acc ^= acc >> 16;
    acc ^= acc >> 8;
    *x = (unsigned)(acc & 0xFFu);
    return i;
}

/* The message text[0..n) whose bytes scan_line accepted, with its star and XOR. */
static qn_vn_status parse_line(const char *text, size_t n, size_t star, unsigned x, unsigned flags,
                               qn_vn_ascii *msg)
{
    const message_spec *spec;
    const char *p, *q, *const end = text + star;
    size_t i;
    unsigned long given, h, reg = 0;
    int is_register, k, hex_field, trailers = 0; /* trailers: 1 when S seen, 2 when T */
    if (n < 7 || text[0] != '$' || text[1] != 'V' || text[2] != 'N' || star == n)
        return QN_VN_MALFORMED;
    /* the checksum: 2 hex digits (XOR), 4 (CRC-16) or XX (off) */
    if (n - star - 1 == 2 && text[star + 1] == 'X' && text[star + 2] == 'X') {
        if (!(flags & QN_VN_ALLOW_NO_CHECKSUM))
            return QN_VN_NO_CHECKSUM;
    } else if (!parse_hex(text + star + 1, n - star - 1, &given)) {
        return QN_VN_MALFORMED;
    } else if (n - star - 1 == 2) {
        if (given != x)
            return QN_VN_BAD_CHECKSUM;
    } else if (n - star - 1 == 4) {
        if (given != qn_vn_crc16((const unsigned char *)text + 1, star - 1))
            return QN_VN_BAD_CHECKSUM;
    } else {
        return QN_VN_MALFORMED;
    }
    /* the header ends at the first comma */
    for (i = 3; i < star && text[i] != ','; i++)
        ;
    if (i == star)
        return QN_VN_MALFORMED;
    is_register = i - 3 == 3 && text[3] == 'R' && text[4] == 'R' && text[5] == 'G';
    spec = is_register ? 0 : find_header(text + 3, i - 3);
    if (!is_register && spec == 0)
        return QN_VN_UNKNOWN;
    /* the fields, split on commas (their widths differ between firmware versions) */
    p = text + i + 1;
    if (is_register) {
        double v;
        q = field_end(p, end);
        if (!parse_decimal(p, (size_t)(q - p), &v) || v < 0 || v > 255 || v != (int)v)
            return QN_VN_MALFORMED;
        reg = (unsigned long)v;
        spec = find_register(reg);
        if (spec == 0)
            return QN_VN_UNKNOWN;
        if (q == end)
            return QN_VN_MALFORMED;
        p = q + 1;
    }
    hex_field = spec->type == QN_VN_INS ? INS_STATUS_FIELD : -1;
    for (k = 0;; p = q + 1) {
        if (k == hex_field) {
            q = field_end(p, end);
            if (!parse_hex(p, (size_t)(q - p), &h))
                return QN_VN_MALFORMED;
            msg->v[k] = (double)h;
        } else {
            q = parse_number(p, end, &msg->v[k]);
            if (q == 0 || (q != end && *q != ','))
                return QN_VN_MALFORMED;
        }
        if (++k == spec->fields)
            break;
        if (q == end)
            return QN_VN_MALFORMED; /* too few values */
    }
    /* optional trailers (register 30): ",S" + 4 hex digits of status, then ",T" +
     * a decimal count; covered by the checksum, not reported */
    while (q != end) {
        double v;
        size_t len;
        p = q + 1;
        len = (size_t)((q = field_end(p, end)) - p);
        if (trailers == 0 && len == 5 && p[0] == 'S' && parse_hex(p + 1, 4, &h))
            trailers = 1;
        else if (trailers < 2 && len >= 2 && p[0] == 'T' && p[1] != '+' && p[1] != '-' &&
                 parse_decimal(p + 1, len - 1, &v))
            trailers = 2;
        else
            return QN_VN_MALFORMED;
    }
    msg->n = spec->fields;
    msg->type = spec->type;
    msg->reg = (int)reg;
    return QN_VN_OK;
}

qn_vn_status qn_vn_parse_ascii(const char *text, size_t n, unsigned flags, qn_vn_ascii *msg)
{
    size_t star;
    unsigned x;
    if (n == 0 || text[0] != '$' || scan_line((const unsigned char *)text, n, &star, &x) != n)
        return QN_VN_MALFORMED;
    return parse_line(text, n, star, x, flags, msg);
}

/* ---- streaming ---------------------------------------------------------- */

#define SYNC_BINARY 0xFA

static int starts_record(unsigned char c)
{
    return c == '$' || c == SYNC_BINARY;
}

void qn_vn_stream_init(qn_vn_stream *s, unsigned flags)
{
    s->start = s->end = 0;
    s->offset = 0;
    s->line = 1;
    s->flags = flags;
    s->at_end = 0;
}

size_t qn_vn_push(qn_vn_stream *s, const unsigned char *data, size_t n)
{
    size_t room;
    if (s->start > 0) { /* keep what is held at the front */
        memmove(s->buf, s->buf + s->start, s->end - s->start);
        s->end -= s->start;
        s->start = 0;
    }
    room = QN_VN_BUFFER - s->end;
    if (n > room)
        n = room;
    memcpy(s->buf + s->end, data, n);
    s->end += n;
    return n;
}

void qn_vn_finish(qn_vn_stream *s)
{
    s->at_end = 1;
}

/* the LF bytes in p[0..n), 8 at a time as in special_bytes */
static unsigned long count_lf(const unsigned char *p, size_t n)
{
    size_t i = 0;
    unsigned long count = 0;
    for (; i + 8 <= n; i += 8) {
        unsigned long long w, zero;
        memcpy(&w, p + i, 8);
        w ^= BYTES('\n');
        zero = ~(((w & BYTES(0x7F)) + BYTES(0x7F)) | w) & BYTES(0x80); /* 0x80 where LF was */
        count += (unsigned long)(((zero >> 7) * BYTES(1)) >> 56);  /* the sum of the bytes */
    }
    for (; i < n; i++)
        count += p[i] == '\n';
    return count;
}

/* Emits buf[start, start + length) as an event and moves past it; its first
 * no_lf bytes are known to hold no LF (the line count skips them). */
static int emit(qn_vn_stream *s, qn_vn_event *ev, qn_vn_event_kind kind, int reason, size_t length,
                size_t no_lf)
{
    ev->kind = kind;
    ev->reason = reason;
    ev->offset = s->offset;
    ev->line = s->line;
    ev->length = length;
    ev->bytes = s->buf + s->start;
    s->line += count_lf(s->buf + s->start + no_lf, length - no_lf);
    s->start += length;
    s->offset += length;
    return 1;
}

/* Whether waiting can change a decision: not after qn_vn_finish, and not when
 * the buffer is full (then the bytes held must be decided on as they are). */
static int more_may_come(const qn_vn_stream *s)
{
    return !s->at_end && s->end - s->start < QN_VN_BUFFER;
}

/* the first index in [from, to) that could start a record, or to */
static size_t next_start(const qn_vn_stream *s, size_t from, size_t to)
{
    while (from < to && !starts_record(s->buf[from]))
        from++;
    return from;
}

/* CR and LF bytes at buf[i..): how many (the line end of a record) */
static size_t line_end(const qn_vn_stream *s, size_t i)
{
    size_t k = i;
    while (k < s->end && (s->buf[k] == '\r' || s->buf[k] == '\n'))
        k++;
    return k - i;
}

static int next_ascii(qn_vn_stream *s, qn_vn_event *ev)
{
    const size_t a = s->start, held = s->end - a;
    size_t i, eol, star;
    unsigned x;
    qn_vn_status status;
    i = a + scan_line(s->buf + a, held < QN_VN_MAX_ASCII ? held : QN_VN_MAX_ASCII, &star, &x);
    if (i - a >= QN_VN_MAX_ASCII)
        return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_MALFORMED, next_start(s, a + 1, i) - a, 0);
    if (i == s->end && more_may_come(s))
        return 0; /* the line may go on */
    if (i == s->end || (s->buf[i] != '\r' && s->buf[i] != '\n'))
        return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_TRUNCATED, i - a, 0);
    eol = line_end(s, i);
    if (i + eol == s->end && more_may_come(s))
        return 0; /* more of the line end may come */
    status = parse_line((const char *)s->buf + a, i - a, star, x, s->flags, &ev->ascii);
    if (status == QN_VN_OK)
        return emit(s, ev, QN_VN_EVENT_ASCII, 0, i - a + eol, i - a);
    return emit(s, ev, QN_VN_EVENT_REJECTED, (int)status, i - a + eol, i - a);
}

/*
 * Binary packets (docs/VECTORNAV_PROTOCOL.md §3): sync 0xFA, a group byte, one
 * little-endian field word per group present, the fields in group and bit
 * order, and the CRC-16 (most significant byte first) over all after the sync
 * byte, so that the CRC of bytes 1..end is 0. There is no length field: the
 * length follows from the field sizes below (bits 0-14 of each group's word).
 * 0 marks fields whose size no source settles (unnamed, contested or of
 * variable length) and the extension bits: such a packet is reported as of
 * unknown layout rather than guessed.
 */
static const unsigned char field_size[7][15] = {
    {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8},   /* common */
    {8, 8, 8, 2, 8, 8, 8, 4, 4, 1, 0, 0, 0, 0, 0},            /* time */
    {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 2, 0, 0, 0},    /* IMU */
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, 0},      /* GNSS1 */
    {2, 12, 16, 36, 12, 12, 12, 12, 12, 0, 0, 0, 0, 0, 0},    /* attitude */
    {2, 24, 24, 12, 12, 12, 12, 12, 12, 4, 4, 0, 0, 0, 0},    /* INS */
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, 0},      /* GNSS2 */
};

/* Walks the header of the binary packet p[0..held): returns its length (> 0)
 * when known, 0 when more bytes are needed to tell, -1 for an unknown layout,
 * -2 for a malformed header. When the packet holds field (group, bit), *pos is
 * set to that field's offset in it (else left alone). */
size_t qn_vn_binary_header_length(const unsigned char *packet)
{
    size_t words = 0;
    int g;
    for (g = 0; g < 7; g++)
        words += (packet[1] >> g) & 1u;
    return 2 + 2 * words;
}

static long walk_header(const unsigned char *p, size_t held, int group, int bit, size_t *pos)
{
    size_t k = 0;
    unsigned groups;
    long length;
    int g, b;
    if (held < 2)
        return 0;
    groups = p[1];
    if (groups == 0)
        return -2;
    if (groups & 0x80u) /* a second group byte */
        return -1;
    if (held < qn_vn_binary_header_length(p))
        return 0;
    length = (long)qn_vn_binary_header_length(p);
    for (g = 0; g < 7; g++) {
        unsigned word;
        if (!((groups >> g) & 1u))
            continue;
        word = p[2 + 2 * k] | (unsigned)p[3 + 2 * k] << 8;
        k++;
        if (word == 0)
            return -2;
        if (word & 0x8000u) /* an extension word */
            return -1;
        for (b = 0; word >> b; b++) { /* up to the highest field selected */
            if (!((word >> b) & 1u))
                continue;
            if (field_size[g][b] == 0)
                return -1;
            if (g == group && b == bit)
                *pos = (size_t)length;
            length += field_size[g][b];
        }
    }
    return length + 2; /* the CRC */
}

/* Rejects from buf[start] up to the next byte that could start a record, once
 * that byte is held (so that the runs do not depend on the chunking). */
static int reject_to_next_start(qn_vn_stream *s, qn_vn_event *ev, int reason)
{
    size_t g = next_start(s, s->start + 1, s->end);
    if (g == s->end && more_may_come(s))
        return 0;
    return emit(s, ev, QN_VN_EVENT_REJECTED, reason, g - s->start, 0);
}

static int next_binary(qn_vn_stream *s, qn_vn_event *ev)
{
    const size_t a = s->start;
    size_t n, unused;
    long length = walk_header(s->buf + a, s->end - a, -1, -1, &unused);
    if (length == 0 && more_may_come(s))
        return 0;
    if (length <= 0) {
        int reason = length == -1 ? QN_VN_UNKNOWN : length == -2 ? QN_VN_MALFORMED : QN_VN_TRUNCATED;
        return reject_to_next_start(s, ev, reason);
    }
    n = (size_t)length;
    if (s->end - a < n) {
        if (more_may_come(s))
            return 0;
        return reject_to_next_start(s, ev, QN_VN_TRUNCATED);
    }
    if (qn_vn_crc16(s->buf + a + 1, n - 1) == 0)
        return emit(s, ev, QN_VN_EVENT_BINARY, 0, n, 0);
    return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_BAD_CHECKSUM, next_start(s, a + 1, a + n) - a, 0);
}

int qn_vn_next(qn_vn_stream *s, qn_vn_event *ev)
{
    size_t g;
    if (s->start == s->end)
        return 0;
    if (s->buf[s->start] == '$')
        return next_ascii(s, ev);
    if (s->buf[s->start] == SYNC_BINARY)
        return next_binary(s, ev);
    g = next_start(s, s->start, s->end);
    if (g == s->end && more_may_come(s))
        return 0; /* the run of garbage may go on */
    return emit(s, ev, QN_VN_EVENT_REJECTED, QN_VN_GARBAGE, g - s->start, 0);
}

const unsigned char *qn_vn_binary_field(const unsigned char *packet, size_t n, int group, int field,
                                        size_t *size)
{
    size_t pos = 0;
    if (n < 1 || packet[0] != SYNC_BINARY || group < 0 || group > 6 || field < 0 || field > 14 ||
        walk_header(packet, n, group, field, &pos) != (long)n || pos == 0)
        return 0;
    *size = field_size[group][field];
    return packet + pos;
}

/* ---- binary values ------------------------------------------------------ */

static const qn_vn_field_info binary_fields[] = {
    {QN_VN_GROUP_COMMON, 0, 1, QN_VN_U64, "common.time_startup"},
    {QN_VN_GROUP_COMMON, 1, 1, QN_VN_U64, "common.time_gps"},
    {QN_VN_GROUP_COMMON, 2, 1, QN_VN_U64, "common.time_syncin"},
    {QN_VN_GROUP_COMMON, 3, 3, QN_VN_F32, "common.yaw_pitch_roll"},
    {QN_VN_GROUP_COMMON, 4, 4, QN_VN_F32, "common.quaternion"},
    {QN_VN_GROUP_COMMON, 5, 3, QN_VN_F32, "common.angular_rate"},
    {QN_VN_GROUP_COMMON, 6, 3, QN_VN_F64, "common.position"},
    {QN_VN_GROUP_COMMON, 7, 3, QN_VN_F32, "common.velocity"},
    {QN_VN_GROUP_COMMON, 8, 3, QN_VN_F32, "common.accel"},
    {QN_VN_GROUP_COMMON, 9, 6, QN_VN_F32, "common.imu"},
    {QN_VN_GROUP_COMMON, 10, 5, QN_VN_F32, "common.mag_pres"},
    {QN_VN_GROUP_COMMON, 11, 7, QN_VN_F32, "common.delta_theta"},
    {QN_VN_GROUP_COMMON, 12, 1, QN_VN_U16, "common.ins_status"},
    {QN_VN_GROUP_COMMON, 13, 1, QN_VN_U32, "common.sync_in_count"},
    {QN_VN_GROUP_COMMON, 14, 1, QN_VN_U64, "common.time_gps_pps"},
    {QN_VN_GROUP_ATTITUDE, 0, 1, QN_VN_U16, "attitude.vpe_status"},
    {QN_VN_GROUP_ATTITUDE, 1, 3, QN_VN_F32, "attitude.yaw_pitch_roll"},
    {QN_VN_GROUP_ATTITUDE, 2, 4, QN_VN_F32, "attitude.quaternion"},
    {QN_VN_GROUP_ATTITUDE, 3, 9, QN_VN_F32, "attitude.dcm"},
    {QN_VN_GROUP_ATTITUDE, 4, 3, QN_VN_F32, "attitude.mag_ned"},
    {QN_VN_GROUP_ATTITUDE, 5, 3, QN_VN_F32, "attitude.accel_ned"},
    {QN_VN_GROUP_ATTITUDE, 6, 3, QN_VN_F32, "attitude.linear_accel_body"},
    {QN_VN_GROUP_ATTITUDE, 7, 3, QN_VN_F32, "attitude.linear_accel_ned"},
    {QN_VN_GROUP_ATTITUDE, 8, 3, QN_VN_F32, "attitude.ypr_uncertainty"},
};
#define N_BINARY_FIELDS (sizeof binary_fields / sizeof binary_fields[0])

const qn_vn_field_info *qn_vn_binary_fields(size_t *n)
{
    *n = N_BINARY_FIELDS;
    return binary_fields;
}

static unsigned long long le_uint(const unsigned char *p, int bytes)
{
    unsigned long long v = 0;
    int i;
    for (i = bytes - 1; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}

/* The wire's floats are IEEE 754 binary32 and binary64, little-endian: the
 * bytes are assembled into an integer (so the host's byte order does not
 * matter) and its bits copied into a float or double, which needs the host's
 * float and double to be those formats, with the byte order of its integers
 * (true of every target with IEEE floating point that C99 compilers serve). */
#if FLT_RADIX != 2 || FLT_MANT_DIG != 24 || FLT_MAX_EXP != 128 || DBL_MANT_DIG != 53 || \
    DBL_MAX_EXP != 1024
#error "the VectorNav binary protocol needs IEEE 754 float and double"
#endif

static double from_bits(unsigned long long bits, qn_vn_wire_type type)
{
    if (type == QN_VN_F32) {
        const uint32_t u = (uint32_t)bits;
        float f;
        memcpy(&f, &u, sizeof f);
        return f;
    }
    if (type == QN_VN_F64) {
        const uint64_t u = bits;
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    return (double)bits;
}

static const unsigned char *field_bytes(const unsigned char *packet, size_t n, size_t k)
{
    size_t size;
    if (k >= N_BINARY_FIELDS)
        return 0;
    return qn_vn_binary_field(packet, n, binary_fields[k].group, binary_fields[k].bit, &size);
}

static const int wire_width[] = {0, 2, 4, 8, 4, 8}; /* bytes of a qn_vn_wire_type */

void qn_vn_binary_value(size_t k, const unsigned char *field, double *out)
{
    const qn_vn_field_info *f = &binary_fields[k];
    const int width = wire_width[f->type];
    double v[9];
    int i;
    for (i = 0; i < f->count; i++) {
        unsigned long long bits = le_uint(field + i * width, width);
        v[i] = from_bits(bits, f->type);
    }
    for (i = 0; i < f->count; i++) /* the DCM arrives column by column */
        out[i] = f->count == 9 ? v[3 * (i % 3) + i / 3] : v[i];
}

int qn_vn_binary_decode(const unsigned char *packet, size_t n, size_t k, double *out)
{
    const unsigned char *p = field_bytes(packet, n, k);
    if (p == 0)
        return 0;
    qn_vn_binary_value(k, p, out);
    return 1;
}

int qn_vn_binary_value_u64(size_t k, const unsigned char *field, unsigned long long *out)
{
    const qn_vn_wire_type type = binary_fields[k].type;
    if (type != QN_VN_U16 && type != QN_VN_U32 && type != QN_VN_U64)
        return 0;
    *out = le_uint(field, wire_width[type]);
    return 1;
}

int qn_vn_binary_decode_u64(const unsigned char *packet, size_t n, size_t k,
                            unsigned long long *out)
{
    const unsigned char *p = field_bytes(packet, n, k);
    return p != 0 && qn_vn_binary_value_u64(k, p, out);
}

/* the bits of v as the wire's float (rounded to nearest) or double */
static unsigned long long to_bits(double v, qn_vn_wire_type type)
{
    const double rounds_to_inf = 0x1.ffffffp127; /* FLT_MAX + half its ulp */
    if (type == QN_VN_F32) {
        /* beyond the float range the conversion would be undefined: infinite */
        const float f = !(fabs(v) >= rounds_to_inf) ? (float)v : v > 0 ? INFINITY : -INFINITY;
        uint32_t u;
        memcpy(&u, &f, sizeof u);
        return u;
    } else {
        uint64_t u;
        memcpy(&u, &v, sizeof u);
        return u;
    }
}

static int is_integer(qn_vn_wire_type type)
{
    return type == QN_VN_U16 || type == QN_VN_U32 || type == QN_VN_U64;
}

size_t qn_vn_binary_write(const size_t *ks, size_t m, const double *floats,
                          const unsigned long long *integers, unsigned char *out, size_t cap)
{
    unsigned words[7] = {0};
    size_t j, n, first[N_BINARY_FIELDS], nf = 0, ni = 0;
    int g, b;
    unsigned crc;
    for (j = 0; j < N_BINARY_FIELDS; j++)
        first[j] = (size_t)-1;
    for (j = 0; j < m; j++) { /* where each field's values start in floats[] or integers[] */
        const qn_vn_field_info *f;
        if (ks[j] >= N_BINARY_FIELDS || first[ks[j]] != (size_t)-1)
            return 0;
        f = &binary_fields[ks[j]];
        if (is_integer(f->type)) {
            first[ks[j]] = ni++; /* integer fields hold one value */
            if (f->type != QN_VN_U64 && integers[first[ks[j]]] >> (8 * wire_width[f->type]) != 0)
                return 0;
        } else {
            first[ks[j]] = nf;
            nf += (size_t)f->count;
        }
        words[f->group] |= 1u << f->bit;
    }
    n = 2;
    for (g = 0; g < 7; g++)
        n += words[g] ? 2 : 0;
    for (j = 0; j < m; j++)
        n += field_size[binary_fields[ks[j]].group][binary_fields[ks[j]].bit];
    if (m == 0 || cap < n + 2)
        return 0;
    out[0] = SYNC_BINARY;
    out[1] = 0;
    n = 2;
    for (g = 0; g < 7; g++) {
        if (!words[g])
            continue;
        out[1] |= (unsigned char)(1u << g);
        out[n++] = (unsigned char)(words[g] & 0xFFu);
        out[n++] = (unsigned char)(words[g] >> 8);
    }
    for (g = 0; g < 7; g++) /* the payload in group and bit order */
        for (b = 0; b < 15; b++) {
            const qn_vn_field_info *f;
            int i, byte, width;
            if (!((words[g] >> b) & 1u))
                continue;
            for (j = 0; binary_fields[j].group != g || binary_fields[j].bit != b; j++)
                ;
            f = &binary_fields[j];
            width = wire_width[f->type];
            for (i = 0; i < f->count; i++) {
                /* the DCM goes by column */
                const size_t at = first[j] + (size_t)(f->count == 9 ? 3 * (i % 3) + i / 3 : i);
                const unsigned long long bits =
                    is_integer(f->type) ? integers[at] : to_bits(floats[at], f->type);
                for (byte = 0; byte < width; byte++)
                    out[n++] = (unsigned char)(bits >> (8 * byte) & 0xFFu);
            }
        }
    crc = qn_vn_crc16(out + 1, n - 1);
    out[n++] = (unsigned char)(crc >> 8); /* most significant byte first */
    out[n++] = (unsigned char)(crc & 0xFFu);
    return n;
}
