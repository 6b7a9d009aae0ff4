#!/usr/bin/env python3
"""Write the reference Jacobians, tests/reference/data/jacobians_<function>.txt.

Each Jacobian is mpmath's numerical derivative (mp.diff, central differences at
working precision well beyond 50 digits) of the 50-digit reference function of
generate.py, on a subset of generate.py's inputs (the first case of each named group,
float64 and float32): the plain derivative in R^n, the normalization of q included.
Where no derivative exists (exact gimbal lock, exactly 180 degrees for the rotation
vector and the MRP), the outputs are written as nan. The format is generate.py's; the
Jacobian's entries follow in row-major order (d out_i / d in_k at column i * nin + k,
two-input functions with the first input's columns first). Deterministic.

Run: python tests/reference/generate_jacobians.py
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import generate as g
from mpmath import mp, mpf

SEED = 20261220
DATA = Path(__file__).resolve().parent / "data"
Vec = list[mpf]
Case = tuple[str, tuple[float, ...]]


def wrap(a: mpf) -> mpf:
    """a in (-pi, pi]: angle differences across the cut of atan2."""
    return a - 2 * mp.pi * mp.nint(a / (2 * mp.pi))


def jacobian(
    f: Callable[[Vec], Vec], x: Sequence[float], sizes: Sequence[int], angles: bool = False
) -> list[mpf]:
    """Row-major d f_i / d x_k by mp.diff of t -> f(x + t s e_k) at t = 0, over s: the
    step is relative to s, the largest magnitude of the input (of `sizes`) that x_k is
    part of (or 1 for a zero input). With `angles` of the difference to f(x), folded into
    (-pi, pi]."""
    x0 = [mpf(v) for v in x]
    f0 = f(x0)
    scale: list[mpf] = []
    for n in sizes:
        part_of = x0[len(scale) : len(scale) + n]
        scale += [max(abs(v) for v in part_of) or mpf(1)] * n
    cols = []
    for k in range(len(x0)):

        def part(t: mpf, i: int, k: int = k) -> mpf:
            y = list(x0)
            y[k] += t * scale[k]
            d = f(y)[i] - f0[i]
            return wrap(d) if angles else d

        cols.append([mp.diff(lambda t, i=i: part(t, i), 0) / scale[k] for i in range(len(f0))])
    return [cols[k][i] for i in range(len(f0)) for k in range(len(x0))]


# --- the functions, as the core computes them (q treated as q/|q|) ---------------------


def ypr(q: Vec) -> Vec:
    return g.ypr_of_dcm(g.quat_to_dcm_mp(q), lock=False)  # atan2 is scale-free


def dcm(q: Vec) -> Vec:
    n2 = sum(v * v for v in q)
    return [c / n2 for c in g.flat(g.quat_to_dcm_mp(q))]


def rotvec(q: Vec) -> Vec:
    aa = g.quat_to_axis_angle_ref(q)
    return [a * aa[3] for a in aa[:3]]


def rotvec_quat(r: Vec) -> Vec:
    theta = mp.sqrt(sum(v * v for v in r))
    if theta == 0:
        return [mpf(0), mpf(0), mpf(0), mpf(1)]
    return g.aa_quat([v / theta for v in r], theta)


def rotate(x: Vec, transpose: bool) -> Vec:
    c = dcm(x[:4])
    return [
        sum(c[3 * j + i if transpose else 3 * i + j] * x[4 + j] for j in range(3)) for i in range(3)
    ]


FUNCTIONS: dict[str, tuple[Callable[[Vec], Vec], int, int]] = {
    # name: function, inputs, outputs
    "quat_to_ypr": (ypr, 4, 3),
    "ypr_to_quat": (g.ypr_to_quat_ref, 3, 4),
    "quat_to_dcm": (dcm, 4, 9),
    "quat_to_rotvec": (rotvec, 4, 3),
    "rotvec_to_quat": (rotvec_quat, 3, 4),
    "quat_to_mrp": (g.quat_to_mrp_ref, 4, 3),
    "mrp_to_quat": (g.mrp_to_quat_ref, 3, 4),
    "to_body": (lambda x: rotate(x, False), 7, 3),
    "to_ref": (lambda x: rotate(x, True), 7, 3),
    "multiply": (lambda x: g.hamilton(x[4:], x[:4]), 8, 4),  # multiply(p, q) is q p
    "quat_rate": (lambda x: g.quat_rate_ref(x[:4], x[4:]), 7, 4),
}


def undefined(name: str, x: Sequence[float]) -> bool:
    """Where the function has no derivative: exact gimbal lock, or w == 0 (180 degrees)
    where the rotation vector and the MRP jump to their negatives."""
    if name == "quat_to_ypr":
        raw = g.dcm_raw_exact(x)
        return raw[0][0] == 0 and raw[0][1] == 0
    return name in ("quat_to_rotvec", "quat_to_mrp") and x[3] == 0


def first_of_groups(cases: Sequence[Case], every: int = 1) -> list[Case]:
    """The first case of each label group (the label without its last '_' part), and of
    those every `every`-th."""
    seen: dict[str, Case] = {}
    for label, x in cases:
        seen.setdefault(label.rsplit("_", 1)[0], (label, x))
    return list(seen.values())[::every]


def inputs(rng: random.Random) -> dict[str, list[Case]]:
    quats = first_of_groups(g.quaternion_cases(g.F64, rng, 4)) + first_of_groups(
        g.quaternion_cases(g.F32, rng, 2), 3
    )
    yprs = g.ypr_cases(g.F64, rng, 4)[::4] + g.ypr_cases(g.F32, rng, 2)[::8]
    rotvecs = (
        g.vector_cases(g.F64, rng, ("1e-12", "1e-3", "0.1", "0.25", "1", "3.1415", "10"), 6, 3.0)[
            ::2
        ]
        + g.vector_cases(g.F32, rng, ("1e-6", "0.25", "3"), 3, 3.0)[::2]
    )
    mrps = g.vector_cases(g.F64, rng, ("1e-12", "0.5", "1", "2", "1e5"), 6, 1.0)[::2]
    mrps += g.vector_cases(g.F32, rng, ("1e-6", "1", "1e5"), 3, 1.0)[::2]
    few = quats[::4]

    def pairs(second: Callable[[g.Prec], Sequence[float]]) -> list[Case]:
        out = []
        for label, q in few:
            p = g.F32 if label.startswith(g.F32.prefix) else g.F64
            out.append((label, (*q, *second(p))))
        return out

    def vector(p: g.Prec) -> tuple[float, ...]:
        return p.vec(a * g.uniform(rng, 0.1, 10) for a in g.rand_axis(rng))

    def quaternion(p: g.Prec) -> tuple[float, ...]:
        return p.vec(g.rand_unit_quat(rng))

    rates = g.quat_rate_cases(g.F64, rng, 6)[::2] + g.quat_rate_cases(g.F32, rng, 3)[::3]
    return {
        "quat_to_ypr": quats,
        "ypr_to_quat": yprs,
        "quat_to_dcm": quats[::2],
        "quat_to_rotvec": quats,
        "rotvec_to_quat": rotvecs,
        "quat_to_mrp": quats,
        "mrp_to_quat": mrps,
        "to_body": pairs(vector),
        "to_ref": pairs(vector),
        "multiply": pairs(quaternion),
        "quat_rate": rates,
    }


def write(
    name: str, nin: int, nout: int, rows: list[tuple[str, tuple[float, ...], list[mpf]]]
) -> int:
    lines = [
        "# label "
        + " ".join(f"x{k}" for k in range(nin))
        + " "
        + " ".join(f"J{i}_{k}" for i in range(nout) for k in range(nin)),
        f"# inputs {nin} outputs {nin * nout}; inputs exact (float repr), outputs mp.diff of"
        f" {mp.dps}-digit references as float reprs, nan where no derivative exists",
        f"# the Jacobian of {name}, row-major: J{{i}}_{{k}} = d out_i / d x_k",
        "# written by tests/reference/generate_jacobians.py; do not edit",
    ]
    for label, x, jac in rows:
        lines.append(
            " ".join([label, *(repr(float(v)) for v in x), *(repr(float(v)) for v in jac)])
        )
    (DATA / f"jacobians_{name}.txt").write_text("\n".join(lines) + "\n")
    return len(rows)


def main() -> None:
    start = time.perf_counter()
    mp.dps = g.mp.dps
    rng = random.Random(SEED)
    counts = {}
    for name, cases in inputs(rng).items():
        f, nin, nout = FUNCTIONS[name]
        rows = []
        for label, x in cases:
            if undefined(name, x):
                jac = [mpf("nan")] * (nin * nout)
            else:
                sizes = (4, nin - 4) if nin > 4 else (nin,)
                jac = jacobian(f, x, sizes, angles=name == "quat_to_ypr")
            rows.append((label, x, jac))
        counts[name] = write(name, nin, nout, rows)
    total = sum(counts.values())
    print(f"{total} rows in {len(counts)} tables, {time.perf_counter() - start:.1f} s: {counts}")


if __name__ == "__main__":
    main()
