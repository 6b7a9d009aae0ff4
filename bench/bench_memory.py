"""Peak memory and throughput of ``quatnav info`` and ``quatnav convert`` on a large log
(``make bench``): memory must stay bounded whatever the log's size.

A simulated $VNYMR recording (`quatnav.simulate`) is written piece by piece into a
temporary folder until it holds ``QUATNAV_BENCH_GB`` (default 2) GB, then each command
runs in a child process, whose peak resident memory (``ru_maxrss`` of `os.wait4`) is
printed beside the input size and the throughput. The target: at most 300 MB resident
for any log size. For the speed, the whole-log path of before (`quatnav.vn.read`, then
one table written at once) runs on the first 256 MB of the same log, in a child too.
The folder is deleted after.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from quatnav import simulate

TARGET_MB = 300
# the whole-log conversion of before, for its throughput: the log in memory at once
WHOLE = """
import sys
from pathlib import Path
import quatnav.vn as vn
from quatnav._convert import choose, table, write
log = vn.read(sys.argv[1])
kind = choose(log, None)
write(table(log.messages[kind], ["ypr"], True, log.fields[kind]), Path(sys.argv[2]))
"""


def run(args: list[str]) -> tuple[float, float]:
    """Seconds and peak resident MB of a child process.

    Linux starts a child's ``ru_maxrss`` at its parent's resident size when it forks, so
    this process holds no more than a piece of a log at any time.
    """
    start = time.perf_counter()
    child = subprocess.Popen(args, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(args)} failed")
    return seconds, usage.ru_maxrss / 1024  # ru_maxrss is in kB on Linux


def write_log(path: Path, size: int) -> int:
    """A recording of at least ``size`` bytes, written in pieces of ten minutes."""
    piece = simulate.recording(600, 100, "YMR").encode()
    with open(path, "wb") as f:
        while f.tell() < size:
            f.write(piece)
        return f.tell()


def main() -> None:
    gb = float(os.environ.get("QUATNAV_BENCH_GB", "2"))
    cli = [sys.executable, "-m", "quatnav.cli"]
    with tempfile.TemporaryDirectory(prefix="quatnav-bench-") as tmp:
        folder = Path(tmp)
        log, small = folder / "large.log", folder / "small.log"
        size = write_log(log, int(gb * 1e9))
        with open(log, "rb") as f, open(small, "wb") as g:
            for _ in range(32):  # 256 MB in pieces: this process stays small (see run)
                g.write(f.read(1 << 23))
        small_size = small.stat().st_size
        print(f"bench_memory: {size / 1e9:.2f} GB of $VNYMR lines; target <= {TARGET_MB} MB")
        worst = 0.0
        for name, args, n in [
            ("info", [*cli, "info", str(log)], size),
            (
                "convert to Parquet",
                [*cli, "convert", str(log), "-o", str(folder / "o.parquet")],
                size,
            ),
            ("convert to CSV", [*cli, "convert", str(log), "-o", str(folder / "o.csv")], size),
            (
                "convert to CSV, 256 MB",
                [*cli, "convert", str(small), "-o", str(folder / "s.csv")],
                small_size,
            ),
            (
                "before: whole log to CSV, 256 MB",
                [sys.executable, "-c", WHOLE, str(small), str(folder / "w.csv")],
                small_size,
            ),
        ]:
            seconds, mb = run(args)
            if not name.startswith("before"):
                worst = max(worst, mb)
            print(
                f"  {name:34s} {n / 1e6:8.0f} MB in {seconds:6.1f} s: "
                f"{n / 1e6 / seconds:6.1f} MB/s, peak {mb:6.0f} MB resident"
            )
        print(
            f"  worst peak {worst:.0f} MB: {'within' if worst <= TARGET_MB else 'OVER'} the target"
        )


if __name__ == "__main__":
    main()
