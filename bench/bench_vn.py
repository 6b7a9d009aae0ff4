"""Parsing throughput of quatnav.vn.read (``make bench``): binary beside ASCII.

The ASCII input is a simulated $VNYMR recording; the binary input is the same
motion as the simulator's binary packets (common group: time, quaternion,
rates, accel, magnetometer, temperature, pressure). Both are timed in the same
run, interleaved (a load that comes and goes on the machine hits all alike),
on 1 thread and on the default threads, and compared per byte: the target is a
binary throughput at least the ASCII one. pandas.read_csv reads the ASCII bytes
as CSV (no checksums checked, no rejected-record accounting), the baseline the
ASCII targets are set against.
"""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
from bench_core import best_times

import quatnav as qn
import quatnav.vn as vn
from quatnav import simulate


def main() -> None:
    ascii_log = simulate.recording(600, 100, "YMR").encode() * 8
    bin_log = simulate.binary_recording(600, 100) * 8
    threads = qn.get_num_threads()
    log = vn.read(bin_log)
    (packets,) = log.messages.values()  # one kind: the one layout of the packets
    sent = np.column_stack([packets[f] for f in ("qx", "qy", "qz", "qw")])
    assert len(log.rejected) == 0
    assert np.max(qn.angle_between(sent[:10], simulate.trajectory(0.1, 100)[1])) < 1e-6
    t_ascii1, t_bin1, t_ascii, t_bin, t_pandas = best_times(
        [
            lambda: vn.read(ascii_log, threads=1),
            lambda: vn.read(bin_log, threads=1),
            lambda: vn.read(ascii_log),
            lambda: vn.read(bin_log),
            lambda: pd.read_csv(io.BytesIO(ascii_log), header=None),
        ],
        repeat=5,
    )
    mb_ascii, mb_bin = len(ascii_log) / 1e6, len(bin_log) / 1e6
    # the same samples in both: one record of each per sample
    print(
        f"ASCII $VNYMR {mb_ascii:.0f} MB ({len(ascii_log) // len(sent)} bytes a record); "
        f"binary common group {mb_bin:.0f} MB ({len(bin_log) // len(sent)} bytes a packet)"
    )
    print(f"  {'threads':>8} {'ASCII MB/s':>11} {'binary MB/s':>12} {'binary/ASCII per byte':>22}")
    for n, t_a, t_b in ((1, t_ascii1, t_bin1), (threads, t_ascii, t_bin)):
        print(
            f"  {n:>8} {mb_ascii / t_a:>11.0f} {mb_bin / t_b:>12.0f} "
            f"{(mb_bin / t_b) / (mb_ascii / t_a):>22.2f}"
        )
    print(
        f"  binary: {len(sent) / t_bin / 1e6:.1f} M packets/s on {threads} threads; "
        f"pandas.read_csv {mb_ascii / t_pandas:.0f} MB/s on the ASCII bytes\n"
        f"  targets: binary/ASCII per byte >= 1.0 ({(mb_bin / t_bin1) / (mb_ascii / t_ascii1):.2f} "
        f"on 1 thread, {(mb_bin / t_bin) / (mb_ascii / t_ascii):.2f} on {threads}); "
        f"ASCII >= 100 MB/s ({mb_ascii / t_ascii:.0f}), >= 3x pandas.read_csv "
        f"({t_pandas / t_ascii:.1f}x with the default threads)"
    )


if __name__ == "__main__":
    main()
