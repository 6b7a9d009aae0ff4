"""The quatnav command line: info and convert, and its errors (one line, exit 2)."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import capture_sentences, csv_cells, sentence_values
from numpy.lib.recfunctions import structured_to_unstructured

import quatnav as qn
import quatnav._convert
import quatnav.vn as vn
from quatnav import simulate
from quatnav.cli import main


@pytest.fixture
def log_file(tmp_path: Path) -> Path:
    """A small $VNYMR log with a corrupted line in the middle."""
    rng = np.random.default_rng(5)
    ypr = np.column_stack(
        [rng.uniform(-180, 180, 50), rng.uniform(-80, 80, 50), rng.uniform(-180, 180, 50)]
    )
    lines = [
        vn.format_ascii("YMR", [*row, 0.2, 0.01, 0.45, 0.0, 0.0, -9.81, 0.01, -0.02, 0.03])
        for row in np.round(ypr, 3)
    ]
    lines[10] = lines[10].replace(",", ";", 1)
    path = tmp_path / "flight.log"
    path.write_text("".join(lines))
    return path


def test_convert_csv_npz_parquet(log_file: Path, tmp_path: Path) -> None:
    log = vn.read(log_file)
    ymr = log.messages["YMR"]
    q = qn.ypr_to_quat(np.column_stack([ymr["yaw"], ymr["pitch"], ymr["roll"]]), degrees=True)
    for suffix in (".csv", ".npz", ".parquet"):
        out = tmp_path / f"out{suffix}"
        assert (
            main(
                [str(log_file), "-o", str(out), "--to", "ypr,quat,dcm,rate"][:0]
                or ["convert", str(log_file), "-o", str(out), "--to", "ypr,quat,dcm,rate"]
            )
            == 0
        )
        if suffix == ".csv":
            got = pd.read_csv(out)
        elif suffix == ".npz":
            got = pd.DataFrame(dict(np.load(out)))
        else:
            got = pd.read_parquet(out)
        assert len(got) == 49  # one corrupted line rejected
        np.testing.assert_array_equal(got["yaw_deg"], ymr["yaw"])  # the printed values, exactly
        np.testing.assert_array_equal(got[["qx", "qy", "qz", "qw"]].to_numpy(), q)
        np.testing.assert_allclose(got["c01"], qn.quat_to_dcm(q)[:, 0, 1], rtol=0, atol=0)
        np.testing.assert_array_equal(got["rate_z_rad_s"], ymr["rate_z"])


def test_convert_and_plot_packets_with_only_a_dcm(tmp_path: Path) -> None:
    """--to dcm writes the packets' own DCM; the kind is found without --message."""
    t, q, _ = simulate.trajectory(2, 50)
    log = tmp_path / "dcm.bin"
    log.write_bytes(
        b"".join(
            vn.format_binary(
                {"common.time_startup": round(ti * 1e9), "attitude.dcm": qn.quat_to_dcm(qi)}
            )
            for ti, qi in zip(t, q, strict=True)
        )
    )
    (records,) = vn.read(log).messages.values()
    out = tmp_path / "dcm.csv"
    assert main(["convert", str(log), "-o", str(out), "--to", "dcm,quat"]) == 0
    got = pd.read_csv(out)
    dcm = [f"c{i}{j}" for i in range(3) for j in range(3)]
    np.testing.assert_array_equal(got[dcm].to_numpy(), structured_to_unstructured(records[dcm]))
    C = got[dcm].to_numpy().reshape(-1, 3, 3)
    np.testing.assert_array_equal(got[["qx", "qy", "qz", "qw"]].to_numpy(), qn.dcm_to_quat(C))
    png = tmp_path / "dcm.png"
    assert main(["plot", str(log), "-o", str(png)]) == 0 and png.stat().st_size > 10_000


def test_convert_radians(log_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "r.npz"
    assert main(["convert", str(log_file), "-o", str(out), "--radians"]) == 0
    deg = vn.read(log_file).messages["YMR"]["pitch"]
    np.testing.assert_allclose(np.load(out)["pitch_rad"], np.radians(deg), rtol=1e-15)


def test_info(log_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", str(log_file)]) == 0
    out = capsys.readouterr().out
    assert (
        "YMR: 49 records" in out and "rejected (bad checksum): 1 runs" in out and "line 11" in out
    )


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "quatnav.cli", *args], capture_output=True, text=True
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["convert", "does-not-exist.log", "-o", "x.csv"], "no such file"),
        (["info", "does-not-exist.log"], "no such file"),
        (["convert", "{empty}", "-o", "x.csv"], "is empty"),
        (["convert", "{garbage}", "-o", "x.csv"], "no VectorNav records"),
        (["convert", "{log}", "-o", "x.xlsx"], "unknown output type"),
        (["convert", "{log}", "-o", "/nonexistent/dir/x.csv"], "cannot write"),
        (["convert", "{log}", "-o", "x.csv", "--to", "ypr,euler"], "--to takes"),
        (["convert", "{log}", "-o", "x.csv", "--message", "QTN"], "no QTN records"),
    ],
)
def test_errors_are_one_line_and_exit_2(
    args: list[str], message: str, log_file: Path, tmp_path: Path
) -> None:
    (tmp_path / "empty.log").write_bytes(b"")
    (tmp_path / "garbage.log").write_bytes(b"\x00\x01 not a sensor log\n" * 10)
    subst = {
        "{empty}": str(tmp_path / "empty.log"),
        "{garbage}": str(tmp_path / "garbage.log"),
        "{log}": str(log_file),
    }
    args = [
        subst.get(a, a) if a in subst else (str(tmp_path / a) if a.startswith("x.") else a)
        for a in args
    ]
    done = run_cli(*args)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert message in done.stderr


