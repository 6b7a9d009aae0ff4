/*
 * quatnav_vn.h — the VectorNav serial protocol, for reading a sensor's output
 * into the attitude math: checksums, ASCII messages, the streaming framer,
 * and binary packets framed by length and CRC with the values of every
 * field of every group, and written back.
 *
 * Pure C99 like the rest of the core: no allocation, no global state, no I/O,
 * no locale (numbers are parsed here, not by strtod). The code is in
 * c/src/vn/, one file per concern; it needs nothing else of the core.
 */
#ifndef QUATNAV_VN_H
#define QUATNAV_VN_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 8-bit XOR of data[0..n-1]: the ASCII checksum "*HH", taken over the bytes
 * between '$' and '*'. */
unsigned qn_vn_checksum8(const unsigned char *data, size_t n);

/* CRC-16 with polynomial 0x1021 and initial value 0 (CRC-16/XMODEM) of
 * data[0..n-1]: the ASCII checksum "*HHHH" (over the bytes between '$' and '*')
 * and the binary packet CRC (over everything after the sync byte; a packet
 * that includes its own CRC has residue 0). qn_vn_crc16_update continues a CRC
 * over more bytes: qn_vn_crc16(ab) == qn_vn_crc16_update(qn_vn_crc16(a), b). */
unsigned qn_vn_crc16(const unsigned char *data, size_t n);
unsigned qn_vn_crc16_update(unsigned crc, const unsigned char *data, size_t n);

/* The ASCII messages: every asynchronous output type of the VN-100, VN-200
 * and VN-300 (register 6), and the sensor's replies that are not in the
 * table of messages (errors, register responses). The fields of each, in
 * order, are in docs/VECTORNAV_PROTOCOL.md section 2. */
typedef enum {
    QN_VN_YPR = 1, /* yaw, pitch, roll [deg] */
    QN_VN_QTN,     /* quaternion x, y, z, w */
    QN_VN_QMR,     /* quaternion, magnetic [Gauss], acceleration [m/s^2], angular rate [rad/s] */
    QN_VN_YMR,     /* yaw, pitch, roll [deg], magnetic, acceleration, angular rate */
    QN_VN_MAR,     /* magnetic, acceleration, angular rate */
    QN_VN_YBA,     /* yaw, pitch, roll, linear body acceleration [m/s^2], angular rate */
    QN_VN_YIA,     /* yaw, pitch, roll, linear NED acceleration [m/s^2], angular rate */
    QN_VN_INS,     /* INS solution, LLA (VN-200/300): GPS time, week, status (hex), ... */
    QN_VN_ERR,     /* $VNERR: one value, the error code (see qn_vn_error_meaning) */
    QN_VN_RRG,     /* $VNRRG of a register without a message of its own: its fields */
    QN_VN_WRG,     /* $VNWRG, the reply to a register write: the fields written */
    QN_VN_MAG,     /* magnetic [Gauss] */
    QN_VN_ACC,     /* acceleration [m/s^2] */
    QN_VN_GYR,     /* angular rate [rad/s] */
    QN_VN_IMU,     /* uncompensated magnetic, acceleration, angular rate, temperature, pressure */
    QN_VN_DTV,     /* delta time [s], delta theta [deg], delta velocity [m/s] */
    QN_VN_GPS,     /* GNSS (receiver A) solution, LLA: time, week, fix, satellites, ... */
    QN_VN_GPE,     /* GNSS (receiver A) solution, ECEF */
    QN_VN_INE,     /* INS solution, ECEF */
    QN_VN_ISL,     /* INS state, LLA: attitude, position, velocity, acceleration, rate */
    QN_VN_ISE,     /* INS state, ECEF */
    QN_VN_G2S,     /* GNSS receiver B solution, LLA (VN-300) */
    QN_VN_G2E,     /* GNSS receiver B solution, ECEF (VN-300) */
    QN_VN_HVE      /* heave, heave rate, delayed heave (VN-300 firmware with heave) */
} qn_vn_ascii_type;

/* Why a message was not accepted. */
typedef enum {
    QN_VN_OK = 0,
    QN_VN_BAD_CHECKSUM, /* checksum present and wrong */
    QN_VN_NO_CHECKSUM,  /* "*XX": checksums off, and the caller does not allow that */
    QN_VN_MALFORMED,    /* not the message's field count, or a field that is no number */
    QN_VN_UNKNOWN,      /* a header this parser does not know (or a binary layout) */
    QN_VN_FOREIGN       /* another talker's sentence, checksum good: "$GPGGA,...*47" */
} qn_vn_status;

