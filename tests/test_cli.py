"""The quatnav command line: info and convert, and its errors (one line, exit 2)."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import capture_sentences, csv_cells, sentence_values
from numpy.lib.recfunctions import structured_to_unstructured

import quatnav as qn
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
        "binary: 200 records" in out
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
