/*
 * fuzz_vn_ascii.c — libFuzzer target: ASCII sentences with valid checksums,
 * so that every decoder behind the checksum runs. The input chooses a header
 * (a message of the table, a register read of one, $VNERR, $VNRRG, $VNWRG or
 * another talker's), the fields (numbers of each form the sensor prints, or
 * raw bytes), trailers, and the checksum (XOR, CRC-16, "XX" or a wrong one);
 * the harness writes the sentence and its checksum. A message whose fields
 * are all of their table's form is accepted with the values printed; an
 * accepted message reprinted (values at full precision, hex fields in hex)
 * parses to the same values and trailers; every sentence, alone and twice in
 * a row, goes through check_stream (fuzz_vn_checks.h).
 */
#include "fuzz_vn_checks.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

/* a finite double from 8 input bytes */
static double take_double(input *in)
{
    const unsigned long long bits = take_bits(in, 8);
    double v;
    memcpy(&v, &bits, sizeof v);
    return isfinite(v) ? v : 0;
}

#define LINE 1024
static char line[LINE + 2], again_line[LINE], twice[2 * LINE];

/* the forms of a field */
enum { DIGITS, HEX, DECIMAL, RAW, N_FORMS };

/* Appends one field of the given form to line at *n from the input; returns
 * the value it prints (NaN for raw bytes). */
static double put_field(input *in, int form, size_t *n)
{
    double v = NAN;
    int len = 0;
    if (form == DIGITS) {
        const unsigned long long u = take_bits(in, 7) % 1000000000000000ull;
        len = snprintf(line + *n, LINE - *n, "%llu", u);
        v = (double)u;
    } else if (form == HEX) {
        const unsigned long u = (unsigned long)take_bits(in, 4);
        len = snprintf(line + *n, LINE - *n, take_byte(in) & 1 ? "%08lX" : "%lx", u);
        v = (double)u;
    } else if (form == DECIMAL) {
        const double d = take_double(in);
        const unsigned how = take_byte(in);
        const double shown = fabs(d) < 1e15 ? d : d / 1e300;
        if (how & 1)
            len = snprintf(line + *n, LINE - *n, "%+0*.*f", (int)(how >> 1 & 7) + 8,
                           (int)(how >> 4) + 1, shown);
        else
            len = snprintf(line + *n, LINE - *n, "%.*e", (int)(how >> 4) + 1, shown);
        if (len > 0 && (size_t)len < LINE - *n)
            v = strtod(line + *n, NULL); /* what was printed, correctly rounded */
    } else {
        const unsigned count = take_byte(in) % 24;
        unsigned k;
        for (k = 0; k < count && *n + (size_t)len < LINE - 1; k++) {
            const unsigned char c = (unsigned char)take_byte(in);
            line[*n + (size_t)len++] = c == '*' || c == '$' || c == '\r' || c == '\n' ? '.' : (char)c;
        }
    }
    if (len < 0 || (size_t)len >= LINE - *n)
        len = 0;
    *n += (size_t)len;
    return v;
}

/* whether a and b are within a few ulp (the parser's slow path) */
static int close_to(double a, double b)
{
    return a == b || fabs(a - b) <= 8 * DBL_EPSILON * fabs(b) || fabs(a - b) < DBL_MIN;
}

/* appends "*HH", "*HHHH", "*XX" or a wrong "*HH" for the sentence line[0..n) */
static size_t put_checksum(unsigned how, size_t n)
{
    const unsigned x = qn_vn_checksum8((const unsigned char *)line + 1, n - 1);
    const unsigned crc = qn_vn_crc16((const unsigned char *)line + 1, n - 1);
    int len;
    if (how == 0)
        len = snprintf(line + n, LINE - n, "*%02X", x);
    else if (how == 1)
        len = snprintf(line + n, LINE - n, "*%04X", crc);
    else if (how == 2)
        len = snprintf(line + n, LINE - n, "*XX");
    else
        len = snprintf(line + n, LINE - n, "*%02x", x ^ (1u + how % 255));
    return len > 0 && (size_t)len < LINE - n ? n + (size_t)len : 0;
}

