"""VectorNav sensor output: reading logs of ASCII messages, and writing them.

The parsing is the C core's streaming parser (``c/src/vn/``): every
byte of the input ends up either in an accepted record or in a rejected run,
which the report lists with its byte offset, line and reason. Values keep the
sensor's units, listed per message in `FIELDS`.

`read` takes a whole log; `iter_messages` parses a live stream (a serial port)
as it arrives, with the same parser.
"""

from __future__ import annotations

import operator
import os
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import IO, Any, NamedTuple

import numpy as np

from . import _ext
from ._threads import get_num_threads

__all__ = [
    "BINARY_ENTRIES",
    "BINARY_FIELDS",
    "ERROR_CODES",
    "FIELDS",
    "Log",
    "Record",
    "format_ascii",
    "format_binary",
    "iter_messages",
    "read",
]

_YPR = (("yaw", "deg"), ("pitch", "deg"), ("roll", "deg"))
_QUAT = (("qx", "1"), ("qy", "1"), ("qz", "1"), ("qw", "1"))
_MAG = (("mag_x", "Gauss"), ("mag_y", "Gauss"), ("mag_z", "Gauss"))
_ACCEL = (("accel_x", "m/s^2"), ("accel_y", "m/s^2"), ("accel_z", "m/s^2"))
_GYRO = (("rate_x", "rad/s"), ("rate_y", "rad/s"), ("rate_z", "rad/s"))

#: The fields of each ASCII message, in order, as ``(name, unit)``: the sensor's
#: own units (angles in degrees, the body angular rate in rad/s, the quaternion
#: scalar last). ``YBA``'s acceleration is in body axes, ``YIA``'s inertial.
FIELDS: dict[str, tuple[tuple[str, str], ...]] = {
    "YPR": _YPR,
    "QTN": _QUAT,
    "QMR": _QUAT + _MAG + _ACCEL + _GYRO,
    "YMR": _YPR + _MAG + _ACCEL + _GYRO,
    "MAR": _MAG + _ACCEL + _GYRO,
    "YBA": _YPR + _ACCEL + _GYRO,
    "YIA": _YPR + _ACCEL + _GYRO,
    "INS": (
        ("time_gps", "s"),
        ("week", "1"),
        ("status", "1"),
        *_YPR,
        ("latitude", "deg"),
        ("longitude", "deg"),
        ("altitude", "m"),
        ("vel_n", "m/s"),
        ("vel_e", "m/s"),
        ("vel_d", "m/s"),
        ("att_uncertainty", "deg"),
        ("pos_uncertainty", "m"),
        ("vel_uncertainty", "m/s"),
    ),
}
# register reads ($VNRRG,<id>) that carry the same content as an async message, from the
# C core's table of messages (header, number of values, register)
_REGISTERS = {register: header for header, _, register in _ext.ASCII_MESSAGES if register}

# column names and units of the decoded binary fields (the C core's table names them)
_XYZ = ("_x", "_y", "_z")
_NED = ("_n", "_e", "_d")
_LLA = (("latitude", "deg"), ("longitude", "deg"), ("altitude", "m"))
_UTC = (
    ("utc_year", "1"),  # years from 2000 (SDK TimeUtc), signed
    ("utc_month", "1"),
    ("utc_day", "1"),
    ("utc_hour", "h"),
    ("utc_minute", "min"),
    ("utc_second", "s"),
    ("utc_ms", "ms"),
)


def _vector(name: str, unit: str, axes: tuple[str, ...] = _XYZ) -> tuple[tuple[str, str], ...]:
    return tuple((f"{name}{a}", unit) for a in axes)


