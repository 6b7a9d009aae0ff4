"""One VectorNav log into columns: the path that ``quatnav convert`` and
`quatnav.dask.convert_logs` share, so that both write the same columns from the
same formulas.

Kinds are named as `quatnav.vn.read` names them; a binary kind (``"time.0001+imu.000e"``)
can also be asked for by its groups alone (``"time+imu"``) when no other kind of the log
has the same groups. Every table starts with ``line`` and, when the records carry a time
(`quatnav.vn.record_time`), that time in its own unit (``time_startup_ns``, an integer).

A record's own attitude is written as it came: its quaternion, its DCM, its yaw,
pitch and roll. Only what a record lacks is computed, from its quaternion if it
has one, else from its DCM, else from its yaw, pitch and roll.
"""

from __future__ import annotations

import os
import secrets
import stat
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from contextlib import ExitStack
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from . import _attitude, vn

if TYPE_CHECKING:
    from .ros import BagSink

__all__ = [
    "EVERY_FIELD",
    "OUTPUTS",
    "SUFFIXES",
    "LogSummary",
    "Sink",
    "UsageError",
    "at_rate",
    "attitude_of",
    "check_input",
    "check_output",
    "check_records",
    "choose",
    "conform",
    "convert",
    "has_attitude",
    "iter_log",
    "matches",
    "outputs_of",
    "read_log",
    "table",
    "times",
    "write",
]


def _names(field: str) -> tuple[str, ...]:
    """The column names `quatnav.vn.read` gives the binary field ``field``."""
    return tuple(column for column, _unit in vn.BINARY_FIELDS[field])


# the fields that attitude and rate are read from, named as the readers name them
# (ASCII messages use the same names as the binary fields)
QUAT = _names("common.quaternion")
YPR = _names("common.yaw_pitch_roll")
#: The DCM entries ``c00 .. c22``, row by row, of ``v_body = C v_ref``.
DCM = _names("attitude.dcm")
RATE = _names("common.angular_rate")
#: What a conversion can write (``--to`` of ``quatnav convert``).
OUTPUTS = ("ypr", "quat", "dcm", "rate")
#: The output types of a conversion, by suffix.
SUFFIXES = (".csv", ".npz", ".parquet")
#: ``--fields`` of ``quatnav convert``: every decoded field of the kind, named with its unit.
EVERY_FIELD = "all"


class UsageError(ValueError):
    """A problem with the input or the arguments: one line (exit status 2 on the command line)."""


class LogSummary(NamedTuple):
    """What converting one log did.

    ``output`` is None, and the counts are None, when nothing was written; ``error``
    then says why (a missing, empty or unreadable log, no attitude records, an output
    that cannot be written).
    """

    path: str  #: the log
    output: str | None  #: the file written
    message: str | None  #: the message kind converted, as `quatnav.vn.read` names it
    records: int | None  #: rows written
    rejected_runs: int | None  #: runs of bytes the parser rejected (the whole log)
    rejected_bytes: int | None  #: bytes in those runs
    error: str | None = None  #: why nothing was written
    #: ROS 2 outputs (`quatnav.ros`): the topics written and where their stamps come from
    ros: str | None = None


def _own(records: np.ndarray, fields: Sequence[str]) -> np.ndarray | None:
    """The record's own values of ``fields``, stacked on a last axis; None if it lacks one."""
    names = records.dtype.names or ()
    if not all(f in names for f in fields):
        return None
    return np.stack([records[f] for f in fields], axis=-1)


def _own_dcm(records: np.ndarray) -> np.ndarray | None:
    """The record's own DCM as (n, 3, 3), ``C[i, j]`` from ``cij``; None if it has none."""
    C = _own(records, DCM)
    return None if C is None else C.reshape(-1, 3, 3)


def has_attitude(records: np.ndarray) -> bool:
    """Whether records of this kind carry a quaternion, a DCM or yaw, pitch and roll."""
    names = records.dtype.names or ()
    return any(all(f in names for f in fields) for fields in (QUAT, DCM, YPR))


