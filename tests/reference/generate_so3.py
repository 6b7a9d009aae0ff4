#!/usr/bin/env python3
"""Write the reference tables of the SO(3) Jacobians and the attitude uncertainty
conversions: tests/reference/data/so3_jacobians.txt, so3_ypr_error_jacobian.txt and
so3_ypr_cov.txt.

mpmath at 50 digits from the exact float64 (or float32-representable) inputs, in the
conventions of docs/CONVENTIONS.md. The body-frame error delta_theta of an attitude
q_est is defined by q_true = multiply(rotvec_to_quat(delta_theta), q_est), with
multiply(p, q) the Hamilton product q p.

- J_r(phi) is summed from its series, sum_k (-[phi x])^k / (k + 1)! (Sola et al. 2018,
  eq. 143), J_l(phi) = J_r(-phi), the inverses by matrix inversion; the script checks
  them against the closed forms (the inverse's with cot(theta/2)) and, on every fifth
  row, against numerical differentiation of the exponential itself.
- M = d delta_theta / d(yaw, pitch, roll) is written from mpmath's numerical
  differentiation of the composition delta_theta(ypr + h e_j) =
  quat_to_rotvec(multiply(ypr_to_quat(ypr + h e_j), conjugate(ypr_to_quat(ypr)))),
  checked against the 3-2-1 rate matrix.
- cov_error = M cov M^T and cov_ypr = M^-1 cov M^-T for the same symmetric cov.

Deterministic (random.Random with a fixed seed, mpmath rounding). Run:
python tests/reference/generate_so3.py
"""

from __future__ import annotations

import random
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from mpmath import mp, mpf

sys.path.insert(0, str(Path(__file__).resolve().parent))
from generate import (
    F32,
    F64,
    Prec,
    check,
    hamilton,
    rand_axis,
    uniform,
    write_table,
    ypr_quat_mp,
)

mp.dps = 50
SEED = 20261217
TOL = mpf("1e-40")

Mat = list[list[mpf]]
Row = tuple[str, Sequence[float], Sequence[mpf]]


def skew(v: Sequence[mpf]) -> Mat:
    """[v x], with [v x] w = v x w."""
    x, y, z = v
    return [[mpf(0), -z, y], [z, mpf(0), -x], [-y, x, mpf(0)]]


def flat(a: Mat | mp.matrix) -> list[mpf]:
    """Row-major entries of a nested list or an mpmath matrix."""
    if isinstance(a, mp.matrix):
        return [a[i, j] for i in range(3) for j in range(3)]
    return [a[i][j] for i in range(3) for j in range(3)]


def max_abs(a: Sequence[mpf]) -> mpf:
    return max(abs(v) for v in a)


def rel_diff(a: Sequence[mpf], b: Sequence[mpf]) -> mpf:
    return max_abs([x - y for x, y in zip(a, b, strict=True)]) / max(max_abs(b), mpf(1))


def right_jacobian_series(phi: Sequence[float]) -> mp.matrix:
    """sum_k (-[phi x])^k / (k + 1)!, summed until the terms are below 1e-70."""
    with mp.workdps(90):
        k_neg = -mp.matrix(skew([mpf(v) for v in phi]))
        total, term, k = mp.eye(3), mp.eye(3), 0
        while True:
            k += 1
            term = term * k_neg / (k + 1)
            total += term
            if mp.mnorm(term, 1) < mpf("1e-70") and k > 4:
                return total


def closed_forms(phi: Sequence[float]) -> tuple[mp.matrix, mp.matrix]:
    """J_r and J_r^-1 by the closed forms of Barfoot (2017) and Sola et al. (2018)."""
    with mp.workdps(90):
        v = [mpf(x) for x in phi]
        t = mp.sqrt(sum(x * x for x in v))
        k = mp.matrix(skew(v))
        if t == 0:
            return mp.eye(3), mp.eye(3)
        jr = mp.eye(3) - (1 - mp.cos(t)) / t**2 * k + (t - mp.sin(t)) / t**3 * k * k
        jr_inv = mp.eye(3) + k / 2 + (1 / t**2 - mp.cot(t / 2) / (2 * t)) * k * k
        return jr, jr_inv


def quat_mp(r: Sequence[mpf]) -> list[mpf]:
    """rotvec_to_quat: [e sin(t/2), cos(t/2)]."""
    t = mp.sqrt(sum(x * x for x in r))
    if t == 0:
        return [mpf(0), mpf(0), mpf(0), mpf(1)]
    return [x / t * mp.sin(t / 2) for x in r] + [mp.cos(t / 2)]


def rotvec_mp(q: Sequence[mpf]) -> list[mpf]:
    """quat_to_rotvec of a unit quaternion near the identity."""
    n = mp.sqrt(sum(x * x for x in q[:3]))
    if n == 0:
        return [mpf(0)] * 3
    return [x * 2 * mp.atan2(n, q[3]) / n for x in q[:3]]


def conj(q: Sequence[mpf]) -> list[mpf]:
    return [-q[0], -q[1], -q[2], q[3]]


