/*
 * line_scan.c — where an ASCII sentence ends and the XOR of its bytes, found
 * in one pass: 16 bytes at a time with SSE2, 8 at a time in portable C.
 */
#include "vn_private.h"

#include <string.h>

static int line_byte(unsigned char c)
{
    return c >= ' ' && c <= '~' && c != '$';
}

/*
 * The line scan's bulk, a word at a time: from text[1], the index of the
 * first byte that cannot be in the line or is '*' (or where less than a word
 * is left), with *acc the XOR of the bytes before it in 8-byte lanes. 16 bytes at a time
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
    const unsigned long long v = w & QN_VN_BYTES(0x7F);
    return (w | ~(v + QN_VN_BYTES(0x60)) | (v + QN_VN_BYTES(0x01)) | ~((v ^ QN_VN_BYTES('$')) + QN_VN_BYTES(0x7F)) |
            ~((v ^ QN_VN_BYTES('*')) + QN_VN_BYTES(0x7F))) &
           QN_VN_BYTES(0x80);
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

/* what can continue a checksum field: a hex digit, or the X of "*XX" */
static int checksum_byte(unsigned char c)
{
    return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'F') || (c >= 'a' && c <= 'f') || c == 'X';
}

/* The sentence is read once for its end and its checksum, mostly a word at a
 * time. It ends with its checksum field, whatever follows (a quote, a comma,
 * a line end), so that a sentence inside other text is found. */
size_t qn_vn_scan_line(const unsigned char *text, size_t n, size_t *star, unsigned *x)
{
    unsigned long long acc;
    size_t i = scan_words(text, n, &acc);
    for (; i < n && line_byte(text[i]) && text[i] != '*'; i++)
        acc ^= text[i];
    *star = i;
    if (i < n && text[i] == '*')
        for (i++; i < n && checksum_byte(text[i]); i++)
            ;
    acc ^= acc >> 32;
    acc ^= acc >> 16;
    acc ^= acc >> 8;
    *x = (unsigned)(acc & 0xFFu);
    return i;
}