#define QN_VN_MAX_FIELDS 16

/* the trailers of register 30 an async message carried (qn_vn_ascii.trailers) */
#define QN_VN_TRAILER_STATUS 1u /* ",S" + 4 hex digits: serial_status */
#define QN_VN_TRAILER_COUNT 2u  /* ",T" + decimal digits: serial_count (a count or a time) */

/* A parsed ASCII message. Register reads ($VNRRG) of a register whose content
 * is an async message (8 YPR, 9 QTN, 15 QMR, 27 YMR, 63 INS, ...: the reg
 * column of qn_vn_ascii_messages) are reported as that message with register
 * set; async messages have register 0. Any other register read is QN_VN_RRG,
 * and every write reply ($VNWRG) QN_VN_WRG, with the register's id and its n
 * comma-separated fields (0 to QN_VN_MAX_FIELDS) read as decimal numbers: a
 * field that is not one (a model name "VN-100T", a version "2.1.0.0") is NaN,
 * and a field printed in hex reads as its decimal digits (no table says which
 * fields of which register are hex). A message's fields that the sensor
 * prints as integers (week, fix, satellites) must be unsigned decimal
 * integers, and those printed in hex (the INS status) hex digits; both come
 * out exactly as doubles. The trailers of register 30 after a message's
 * fields are in status and count, with trailers saying which were present
 * (each is set only when present: left alone, the common case costs no
 * stores). */
typedef struct {
    qn_vn_ascii_type type;
    int reg;
    int n;                          /* number of values */
    double v[QN_VN_MAX_FIELDS];     /* in the order and units of the sensor */
    unsigned trailers;              /* QN_VN_TRAILER_STATUS | QN_VN_TRAILER_COUNT */
    unsigned status;                /* the ",S" word, only when present */
    double count;                   /* the ",T" value, only when present (exact below 2^53) */
} qn_vn_ascii;

/* flags of qn_vn_parse_ascii */
#define QN_VN_ALLOW_NO_CHECKSUM 1u /* accept "*XX" */

/* Parses one ASCII message: text[0..n-1] from '$' to the end of its checksum
 * field (the line end not included). Returns QN_VN_OK and fills *msg, or the
 * reason for rejecting it. The checksum is checked first, so a well-formed
 * checksum that does not match is QN_VN_BAD_CHECKSUM whatever the rest; then
 * a sentence of another talker ("$GPGGA") is QN_VN_FOREIGN. Fields are split
 * on commas, so field widths may vary. */
qn_vn_status qn_vn_parse_ascii(const char *text, size_t n, unsigned flags, qn_vn_ascii *msg);

/* The number of values of a message type (QN_VN_YMR: 12; QN_VN_ERR: 1;
 * QN_VN_RRG, QN_VN_WRG: 0, as it varies by register), and its header after
 * "$VN" ("YMR", "ERR", "RRG"); 0 and NULL for other values. */
int qn_vn_ascii_fields(qn_vn_ascii_type type);
const char *qn_vn_ascii_header(qn_vn_ascii_type type);

/* The table of ASCII messages the parser knows, *n of them, sorted by header.
 * Bit k of integers is set when field k is printed as an integer, and of hex
 * when in hex (a subset of integers). */
typedef struct {
    const char *header;    /* after "$VN": "YMR" */
    qn_vn_ascii_type type;
    int fields;            /* number of values */
    int reg;               /* the register whose read ($VNRRG) has the same content, or 0 */
    unsigned integers;     /* fields printed as integers, one bit per field */
    unsigned hex;          /* of those, the ones printed in hex */
} qn_vn_message_info;

const qn_vn_message_info *qn_vn_ascii_messages(size_t *n);

/* A code with its name for people: a row of the error and reason tables. */
typedef struct {
    int code;
    const char *name;
} qn_vn_code_name;

/* The error codes a sensor reports in "$VNERR,<code>*HH" (the code in hex),
 * *n of them, each with its meaning for people ("invalid checksum");
 * qn_vn_error_meaning gives a code's, or NULL for a code not listed. */
const qn_vn_code_name *qn_vn_errors(size_t *n);
const char *qn_vn_error_meaning(int code);

