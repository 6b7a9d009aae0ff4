"""Benchmark of the series functions, resample and integrate, against scipy (``make bench``);
the elementwise ones are in bench_core.py.

As in bench_core.py: best of several repeats in this run, reported as ratios to
the alternatives measured in the same run.
"""

from __future__ import annotations

import numpy as np
from bench_core import best_time
from scipy.spatial.transform import Rotation, Slerp

import quatnav as qn

N = 10**6


def row(name: str, t_ours: float, others: dict[str, float]) -> None:
    cells = "".join(f"{k} {v * 1e3:8.1f} ms ({v / t_ours:5.1f}x)   " for k, v in others.items())
    print(f"{name:<22}quatnav {t_ours * 1e3:8.1f} ms   {cells}")


def main() -> None:
    rng = np.random.default_rng(0)
    p = qn.random(N, rng)
    rp = Rotation.from_quat(p)
    print(f"N = {N:,}, float64; (ratio) = alternative time / quatnav time")
    times = np.arange(N, dtype=np.float64)
    t_new = np.sort(rng.random(N)) * (N - 1)
    row(
        "resample (series)",
        best_time(lambda: qn.resample(p, t_new, t=times), repeat=3),
        {"scipy Slerp": best_time(lambda: Slerp(times, rp)(t_new), repeat=3)},
    )

    # integrate: 10^6 samples of body rate in C. Neither scipy nor numpy-quaternion
    # integrates a sampled rate series (numpy-quaternion's integrate_angular_velocity
    # runs scipy's adaptive ODE solver on a rate function: minutes for this); the
    # scipy user's loop of exponential steps is the alternative, timed on 10^4 samples.
    omega = rng.standard_normal((N, 3))
    t_ours = best_time(lambda: qn.integrate([0, 0, 0, 1], omega, dt=0.01), repeat=3)
    n_small = 10**4
    steps = Rotation.from_rotvec(omega[:n_small] * 0.01)

    def scipy_loop() -> Rotation:
        r = Rotation.identity()
        for k in range(n_small):
            r = r * steps[k]
        return r

    t_loop = best_time(scipy_loop, repeat=1) / n_small
    print(
        f"{'integrate (rk4)':<22}quatnav {t_ours * 1e3:8.1f} ms for {N:,} samples "
        f"({t_ours / N * 1e9:.0f} ns/sample); scipy loop of exp steps "
        f"{t_loop * 1e9:.0f} ns/sample ({t_loop / (t_ours / N):.0f}x)"
    )


if __name__ == "__main__":
    main()
