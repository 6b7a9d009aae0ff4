"""The conversion of records into columns (quatnav._convert): which source each column
comes from, checked bit for bit on logs built with vn.format_binary / vn.format_ascii.

The sensor's quaternion, DCM and yaw/pitch/roll are each rounded on their own (float32
on the wire, 3 or 6 decimals in ASCII), so the columns tell their sources apart.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import quatnav as qn
import quatnav.vn as vn
from quatnav._convert import (
    DCM,
    QUAT,
    YPR,
    Sink,
    UsageError,
    choose,
    conform,
    convert,
    read_log,
    table,
    write,
)

# what a record's own fields are called (the readers' names)
OWN = {"quat": QUAT, "dcm": DCM, "ypr": YPR}


def attitudes(n: int, seed: int) -> np.ndarray:
    """n attitudes as quaternions [x, y, z, w], pitch kept off the gimbal lock."""
    rng = np.random.default_rng(seed)
    ypr = np.column_stack(
        [rng.uniform(-180, 180, n), rng.uniform(-80, 80, n), rng.uniform(-180, 180, n)]
    )
    return qn.ypr_to_quat(ypr, degrees=True)


def binary_log(fields: tuple[str, ...], n: int = 40, seed: int = 1) -> bytes:
    """n binary packets carrying ``fields`` of the same attitudes, each field rounded to
    float32 on its own, as the sensor sends them."""
    values = {
        "common.yaw_pitch_roll": lambda q: qn.quat_to_ypr(q, degrees=True),
        "common.quaternion": lambda q: q,
        "attitude.quaternion": lambda q: q,
        "attitude.dcm": qn.quat_to_dcm,
    }
    packets = []
    for k, q in enumerate(attitudes(n, seed)):
        packet = {"common.time_startup": 1_000_000_000 + 10_000_000 * k}
        packet.update({f: values[f](q) for f in fields})
        packets.append(vn.format_binary(packet))
    return b"".join(packets)


def ascii_log(message: str, n: int = 40, seed: int = 2) -> bytes:
    """n lines of ``message`` (QTN or YPR) printed as the sensor prints them."""
    q = attitudes(n, seed)
    rows = q if message == "QTN" else qn.quat_to_ypr(q, degrees=True)
    return "".join(vn.format_ascii(message, row) for row in rows).encode()


def own(records: np.ndarray, kind: str) -> np.ndarray | None:
    """The record's own values of ``kind`` as float64 (the DCM as (n, 3, 3)), else None."""
    names = records.dtype.names or ()
    if not all(f in names for f in OWN[kind]):
        return None
    v = np.stack([records[f].astype(np.float64) for f in OWN[kind]], axis=-1)
    return v.reshape(-1, 3, 3) if kind == "dcm" else v


def derived(records: np.ndarray, output: str, source: str, degrees: bool) -> np.ndarray:
    """``output`` computed from the record's own ``source`` (the documented formulas)."""
    v = own(records, source)
    if output == "quat":
        return qn.dcm_to_quat(v) if source == "dcm" else qn.ypr_to_quat(v, degrees=True)
    if output == "dcm":  # from yaw/pitch/roll through their quaternion, as for ASCII logs
        q = v if source == "quat" else qn.ypr_to_quat(v, degrees=True)
        return qn.quat_to_dcm(q)
    if source == "quat":
        return qn.quat_to_ypr(v, degrees=degrees)
    return qn.dcm_to_ypr(v, degrees=degrees)


def columns_of(cols: pd.DataFrame, output: str, degrees: bool) -> np.ndarray:
    if output == "ypr":
        unit = "deg" if degrees else "rad"
        return cols[[f"{a}_{unit}" for a in YPR]].to_numpy()
    got = cols[list(OWN[output])].to_numpy()
    return got.reshape(-1, 3, 3) if output == "dcm" else got


def read_back(path: Path) -> pd.DataFrame:
    if path.suffix == ".csv":  # the shortest digits that read back exactly
        return pd.read_csv(path)
    return pd.DataFrame(dict(np.load(path)))


