#!/usr/bin/env python3
"""Write the reference tables of rotation_between and power in tests/reference/data/.

align_rotation_between.txt: the smallest rotation taking the direction of a (v_ref) to
that of b (v_body), q = [b x a, |a||b| + a.b] normalized, with the scalar part taken as
|b x a|^2 / (|a||b| - a.b) beyond 90 degrees (the same number, exact at 50 digits), and
at exactly 180 degrees the axis rule of qn_rotation_between: unit(a x e_k), k the axis of
a's smallest |component| (the first of equal ones), first non-zero component positive.
align_power.txt: [e sin(t theta/2), cos(t theta/2)] for the canonical q/|q| (w >= 0, at
w == 0 the first non-zero component positive) of angle theta and axis e.

Same rules as generate.py, whose helpers it uses: mpmath at 50 digits from the exact
float inputs, deterministic (random.Random(SEED).random() only), self-checks first.

Run: python tests/reference/generate_align.py
"""

from __future__ import annotations

import random
from collections.abc import Sequence

# run as a script from any folder: its own folder, with generate.py, is on sys.path
from generate import (
    CHECK_TOL,
    EPSILONS,
    F32,
    F64,
    Prec,
    aa_quat,
    check,
    hamilton,
    max_diff,
    normalized,
    quat_to_dcm_mp,
    rand_axis,
    rand_unit_quat,
    uniform,
    write_table,
)
from mpmath import mp, mpf

SEED = 20261220
Row = tuple[str, Sequence[float], Sequence[mpf]]


def cross(a: Sequence[mpf], b: Sequence[mpf]) -> list[mpf]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a: Sequence[mpf], b: Sequence[mpf]) -> mpf:
    return sum((x * y for x, y in zip(a, b, strict=True)), mpf(0))


def canonical(q: Sequence[mpf]) -> list[mpf]:
    """q with w > 0, or at w == 0 its first non-zero component positive."""
    first = next(v for v in (q[3], *q[:3]) if v != 0)
    return [v if first > 0 else -v for v in q]


def rotation_between_ref(a_in: Sequence[float], b_in: Sequence[float]) -> list[mpf]:
    a, b = [mpf(v) for v in a_in], [mpf(v) for v in b_in]
    c = cross(b, a)  # exact: products of floats fit in 50 digits
    nab = mp.sqrt(dot(a, a) * dot(b, b))
    d = dot(a, b)
    if d >= 0:
        w = nab + d
    elif any(c):
        w = dot(c, c) / (nab - d)
    else:  # exactly 180 degrees
        k = min(range(3), key=lambda i: (abs(a[i]), i))
        e = [mpf(int(i == k)) for i in range(3)]
        c, w = cross(a, e), mpf(0)
    return canonical(normalized([*c, w]))


def power_ref(q_in: Sequence[float], t: float) -> list[mpf]:
    q = canonical(normalized(q_in))
    s = mp.sqrt(dot(q[:3], q[:3]))
    if s == 0:
        return [mpf(0), mpf(0), mpf(0), mpf(1)]
    theta = 2 * mp.atan2(s, q[3])
    return aa_quat([v / s for v in q[:3]], mpf(t) * theta)


def to_body(q: Sequence[mpf], v: Sequence[mpf]) -> list[mpf]:
    c = quat_to_dcm_mp(q)
    return [dot(row, v) for row in c]


def angle(a: Sequence[mpf], b: Sequence[mpf]) -> mpf:
    return mp.atan2(mp.sqrt(dot(cross(a, b), cross(a, b))), dot(a, b))


def check_rotation_between(label: str, a: Sequence[float], b: Sequence[float]) -> list[mpf]:
    q = rotation_between_ref(a, b)
    ua, ub = normalized(a), normalized(b)
    check(max_diff(to_body(q, ua), ub) < CHECK_TOL, f"{label}: to_body(q, a) == b")
    rot = 2 * mp.atan2(mp.sqrt(dot(q[:3], q[:3])), q[3])
    check(abs(rot - angle(ua, ub)) < CHECK_TOL, f"{label}: smallest angle")
    check(q[3] >= 0, f"{label}: w >= 0")
    return q


def check_power(label: str, q: Sequence[float], t: float) -> list[mpf]:
    r = power_ref(q, t)
    one = power_ref(q, 1.0)
    check(max_diff(one, canonical(normalized(q))) < CHECK_TOL, f"{label}: power(q, 1)")
    half = power_ref(q, t / 2)
    # hamilton(h, h): the composition of a rotation about one axis with itself
    check(max_diff(hamilton(half, half), r) < CHECK_TOL, f"{label}: power(q, t/2)^2")
    return r


def rotate(v: Sequence[mpf], axis: Sequence[mpf], ang: mpf) -> list[mpf]:
    """v rotated actively by ang about the unit axis (to_ref of the axis-angle q)."""
    c = quat_to_dcm_mp(aa_quat(axis, ang))
    return [sum(c[j][i] * v[j] for j in range(3)) for i in range(3)]


