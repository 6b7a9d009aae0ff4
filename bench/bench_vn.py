"""Parsing throughput of quatnav.vn.read (``make bench``), against pandas.read_csv.

The ASCII input is a simulated $VNYMR recording; pandas reads the same bytes as
CSV (no checksums checked, no rejected-record accounting), the baseline its
printed targets are set against. The binary input is the same motion as the
simulator's binary packets (common group: time, quaternion, rates, accel, mag).
"""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
from bench_core import best_time, best_times

import quatnav as qn
import quatnav.vn as vn
from quatnav import simulate


def main() -> None:
    ascii_log = simulate.recording(600, 100, "YMR").encode() * 8
    mb = len(ascii_log) / 1e6
    threads = qn.get_num_threads()
    # interleaved, best of each: a load that comes and goes hits all three alike
    t_one, t_ours, t_pandas = best_times(
        [
            lambda: vn.read(ascii_log, threads=1),
            lambda: vn.read(ascii_log),
            lambda: pd.read_csv(io.BytesIO(ascii_log), header=None),
        ],
        repeat=5,
    )
    print(
        f"ASCII $VNYMR, {mb:.0f} MB: quatnav {mb / t_one:6.0f} MB/s on 1 thread "
        f"({t_pandas / t_one:.1f}x pandas), {mb / t_ours:6.0f} MB/s on {threads} "
        f"({t_pandas / t_ours:.1f}x); pandas.read_csv {mb / t_pandas:6.0f} MB/s\n"
        f"  targets: >= 100 MB/s ({mb / t_ours:.0f}), >= 3x pandas.read_csv "
        f"({t_pandas / t_ours:.1f}x with the default threads)"
    )
    bin_log = simulate.binary_recording(600, 100) * 8
    mb = len(bin_log) / 1e6
    t_bin = best_time(lambda: vn.read(bin_log), repeat=3)
    log = vn.read(bin_log)
    sent = np.column_stack([log.messages["binary"][f] for f in ("qx", "qy", "qz", "qw")])
    assert len(log.rejected) == 0
    assert np.max(qn.angle_between(sent[:10], simulate.trajectory(0.1, 100)[1])) < 1e-6
    print(
        f"binary common group, {mb:.0f} MB ({len(sent)} packets of {len(bin_log) // len(sent)} "
        f"bytes): quatnav {mb / t_bin:6.0f} MB/s, {len(sent) / t_bin / 1e6:.1f} M packets/s"
    )


if __name__ == "__main__":
    main()
