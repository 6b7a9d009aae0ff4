"""VectorNav sensor output: reading logs of ASCII messages, and writing them.

The parsing is the C core's streaming parser (``c/src/vn/``): every
byte of the input ends up either in an accepted record or in a rejected run,
which the report lists with its byte offset, line and reason. Values keep the
sensor's units, listed per message in `FIELDS`.

`read` takes a whole log; `iter_messages` parses a live stream (a serial port)
as it arrives, with the same parser. `Log.time` (`record_time`) gives each record's
time and the field it comes from; `Log.to_pandas` names columns with their units
(`column_name`).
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
    "TRAILERS",
    "Log",
    "Record",
    "RecordTime",
    "Summary",
    "TimeSummary",
    "column_name",
    "format_ascii",
    "format_binary",
    "iter_messages",
    "read",
    "read_batches",
    "record_time",
]

_YPR = (("yaw", "deg"), ("pitch", "deg"), ("roll", "deg"))
_QUAT = (("qx", "1"), ("qy", "1"), ("qz", "1"), ("qw", "1"))
_MAG = (("mag_x", "Gauss"), ("mag_y", "Gauss"), ("mag_z", "Gauss"))
_ACCEL = (("accel_x", "m/s^2"), ("accel_y", "m/s^2"), ("accel_z", "m/s^2"))
_GYRO = (("rate_x", "rad/s"), ("rate_y", "rad/s"), ("rate_z", "rad/s"))
_LLA = (("latitude", "deg"), ("longitude", "deg"), ("altitude", "m"))
_VEL_NED = (("vel_n", "m/s"), ("vel_e", "m/s"), ("vel_d", "m/s"))
_POS_ECEF = (("pos_ecef_x", "m"), ("pos_ecef_y", "m"), ("pos_ecef_z", "m"))
_VEL_ECEF = (("vel_ecef_x", "m/s"), ("vel_ecef_y", "m/s"), ("vel_ecef_z", "m/s"))
# a GNSS solution: time of week, week, fix type, satellites in the solution ...
_GNSS_HEAD = (("gps_tow", "s"), ("gps_week", "1"), ("fix", "1"), ("num_sats", "1"))
# ... and the receiver's speed and time accuracy estimates
_GNSS_TAIL = (("vel_uncertainty", "m/s"), ("time_uncertainty", "s"))
_GNSS_LLA = (
    *_GNSS_HEAD,
    *_LLA,
    *_VEL_NED,
    *((f"pos_uncertainty_{a}", "m") for a in "ned"),
    *_GNSS_TAIL,
)
_GNSS_ECEF = (
    *_GNSS_HEAD,
    *_POS_ECEF,
    *_VEL_ECEF,
    *((f"pos_uncertainty_ecef_{a}", "m") for a in "xyz"),
    *_GNSS_TAIL,
)
_INS_HEAD = (("gps_tow", "s"), ("gps_week", "1"), ("ins_status", "1"))
_INS_TAIL = (("att_uncertainty", "deg"), ("pos_uncertainty", "m"), ("vel_uncertainty", "m/s"))

#: The fields of each ASCII message, in order, as ``(name, unit)``: the sensor's
#: own units (angles in degrees, the body angular rate in rad/s, the quaternion
#: scalar last, GPS time of week in s), ``""`` where no source states one. ``YBA``'s
#: linear (gravity removed) acceleration is in body axes, ``YIA``'s in NED; ``IMU``
#: holds the uncompensated measurements; ``G2S``/``G2E`` are the VN-300's second GNSS
#: receiver, with the columns of ``GPS``/``GPE``. Field order and units from
#: docs/VECTORNAV_PROTOCOL.md section 2.
FIELDS: dict[str, tuple[tuple[str, str], ...]] = {
    "YPR": _YPR,
    "QTN": _QUAT,
    "QMR": _QUAT + _MAG + _ACCEL + _GYRO,
    "YMR": _YPR + _MAG + _ACCEL + _GYRO,
    "MAR": _MAG + _ACCEL + _GYRO,
    "YBA": _YPR + tuple((f"lin_accel_{a}", "m/s^2") for a in "xyz") + _GYRO,
    "YIA": _YPR + tuple((f"lin_accel_{a}", "m/s^2") for a in "ned") + _GYRO,
    "MAG": _MAG,
    "ACC": _ACCEL,
    "GYR": _GYRO,
    "IMU": (
        *((f"uncomp_mag_{a}", "Gauss") for a in "xyz"),
        *((f"uncomp_accel_{a}", "m/s^2") for a in "xyz"),
        *((f"uncomp_rate_{a}", "rad/s") for a in "xyz"),
        ("temperature", "degC"),
        ("pressure", "kPa"),
    ),
    "DTV": (
        ("delta_time", "s"),
        *((f"dtheta_{a}", "deg") for a in "xyz"),
        *((f"dvel_{a}", "m/s") for a in "xyz"),
    ),
    "GPS": _GNSS_LLA,
    "GPE": _GNSS_ECEF,
    "G2S": _GNSS_LLA,
    "G2E": _GNSS_ECEF,
    "INS": _INS_HEAD + _YPR + _LLA + _VEL_NED + _INS_TAIL,
    "INE": _INS_HEAD + _YPR + _POS_ECEF + _VEL_ECEF + _INS_TAIL,
    "ISL": _YPR + _LLA + _VEL_NED + _ACCEL + _GYRO,
    "ISE": _YPR + _POS_ECEF + _VEL_ECEF + _ACCEL + _GYRO,
    "HVE": (("heave", ""), ("heave_rate", ""), ("delayed_heave", "")),
}
# The C core's table of messages, (header, number of values, register, bits of the
# fields printed as integers, bits of those in hex): register reads ($VNRRG,<id>) that
# carry the same content as an async message, and the columns that are integers.
_REGISTERS = {register: header for header, _, register, _, _ in _ext.ASCII_MESSAGES if register}
_INTEGER_BITS = {header: (ints, hexes) for header, _, _, ints, hexes in _ext.ASCII_MESSAGES}
#: The trailers of register 30 an async message may carry, each ``(column, unit)``:
#: the ``,S`` status word and the ``,T`` count or time (register 30 says which).
TRAILERS: tuple[tuple[str, str], ...] = tuple(zip(_ext.ASCII_TRAILERS, ("1", ""), strict=True))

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
# the cells after the row index of the side rows of trailers (8-byte floats)
_TRAILER_CELLS = [(name, np.float64) for name in _ext.ASCII_TRAILERS]


@dataclass(frozen=True)
class Log:
    """The records of a VectorNav log, by message kind, and what was rejected.

    Attributes
    ----------
    messages : dict of str to numpy structured array
        One array per message kind: ``"YMR"`` for ``$VNYMR`` lines, ``"RRG15"`` for
        reads of register 15, ... (fields as in `FIELDS`, the integer ones as int64,
        then the `TRAILERS` ``serial_status`` and ``serial_count`` when some record of
        the kind carried them, NaN in those that did not); ``"ERR"`` for the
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
        from 1). These kind names are the ones `iter_messages`, ``quatnav info``,
        ``quatnav convert --message`` and `quatnav.dask.convert_logs` use.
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

    def time(self, kind: str) -> RecordTime:
        """The time of each record of ``kind`` and the field it comes from (`record_time`).

        Examples
        --------
        >>> import quatnav.vn as vn
        >>> packets = [vn.format_binary({"common.time_startup": 5_000_000 * k}) for k in range(5)]
        >>> log = vn.read(b"".join(packets))
        >>> (kind,) = log.messages
        >>> t = log.time(kind)
        >>> t.source, t.column, t.values.dtype, t.rate, t.span
        ('time_startup', 'time_startup_ns', dtype('int64'), 200.0, (0, 20000000))
        """
        return record_time(self.messages[kind], self.fields[kind])

    def columns(self, kind: str, units: bool = True) -> dict[str, np.ndarray]:
        """Every column of ``kind``: ``line``, ``offset``, then its fields in order, named
        with their units (`column_name`: ``yaw_deg``, ``rate_x_rad_s``, ``time_startup_ns``)
        or, with ``units=False``, as in `messages` (``yaw``). Integer fields stay integers.

        Examples
        --------
        >>> import quatnav.vn as vn
        >>> log = vn.read(vn.format_ascii("YPR", [10.0, -2.5, 0.25]).encode())
        >>> list(log.columns("YPR"))
        ['line', 'offset', 'yaw_deg', 'pitch_deg', 'roll_deg']
        """
        records = self.messages[kind]
        cols = {"line": records["line"], "offset": records["offset"]}
        for name, unit in self.fields[kind]:
            cols[column_name(name, unit) if units else name] = records[name]
        return cols

    def to_pandas(self, kind: str, units: bool = True) -> Any:
        """The records of one kind as a pandas DataFrame (pandas is optional): the
        `columns` of ``kind``, names with their units unless ``units=False``.

        Examples
        --------
        >>> import quatnav.vn as vn
        >>> log = vn.read(vn.format_ascii("YPR", [10.0, -2.5, 0.25]).encode())
        >>> log.to_pandas("YPR")
           line  offset  yaw_deg  pitch_deg  roll_deg
        0     1       0     10.0       -2.5      0.25
        """
        import pandas as pd

        return pd.DataFrame(self.columns(kind, units))

    def report(self) -> str:
        """One line per message kind and per rejection reason, for people."""
        lines = [f"{name}: {len(a)} records" for name, a in sorted(self.messages.items())]
        return "\n".join([*lines, *self.rejections()])

    def rejections(self) -> list[str]:
        """One line per rejection reason: runs, bytes and the first run's place."""
        return _rejection_lines(_rejected_by_reason(self.rejected))


