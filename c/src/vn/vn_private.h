/*
 * vn_private.h — what the files of the VectorNav protocol share and the API
 * (quatnav_vn.h) does not show: the numbers read per field (static inline, as
 * they run for every field of every line), the line scan, the ASCII message
 * look-ups, the binary layout and the wire's value types. Not part of the API.
 */
#ifndef QUATNAV_VN_PRIVATE_H
#define QUATNAV_VN_PRIVATE_H

#include "quatnav_vn.h"

#include <float.h>
#include <stddef.h>

/* the sync byte of a binary packet */
#define QN_VN_SYNC 0xFA

/* c in each of the 8 bytes of an unsigned long long (for the 8-bytes-at-a-time loops) */
#define QN_VN_BYTES(c) (0x0101010101010101ull * (c))

/* ---- the tables of codes and names (errors.c, reasons.c) ---- */

/* the name of code in table[0, n), or NULL */
static inline const char *qn_vn_name_of(const qn_vn_code_name *table, size_t n, int code)
{
    size_t k;
    for (k = 0; k < n; k++)
        if (table[k].code == code)
            return table[k].name;
    return 0;
}

/* ---- numbers (number.c) ---- */

/* s[0..n-1] as an unsigned hex number of 1..8 digits; 0 if it is not one */
int qn_vn_parse_hex(const char *s, size_t n, unsigned long *out);

/* s[0..n-1] as a decimal number [+-]digits[.digits][(e|E)[+-]digits]; 0 if it
 * is not one */
int qn_vn_parse_decimal(const char *s, size_t n, double *out);

/* s[0..n-1] as an unsigned decimal integer of 1..15 digits (exact as a
 * double); 0 if it is not one */
int qn_vn_parse_unsigned(const char *s, size_t n, double *out);

/* the end of the field that starts at s: the next comma, or end */
static inline const char *qn_vn_field_end(const char *s, const char *end)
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
 * division m / 10^k of qn_vn_parse_decimal's fast path (the same value); any
 * other (an exponent, more digits) goes to qn_vn_parse_decimal over the whole
 * field.
 */
static inline const char *qn_vn_parse_number(const char *s, const char *end, double *out)
{
    static const double pow10[20] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,
                                     1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19};
    const char *p = s, *digits, *dot = 0;
    unsigned long long m = 0; /* wraps beyond 19 digits, which go to qn_vn_parse_decimal */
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
        const char *q = qn_vn_field_end(s, end);
        return qn_vn_parse_decimal(s, (size_t)(q - s), out) ? q : 0;
    }
    *out = negative ? -((double)m / pow10[frac]) : (double)m / pow10[frac];
    return p;
}

/* ---- the line scan (line_scan.c) ---- */

/* How far a sentence from text[0] == '$' can go in text[0..n): its body runs
 * up to the first '*' or the first byte that cannot be in a line (a control
 * byte, a byte above '~' or another '$'); *star is the index where it stops
 * and *x the XOR of the bytes text[1..star). At a '*' the checksum field
 * follows, the bytes that can be in one (hex digits and 'X'): the index after
 * them is returned, whatever comes next. Without a '*', *star is returned (or
 * n). So a '*' was found when *star is below the index returned. */
size_t qn_vn_scan_line(const unsigned char *text, size_t n, size_t *star, unsigned *x);

/* ---- ASCII messages (messages.c, ascii.c) ---- */

/* the message of a header after "$VN" (s[0..n)), or of a register; NULL if none */
const qn_vn_message_info *qn_vn_find_header(const char *s, size_t n);
const qn_vn_message_info *qn_vn_find_register(unsigned long reg);

/* The message text[0..n) whose bytes qn_vn_scan_line accepted, with its star and XOR. */
qn_vn_status qn_vn_parse_line(const char *text, size_t n, size_t star, unsigned x, unsigned flags,
                              qn_vn_ascii *msg);

/* ---- binary packets (binary_layout.c, binary_values.c) ---- */

/* fields per group: bits 0-14 of the first word, 16-30 of the extension word */
#define QN_VN_MAX_BIT 31

/* the size in bytes of each field (group, bit); 0 where unknown, 255 for the
 * variable-length fields (qn_vn_variable_of) */
extern const unsigned char qn_vn_field_size[QN_VN_N_GROUPS][QN_VN_MAX_BIT];

/* A variable-length field: bytes fixed, then count entries of entry bytes,
 * count the byte at count_at of the field (at most max). */
typedef struct {
    int bit;
    size_t fixed, count_at, entry;
    unsigned max;
} qn_vn_variable;

/* the variable-length field (group, bit), or NULL */
const qn_vn_variable *qn_vn_variable_of(int group, int bit);

/* the groups of a header (bit g = group g present), each one's field words,
 * and the header's length */
typedef struct {
    unsigned groups;
    unsigned words[QN_VN_N_GROUPS][2];
    int nwords[QN_VN_N_GROUPS];
    size_t length;
} qn_vn_header;

/* Walks the binary packet p[0..held): returns its length (> 0) when known,
 * 0 when more bytes are needed to tell, -1 for an unknown layout, -2 for a
 * malformed header or entry count. Each field's place goes to out[0..cap)
 * (unless out is NULL), their number to *nout. */
long qn_vn_walk(const unsigned char *p, size_t held, qn_vn_located *out, size_t cap, size_t *nout);

/* Whether the header of the packet p, which qn_vn_walk accepted, fixes its
 * length: no variable-length field (GNSS SatInfo, RawMeas) is among its fields. */
int qn_vn_length_is_fixed(const unsigned char *p);

/* qn_vn_walk for the stream: when group >= 0 and the packet holds field
 * (group, bit), *pos is set to that field's offset in it (else left alone). */
long qn_vn_walk_header(const unsigned char *p, size_t held, int group, int bit, size_t *pos);

/* the length of the table of decodable fields (qn_vn_binary_fields) */
#define QN_VN_N_BINARY_FIELDS 113

/* The wire's floats are IEEE 754 binary32 and binary64, little-endian: the
 * bytes are assembled into an integer (so the host's byte order does not
 * matter) and its bits copied into a float or double, which needs the host's
 * float and double to be those formats, with the byte order of its integers
 * (true of every target with IEEE floating point that C99 compilers serve). */
#if FLT_RADIX != 2 || FLT_MANT_DIG != 24 || FLT_MAX_EXP != 128 || DBL_MANT_DIG != 53 || \
    DBL_MAX_EXP != 1024
#error "the VectorNav binary protocol needs IEEE 754 float and double"
#endif

static inline int qn_vn_is_integer(qn_vn_wire_type type)
{
    return type != QN_VN_F32 && type != QN_VN_F64;
}

#endif /* QUATNAV_VN_PRIVATE_H */