def rotation_between_rows(p: Prec, rng: random.Random) -> list[Row]:
    rows: list[Row] = []
    big, tiny = ("1e30", "1e-30") if p.is32 else ("1e200", "1e-200")

    def add(label: str, a: Sequence[mpf | float], b: Sequence[mpf | float]) -> None:
        av, bv = p.vec(a), p.vec(b)
        rows.append((p.prefix + label, (*av, *bv), check_rotation_between(label, av, bv)))

    z, y, x = [0, 0, 1.0], [0, 1.0, 0], [1.0, 0, 0]
    add("z_to_y", z, y)
    add("z_to_z", z, z)
    add("z_to_3z", z, [0, 0, 3.0])
    add("z_to_minus_z", z, [0, 0, -1.0])
    add("x_to_minus_x", x, [-1.0, 0, 0])
    add("y_to_minus_y", y, [0, -1.0, 0])
    add("xy_to_minus_xy", [1.0, 1.0, 0], [-1.0, -1.0, 0])  # a tie: the first smallest
    add("ones_to_minus_ones", [1.0, 1.0, 1.0], [-1.0, -1.0, -1.0])
    add("scaled_180", [1.0, 2.0, 3.0], [-2.0, -4.0, -6.0])
    for k in range(20):
        add(f"random_{k}", rand_axis(rng), [uniform(rng, 0.1, 10) * v for v in rand_axis(rng)])
    for k in range(4):
        a = p.vec(rand_axis(rng))
        add(f"exact180_{k}", a, [-2 * v for v in a])
    for eps in (*EPSILONS, "1e-15"):
        for k in range(3):
            a = rand_axis(rng)
            b = rotate(a, rand_axis(rng), mpf(eps))
            add(f"parallel_{eps}_{k}", a, [uniform(rng, 0.5, 2) * v for v in b])
            a = rand_axis(rng)
            b = rotate(a, rand_axis(rng), mpf(eps))
            add(f"antiparallel_{eps}_{k}", a, [-uniform(rng, 0.5, 2) * v for v in b])
    for k in range(3):
        add(
            f"scale_{big}_{k}",
            [mpf(big) * v for v in rand_axis(rng)],
            [mpf(tiny) * v for v in rand_axis(rng)],
        )
    add("tiny_cross_parallel", [1.0, mpf(tiny), 0], [1.0, 3 * mpf(tiny), 0])
    add("tiny_cross_antiparallel", [1.0, mpf(tiny), 0], [-1.0, 3 * mpf(tiny), 0])
    return rows


def power_rows(p: Prec, rng: random.Random) -> list[Row]:
    rows: list[Row] = []
    big, tiny = ("1e30", "1e-30") if p.is32 else ("1e200", "1e-200")

    def add(label: str, q: Sequence[mpf | float], t: float) -> None:
        qv, tv = p.vec(q), p.rnd(t)
        rows.append((p.prefix + label, (*qv, tv), check_power(label, qv, tv)))

    yaw90 = aa_quat([mpf(0), mpf(0), mpf(1)], mp.pi / 2)
    for t in (0.0, 1.0, -1.0, 0.5, 2.0, 1 / 3, -0.25):
        add(f"yaw90_t{t:g}", yaw90, t)
    add("yaw90_negated_t0.5", [-v for v in yaw90], 0.5)
    add("identity_t0.5", [0, 0, 0, 1.0], 0.5)
    add("minus_identity_t0.5", [0, 0, 0, -1.0], 0.5)
    add("x180_t0.5", [1.0, 0, 0, 0], 0.5)
    add("minus_x180_t0.5", [-1.0, 0, 0, 0], 0.5)
    add("xyz180_negzero_t0.25", [-1.0, 1.0, 1.0, -0.0], 0.25)
    for k in range(24):
        add(f"random_{k}", rand_unit_quat(rng), float(uniform(rng, -2, 3)))
    for eps in ("1e-12", "1e-20", "1e-100", "1e-300") if not p.is32 else ("1e-6", "1e-20"):
        for t in (0.5, 3.0):
            e = rand_axis(rng)
            add(f"tiny_{eps}_t{t:g}", [mpf(eps) * v for v in e] + [mpf(1)], t)
    for w in ("1e-9", "-1e-9", "1e-3"):
        e = rand_axis(rng)
        add(f"near180_w{w}", [*e, mpf(w)], 0.5)
    for s in (big, tiny):
        add(f"scale_{s}", [mpf(s) * v for v in rand_unit_quat(rng)], 0.75)
    return rows


def main() -> None:
    rng = random.Random(SEED)
    n = write_table(
        "align_rotation_between",
        ["a0", "a1", "a2", "b0", "b1", "b2"],
        ["q0", "q1", "q2", "q3"],
        [*rotation_between_rows(F64, rng), *rotation_between_rows(F32, rng)],
        [
            "q: the smallest rotation with to_body(q, a/|a|) == b/|b|, canonical (w >= 0)",
            "exactly 180 degrees: axis unit(a x e_k), k of a's first smallest |component|",
        ],
        script="generate_align.py",
    )
    m = write_table(
        "align_power",
        ["q0", "q1", "q2", "q3", "t"],
        ["r0", "r1", "r2", "r3"],
        [*power_rows(F64, rng), *power_rows(F32, rng)],
        ["r: the rotation by t times the angle of the canonical q/|q| about its axis"],
        script="generate_align.py",
    )
    print(f"align_rotation_between.txt: {n} rows, align_power.txt: {m} rows")


if __name__ == "__main__":
    main()
