/*
 * binary_values.c — the table of binary fields decoded into values, every
 * field of every group that a source names and lays out, and their decoding
 * from the wire's little-endian integers and IEEE 754 floats.
 */
#include "vn_private.h"


/* the value types of the fields whose values are not all of one type, and of
 * the entries of the variable-length fields (SDK MeasurementDatatypes.hpp:
 * TimeUtc, GnssTimeInfo, GnssSatInfo, GnssRawMeas) */
static const qn_vn_wire_type utc_types[7] = {QN_VN_I8, QN_VN_U8, QN_VN_U8, QN_VN_U8,
                                             QN_VN_U8, QN_VN_U8, QN_VN_U16};
static const qn_vn_wire_type time_info_types[2] = {QN_VN_U8, QN_VN_I8};
static const qn_vn_wire_type raw_meas_types[3] = {QN_VN_F64, QN_VN_U16, QN_VN_U8};
static const qn_vn_wire_type sat_types[7] = {QN_VN_U8, QN_VN_U8, QN_VN_U8, QN_VN_U8,
                                             QN_VN_U8, QN_VN_I8, QN_VN_I16};
static const qn_vn_wire_type raw_types[10] = {QN_VN_U8,  QN_VN_U8,  QN_VN_U8,  QN_VN_U8,
                                              QN_VN_I8,  QN_VN_U8,  QN_VN_U16, QN_VN_F64,
                                              QN_VN_F64, QN_VN_F32};
/* a satellite of SatInfo: system, id, flags, C/N0, quality, elevation, azimuth;
 * a measurement of RawMeas: system, id, band, channel, frequency number, C/N0,
 * flags, pseudorange, carrier phase, Doppler */
static const qn_vn_entries_info sat_info = {7, sat_types, 0, "sat_info"};
static const qn_vn_entries_info raw_meas = {10, raw_types, 2, "raw_meas"};