/* ---- streaming --------------------------------------------------------------
 *
 * Bytes go in with qn_vn_push, in chunks of any size (one byte from a UART
 * interrupt or megabytes from a file); records come out with qn_vn_next.
 * Every byte of the stream ends up in exactly one event: an accepted record,
 * or a rejected run with its reason. A candidate that fails is rejected only
 * up to the next byte that could start a record inside it ('$' or 0xFA), so a
 * valid record after a corrupted or cut one is never lost. An ASCII sentence
 * ends with its checksum field, whatever byte follows that cannot continue
 * the field (a quote, a comma, a space, a NUL, the end of the stream), so
 * sentences inside CSV cells or a logger's text are found, and the last one
 * of a stream is complete at qn_vn_finish; "*HH" followed by two more hex
 * digits is read as a "*HHHH". Line ends (CR, LF) right after a record
 * belong to it. The state is a fixed buffer: no allocation, bounded memory. */

#define QN_VN_MAX_ASCII 512  /* longest ASCII line accepted */
#define QN_VN_BUFFER 2048    /* bytes held; > the longest record */

typedef enum {
    QN_VN_EVENT_ASCII = 1, /* an accepted ASCII message: ascii */
    QN_VN_EVENT_BINARY,    /* an accepted binary packet (CRC good): the bytes */
    QN_VN_EVENT_REJECTED   /* a rejected run of bytes: reason */
} qn_vn_event_kind;

/* reasons of a rejection, besides the qn_vn_status values */
#define QN_VN_GARBAGE 100   /* bytes that start no record */
#define QN_VN_TRUNCATED 101 /* a record cut by the next one or by the end of the stream */

/* The table of rejection reasons, *n of them: each code (the qn_vn_status
 * values but QN_VN_OK, then QN_VN_GARBAGE and QN_VN_TRUNCATED) with its name
 * for people ("bad checksum"); qn_vn_reason_name gives a code's, or NULL. */
const qn_vn_code_name *qn_vn_reasons(size_t *n);
const char *qn_vn_reason_name(int reason);

typedef struct {
    qn_vn_event_kind kind;
    int reason;                 /* REJECTED: a qn_vn_status, QN_VN_GARBAGE or QN_VN_TRUNCATED */
    unsigned long long offset;  /* stream offset of the event's first byte */
    unsigned long line;         /* 1 + the number of LF bytes before it */
    size_t length;              /* bytes covered, line end included */
    const unsigned char *bytes; /* those bytes, valid until the next call */
    qn_vn_ascii ascii;          /* ASCII: the parsed message */
} qn_vn_event;

typedef struct {
    unsigned char buf[QN_VN_BUFFER];
    size_t start, end; /* buf[start..end) is held, not yet in an event */
    unsigned long long offset; /* stream offset of buf[start] */
    unsigned long line;
    unsigned flags;
    int at_end; /* qn_vn_finish was called: what is held will not grow */
    unsigned char header[16]; /* of the last binary packet walked, header_len bytes (0: none) */
    size_t header_len, packet_len; /* and the length that header implies */
} qn_vn_stream;

void qn_vn_stream_init(qn_vn_stream *s, unsigned flags);

/* Copies up to n bytes in; returns how many were taken (fewer when the buffer
 * is full: take events out with qn_vn_next, then push the rest). */
size_t qn_vn_push(qn_vn_stream *s, const unsigned char *data, size_t n);

/* The next event from the bytes held: 1 and *ev, or 0 when more bytes are
 * needed to decide. */
int qn_vn_next(qn_vn_stream *s, qn_vn_event *ev);

/* The end of the stream: after it, qn_vn_next reports what is held (a
 * sentence complete up to its checksum as a record, an unfinished record as
 * truncated) until it returns 0. */
void qn_vn_finish(qn_vn_stream *s);

/* The groups of a binary packet, by bit of its first group byte; GNSS3 is
 * bit 4 of the second group byte (present when bit 7 of the first is set; the
 * SDK numbers it group 12). */
enum {
    QN_VN_GROUP_COMMON = 0,
    QN_VN_GROUP_TIME,
    QN_VN_GROUP_IMU,
    QN_VN_GROUP_GNSS1,
    QN_VN_GROUP_ATTITUDE,
    QN_VN_GROUP_INS,
    QN_VN_GROUP_GNSS2,
    QN_VN_GROUP_GNSS3,
    QN_VN_N_GROUPS
};

