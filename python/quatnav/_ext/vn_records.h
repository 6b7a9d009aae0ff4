/*
 * vn_records.h — the records of a parse collected into rows by kind
 * (vn_records.c): ASCII messages by header and register, binary packets by
 * layout, rejected runs; the rows' cells, named once for quatnav.vn; and the
 * loop that drives the core's stream parser over bytes.
 */
#ifndef QUATNAV_VN_RECORDS_H
#define QUATNAV_VN_RECORDS_H
#include <Python.h>

#include "quatnav_vn.h"
#include "vn_rows.h"

/* The cells of a row. A record (ASCII or binary) has its values, then the
 * tail: the event's offset and line. A rejected run has offset, length, line
 * and reason. Their names (exported as _ext.ROW_TAIL and _ext.REJECTED_ROW)
 * are the columns of quatnav.vn's arrays. */
enum { TAIL_OFFSET, TAIL_LINE, TAIL_CELLS };
enum { REJECTED_OFFSET, REJECTED_LENGTH, REJECTED_LINE, REJECTED_REASON, REJECTED_CELLS };
extern const char *const qn_vn_tail_cells[TAIL_CELLS];
extern const char *const qn_vn_rejected_cells[REJECTED_CELLS];

/* The trailers of register 30 that some ASCII records carry are kept beside
 * their group's rows, one side row per record that has any: the record's row
 * index, then its status word and its count or time (NaN for the one it
 * lacks). Most logs have none, and their rows stay as narrow as the values.
 * The names of a side row's cells after the index: _ext.ASCII_TRAILERS. */
#define ASCII_TRAILER_CELLS 2
extern const char *const qn_vn_trailer_cells[ASCII_TRAILER_CELLS];

/* Binary packets grouped by their header: one layout each, its values
 * located once as a plan of cells, each cell a value at an offset from the
 * start of one of the packet's fields. The fields sit at the same offsets in
 * every packet of a layout unless a variable-length GNSS field is among them
 * (variable): then they are located per packet. A row: each decodable
 * field's values (integers as int64), then the tail. A variable-length
 * field's entries go to rows of their own, one per entry: its values, then
 * the packet's tail. */
#define N_LAYOUTS 16
#define MAX_HEADER 40 /* sync, two group bytes and two field words for each of 8 groups */
#define MAX_CELLS 512 /* > the values of all fields of a packet */
#define MAX_VARIABLE 6 /* SatInfo and RawMeas of 3 GNSS groups */
typedef struct {
    unsigned short field; /* the located field (index among the packet's fields) */
    unsigned short at;    /* offset from that field's first byte */
    unsigned short count; /* values of type one after another from there (> 1: float32) */
    qn_vn_wire_type type;
} cell_run;
typedef struct {
    unsigned char header[MAX_HEADER];
    size_t header_len;
    int fields[QN_VN_MAX_LOCATED], nfields; /* decodable fields: indices into the core's table */
    size_t base[QN_VN_MAX_LOCATED];         /* each located field's offset (fixed layouts) */
    int variable;
    cell_run plan[MAX_CELLS]; /* the row's values, as runs of consecutive float32 values */
    size_t nruns, ncells;     /* runs of the plan, values of a row */
    int entries_of[MAX_VARIABLE], nvariable; /* located index of each variable-length field */
    int entry_field[MAX_VARIABLE];           /* its index into the core's table */
    rows rows, entries[MAX_VARIABLE];
} layout;

/* one group of ASCII records: the async messages by type, register reads by
 * register, error replies, and the responses of other registers by read or
 * write and register; a row: the values, then the tail. A register
 * response's values are its field count and QN_VN_MAX_FIELDS fields, NaN
 * past the count, so that its rows have one width whatever the register
 * printed. At most: the async messages, their registers, the errors and two
 * replies of each of 256 registers. */
#define N_KINDS (32 + 2 * 256)
typedef struct {
    qn_vn_ascii_type type;
    int reg;
    rows rows;
    rows trailers; /* side rows of 1 + ASCII_TRAILER_CELLS cells */
} group;

/* what a VnReader collects, event by event */
typedef struct {
    group groups[N_KINDS];
    size_t ngroups;
    layout layouts[N_LAYOUTS];
    size_t nlayouts;
    rows rejected;
} collected;

/* the values of a row of ASCII records of a type */
size_t group_values(qn_vn_ascii_type type);

/* Pushes data[0..n) through the parser, and then the end of the stream if
 * finish, handing every event to fn (which returns 0 to stop, on an error);
 * returns 0 if fn stopped it. */
typedef int (*event_fn)(const qn_vn_event *ev, void *ctx);
int run_stream(qn_vn_stream *st, const unsigned char *data, size_t n, int finish, event_fn fn,
               void *ctx);

/* *st allocated if it is not yet and started afresh; -1 with MemoryError set
 * when out of memory */
int open_stream(qn_vn_stream **st, int allow_no_checksum);

/* an event_fn: the event into the collected ctx; 0 when out of memory */
int collect(const qn_vn_event *ev, void *ctx);

/* c emptied for reuse, its row buffers kept (no new pages to fault in) */
void empty_collected(collected *c);
void free_collected(collected *c);

/* Whether from can be appended to into as one parser would have collected
 * both, and the appending, with from's lines shifted by delta. */
int mergeable(collected *into, collected *from);
int merge(collected *into, collected *from, long long delta);

/* {(header, register): rows, "binary": [(kind, field indices, rows,
 * [(field index, entry rows)])] one per layout, "rejected": rows}; the rows move into the arrays (needs the GIL) */
PyObject *collected_dict(collected *c);
#endif