# per rejection reason: runs, bytes, the first run's offset and line
_Rejections = dict[str, list[int]]


def _rejected_by_reason(rejected: np.ndarray, into: _Rejections | None = None) -> _Rejections:
    """The rejected runs counted by reason, added to ``into`` (runs of a later batch)."""
    into = {} if into is None else into
    for reason in sorted(set(rejected["reason"])):
        runs = rejected[rejected["reason"] == reason]
        seen = into.setdefault(str(reason), [0, 0, int(runs[0]["offset"]), int(runs[0]["line"])])
        seen[0] += len(runs)
        seen[1] += int(runs["length"].sum())
    return into


def _rejection_lines(by_reason: _Rejections) -> list[str]:
    return [
        f"rejected ({reason}): {runs} runs, {length} bytes; first at byte {offset}, line {line}"
        for reason, (runs, length, offset, line) in sorted(by_reason.items())
    ]


def _median(values: np.ndarray, counts: np.ndarray) -> float | None:
    """`numpy.median` of the sorted distinct ``values`` each repeated ``counts`` times:
    the middle one, or the mean of the two middle ones."""
    n = int(counts.sum())
    if n == 0:
        return None
    ends = np.cumsum(counts)
    middle = values[np.searchsorted(ends, [(n - 1) // 2, n // 2], side="right")]
    return float(np.mean(middle[: 2 - n % 2]))


class Summary:
    """What ``quatnav info`` says of a log, gathered batch by batch (`read_batches`):
    per kind its records, columns and `TimeSummary`, and the rejected runs by reason.

    Memory holds, per kind, each distinct interval between consecutive times and how
    often it occurs (a steady sensor has a few), so that the median interval, and the
    sample rate, are exactly those of the whole log (`RecordTime.interval`) in memory
    bounded by the distinct intervals, not by the records.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> packets = [vn.format_binary({"common.time_startup": 5_000_000 * k}) for k in range(5)]
    >>> summary = vn.Summary()
    >>> for batch in vn.read_batches(b"".join(packets), batch_bytes=30):
    ...     summary.add(batch)
    >>> (kind,) = summary.counts
    >>> summary.counts[kind], summary.time(kind).rate, summary.time(kind).span
    (5, 200.0, (0, 20000000))
    """

    def __init__(self) -> None:
        self.size = 0  #: bytes read
        self.counts: dict[str, int] = {}  #: records by kind
        self.fields: dict[str, tuple[tuple[str, str], ...]] = {}  #: as `Log.fields`
        self._by_reason: _Rejections = {}
        self._clocks: dict[str, tuple[str | None, str]] = {}  # source and unit by kind
        # by kind: the first and the last finite time, and the distinct intervals between
        # consecutive ones with their counts
        self._times: dict[str, tuple[Any, Any, np.ndarray, np.ndarray]] = {}

    def add(self, batch: Log) -> None:
        """Count a batch in."""
        self.size = batch.size
        _rejected_by_reason(batch.rejected, self._by_reason)
        for kind, records in batch.messages.items():
            self.counts[kind] = self.counts.get(kind, 0) + len(records)
            self.fields[kind] = _merged_fields(self.fields.get(kind, ()), batch.fields[kind])
            time = record_time(records, batch.fields[kind])
            if time.source is not None or kind not in self._clocks:
                self._clocks[kind] = (time.source, time.unit)
            if time.values is None:
                continue
            t = time.values
            t = t[np.isfinite(t)] if t.dtype.kind == "f" else t
            if not len(t):
                continue
            if kind not in self._times:
                self._times[kind] = (t[0], None, np.empty(0, t.dtype), np.empty(0, np.int64))
            first, last, values, counts = self._times[kind]
            new, new_counts = np.unique(
                np.diff(t if last is None else np.concatenate([[last], t])), return_counts=True
            )
            values, at = np.unique(np.concatenate([values, new]), return_inverse=True)
            merged = np.zeros(len(values), np.int64)
            np.add.at(merged, at, np.concatenate([counts, new_counts]))
            self._times[kind] = (first, t[-1], values, merged)

    def time(self, kind: str) -> TimeSummary:
        """The time of ``kind``'s records so far."""
        source, unit = self._clocks[kind]
        if kind not in self._times:
            return TimeSummary(source, unit, None, None)
        first, last, values, counts = self._times[kind]
        return TimeSummary(source, unit, (first.item(), last.item()), _median(values, counts))

    def rejections(self) -> list[str]:
        """As `Log.rejections`, of the whole log so far."""
        return _rejection_lines(self._by_reason)


# a kind's records and their columns with units, as `Log` holds them
_Kind = tuple[np.ndarray, tuple[tuple[str, str], ...]]


def _integers(name: str, hex: bool = False) -> set[int]:
    """The indices of the fields of a message that the sensor prints as integers (or, with
    ``hex``, in hex)."""
    bits = _INTEGER_BITS[name][hex]
    return {k for k in range(len(FIELDS[name])) if bits >> k & 1}


def _structured(name: str, rows: np.ndarray, trailers: np.ndarray | None = None) -> _Kind:
    """The rows of one ASCII message kind (values, offset, line) as a structured array:
    integer fields as int64, then the trailers when some record carried them, from the
    side rows ``trailers`` (row index, status, count; NaN where a record lacked one)."""
    fields = FIELDS[name]
    raw = rows.view([(f, np.float64) for f, _ in fields] + _TAIL)
    integers = {fields[k][0] for k in _integers(name)}
    if not integers and trailers is None:
        return raw, fields
    side = None if trailers is None else trailers.view([("row", np.float64), *_TRAILER_CELLS])
    kept = [t for t in TRAILERS if side is not None and not np.isnan(side[t[0]]).all()]
    columns = [*fields, *kept]
    out = np.empty(
        len(raw),
        [(c, np.int64 if c in integers else np.float64) for c, _ in columns] + _TAIL,
    )
    for c in raw.dtype.names:
        out[c] = raw[c]
    if side is not None:
        at = side["row"].astype(np.intp)
        for c, _ in kept:
            out[c] = np.nan
            out[c][at] = side[c]
    return out, tuple(columns)


def _kind(header: str, register: int) -> str:
    """The kind of an ASCII record: its header ("YMR", "ERR"), or for a register
    response the reply and register ("RRG15" for a read of register 15, "WRG6")."""
    if header in _REPLIES:
        return f"{header}{register}"
    return header if register == 0 else f"RRG{register}"


def _meaning(code: int) -> str:
    return ERROR_CODES.get(code, "not a listed error code")


_ERROR_FIELDS = (("code", "1"), ("meaning", "text"))


def _errors(rows: np.ndarray) -> _Kind:
    """The rows of ``$VNERR`` replies (code, offset, line) with each code's meaning."""
    raw = rows.view([("code", np.float64), *_TAIL])
    width = max(len(m) for m in (*ERROR_CODES.values(), _meaning(-1)))
    out = np.empty(len(raw), [("code", np.int64), ("meaning", f"U{width}"), *_TAIL])
    out["code"] = raw["code"]
    out["meaning"] = [_meaning(int(c)) for c in raw["code"]]
    for name, _ in _TAIL:
        out[name] = raw[name]
    return out, _ERROR_FIELDS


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


def _chunks(
    source: str | os.PathLike[str] | IO[bytes] | bytes, size: int | None = None
) -> Iterator[tuple[Any, int | None]]:
    """The input in chunks of ``size`` bytes (default `_CHUNK`), each with the total size
    when it is known."""
    size = size or _CHUNK
    if isinstance(source, bytes | bytearray | memoryview):
        data = memoryview(source).cast("B")
        for start in range(0, len(data), size):
            yield data[start : start + size], len(data)
        return
    if hasattr(source, "read"):
        while chunk := source.read(size):
            yield chunk, None
        return
    with open(source, "rb") as f:
        total = os.fstat(f.fileno()).st_size
        # one buffer read into again and again: a fresh chunk each time would be
        # new memory, whose first touch costs about as much as parsing it
        buf = memoryview(bytearray(size))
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
        read in chunks of 8 MB, so memory holds the records, not the whole file: for
        a log whose records do not fit in memory (their arrays take about as many bytes
        as the log's text), or to begin on the first records before the last are
        read, use `read_batches`, which gives the same records batch by batch.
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
    return _log(reader.finish(), size)


def read_batches(
    source: str | os.PathLike[str] | IO[bytes] | bytes,
    allow_no_checksum: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
    threads: int | None = None,
    batch_bytes: int | None = None,
) -> Iterator[Log]:
    """Read a log of any size in batches of whole records, in bounded memory.

    The parser goes on from batch to batch: a record cut by the end of a piece of input
    is in the batch where it ends, and offsets, line numbers and rejected runs are those
    of the whole input. Together the batches hold exactly the records and rejected runs
    of `read`, in the same order.

    Parameters
    ----------
    source, allow_no_checksum, progress, threads
        As for `read`.
    batch_bytes : int, optional
        Bytes of input parsed per batch, 8 MB by default (a batch holds the records that
        end in them).

    Yields
    ------
    Log
        The records of one batch by kind (a kind seen in an earlier batch may have none
        in this one, and the ``serial_status`` and ``serial_count`` columns are those the
        batch's own records carried) and its rejected runs; ``size`` is the bytes read so
        far.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> data = "".join(vn.format_ascii("YPR", [k, 0.0, 0.0]) for k in range(5)).encode()
    >>> batches = list(vn.read_batches(data, batch_bytes=40))
    >>> [b.messages["YPR"]["line"].tolist() for b in batches]
    [[1], [2], [3], [4], [], [5]]
    """
    if batch_bytes is not None and batch_bytes < 1:
        raise ValueError("batch_bytes must be at least 1")
    reader = _ext.VnReader(allow_no_checksum, get_num_threads() if threads is None else threads)
    size = 0
    for chunk, total in _chunks(source, batch_bytes):
        reader.feed(chunk)
        size += len(chunk)
        if progress is not None:
            progress(size, total)
        yield _log(reader.take(), size)
    yield _log(reader.finish(), size)


def _log(parsed: dict[Any, Any], size: int) -> Log:
    """The `Log` of the extension's rows by kind."""
    raw_rejected = parsed.pop("rejected").view(_REJECTED_ROW)
    raw_binary = parsed.pop("binary")
    raw_trailers = parsed.pop("trailers")
    kinds: dict[str, _Kind] = {}
    for (header, register), rows in parsed.items():
        if header == "ERR":
            kinds[header] = _errors(rows)
        elif header in _REPLIES:
            kinds[_kind(header, register)] = _register_rows(rows)
        else:
            trailers = raw_trailers.get((header, register))
            kinds[_kind(header, register)] = _structured(header, rows, trailers)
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


# printf formats of the columns, as the published sentences print them (the vectors of
# docs/VECTORNAV_PROTOCOL.md section 2.2: A1 attitude, A2 quaternion, A8 magnetic and
# rate, A3 acceleration, A12 and A14 INS, A16 GNSS, A17 delta theta); the columns no
# published sentence shows fall back to their unit's format (our choice)
_UNIT_FORMATS = {
    "deg": "{:+08.3f}",
    "1": "{:+09.6f}",
    "Gauss": "{:+08.4f}",
    "m/s^2": "{:+07.3f}",
    "rad/s": "{:+010.6f}",
    "s": "{:+09.6f}",
    "m": "{:+012.3f}",
    "m/s": "{:+08.3f}",
    "degC": "{:+07.3f}",
    "kPa": "{:+08.3f}",
    "": "{:+08.3f}",
}
_FORMATS = {
    "gps_tow": "{:013.6f}",
    "gps_week": "{:04d}",
    "fix": "{:d}",
    "num_sats": "{:02d}",
    "latitude": "{:+012.8f}",
    "longitude": "{:+013.8f}",
    "altitude": "{:+010.3f}",
    **{f"pos_uncertainty_{a}": "{:+08.3f}" for a in "ned"},
    "att_uncertainty": "{:04.1f}",
    "pos_uncertainty": "{:04.1f}",
    "vel_uncertainty": "{:04.2f}",
    "time_uncertainty": "{:.2E}",
}
# the GNSS solutions print their speed accuracy as the velocities (A16)
_GNSS_FORMATS = {**_FORMATS, "vel_uncertainty": "{:+08.3f}"}


def format_ascii(
    message: str,
    values: Any,
    checksum: str | None = "xor",
    serial_status: int | None = None,
    serial_count: int | None = None,
) -> str:
    """One VectorNav ASCII message, with its checksum and line end.

    Parameters
    ----------
    message : str
        A key of `FIELDS` (``"YMR"``), or ``"RRG<id>"`` for a read of a register whose
        content is one of them (``"RRG8"`` YPR, ``"RRG63"`` INS, ...); ``"ERR"`` for an
        error reply (one value, the code, printed in hex); ``"RRG<id>"`` of any other
        register or ``"WRG<id>"`` for a register's read or write reply (any number of
        values, printed as decimal numbers).
    values : sequence of float
        The message's fields, in the order and units of `FIELDS`; the integer fields
        (``gps_week``, ``ins_status``, ``fix``, ``num_sats``) as integers.
    checksum : {"xor", "crc", None}, default "xor"
        The 8-bit XOR (``*HH``), the CRC-16 (``*HHHH``) or none (``*XX``).
    serial_status, serial_count : int, optional
        The trailers of register 30 after a message's fields: ``,S`` and the status
        word in 4 hex digits, ``,T`` and the count or time in decimal (status first).

    Returns
    -------
    str
        ``$VN...*HH\\r\\n``, each field printed at the sensor's width where a published
        sentence shows it.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> vn.format_ascii("YPR", [10.071, 0.278, -2.026])
    '$VNYPR,+010.071,+000.278,-002.026*60\\r\\n'
    >>> vn.format_ascii("YPR", [10.071, 0.278, -2.026], serial_count=1162704)
    '$VNYPR,+010.071,+000.278,-002.026,T1162704*2F\\r\\n'
    """
    if message == "ERR":
        (code,) = values
        return _sentence(f"VNERR,{int(code):02X}", checksum)
    if message[:3] in _REPLIES and message[3:].isdigit():
        register = int(message[3:])
        if not 0 <= register <= 255:
            raise ValueError(f"register {register} is not 0 to 255")
        if message[:3] == "RRG" and register in _REGISTERS:
            header, kind = f"VNRRG,{register:02d}", _REGISTERS[register]
        else:
            parts = [f"{float(v):.10g}" for v in values]
            return _sentence(",".join([f"VN{message[:3]}", f"{register:02d}", *parts]), checksum)
    elif message in FIELDS:
        header, kind = f"VN{message}", message
    else:
        raise ValueError(f"unknown message {message!r}; one of {sorted(FIELDS)}")
    fields = FIELDS[kind]
    vals = list(values)
    if len(vals) != len(fields):
        raise ValueError(f"{message} has {len(fields)} fields, got {len(vals)} values")
    formats = _GNSS_FORMATS if kind in ("GPS", "GPE", "G2S", "G2E") else _FORMATS
    integers, hexes = _integers(kind), _integers(kind, hex=True)
    parts = []
    for k, ((name, unit), v) in enumerate(zip(fields, vals, strict=True)):
        form = "{:04X}" if k in hexes else formats.get(name, _UNIT_FORMATS[unit])  # A12
        parts.append(form.format(_integer(name, v, False) if k in integers else v))
    if serial_status is not None:
        status = _integer("serial_status", serial_status, False)
        if status > 0xFFFF:
            raise ValueError(f"serial_status is 4 hex digits, not {serial_status!r}")
        parts.append(f"S{status:04X}")
    if serial_count is not None:
        parts.append(f"T{_integer('serial_count', serial_count, False)}")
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
    # field -> value in the sensor's units, and the trailers it carried (empty when rejected)
    values: dict[str, Any]
    offset: int  # byte offset in the stream
    line: int  # line number, from 1
    length: int = 0  # bytes (rejected runs)
    # (column, unit) of each value, as `Log.fields` names them for the kind (empty when rejected)
    fields: tuple[tuple[str, str], ...] = ()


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
        _, header, register, values, offset, line, trailers = event
        if header == "ERR":
            code = int(values[0])
            named = {"code": code, "meaning": _meaning(code)}
            return Record(kind, header, named, offset, line, 0, _ERROR_FIELDS)
        if header in _REPLIES:
            named = {"count": len(values), **{f"value{k + 1}": v for k, v in enumerate(values)}}
            units = (("count", "1"), *((f, "") for f in list(named)[1:]))
        else:
            integers = _integers(header)
            named = {
                f: int(v) if k in integers else v
                for k, ((f, _), v) in enumerate(zip(FIELDS[header], values, strict=True))
            }
            units = FIELDS[header]
            for (column, unit), v in zip(TRAILERS, trailers, strict=True):
                if v == v:  # NaN: the record did not carry it
                    named[column] = int(v)
                    units += ((column, unit),)
        return Record(kind, _kind(header, register), named, offset, line, 0, units)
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
        return Record(kind, name, values, offset, line, len(packet), log.fields[name])
    _, reason, offset, length, line = event
    return Record(kind, REASONS.get(reason, f"code {reason}"), {}, offset, line, length)


# ---- time of records, and columns named with their units ----

# ns in a GPS week
_WEEK_NS = 7 * 86_400 * 10**9
# units that a column name leaves out: counts, status words, unitless values, text, unknown
_NO_SUFFIX = ("1", "", "text")


def column_name(name: str, unit: str) -> str:
    """A field's column name with its unit: ``name_unit``, safe in CSV, NPZ and Parquet.

    The unit is appended after ``_`` with ``^`` dropped, ``%`` spelled ``pct`` and every
    other character but letters and digits (``/``) turned into ``_``; counts, status
    words, unitless values and text (unit ``"1"``, ``""``, ``"text"``) keep their name.

    Parameters
    ----------
    name : str
        The field's name, as in `FIELDS` and `BINARY_FIELDS`.
    unit : str
        Its unit, as there.

    Returns
    -------
    str
        The column name.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> [vn.column_name(*f) for f in [("yaw", "deg"), ("accel_x", "m/s^2"), ("qw", "1")]]
    ['yaw_deg', 'accel_x_m_s2', 'qw']
    >>> vn.column_name("rate_x", "rad/s"), vn.column_name("time_startup", "ns")
    ('rate_x_rad_s', 'time_startup_ns')
    """
    if unit in _NO_SUFFIX:
        return name
    spelled = "".join(
        c if c.isascii() and c.isalnum() else "_" for c in unit.replace("^", "").replace("%", "pct")
    )
    return f"{name}_{spelled.strip('_')}"


class RecordTime(NamedTuple):
    """The time of each record of one kind, and where it comes from (`record_time`)."""

    #: the field it comes from: ``"time_startup"``, ``"time_gps"``, ``"gps_week+gps_tow"``,
    #: ``"gps_tow"`` (ns or s), ``"serial_count"``; None when the records carry no time (they keep
    #: their position, ``line`` and ``offset``)
    source: str | None
    #: the unit of `values`: ``"ns"``, ``"s"``, or ``""`` for ``serial_count``, which
    #: register 30 (SerialCount) makes a count or a time
    unit: str
    #: each record's time in `unit`, exactly as decoded (binary times int64 ns), or None
    values: np.ndarray | None
    #: the column ``quatnav convert`` writes it as (``"time_startup_ns"``), or None
    column: str | None

    @property
    def seconds(self) -> np.ndarray | None:
        """`values` in seconds (float64), None without a time or of a unit not known."""
        if self.values is None or self.unit not in ("ns", "s"):
            return None
        return self.values * 1e-9 if self.unit == "ns" else self.values.astype(np.float64)

    @property
    def elapsed(self) -> np.ndarray | None:
        """Seconds since the first record, from exact differences (a GPS time in s since
        1980 would keep only about 0.2 µs); None as for `seconds`."""
        if self.values is None or self.unit not in ("ns", "s") or not len(self.values):
            return None
        since = self.values - self.values[0]
        return since * 1e-9 if self.unit == "ns" else since.astype(np.float64)

    @property
    def interval(self) -> float | None:
        """The median interval between consecutive timed records, in `unit`."""
        if self.values is None:
            return None
        t = self.values[np.isfinite(self.values)] if self.values.dtype.kind == "f" else self.values
        if len(t) < 2:
            return None
        return float(np.median(np.diff(t)))

    @property
    def rate(self) -> float | None:
        """1 / `interval`: in Hz for ns and s, else per unit of `values`; None if not
        positive (no time, one record, or times that do not increase)."""
        return _rate(self.interval, self.unit)

    @property
    def span(self) -> tuple[Any, Any] | None:
        """The first and the last time, in `unit` (integers for ns), or None."""
        if self.values is None:
            return None
        t = self.values[np.isfinite(self.values)] if self.values.dtype.kind == "f" else self.values
        return (t[0].item(), t[-1].item()) if len(t) else None


def _rate(interval: float | None, unit: str) -> float | None:
    """1 / ``interval``: in Hz for ns and s, else per unit; None if not positive."""
    if interval is None or not interval > 0:
        return None
    return (1e9 if unit == "ns" else 1.0) / interval


class TimeSummary(NamedTuple):
    """The time of a kind's records without the records (`Summary.time`): what
    `RecordTime` says of them, from a log read in batches."""

    source: str | None  #: as `RecordTime.source`
    unit: str  #: as `RecordTime.unit`
    span: tuple[Any, Any] | None  #: as `RecordTime.span`
    interval: float | None  #: as `RecordTime.interval`

    @property
    def rate(self) -> float | None:
        """As `RecordTime.rate`."""
        return _rate(self.interval, self.unit)


def _merged_fields(
    seen: tuple[tuple[str, str], ...], batch: tuple[tuple[str, str], ...]
) -> tuple[tuple[str, str], ...]:
    """The columns of a kind over batches: those of either, the trailers last in `TRAILERS`
    order, as `read` gives them for the whole log."""
    merged = [*seen, *(f for f in batch if f not in seen)]
    trailers = [t for t, _ in TRAILERS]

    def place(f: tuple[str, str]) -> int:
        return len(merged) + trailers.index(f[0]) if f[0] in trailers else merged.index(f)

    return tuple(sorted(merged, key=place))


def record_time(records: np.ndarray, fields: tuple[tuple[str, str], ...]) -> RecordTime:
    """The time of each record, from the first field of these that the kind carries.

    1. ``time_startup`` (ns since the sensor started, binary), then ``time_gps`` (ns since
       the GPS epoch, binary), then the Time group's ``gps_week`` and ``gps_tow`` (ns):
       integers, exact (``gps_week * 604800 s + gps_tow``, in ``time_gps_ns``);
    2. ``gps_tow`` alone: the GPS time of week, in ns (binary, without ``gps_week``) or in
       s (ASCII messages such as ``$VNINS``);
    3. ``serial_count``, the ``,T`` trailer of ASCII messages: register 30 (SerialCount)
       sets whether it counts SyncIn or SyncOut events or times them, so its unit is
       ``""`` and its rate is per unit of it (NaN where a record did not print it);
    4. else none: the records keep their position (``line`` and ``offset``).

    Parameters
    ----------
    records : numpy structured array
        The records of one kind, as in `Log.messages`.
    fields : tuple of (str, str)
        Their ``(column, unit)``, as in `Log.fields`.

    Returns
    -------
    RecordTime
        The source field, the unit, the values, the column ``quatnav convert`` writes,
        and from them the sample rate (1 / median interval) and the span (first, last).

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> log = vn.read(vn.format_ascii("YPR", [10.0, -2.5, 0.25]).encode())
    >>> vn.record_time(log.messages["YPR"], log.fields["YPR"])
    RecordTime(source=None, unit='', values=None, column=None)
    """
    units = dict(fields)
    for name in ("time_startup", "time_gps"):
        if units.get(name) == "ns":
            return RecordTime(name, "ns", records[name], column_name(name, "ns"))
    if units.get("gps_tow") == "ns" and "gps_week" in units:
        ns = records["gps_week"].astype(np.int64) * _WEEK_NS + records["gps_tow"]
        return RecordTime("gps_week+gps_tow", "ns", ns, "time_gps_ns")
    if units.get("gps_tow") in ("ns", "s"):
        unit = units["gps_tow"]
        return RecordTime("gps_tow", unit, records["gps_tow"], column_name("gps_tow", unit))
    if "serial_count" in units:
        unit = units["serial_count"]
        return RecordTime("serial_count", unit, records["serial_count"], "serial_count")
    return RecordTime(None, "", None, None)
