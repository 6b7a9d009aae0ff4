"""Benchmark of every elementwise array function (``make bench``): quatnav against the
peers a user would pick instead where they have the function (scipy, numpy-quaternion,
quaternionic, rowan), plain numpy for AN002's formulas, and the memory floor, for
N = 10^3, 10^6, 10^7 in float64 and float32; then the targets of issue 14, each with
its measured value.

Every timing is the best of several repeats taken in this run, and what is reported
is the ratio to the alternatives measured in the same run: the machine is shared, so
only ratios mean anything. The memory floor is ``np.copyto`` moving as many bytes as
the function reads and writes. quatnav is timed writing a new array (as users call it)
and into ``out=`` (no page faults of a fresh output). The peers get their inputs in
their own form (a scipy ``Rotation``, scalar-first arrays) made before the clock
starts, so their times are the least a user of theirs pays. The peers are timed at
10^3 and 10^6 only: at 10^7 some take minutes.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import quaternion as npq
import quaternionic as qc
import rowan
from scipy.spatial.transform import Rotation

import quatnav as qn
from quatnav import _ext

SIZES = (10**3, 10**6, 10**7)
PEER_SIZES = (10**3, 10**6)
# the sequences of the table, timed at every size; the targets time all 24
SEQS_SHOWN = ("XYZ", "zxz")
ALL_SEQS = tuple(_ext.quat_to_euler)

Fn = Callable[[], object]


def best_time(fn: Fn, repeat: int = 7, number: int = 1) -> float:
    """Best wall time of ``number`` calls of ``fn``, over ``repeat`` repeats, per call."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def best_times(fns: list[Fn], repeat: int = 5) -> list[float]:
    """Best wall time of each of ``fns``, called in turn ``repeat`` times, so that a load
    that comes and goes hits all of them alike."""
    best = [float("inf")] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - t0)
    return best


def timed(fn: Fn, n: int, repeat: int = 5) -> float:
    """best_time with enough calls per repeat for small n, fewer repeats for large."""
    if n <= 10**3:
        return best_time(fn, repeat=7, number=200)
    return best_time(fn, repeat=repeat if n <= 10**6 else 3)


# AN002's formulas written out in numpy, as a user without a library would.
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


def quiet(fn: Callable[[], object]) -> Fn:
    """fn with scipy's gimbal-lock notices silenced."""

    def call() -> object:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            return fn()

    return call


@dataclass
class Case:
    """One function: quatnav writing a new array, into ``out=``, the reals it reads and
    writes per element (for the floor), and the peers that have the function."""

    name: str
    ours: Fn
    into: Fn
    moved: int
    peers: dict[str, Fn] = field(default_factory=dict)


class Inputs:
    """The arguments of every case at one size and dtype, in quatnav's form and the
    peers' (scalar-first copies in float64, scipy Rotations), made once."""

    def __init__(self, n: int, dtype: type) -> None:
        rng = np.random.default_rng(0)
        self.n, self.dtype = n, dtype
        self.q = qn.random(n, rng).astype(dtype)
        self.p = qn.random(n, rng).astype(dtype)
        self.v = rng.standard_normal((n, 3)).astype(dtype)
        self.t = rng.random(n).astype(dtype)
        self.dt = np.full(n, 0.01, dtype)
        self.ypr = qn.quat_to_ypr(self.q)
        self.C = qn.quat_to_dcm(self.q)
        self.rotvec = qn.quat_to_rotvec(self.q)
        self.axis, self.angle = qn.quat_to_axis_angle(self.q)
        self.mrp = qn.quat_to_mrp(self.q)
        self.gibbs = qn.quat_to_gibbs(self.q)
        self.qdot = qn.quat_rate(self.q, self.v)
        self.euler = {s: qn.quat_to_euler(self.q, s) for s in ALL_SEQS}
        self.r, self.rp = Rotation.from_quat(self.q), Rotation.from_quat(self.p)
        self.C_scipy = np.ascontiguousarray(self.C.transpose(0, 2, 1))  # body to reference
        self.wq = np.ascontiguousarray(self.q[:, [3, 0, 1, 2]], dtype=np.float64)
        self.wp = np.ascontiguousarray(self.p[:, [3, 0, 1, 2]], dtype=np.float64)
        self.nq, self.np_ = npq.as_quat_array(self.wq), npq.as_quat_array(self.wp)
        self.cq, self.cp = qc.array(self.wq), qc.array(self.wp)
        self.out3 = np.empty((n, 3), dtype)
        self.out4 = np.empty((n, 4), dtype)
        self.out33 = np.empty((n, 3, 3), dtype)
        self.out1 = np.empty(n, dtype)