/* msg reprinted into again_line, parsed back into *again */
static qn_vn_status reprint(const qn_vn_ascii *msg, const qn_vn_message_info *row,
                            qn_vn_ascii *again)
{
    size_t n = 0;
    int k, len = 0;
    char *const out = again_line;
    if (msg->type == QN_VN_ERR)
        len = snprintf(out, LINE, "$VNERR,%02X", (unsigned)msg->v[0]);
    else if (msg->reg != 0 || msg->type == QN_VN_RRG || msg->type == QN_VN_WRG)
        len = snprintf(out, LINE, "$VN%s,%d", msg->type == QN_VN_WRG ? "WRG" : "RRG", msg->reg);
    else
        len = snprintf(out, LINE, "$VN%s", row->header);
    n = (size_t)len;
    for (k = 0; k < msg->n && msg->type != QN_VN_ERR; k++) {
        const int hex = row != NULL && row->hex >> k & 1u;
        const int integer = row != NULL && row->integers >> k & 1u;
        if (msg->v[k] != msg->v[k]) /* a register's text: no number */
            len = snprintf(out + n, LINE - n, ",text");
        else if (isinf(msg->v[k])) /* an exponent beyond the range, read as IEEE 754 does */
            len = snprintf(out + n, LINE - n, msg->v[k] > 0 ? ",1e999" : ",-1e999");
        else if (hex)
            len = snprintf(out + n, LINE - n, ",%lX", (unsigned long)msg->v[k]);
        else
            len = snprintf(out + n, LINE - n, integer ? ",%.0f" : ",%.17g", msg->v[k]);
        n += (size_t)len;
    }
    if (msg->trailers & QN_VN_TRAILER_STATUS)
        n += (size_t)snprintf(out + n, LINE - n, ",S%04X", msg->status);
    if (msg->trailers & QN_VN_TRAILER_COUNT)
        n += (size_t)snprintf(out + n, LINE - n, ",T%.0f", msg->count);
    n += (size_t)snprintf(out + n, LINE - n, "*%02X",
                          qn_vn_checksum8((const unsigned char *)out + 1, n - 1));
    return qn_vn_parse_ascii(out, n, 0, again);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    input in = {data, size};
    size_t nrows, n, end;
    const qn_vn_message_info *rows = qn_vn_ascii_messages(&nrows);
    const size_t chunk = 1 + take_byte(&in) % 64;
    const unsigned pick = take_byte(&in) % (unsigned)(nrows + 5), shape = take_byte(&in);
    const unsigned trailers = shape & 3u, how = take_byte(&in) % 6u;
    const qn_vn_message_info *row = pick < nrows ? &rows[pick] : NULL;
    double printed[QN_VN_MAX_FIELDS + 4];
    int fields = row ? row->fields : (int)(shape >> 2 & 15u) + (pick == nrows), k;
    int as_table = row != NULL; /* every field of its table's form */
    int raw = 0;                /* a field of raw bytes */
    qn_vn_ascii msg, again;
    qn_vn_status status;
    if (row && (shape & 4u) && row->reg != 0)
        n = (size_t)snprintf(line, LINE, "$VNRRG,%02d", row->reg);
    else if (row)
        n = (size_t)snprintf(line, LINE, "$VN%s", row->header);
    else
        n = (size_t)snprintf(line, LINE, "%s",
                             (const char *[]){"$VNERR", "$VNRRG,", "$VNWRG,", "$GPGGA",
                                              "$PGRME"}[pick - nrows]);
    if (row && (shape & 8u)) /* one field more or less */
        fields += shape & 16u ? 1 : -1, as_table = 0;
    for (k = 0; k < fields && k < QN_VN_MAX_FIELDS + 4; k++) {
        const int integer = row && k < row->fields && row->integers >> k & 1u;
        const int hex = row && k < row->fields && row->hex >> k & 1u;
        int form = (int)(take_byte(&in) % (N_FORMS + 2));
        if (form >= N_FORMS) /* most often the table's form */
            form = hex ? HEX : integer ? DIGITS : DECIMAL;
        if (!(pick == nrows + 1 || pick == nrows + 2) || k > 0)
            line[n++] = ',';
        printed[k] = put_field(&in, form, &n);
        raw |= form == RAW;
        if (hex ? form != HEX : integer ? form != DIGITS : form != DIGITS && form != DECIMAL)
            as_table = 0;
    }
    if (trailers & 1u)
        n += (size_t)snprintf(line + n, LINE - n, ",S%04X", (unsigned)take_bits(&in, 2));
    if (trailers & 2u)
        n += (size_t)snprintf(line + n, LINE - n, ",T%llu",
                              take_bits(&in, 7) % 1000000000000000ull);
    end = put_checksum(how, n);
    if (end == 0)
        return 0;
    status = qn_vn_parse_ascii(line, end, QN_VN_ALLOW_NO_CHECKSUM, &msg);
    if (as_table && how < 3) { /* as the sensor prints it: accepted, with those values */
        if (status != QN_VN_OK || msg.n != row->fields)
            abort();
        for (k = 0; k < msg.n; k++)
            if (!close_to(msg.v[k], printed[k]))
                abort();
    }
    if (how >= 3 && !raw && status != QN_VN_BAD_CHECKSUM)
        abort();
    if (status == QN_VN_OK) {
        const qn_vn_message_info *of = message_row(msg.type);
        if (reprint(&msg, of, &again) != QN_VN_OK || again.type != msg.type ||
            again.reg != msg.reg || again.n != msg.n || again.trailers != msg.trailers ||
            ((msg.trailers & QN_VN_TRAILER_STATUS) && again.status != msg.status) ||
            ((msg.trailers & QN_VN_TRAILER_COUNT) && again.count != msg.count))
            abort();
        for (k = 0; k < msg.n; k++)
            if (!close_to(again.v[k], msg.v[k]) && !(msg.v[k] != msg.v[k] && again.v[k] != again.v[k]))
                abort();
    }
    n = end;
    if (take_byte(&in) & 1) {
        line[n++] = '\r';
        line[n++] = '\n';
    }
    memcpy(twice, line, n);
    memcpy(twice + n, line, n);
    check_stream((const unsigned char *)twice, 2 * n, chunk);
    return 0;
}