def _gnss(group: str) -> dict[str, tuple[tuple[str, str], ...]]:
    """The fields of a GNSS group (GNSS1, GNSS2 and GNSS3 have one layout): every column
    prefixed with the group's name, so that a column means the same in every kind."""
    fields: dict[str, tuple[tuple[str, str], ...]] = {
        "time_utc": _UTC,
        "tow": (("tow", "ns"),),
        "week": (("week", "1"),),
        "num_sats": (("num_sats", "1"),),
        "fix": (("fix", "1"),),
        "pos_lla": _LLA,
        "pos_ecef": _vector("pos_ecef", "m"),
        "vel_ned": _vector("vel", "m/s", _NED),
        "vel_ecef": _vector("vel_ecef", "m/s"),
        "pos_uncertainty": _vector("pos_u", "m", _NED),
        "vel_uncertainty": (("vel_u", "m/s"),),
        "time_uncertainty": (("time_u", ""),),  # SDK: a float, no unit; PL 1.2: u32 ns
        "time_info": (("time_status", "1"), ("leap_seconds", "s")),
        "dop": tuple((f"{d}dop", "1") for d in "gptvhne"),
        "sat_info": (("sat_count", "1"),),
        "raw_meas": (("raw_tow", "s"), ("raw_week", "1"), ("raw_count", "1")),
        "status": (("status", "1"),),
        "alt_msl": (("alt_msl", "m"),),
    }
    return {f"{group}.{k}": tuple((f"{group}_{c}", u) for c, u in v) for k, v in fields.items()}


#: The columns and units of each decodable binary field, by its name in the C core's table
#: (``"group.field"``): what `read` gives and `format_binary` takes. Sources, wire types and
#: the fields left undecoded: docs/VECTORNAV_PROTOCOL.md §3.
BINARY_FIELDS: dict[str, tuple[tuple[str, str], ...]] = {
    "common.time_startup": (("time_startup", "ns"),),
    "common.time_gps": (("time_gps", "ns"),),
    "common.time_syncin": (("time_syncin", "ns"),),
    "common.yaw_pitch_roll": _YPR,
    "common.quaternion": _QUAT,
    "common.angular_rate": _GYRO,
    "common.position": _LLA,
    "common.velocity": _vector("vel", "m/s", _NED),
    "common.accel": _ACCEL,
    "common.imu": _vector("uncomp_accel", "m/s^2") + _vector("uncomp_rate", "rad/s"),
    "common.mag_pres": (*_MAG, ("temperature", "degC"), ("pressure", "kPa")),
    "common.delta_theta": (
        ("delta_time", "s"),
        *_vector("dtheta", "deg"),
        *_vector("dvel", "m/s"),
    ),
    "common.ins_status": (("ins_status", "1"),),
    "common.sync_in_count": (("sync_in_count", "1"),),
    "common.time_gps_pps": (("time_gps_pps", "ns"),),
    "time.time_startup": (("time_startup", "ns"),),
    "time.time_gps": (("time_gps", "ns"),),
    "time.gps_tow": (("gps_tow", "ns"),),
    "time.gps_week": (("gps_week", "1"),),
    "time.time_syncin": (("time_syncin", "ns"),),
    "time.time_gps_pps": (("time_gps_pps", "ns"),),
    "time.time_utc": _UTC,
    "time.sync_in_count": (("sync_in_count", "1"),),
    "time.sync_out_count": (("sync_out_count", "1"),),
    "time.time_status": (("time_status", "1"),),
    "imu.imu_status": (("imu_status", "1"),),
    "imu.uncomp_mag": _vector("uncomp_mag", "Gauss"),
    "imu.uncomp_accel": _vector("uncomp_accel", "m/s^2"),
    "imu.uncomp_gyro": _vector("uncomp_rate", "rad/s"),
    "imu.temperature": (("temperature", "degC"),),
    "imu.pressure": (("pressure", "kPa"),),
    "imu.delta_theta": (("delta_time", "s"), *_vector("dtheta", "deg")),
    "imu.delta_vel": _vector("dvel", "m/s"),
    "imu.mag": _MAG,
    "imu.accel": _ACCEL,
    "imu.angular_rate": _GYRO,
    "imu.sens_sat": (("sens_sat", "1"),),
    **_gnss("gnss1"),
    "attitude.vpe_status": (("vpe_status", "1"),),
    "attitude.yaw_pitch_roll": _YPR,
    "attitude.quaternion": _QUAT,
    "attitude.dcm": tuple((f"c{i}{j}", "1") for i in range(3) for j in range(3)),
    "attitude.mag_ned": _vector("mag", "Gauss", _NED),
    "attitude.accel_ned": _vector("accel", "m/s^2", _NED),
    "attitude.linear_accel_body": _vector("lin_accel", "m/s^2"),
    "attitude.linear_accel_ned": _vector("lin_accel", "m/s^2", _NED),
    "attitude.ypr_uncertainty": (("yaw_u", "deg"), ("pitch_u", "deg"), ("roll_u", "deg")),
    "attitude.heave": (("heave", ""), ("heave_rate", ""), ("delayed_heave", "")),  # SDK: no unit
    "attitude.att_uncertainty": (("att_u", ""),),
    "ins.ins_status": (("ins_status", "1"),),
    "ins.pos_lla": _LLA,
    "ins.pos_ecef": _vector("pos_ecef", "m"),
    "ins.vel_body": _vector("vel_body", "m/s"),
    "ins.vel_ned": _vector("vel", "m/s", _NED),
    "ins.vel_ecef": _vector("vel_ecef", "m/s"),
    "ins.mag_ecef": _vector("mag_ecef", "Gauss"),
    "ins.accel_ecef": _vector("accel_ecef", "m/s^2"),
    "ins.linear_accel_ecef": _vector("lin_accel_ecef", "m/s^2"),
    "ins.pos_uncertainty": (("pos_u", "m"),),
    "ins.vel_uncertainty": (("vel_u", "m/s"),),
    **_gnss("gnss2"),
    **_gnss("gnss3"),
}