def test_real_capture_converts(vectornav_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "vn100.csv"
    path = vectornav_dir / "vn100-rugged-ymr" / "0513test.txt"
    done = run_cli("convert", str(path), "-o", str(out))
    assert done.returncode == 0, done.stderr
    got = pd.read_csv(out)
    assert len(got) == 3902
    assert "2 rejected runs" in done.stderr


def test_real_capture_in_csv_cells_converts(vectornav_dir: Path, tmp_path: Path) -> None:
    """A spreadsheet/ROS export with each sentence of log.txt in a quoted cell converts,
    every record with its printed values; info counts the cells' text as garbage."""
    sentences = capture_sentences(vectornav_dir / "vn100-rugged-ymr" / "log.txt")
    path = tmp_path / "export.csv"
    path.write_bytes(csv_cells(sentences))
    out = tmp_path / "attitude.csv"
    done = run_cli("convert", str(path), "-o", str(out), "--to", "ypr,quat")
    assert done.returncode == 0, done.stderr
    got = pd.read_csv(out)
    printed = sentence_values(sentences)
    np.testing.assert_array_equal(got[["yaw_deg", "pitch_deg", "roll_deg"]], printed[:, :3])
    np.testing.assert_array_equal(
        got[["qx", "qy", "qz", "qw"]], qn.ypr_to_quat(printed[:, :3], degrees=True)
    )
    assert f"{len(sentences)} YMR records; {len(sentences) + 1} rejected runs" in done.stderr
    info = run_cli("info", str(path))
    assert info.returncode == 0, info.stderr
    assert f"YMR: {len(sentences)} records" in info.stdout
    assert f"rejected (garbage): {len(sentences) + 1} runs" in info.stdout


def test_plot_writes_a_png(log_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "attitude.png"
    assert main(["plot", str(log_file), "-o", str(out), "--rate", "50"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000


def test_simulate_then_convert(tmp_path: Path) -> None:
    log = tmp_path / "sim.log"
    assert (
        main(["simulate", "-o", str(log), "--duration", "2", "--rate", "100", "--message", "QMR"])
        == 0
    )
    out = tmp_path / "sim.npz"
    assert main(["convert", str(log), "-o", str(out), "--to", "quat,rate"]) == 0
    assert len(np.load(out)["qw"]) == 200


def test_simulate_binary_then_info_convert_plot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "sim.bin"
    assert main(["simulate", "-o", str(log), "--duration", "4", "--rate", "50", "--binary"]) == 0
    assert main(["info", str(log)]) == 0
    out = capsys.readouterr().out
    assert (
        "common.0531: 200 records" in out
        and "sample rate 50 Hz from time_startup; span 12.345 .. 16.325 s (3.98 s)" in out
    )
    npz = tmp_path / "sim.npz"
    assert main(["convert", str(log), "-o", str(npz), "--to", "ypr,quat,rate"]) == 0
    got = np.load(npz)
    _, q, _ = simulate.trajectory(4, 50)
    sent = np.column_stack([got[f] for f in ("qx", "qy", "qz", "qw")])
    assert len(got["qw"]) == 200 and np.max(qn.angle_between(sent, q)) < 1e-6
    png = tmp_path / "sim.png"
    assert main(["plot", str(log), "-o", str(png)]) == 0 and png.stat().st_size > 10_000


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_on_a_terminal_only(
    log_file: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Read in chunks (made small here), a log draws a bar that ends at 100% on a
    terminal; the result is the same as without chunks."""
    whole = vn.read(log_file)
    monkeypatch.setattr(vn, "_CHUNK", 1000)
    assert main(["info", str(log_file)]) == 0  # not a terminal: no bar
    assert "%" not in capsys.readouterr().err
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(["info", str(log_file)]) == 0
    bar = term.getvalue()
    assert bar.count("\r") == -(-log_file.stat().st_size // 1000) and "100% of" in bar
    assert bar.endswith("\n")
    chunked = vn.read(log_file)
    assert chunked.messages["YMR"].tobytes() == whole.messages["YMR"].tobytes()
    assert chunked.rejected.tobytes() == whole.rejected.tobytes()


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "-o", "{tmp}/s.log", "--rate", "0"],
        ["simulate", "-o", "{tmp}/s.log", "--message", "XYZ"],
        ["simulate", "-o", "/nonexistent/dir/s.log", "--duration", "1"],
        ["plot", "{log}", "-o", "{tmp}/p.png", "--rate", "-1"],
    ],
)
def test_simulate_and_plot_errors(args: list[str], log_file: Path, tmp_path: Path) -> None:
    args = [a.replace("{tmp}", str(tmp_path)).replace("{log}", str(log_file)) for a in args]
    done = run_cli(*args)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "Traceback" not in done.stderr


def test_live_port_through_a_pty(log_file: Path, tmp_path: Path) -> None:
    """A pseudo-terminal plays a recorded log the way a sensor would: continuously, a
    line at a time, from before the port is opened; convert --port streams converted
    rows from it, which must be consecutive records of the log."""
    import os
    import threading
    import time
    import tty

    master, slave = os.openpty()
    tty.setraw(slave)  # no echo, no line editing: bytes through as a UART sends them
    lines = log_file.read_bytes().splitlines(keepends=True)
    stop = threading.Event()

    def play() -> None:
        while not stop.is_set():
            for line in lines:
                if stop.is_set():
                    return
                os.write(master, line)
                time.sleep(0.002)

    player = threading.Thread(target=play, daemon=True)
    player.start()
    out = tmp_path / "live.csv"
    try:
        done = subprocess.run(
            [
                sys.executable,
                "-m",
                "quatnav.cli",
                "convert",
                "--port",
                os.ttyname(slave),
                "--baud",
                "115200",
                "--count",
                "60",
                "--idle",
                "10",
                "-o",
                str(out),
                "--to",
                "ypr,quat",
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
    finally:
        stop.set()
        player.join(timeout=10)
        os.close(slave)
        os.close(master)
    assert done.returncode == 0, done.stderr
    got = pd.read_csv(out)
    assert len(got) == 60
    ymr = vn.read(log_file).messages["YMR"]
    yaw = list(ymr["yaw"])
    start = yaw.index(got["yaw_deg"][0])
    expected = [yaw[(start + k) % len(yaw)] for k in range(60)]
    assert list(got["yaw_deg"]) == expected  # consecutive records, none lost (cycling the log)
    q = qn.ypr_to_quat(
        np.column_stack([got["yaw_deg"], got["pitch_deg"], got["roll_deg"]]), degrees=True
    )
    np.testing.assert_array_equal(got[["qx", "qy", "qz", "qw"]].to_numpy(), q)


def test_live_port_errors(tmp_path: Path) -> None:
    done = run_cli("convert", "--port", "/dev/does-not-exist", "-o", str(tmp_path / "x.csv"))
    assert done.returncode == 2 and "cannot open" in done.stderr and done.stderr.count("\n") == 1
    done = run_cli("convert", "-o", str(tmp_path / "x.csv"))
    assert done.returncode == 2 and "--port" in done.stderr


def test_demo(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["demo", "-o", str(tmp_path / "d")]) == 0
    assert {p.name for p in (tmp_path / "d").iterdir()} == {
        "demo-vn100-ymr.log",
        "attitude.csv",
        "attitude.png",
    }
    assert len(pd.read_csv(tmp_path / "d" / "attitude.csv")) == 1500
    assert "YMR: 1500 records" in capsys.readouterr().out


def test_bad_thread_count_is_one_error_line(log_file: Path) -> None:
    """A bad QUATNAV_NUM_THREADS does not break `import quatnav` (a warning says the loops
    run on one thread); the command line reports it as an error, exit status 2."""
    env = {**os.environ, "QUATNAV_NUM_THREADS": "two"}
    done = subprocess.run(
        [sys.executable, "-m", "quatnav.cli", "info", str(log_file)],
        capture_output=True,
        text=True,
        env=env,
    )
    assert done.returncode == 2 and "Traceback" not in done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert last == "quatnav: error: QUATNAV_NUM_THREADS must be a positive integer, not 'two'"


# -- info per kind, convert's time column and --fields all, one naming -------------------


def packets_100hz(n: int = 100) -> bytes:
    """n packets at 100 Hz from time_startup 1 s, with the sensor's quaternion and rates."""
    _, q, omega = simulate.trajectory(n / 100, 100)
    return b"".join(
        vn.format_binary(
            {
                "common.time_startup": 1_000_000_000 + 10_000_000 * k,
                "common.quaternion": q[k],
                "common.angular_rate": omega[k],
                "common.ins_status": k,
            }
        )
        for k in range(n)
    )


def several_kinds() -> bytes:
    """YMR, QTN, ERR and register replies interleaved with binary packets."""
    ymr = [0.2, 0.01, 0.45, 0.0, 0.0, -9.81, 0.01, -0.02, 0.03]
    text = "".join(
        vn.format_ascii("YMR", [10.0 * k, 1.0, -1.0, *ymr])
        + vn.format_ascii("QTN", [0.0, 0.0, 0.0, 1.0])
        for k in range(5)
    )
    text += vn.format_ascii("ERR", [3]) + vn.format_ascii("RRG5", [115200])
    return packets_100hz(20) + text.encode() + packets_100hz(3)


def test_info_prints_rate_span_and_fields_per_kind(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "100hz.bin"
    log.write_bytes(packets_100hz() + b"logger text\r\n")
    assert main(["info", str(log)]) == 0
    lines = capsys.readouterr().out.splitlines()
    read = vn.read(log)
    (kind,) = read.messages
    assert lines == [
        f"{log}: {log.stat().st_size} bytes",
        f"{kind}: 100 records; sample rate 100 Hz from time_startup; span 1 .. 1.99 s (0.99 s)",
        "  fields: time_startup [ns], qx, qy, qz, qw, rate_x [rad/s], rate_y [rad/s], "
        "rate_z [rad/s], ins_status",
        # 44 bytes a packet; some hold a 0x0A byte, which the line count counts
        f"rejected (garbage): 1 runs, 13 bytes; first at byte 4400, "
        f"line {int(read.rejected['line'][0])}",
    ]


def test_info_orders_kinds_and_says_which_have_no_time(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "mixed.log"
    log.write_bytes(several_kinds())
    assert main(["info", str(log)]) == 0
    out = capsys.readouterr().out.splitlines()
    kinds = sorted(vn.read(log).messages)
    heads = [line.split(":")[0] for line in out[1:] if not line.startswith(" ")]
    assert heads == kinds  # sorted, no rejected run
    by_kind = dict(zip(heads, [line for line in out[1:] if not line.startswith(" ")], strict=True))
    assert by_kind["YMR"] == "YMR: 5 records; no time (records keep their line and offset)"
    assert by_kind["ERR"].startswith("ERR: 1 records; no time")
    assert "  fields: code, meaning" in out and "  fields: qx, qy, qz, qw" in out
    assert "  fields: count, value1" in out


def test_real_capture_info_lists_the_ymr_fields(vectornav_dir: Path) -> None:
    done = run_cli("info", str(vectornav_dir / "vn100-rugged-ymr" / "0513test.txt"))
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[1:3] == [
        "YMR: 3902 records; no time (records keep their line and offset)",
        "  fields: yaw [deg], pitch [deg], roll [deg], mag_x [Gauss], mag_y [Gauss], "
        "mag_z [Gauss], accel_x [m/s^2], accel_y [m/s^2], accel_z [m/s^2], rate_x [rad/s], "
        "rate_y [rad/s], rate_z [rad/s]",
    ]


def read_table(path: Path) -> pd.DataFrame:
    if path.suffix == ".csv":
        return pd.read_csv(path)
    if path.suffix == ".npz":
        return pd.DataFrame(dict(np.load(path)))
    return pd.read_parquet(path)


@pytest.mark.parametrize("suffix", [".csv", ".npz", ".parquet"])
def test_convert_writes_the_records_time_exactly(tmp_path: Path, suffix: str) -> None:
    """time_startup_ns, an integer column right after line, in every output type."""
    start = 2**60  # past 2^53: a double would round it
    log = tmp_path / "t.bin"
    _, q, _ = simulate.trajectory(0.1, 100)
    log.write_bytes(
        b"".join(
            vn.format_binary(
                {"common.time_startup": start + 10_000_000 * k, "common.quaternion": qk}
            )
            for k, qk in enumerate(q)
        )
    )
    out = tmp_path / f"t{suffix}"
    assert main(["convert", str(log), "-o", str(out), "--to", "quat"]) == 0
    got = read_table(out)
    assert list(got.columns) == ["line", "time_startup_ns", "qx", "qy", "qz", "qw"]
    assert got["time_startup_ns"].dtype == np.int64
    assert [int(v) for v in got["time_startup_ns"]] == [start + 10_000_000 * k for k in range(10)]


@pytest.mark.parametrize("suffix", [".csv", ".npz", ".parquet"])
def test_convert_fields_all_writes_every_field_with_units(tmp_path: Path, suffix: str) -> None:
    log = tmp_path / "both.log"
    log.write_bytes(several_kinds())
    read = vn.read(log)
    kind = next(k for k in read.messages if "time_startup" in read.messages[k].dtype.names)
    out = tmp_path / f"all{suffix}"
    assert main(["convert", str(log), "-o", str(out), "--message", kind, "--fields", "all"]) == 0
    got = read_table(out)
    records = read.messages[kind]
    assert list(got.columns) == [
        "line", "offset", "time_startup_ns", "qx", "qy", "qz", "qw",
        "rate_x_rad_s", "rate_y_rad_s", "rate_z_rad_s", "ins_status",
    ]  # fmt: skip
    assert len(got) == 23
    for column, (name, _unit) in zip(got.columns[3:], read.fields[kind][1:], strict=True):
        np.testing.assert_array_equal(got[column].to_numpy(), records[name])
    for column in ("line", "offset", "time_startup_ns", "ins_status"):
        assert got[column].dtype == np.int64, column
    np.testing.assert_array_equal(got["offset"], records["offset"])
    pd.testing.assert_frame_equal(got, read.to_pandas(kind), check_dtype=suffix != ".csv")


def test_convert_fields_all_beside_to(tmp_path: Path) -> None:
    """--fields all --to ypr,quat: the fields, then what they lack (yaw_deg from the
    quaternion); qx is the record's own, written once."""
    log = tmp_path / "100hz.bin"
    log.write_bytes(packets_100hz(10))
    (kind,) = vn.read(log).messages
    out = tmp_path / "all.parquet"
    args = ["convert", str(log), "-o", str(out), "--message", kind, "--fields", "all"]
    assert main([*args, "--to", "ypr,quat"]) == 0
    got = pd.read_parquet(out)
    assert list(got.columns)[-3:] == ["yaw_deg", "pitch_deg", "roll_deg"]
    assert list(got.columns).count("qx") == 1
    q = got[["qx", "qy", "qz", "qw"]].to_numpy()
    np.testing.assert_array_equal(
        got[["yaw_deg", "pitch_deg", "roll_deg"]].to_numpy(), qn.quat_to_ypr(q, degrees=True)
    )


def test_real_capture_fields_all(vectornav_dir: Path, tmp_path: Path) -> None:
    path = vectornav_dir / "vn100-rugged-ymr" / "0513test.txt"
    out = tmp_path / "all.csv"
    done = run_cli("convert", str(path), "-o", str(out), "--message", "YMR", "--fields", "all")
    assert done.returncode == 0, done.stderr
    got = pd.read_csv(out)
    ymr = vn.read(path).messages["YMR"]
    assert list(got.columns[:5]) == ["line", "offset", "yaw_deg", "pitch_deg", "roll_deg"]
    assert list(got.columns[-3:]) == ["rate_x_rad_s", "rate_y_rad_s", "rate_z_rad_s"]
    assert "accel_z_m_s2" in got.columns and "mag_x_Gauss" in got.columns
    np.testing.assert_array_equal(got["accel_z_m_s2"], ymr["accel_z"])
    np.testing.assert_array_equal(got["line"], ymr["line"])
    assert len(got) == 3902


def test_one_naming_of_kinds_everywhere(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """vn.read, vn.iter_messages, quatnav info, convert and convert_logs name the kinds of
    a log with several the same."""
    import quatnav.dask as qd

    log = tmp_path / "kinds.log"
    log.write_bytes(several_kinds())
    kinds = set(vn.read(log).messages)
    assert len(kinds) == 5
    with open(log, "rb") as f:
        assert {r.name for r in vn.iter_messages(f) if r.kind != "rejected"} == kinds
    assert main(["info", str(log)]) == 0
    printed = capsys.readouterr().out.splitlines()[1:]
    assert {line.split(":")[0] for line in printed if not line.startswith(" ")} == kinds
    for kind in sorted(kinds):
        out = tmp_path / "k.csv"
        assert (
            main(["convert", str(log), "-o", str(out), "--message", kind, "--fields", "all"]) == 0
        )
        assert f" {kind} records;" in capsys.readouterr().err
        (s,) = qd.convert_logs(
            [log], tmp_path / "dask", to=(), message=kind, fields="all", scheduler="sync"
        )
        assert s.message == kind and s.error is None
        pd.testing.assert_frame_equal(
            pd.read_parquet(s.output), pd.read_csv(out), check_dtype=False
        )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--message", "NOPE"], "no NOPE records (the log has: "),
        (["--fields", "all"], "--fields all needs --message KIND (the log has: "),
        (["--message", "YMR", "--fields", "some"], "--fields takes 'all'"),
        (["--message", "YMR", "--fields", "all", "--to", "euler"], "--to takes"),
        (["--message", "ERR"], "these records carry no attitude"),
    ],
)
def test_kind_and_fields_errors_are_one_line(args: list[str], message: str, tmp_path: Path) -> None:
    log = tmp_path / "kinds.log"
    log.write_bytes(several_kinds())
    done = run_cli("convert", str(log), "-o", str(tmp_path / "x.csv"), *args)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert message in done.stderr
    if "the log has" in message:
        assert ", ".join(sorted(vn.read(log).messages)) in done.stderr


def fake_log(kinds: list[str]) -> vn.Log:
    """A Log with binary kinds named by content, as vn.read names them."""
    ypr = np.zeros(
        2, [("yaw", "f8"), ("pitch", "f8"), ("roll", "f8"), ("offset", "i8"), ("line", "i8")]
    )
    ypr["line"] = [1, 2]
    fields = (("yaw", "deg"), ("pitch", "deg"), ("roll", "deg"))
    rejected = np.empty(0, [("offset", "i8"), ("length", "i8"), ("line", "i8"), ("reason", "U30")])
    return vn.Log({k: ypr for k in kinds}, {k: fields for k in kinds}, rejected, 100)


def test_message_by_groups_alone_or_an_ambiguity_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """--message time+attitude picks time.0001+attitude.0002 when it is the only kind
    with those groups; beside time.0003+attitude.0002 it is an error naming both."""
    log = tmp_path / "any.bin"
    log.write_bytes(b"x")
    out = tmp_path / "x.csv"
    monkeypatch.setattr(
        vn, "read_batches", lambda *a, **k: iter([fake_log(["time.0001+attitude.0002", "YMR"])])
    )
    assert main(["convert", str(log), "-o", str(out), "--message", "time+attitude"]) == 0
    assert "2 time.0001+attitude.0002 records" in capsys.readouterr().err
    both = ["time.0001+attitude.0002", "time.0003+attitude.0002"]
    monkeypatch.setattr(vn, "read_batches", lambda *a, **k: iter([fake_log(both)]))
    assert main(["convert", str(log), "-o", str(out), "--message", "time+attitude"]) == 2
    err = capsys.readouterr().err
    assert err == (
        "quatnav: error: time+attitude is ambiguous: the log has "
        "time.0001+attitude.0002, time.0003+attitude.0002\n"
    )
    assert main(["convert", str(log), "-o", str(out), "--message", both[1]]) == 0


class _FakeSerial:
    """A serial port that plays bytes, then stays silent (pyserial's interface)."""

    data = b""

    def __init__(self, port: str, baud: int, timeout: float) -> None:
        self.stream, self.timeout = io.BytesIO(self.data), timeout

    @property
    def in_waiting(self) -> int:
        return len(self.data) - self.stream.tell()

    def read(self, n: int) -> bytes:
        return self.stream.read(n)

    def close(self) -> None:
        pass


@pytest.fixture
def fake_port(monkeypatch: pytest.MonkeyPatch) -> Callable[[bytes], None]:
    import types

    def play(data: bytes) -> None:
        module = types.ModuleType("serial")
        module.Serial = type("Serial", (_FakeSerial,), {"data": data})  # type: ignore[attr-defined]
        module.SerialException = OSError  # type: ignore[attr-defined]
        monkeypatch.setitem(sys.modules, "serial", module)

    return play


def test_live_port_writes_the_time_and_every_field(
    fake_port: Callable[[bytes], None], tmp_path: Path
) -> None:
    """The live path writes what convert writes of a file: the time column, and with
    --fields all every field, integers as integers."""
    data = several_kinds()
    fake_port(data)
    read = vn.read(data)
    kind = next(k for k in read.messages if "time_startup" in read.messages[k].dtype.names)
    live, whole = tmp_path / "live.csv", tmp_path / "whole.csv"
    port = ["--port", "fake", "--idle", "0.1"]
    assert main(["convert", *port, "-o", str(live), "--to", "quat"]) == 0
    got = pd.read_csv(live)
    assert list(got.columns) == ["line", "time_startup_ns", "qx", "qy", "qz", "qw"]
    assert len(got) == 23  # the first attitude kind only, not the YMR and QTN between
    np.testing.assert_array_equal(got["time_startup_ns"], read.messages[kind]["time_startup"])
    fields = ["--message", kind, "--fields", "all"]
    assert main(["convert", *port, "-o", str(live), *fields]) == 0
    (tmp_path / "kinds.log").write_bytes(data)
    assert main(["convert", str(tmp_path / "kinds.log"), "-o", str(whole), *fields]) == 0
    pd.testing.assert_frame_equal(pd.read_csv(live), pd.read_csv(whole))
    assert pd.read_csv(live)["time_startup_ns"].dtype == np.int64


def test_live_port_fields_all_needs_a_kind(
    fake_port: Callable[[bytes], None], tmp_path: Path
) -> None:
    fake_port(b"")
    out = tmp_path / "x.csv"
    assert main(["convert", "--port", "fake", "-o", str(out), "--fields", "all"]) == 2


def test_one_naming_of_two_binary_layouts(tmp_path: Path) -> None:
    log = tmp_path / "layouts.bin"
    log.write_bytes(packets_100hz(3) + vn.format_binary({"common.time_startup": 7}))
    kinds = set(vn.read(log).messages)
    assert len(kinds) == 2
    with open(log, "rb") as f:
        assert {r.name for r in vn.iter_messages(f) if r.kind != "rejected"} == kinds


@pytest.mark.parametrize(
    ("time", "phrase"),
    [
        (
            vn.RecordTime(
                "gps_tow", "s", np.array([345_600.25, 345_600.5, 345_600.75]), "gps_tow_s"
            ),
            "sample rate 4 Hz from gps_tow; span 345600.25 .. 345600.75 s (0.5 s)",
        ),
        (
            vn.RecordTime("time_gps", "ns", np.array([2**60, 2**60 + 5_000_000]), "time_gps_ns"),
            "sample rate 200 Hz from time_gps; span 1152921504.606846976 .. "
            "1152921504.611846976 s (0.005 s)",
        ),
        (
            vn.RecordTime("serial_count", "", np.array([np.nan, 1000.0, 1020.0]), "serial_count"),
            "0.05 per unit of serial_count (register 30 sets its unit); span 1000.0 .. 1020.0",
        ),
        (
            vn.RecordTime("time_startup", "ns", np.array([7]), "time_startup_ns"),
            "no sample rate (one timed record) from time_startup; span 0.000000007 .. "
            "0.000000007 s (0 s)",
        ),
        (
            vn.RecordTime("time_startup", "ns", np.array([7, 7]), "time_startup_ns"),
            "no sample rate (times do not increase) from time_startup; span 0.000000007 .. "
            "0.000000007 s (0 s)",
        ),
        (vn.RecordTime(None, "", None, None), "no time (records keep their line and offset)"),
    ],
)
def test_info_timing_phrase(time: vn.RecordTime, phrase: str) -> None:
    """Exact spans: ns as decimals of a second, seconds as their shortest repr."""
    from quatnav.cli import timing

    assert timing(time) == phrase


# -- every failure names its cause: subcommand x input, output and argument ---------------


def _inputs(folder: Path) -> dict[str, Path]:
    """One path per input class that is no usable log, made in ``folder``."""
    (folder / "a-folder").mkdir()
    (folder / "empty.log").write_bytes(b"")
    os.mkfifo(folder / "fifo")
    (folder / "broken.log").symlink_to(folder / "gone.log")
    (folder / "garbage.log").write_bytes(b"\x00\x01 not a sensor log\n" * 10)
    (folder / "rejected.log").write_bytes(b"$VNYPR,1,2,3*00\r\n" * 4 + b"\x00junk\n")
    (folder / "no-attitude.bin").write_bytes(
        vn.format_binary({"common.angular_rate": [0.1, 0.2, 0.3]}) * 3
    )
    (folder / "ymr.log").write_text(simulate.recording(1, 10))
    return {
        "missing": folder / "missing.log",
        "folder": folder / "a-folder",
        "empty": folder / "empty.log",
        "character device": Path(os.devnull),
        "fifo": folder / "fifo",
        "broken link": folder / "broken.log",
        "file in the path": folder / "ymr.log" / "x.log",
        "no VectorNav records": folder / "garbage.log",
        "all rejected": folder / "rejected.log",
        "no attitude": folder / "no-attitude.bin",
        "no such kind": folder / "ymr.log",
    }


# what the one line says of each input class
INPUT_ERRORS = {
    "missing": "cannot read '{path}': no such file",
    "folder": "cannot read '{path}': it is a folder, not a log file",
    "empty": "'{path}' is empty",
    "character device": "cannot read '{path}': it is a character device, not a log file; "
    "a serial port is read with convert --port",
    "fifo": "cannot read '{path}': it is a FIFO (named pipe), not a log file; "
    "a serial port is read with convert --port",
    "broken link": "cannot read '{path}': a symbolic link to a missing file",
    "file in the path": "cannot read '{path}': a part of its path is not a folder",
    "no VectorNav records": "no VectorNav records in '{path}': its 200 bytes are garbage",
    "all rejected": "every VectorNav message of '{path}' was rejected: 5 runs, 74 bytes; "
    "commonest reason: bad checksum (4 runs)",
    "no attitude": "no VectorNav records with attitude (a quaternion, DCM or yaw, pitch and "
    "roll) in the input; the log has: common.0020 (3 records)",
    "no such kind": "no QMR records (the log has: YMR)",
}
# info lists what a log holds, whatever its kinds: these are not its errors
NOT_INFO_ERRORS = ("no attitude", "no such kind")


def one_error_line(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The error line of a failing run of the command line (exit status 2)."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("quatnav: error: "), err
    return err.removeprefix("quatnav: error: ").rstrip("\n")


@pytest.mark.parametrize("subcommand", ["info", "convert", "plot"])
@pytest.mark.parametrize("input_class", list(INPUT_ERRORS))
def test_every_input_error_names_its_cause(
    subcommand: str, input_class: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _inputs(tmp_path)[input_class]
    if subcommand == "info" and input_class in NOT_INFO_ERRORS:
        assert main(["info", str(path)]) == 0
        return
    argv = {
        "info": ["info", str(path)],
        "convert": ["convert", str(path), "-o", str(tmp_path / "out.csv")],
        "plot": ["plot", str(path), "-o", str(tmp_path / "out.png")],
    }[subcommand]
    if input_class == "no such kind":
        argv += ["--message", "QMR"]
    assert one_error_line(argv, capsys) == INPUT_ERRORS[input_class].format(path=path)
    assert not (tmp_path / "out.csv").exists() and not (tmp_path / "out.png").exists()


@pytest.mark.parametrize("subcommand", ["info", "convert", "plot"])
def test_an_unreadable_input_is_a_permission_error(
    subcommand: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A file without read permission (for root, who reads any file, its open fails so)."""
    log = tmp_path / "secret.log"
    log.write_text(simulate.recording(1, 10))
    log.chmod(0)
    if os.geteuid() == 0:

        def refused(path: str, mode: str) -> None:
            raise PermissionError(13, "Permission denied", path)

        monkeypatch.setattr(quatnav._convert, "open", refused, raising=False)
    out = tmp_path / ("o.png" if subcommand == "plot" else "o.csv")
    argv = [subcommand, str(log)] + ([] if subcommand == "info" else ["-o", str(out)])
    assert one_error_line(argv, capsys) == f"cannot read '{log}': permission denied"


def test_an_unwritable_output_is_a_permission_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A folder without write permission (for root, who writes in any folder, the
    access check says no as it would for anyone else)."""
    log, locked = tmp_path / "ymr.log", tmp_path / "locked"
    log.write_text(simulate.recording(1, 10))
    locked.mkdir(mode=0o500)
    if os.geteuid() == 0:
        access = os.access

        def no_write(path: str | os.PathLike[str], mode: int) -> bool:
            return not (Path(path) == locked and mode & os.W_OK) and access(path, mode)

        monkeypatch.setattr(quatnav._convert.os, "access", no_write)
    line = one_error_line(["convert", str(log), "-o", str(locked / "x.csv")], capsys)
    assert line == f"cannot write '{locked / 'x.csv'}': permission denied in '{locked}'"


def _outputs_of(folder: Path) -> dict[str, tuple[Path, str]]:
    """Per output class, a path made in ``folder`` and what the one line says of it."""
    (folder / "a-folder").mkdir()
    (folder / "a-file").write_text("")
    missing = folder / "missing-folder"
    return {
        "missing folder": (
            missing / "out.csv",
            f"cannot write '{missing / 'out.csv'}': the folder '{missing}' does not exist",
        ),
        "folder at the path": (
            folder / "a-folder",
            f"cannot write '{folder / 'a-folder'}': it is a folder",
        ),
        "file as the folder": (
            folder / "a-file" / "out.csv",
            f"cannot write '{folder / 'a-file' / 'out.csv'}': "
            f"'{folder / 'a-file'}' is not a folder",
        ),
    }


@pytest.mark.parametrize("subcommand", ["convert", "plot", "simulate"])
@pytest.mark.parametrize(
    "output_class", ["missing folder", "folder at the path", "file as the folder"]
)
def test_every_output_error_names_its_cause(
    subcommand: str, output_class: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "ymr.log"
    log.write_text(simulate.recording(1, 10))
    out, message = _outputs_of(tmp_path)[output_class]
    if subcommand == "plot" and out.suffix == ".csv":  # its own suffixes
        out, message = out.with_suffix(".png"), message.replace("out.csv", "out.png")
    argv = {
        "convert": ["convert", str(log), "-o", str(out)],
        "plot": ["plot", str(log), "-o", str(out)],
        "simulate": ["simulate", "-o", str(out), "--duration", "1"],
    }[subcommand]
    assert one_error_line(argv, capsys) == message


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["convert", "{log}", "-o", "{tmp}/x.xlsx"],
            "unknown output type '.xlsx': use .csv, .npz, .parquet or .mcap",
        ),
        (
            ["convert", "{log}", "-o", "{tmp}/x"],
            "unknown output type '(none)': use .csv, .npz, .parquet or .mcap",
        ),
        (["plot", "{log}", "-o", "{tmp}/x.csv"], "unknown output type '.csv': use .avif, "),
        (
            ["plot", "{log}", "-o", "{tmp}/x.png", "--rate", "0"],
            "--rate must be a positive number, not 0.0",
        ),
        (
            ["plot", "{log}", "-o", "{tmp}/x.png", "--rate", "nan"],
            "--rate must be a positive number, not nan",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--duration", "1e12"],
            "--duration 1e+12 at 50 Hz is 5e+13 records, about 1.2e+08 GB of memory; ",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--duration", "inf"],
            "--duration must be a positive number, not inf",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--duration", "-1"],
            "--duration must be a positive number, not -1.0",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--rate", "0"],
            "--rate must be a positive number, not 0.0",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--duration", "0.01"],
            "--duration 0.01 at 50 Hz is less than one record",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--message", "XYZ"],
            "--message must be YMR or QMR, not 'XYZ'",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--seed", "-1"],
            "--seed must be zero or positive, not -1",
        ),
        (
            ["simulate", "-o", "{tmp}/s.log", "--rate", "fast"],
            "argument --rate: invalid float value: 'fast' (see quatnav simulate --help)",
        ),
        (
            ["simulate"],
            "the following arguments are required: -o/--output (see quatnav simulate --help)",
        ),
        (["demo", "-o", "{log}"], "cannot write in '{log}': it is a file, not a folder"),
        (
            ["convert", "--port", "/dev/null", "-o", "-", "--count", "0"],
            "--count must be positive, not 0",
        ),
        (
            ["convert", "--port", "/dev/null", "-o", "-", "--idle", "-1"],
            "--idle must be a positive number, not -1.0",
        ),
        (
            ["convert", "--port", "/dev/null", "-o", "-", "--baud", "0"],
            "--baud must be positive, not 0",
        ),
        (
            ["convert", "{log}", "--port", "/dev/null", "-o", "-"],
            "give a LOG file or --port, not both ('{log}', '/dev/null')",
        ),
        (["frobnicate"], "argument command: invalid choice: 'frobnicate'"),
        (["simulate", "-o", "{tmp}/s.log", "--rate", "1e-310"], "--duration 60 at 1e-310 Hz is "),
        (["convert", "{log}", "-o", "{log}"], "unknown output type '.log'"),
    ],
)
def test_every_argument_error_names_its_cause(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "ymr.log"
    log.write_text(simulate.recording(1, 10))
    fill = {"{tmp}": str(tmp_path), "{log}": str(log)}
    for key, value in fill.items():
        args = [a.replace(key, value) for a in args]
        message = message.replace(key, value)
    assert one_error_line(args, capsys).startswith(message)
    assert list(tmp_path.iterdir()) == [log]  # nothing written


def test_simulate_size_names_the_limit(capsys: pytest.CaptureFixture[str]) -> None:
    """The memory a recording needs is checked against what is available before any
    array is made; the message names the longest recording that fits."""
    with pytest.raises(ValueError, match=r"16 GB are available, enough for 1\.4e\+05 s"):
        simulate.check_size(1e12, 50, available=16 * 10**9)
    assert simulate.check_size(1.3e5, 50, available=16 * 10**9) == 6_500_000
    line = one_error_line(["simulate", "-o", os.devnull, "--duration", "1e12"], capsys)
    assert "GB are available, enough for " in line and "s at this rate" in line


def test_the_input_is_never_the_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    log = tmp_path / "flight.csv"  # a log may have any name, an output's suffix
    log.write_text(simulate.recording(1, 10))
    before = log.read_bytes()
    line = one_error_line(["convert", str(log), "-o", str(log)], capsys)
    assert line == f"cannot write '{log}': it is the input" and log.read_bytes() == before


def test_running_out_of_memory_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Memory that runs out despite the size checks is still an error line, not a traceback."""

    def too_big(*args: object, **kwargs: object) -> str:
        raise MemoryError

    monkeypatch.setattr(simulate, "recording", too_big)
    line = one_error_line(["simulate", "-o", str(tmp_path / "s.log"), "--duration", "1"], capsys)
    assert line == "out of memory" and not (tmp_path / "s.log").exists()


# --- info and convert in batches; outputs never half-written ---


def test_info_in_batches_says_what_the_whole_log_says(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The counts, spans, median intervals, fields and rejected runs of info are those of
    vn.read of the whole log, whatever the batch size."""
    from quatnav.cli import timing

    log = tmp_path / "kinds.log"
    log.write_bytes(packets_100hz(7) + b"garbage\r\n" + several_kinds() + b"$VNYMR,1*00\r\n")
    whole = vn.read(log)
    expected = [f"{log}: {whole.size} bytes"]
    for kind in sorted(whole.messages):
        expected.append(f"{kind}: {len(whole.messages[kind])} records; {timing(whole.time(kind))}")
    expected += whole.rejections()
    for batch_bytes in (3, 50, 1 << 20):
        monkeypatch.setattr(vn, "_CHUNK", batch_bytes)
        assert main(["info", str(log)]) == 0
        lines = [s for s in capsys.readouterr().out.splitlines() if not s.startswith("  fields")]
        assert lines == expected


def slow_convert(log: Path, out: Path) -> subprocess.Popen[str]:
    """quatnav convert in a child that writes a batch of 200 bytes every 20 ms."""
    script = (
        "import sys, time\n"
        "from quatnav import _convert, vn\n"
        "vn._CHUNK = 200\n"
        "write = _convert.Sink.write\n"
        "_convert.Sink.write = lambda self, cols: (time.sleep(0.02), write(self, cols))[1]\n"
        "from quatnav.cli import main\n"
        f"sys.exit(main(['convert', {str(log)!r}, '-o', {str(out)!r}]))\n"
    )
    return subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize(("signum", "status"), [(2, 130), (15, 2)])
def test_an_interrupted_convert_leaves_no_output_and_no_temporary_file(
    log_file: Path, tmp_path: Path, signum: int, status: int
) -> None:
    import signal
    import time

    out = tmp_path / "flight.csv"
    child = slow_convert(log_file, out)
    deadline = time.monotonic() + 60
    while not any(p.name.startswith(".flight.csv.") for p in tmp_path.iterdir()):
        assert child.poll() is None and time.monotonic() < deadline
        time.sleep(0.01)
    time.sleep(0.1)  # some batches written
    child.send_signal(signal.Signals(signum))
    _, err = child.communicate(timeout=60)
    assert child.returncode == status
    how = "interrupted" if status == 130 else "terminated"
    assert err == f"quatnav: error: {how}: {str(out)!r} not written\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flight.log"]


def test_convert_that_fails_mid_write_keeps_the_previous_output(
    log_file: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    from quatnav import _convert

    out = tmp_path / "flight.csv"
    out.write_text("before\n")
    monkeypatch.setattr(vn, "_CHUNK", 500)
    calls = []
    append = _convert.Sink._append

    def full(self: _convert.Sink, cols: dict[str, np.ndarray]) -> None:
        calls.append(1)
        if len(calls) == 3:
            raise OSError(28, "No space left on device")
        append(self, cols)

    monkeypatch.setattr(_convert.Sink, "_append", full)
    assert main(["convert", str(log_file), "-o", str(out)]) == 2
    assert capsys.readouterr().err == (
        f"quatnav: error: cannot write {str(out)!r}: No space left on device\n"
    )
    assert out.read_text() == "before\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flight.csv", "flight.log"]


def test_live_port_rows_are_in_the_file_while_the_port_is_silent(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import types

    live = tmp_path / "live.csv"
    seen: list[int] = []

    class Silent(_FakeSerial):
        data = packets_100hz(30)

        def read(self, n: int) -> bytes:
            got = self.stream.read(n)
            if not got and not seen:  # the sensor has gone quiet: what is in the file?
                seen.append(len(live.read_text().splitlines()))
            return got

    module = types.ModuleType("serial")
    module.Serial = Silent  # type: ignore[attr-defined]
    module.SerialException = OSError  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "serial", module)
    assert main(["convert", "--port", "fake", "--idle", "0.2", "-o", str(live)]) == 0
    assert seen == [31]  # the header and every row, before the port's end
