"""The ``quatnav`` command line: VectorNav logs into yaw/pitch/roll and friends.

``quatnav info LOG`` summarizes a log (per kind: records, sample rate, time span,
fields); ``quatnav convert LOG -o OUT`` writes its attitude as CSV, NPZ or Parquet
(``--message KIND --fields all``: every field of a kind), or as ROS 2 messages in MCAP
or a rosbag2 folder (`quatnav.ros`); ``quatnav plot LOG -o OUT.png`` draws yaw, pitch,
roll and the angular rates against time; ``quatnav view LOG -o OUT.html`` replays the
attitude in 3D beside them, in one offline page; ``quatnav
simulate -o LOG`` writes a realistic recording. Every failure (an input that is no
log, a log without usable records, an output that cannot be written, an argument that
cannot be satisfied) prints one line naming its cause and exits with status 2.

``quatnav convert --port /dev/ttyUSB0 --baud 115200 -o -`` streams converted rows
from a live sensor; ``quatnav demo`` runs all of it on a simulated recording.
"""

from __future__ import annotations

import argparse
import csv
import math
import signal
import sys
import threading
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from . import ros, vn
from ._convert import (
    OUTPUTS,
    RATE,
    SUFFIXES,
    YPR,
    UsageError,
    check_input,
    check_output,
    choose,
    convert,
    has_attitude,
    iter_log,
    matches,
    outputs_of,
    table,
    times,
)
from ._convert import read_log as _read_log
from ._threads import get_num_threads
from ._view import _plotly, view

__all__ = ["main"]


class ProgressBar:
    """A one-line bar on stderr while a long input is read (a callback of vn.read).

    Drawn only when stderr is a terminal and the input takes more than one chunk.
    """

    WIDTH = 30

    def __init__(self, label: str) -> None:
        self.label = label
        self.drawn = False

    def __call__(self, done: int, total: int | None) -> None:
        if total is None or total == 0 or (done >= total and not self.drawn):
            return
        filled = self.WIDTH * done // total
        sys.stderr.write(
            f"\r{self.label} [{'#' * filled}{'.' * (self.WIDTH - filled)}] "
            f"{100 * done // total:3d}% of {total / 1e6:.1f} MB"
        )
        if done >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()
        self.drawn = True


def read_log(path: str, allow_no_checksum: bool) -> vn.Log:
    return _read_log(path, allow_no_checksum, _progress(path))


def _progress(path: str) -> ProgressBar | None:
    return ProgressBar(f"reading {Path(path).name}") if sys.stderr.isatty() else None


def cmd_info(args: argparse.Namespace) -> None:
    summary = vn.Summary()
    for batch in iter_log(args.log, args.allow_no_checksum, _progress(args.log)):
        summary.add(batch)
    print(f"{args.log}: {summary.size} bytes")
    for kind in sorted(summary.counts):
        print(f"{kind}: {summary.counts[kind]} records; {timing(summary.time(kind))}")
        fields = ", ".join(  # a unit that a column name would carry
            name if vn.column_name(name, unit) == name else f"{name} [{unit}]"
            for name, unit in summary.fields[kind]
        )
        print(f"  fields: {fields or 'none'}")
    for line in summary.rejections():
        print(line)


def _decimal(value: Any, unit: str) -> str:
    """A time in seconds, exactly: ns integers as decimals, seconds as their shortest repr."""
    if unit != "ns":
        return f"{float(value)!r}".removesuffix(".0")
    sign, ns = ("-" if value < 0 else ""), abs(int(value))
    return f"{sign}{ns // 10**9}.{ns % 10**9:09d}".rstrip("0").rstrip(".")


def timing(time: vn.RecordTime | vn.TimeSummary) -> str:
    """The sample rate and time span of a kind, and the field they come from."""
    if time.source is None:
        return "no time (records keep their line and offset)"
    span, rate = time.span, time.rate
    if span is None:
        return f"no {time.source} value"
    if time.unit not in ("ns", "s"):  # serial_count: register 30 says what it counts
        per = f"{rate:.6g} per unit" if rate is not None else "no increasing values"
        return (
            f"{per} of {time.source} (register 30 sets its unit); span {span[0]!r} .. {span[1]!r}"
        )
    if rate is not None:
        hz = f"sample rate {rate:.6g} Hz"
    elif time.interval is None:
        hz = "no sample rate (one timed record)"
    else:
        hz = "no sample rate (times do not increase)"
    first, last, length = (_decimal(v, time.unit) for v in (span[0], span[1], span[1] - span[0]))
    return f"{hz} from {time.source}; span {first} .. {last} s ({length} s)"