#: The columns and units of an entry of a variable-length GNSS field (a satellite of
#: SatInfo, a measurement of RawMeas), by the entry's name in the C core's table; the
#: SDK names them and gives their types but no units.
BINARY_ENTRIES: dict[str, tuple[tuple[str, str], ...]] = {
    "sat_info": (
        ("sys", "1"),
        ("sv_id", "1"),
        ("flags", "1"),
        ("cno", ""),
        ("qi", "1"),
        ("elevation", ""),
        ("azimuth", ""),
    ),
    "raw_meas": (
        ("sys", "1"),
        ("sv_id", "1"),
        ("band", "1"),
        ("channel", "1"),
        ("freq_num", "1"),
        ("cno", ""),
        ("flags", "1"),
        ("pseudorange", ""),
        ("carrier_phase", ""),
        ("doppler", ""),
    ),
}

# the C core's table of decodable binary fields, (group, bit, count, name, kinds, entries):
# kinds "f", "s" or "u" per value (float, signed or unsigned integer), entries None or
# (name, kinds, the value that counts them); and each name's index in it
_BINARY_TABLE = _ext.BINARY_TABLE
_BINARY_INDEX = {entry[3]: k for k, entry in enumerate(_BINARY_TABLE)}

#: Why bytes were rejected: the C core's codes and names.
REASONS: dict[int, str] = dict(_ext.REASONS)

#: The error codes of ``$VNERR`` replies and their meanings: the C core's table, from
#: VectorNav's Programming Library (see docs/VECTORNAV_PROTOCOL.md).
ERROR_CODES: dict[int, str] = dict(_ext.ERROR_CODES)

# the replies whose kind is their header and register ("RRG5", "WRG6"): responses of
# registers without a message of their own; rows of a field count, then _ext.MAX_FIELDS
# values (NaN past the count)
_REPLIES = ("RRG", "WRG")

# the cells of the extension's rows (8 bytes each): a record's values, then _ext.ROW_TAIL
# (offset, line); a rejected run's _ext.REJECTED_ROW (offset, length, line, reason code)
_TAIL = [(name, np.int64) for name in _ext.ROW_TAIL]
_REJECTED_ROW = [(name, np.int64) for name in _ext.REJECTED_ROW]