/* The header of a binary packet: the sync byte, the group byte(s) and the
 * field word(s) of each group present (bit 15 of a word: an extension word
 * follows), i.e. the bytes that say its layout; its length, or 0 if packet
 * does not start a header of known groups. Packets with the same header hold
 * the same fields; at the same offsets unless a variable-length field (GNSS
 * SatInfo, RawMeas) is among them. */
size_t qn_vn_binary_header_length(const unsigned char *packet);

/* The name of a packet's layout, from its header: the groups present, in
 * wire order, each with its field word(s) in hex, e.g. "time.0001+imu.000e",
 * "gnss1.8000.0001" (an extension word after a dot); into out[0..cap) with a
 * NUL, returning its length (0 if it does not fit or the header is not one
 * of known groups). */
size_t qn_vn_binary_kind(const unsigned char *packet, size_t n, char *out, size_t cap);

/* Where the fields of an accepted binary packet (packet[0] = 0xFA, n bytes)
 * are: for each, in wire order, its group, its field (16 x word + bit, so the
 * extension word's bit 0 is field 16), its offset in the packet and its size
 * in bytes. Fields whose size a source gives but no content are among them
 * (not decoded). Returns how many were put in out[0..cap): 0 if the packet is
 * not of a known layout or its length is not n. */
typedef struct {
    int group, bit;
    size_t at, size;
} qn_vn_located;
#define QN_VN_MAX_LOCATED 128 /* > the fields a packet can select */
size_t qn_vn_binary_locate(const unsigned char *packet, size_t n, qn_vn_located *out, size_t cap);

/* Where a field is in an accepted binary packet: a pointer to its
 * little-endian bytes, with *size set, or NULL when the packet does not hold
 * it. E.g. the quaternion of the common group is group QN_VN_GROUP_COMMON,
 * field 4 (16 bytes: float x, y, z, w). */
const unsigned char *qn_vn_binary_field(const unsigned char *packet, size_t n, int group, int field,
                                        size_t *size);

/* The fields decoded into values: every field that a source names and lays
 * out (docs/VECTORNAV_PROTOCOL.md §3), each value of a wire type. */
typedef enum {
    QN_VN_U16 = 1,
    QN_VN_U32,
    QN_VN_U64,
    QN_VN_F32,
    QN_VN_F64,
    QN_VN_U8,
    QN_VN_I8,
    QN_VN_I16
} qn_vn_wire_type;

/* The entries of a variable-length field (GNSS SatInfo: one per satellite,
 * RawMeas: one per measurement): count values of types[] each. The field's
 * value number count_value is the number of entries that follow. */
typedef struct {
    int count;
    const qn_vn_wire_type *types;
    int count_value;
    const char *name; /* "sat_info" */
} qn_vn_entries_info;

typedef struct {
    int group, bit;       /* where the field is selected in the header */
    int count;            /* values in the field (of its fixed part) */
    qn_vn_wire_type type; /* of each value, little-endian on the wire, unless types */
    const char *name;     /* for people: "common.quaternion" */
    const qn_vn_wire_type *types;      /* per value, for a field of mixed types; else NULL */
    const qn_vn_entries_info *entries; /* a variable-length field's entries; else NULL */
} qn_vn_field_info;

/* the type of value j of field f */
static inline qn_vn_wire_type qn_vn_value_type(const qn_vn_field_info *f, int j)
{
    return f->types ? f->types[j] : f->type;
}

/* The table of decodable fields, *n of them, and the index in it of field
 * (group, bit), or -1. */
const qn_vn_field_info *qn_vn_binary_fields(size_t *n);
long qn_vn_binary_index(int group, int bit);

/* A value: f for the float types, i for the integers (signed ones
 * sign-extended; u64 as its bits). */
typedef union {
    double f;
    long long i;
} qn_vn_value;

/* Where value j of a field (or of an entry) is, from the field's (entry's)
 * first byte, and its type. */
typedef struct {
    size_t at;
    qn_vn_wire_type type;
} qn_vn_slot;

/* The bytes of a value of type on the wire, and the value of type at p,
 * from its little-endian bytes: IEEE 754 floats
 * (binary32 widened to double), integers (signed ones sign-extended, u64 as
 * its bits). */
static inline int qn_vn_wire_bytes(qn_vn_wire_type type)
{
    static const unsigned char width[9] = {0, 2, 4, 8, 4, 8, 1, 1, 2};
    return width[type];
}

