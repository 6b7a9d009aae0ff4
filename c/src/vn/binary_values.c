/*
 * binary_values.c — the table of binary fields decoded into values (the
 * common group and the attitude group) and their decoding from the wire's
 * little-endian integers and IEEE 754 floats.
 */
#include "vn_private.h"

#include <stdint.h>
#include <string.h>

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
/* the writer sizes its arrays by QN_VN_N_BINARY_FIELDS: it must be the table's length */
typedef char binary_fields_counted[N_BINARY_FIELDS == QN_VN_N_BINARY_FIELDS ? 1 : -1];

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

const unsigned char qn_vn_wire_width[6] = {0, 2, 4, 8, 4, 8};

void qn_vn_binary_value(size_t k, const unsigned char *field, double *out)
{
    const qn_vn_field_info *f = &binary_fields[k];
    const int width = qn_vn_wire_width[f->type];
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
    if (!qn_vn_is_integer(type))
        return 0;
    *out = le_uint(field, qn_vn_wire_width[type]);
    return 1;
}

int qn_vn_binary_decode_u64(const unsigned char *packet, size_t n, size_t k,
                            unsigned long long *out)
{
    const unsigned char *p = field_bytes(packet, n, k);
    return p != 0 && qn_vn_binary_value_u64(k, p, out);
}