def multiply(p: Sequence[mpf], q: Sequence[mpf]) -> list[mpf]:
    """quatnav's multiply(p, q): quat_to_dcm(p) @ quat_to_dcm(q), Hamilton's q p."""
    return hamilton(q, p)


def derivative_columns(f: Callable[[mpf], list[mpf]]) -> Mat:
    """d f_i / d x_j at 0 for f of a 3-vector offset h e_j (f(j, h))."""
    cols = [[mp.diff(lambda h, i=i, j=j: f(j, h)[i], 0) for i in range(3)] for j in range(3)]
    return [[cols[j][i] for j in range(3)] for i in range(3)]


def body_error_of_perturbation(phi: Sequence[float]) -> Mat:
    """d/dd quat_to_rotvec(multiply(Exp(phi + d), conjugate(Exp(phi)))): J_r by its
    defining identity."""
    base = [mpf(v) for v in phi]
    q0 = conj(quat_mp(base))

    def f(j: int, h: mpf) -> list[mpf]:
        r = [base[k] + (h if k == j else 0) for k in range(3)]
        return rotvec_mp(multiply(quat_mp(r), q0))

    return derivative_columns(f)


def ypr_error_jacobian_mp(ypr: Sequence[float]) -> Mat:
    base = [mpf(v) for v in ypr]
    q0 = conj(ypr_quat_mp(base))

    def f(j: int, h: mpf) -> list[mpf]:
        a = [base[k] + (h if k == j else 0) for k in range(3)]
        return rotvec_mp(multiply(ypr_quat_mp(a), q0))

    return derivative_columns(f)


def rate_matrix(ypr: Sequence[float]) -> Mat:
    """The 3-2-1 matrix from yaw/pitch/roll rates to body rates."""
    _, p, r = (mpf(v) for v in ypr)
    sp, cp, sr, cr = mp.sin(p), mp.cos(p), mp.sin(r), mp.cos(r)
    return [[-sp, mpf(0), mpf(1)], [cp * sr, cr, mpf(0)], [cp * cr, -sr, mpf(0)]]


# --- inputs ---------------------------------------------------------------------------------


def rotvec_cases(p: Prec, rng: random.Random, n_random: int) -> list[tuple[str, tuple]]:
    pi = mp.pi
    angles = {
        "zero": mpf(0),
        "tiny_1e-300": mpf("1e-300") if not p.is32 else mpf("1e-30"),
        "small_1e-8": mpf("1e-8"),
        "small_1e-5": mpf("1e-5"),
        "small_1e-3": mpf("1e-3"),
        "series_below": mpf("0.4999999"),
        "series_above": mpf("0.5000001"),
        "moderate_1": mpf(1),
        "moderate_2": mpf(2),
        "nearpi_1e-4": pi - mpf("1e-4"),
        "nearpi_1e-8": pi - mpf("1e-8"),
        "pi": pi,
        "beyondpi_1e-6": pi + mpf("1e-6"),
        "large_5": mpf(5),
        "below2pi_0.5": 2 * pi - mpf("0.5"),
    }
    cases = []
    for name, t in angles.items():
        for k in range(2):
            axis = rand_axis(rng)
            cases.append((f"{p.prefix}{name}_{k}", p.vec(a * t for a in axis)))
    for name, axis in (("x", (1, 0, 0)), ("y", (0, 1, 0)), ("z", (0, 0, 1))):
        cases.append((f"{p.prefix}axis_{name}_1", p.vec(mpf(a) for a in axis)))
        cases.append((f"{p.prefix}axis_{name}_pi", p.vec(mpf(-a) * pi for a in axis)))
    for k in range(n_random):
        t = uniform(rng, 0, pi)
        cases.append((f"{p.prefix}random_{k}", p.vec(a * t for a in rand_axis(rng))))
    return cases


def ypr_cases(p: Prec, rng: random.Random, n_random: int, lock: bool) -> list[tuple[str, tuple]]:
    half_pi = mp.pi / 2
    cases = [
        (f"{p.prefix}zero", (0.0, 0.0, 0.0)),
        (f"{p.prefix}yaw_only", p.vec([mpf("0.7"), 0, 0])),
        (f"{p.prefix}pitch_60", p.vec([mpf("-2.0"), mp.pi / 3, mpf("0.4")])),
        (f"{p.prefix}roll_180", p.vec([mpf("1.0"), mpf("-0.3"), mp.pi])),
    ]
    if lock:
        cases += [
            (f"{p.prefix}lock_pos", (0.3, p.rnd(half_pi), -1.1)),
            (f"{p.prefix}lock_neg", (-2.0, -p.rnd(half_pi), 0.5)),
            (f"{p.prefix}nearlock_1e-6", p.vec([mpf("2.5"), half_pi - mpf("1e-6"), mpf(1)])),
        ]
    for k in range(n_random):
        ypr = [uniform(rng, -mp.pi, mp.pi), uniform(rng, -1.5, 1.5), uniform(rng, -mp.pi, mp.pi)]
        cases.append((f"{p.prefix}random_{k}", p.vec(ypr)))
    return cases