# per record kind, the source of each output: "own" (the record's values) or the field
# it is computed from
CASES: dict[str, tuple[Callable[[], bytes], dict[str, str]]] = {
    "dcm only": (
        lambda: binary_log(("attitude.dcm",)),
        {"ypr": "dcm", "quat": "dcm", "dcm": "own"},
    ),
    "quat and dcm": (
        lambda: binary_log(("attitude.quaternion", "attitude.dcm")),
        {"ypr": "quat", "quat": "own", "dcm": "own"},
    ),
    "ypr and dcm": (
        lambda: binary_log(("common.yaw_pitch_roll", "attitude.dcm")),
        {"ypr": "own", "quat": "dcm", "dcm": "own"},
    ),
    "ypr, quat and dcm": (
        lambda: binary_log(("common.yaw_pitch_roll", "common.quaternion", "attitude.dcm")),
        {"ypr": "own", "quat": "own", "dcm": "own"},
    ),
    "ypr and quat": (
        lambda: binary_log(("common.yaw_pitch_roll", "common.quaternion")),
        {"ypr": "own", "quat": "own", "dcm": "quat"},
    ),
    "binary ypr only": (
        lambda: binary_log(("common.yaw_pitch_roll",)),
        {"ypr": "own", "quat": "ypr", "dcm": "ypr"},
    ),
    "QTN": (lambda: ascii_log("QTN"), {"ypr": "quat", "quat": "own", "dcm": "quat"}),
    "YPR": (lambda: ascii_log("YPR"), {"ypr": "own", "quat": "ypr", "dcm": "ypr"}),
}


@pytest.mark.parametrize("degrees", [True, False], ids=["deg", "rad"])
@pytest.mark.parametrize("suffix", [".csv", ".npz"])
@pytest.mark.parametrize("case", list(CASES))
def test_convert_columns_come_from_the_records_own_attitude_first(
    case: str, suffix: str, degrees: bool, tmp_path: Path
) -> None:
    build, sources = CASES[case]
    log = tmp_path / "log.bin"
    log.write_bytes(build())
    out = tmp_path / f"out{suffix}"
    done = convert(log, out, ["ypr", "quat", "dcm"], degrees=degrees)  # kind chosen: the only one
    records = vn.read(log).messages[done.message]
    got = read_back(out)
    assert len(got) == len(records) == 40
    np.testing.assert_array_equal(got["line"], records["line"])
    for output, source in sources.items():
        column = columns_of(got, output, degrees)
        if source == "own":
            expected = own(records, output)
            if output == "ypr" and not degrees:
                expected = np.radians(expected)
        else:
            expected = derived(records, output, source, degrees)
            # the other sources the record has give other bits: the test tells them apart
            for other in OWN:
                if other not in (source, output) and own(records, other) is not None:
                    assert not np.array_equal(derived(records, output, other, degrees), expected)
        assert column.dtype == np.float64
        np.testing.assert_array_equal(column, expected, err_msg=f"{output} from {source}")
        if source == "own":  # not recomputed from another field
            for other in OWN:
                if other != output and own(records, other) is not None:
                    assert not np.array_equal(column, derived(records, output, other, degrees))


def test_convert_dcm_is_the_sensors_not_one_from_ypr(tmp_path: Path) -> None:
    """Packets with yaw/pitch/roll and the DCM, --to dcm: the packets' DCM, which differs
    from the DCM of their angles by float32 rounding (up to a few 1e-7)."""
    log = tmp_path / "ypr-dcm.bin"
    log.write_bytes(binary_log(("common.yaw_pitch_roll", "attitude.dcm"), n=200, seed=7))
    out = tmp_path / "dcm.npz"
    done = convert(log, out, ["dcm"], degrees=True)
    records = vn.read(log).messages[done.message]
    got = np.load(out)
    assert list(got) == ["line", "time_startup_ns", *DCM]
    assert got["time_startup_ns"].dtype == np.int64
    np.testing.assert_array_equal(
        got["time_startup_ns"], 1_000_000_000 + 10_000_000 * np.arange(200)
    )
    for c in DCM:
        np.testing.assert_array_equal(got[c], records[c])
        assert got[c].tobytes() == records[c].astype(np.float64).tobytes()
    from_ypr = derived(records, "dcm", "ypr", True).reshape(-1, 9)
    written = np.column_stack([got[c] for c in DCM])
    assert 1e-8 < np.max(np.abs(from_ypr - written)) < 1e-5