@dataclass(frozen=True)
class Log:
    """The records of a VectorNav log, by message, and what was rejected.

    Attributes
    ----------
    messages : dict of str to numpy structured array
        One array per message kind: ``"YMR"`` for ``$VNYMR`` lines, ``"RRG15"`` for
        reads of register 15, ... (fields as in `FIELDS`); ``"ERR"`` for the
        sensor's ``$VNERR`` replies (``code`` and its ``meaning`` from
        `ERROR_CODES`); ``"RRG5"``, ``"WRG6"``, ... for the read and write
        replies of each register without a message of its own (``count``, the
        number of fields it printed, and ``value1``.. up to the largest count,
        NaN past a record's count or where a field is no decimal number); and for binary
        packets one kind per layout, named by the header's content: the groups present in
        wire order, each with its field word(s) in hex (``"common.0008"``,
        ``"time.0001+imu.000e"``, ``"gnss1.8000.0001"`` with an extension word), holding
        every decoded field (columns and units of `BINARY_FIELDS`: ``yaw``, ``qx``..``qw``,
        ``c00``..``c22`` of the DCM with ``v_body = C v_ref``, times in ns, integers as
        int64; every GNSS column prefixed ``gnss1_``, ``gnss2_`` or ``gnss3_``; a column
        that an earlier field in wire order already has gets its group's prefix, e.g.
        ``attitude_yaw`` beside the common group's ``yaw``). The entries of a
        variable-length GNSS field have a kind of their own, ``"<layout>/gnss1_sat_info"``
        or ``"<layout>/gnss1_raw_meas"``: one row per satellite or measurement
        (`BINARY_ENTRIES`) with the ``offset`` and ``line`` of its packet. Each also has
        ``offset`` (byte offset of the record in the input) and ``line`` (its line number,
        from 1).
    fields : dict of str to tuple of (str, str)
        For each kind of `messages`, its columns but ``offset`` and ``line``, in order, each
        as ``(column, unit)``: the sensor's units (``"deg"``, ``"ns"``, ``"1"`` for counts,
        status words and unitless values, ``""`` where no source states one).
    rejected : numpy structured array
        Every rejected run of bytes: ``offset``, ``length``, ``line`` and ``reason``
        (a string of `REASONS`).
    size : int
        Bytes read; the records and the rejected runs cover all of them.
    """

    messages: dict[str, np.ndarray]
    fields: dict[str, tuple[tuple[str, str], ...]]
    rejected: np.ndarray
    size: int

    def to_pandas(self, message: str) -> Any:
        """The records of one message kind as a pandas DataFrame (pandas is optional)."""
        import pandas as pd

        return pd.DataFrame.from_records(self.messages[message])

    def report(self) -> str:
        """One line per message kind and per rejection reason, for people."""
        lines = [f"{name}: {len(a)} records" for name, a in sorted(self.messages.items())]
        for reason in sorted(set(self.rejected["reason"])):
            runs = self.rejected[self.rejected["reason"] == reason]
            first = runs[0]
            lines.append(
                f"rejected ({reason}): {len(runs)} runs, {int(runs['length'].sum())} bytes; "
                f"first at byte {int(first['offset'])}, line {int(first['line'])}"
            )
        return "\n".join(lines)


# a kind's records and their columns with units, as `Log` holds them
_Kind = tuple[np.ndarray, tuple[tuple[str, str], ...]]


def _structured(name: str, rows: np.ndarray) -> _Kind:
    """The rows of one ASCII message kind (values, offset, line) as a structured array."""
    return rows.view([(f, np.float64) for f, _ in FIELDS[name]] + _TAIL), FIELDS[name]


def _kind(header: str, register: int) -> str:
    """The kind of an ASCII record: its header ("YMR", "ERR"), or for a register
    response the reply and register ("RRG15" for a read of register 15, "WRG6")."""
    if header in _REPLIES:
        return f"{header}{register}"
    return header if register == 0 else f"RRG{register}"


def _meaning(code: int) -> str:
    return ERROR_CODES.get(code, "not a listed error code")


def _errors(rows: np.ndarray) -> _Kind:
    """The rows of ``$VNERR`` replies (code, offset, line) with each code's meaning."""
    raw = rows.view([("code", np.float64), *_TAIL])
    width = max(len(m) for m in (*ERROR_CODES.values(), _meaning(-1)))
    out = np.empty(len(raw), [("code", np.int64), ("meaning", f"U{width}"), *_TAIL])
    out["code"] = raw["code"]
    out["meaning"] = [_meaning(int(c)) for c in raw["code"]]
    for name, _ in _TAIL:
        out[name] = raw[name]
    return out, (("code", "1"), ("meaning", "text"))