def euler_cases(x: Inputs, seqs: tuple[str, ...]) -> list[Case]:
    out = []
    for s in seqs:
        a = x.euler[s]
        rowan_seq = (s.lower(), "extrinsic" if s.islower() else "intrinsic")
        out += [
            Case(
                f"quat_to_euler {s}",
                lambda s=s: qn.quat_to_euler(x.q, s),
                lambda s=s: qn.quat_to_euler(x.q, s, out=x.out3),
                4 + 3,
                {
                    "scipy": quiet(lambda s=s: x.r.as_euler(s)),
                    "rowan": lambda c=rowan_seq: rowan.to_euler(x.wq, *c),
                },
            ),
            Case(
                f"euler_to_quat {s}",
                lambda s=s, a=a: qn.euler_to_quat(a, s),
                lambda s=s, a=a: qn.euler_to_quat(a, s, out=x.out4),
                3 + 4,
                {
                    "scipy": lambda s=s, a=a: Rotation.from_euler(s, a).as_quat(),
                    "rowan": lambda c=rowan_seq, a=a: rowan.from_euler(
                        a[:, 0], a[:, 1], a[:, 2], *c
                    ),
                },
            ),
        ]
    return out


def cases(x: Inputs) -> list[Case]:
    """Every elementwise array function at the size and dtype of ``x``."""
    q, p, v, t = x.q, x.p, x.v, x.t
    return [
        Case(
            "quat_to_ypr",
            lambda: qn.quat_to_ypr(q),
            lambda: qn.quat_to_ypr(q, out=x.out3),
            4 + 3,
            {
                "scipy": lambda: x.r.as_euler("ZYX"),
                "rowan": lambda: rowan.to_euler(x.wq, "zyx", "intrinsic"),
                "numpy": lambda: numpy_quat_to_ypr(q),
            },
        ),
        Case(
            "ypr_to_quat",
            lambda: qn.ypr_to_quat(x.ypr),
            lambda: qn.ypr_to_quat(x.ypr, out=x.out4),
            3 + 4,
            {
                "scipy": lambda: Rotation.from_euler("ZYX", x.ypr).as_quat(),
                "rowan": lambda: rowan.from_euler(x.ypr[:, 0], x.ypr[:, 1], x.ypr[:, 2]),
                "numpy": lambda: numpy_ypr_to_quat(x.ypr),
            },
        ),
        Case(
            "quat_to_dcm",
            lambda: qn.quat_to_dcm(q),
            lambda: qn.quat_to_dcm(q, out=x.out33),
            4 + 9,
            {
                "scipy": lambda: x.r.as_matrix(),
                "npquat": lambda: npq.as_rotation_matrix(x.nq),
                "quaternionic": lambda: x.cq.to_rotation_matrix,
                "rowan": lambda: rowan.to_matrix(x.wq),
                "numpy": lambda: numpy_quat_to_dcm(q),
            },
        ),
        Case(
            "dcm_to_quat",
            lambda: qn.dcm_to_quat(x.C),
            lambda: qn.dcm_to_quat(x.C, out=x.out4),
            9 + 4,
            {
                "scipy": lambda: Rotation.from_matrix(x.C_scipy, assume_valid=True).as_quat(),
                "npquat": lambda: npq.from_rotation_matrix(x.C_scipy, nonorthogonal=False),
                "quaternionic": lambda: qc.array.from_rotation_matrix(
                    x.C_scipy, nonorthogonal=False
                ),
                "rowan": lambda: rowan.from_matrix(x.C_scipy, require_orthogonal=False),
                "numpy": lambda: numpy_dcm_to_quat(x.C),
            },
        ),
        Case(
            "ypr_to_dcm",
            lambda: qn.ypr_to_dcm(x.ypr),
            lambda: qn.ypr_to_dcm(x.ypr, out=x.out33),
            3 + 9,
            {"scipy": lambda: Rotation.from_euler("ZYX", x.ypr).as_matrix()},
        ),
        Case(
            "dcm_to_ypr",
            lambda: qn.dcm_to_ypr(x.C),
            lambda: qn.dcm_to_ypr(x.C, out=x.out3),
            9 + 3,
            {"scipy": quiet(lambda: Rotation.from_matrix(x.C_scipy).as_euler("ZYX"))},
        ),
        *euler_cases(x, SEQS_SHOWN),
        Case(
            "quat_to_rotvec",
            lambda: qn.quat_to_rotvec(q),
            lambda: qn.quat_to_rotvec(q, out=x.out3),
            4 + 3,
            {
                "scipy": lambda: x.r.as_rotvec(),
                "npquat": lambda: npq.as_rotation_vector(x.nq),
                "quaternionic": lambda: x.cq.to_rotation_vector,
            },
        ),
        Case(
            "rotvec_to_quat",
            lambda: qn.rotvec_to_quat(x.rotvec),
            lambda: qn.rotvec_to_quat(x.rotvec, out=x.out4),
            3 + 4,
            {
                "scipy": lambda: Rotation.from_rotvec(x.rotvec).as_quat(),
                "npquat": lambda: npq.from_rotation_vector(x.rotvec),
                "quaternionic": lambda: qc.array.from_rotation_vector(x.rotvec),
            },
        ),
        Case(
            "quat_to_axis_angle",
            lambda: qn.quat_to_axis_angle(q),
            lambda: qn.quat_to_axis_angle(q, out=(x.out3, x.out1)),
            4 + 4,
            {"rowan": lambda: rowan.to_axis_angle(x.wq)},
        ),
        Case(
            "axis_angle_to_quat",
            lambda: qn.axis_angle_to_quat(x.axis, x.angle),
            lambda: qn.axis_angle_to_quat(x.axis, x.angle, out=x.out4),
            4 + 4,
            {"rowan": lambda: rowan.from_axis_angle(x.axis, x.angle)},
        ),
        Case(
            "quat_to_mrp",
            lambda: qn.quat_to_mrp(q),
            lambda: qn.quat_to_mrp(q, out=x.out3),
            4 + 3,
            {"scipy": lambda: x.r.as_mrp()},
        ),
        Case(
            "mrp_to_quat",
            lambda: qn.mrp_to_quat(x.mrp),
            lambda: qn.mrp_to_quat(x.mrp, out=x.out4),
            3 + 4,
            {"scipy": lambda: Rotation.from_mrp(x.mrp).as_quat()},
        ),
        # no peer has Gibbs vectors: the floor alone
        Case(
            "quat_to_gibbs",
            lambda: qn.quat_to_gibbs(q),
            lambda: qn.quat_to_gibbs(q, out=x.out3),
            4 + 3,
        ),
        Case(
            "gibbs_to_quat",
            lambda: qn.gibbs_to_quat(x.gibbs),
            lambda: qn.gibbs_to_quat(x.gibbs, out=x.out4),
            3 + 4,
        ),
        Case(
            "multiply",
            lambda: qn.multiply(p, q),
            lambda: qn.multiply(p, q, out=x.out4),
            8 + 4,
            {
                "scipy": lambda: x.r * x.rp,
                "npquat": lambda: x.np_ * x.nq,
                "quaternionic": lambda: x.cp * x.cq,
                "rowan": lambda: rowan.multiply(x.wq, x.wp),
                "numpy": lambda: numpy_multiply(p, q),
            },
        ),
        Case(
            "to_body",
            lambda: qn.to_body(q, v),
            lambda: qn.to_body(q, v, out=x.out3),
            4 + 3 + 3,
            {
                "scipy": lambda: x.r.apply(v, inverse=True),
                "rowan": lambda: rowan.rotate(rowan.conjugate(x.wq), v),
            },
        ),
        Case(
            "to_ref",
            lambda: qn.to_ref(q, v),
            lambda: qn.to_ref(q, v, out=x.out3),
            4 + 3 + 3,
            {
                "scipy": lambda: x.r.apply(v),
                # (its rotate(v) rotates every vector by every quaternion)
                "quaternionic": lambda: (x.cq * qc.array.from_vector_part(v) * x.cq.conj()).vector,
                "rowan": lambda: rowan.rotate(x.wq, v),
            },
        ),
        Case(
            "normalize",
            lambda: qn.normalize(q),
            lambda: qn.normalize(q, out=x.out4),
            4 + 4,
            {
                "npquat": lambda: x.nq / np.abs(x.nq),
                "quaternionic": lambda: x.cq.normalized,
                "rowan": lambda: rowan.normalize(x.wq),
            },
        ),
        Case(
            "conjugate",
            lambda: qn.conjugate(q),
            lambda: qn.conjugate(q, out=x.out4),
            4 + 4,
            {
                "scipy": lambda: x.r.inv(),
                "npquat": lambda: np.conjugate(x.nq),
                "quaternionic": lambda: x.cq.conjugate(),
                "rowan": lambda: rowan.conjugate(x.wq),
            },
        ),
        Case(
            "angle_between",
            lambda: qn.angle_between(p, q),
            lambda: qn.angle_between(p, q, out=x.out1),
            8 + 1,
            {
                "scipy": lambda: (x.rp.inv() * x.r).magnitude(),
                "npquat": lambda: npq.rotation_intrinsic_distance(x.np_, x.nq),
                "quaternionic": lambda: qc.distance.rotation.intrinsic(x.cp, x.cq),
                "rowan": lambda: rowan.geometry.sym_intrinsic_distance(x.wp, x.wq),
            },
        ),
        Case(
            "slerp",
            lambda: qn.slerp(p, q, t),
            lambda: qn.slerp(p, q, t, out=x.out4),
            8 + 1 + 4,
            {
                "npquat": lambda: np.slerp_vectorized(x.np_, x.nq, t),
                "quaternionic": lambda: qc.slerp(x.cp, x.cq, t),
                "rowan": lambda: rowan.interpolate.slerp(x.wp, x.wq, t),
            },
        ),
        Case(
            "quat_rate",
            lambda: qn.quat_rate(q, v),
            lambda: qn.quat_rate(q, v, out=x.out4),
            4 + 3 + 4,
            {"rowan": lambda: rowan.calculus.derivative(x.wq, v)},
        ),
        Case(
            "body_rate",
            lambda: qn.body_rate(q, x.qdot),
            lambda: qn.body_rate(q, x.qdot, out=x.out3),
            4 + 4 + 3,
        ),
        Case(
            "propagate",
            lambda: qn.propagate(q, v, x.dt),
            lambda: qn.propagate(q, v, x.dt, out=x.out4),
            4 + 3 + 1 + 4,
            {"rowan": lambda: rowan.calculus.integrate(x.wq, v, x.dt[:, None])},
        ),
        Case(
            "propagate rk4",
            lambda: qn.propagate(q, v, x.dt, method="rk4"),
            lambda: qn.propagate(q, v, x.dt, method="rk4", out=x.out4),
            4 + 3 + 1 + 4,
        ),
    ]