def test_choose_takes_records_with_only_a_dcm(tmp_path: Path) -> None:
    log = tmp_path / "mixed.log"
    dcm_only = binary_log(("attitude.dcm",), n=30)
    log.write_bytes(dcm_only + ascii_log("YPR", n=20))
    read = read_log(log)
    kind = choose(read, None)  # the attitude kind with most records
    assert len(read.messages[kind]) == 30 and "c00" in read.messages[kind].dtype.names
    log.write_bytes(dcm_only + ascii_log("YPR", n=31))
    assert choose(read_log(log), None) == "YPR"
    log.write_bytes(dcm_only + vn.format_ascii("MAR", [0.0] * 9).encode())
    assert choose(read_log(log), None) == kind


def test_convert_without_attitude_is_refused(tmp_path: Path) -> None:
    log = tmp_path / "rates.bin"
    log.write_bytes(vn.format_binary({"common.angular_rate": [0.1, 0.2, 0.3]}))
    with pytest.raises(UsageError, match="no VectorNav records with attitude"):
        convert(log, tmp_path / "x.csv", ["quat"], degrees=True)


def export_columns(frame: pd.DataFrame, prefix: str, names: list[str]) -> np.ndarray:
    return frame[[f"{prefix}{n}" for n in names]].to_numpy(np.float64)


def test_convert_vn310_export_keeps_the_sensors_dcm(vectornav_dir: Path, tmp_path: Path) -> None:
    """The VN-310's own yaw/pitch/roll, quaternion and DCM (41 GNSS-rate records, roll
    near +90 deg), sent again as binary packets: each column is the sensor's value, and
    what is derived from the sensor's DCM alone agrees with the sensor's own."""
    path = vectornav_dir / "vn310-binary-export" / "dynamicsize-vn310-gnss.csv"
    export = pd.read_csv(path)
    ypr = export_columns(export, "Att::YawPitchRoll::", ["Y [deg]", "P [deg]", "R [deg]"])
    q = export_columns(export, "Att::Quaternion::", list("xyzw"))  # exported w first
    C = export_columns(export, "Att::DCM::", [f"{i}-{j}" for i in range(3) for j in range(3)])
    time = export["Time::TimeStartup [ns]"].to_numpy()
    sent = {"all": ("attitude.yaw_pitch_roll", "attitude.quaternion", "attitude.dcm")}
    sent["dcm"] = ("attitude.dcm",)
    values = {"attitude.yaw_pitch_roll": ypr, "attitude.quaternion": q, "attitude.dcm": C}
    wire = {f: v.astype(np.float32).astype(np.float64) for f, v in values.items()}
    for name, fields in sent.items():
        log = tmp_path / f"{name}.bin"
        log.write_bytes(
            b"".join(
                vn.format_binary(
                    {
                        "common.time_startup": int(time[k]),
                        **{
                            f: values[f][k].reshape(3, 3) if "dcm" in f else values[f][k]
                            for f in fields
                        },
                    }
                )
                for k in range(len(export))
            )
        )
        out = tmp_path / f"{name}.csv"
        assert convert(log, out, ["ypr", "quat", "dcm"], degrees=True).records == 41
        got = read_back(out)
        dcm = got[list(DCM)].to_numpy()
        np.testing.assert_array_equal(dcm, wire["attitude.dcm"])  # the sensor's, exactly
        if name == "all":
            ypr_got = got[[f"{a}_deg" for a in YPR]].to_numpy()
            np.testing.assert_array_equal(ypr_got, wire["attitude.yaw_pitch_roll"])
            np.testing.assert_array_equal(got[list(QUAT)].to_numpy(), wire["attitude.quaternion"])
            from_ypr = qn.quat_to_dcm(qn.ypr_to_quat(wire["attitude.yaw_pitch_roll"], degrees=True))
            assert 1e-7 < np.max(np.abs(from_ypr.reshape(-1, 9) - dcm)) < 1e-6
        else:  # from the sensor's DCM alone: the sensor's own quaternion and angles, nearly
            sensor_q = wire["attitude.quaternion"]
            assert np.max(qn.angle_between(got[list(QUAT)].to_numpy(), sensor_q)) < 2e-7
            ypr_got = got[[f"{a}_deg" for a in YPR]].to_numpy()
            assert np.max(np.abs(ypr_got - wire["attitude.yaw_pitch_roll"])) < 3e-5