def _register_rows(rows: np.ndarray) -> _Kind:
    """The rows of one register's replies (count, values, offset, line), as many value
    columns as the longest reply printed."""
    values = [f"value{k + 1}" for k in range(_ext.MAX_FIELDS)]
    raw = rows.view([("count", np.float64), *((v, np.float64) for v in values), *_TAIL])
    width = int(raw["count"].max()) if len(raw) else 0
    out = np.empty(
        len(raw), [("count", np.int64), *((v, np.float64) for v in values[:width]), *_TAIL]
    )
    for name in out.dtype.names:
        out[name] = raw[name]
    return out, (("count", "1"), *((v, "") for v in values[:width]))


# bytes per read() of a file: memory stays bounded and progress can be reported
_CHUNK = 1 << 23


def _chunks(source: str | os.PathLike[str] | IO[bytes] | bytes) -> Iterator[tuple[Any, int | None]]:
    """The input in chunks, each with the total size when it is known."""
    if isinstance(source, bytes | bytearray | memoryview):
        data = memoryview(source).cast("B")
        for start in range(0, len(data), _CHUNK):
            yield data[start : start + _CHUNK], len(data)
        return
    if hasattr(source, "read"):
        while chunk := source.read(_CHUNK):
            yield chunk, None
        return
    with open(source, "rb") as f:
        total = os.fstat(f.fileno()).st_size
        # one buffer read into again and again: a fresh chunk each time would be
        # new memory, whose first touch costs about as much as parsing it
        buf = memoryview(bytearray(_CHUNK))
        while n := f.readinto(buf):
            yield buf[:n], total


def read(
    source: str | os.PathLike[str] | IO[bytes] | bytes,
    allow_no_checksum: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
    threads: int | None = None,
) -> Log:
    """Read a log of VectorNav output, ASCII messages and binary packets.

    Parameters
    ----------
    source : path, binary file object or bytes
        The captured output, e.g. a serial capture of ``$VNYMR`` lines. Files are
        read in chunks of 8 MB, so memory holds the records, not the whole file.
    allow_no_checksum : bool, default False
        Accept messages sent with checksums off (``*XX``); otherwise they are
        rejected, since nothing then protects their values.
    progress : callable, optional
        Called as ``progress(bytes_done, total_bytes)`` after each chunk (``total``
        is None for a stream of unknown size); the command line's progress bar.
    threads : int, optional
        Threads for each chunk (default `quatnav.get_num_threads`); the result is
        the same for any number.

    Returns
    -------
    Log
        The records by message kind (fields in the sensor's units) and the rejected
        runs of bytes with offset, line and reason.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> text = vn.format_ascii("YPR", [10.0, -2.5, 0.25]) + "$VNYPR,1,2,3*00\\r\\n"
    >>> log = vn.read(text.encode())
    >>> log.messages["YPR"]["yaw"], log.rejected["reason"], log.rejected["line"]
    (array([10.]), array(['bad checksum'], dtype='<U30'), array([2]))
    """
    reader = _ext.VnReader(allow_no_checksum, get_num_threads() if threads is None else threads)
    size = 0
    for chunk, total in _chunks(source):
        reader.feed(chunk)
        size += len(chunk)
        if progress is not None:
            progress(size, total)
    parsed = reader.finish()
    raw_rejected = parsed.pop("rejected").view(_REJECTED_ROW)
    raw_binary = parsed.pop("binary")
    kinds: dict[str, _Kind] = {}
    for (header, register), rows in parsed.items():
        if header == "ERR":
            kinds[header] = _errors(rows)
        elif header in _REPLIES:
            kinds[_kind(header, register)] = _register_rows(rows)
        else:
            kinds[_kind(header, register)] = _structured(header, rows)
    rejected = np.empty(
        len(raw_rejected),
        dtype=[(f, "U30" if f == "reason" else t) for f, t in _REJECTED_ROW],
    )
    for name in raw_rejected.dtype.names:
        if name != "reason":
            rejected[name] = raw_rejected[name]
    rejected["reason"] = [REASONS.get(int(r), f"code {int(r)}") for r in raw_rejected["reason"]]
    for kind, fields, rows, entries in raw_binary:
        kinds[kind] = _binary_rows(fields, rows)
        for k, entry_rows in entries:
            kinds[f"{kind}/{_BINARY_TABLE[k][3].replace('.', '_')}"] = _entry_rows(k, entry_rows)
    return Log(
        {k: a for k, (a, _) in kinds.items()}, {k: f for k, (_, f) in kinds.items()}, rejected, size
    )


