"""Benchmark of the core conversions (``make bench``): quatnav against scipy, plain
numpy, numpy-quaternion and the memory floor, for N = 10^3, 10^6, 10^7 in float64
and float32.

Every timing is the best of several repeats taken in this run, and what is
reported is the ratio to the alternatives measured in the same run: the
machine is shared, so only ratios mean anything. The memory floor is
``np.copyto`` moving as many bytes as the conversion reads and writes; quatnav is
timed writing a new array (as users call it) and into ``out=`` (no page faults of
a fresh output).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable

import numpy as np
import quaternion as npq
from scipy.spatial.transform import Rotation

import quatnav as qn
from quatnav import _ext

SIZES = (10**3, 10**6, 10**7)


def best_time(fn: Callable[[], object], repeat: int = 7, number: int = 1) -> float:
    """Best wall time of ``number`` calls of ``fn``, over ``repeat`` repeats, per call."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def best_times(fns: list[Callable[[], object]], repeat: int = 5) -> list[float]:
    """Best wall time of each of ``fns``, called in turn ``repeat`` times."""
    best = [float("inf")] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best


def timed(fn: Callable[[], object], n: int) -> float:
    """best_time with enough calls per repeat for small n, fewer repeats for large."""
    if n <= 10**3:
        return best_time(fn, repeat=7, number=200)
    return best_time(fn, repeat=5 if n <= 10**6 else 3)


# AN002's formulas written out in numpy, as a user without quatnav would.
def numpy_quat_to_ypr(q: np.ndarray) -> np.ndarray:
    q0, q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    yaw = np.arctan2(2 * (q0 * q1 + q3 * q2), q3**2 - q2**2 - q1**2 + q0**2)
    pitch = np.arcsin(np.clip(-2 * (q0 * q2 - q1 * q3), -1, 1))
    roll = np.arctan2(2 * (q1 * q2 + q0 * q3), q3**2 + q2**2 - q1**2 - q0**2)
    return np.stack([yaw, pitch, roll], axis=-1)


def numpy_quat_to_dcm(q: np.ndarray) -> np.ndarray:
    q0, q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    C = np.empty((*q.shape[:-1], 3, 3), dtype=q.dtype)
    C[..., 0, 0] = q3**2 + q0**2 - q1**2 - q2**2
    C[..., 0, 1] = 2 * (q0 * q1 + q3 * q2)
    C[..., 0, 2] = 2 * (q0 * q2 - q3 * q1)
    C[..., 1, 0] = 2 * (q0 * q1 - q3 * q2)
    C[..., 1, 1] = q3**2 - q0**2 + q1**2 - q2**2
    C[..., 1, 2] = 2 * (q1 * q2 + q3 * q0)
    C[..., 2, 0] = 2 * (q0 * q2 + q3 * q1)
    C[..., 2, 1] = 2 * (q1 * q2 - q3 * q0)
    C[..., 2, 2] = q3**2 - q0**2 - q1**2 + q2**2
    return C