def kinds_log(kinds: dict[str, int]) -> vn.Log:
    """A Log with the given kinds (binary ones named by content) and record counts."""
    fields = (("time_startup", "ns"), ("yaw", "deg"), ("pitch", "deg"), ("roll", "deg"))
    dtype = [("time_startup", "i8"), ("yaw", "f8"), ("pitch", "f8"), ("roll", "f8")]
    messages = {}
    for kind, n in kinds.items():
        a = np.zeros(n, [*dtype, ("offset", "i8"), ("line", "i8")])
        a["time_startup"] = 10_000_000 * np.arange(n)
        messages[kind] = a
    rejected = np.empty(0, [("offset", "i8"), ("length", "i8"), ("line", "i8"), ("reason", "U30")])
    return vn.Log(messages, {k: fields for k in kinds}, rejected, 1)


def test_choose_a_kind_by_name_or_groups() -> None:
    log = kinds_log({"time.0001+attitude.0002": 3, "common.0001": 5, "YMR": 4})
    assert choose(log, "YMR") == "YMR"
    assert choose(log, "time.0001+attitude.0002") == "time.0001+attitude.0002"
    assert choose(log, "time+attitude") == "time.0001+attitude.0002"
    assert choose(log, "common") == "common.0001"
    assert choose(log, None) == "common.0001"  # most records
    with pytest.raises(UsageError, match=r"^no time records \(the log has: YMR, common.0001, "):
        choose(log, "time")
    two = kinds_log({"time.0001+attitude.0002": 3, "time.0003+attitude.0002": 3})
    with pytest.raises(UsageError, match=r"time\+attitude is ambiguous: the log has time\.0001"):
        choose(two, "time+attitude")
    assert choose(two, None) == "time.0001+attitude.0002"  # the first in sorted order


def test_table_columns_line_time_fields_then_outputs() -> None:
    log = kinds_log({"time.0001+attitude.0002": 3})
    ((kind, records),) = log.messages.items()
    cols = table(records, ["quat", "ypr"], True, log.fields[kind], every_field=True)
    assert list(cols) == [
        "line", "offset", "time_startup_ns", "yaw_deg", "pitch_deg", "roll_deg",
        "qx", "qy", "qz", "qw",
    ]  # fmt: skip
    assert cols["time_startup_ns"].dtype == np.int64
    np.testing.assert_array_equal(cols["time_startup_ns"], [0, 10_000_000, 20_000_000])
    cols = table(records, ["ypr"], False, log.fields[kind])
    assert list(cols) == ["line", "time_startup_ns", "yaw_rad", "pitch_rad", "roll_rad"]
    assert list(table(records, ["ypr"], True)) == ["line", "yaw_deg", "pitch_deg", "roll_deg"]


def test_convert_every_field_of_a_kind_without_attitude(tmp_path: Path) -> None:
    """--fields all takes any kind: the sensor's errors, with their codes and meanings."""
    log = tmp_path / "err.log"
    log.write_bytes((vn.format_ascii("ERR", [3]) + vn.format_ascii("ERR", [12])).encode())
    out = tmp_path / "err.parquet"
    done = convert(log, out, [], degrees=True, message="ERR", fields="all")
    assert (done.message, done.records) == ("ERR", 2)
    got = pd.read_parquet(out)
    assert list(got.columns) == ["line", "offset", "code", "meaning"]
    assert list(got["code"]) == [3, 12] and got["code"].dtype == np.int64
    assert list(got["meaning"]) == [vn.ERROR_CODES[3], vn.ERROR_CODES[12]]
    with pytest.raises(UsageError, match="these records carry no attitude"):
        convert(log, out, ["ypr"], degrees=True, message="ERR", fields="all")
    with pytest.raises(UsageError, match="outputs are a list"):
        convert(log, out, [], degrees=True, message="ERR")