def _binary_rows(fields: list[int], rows: np.ndarray) -> _Kind:
    """The rows of a binary layout holding the core's table fields ``fields`` (in wire
    order). A column that an earlier field of the layout has already taken gets the
    prefix of its group (``attitude_yaw`` beside the common group's ``yaw``)."""
    columns: list[tuple[str, type]] = []
    units: list[tuple[str, str]] = []
    for k in fields:
        name, kinds = _BINARY_TABLE[k][3], _BINARY_TABLE[k][4]
        for (column, unit), kind in zip(BINARY_FIELDS[name], kinds, strict=True):
            if any(column == c for c, _ in columns):
                column = f"{name.split('.')[0]}_{column}"
            columns.append((column, np.float64 if kind == "f" else np.int64))
            units.append((column, unit))
    return rows.view(np.dtype(columns + _TAIL)), tuple(units)


def _entry_rows(k: int, rows: np.ndarray) -> _Kind:
    """The rows of the entries of the core's table field ``k``: one per entry."""
    name, kinds, _ = _BINARY_TABLE[k][5]
    columns = [
        (column, np.float64 if kind == "f" else np.int64)
        for (column, _), kind in zip(BINARY_ENTRIES[name], kinds, strict=True)
    ]
    return rows.view(np.dtype(columns + _TAIL)), BINARY_ENTRIES[name]


def format_binary(fields: Mapping[str, Any]) -> bytes:
    """One VectorNav binary packet, as the sensor sends it.

    Parameters
    ----------
    fields : mapping of str to values
        Field name (a key of the C core's table: ``"common.time_startup"``,
        ``"time.time_utc"``, ``"attitude.dcm"``, ``"gnss1.sat_info"``, ...; see
        `BINARY_FIELDS`) to its values in the units and order of `read`'s columns: a field
        of one integer value (times in ns, status words, counts) takes an integer (exact to
        64 bits) or a float, others a sequence, the quaternion scalar last, the DCM as a 3x3 matrix
        with ``v_body = C v_ref`` (sent column by column, as the sensor does). In a
        variable-length field (``gnssN.sat_info``, ``gnssN.raw_meas``) the list of its
        entries (each a sequence of the `BINARY_ENTRIES` values) stands in place of its
        count. Floats are rounded to float32 where the field is.

    Returns
    -------
    bytes
        Sync byte 0xFA, group byte(s), field word(s), payload in group and field order,
        CRC-16; `read` gives the values back.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> packet = vn.format_binary({"common.yaw_pitch_roll": [43.578686, -2.0249654e-3, 1.5]})
    >>> packet[:4].hex(), len(packet)
    ('fa010800', 18)
    >>> float(vn.read(packet).messages["common.0008"]["yaw"][0])
    43.57868576049805
    >>> sats = [(0, 5, 1, 41, 7, 30, 120), (6, 12, 1, 35, 5, -2, 310)]
    >>> log = vn.read(vn.format_binary({"gnss1.sat_info": [sats]}))
    >>> sorted(log.messages)
    ['gnss1.4000', 'gnss1.4000/gnss1_sat_info']
    >>> log.messages["gnss1.4000/gnss1_sat_info"]["elevation"].tolist()
    [30, -2]
    """
    ks, floats, integers = [], [], []
    for name, v in fields.items():
        if name not in _BINARY_INDEX:
            raise ValueError(f"unknown binary field {name!r}; one of {sorted(_BINARY_INDEX)}")
        k = _BINARY_INDEX[name]
        _, _, count, _, kinds, entries = _BINARY_TABLE[k]
        alone = count == 1 and not isinstance(v, (list, tuple, np.ndarray))
        values = [v] if alone else _flat(name, v)
        listed = []
        if entries is not None:  # the entries stand in place of the count
            if len(values) != count or not isinstance(values[entries[2]], (list, tuple)):
                raise ValueError(f"{name} takes {count} values, its entries as a list: {v!r}")
            listed = [np.ravel(np.asarray(e, dtype=object)).tolist() for e in values[entries[2]]]
            values = [*values[: entries[2]], len(listed), *values[entries[2] + 1 :]]
        if len(values) != count:
            raise ValueError(f"{name} takes {count} values ({BINARY_FIELDS[name]}), got {v!r}")
        for e in listed:
            if len(e) != len(entries[1]):
                columns = BINARY_ENTRIES[entries[0]]
                raise ValueError(f"an entry of {name} takes {len(columns)} values ({columns})")
        in_entries = ((x, c) for e in listed for x, c in zip(e, entries[1], strict=True))
        for value, kind in [*zip(values, kinds, strict=True), *in_entries]:
            if kind == "f":
                floats.append(float(value))
            else:
                integers.append(_integer(name, value, kind == "s"))
        ks.append(k)
    if not ks:
        raise ValueError("a packet needs at least one field")
    return _ext.binary_packet(
        ks, np.array(floats, dtype=np.float64), np.array(integers, dtype=np.uint64)
    )


