/*
 * fuzz_vn_binary.c — libFuzzer target: binary packets with valid headers and
 * CRCs, so that the decoders behind the CRC run. The input chooses the chunk
 * size, the fields of the table (any groups, variable-length GNSS fields with
 * up to 7 entries), their values and then byte changes anywhere after the
 * sync byte; the harness writes the packet (qn_vn_binary_write), applies the
 * changes and writes the CRC again. An unchanged packet decodes to the values
 * written (qn_vn_binary_decode, qn_vn_binary_entry), its fields are where
 * qn_vn_binary_field says, its kind names its header; every packet, changed
 * or not, goes through check_stream (fuzz_vn_checks.h) twice in a row.
 */
#include "fuzz_vn_checks.h"

/* a value of type from the input: floats from their bits (a NaN as 0, since
 * it need not come back with its bits), integers sign-extended like the wire */
static void take_value(input *in, qn_vn_wire_type type, double *floats, size_t *nf,
                       unsigned long long *ints, size_t *ni)
{
    unsigned char bytes[8];
    const unsigned long long bits = take_bits(in, qn_vn_wire_bytes(type));
    int b;
    for (b = 0; b < 8; b++)
        bytes[b] = (unsigned char)(bits >> (8 * b));
    if (type == QN_VN_F32 || type == QN_VN_F64) {
        const double v = qn_vn_wire_value(type, bytes).f;
        floats[(*nf)++] = v == v ? v : 0;
    } else {
        ints[(*ni)++] = (unsigned long long)qn_vn_wire_value(type, bytes).i;
    }
}

#define MAX_VALUES 4096
static double floats[MAX_VALUES];
static unsigned long long ints[MAX_VALUES];
static unsigned char packet[QN_VN_BUFFER], twice[2 * QN_VN_BUFFER];

/* the fixed values of field k of packet (n bytes) against those written,
 * from floats[*nf..] and ints[*ni..], then its entries' */
static void check_decoded(const unsigned char *p, size_t n, size_t k, size_t *nf, size_t *ni)
{
    qn_vn_slot slots[16];
    qn_vn_value values[16];
    double decoded[16];
    unsigned long long exact[16];
    size_t size, e, entries;
    const qn_vn_field_info *f = &qn_vn_binary_fields(&size)[k];
    const unsigned char *field = qn_vn_binary_field(p, n, f->group, f->bit, &size);
    const int nslots = qn_vn_binary_plan(k, slots), nentry = qn_vn_binary_entry_plan(k, slots);
    int j;
    if (field == NULL || !qn_vn_binary_decode(p, n, k, decoded))
        abort();
    qn_vn_binary_plan(k, slots);
    if (qn_vn_binary_decode_u64(p, n, k, exact)) /* a field of integers, exactly */
        for (j = 0; j < nslots; j++)
            if (exact[j] != ints[*ni + (size_t)j])
                abort();
    for (j = 0; j < nslots; j++) {
        const int is_float = slots[j].type == QN_VN_F32 || slots[j].type == QN_VN_F64;
        const double want = is_float ? (slots[j].type == QN_VN_F32 ? (double)(float)floats[*nf]
                                                                   : floats[*nf])
                      : slots[j].type == QN_VN_U64 ? (double)ints[*ni]
                                                   : (double)(long long)ints[*ni];
        if (decoded[j] != want && !(want != want))
            abort();
        is_float ? (*nf)++ : (*ni)++;
    }
    if (nentry == 0)
        return;
    entries = qn_vn_binary_entries(k, field);
    qn_vn_binary_entry_plan(k, slots);
    for (e = 0; e < entries; e++) {
        qn_vn_binary_entry(k, field, e, values);
        for (j = 0; j < nentry; j++) {
            if (slots[j].type == QN_VN_F32 || slots[j].type == QN_VN_F64) {
                const double want =
                    slots[j].type == QN_VN_F32 ? (double)(float)floats[*nf] : floats[*nf];
                if (values[j].f != want)
                    abort();
                (*nf)++;
            } else if (values[j].i != (long long)ints[(*ni)++]) {
                abort();
            }
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    input in = {data, size};
    size_t nfields, ks[16], m = 0, nf = 0, ni = 0, n, j, changes;
    const qn_vn_field_info *table = qn_vn_binary_fields(&nfields);
    const size_t chunk = 1 + take_byte(&in) % 64, want = 1 + take_byte(&in) % 12;
    char kind[256];
    while (m < want) { /* the fields, each once */
        const size_t k = take_byte(&in) % nfields;
        for (j = 0; j < m && ks[j] != k; j++)
            continue;
        if (j == m)
            ks[m++] = k;
        if (in.n == 0)
            break;
    }
    for (j = 0; j < m; j++) { /* their values, in the writer's order */
        const qn_vn_field_info *f = &table[ks[j]];
        size_t count = 0, e;
        int v;
        for (v = 0; v < f->count; v++) {
            take_value(&in, qn_vn_value_type(f, v), floats, &nf, ints, &ni);
            if (f->entries && v == f->entries->count_value) /* a few entries */
                count = ints[ni - 1] = ints[ni - 1] % 8;
        }
        for (e = 0; f->entries && e < count; e++)
            for (v = 0; v < f->entries->count; v++)
                take_value(&in, f->entries->types[v], floats, &nf, ints, &ni);
    }
    n = qn_vn_binary_write(ks, m, floats, ints, packet, sizeof packet);
    if (n == 0)
        return 0; /* an integer that does not fit its type */
    changes = take_byte(&in) % 4;
    if (changes == 0) {
        const size_t len = qn_vn_binary_kind(packet, n, kind, sizeof kind);
        if (len == 0 || strlen(kind) != len || qn_vn_binary_kind(packet, n, kind, len) != 0 ||
            qn_vn_crc16(packet + 1, n - 1) != 0)
            abort();
        nf = ni = 0;
        for (j = 0; j < m; j++) /* decoded in the writer's order */
            check_decoded(packet, n, ks[j], &nf, &ni);
    }
    for (j = 0; j < changes; j++) { /* bytes changed after the sync byte, then the CRC again */
        const size_t at = 1 + (take_byte(&in) | take_byte(&in) << 8) % (n - 3);
        unsigned crc;
        packet[at] ^= (unsigned char)(1 + take_byte(&in) % 255);
        crc = qn_vn_crc16(packet + 1, n - 3);
        packet[n - 2] = (unsigned char)(crc >> 8);
        packet[n - 1] = (unsigned char)(crc & 0xFFu);
    }
    memcpy(twice, packet, n);
    memcpy(twice + n, packet, n);
    check_stream(twice, 2 * n, chunk);
    return 0;
}