def floor_time(nbytes: int, repeat: int = 5) -> float:
    """np.copyto moving nbytes: reading nbytes / 2 and writing as many."""
    src = np.ones(max(nbytes // 16, 1))
    dst = np.empty_like(src)
    return best_time(
        lambda: np.copyto(dst, src), repeat=repeat, number=200 if src.size < 10**4 else 1
    )


Key = tuple[str, str]  # function, dtype


def table() -> tuple[dict[Key, list[float]], dict[Key, str]]:
    """The ns/element table at every size and dtype; returns our time per element at each
    size, and the fastest peer at 10^6 (not plain numpy), by function and dtype."""
    growth: dict[Key, list[float]] = {}
    fastest: dict[Key, str] = {}
    for dtype in (np.float64, np.float32):
        for n in SIZES:
            dt = np.dtype(dtype).name
            print(f"\nN = {n:,}, {dt}")
            print(
                f"{'function':<20}{'ns/elem':>8}{'out=':>7}{'floor':>7}{'/floor':>7}  "
                "peers: ns/elem (peer time / quatnav time)"
            )
            x = Inputs(n, dtype)
            for c in cases(x):
                t, t_out = timed(c.ours, n), timed(c.into, n)
                t_floor = floor_time(c.moved * n * np.dtype(dtype).itemsize)
                cells, best = [], float("inf")
                for peer, fn in c.peers.items() if n in PEER_SIZES else ():
                    t_peer = timed(fn, n, repeat=3)  # some peers take seconds at 10^6
                    cells.append(f"{peer} {t_peer / n * 1e9:.1f} ({t_peer / t:.1f}x)")
                    if n == 10**6 and peer != "numpy" and t_peer < best:
                        best, fastest[c.name, dt] = t_peer, peer
                growth.setdefault((c.name, dt), []).append(t / n)
                print(
                    f"{c.name:<20}{t / n * 1e9:8.2f}{t_out / n * 1e9:7.2f}{t_floor / n * 1e9:7.2f}"
                    f"{t / t_floor:6.1f}x  " + "   ".join(cells)
                )
            del x
    return growth, fastest


def fresh_growth(repeat: int = 5) -> float:
    """ns/element of copying into a new array at 10^7 over 10^6: the kernel's zeroing of
    fresh pages, which every function writing a new output pays as well."""
    per = []
    for n in (10**6, 10**7):
        src = np.ones(4 * n)
        per.append(best_time(lambda src=src: np.copy(src), repeat=repeat) / n)
    return per[1] / per[0]


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def targets(
    growth: dict[Key, list[float]], fastest: dict[Key, str], n: int = 10**6, repeat: int = 7
) -> None:
    """Issue 14's targets at n: each function, its fastest peer of the table, quat_to_ypr
    and the floor timed in turn (best of each). For the Euler sequences the table does
    not show, the peer is scipy, the fastest for the ones it shows."""
    print(
        f"\ntargets at N = {n:,}, new outputs, default threads (timed in turn, best of {repeat}):"
    )
    for dtype in (np.float64, np.float32):
        dt = np.dtype(dtype).name
        x = Inputs(n, dtype)
        ypr = cases(x)[0]
        print(f"\n  {dt}: >= 3x the fastest peer; <= 2x the memory floor")
        for c in cases(x) + euler_cases(x, tuple(s for s in ALL_SEQS if s not in SEQS_SHOWN)):
            src = np.ones(c.moved * n * np.dtype(dtype).itemsize // 16)
            dst = np.empty_like(src)
            fns = [c.ours, lambda dst=dst, src=src: np.copyto(dst, src), ypr.ours]
            peer = fastest.get((c.name, dt), "scipy" if "scipy" in c.peers else None)
            times = best_times(fns + ([c.peers[peer]] if peer else []), repeat=repeat)
            t, t_floor, t_ypr = times[:3]
            cells = [f"{t / t_floor:4.1f}x floor {verdict(t / t_floor <= 2):<6}"]
            if peer:
                ratio = times[3] / t
                cell = f"{ratio:6.1f}x {peer:<12} {verdict(ratio >= 3):<6}"
                if ratio < 3 and times[3] < 3 * t_floor:  # 3x the peer would beat the floor
                    cell += f" (unmeetable: {peer} is {times[3] / t_floor:.1f}x the floor)"
                cells.append(cell)
            else:
                cells.append(f"{'(no peer has it)':<28}")
            if c.name.startswith(("quat_to_euler", "euler_to_quat")):
                cells.append(f"{t / t_ypr:4.2f}x quat_to_ypr (<= 1.5) {verdict(t / t_ypr <= 1.5)}")
            elif c.name == "slerp":
                cells.append(f"{t / t_ypr:4.2f}x quat_to_ypr (<= 3) {verdict(t / t_ypr <= 3)}")
            print(f"  {c.name:<20}{t / n * 1e9:6.2f} ns  " + "  ".join(cells))
        del x
    print(
        "\n  cost growth, ns/elem at 10^7 over 10^6 (target <= 1.5); a new output's floor, "
        f"np.copyto into a fresh array of 32 bytes an element, grows {fresh_growth():.2f}x"
    )
    for (name, dt), per in growth.items():
        ratio = per[2] / per[1]
        cells = f"{per[1] * 1e9:6.2f} -> {per[2] * 1e9:6.2f}  {ratio:4.2f}x {verdict(ratio <= 1.5)}"
        print(f"    {name:<20}{dt:<8}{cells}")


def single_call() -> None:
    """One quaternion through the public function: the Python and gufunc overheads."""
    one = qn.random(1, np.random.default_rng(1))[0]
    four = np.ones(4)
    t_deg, t_rad, t_gufunc, t_sqrt = (
        t / 20000
        for t in best_times(
            [
                lambda: [qn.quat_to_ypr(one, degrees=True) for _ in range(20000)],
                lambda: [qn.quat_to_ypr(one) for _ in range(20000)],
                lambda: [_ext.quat_to_ypr(one) for _ in range(20000)],
                lambda: [np.sqrt(four) for _ in range(20000)],
            ],
            repeat=7,
        )
    )
    t_scipy = best_time(lambda: Rotation.from_quat(one).as_euler("ZYX"), number=2000)
    print(
        f"\nsingle call: quat_to_ypr(q, degrees=True) {t_deg * 1e6:.2f} us (target <= 0.6: "
        f"{verdict(t_deg <= 0.6e-6)}); without degrees {t_rad * 1e6:.2f} us; the bare gufunc "
        f"{t_gufunc * 1e6:.2f} us; np.sqrt of 4 values {t_sqrt * 1e6:.2f} us; scipy "
        f"{t_scipy * 1e6:.1f} us ({t_scipy / t_rad:.0f}x)"
    )


def main() -> None:
    print(
        f"quatnav batch code: {_ext.batch_isa()}, {qn.get_num_threads()} threads; "
        "ratio = peer time / quatnav time (new output);\n'out=' writes into an existing "
        "array; floor = np.copyto moving the same bytes; best of several repeats in this run"
    )
    targets(*table())
    single_call()


if __name__ == "__main__":
    main()