def _outputs(spec: str | None, fields: str | None) -> list[str]:
    if fields is not None:
        outputs_of([], fields)  # a bad --fields is named as such
    if spec is None:
        return [] if fields is not None else ["ypr"]
    try:
        return outputs_of(spec.split(","), fields)
    except UsageError:
        raise UsageError(f"--to takes a comma-separated list of {', '.join(OUTPUTS)}") from None


def _as_records(rec: vn.Record) -> np.ndarray:
    """One live message as a one-row structured array, like those of vn.read: integers
    stay integers, text stays text."""

    def dtype(v: Any) -> Any:
        if isinstance(v, str):
            return f"U{max(1, len(v))}"
        return np.int64 if isinstance(v, int) else np.float64

    values = {**rec.values, "offset": rec.offset, "line": rec.line}
    return np.array([tuple(values.values())], dtype=[(f, dtype(v)) for f, v in values.items()])


def _cell(v: Any) -> str:
    """A CSV cell that reads back exactly: the shortest repr of a float."""
    if isinstance(v, np.floating):
        return repr(float(v))
    return str(v.item() if isinstance(v, np.generic) else v)


class _Port:
    """A serial port read as a stream: timeouts are pauses, not the end (until --idle)."""

    def __init__(self, port: Any, idle: float | None) -> None:
        self.port, self.idle = port, idle

    def read(self, n: int) -> bytes:
        waited = 0.0
        while True:
            data = self.port.read(max(1, min(n, self.port.in_waiting or 1)))
            if data:
                return data
            waited += self.port.timeout
            if self.idle is not None and waited >= self.idle:
                return b""


def convert_live(args: argparse.Namespace) -> None:
    """Stream converted CSV rows from a sensor on a serial port.

    The rows are of one kind: ``--message``, else the first kind with attitude that
    arrives; their columns are those of its first record.
    """
    outputs = _outputs(args.to, args.fields)
    if args.fields is not None and args.message is None:
        raise UsageError(f"--fields {args.fields} needs --message KIND")
    if args.output != "-" and Path(args.output).suffix.lower() != ".csv":
        raise UsageError("live output is CSV: -o OUT.csv, or -o - for standard output")
    try:
        import serial
    except ImportError as e:
        raise UsageError("--port needs pyserial (pip install quatnav[serial])") from e
    try:
        port = serial.Serial(args.port, args.baud, timeout=0.05)
    except (serial.SerialException, OSError, ValueError) as e:
        raise UsageError(f"cannot open {args.port!r}: {e}") from e
    try:
        out = sys.stdout if args.output == "-" else open(args.output, "w", newline="")
    except OSError as e:
        port.close()
        raise UsageError(f"cannot write {args.output!r}: {e.strerror or e}") from e
    rows = csv.writer(out, lineterminator="\n")
    count = rejected = 0
    kind, header = args.message, None
    try:
        for rec in vn.iter_messages(_Port(port, args.idle), args.allow_no_checksum, 256):
            if rec.kind == "rejected":
                rejected += 1
                continue
            if kind is not None and not matches(rec.name, kind):
                continue
            records = _as_records(rec)
            if args.fields is None and not has_attitude(records):
                continue
            kind = kind or rec.name
            cols = table(
                records,
                outputs,
                not args.radians,
                rec.fields,
                every_field=args.fields is not None,
            )
            if header is None:
                header = list(cols)
                rows.writerow(header)
            rows.writerow([_cell(cols[c][0]) if c in cols else "" for c in header])
            out.flush()
            count += 1
            if args.count is not None and count >= args.count:
                break
    except KeyboardInterrupt:
        pass
    finally:
        port.close()
        if out is not sys.stdout:
            out.close()
    print(
        f"{args.output}: {count} {kind or 'no'} records from {args.port}; {rejected} rejected runs",
        file=sys.stderr,
    )


class _Terminated(Exception):
    """SIGTERM during a conversion, raised where the program is so that it cleans up."""


def _terminated(signum: int, frame: Any) -> None:
    raise _Terminated