def numpy_dcm_to_quat(C: np.ndarray) -> np.ndarray:
    """AN002's formula (it breaks down near 180 degrees, where quatnav pivots)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return _an002_dcm_to_quat(C)


def _an002_dcm_to_quat(C: np.ndarray) -> np.ndarray:
    q3 = 0.5 * np.sqrt(C[..., 0, 0] + C[..., 1, 1] + C[..., 2, 2] + 1)
    return np.stack(
        [
            (C[..., 1, 2] - C[..., 2, 1]) / (4 * q3),
            (C[..., 2, 0] - C[..., 0, 2]) / (4 * q3),
            (C[..., 0, 1] - C[..., 1, 0]) / (4 * q3),
            q3,
        ],
        axis=-1,
    )


def numpy_ypr_to_quat(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a / 2), np.sin(a / 2)
    cy, cp, cr, sy, sp, sr = c[..., 0], c[..., 1], c[..., 2], s[..., 0], s[..., 1], s[..., 2]
    return np.stack(
        [
            cy * cp * sr - sy * sp * cr,
            cy * sp * cr + sy * cp * sr,
            sy * cp * cr - cy * sp * sr,
            cy * cp * cr + sy * sp * sr,
        ],
        axis=-1,
    )


def numpy_multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    px, py, pz, pw = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qx, qy, qz, qw = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
            pw * qw - px * qx - py * qy - pz * qz,
        ],
        axis=-1,
    )


def numpy_to_body(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("...ij,...j->...i", numpy_quat_to_dcm(q), v)


def scipy_euler(q: np.ndarray, seq: str) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy's gimbal-lock notice
        return Rotation.from_quat(q).as_euler(seq)


def scalar_first(q: np.ndarray) -> np.ndarray:
    return npq.as_quat_array(np.ascontiguousarray(q[..., [3, 0, 1, 2]], dtype=np.float64))


# numbers read and written per element, for the memory floor
MOVED = {
    "quat_to_ypr": 4 + 3,
    "quat_to_dcm": 4 + 9,
    "dcm_to_quat": 9 + 4,
    "ypr_to_quat": 3 + 4,
    "multiply": 8 + 4,
    "to_body": 7 + 3,
    "quat_to_euler XYZ": 4 + 3,
    "quat_to_euler zxz": 4 + 3,
    "euler_to_quat XYZ": 3 + 4,
    "quat_to_mrp": 4 + 3,
}

Case = tuple[str, Callable[[], object], Callable[[], object], dict[str, Callable[[], object]]]


def cases(n: int, dtype: type) -> list[Case]:
    """(name, quatnav call, quatnav call into out=, alternatives) at size n."""
    rng = np.random.default_rng(0)
    q = qn.random(n, rng).astype(dtype)
    p = qn.random(n, rng).astype(dtype)
    v = rng.standard_normal((n, 3)).astype(dtype)
    ypr = qn.quat_to_ypr(q)
    xyz = qn.quat_to_euler(q, "XYZ")
    C = qn.quat_to_dcm(q)
    r, rp = Rotation.from_quat(q), Rotation.from_quat(p)
    C_scipy = np.ascontiguousarray(C.transpose(0, 2, 1))  # scipy's matrix maps body to reference
    nq, np_ = scalar_first(q), scalar_first(p)
    out3, out4, out33 = np.empty((n, 3), dtype), np.empty((n, 4), dtype), np.empty((n, 3, 3), dtype)
    return [
        (
            "quat_to_ypr",
            lambda: qn.quat_to_ypr(q),
            lambda: qn.quat_to_ypr(q, out=out3),
            {
                "scipy": lambda: Rotation.from_quat(q).as_euler("ZYX"),
                "numpy": lambda: numpy_quat_to_ypr(q),
            },
        ),
        (
            "quat_to_dcm",
            lambda: qn.quat_to_dcm(q),
            lambda: qn.quat_to_dcm(q, out=out33),
            {
                "scipy": lambda: Rotation.from_quat(q).as_matrix(),
                "numpy": lambda: numpy_quat_to_dcm(q),
                "npquat": lambda: npq.as_rotation_matrix(nq),
            },
        ),
        (
            "dcm_to_quat",
            lambda: qn.dcm_to_quat(C),
            lambda: qn.dcm_to_quat(C, out=out4),
            {
                "scipy": lambda: Rotation.from_matrix(C_scipy, assume_valid=True).as_quat(),
                "numpy": lambda: numpy_dcm_to_quat(C),
                "npquat": lambda: npq.from_rotation_matrix(C_scipy, nonorthogonal=False),
            },
        ),
        (
            "ypr_to_quat",
            lambda: qn.ypr_to_quat(ypr),
            lambda: qn.ypr_to_quat(ypr, out=out4),
            {
                "scipy": lambda: Rotation.from_euler("ZYX", ypr).as_quat(),
                "numpy": lambda: numpy_ypr_to_quat(ypr),
            },
        ),
        (
            "multiply",
            lambda: qn.multiply(p, q),
            lambda: qn.multiply(p, q, out=out4),
            {
                "scipy": lambda: r * rp,
                "numpy": lambda: numpy_multiply(p, q),
                "npquat": lambda: np_ * nq,
            },
        ),
        (
            "to_body",
            lambda: qn.to_body(q, v),
            lambda: qn.to_body(q, v, out=out3),
            {
                "scipy": lambda: r.apply(v, inverse=True),
                "numpy": lambda: numpy_to_body(q, v),
            },
        ),
        # the other parameterizations, against scipy only (numpy has no one-liner for them)
        (
            "quat_to_euler XYZ",
            lambda: qn.quat_to_euler(q, "XYZ"),
            lambda: qn.quat_to_euler(q, "XYZ", out=out3),
            {"scipy": lambda: scipy_euler(q, "XYZ")},
        ),
        (
            "quat_to_euler zxz",
            lambda: qn.quat_to_euler(q, "zxz"),
            lambda: qn.quat_to_euler(q, "zxz", out=out3),
            {"scipy": lambda: scipy_euler(q, "zxz")},
        ),
        (
            "euler_to_quat XYZ",
            lambda: qn.euler_to_quat(xyz, "XYZ"),
            lambda: qn.euler_to_quat(xyz, "XYZ", out=out4),
            {"scipy": lambda: Rotation.from_euler("XYZ", xyz).as_quat()},
        ),
        (
            "quat_to_mrp",
            lambda: qn.quat_to_mrp(q),
            lambda: qn.quat_to_mrp(q, out=out3),
            {"scipy": lambda: r.as_mrp()},
        ),
    ]


def floor_time(nbytes: int) -> float:
    """np.copyto moving nbytes: reading nbytes / 2 and writing as many."""
    src = np.ones(max(nbytes // 16, 1))
    dst = np.empty_like(src)
    return timed(lambda: np.copyto(dst, src), len(src))


def targets(n: int = 10**6, repeat: int = 9) -> None:
    """The ratios quatnav promises against scipy and the memory floor, at n, each pair
    timed in turn (best of each), so that a load that comes and goes hits both sides
    alike."""
    print(f"\ntargets at N = {n:,} (timed in turn, best of {repeat}):")
    c64 = {name: (ours, ours_out, alts) for name, ours, ours_out, alts in cases(n, np.float64)}
    c32 = {name: (ours, ours_out) for name, ours, ours_out, _ in cases(n, np.float32)}
    for name, want_scipy, want_floor in (
        ("quat_to_ypr", 20, 3),
        ("quat_to_dcm", 5, 2),
        ("dcm_to_quat", 5, 2),
    ):
        ours, _, alts = c64[name]
        src = np.ones(MOVED[name] * n // 2)
        dst = np.empty_like(src)
        t, t_scipy, t_floor = best_times(
            [ours, alts["scipy"], lambda dst=dst, src=src: np.copyto(dst, src)], repeat=repeat
        )
        print(
            f"  {name:<13} float64: {t_scipy / t:5.1f}x scipy (target >= {want_scipy}), "
            f"{t / t_floor:4.1f}x the memory floor (target <= {want_floor})"
        )
    for name in ("quat_to_ypr", "quat_to_dcm", "dcm_to_quat", "ypr_to_quat", "multiply", "to_body"):
        t64, t32, o64, o32 = best_times(
            [c64[name][0], c32[name][0], c64[name][1], c32[name][1]], repeat=repeat
        )
        print(
            f"  {name:<13} float32 throughput / float64: {t64 / t32:4.2f}x with a new output, "
            f"{o64 / o32:4.2f}x into out= (target >= 1.5)"
        )


def main() -> None:
    print(
        f"quatnav batch code: {_ext.batch_isa()}, {qn.get_num_threads()} threads; "
        "ratio = alternative time / quatnav time (new output);\n'out=' writes into an existing "
        "array; floor = np.copyto moving the same bytes; best of several repeats in this run"
    )
    growth: dict[tuple[str, str], list[float]] = {}
    for dtype in (np.float64, np.float32):
        for n in SIZES:
            print(f"\nN = {n:,}, {np.dtype(dtype).name}")
            print(
                f"{'operation':<18}{'ns/elem':>8}{'out=':>7}{'floor':>7}{'/floor':>7}  "
                "alternatives: ns/elem (ratio)"
            )
            for name, ours, ours_out, alts in cases(n, dtype):
                t, t_out = timed(ours, n), timed(ours_out, n)
                t_floor = floor_time(MOVED[name] * n * np.dtype(dtype).itemsize)
                cells = []
                for alt, fn in alts.items():
                    t_alt = timed(fn, n)
                    cells.append(f"{alt} {t_alt / n * 1e9:7.1f} ({t_alt / t:5.1f}x)")
                growth.setdefault((name, np.dtype(dtype).name), []).append(t / n)
                print(
                    f"{name:<18}{t / n * 1e9:8.2f}{t_out / n * 1e9:7.2f}{t_floor / n * 1e9:7.2f}"
                    f"{t / t_floor:6.1f}x  " + "   ".join(cells)
                )
    print("\ncost growth with N (ns/elem at 10^3 -> 10^6 -> 10^7):")
    for (name, dt), per in growth.items():
        print(f"  {name:<18}{dt:<8}" + " -> ".join(f"{x * 1e9:.2f}" for x in per))
    targets()
    one = qn.random(1, np.random.default_rng(1))[0]
    t_one = best_time(lambda: qn.quat_to_ypr(one), number=20000)
    t_one_scipy = best_time(lambda: Rotation.from_quat(one).as_euler("ZYX"), number=2000)
    print(
        f"\nsingle quat_to_ypr call: quatnav {t_one * 1e6:.2f} us, scipy {t_one_scipy * 1e6:.1f} us"
        f" ({t_one_scipy / t_one:.0f}x)"
    )


if __name__ == "__main__":
    main()