def _flat(name: str, v: Any) -> list[Any]:
    """The values of a field of several, as a list (a matrix row by row)."""
    if isinstance(v, np.ndarray):
        return v.ravel().tolist()
    if not isinstance(v, (list, tuple)):
        raise ValueError(f"{name} takes a sequence of values, not {v!r}")
    if v and isinstance(v[0], (list, tuple, np.ndarray)) and "dcm" in name:
        return [x for row in v for x in row]
    return list(v)


def _integer(name: str, v: Any, signed: bool) -> int:
    """v as an integer exactly (never through a double), as the wire's 64 bits (signed
    values in two's complement); the C core checks that it fits its value's type."""
    kind = "a signed" if signed else "an unsigned"
    try:
        i = operator.index(v)
    except TypeError:
        if not (isinstance(v, float) and v.is_integer()):
            raise ValueError(f"{name} takes {kind} integer, not {v!r}") from None
        i = int(v)
    if not (-(2**63) <= i < 2**63 if signed else 0 <= i < 2**64):
        raise ValueError(f"{name} takes {kind} integer, not {v!r}")
    return i % 2**64


# printf formats of each unit, as VectorNav's firmware prints them
_FORMATS = {
    "deg": "{:+09.3f}",
    "1": "{:+09.6f}",
    "Gauss": "{:+08.4f}",
    "m/s^2": "{:+07.3f}",
    "rad/s": "{:+010.6f}",
    "s": "{:.6f}",
    "m": "{:+09.3f}",
    "m/s": "{:+08.3f}",
}


def format_ascii(message: str, values: Any, checksum: str | None = "xor") -> str:
    """One VectorNav ASCII message, with its checksum and line end.

    Parameters
    ----------
    message : str
        A key of `FIELDS` (``"YMR"``), or ``"RRG8"``, ``"RRG9"``, ``"RRG15"``,
        ``"RRG27"`` for a register read; ``"ERR"`` for an error reply (one value,
        the code, printed in hex); ``"RRG<id>"`` of any other register or
        ``"WRG<id>"`` for a register's read or write reply (any number of values,
        printed as decimal numbers).
    values : sequence of float
        The message's fields, in the order and units of `FIELDS`.
    checksum : {"xor", "crc", None}, default "xor"
        The 8-bit XOR (``*HH``), the CRC-16 (``*HHHH``) or none (``*XX``).

    Returns
    -------
    str
        ``$VN...*HH\\r\\n``.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> vn.format_ascii("YPR", [10.0, -2.5, 0.25])
    '$VNYPR,+0010.000,-0002.500,+0000.250*5D\\r\\n'
    """
    if message == "ERR":
        (code,) = values
        return _sentence(f"VNERR,{int(code):02X}", checksum)
    if message[:3] in _REPLIES and message[3:].isdigit():
        register = int(message[3:])
        if not 0 <= register <= 255:
            raise ValueError(f"register {register} is not 0 to 255")
        if message[:3] == "RRG" and register in _REGISTERS:
            header, fields = f"VNRRG,{register:02d}", FIELDS[_REGISTERS[register]]
        else:
            parts = [f"{float(v):.10g}" for v in values]
            return _sentence(",".join([f"VN{message[:3]}", f"{register:02d}", *parts]), checksum)
    elif message in FIELDS:
        header, fields = f"VN{message}", FIELDS[message]
    else:
        raise ValueError(f"unknown message {message!r}; one of {sorted(FIELDS)}")
    vals = list(values)
    if len(vals) != len(fields):
        raise ValueError(f"{message} has {len(fields)} fields, got {len(vals)} values")
    parts = []
    for (name, unit), v in zip(fields, vals, strict=True):
        if name == "status":
            parts.append(f"{int(v):04X}")
        elif name == "week":
            parts.append(f"{int(v)}")
        else:
            parts.append(_FORMATS[unit].format(v))
    return _sentence(",".join([header, *parts]), checksum)