def cmd_convert(args: argparse.Namespace) -> None:
    if args.port is not None:
        return convert_live(args)
    if args.log is None:
        raise UsageError("give a LOG file, or --port for a live sensor")
    outputs = [] if ros.is_ros_output(args.output) else _outputs(args.to, args.fields)
    on_main_thread = threading.current_thread() is threading.main_thread()
    before = signal.signal(signal.SIGTERM, _terminated) if on_main_thread else None
    try:
        done = convert(
            args.log,
            args.output,
            outputs,
            degrees=not args.radians,
            message=args.message,
            allow_no_checksum=args.allow_no_checksum,
            progress=_progress(args.log),
            fields=args.fields,
            rate=args.rate,
        )
    except (KeyboardInterrupt, _Terminated) as e:
        # convert has removed its temporary file: the output is absent or as it was
        how, status = (
            ("interrupted", 130) if isinstance(e, KeyboardInterrupt) else ("terminated", 2)
        )
        print(f"quatnav: error: {how}: {args.output!r} not written", file=sys.stderr)
        raise SystemExit(status) from None
    finally:
        if on_main_thread:
            signal.signal(signal.SIGTERM, before)
    written = f" as {done.ros}" if done.ros is not None else ""
    print(
        f"{args.output}: {done.records} {done.message} records{written}; "
        f"{done.rejected_runs} rejected runs ({done.rejected_bytes} bytes)",
        file=sys.stderr,
    )


def _pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend (files, no window)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise UsageError("plot needs matplotlib (pip install quatnav[io])") from e
    return plt