def random_cov(p: Prec, rng: random.Random) -> tuple[float, ...]:
    """A symmetric positive definite 3x3, rounded symmetric: L L^T with a random L."""
    low = [
        [uniform(rng, -1, 1) if j < i else uniform(rng, 0.1, 1) if j == i else 0 for j in range(3)]
        for i in range(3)
    ]
    cov = [[sum(low[i][k] * low[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    return tuple(p.rnd(cov[min(i, j)][max(i, j)]) for i in range(3) for j in range(3))


# --- the tables -----------------------------------------------------------------------------


def jacobian_rows(cases: list[tuple[str, tuple]]) -> list[Row]:
    rows = []
    for n, (label, phi) in enumerate(cases):
        jr = right_jacobian_series(phi)
        jl = right_jacobian_series([-v for v in phi])
        jr_inv, jl_inv = mp.inverse(jr), mp.inverse(jl)
        if "tiny" not in label:  # (t - sin t) / t^3 would need 600 digits there
            cf_jr, cf_jr_inv = closed_forms(phi)
            check(rel_diff(flat(cf_jr), flat(jr)) < TOL, f"J_r form {label}")
            check(
                rel_diff(flat(cf_jr_inv), flat(jr_inv)) < TOL,
                f"J_r^-1 closed form {label}",
            )
        check(rel_diff(flat(jl), flat(jr.T)) < TOL, f"J_l = J_r^T {label}")
        if n % 5 == 0 and "tiny" not in label:
            by_identity = body_error_of_perturbation(phi)
            check(rel_diff(flat(by_identity), flat(jr)) < mpf("1e-30"), f"J_r {label}")
        out = [*flat(jr), *flat(jl), *flat(jr_inv), *flat(jl_inv)]
        rows.append((label, phi, out))
    return rows


def ypr_jacobian_rows(cases: list[tuple[str, tuple]]) -> list[Row]:
    rows = []
    for label, ypr in cases:
        m = ypr_error_jacobian_mp(ypr)
        check(rel_diff(flat(m), flat(rate_matrix(ypr))) < mpf("1e-30"), f"M {label}")
        rows.append((label, ypr, flat(m)))
    return rows


def cov_rows(cases: list[tuple[str, tuple]], p: Prec, rng: random.Random) -> list[Row]:
    rows = []
    for label, ypr in cases:
        cov = random_cov(p, rng)
        s = mp.matrix(3, 3)
        for i in range(3):
            for j in range(3):
                s[i, j] = mpf(cov[3 * i + j])
        m = mp.matrix(rate_matrix(ypr))
        m_inv = mp.inverse(m)
        fwd, back = m * s * m.T, m_inv * s * m_inv.T
        check(rel_diff(flat(m_inv * fwd * m_inv.T), flat(s)) < TOL, f"cov round trip {label}")
        out = flat(fwd) + flat(back)
        rows.append((label, (*ypr, *cov), out))
    return rows


def mat_cols(name: str) -> list[str]:
    return [f"{name}{i}{j}" for i in range(3) for j in range(3)]


def main() -> None:
    start = time.perf_counter()
    rng = random.Random(SEED)
    counts = {}
    phis = rotvec_cases(F64, rng, 40) + rotvec_cases(F32, rng, 10)
    counts["so3_jacobians"] = write_table(
        "so3_jacobians",
        ["phi0", "phi1", "phi2"],
        mat_cols("jr") + mat_cols("jl") + mat_cols("jrinv") + mat_cols("jlinv"),
        jacobian_rows(phis),
        [
            "right and left Jacobians of the rotation-vector exponential and their inverses,"
            " row-major; Exp(phi + d) ~= multiply(Exp(J_r d), Exp(phi)) in quatnav's multiply",
        ],
        script="generate_so3.py",
    )
    yprs = ypr_cases(F64, rng, 30, True) + ypr_cases(F32, rng, 10, True)
    counts["so3_ypr_error_jacobian"] = write_table(
        "so3_ypr_error_jacobian",
        ["yaw", "pitch", "roll"],
        mat_cols("m"),
        ypr_jacobian_rows(yprs),
        ["M = d delta_theta / d(yaw, pitch, roll) by mpmath differentiation of the composition"],
        script="generate_so3.py",
    )
    cov = cov_rows(ypr_cases(F64, rng, 30, False), F64, rng)
    cov += cov_rows(ypr_cases(F32, rng, 10, False), F32, rng)
    counts["so3_ypr_cov"] = write_table(
        "so3_ypr_cov",
        ["yaw", "pitch", "roll", *mat_cols("cov")],
        mat_cols("err") + mat_cols("ypr"),
        cov,
        ["err = M cov M^T and ypr = M^-1 cov M^-T for the same symmetric cov (row-major)"],
        script="generate_so3.py",
    )
    for name, n in counts.items():
        print(f"{name:24s} {n:4d} rows")
    print(f"generated in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