def attitude_of(records: np.ndarray) -> np.ndarray | None:
    """The quaternions [x, y, z, w] of records that carry attitude, else None.

    The record's own quaternion; else that of its DCM (`quatnav.dcm_to_quat`);
    else that of its yaw, pitch and roll in degrees (`quatnav.ypr_to_quat`).
    """
    q = _own(records, QUAT)
    if q is not None:
        return q
    C = _own_dcm(records)
    if C is not None:
        return _attitude.dcm_to_quat(C)
    ypr = _own(records, YPR)
    if ypr is not None:
        return _attitude.ypr_to_quat(ypr, degrees=True)
    return None


def _groups(kind: str) -> str:
    """A binary kind's groups without their field words: ``"time+imu"`` of
    ``"time.0001+imu.000e"`` (an ASCII kind is its own)."""
    return "+".join(part.split(".")[0] for part in kind.split("+"))


def choose(log: vn.Log, message: str | None) -> str:
    """The message kind to convert: the one asked for, else the attitude kind with most
    records (the first in sorted order among equals).

    ``message`` is a kind as `quatnav.vn.read` names it, or a binary kind's groups alone
    (``"time+imu"``) when exactly one kind of the log has them.
    """
    counts = {k: len(a) for k, a in log.messages.items()}
    return _choose(counts, {k for k, a in log.messages.items() if has_attitude(a)}, message)


def _choose(counts: dict[str, int], attitude: set[str], message: str | None) -> str:
    """`choose` from the records of each kind and the kinds that carry attitude."""
    kinds = sorted(counts)
    if message is not None:
        if message in counts:
            return message
        found = [k for k in kinds if matches(k, message)]
        if len(found) == 1:
            return found[0]
        if found:
            raise UsageError(f"{message} is ambiguous: the log has {', '.join(found)}")
        raise UsageError(f"no {message} records (the log has: {', '.join(kinds) or 'none'})")
    with_attitude = [k for k in kinds if k in attitude and counts[k]]
    if not with_attitude:
        listed = ", ".join(f"{k} ({counts[k]} records)" for k in kinds) or "none"
        raise UsageError(
            "no VectorNav records with attitude (a quaternion, DCM or yaw, pitch and roll) "
            f"in the input; the log has: {listed}"
        )
    return max(with_attitude, key=lambda k: counts[k])


def matches(kind: str, message: str) -> bool:
    """Whether a record of ``kind`` is one that ``message`` asks for (`choose`'s rule, for
    a live stream, where the other kinds are not known in advance)."""
    return kind == message or _groups(kind) == message


def outputs_of(requested: Sequence[str], fields: str | None = None) -> list[str]:
    """The requested outputs, checked against `OUTPUTS` (none only beside ``fields``)."""
    outputs = [o.strip() for o in requested if o.strip()]
    if fields is not None and fields != EVERY_FIELD:
        raise UsageError(
            f"--fields takes {EVERY_FIELD!r} (every field of the kind), not {fields!r}"
        )
    if (not outputs and fields is None) or any(o not in OUTPUTS for o in outputs):
        raise UsageError(f"outputs are a list of {', '.join(OUTPUTS)}, not {list(requested)}")
    return outputs


def table(
    records: np.ndarray,
    outputs: Sequence[str],
    degrees: bool,
    fields: tuple[tuple[str, str], ...] = (),
    every_field: bool = False,
) -> dict[str, np.ndarray]:
    """Columns for the requested outputs, named with their units.

    Parameters
    ----------
    records : numpy structured array
        Records of one kind, as `quatnav.vn.read` gives them (with ``line`` and ``offset``).
    outputs : sequence of {"ypr", "quat", "dcm", "rate"}
        The column groups, in the order written (may be empty with ``every_field``).
    degrees : bool
        Yaw, pitch and roll in degrees (``yaw_deg``, ...), else radians (``yaw_rad``).
    fields : tuple of (str, str)
        The records' ``(column, unit)``, as `quatnav.vn.Log.fields` (their time is
        found from them).
    every_field : bool, default False
        Also ``offset`` and every field, named by `quatnav.vn.column_name`
        (``yaw_deg``, ``mag_x_Gauss``), before the outputs; an output column that a
        field already is (``yaw_deg``, ``qx``) is written once.

    Returns
    -------
    dict of str to ndarray
        ``line``; with ``every_field`` ``offset``; the record's time column when it has
        a time (`quatnav.vn.RecordTime.column`: ``time_startup_ns`` as int64, ...); with
        ``every_field`` every field; then per output: ``yaw_deg, pitch_deg, roll_deg``;
        ``qx, qy, qz, qw`` (scalar last); ``c00 .. c22`` (row by row, ``v_body = C v_ref``);
        ``rate_x_rad_s, rate_y_rad_s, rate_z_rad_s``.

    Notes
    -----
    Each output is the record's own values when it carries them, exactly (yaw,
    pitch and roll as printed, converted to radians only with ``degrees=False``).
    What it lacks is computed from its quaternion if it has one, else from its DCM,
    else from its yaw, pitch and roll: the sensor's quaternion and DCM hold its
    attitude to float32 (about 1e-7), finer than the ASCII angles' 0.001 degrees.
    """
    cols: dict[str, np.ndarray] = {"line": records["line"]}
    if every_field:
        cols["offset"] = records["offset"]
    time = vn.record_time(records, fields)
    if time.column is not None and time.values is not None:
        cols[time.column] = time.values
    if every_field:
        for name, unit in fields:
            cols.setdefault(vn.column_name(name, unit), records[name])
    if outputs:
        cols.update({k: v for k, v in _outputs(records, outputs, degrees).items() if k not in cols})
    return cols