def _positive(option: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise UsageError(f"{option} must be a positive number, not {value!r}")


def check_plot(args: argparse.Namespace) -> None:
    _positive("--rate", args.rate)
    check_input(args.log)
    plt = _pyplot()
    figure = plt.figure()
    try:
        formats = sorted(f".{f}" for f in figure.canvas.get_supported_filetypes())
    finally:
        plt.close(figure)
    check_output(args.output, formats, args.log)


def cmd_plot(args: argparse.Namespace) -> None:
    log = read_log(args.log, args.allow_no_checksum)
    message = choose(log, args.message)
    records = log.messages[message]
    plt = _pyplot()
    cols = table(records, ["ypr"], degrees=True)
    names = records.dtype.names or ()
    t, time_label = times(log.time(message), len(records), args.rate)
    has_rate = all(f in names for f in RATE)
    fig, axes = plt.subplots(
        2 if has_rate else 1, 1, sharex=True, figsize=(10, 7 if has_rate else 4), squeeze=False
    )
    ax = axes[0, 0]
    for a in YPR:
        ax.plot(t, cols[f"{a}_deg"], label=a, linewidth=1)
    ax.set_ylabel("angle [deg]")
    ax.set_title(f"{Path(args.log).name}: {message}, {len(records)} records")
    ax.legend(loc="upper right")
    ax.grid(True, alpha=0.3)
    if has_rate:
        ax = axes[1, 0]
        for f, label in zip(RATE, ("x (roll axis)", "y (pitch axis)", "z (yaw axis)"), strict=True):
            ax.plot(t, records[f], label=label, linewidth=1)
        ax.set_ylabel("body angular rate [rad/s]")
        ax.legend(loc="upper right")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel(time_label)
    fig.tight_layout()
    try:
        fig.savefig(args.output, dpi=120)
    except (OSError, ValueError) as e:
        raise UsageError(f"cannot write {args.output!r}: {e}") from e
    finally:
        plt.close(fig)
    print(f"{args.output}: {len(records)} {message} records plotted", file=sys.stderr)


def check_view(args: argparse.Namespace) -> None:
    _positive("--rate", args.rate)
    check_input(args.log)
    _plotly()
    check_output(args.output, [".html"], args.log)


def cmd_view(args: argparse.Namespace) -> None:
    page = view(
        args.log,
        args.output,
        message=args.message,
        sample_rate=args.rate,
        degrees=not args.radians,
        allow_no_checksum=args.allow_no_checksum,
    )
    print(f"{args.output}: {page.title}", file=sys.stderr)


def check_simulate(args: argparse.Namespace) -> None:
    from . import simulate

    if not args.binary and args.message not in ("YMR", "QMR"):
        raise UsageError(f"--message must be YMR or QMR, not {args.message!r}")
    if args.seed < 0:
        raise UsageError(f"--seed must be zero or positive, not {args.seed}")
    try:
        simulate.check_size(args.duration, args.rate)
    except ValueError as e:
        raise UsageError(str(e)) from e
    check_output(args.output, None)


def cmd_simulate(args: argparse.Namespace) -> None:
    from . import simulate

    if args.binary:
        data = simulate.binary_recording(args.duration, args.rate, seed=args.seed)
        what = f"binary packets ({', '.join(f.split('.')[1] for f in simulate.BINARY_OUTPUT)})"
    else:
        data = simulate.recording(args.duration, args.rate, args.message, seed=args.seed).encode()
        what = f"$VN{args.message} records"
    try:
        Path(args.output).write_bytes(data)
    except OSError as e:
        raise UsageError(f"cannot write {args.output!r}: {e.strerror or e}") from e
    print(f"{args.output}: {round(args.duration * args.rate)} {what}", file=sys.stderr)


def check_demo(args: argparse.Namespace) -> None:
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UsageError(f"cannot write in {args.output!r}: it is a file, not a folder")


def cmd_demo(args: argparse.Namespace) -> None:
    """The main job end to end on a simulated recording: simulate, info, convert, plot."""
    out = Path(args.output)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UsageError(f"cannot create {args.output!r}: {e.strerror or e}") from e
    log = str(out / "demo-vn100-ymr.log")
    steps = [
        ["simulate", "-o", log, "--duration", "30", "--rate", "50"],
        ["info", log],
        ["convert", log, "-o", str(out / "attitude.csv"), "--to", "ypr,quat,rate"],
        ["plot", log, "-o", str(out / "attitude.png"), "--rate", "50"],
    ]
    for step in steps:
        print("$ quatnav " + " ".join(step), flush=True)
        run(parser().parse_args(step))


def check_info(args: argparse.Namespace) -> None:
    check_input(args.log)


def check_convert(args: argparse.Namespace) -> None:
    """convert's arguments, and its input and output, before anything is read."""
    if args.port is None:
        if args.log is None:
            raise UsageError("give a LOG file, or --port for a live sensor")
        check_input(args.log)
        if ros.is_ros_output(args.output):
            check_ros(args)
        else:
            if args.rate is not None:
                raise UsageError("--rate applies to ROS 2 output (.mcap, FOLDER/) only")
            check_output(args.output, (*SUFFIXES, ros.SUFFIX), args.log)
        return
    if args.log is not None:
        raise UsageError(f"give a LOG file or --port, not both ({args.log!r}, {args.port!r})")
    if ros.is_ros_output(args.output) or args.rate is not None:
        raise UsageError("--port writes CSV rows: ROS 2 output (and --rate) needs a LOG file")
    if args.baud <= 0:
        raise UsageError(f"--baud must be positive, not {args.baud}")
    if args.count is not None and args.count <= 0:
        raise UsageError(f"--count must be positive, not {args.count}")
    if args.idle is not None:
        _positive("--idle", args.idle)
    if args.output != "-":
        check_output(args.output, None)


def check_ros(args: argparse.Namespace) -> None:
    """convert's arguments for a ROS 2 output: the messages' fields are fixed, so none
    of the table's options; the output, and rosbags, before anything is read."""
    for option, given in (
        ("--to", args.to),
        ("--fields", args.fields),
        ("--radians", args.radians),
    ):
        if given:
            raise UsageError(
                f"{option} does not apply to ROS 2 output: it writes sensor_msgs/Imu "
                "and MagneticField messages"
            )
    if args.rate is not None:
        _positive("--rate", args.rate)
    if ros.is_folder(args.output):
        ros.check_folder(args.output)
    else:
        check_output(args.output, (ros.SUFFIX,), args.log)
    ros.BagSink(args.output, args.rate)  # rosbags is there


def run(args: argparse.Namespace) -> None:
    """Check a subcommand's arguments, input and output, then run it."""
    args.check(args)
    args.run(args)


class _Parser(argparse.ArgumentParser):
    """argparse whose errors are the command line's others: one line, exit status 2."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see {self.prog} --help)")


def _log_against_time(p: argparse.ArgumentParser, output: str, verb: str) -> None:
    """The arguments of ``plot`` and ``view``: one log's records against time."""
    p.add_argument("log")
    p.add_argument("-o", "--output", required=True, help=output)
    p.add_argument(
        "--rate",
        type=float,
        default=50.0,
        help="sample rate in Hz of logs without time stamps (default 50)",
    )
    p.add_argument("--message", help=f"the message kind to {verb} (default: most records)")
    p.add_argument("--allow-no-checksum", action="store_true")


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="quatnav", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    info = sub.add_parser(
        "info", help="per kind: records, sample rate, time span, fields; rejected runs"
    )
    info.add_argument("log")
    info.add_argument(
        "--allow-no-checksum",
        action="store_true",
        help="accept messages sent with checksums off (*XX)",
    )
    info.set_defaults(run=cmd_info, check=check_info)
    conv = sub.add_parser(
        "convert", help="write a log's attitude as CSV, NPZ or Parquet, or ROS 2 messages"
    )
    conv.add_argument("log", nargs="?", help="the log file (or --port)")
    conv.add_argument(
        "-o",
        "--output",
        required=True,
        help="OUT.csv, OUT.npz or OUT.parquet; OUT.mcap or a new folder OUT/ (rosbag2): "
        "ROS 2 sensor_msgs/Imu and MagneticField messages (quatnav[ros])",
    )
    conv.add_argument(
        "--to",
        help="comma-separated: ypr, quat, dcm, rate (default ypr, none with --fields); each "
        "the record's own values where it carries them, else computed from its quaternion, "
        "DCM or ypr",
    )
    conv.add_argument(
        "--fields",
        help="'all': every field of the --message kind, named with its unit (yaw_deg, "
        "mag_x_Gauss, time_startup_ns), before any --to columns",
    )
    conv.add_argument("--radians", action="store_true", help="angles in radians (default degrees)")
    conv.add_argument(
        "--message",
        help="the kind to convert, as quatnav info prints it (YMR, time.0001+imu.000e; a binary "
        "kind's groups alone, time+imu, when unambiguous); default: the attitude kind with "
        "most records",
    )
    conv.add_argument(
        "--allow-no-checksum",
        action="store_true",
        help="accept messages sent with checksums off (*XX)",
    )
    conv.add_argument(
        "--rate",
        type=float,
        help="ROS 2 output: sample rate in Hz that stamps records without time, from 0 "
        f"(default {ros.DEFAULT_RATE:g})",
    )
    conv.add_argument("--port", help="read a live sensor on this serial port (pyserial)")
    conv.add_argument("--baud", type=int, default=115200, help="with --port (default 115200)")
    conv.add_argument("--count", type=int, help="with --port: stop after this many records")
    conv.add_argument("--idle", type=float, help="with --port: stop after this many silent seconds")
    conv.set_defaults(run=cmd_convert, check=check_convert)
    plot = sub.add_parser("plot", help="yaw, pitch, roll and angular rates against time, as PNG")
    _log_against_time(plot, "OUT.png (or .pdf, .svg)", "plot")
    plot.set_defaults(run=cmd_plot, check=check_plot)
    viewer = sub.add_parser(
        "view", help="replay the attitude in 3D beside its plots: one offline HTML page"
    )
    _log_against_time(viewer, "OUT.html", "show")
    viewer.add_argument(
        "--radians", action="store_true", help="angles in rad, rates in rad/s (default degrees)"
    )
    viewer.set_defaults(run=cmd_view, check=check_view)
    sim = sub.add_parser("simulate", help="write a realistic recording of a sensor in motion")
    sim.add_argument("-o", "--output", required=True)
    sim.add_argument("--message", default="YMR", help="YMR (default) or QMR")
    sim.add_argument(
        "--binary",
        action="store_true",
        help="binary packets (TimeStartup, Quaternion, AngularRate, Accel, MagPres) instead",
    )
    sim.add_argument("--rate", type=float, default=50.0, help="output rate in Hz (default 50)")
    sim.add_argument("--duration", type=float, default=60.0, help="seconds (default 60)")
    sim.add_argument("--seed", type=int, default=1, help="of the sensor noise (default 1)")
    sim.set_defaults(run=cmd_simulate, check=check_simulate)
    demo = sub.add_parser("demo", help="simulate a recording, then info, convert and plot it")
    demo.add_argument(
        "-o", "--output", default="quatnav-demo", help="folder (default quatnav-demo)"
    )
    demo.set_defaults(run=cmd_demo, check=check_demo)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (0, or 2 for a usage error)."""
    try:
        args = parser().parse_args(argv)
        try:
            get_num_threads()
        except ValueError as e:  # a bad QUATNAV_NUM_THREADS
            raise UsageError(str(e)) from e
        run(args)
    except UsageError as e:
        print(f"quatnav: error: {' '.join(str(e).split())}", file=sys.stderr)
        return 2
    except MemoryError:
        print("quatnav: error: out of memory", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