static inline uint32_t qn_vn_le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline qn_vn_value qn_vn_wire_value(qn_vn_wire_type type, const unsigned char *p)
{
    qn_vn_value v;
    switch (type) { /* each width spelled out: compilers make one load of each */
    case QN_VN_F32: {
        const uint32_t u = qn_vn_le32(p);
        float f;
        memcpy(&f, &u, sizeof f);
        v.f = f;
        break;
    }
    case QN_VN_F64:
    case QN_VN_U64: {
        const uint64_t u = qn_vn_le32(p) | (uint64_t)qn_vn_le32(p + 4) << 32;
        if (type == QN_VN_F64)
            memcpy(&v.f, &u, sizeof v.f);
        else
            memcpy(&v.i, &u, sizeof v.i); /* its bits: times beyond 2^63 ns do not occur */
        break;
    }
    case QN_VN_U32:
        v.i = (long long)qn_vn_le32(p);
        break;
    case QN_VN_U16:
        v.i = (long long)(p[0] | (unsigned)p[1] << 8);
        break;
    case QN_VN_I16: /* two's complement */
        v.i = (long long)(p[0] | (unsigned)p[1] << 8) - ((long long)(p[1] & 0x80u) << 9);
        break;
    case QN_VN_I8:
        v.i = (long long)p[0] - ((long long)(p[0] & 0x80u) << 1);
        break;
    default:
        v.i = (long long)p[0];
    }
    return v;
}

/* The plan of field k of the table: for each of its values in the order they
 * come out (the DCM row-major, C[i][j] at 3 i + j: the wire sends it column
 * by column), its slot in the field; returns the count. The same for the
 * values of an entry of a variable-length field (0 for other fields). For
 * many packets of one layout, locate each field once (qn_vn_binary_locate)
 * and read every packet's values from their slots. */
int qn_vn_binary_plan(size_t k, qn_vn_slot *out);
int qn_vn_binary_entry_plan(size_t k, qn_vn_slot *out);

/* Field k of the table from its bytes into out[0..count), by its plan. For
 * a variable-length field, qn_vn_binary_entries gives its number of entries
 * (0 for other fields), qn_vn_binary_entry_at entry i's first byte and
 * qn_vn_binary_entry its values (i below that number). */
void qn_vn_binary_values(size_t k, const unsigned char *field, qn_vn_value *out);
size_t qn_vn_binary_entries(size_t k, const unsigned char *field);
const unsigned char *qn_vn_binary_entry_at(size_t k, const unsigned char *field, size_t i);
void qn_vn_binary_entry(size_t k, const unsigned char *field, size_t i, qn_vn_value *out);

/* Field k from an accepted binary packet into out[0..count): 1 if the packet
 * holds it, else 0; every value as a double (64-bit times in ns exact only
 * below 2^53 ns, 104 days; GPS time is beyond): qn_vn_binary_decode_u64
 * reads the values of a field of integers exactly (signed ones as two's
 * complement; 0 for fields with a float). */
int qn_vn_binary_decode(const unsigned char *packet, size_t n, size_t k, double *out);
int qn_vn_binary_decode_u64(const unsigned char *packet, size_t n, size_t k,
                            unsigned long long *out);

/* The same from a field's bytes. */
void qn_vn_binary_value(size_t k, const unsigned char *field, double *out);
int qn_vn_binary_value_u64(size_t k, const unsigned char *field, unsigned long long *out);

/* Writes the binary packet that holds the table's fields ks[0..m) (each at
 * most once, any order), as the sensor sends it: sync byte, group byte(s),
 * field word(s), payload in group and field order, CRC. Each field takes its
 * values in ks order, the float ones from floats[] (the DCM row-major,
 * rounded to nearest where the wire has float) and the integer ones from
 * integers[] (times in ns, status words, counts; signed values as two's
 * complement); after the fixed values of a variable-length field come its
 * entries' values, as many entries as its count value says. Reserved bytes
 * are written as 0. Returns the packet's length, or 0 if it does not fit in
 * out[0..cap), a field repeats or is unknown, or an integer does not fit its
 * value's type. */
size_t qn_vn_binary_write(const size_t *ks, size_t m, const double *floats,
                          const unsigned long long *integers, unsigned char *out, size_t cap);

#ifdef __cplusplus
}
#endif

#endif /* QUATNAV_VN_H */