# --- logs read and converted in batches (vn.read_batches, Sink) ---


def mixed_log() -> bytes:
    """Binary packets, ASCII kinds, a trailer that first appears half-way, register replies
    of growing width and garbage: every way a batch can differ from the whole log."""
    ymr = [0.2, 0.01, 0.45, 0.0, 0.0, -9.81, 0.01, -0.02, 0.03]
    text = "".join(
        vn.format_ascii("YMR", [10.0 * k, 1.0, -1.0, *ymr], serial_count=100 + k if k > 6 else None)
        + vn.format_ascii("RRG5", [115200] if k < 5 else [115200, 1])
        for k in range(12)
    )
    garbage = b"\x00junk\r\n$VNYMR,1,2*00\r\n"
    return binary_log(("common.quaternion",), 10) + garbage + text.encode()


def joined(batches: list[vn.Log], kind: str, fields: tuple[tuple[str, str], ...]) -> np.ndarray:
    return np.concatenate(
        [conform(b.messages[kind], fields) for b in batches if kind in b.messages]
    )


@pytest.mark.parametrize("batch_bytes", [1, 7, 64, 1000, 1 << 20])
def test_batches_hold_the_records_of_read(batch_bytes: int) -> None:
    data = mixed_log()
    whole = vn.read(data)
    batches = list(vn.read_batches(data, batch_bytes=batch_bytes))
    assert batches[-1].size == len(data)
    assert {k for b in batches for k in b.messages} == set(whole.messages)
    for kind, records in whole.messages.items():
        got = joined(batches, kind, whole.fields[kind])
        assert got.dtype == records.dtype and got.tobytes() == records.tobytes()
    rejected = np.concatenate([b.rejected for b in batches])
    assert rejected.tobytes() == whole.rejected.tobytes() and len(rejected) == 2


def test_batches_of_the_shared_captures_hold_the_records_of_read(vectornav_dir: Path) -> None:
    for path in sorted(p for p in vectornav_dir.rglob("*") if p.suffix in (".txt", ".csv")):
        whole = vn.read(path)
        batches = list(vn.read_batches(path, batch_bytes=65_521))
        for kind, records in whole.messages.items():
            assert joined(batches, kind, whole.fields[kind]).tobytes() == records.tobytes(), path
        rejected = np.concatenate([b.rejected for b in batches])
        assert rejected.tobytes() == whole.rejected.tobytes(), path


def whole_conversion(data: bytes, out: Path, outputs: list[str], **kw: object) -> None:
    """What convert wrote before it read in batches: the table of the whole log, at once."""
    log = vn.read(data)
    kind = choose(log, kw.get("message"))  # type: ignore[arg-type]
    every = kw.get("fields") is not None
    write(table(log.messages[kind], outputs, True, log.fields[kind], every_field=every), out)


@pytest.mark.parametrize("suffix", [".csv", ".npz", ".parquet"])
@pytest.mark.parametrize(
    ("outputs", "kw"),
    [
        (["ypr", "quat", "rate"], {}),
        ([], {"message": "YMR", "fields": "all"}),  # serial_count appears half-way
        ([], {"message": "RRG5", "fields": "all"}),  # value2 appears half-way
    ],
)
def test_convert_in_batches_is_the_whole_conversion(
    tmp_path: Path, suffix: str, outputs: list[str], kw: dict[str, str]
) -> None:
    log = tmp_path / "mixed.log"
    log.write_bytes(mixed_log())
    expected = tmp_path / f"whole{suffix}"
    whole_conversion(log.read_bytes(), expected, outputs, **kw)
    for batch_bytes in (5, 333, 1 << 20):
        out = tmp_path / f"batches{suffix}"
        done = convert(log, out, outputs, True, batch_bytes=batch_bytes, **kw)  # type: ignore[arg-type]
        assert done.rejected_runs == 2 and done.records == len(read_back_any(expected))
        if suffix == ".csv":
            assert out.read_bytes() == expected.read_bytes()
        else:
            pd.testing.assert_frame_equal(read_back_any(out), read_back_any(expected))
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["mixed.log", f"whole{suffix}", f"batches{suffix}"]
    )