def times(time: vn.RecordTime, n: int, rate: float) -> tuple[np.ndarray, str]:
    """The seconds that ``n`` records are drawn at, and their axis label: since the
    first record when every record has a time (`quatnav.vn.RecordTime.elapsed`), else
    their positions at ``rate`` Hz."""
    elapsed = time.elapsed
    if elapsed is not None and bool(np.isfinite(elapsed).all()):
        return elapsed, f"time [s] from {time.source}"
    return at_rate(n, rate)


def at_rate(n: int, rate: float) -> tuple[np.ndarray, str]:
    """The seconds of ``n`` samples at ``rate`` Hz from 0, and their axis label."""
    return np.arange(n) / rate, f"time [s] at {rate:g} Hz"


def _outputs(records: np.ndarray, outputs: Sequence[str], degrees: bool) -> dict[str, np.ndarray]:
    """The attitude and rate columns of `table`."""
    q = attitude_of(records)
    if q is None:
        raise UsageError("these records carry no attitude")
    own_q, own_C, own_ypr = _own(records, QUAT), _own_dcm(records), _own(records, YPR)
    unit = "deg" if degrees else "rad"
    names = records.dtype.names or ()
    cols: dict[str, np.ndarray] = {}
    for name in outputs:
        if name == "ypr":
            if own_ypr is not None:  # as printed, not round-tripped
                ypr = own_ypr if degrees else np.radians(own_ypr)
            elif own_q is None and own_C is not None:
                ypr = _attitude.dcm_to_ypr(own_C, degrees=degrees)
            else:
                ypr = _attitude.quat_to_ypr(q, degrees=degrees)
            for i, a in enumerate(YPR):
                cols[f"{a}_{unit}"] = ypr[:, i]
        elif name == "quat":
            for i, a in enumerate(QUAT):
                cols[a] = q[:, i]
        elif name == "dcm":
            C = own_C if own_C is not None else _attitude.quat_to_dcm(q)
            for k, c in enumerate(DCM):
                cols[c] = C[:, k // 3, k % 3]
        elif name == "rate":
            if not all(f in names for f in RATE):
                raise UsageError("rate: these records carry no angular rate")
            for f in RATE:
                cols[f"{f}_rad_s"] = records[f]
    return cols


def write(cols: dict[str, np.ndarray], out: Path) -> None:
    """Write columns as CSV, NPZ or Parquet, by the suffix of ``out``.

    The file appears complete or not at all (`Sink`).
    """
    with Sink(out) as sink:
        sink.write(cols)
        sink.commit()


# rows of a Parquet row group: batches are gathered, since small groups write slowly
_ROW_GROUP = 1 << 20


class Sink:
    """An output file written table by table, then renamed into place.

    The tables go to a temporary file beside ``out`` (hidden, ``.OUT.*.part.SUFFIX``);
    `commit` renames it to ``out`` (`os.replace`) once it is complete. Leaving the
    ``with`` block without `commit` (an error, Ctrl-C, SIGTERM turned into an exception)
    removes it: ``out`` is then untouched, absent or as it was. CSV is appended table by
    table and Parquet written in row groups of about a million rows (`_ROW_GROUP`), so
    memory holds a table or a row group; NPZ (a zip of whole arrays, which `numpy.savez`
    cannot append to) holds every table until `commit`. The result is that of one table
    of all the rows: CSV and NPZ the same bytes and arrays, Parquet the same columns and
    values.
    """

    def __init__(self, out: Path) -> None:
        self.out = Path(out)
        self.suffix = self.out.suffix.lower()
        if self.suffix not in SUFFIXES:
            raise UsageError(f"unknown output type {self.out.suffix!r}: use .csv, .npz or .parquet")
        if self.suffix == ".parquet":
            try:
                import pandas  # noqa: F401
                import pyarrow.parquet  # noqa: F401
            except ImportError as e:
                raise UsageError(
                    "Parquet output needs pandas and pyarrow (pip install quatnav[io])"
                ) from e
        self.temp: Path | None = None
        self.file: Any = None
        self.parquet: Any = None
        self.held: list[dict[str, np.ndarray]] = []  # NPZ, and a first table of no rows
        self.written = False
        self.pending: list[Any] = []  # Parquet tables not yet in a row group

    def __enter__(self) -> Sink:
        # a new name made as open() makes a file (0666 less the umask), not as mkstemp's
        # private 0600: the output keeps the temporary file's mode
        name = self.out.parent / f".{self.out.name}.{secrets.token_hex(8)}.part{self.suffix}"
        try:
            os.close(os.open(name, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
        except OSError as e:
            raise self._cannot(e) from e
        self.temp = name
        return self

    def __exit__(self, *exc: object) -> None:
        self._close()
        if self.temp is not None:
            self.temp.unlink(missing_ok=True)
            self.temp = None

    def _cannot(self, e: OSError) -> UsageError:
        return UsageError(f"cannot write {str(self.out)!r}: {e.strerror or e}")

    def write(self, cols: dict[str, np.ndarray]) -> None:
        """Append a table (the same columns every time)."""
        if self.suffix == ".npz":
            self.held.append(cols)
            return
        if not len(next(iter(cols.values()), ())):
            if not self.written and not self.held:  # its header, if no rows come
                self.held.append(cols)
            return
        try:
            self._append(cols)
        except OSError as e:
            raise self._cannot(e) from e
        self.written = True

    def _append(self, cols: dict[str, np.ndarray]) -> None:
        assert self.temp is not None
        if self.suffix == ".csv":
            if self.file is None:
                self.file = open(self.temp, "w", newline="")
            try:  # pandas writes the shortest digits that read back exactly
                import pandas as pd

                pd.DataFrame(cols).to_csv(self.file, index=False, header=not self.written)
            except ImportError:
                matrix = np.column_stack(list(cols.values()))
                header = ",".join(cols) if not self.written else ""
                np.savetxt(
                    self.file, matrix, delimiter=",", header=header, comments="", fmt="%.17g"
                )
        else:
            import pandas as pd
            import pyarrow as pa
            import pyarrow.parquet as pq

            table = pa.Table.from_pandas(pd.DataFrame(cols), preserve_index=False)
            if self.parquet is None:
                self.parquet = pq.ParquetWriter(self.temp, table.schema)
            self.pending.append(table)
            if sum(len(t) for t in self.pending) >= _ROW_GROUP:
                self._flush()

    def _flush(self) -> None:
        """The pending tables as one row group."""
        import pyarrow as pa

        if self.pending:
            self.parquet.write_table(pa.concat_tables(self.pending))
            self.pending = []

    def _close(self) -> None:
        file, parquet, self.file, self.parquet = self.file, self.parquet, None, None
        if file is not None:
            file.close()
        if parquet is not None:
            parquet.close()

    def commit(self) -> None:
        """Finish the file and rename it to ``out``."""
        assert self.temp is not None
        try:
            if self.suffix == ".npz":
                np.savez(self.temp, **_concatenated(self.held))
            elif not self.written and self.held:
                self._append(self.held[0])
            if self.parquet is not None:
                self._flush()
            self._close()
            os.replace(self.temp, self.out)
        except OSError as e:
            raise self._cannot(e) from e
        self.temp = None


def _concatenated(tables: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """One table of the rows of ``tables``, in order."""
    if len(tables) == 1:
        return tables[0]
    return {c: np.concatenate([t[c] for t in tables]) for c in tables[0]}


def _what(mode: int) -> str | None:
    """What a file that is not a regular file is, for a message; None for a regular file."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return None if stat.S_ISREG(mode) else "not a regular file"


def check_input(path: str | os.PathLike[str]) -> None:
    """Raise a `UsageError` naming why ``path`` is not a log file that can be read.

    A log is a regular, non-empty, readable file. A FIFO or a character device is
    refused rather than read as a stream: a live sensor is read with
    ``quatnav convert --port``, which knows its baud rate and when to stop.

    Examples
    --------
    >>> check_input("/")
    Traceback (most recent call last):
    ...
    quatnav._convert.UsageError: cannot read '/': it is a folder, not a log file
    """
    name = repr(str(path))
    try:
        mode, size = (st := os.stat(path)).st_mode, st.st_size
    except FileNotFoundError:
        broken = os.path.islink(path)
        raise UsageError(
            f"cannot read {name}: "
            + ("a symbolic link to a missing file" if broken else "no such file")
        ) from None
    except NotADirectoryError:
        raise UsageError(f"cannot read {name}: a part of its path is not a folder") from None
    except OSError as e:
        raise UsageError(f"cannot read {name}: {(e.strerror or str(e)).lower()}") from e
    what = _what(mode)
    if what is not None:
        hint = "; a serial port is read with convert --port" if what != "a folder" else ""
        raise UsageError(f"cannot read {name}: it is {what}, not a log file{hint}")
    if size == 0:
        raise UsageError(f"{name} is empty")
    try:
        open(path, "rb").close()
    except OSError as e:
        raise UsageError(f"cannot read {name}: {(e.strerror or str(e)).lower()}") from e


# reasons of bytes that were never a VectorNav message, not a damaged one
_NOT_VECTORNAV = ("garbage", "foreign sentence")


def check_records(log: vn.Log, path: str | os.PathLike[str]) -> None:
    """Raise a `UsageError` when ``log`` (read from ``path``) has no accepted record.

    The message tells a file that holds no VectorNav output at all from one whose
    VectorNav messages were all rejected: then it gives the rejected runs and bytes
    and the commonest reason.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> check_records(vn.read(b"$VNYPR,1,2,3*00\\r\\n" * 3), "bad.log")
    Traceback (most recent call last):
    ...
    quatnav._convert.UsageError: every VectorNav message of 'bad.log' was rejected: \
3 runs, 51 bytes; commonest reason: bad checksum (3 runs)
    """
    if any(len(records) for records in log.messages.values()):
        return
    name = repr(str(path))
    if log.size == 0:
        raise UsageError(f"{name} is empty")
    reasons = Counter(str(r) for r in log.rejected["reason"])
    damaged = Counter({r: n for r, n in reasons.items() if r not in _NOT_VECTORNAV})
    if not damaged:
        raise UsageError(
            f"no VectorNav records in {name}: its {log.size} bytes are "
            + " and ".join(sorted(reasons) or ["unaccounted for"])
        )
    reason, runs = damaged.most_common(1)[0]
    hint = "; --allow-no-checksum accepts them" if reason.startswith("checksum off") else ""
    raise UsageError(
        f"every VectorNav message of {name} was rejected: {len(log.rejected)} runs, "
        f"{int(log.rejected['length'].sum())} bytes; commonest reason: {reason} ({runs} runs)"
        + hint
    )


def check_output(
    path: str | os.PathLike[str],
    suffixes: Sequence[str] | None,
    source: str | os.PathLike[str] | None = None,
) -> None:
    """Raise a `UsageError` naming why a file cannot be written at ``path``.

    Checked before any input is read: the folder exists and can be written in, the
    path is not a folder, an unwritable file or the input ``source``, and its suffix
    is one of ``suffixes`` (any suffix when None).

    Examples
    --------
    >>> check_output("/no/such/folder/out.csv", SUFFIXES)
    Traceback (most recent call last):
    ...
    quatnav._convert.UsageError: cannot write '/no/such/folder/out.csv': \
the folder '/no/such/folder' does not exist
    >>> check_output("out.xlsx", SUFFIXES)
    Traceback (most recent call last):
    ...
    quatnav._convert.UsageError: unknown output type '.xlsx': use .csv, .npz or .parquet
    """
    p = Path(path)
    name = repr(str(path))
    if p.is_dir():
        raise UsageError(f"cannot write {name}: it is a folder")
    if suffixes is not None and p.suffix.lower() not in suffixes:
        known = ", ".join(suffixes[:-1]) + " or " * (len(suffixes) > 1) + suffixes[-1]
        raise UsageError(f"unknown output type {p.suffix or '(none)'!r}: use {known}")
    folder = p.parent
    if not folder.exists():
        raise UsageError(f"cannot write {name}: the folder {str(folder)!r} does not exist")
    if not folder.is_dir():
        raise UsageError(f"cannot write {name}: {str(folder)!r} is not a folder")
    if source is not None and p.exists() and os.path.samefile(p, source):
        raise UsageError(f"cannot write {name}: it is the input")
    if p.exists() and not os.access(p, os.W_OK):
        raise UsageError(f"cannot write {name}: permission denied")
    if not p.exists() and not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"cannot write {name}: permission denied in {str(folder)!r}")


def read_log(
    path: str | os.PathLike[str],
    allow_no_checksum: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
) -> vn.Log:
    """`vn.read` of a file; a file that is no log (`check_input`) or has no accepted
    record (`check_records`) is a `UsageError` that says which."""
    check_input(path)
    try:
        log = vn.read(Path(path), allow_no_checksum=allow_no_checksum, progress=progress)
    except OSError as e:
        raise UsageError(f"cannot read {str(path)!r}: {(e.strerror or str(e)).lower()}") from e
    check_records(log, path)
    return log


def iter_log(
    path: str | os.PathLike[str],
    allow_no_checksum: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
    batch_bytes: int | None = None,
) -> Iterator[vn.Log]:
    """`vn.read_batches` of a file, with `read_log`'s `UsageError` for a file that is no
    log (`check_input`) or has no accepted record (`check_records`, at its end)."""
    check_input(path)
    batches = vn.read_batches(Path(path), allow_no_checksum, progress, batch_bytes=batch_bytes)
    accepted, size, rejected = False, 0, []
    try:
        for batch in batches:
            accepted = accepted or any(len(a) for a in batch.messages.values())
            size = batch.size  # the bytes read so far
            if not accepted:  # what check_records needs if no record ever comes
                rejected.append(batch.rejected)
            yield batch
    except OSError as e:
        raise UsageError(f"cannot read {str(path)!r}: {(e.strerror or str(e)).lower()}") from e
    if not accepted:
        empty = vn.Log({}, {}, np.concatenate(rejected), size)
        check_records(empty, path)


def conform(records: np.ndarray, fields: tuple[tuple[str, str], ...]) -> np.ndarray:
    """A batch's records with the columns of ``fields`` that it lacks (trailers, register
    values a batch's replies did not reach) as NaN, as the whole log holds them."""
    names = records.dtype.names or ()
    if all(f in names for f, _ in fields):
        return records
    dtype = [(f, records.dtype[f] if f in names else np.float64) for f, _ in fields] + [
        (t, records.dtype[t]) for t in ("offset", "line")
    ]
    out = np.empty(len(records), dtype)
    for f, _ in fields:
        out[f] = records[f] if f in names else np.nan
    for t in ("offset", "line"):
        out[t] = records[t]
    return out


class _Part:
    """The table of one kind as it is written: its columns, and whether they still are
    those of the whole log."""

    def __init__(self, sink: Sink | BagSink, fields: tuple[tuple[str, str], ...]) -> None:
        self.sink, self.fields = sink, fields
        self.error: UsageError | None = None


def convert(
    path: str | os.PathLike[str],
    output: str | os.PathLike[str],
    outputs: Sequence[str],
    degrees: bool,
    message: str | None = None,
    allow_no_checksum: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
    fields: str | None = None,
    batch_bytes: int | None = None,
    rate: float | None = None,
) -> LogSummary:
    """Read one log, choose its message kind, write its `table`; raise `UsageError` on failure.

    ``fields="all"`` (`EVERY_FIELD`) writes every field of the kind too, and needs
    ``message``: which kind's fields are wanted is the user's to say.

    An ``output`` ending in ``.mcap``, or in ``/`` (a rosbag2 folder), is written as
    ROS 2 messages instead (`quatnav.ros.BagSink`, `quatnav.ros.imu_arrays`): there
    ``outputs``, ``degrees`` and ``fields`` do not apply, and ``rate`` (Hz) stamps the
    records that carry no time.

    The log is read and written ``batch_bytes`` at a time (`quatnav.vn.read_batches`), in
    one pass: the kind is chosen at the end, so each kind that could be chosen (each with
    attitude, or each that ``message`` names) is written to a temporary file of its own
    and only the chosen one is renamed to ``output`` (`Sink`). The one case read twice: a
    kind whose columns grow in the middle of the log (a trailer first seen there), which
    is written again from the start with the columns of the whole log. The output is the
    same for any ``batch_bytes``, and the same as that of the whole log at once.
    """
    from . import ros

    out = Path(output)
    new_sink: Callable[[], Sink | BagSink]
    if ros.is_ros_output(output):
        if fields is not None or outputs:
            raise UsageError("a ROS 2 output takes no outputs or fields: it writes Imu messages")
        new_sink = partial(ros.BagSink, output, rate)
    else:
        if rate is not None:
            raise UsageError("a sample rate applies to ROS 2 output (.mcap, FOLDER/) only")
        outputs = outputs_of(outputs, fields)
        new_sink = partial(Sink, out)
    new_sink()  # an unknown output type, a missing library: errors before the log is read
    every_field = fields is not None

    def wanted(kind: str, records: np.ndarray) -> bool:
        if message is not None:
            return matches(kind, message)
        return not every_field and has_attitude(records)

    counts: dict[str, int] = {}
    attitude: set[str] = set()
    whole: dict[str, tuple[tuple[str, str], ...]] = {}
    parts: dict[str, _Part] = {}
    rejected_runs = rejected_bytes = 0
    with ExitStack() as stack:
        for batch in iter_log(path, allow_no_checksum, progress, batch_bytes):
            rejected_runs += len(batch.rejected)
            rejected_bytes += int(batch.rejected["length"].sum())
            for kind, records in batch.messages.items():
                counts[kind] = counts.get(kind, 0) + len(records)
                whole[kind] = vn._merged_fields(whole.get(kind, ()), batch.fields[kind])
                if has_attitude(records):
                    attitude.add(kind)
                if not wanted(kind, records):
                    continue
                part = parts.get(kind)
                if part is None:
                    part = parts[kind] = _Part(stack.enter_context(new_sink()), whole[kind])
                if part.error is None and part.fields == whole[kind]:
                    _write_part(part, records, outputs, degrees, every_field)
        if every_field and message is None:
            kinds = ", ".join(sorted(counts)) or "none"
            raise UsageError(f"--fields {fields} needs --message KIND (the log has: {kinds})")
        kind = _choose(counts, attitude, message)
        part = parts[kind]
        if part.fields != whole[kind]:  # columns that grew: the kind again, whole
            part = _Part(stack.enter_context(new_sink()), whole[kind])
            for batch in iter_log(path, allow_no_checksum, None, batch_bytes):
                if kind in batch.messages:
                    _write_part(part, batch.messages[kind], outputs, degrees, every_field)
        if part.error is not None:
            raise part.error
        part.sink.commit()
    return LogSummary(
        path=str(path),
        output=str(output),
        message=kind,
        records=counts[kind],
        rejected_runs=rejected_runs,
        rejected_bytes=rejected_bytes,
        ros=part.sink.summary() if isinstance(part.sink, ros.BagSink) else None,
    )


def _write_part(
    part: _Part, records: np.ndarray, outputs: Sequence[str], degrees: bool, every_field: bool
) -> None:
    """The `table` of a batch's records of the part's kind, appended to it; a table that
    cannot be made (no angular rate for ``rate``) is the part's error, raised only if
    its kind is the one chosen. A ROS 2 bag makes its messages of the records themselves."""
    if not isinstance(part.sink, Sink):
        part.sink.write_records(conform(records, part.fields), part.fields)
        return
    try:
        cols = table(conform(records, part.fields), outputs, degrees, part.fields, every_field)
    except UsageError as e:
        part.error = e
        return
    part.sink.write(cols)