#define F(g, bit, count, type, name) {QN_VN_GROUP_##g, bit, count, QN_VN_##type, name, 0, 0}
#define MIXED(g, bit, count, types, name) {QN_VN_GROUP_##g, bit, count, QN_VN_U8, name, types, 0}
#define GNSS(g, n)                                                                              \
    MIXED(g, 0, 7, utc_types, n ".time_utc"), F(g, 1, 1, U64, n ".tow"),                       \
        F(g, 2, 1, U16, n ".week"), F(g, 3, 1, U8, n ".num_sats"), F(g, 4, 1, U8, n ".fix"),   \
        F(g, 5, 3, F64, n ".pos_lla"), F(g, 6, 3, F64, n ".pos_ecef"),                         \
        F(g, 7, 3, F32, n ".vel_ned"), F(g, 8, 3, F32, n ".vel_ecef"),                         \
        F(g, 9, 3, F32, n ".pos_uncertainty"), F(g, 10, 1, F32, n ".vel_uncertainty"),         \
        F(g, 11, 1, F32, n ".time_uncertainty"),                                               \
        MIXED(g, 12, 2, time_info_types, n ".time_info"), F(g, 13, 7, F32, n ".dop"),          \
        {QN_VN_GROUP_##g, 14, 1, QN_VN_U8, n ".sat_info", 0, &sat_info},                       \
        {QN_VN_GROUP_##g, 16, 3, QN_VN_U8, n ".raw_meas", raw_meas_types, &raw_meas},          \
        F(g, 17, 1, U16, n ".status"), F(g, 18, 1, F64, n ".alt_msl")

static const qn_vn_field_info binary_fields[] = {
    F(COMMON, 0, 1, U64, "common.time_startup"),
    F(COMMON, 1, 1, U64, "common.time_gps"),
    F(COMMON, 2, 1, U64, "common.time_syncin"),
    F(COMMON, 3, 3, F32, "common.yaw_pitch_roll"),
    F(COMMON, 4, 4, F32, "common.quaternion"),
    F(COMMON, 5, 3, F32, "common.angular_rate"),
    F(COMMON, 6, 3, F64, "common.position"),
    F(COMMON, 7, 3, F32, "common.velocity"),
    F(COMMON, 8, 3, F32, "common.accel"),
    F(COMMON, 9, 6, F32, "common.imu"),
    F(COMMON, 10, 5, F32, "common.mag_pres"),
    F(COMMON, 11, 7, F32, "common.delta_theta"),
    F(COMMON, 12, 1, U16, "common.ins_status"),
    F(COMMON, 13, 1, U32, "common.sync_in_count"),
    F(COMMON, 14, 1, U64, "common.time_gps_pps"),
    F(TIME, 0, 1, U64, "time.time_startup"),
    F(TIME, 1, 1, U64, "time.time_gps"),
    F(TIME, 2, 1, U64, "time.gps_tow"),
    F(TIME, 3, 1, U16, "time.gps_week"),
    F(TIME, 4, 1, U64, "time.time_syncin"),
    F(TIME, 5, 1, U64, "time.time_gps_pps"),
    MIXED(TIME, 6, 7, utc_types, "time.time_utc"),
    F(TIME, 7, 1, U32, "time.sync_in_count"),
    F(TIME, 8, 1, U32, "time.sync_out_count"),
    F(TIME, 9, 1, U8, "time.time_status"),
    F(IMU, 0, 1, U16, "imu.imu_status"),
    F(IMU, 1, 3, F32, "imu.uncomp_mag"),
    F(IMU, 2, 3, F32, "imu.uncomp_accel"),
    F(IMU, 3, 3, F32, "imu.uncomp_gyro"),
    F(IMU, 4, 1, F32, "imu.temperature"),
    F(IMU, 5, 1, F32, "imu.pressure"),
    F(IMU, 6, 4, F32, "imu.delta_theta"),
    F(IMU, 7, 3, F32, "imu.delta_vel"),
    F(IMU, 8, 3, F32, "imu.mag"),
    F(IMU, 9, 3, F32, "imu.accel"),
    F(IMU, 10, 3, F32, "imu.angular_rate"),
    F(IMU, 11, 1, U16, "imu.sens_sat"),
    GNSS(GNSS1, "gnss1"),
    F(ATTITUDE, 0, 1, U16, "attitude.vpe_status"),
    F(ATTITUDE, 1, 3, F32, "attitude.yaw_pitch_roll"),
    F(ATTITUDE, 2, 4, F32, "attitude.quaternion"),
    F(ATTITUDE, 3, 9, F32, "attitude.dcm"),
    F(ATTITUDE, 4, 3, F32, "attitude.mag_ned"),
    F(ATTITUDE, 5, 3, F32, "attitude.accel_ned"),
    F(ATTITUDE, 6, 3, F32, "attitude.linear_accel_body"),
    F(ATTITUDE, 7, 3, F32, "attitude.linear_accel_ned"),
    F(ATTITUDE, 8, 3, F32, "attitude.ypr_uncertainty"),
    F(ATTITUDE, 12, 3, F32, "attitude.heave"),
    F(ATTITUDE, 13, 1, F32, "attitude.att_uncertainty"),
    F(INS, 0, 1, U16, "ins.ins_status"),
    F(INS, 1, 3, F64, "ins.pos_lla"),
    F(INS, 2, 3, F64, "ins.pos_ecef"),
    F(INS, 3, 3, F32, "ins.vel_body"),
    F(INS, 4, 3, F32, "ins.vel_ned"),
    F(INS, 5, 3, F32, "ins.vel_ecef"),
    F(INS, 6, 3, F32, "ins.mag_ecef"),
    F(INS, 7, 3, F32, "ins.accel_ecef"),
    F(INS, 8, 3, F32, "ins.linear_accel_ecef"),
    F(INS, 9, 1, F32, "ins.pos_uncertainty"),
    F(INS, 10, 1, F32, "ins.vel_uncertainty"),
    GNSS(GNSS2, "gnss2"),
    GNSS(GNSS3, "gnss3"),
};
#define N_BINARY_FIELDS (sizeof binary_fields / sizeof binary_fields[0])
/* the binding sizes its arrays by QN_VN_N_BINARY_FIELDS: it must be the table's length */
typedef char binary_fields_counted[N_BINARY_FIELDS == QN_VN_N_BINARY_FIELDS ? 1 : -1];

const qn_vn_field_info *qn_vn_binary_fields(size_t *n)
{
    *n = N_BINARY_FIELDS;
    return binary_fields;
}

long qn_vn_binary_index(int group, int bit)
{
    size_t k;
    for (k = 0; k < N_BINARY_FIELDS; k++)
        if (binary_fields[k].group == group && binary_fields[k].bit == bit)
            return (long)k;
    return -1;
}

/* the slots of values types[0..count) (or count of type), one after the other */
static int slots_of(const qn_vn_wire_type *types, qn_vn_wire_type type, int count,
                    qn_vn_slot *out)
{
    size_t at = 0;
    int j;
    for (j = 0; j < count; j++) {
        out[j].type = types ? types[j] : type;
        out[j].at = at;
        at += (size_t)qn_vn_wire_bytes(out[j].type);
    }
    return count;
}

int qn_vn_binary_plan(size_t k, qn_vn_slot *out)
{
    const qn_vn_field_info *f = &binary_fields[k];
    qn_vn_slot wire[9];
    int i;
    if (f->count != 9)
        return slots_of(f->types, f->type, f->count, out);
    slots_of(f->types, f->type, 9, wire);
    for (i = 0; i < 9; i++) /* the DCM arrives column by column */
        out[i] = wire[3 * (i % 3) + i / 3];
    return 9;
}

int qn_vn_binary_entry_plan(size_t k, qn_vn_slot *out)
{
    const qn_vn_entries_info *e = binary_fields[k].entries;
    return e ? slots_of(e->types, QN_VN_U8, e->count, out) : 0;
}

void qn_vn_binary_values(size_t k, const unsigned char *field, qn_vn_value *out)
{
    qn_vn_slot slots[9];
    int j, n = qn_vn_binary_plan(k, slots);
    for (j = 0; j < n; j++)
        out[j] = qn_vn_wire_value(slots[j].type, field + slots[j].at);
}

size_t qn_vn_binary_entries(size_t k, const unsigned char *field)
{
    const qn_vn_field_info *f = &binary_fields[k];
    if (f->entries == 0)
        return 0;
    return field[qn_vn_variable_of(f->group, f->bit)->count_at];
}

const unsigned char *qn_vn_binary_entry_at(size_t k, const unsigned char *field, size_t i)
{
    const qn_vn_field_info *f = &binary_fields[k];
    const qn_vn_variable *v = qn_vn_variable_of(f->group, f->bit);
    return field + v->fixed + i * v->entry;
}

void qn_vn_binary_entry(size_t k, const unsigned char *field, size_t i, qn_vn_value *out)
{
    qn_vn_slot slots[16];
    const unsigned char *e = qn_vn_binary_entry_at(k, field, i);
    int j, n = qn_vn_binary_entry_plan(k, slots);
    for (j = 0; j < n; j++)
        out[j] = qn_vn_wire_value(slots[j].type, e + slots[j].at);
}

void qn_vn_binary_value(size_t k, const unsigned char *field, double *out)
{
    const qn_vn_field_info *f = &binary_fields[k];
    qn_vn_value v[9];
    int i;
    qn_vn_binary_values(k, field, v);
    for (i = 0; i < f->count; i++) {
        const qn_vn_wire_type t = f->types ? f->types[i] : f->type;
        if (!qn_vn_is_integer(t))
            out[i] = v[i].f;
        else if (t == QN_VN_U64)
            out[i] = (double)(unsigned long long)v[i].i;
        else
            out[i] = (double)v[i].i;
    }
}

static const unsigned char *field_bytes(const unsigned char *packet, size_t n, size_t k)
{
    size_t size;
    if (k >= N_BINARY_FIELDS)
        return 0;
    return qn_vn_binary_field(packet, n, binary_fields[k].group, binary_fields[k].bit, &size);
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
    const qn_vn_field_info *f = &binary_fields[k];
    qn_vn_value v[9];
    int i;
    for (i = 0; i < f->count; i++)
        if (!qn_vn_is_integer(f->types ? f->types[i] : f->type))
            return 0;
    qn_vn_binary_values(k, field, v);
    for (i = 0; i < f->count; i++)
        out[i] = (unsigned long long)v[i].i;
    return 1;
}

int qn_vn_binary_decode_u64(const unsigned char *packet, size_t n, size_t k,
                            unsigned long long *out)
{
    const unsigned char *p = field_bytes(packet, n, k);
    return p != 0 && qn_vn_binary_value_u64(k, p, out);
}