@pytest.mark.parametrize("suffix", [".csv", ".npz", ".parquet"])
@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_the_output_has_the_mode_of_a_new_file(tmp_path: Path, suffix: str, umask: int) -> None:
    """Not the private 0600 of the temporary file it was written as."""
    log = tmp_path / "mixed.log"
    log.write_bytes(mixed_log())
    before = os.umask(umask)
    try:
        out = tmp_path / f"out{suffix}"
        convert(log, out, ["ypr"], True)
        plain = tmp_path / "plain"
        plain.write_bytes(b"")
    finally:
        os.umask(before)
    assert stat.S_IMODE(out.stat().st_mode) == stat.S_IMODE(plain.stat().st_mode) == 0o666 & ~umask


def read_back_any(path: Path) -> pd.DataFrame:
    return pd.read_parquet(path) if path.suffix == ".parquet" else read_back(path)


@pytest.mark.parametrize("suffix", [".csv", ".npz", ".parquet"])
def test_a_failed_convert_leaves_the_previous_output_and_no_temporary_file(
    tmp_path: Path, suffix: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    log = tmp_path / "mixed.log"
    log.write_bytes(mixed_log())
    out = tmp_path / f"out{suffix}"
    out.write_bytes(b"the previous output")
    calls = []
    real = Sink._append if suffix != ".npz" else np.savez

    def full(*args: object, **kw: object) -> None:
        calls.append(1)
        if len(calls) == 2 or suffix == ".npz":
            raise OSError(28, "No space left on device")
        real(*args, **kw)  # type: ignore[operator]

    if suffix == ".npz":
        monkeypatch.setattr(np, "savez", full)
    else:
        monkeypatch.setattr(Sink, "_append", full)
    with pytest.raises(UsageError, match=r"cannot write .*No space left on device"):
        convert(log, out, ["ypr"], True, batch_bytes=300)
    assert out.read_bytes() == b"the previous output"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mixed.log", f"out{suffix}"]


@pytest.mark.parametrize("n", [1, 2, 3, 40, 41])
def test_summary_median_interval_is_that_of_the_whole_log(n: int) -> None:
    rng = np.random.default_rng(n)
    times = 10**9 + np.cumsum(rng.choice([4_999_000, 5_000_000, 5_000_000, 5_002_000, -7], n))
    data = b"".join(vn.format_binary({"common.time_startup": int(t)}) for t in times)
    whole = vn.read(data)
    (kind,) = whole.messages
    for batch_bytes in (1, 29, 1 << 20):
        summary = vn.Summary()
        for batch in vn.read_batches(data, batch_bytes=batch_bytes):
            summary.add(batch)
        time = summary.time(kind)
        assert time.interval == whole.time(kind).interval and time.rate == whole.time(kind).rate
        assert time.span == whole.time(kind).span and summary.counts[kind] == n


def test_parquet_row_groups_hold_the_whole_conversion(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import pyarrow.parquet as pq

    from quatnav import _convert

    log = tmp_path / "mixed.log"
    log.write_bytes(mixed_log())
    expected = tmp_path / "whole.parquet"
    whole_conversion(log.read_bytes(), expected, ["ypr", "quat"])
    monkeypatch.setattr(_convert, "_ROW_GROUP", 5)
    out = tmp_path / "groups.parquet"
    convert(log, out, ["ypr", "quat"], True, batch_bytes=100)
    meta = pq.ParquetFile(out).metadata
    groups = [meta.row_group(k).num_rows for k in range(meta.num_row_groups)]
    assert len(groups) > 1 and min(groups[:-1]) >= 5 and sum(groups) == 12
    pd.testing.assert_frame_equal(pd.read_parquet(out), pd.read_parquet(expected))