def _sentence(body: str, checksum: str | None) -> str:
    """``$body*checksum`` and the line end."""
    if checksum == "xor":
        tail = f"{_ext.checksum8(body.encode()):02X}"
    elif checksum == "crc":
        tail = f"{_ext.crc16(body.encode()):04X}"
    elif checksum is None:
        tail = "XX"
    else:
        raise ValueError(f"checksum must be 'xor', 'crc' or None, not {checksum!r}")
    return f"${body}*{tail}\r\n"


class Record(NamedTuple):
    """One event of a live stream: an accepted message or a rejected run of bytes."""

    kind: str  # "ascii", "binary" or "rejected"
    name: str  # "YMR", "RRG15", "ERR", "WRG6", "common.0008"; a rejected run's reason (REASONS)
    values: dict[str, Any]  # field -> value in the sensor's units (empty when rejected)
    offset: int  # byte offset in the stream
    line: int  # line number, from 1
    length: int = 0  # bytes (rejected runs)


def iter_messages(
    stream: IO[bytes], allow_no_checksum: bool = False, chunk_size: int = 4096
) -> Iterator[Record]:
    """Parse a live stream of VectorNav output as it arrives.

    Parameters
    ----------
    stream : binary file-like
        Anything with ``read(n)``: a ``serial.Serial`` port, a pipe, a file. An empty
        read ends the stream (open serial ports with a timeout of ``None`` or check for
        data first to keep reading through pauses).
    allow_no_checksum : bool, default False
        Accept messages sent with checksums off (``*XX``).
    chunk_size : int, default 4096
        Bytes per read.

    Yields
    ------
    Record
        Every accepted message (values named as in `FIELDS`; binary packets decoded
        as in `read`, named by their layout, with the entries of a variable-length field
        as a list of dicts under its name, e.g. ``"gnss1_sat_info"``) and every rejected
        run of bytes, in stream order.

    Examples
    --------
    >>> import io
    >>> import quatnav.vn as vn
    >>> data = io.BytesIO((vn.format_ascii("YPR", [1.0, 2.0, 3.0]) + "junk").encode())
    >>> [(r.kind, r.name, r.values.get("yaw")) for r in vn.iter_messages(data)]
    [('ascii', 'YPR', 1.0), ('rejected', 'garbage', None)]
    """
    parser = _ext.VnStream(allow_no_checksum)
    while True:
        data = stream.read(chunk_size)
        events = parser.feed(data) if data else parser.finish()
        for event in events:
            yield _record(event)
        if not data:
            return


def _record(event: tuple[Any, ...]) -> Record:
    kind = event[0]
    if kind == "ascii":
        _, header, register, values, offset, line = event
        if header == "ERR":
            code = int(values[0])
            return Record(kind, header, {"code": code, "meaning": _meaning(code)}, offset, line)
        if header in _REPLIES:
            named = {f"value{k + 1}": v for k, v in enumerate(values)}
        else:
            named = dict(zip((f for f, _ in FIELDS[header]), values, strict=True))
        return Record(kind, _kind(header, register), named, offset, line)
    if kind == "binary":
        _, packet, offset, line = event
        log = read(packet)
        (name,) = (k for k in log.messages if "/" not in k)
        rec = log.messages[name][0]
        values: dict[str, Any] = {f: rec[f].item() for f, _ in log.fields[name]}
        for sub, rows in log.messages.items():  # the entries of a variable-length field
            if sub.startswith(f"{name}/"):
                columns = [f for f, _ in log.fields[sub]]
                values[sub[len(name) + 1 :]] = [{f: r[f].item() for f in columns} for r in rows]
        return Record(kind, name, values, offset, line, len(packet))
    _, reason, offset, length, line = event
    return Record(kind, REASONS.get(reason, f"code {reason}"), {}, offset, line, length)
