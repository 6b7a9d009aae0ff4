#!/usr/bin/env python3
"""Write the high-precision reference tables in tests/reference/data/.

Every output is computed with mpmath at 50 significant digits from the exact
float64 (or float32-representable) input, in the conventions of
docs/CONVENTIONS.md (AN002: scalar-last quaternion [x, y, z, w], DCM maps NED
vectors to body, 3-2-1 yaw/pitch/roll). The script asserts its own formulas
against each other before it writes anything. Deterministic: it draws only from
random.Random(SEED).random(), whose stream Python guarantees across versions,
and rounds through mpmath, which rounds correctly on every platform.

Run: python tests/reference/generate.py
"""

from __future__ import annotations

import math
import random
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
from mpmath import mp, mpf

mp.dps = 50
SEED = 20240613
DATA = Path(__file__).resolve().parent / "data"
OUT_DIGITS = 20
CHECK_TOL = mpf("1e-40")  # self-consistency of the 50-digit formulas

Mat = list[list[mpf]]
Row = tuple[str, Sequence[float], Sequence[mpf]]

EPSILONS = ("1e-12", "1e-9", "1e-6", "1e-3")
HEADINGS = (
    (0.0, 0.0),
    (0.3, -1.2),
    (2.5, 2.9),
    (-3.0, 0.7),
    (1.0, 1.0),
    (-2.0, -2.0),
    (3.1, -3.1),
    (-0.4, 2.2),
)


# --- rounding to the input precision ----------------------------------------------------------


@dataclass(frozen=True)
class Prec:
    """How generated inputs are rounded: float64, or float32 (labels prefixed 'f32_')."""

    prefix: str
    is32: bool

    def rnd(self, x: mpf | float) -> float:
        if isinstance(x, float) and x == 0:
            return x  # keeps -0.0, which mpmath has not
        v = float(mpf(x))  # mpmath rounds to nearest, the same on every platform
        return float(np.float32(v)) if self.is32 else v

    def up(self, x: float) -> float:
        """Next representable number above x in this precision."""
        if self.is32:
            return float(np.nextafter(np.float32(x), np.float32(np.inf)))
        return math.nextafter(x, math.inf)

    def vec(self, v: Iterable[mpf | float]) -> tuple[float, ...]:
        """Round a constructed vector; values 1e-40 below its largest are mpmath noise
        (cos(π/2) ~ 1e-51) and become exact zeros instead of spurious tiny floats."""
        xs = list(v)
        big = max(abs(mpf(x)) for x in xs)
        return tuple(self.rnd(x) if x == 0 or abs(mpf(x)) >= big * CHECK_TOL else 0.0 for x in xs)


F64 = Prec("", False)
F32 = Prec("f32_", True)


# --- reference formulas (mpmath) ---------------------------------------------------------------


def dcm_raw_exact(q: Sequence[float]) -> list[list[Fraction]]:
    """AN002 §3 times |q|^2, in exact rationals: no rounding, so exact zeros stay zeros."""
    x, y, z, w = (Fraction(v) for v in q)
    return [
        [w * w + x * x - y * y - z * z, 2 * (x * y + w * z), 2 * (x * z - w * y)],
        [2 * (x * y - w * z), w * w - x * x + y * y - z * z, 2 * (y * z + w * x)],
        [2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z],
    ]


def to_mpf(f: Fraction) -> mpf:
    return mpf(f.numerator) / f.denominator


def quat_to_dcm_exact(q: Sequence[float]) -> Mat:
    """DCM of q/|q|, rounded once from the exact rational value."""
    n2 = sum(Fraction(v) ** 2 for v in q)
    return [[to_mpf(c / n2) for c in row] for row in dcm_raw_exact(q)]


def quat_to_dcm_mp(q: Sequence[mpf]) -> Mat:
    """AN002 §3 for a unit mp quaternion."""
    x, y, z, w = q
    return [
        [w * w + x * x - y * y - z * z, 2 * (x * y + w * z), 2 * (x * z - w * y)],
        [2 * (x * y - w * z), w * w - x * x + y * y - z * z, 2 * (y * z + w * x)],
        [2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z],
    ]


def ypr_of_dcm(c: Sequence[Sequence[mpf]], lock: bool) -> list[mpf]:
    """3-2-1 angles; atan2/hypot are scale-free, so c may be |q|^2 times a rotation."""
    if lock:  # C = R2(±π/2) R3(ψ): roll 0, the whole heading in yaw
        return [mp.atan2(-c[1][0], c[1][1]), mp.pi / 2 if c[0][2] < 0 else -mp.pi / 2, mpf(0)]
    return [
        mp.atan2(c[0][1], c[0][0]),
        mp.atan2(-c[0][2], mp.hypot(c[0][0], c[0][1])),  # well-conditioned up to the lock
        mp.atan2(c[1][2], c[2][2]),
    ]


def quat_to_ypr_ref(q: Sequence[float]) -> list[mpf]:
    raw = dcm_raw_exact(q)
    lock = raw[0][0] == 0 and raw[0][1] == 0  # exact test on the exact input
    return ypr_of_dcm([[to_mpf(v) for v in row] for row in raw], lock)


def matmul(a: Mat, b: Mat) -> Mat:
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def ypr_to_dcm_ref(ypr: Sequence[float | mpf]) -> Mat:
    """C = R1(roll) R2(pitch) R3(yaw), written as the literal product."""
    (cp, sp), (ct, st), (cf, sf) = ((mp.cos(mpf(a)), mp.sin(mpf(a))) for a in ypr)
    o, i = mpf(0), mpf(1)
    r3 = [[cp, sp, o], [-sp, cp, o], [o, o, i]]
    r2 = [[ct, o, -st], [o, i, o], [st, o, ct]]
    r1 = [[i, o, o], [o, cf, sf], [o, -sf, cf]]
    return matmul(r1, matmul(r2, r3))


def ypr_quat_mp(ypr: Sequence[float | mpf]) -> list[mpf]:
    """qz(yaw) qy(pitch) qx(roll), scalar last (the brief's components; checked against the DCM)."""
    (ca, sa), (cb, sb), (cg, sg) = ((mp.cos(mpf(a) / 2), mp.sin(mpf(a) / 2)) for a in ypr)
    return [
        ca * cb * sg - sa * sb * cg,
        ca * sb * cg + sa * cb * sg,
        sa * cb * cg - ca * sb * sg,
        ca * cb * cg + sa * sb * sg,
    ]


def ypr_to_quat_ref(ypr: Sequence[float]) -> list[mpf]:
    q = ypr_quat_mp(ypr)
    return [-v for v in q] if q[3] < 0 else q


def davenport_k(b: Mat) -> object:
    """Davenport's K for B (scalar last); its top eigenvector maximises tr(A^T B)."""
    tr = b[0][0] + b[1][1] + b[2][2]
    z = [b[1][2] - b[2][1], b[2][0] - b[0][2], b[0][1] - b[1][0]]
    k = mp.matrix(4, 4)
    for i in range(3):
        for j in range(3):
            k[i, j] = b[i][j] + b[j][i] - (tr if i == j else 0)
        k[i, 3] = k[3, i] = z[i]
    k[3, 3] = tr
    return k


def exact_rotation(c: Sequence[float]) -> bool:
    """C C^T == I and det C == 1 exactly (the cube rotations): C is its own nearest rotation."""
    r = [[Fraction(c[3 * i + j]) for j in range(3)] for i in range(3)]
    gram = all(
        sum(r[i][k] * r[j][k] for k in range(3)) == (i == j) for i in range(3) for j in range(3)
    )
    det = sum(
        r[0][k] * (r[1][(k + 1) % 3] * r[2][(k + 2) % 3] - r[1][(k + 2) % 3] * r[2][(k + 1) % 3])
        for k in range(3)
    )
    return gram and det == 1


def shepperd(c: Sequence[float]) -> list[mpf]:
    """AN002 §4 with the largest pivot (Shepperd 1978); exact zeros for exact rotations."""
    b = [[mpf(c[3 * i + j]) for j in range(3)] for i in range(3)]
    d = [
        b[0][0] - b[1][1] - b[2][2],
        -b[0][0] + b[1][1] - b[2][2],
        -b[0][0] - b[1][1] + b[2][2],
        b[0][0] + b[1][1] + b[2][2],
    ]
    k = max(range(4), key=lambda i: d[i])
    s = [
        [b[1][2] - b[2][1], b[2][0] - b[0][2], b[0][1] - b[1][0]],  # 4 w (x, y, z)
        [b[0][1] + b[1][0], b[0][2] + b[2][0], b[1][2] + b[2][1]],  # 4 (xy, xz, yz)
    ]
    big = mp.sqrt(1 + d[k]) / 2
    if k == 3:
        q = [s[0][0] / (4 * big), s[0][1] / (4 * big), s[0][2] / (4 * big), big]
    else:
        pairs = {0: (None, 0, 1), 1: (0, None, 2), 2: (1, 2, None)}[k]
        q = [big if p is None else s[1][p] / (4 * big) for p in pairs] + [s[0][k] / (4 * big)]
    return [-x for x in q] if q[3] < 0 else q


def dcm_to_quat_ref(c: Sequence[float]) -> list[mpf]:
    """Quaternion of the rotation nearest to C in Frobenius norm, w >= 0."""
    if exact_rotation(c):
        return shepperd(c)
    b = [[mpf(c[3 * i + j]) for j in range(3)] for i in range(3)]
    e, v = mp.eigsy(davenport_k(b))
    top = max(range(4), key=lambda i: e[i])
    q = [v[i, top] for i in range(4)]
    return [-x for x in q] if q[3] < 0 else q


def polar_rotation(c: Sequence[float]) -> Mat:
    """Orthogonal polar factor by Newton's iteration X <- (X + X^-T)/2 (Higham 1986)."""
    x = mp.matrix([[mpf(c[3 * i + j]) for j in range(3)] for i in range(3)])
    for _ in range(60):
        nxt = (x + mp.inverse(x).T) / 2
        done = mp.mnorm(nxt - x, 1) < mpf("1e-45")
        x = nxt
        if done:
            break
    return [[x[i, j] for j in range(3)] for i in range(3)]


def quat_to_axis_angle_ref(q: Sequence[float]) -> list[mpf]:
    """[axis, angle], angle in [0, π]; axis = sign(w) v/|v|, [0, 0, 1] at angle 0."""
    v = [mpf(a) for a in q[:3]]
    w = mpf(q[3])
    nv = mp.sqrt(sum(a * a for a in v))
    if nv == 0:
        return [mpf(0), mpf(0), mpf(1), mpf(0)]
    s = -1 if w < 0 else 1
    return [s * a / nv for a in v] + [2 * mp.atan2(nv, abs(w))]


def aa_quat(e: Sequence[mpf], angle: mpf) -> list[mpf]:
    """[e sin(angle/2), cos(angle/2)] for a unit axis e."""
    return [a * mp.sin(angle / 2) for a in e] + [mp.cos(angle / 2)]


def axis_angle_to_quat_ref(axis: Sequence[float], angle: float) -> list[mpf]:
    return aa_quat(normalized(axis), mpf(angle))


def quat_rate_ref(q: Sequence[float], omega: Sequence[float]) -> list[mpf]:
    """AN002 §5 as printed: q_dot = 1/2 M(q) [0, ω] (exact: products of floats)."""
    q0, q1, q2, q3 = (mpf(v) for v in q)
    m = [[q0, q3, -q2, q1], [q1, q2, q3, -q0], [q2, -q1, q0, q3], [q3, -q0, -q1, -q2]]
    u = [mpf(0)] + [mpf(v) for v in omega]
    return [sum(r[k] * u[k] for k in range(4)) / 2 for r in m]


def normalized(q: Sequence[float | mpf]) -> list[mpf]:
    v = [mpf(a) for a in q]
    n = mp.sqrt(sum(a * a for a in v))
    return [a / n for a in v]


def flat(c: Mat) -> list[mpf]:
    return [v for row in c for v in row]


# --- self-checks --------------------------------------------------------------------------------


def max_diff(a: Sequence[mpf], b: Sequence[mpf]) -> mpf:
    return max(abs(x - y) for x, y in zip(a, b, strict=True))


def sign_aligned_diff(a: Sequence[mpf], b: Sequence[mpf]) -> mpf:
    return min(max_diff(a, b), max_diff(a, [-x for x in b]))


def check(cond: bool, what: str) -> None:
    if not cond:
        raise AssertionError(what)


def check_quaternion_case(label: str, q: Sequence[float]) -> None:
    qn = normalized(q)
    c = quat_to_dcm_exact(q)
    # the 3-2-1 angles (with the lock convention) rebuild the DCM
    check(
        max_diff(flat(ypr_to_dcm_ref(quat_to_ypr_ref(q))), flat(c)) < CHECK_TOL, f"ypr of {label}"
    )
    # Davenport's top eigenvector of an exact rotation is ±q
    e, v = mp.eigsy(davenport_k(c))
    top = max(range(4), key=lambda i: e[i])
    check(sign_aligned_diff([v[i, top] for i in range(4)], qn) < CHECK_TOL, f"Davenport on {label}")
    # axis-angle rebuilds sign(w) q/|q|
    aa = quat_to_axis_angle_ref(q)
    want = [-a for a in qn] if q[3] < 0 else qn
    check(max_diff(aa_quat(aa[:3], aa[3]), want) < CHECK_TOL, f"axis-angle of {label}")


def check_kinematics(label: str, q: Sequence[float], omega: Sequence[float]) -> None:
    """AN002 §5 is the body-rate equation d/dt C_raw(q) = -[ω]x C_raw(q) ([ω]x: cross product).

    C_raw (AN002 §3 without normalisation) is quadratic in q, so the central difference
    along q_dot is its exact derivative.
    """
    qd = quat_rate_ref(q, omega)
    x, y, z, w = (mpf(v) for v in q)
    brief = [
        (w * omega[0] - z * omega[1] + y * omega[2]) / 2,
        (z * omega[0] + w * omega[1] - x * omega[2]) / 2,
        (-y * omega[0] + x * omega[1] + w * omega[2]) / 2,
        (-x * omega[0] - y * omega[1] - z * omega[2]) / 2,
    ]
    check(max_diff(qd, brief) == 0, f"AN002 §5 matrix vs components on {label}")
    qm = [mpf(v) for v in q]
    plus = quat_to_dcm_mp([a + b for a, b in zip(qm, qd, strict=True)])
    minus = quat_to_dcm_mp([a - b for a, b in zip(qm, qd, strict=True)])
    deriv = [[(plus[i][j] - minus[i][j]) / 2 for j in range(3)] for i in range(3)]
    w0, w1, w2 = (mpf(v) for v in omega)
    wx = [[mpf(0), -w2, w1], [w2, mpf(0), -w0], [-w1, w0, mpf(0)]]
    want = [[-v for v in row] for row in matmul(wx, quat_to_dcm_mp(qm))]
    scale = mp.sqrt(sum(a * a for a in qm)) ** 2 * mp.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    check(max_diff(flat(deriv), flat(want)) <= CHECK_TOL * max(scale, 1), f"kinematics on {label}")


# --- case generators ------------------------------------------------------------------------------


def rand_unit_quat(rng: random.Random) -> list[mpf]:
    """Uniform on SO(3) (Shoemake 1992, 'Uniform random rotations')."""
    u1, u2, u3 = (mpf(rng.random()) for _ in range(3))
    a, b = mp.sqrt(1 - u1), mp.sqrt(u1)
    return [
        a * mp.sin(2 * mp.pi * u2),
        a * mp.cos(2 * mp.pi * u2),
        b * mp.sin(2 * mp.pi * u3),
        b * mp.cos(2 * mp.pi * u3),
    ]


def rand_axis(rng: random.Random) -> list[mpf]:
    z = 2 * mpf(rng.random()) - 1
    t = 2 * mp.pi * mpf(rng.random())
    r = mp.sqrt(1 - z * z)
    return [r * mp.cos(t), r * mp.sin(t), z]


def uniform(rng: random.Random, lo: float | mpf, hi: float | mpf) -> mpf:
    return lo + (hi - lo) * mpf(rng.random())


PRINCIPAL = {
    "x": [mpf(1), mpf(0), mpf(0)],
    "y": [mpf(0), mpf(1), mpf(0)],
    "z": [mpf(0), mpf(0), mpf(1)],
}


def named_axes(rng: random.Random, n_random: int) -> list[tuple[str, list[mpf]]]:
    return [*PRINCIPAL.items(), *((f"rand{k}", rand_axis(rng)) for k in range(n_random))]


def cube_quats() -> list[tuple[str, tuple[float, ...]]]:
    """The 24 cube rotations as small-integer quaternions: exact DCMs, locks and 180° turns."""
    out = [("cube_id", (0.0, 0.0, 0.0, 1.0))]
    for n, i in (("x", 0), ("y", 1), ("z", 2)):
        for s, sv in (("p", 1.0), ("m", -1.0)):
            v = [0.0, 0.0, 0.0, 1.0]
            v[i] = sv
            out.append((f"cube_90{s}_{n}", tuple(v)))
        v = [0.0, 0.0, 0.0, 0.0]
        v[i] = 1.0
        out.append((f"cube_180_{n}", tuple(v)))
    for i, j in ((0, 1), (0, 2), (1, 2)):
        for s, sv in (("p", 1.0), ("m", -1.0)):
            v = [0.0, 0.0, 0.0, 0.0]
            v[i], v[j] = 1.0, sv
            out.append((f"cube_180{s}_{'xyz'[i]}{'xyz'[j]}", tuple(v)))
    for k in range(8):
        out.append((f"cube_120_{k}", (1.0 - 2 * (k & 1), 1.0 - (k & 2), 1.0 - (k & 4) / 2, 1.0)))
    return out


def lock_quat(a: float, b: float, positive: bool) -> list[float]:
    """Exact gimbal lock in any precision: w == y, x == -z (+90°) or w == -y, x == z (-90°)."""
    return [a, b, -a, b] if positive else [a, -b, a, b]


def quaternion_cases(
    p: Prec, rng: random.Random, n_random: int
) -> list[tuple[str, tuple[float, ...]]]:
    cases: list[tuple[str, tuple[float, ...]]] = []

    def add(label: str, q: Iterable[mpf | float]) -> None:
        cases.append((p.prefix + label, p.vec(q)))

    add("identity", [0, 0, 0, 1])
    add("identity_neg", [0, 0, 0, -1])
    for label, q in cube_quats():
        add(label, q)
        if q[3] == 0:  # 180°: -q has -0.0 components, and yaw/roll must still come out +π
            add(f"{label}_negzero", [-v for v in q])
    for name, e in named_axes(rng, 1 if p.is32 else 2):
        add(f"rot90_{name}", aa_quat(e, mp.pi / 2))
        add(f"rot90neg_{name}", aa_quat(e, -mp.pi / 2))
        add(f"rot180_{name}", [*e, 0])  # w exactly 0
        for eps in EPSILONS:
            for sign, sv in (("pos", 1), ("neg", -1)):
                w = sv * mpf(eps)
                add(f"near180_{name}_{sign}_{eps}", [a * mp.sqrt(1 - w * w) for a in e] + [w])
        for ang in ("1e-12", "1e-5"):
            add(f"tiny_{name}_{ang}", aa_quat(e, mpf(ang)))
            if name in PRINCIPAL:
                add(f"tinyneg_{name}_{ang}", [-v for v in aa_quat(e, mpf(ang))])  # w near -1
    # near the lock, from angles; float32 rounding moves the pitch by ~1e-7, so 1e-3 and 1e-6 only
    for eps in EPSILONS if not p.is32 else EPSILONS[2:]:
        for sign, sv in (("pos", 1), ("neg", -1)):
            for k, (yaw, roll) in enumerate(HEADINGS[: 4 if p.is32 else 6]):
                add(
                    f"nearlock_{sign}_{eps}_{k}",
                    ypr_quat_mp([yaw, sv * (mp.pi / 2 - mpf(eps)), roll]),
                )
    # exact locks, and locks one ulp away (cos(pitch) ~ ulp, reachable in float32)
    for sign, positive in (("pos", True), ("neg", False)):
        for k in range(6):
            t = uniform(rng, -mp.pi, mp.pi)
            a, b = p.rnd(mp.sin(t) / mp.sqrt(2)), p.rnd(mp.cos(t) / mp.sqrt(2))
            q = lock_quat(a, b, positive)
            add(f"lock_{sign}_exact_{k}", q)
            if k < 4:
                add(f"lock_{sign}_ulp_{k}", [q[0], q[1], q[2], p.up(q[3])])
        for k, small in enumerate(("1e-6", "3e-9")):
            b = p.rnd(mp.sqrt((1 - 2 * mpf(small) ** 2) / 2))
            q = lock_quat(p.rnd(mpf(small)), b, positive)
            add(f"lock_{sign}_small_{k}", q)
            # x and z differ by one ulp of a small number: cos(pitch) ~ 1e-13 (f32), 1e-22 (f64)
            add(f"lock_{sign}_smallulp_{k}", [p.up(q[0]), q[1], q[2], q[3]])
    for k, (yaw, pitch, roll) in enumerate(
        (
            (mp.pi - mpf("1e-9"), 0.3, 0.1),
            (-mp.pi + mpf("1e-9"), -0.5, 1.0),
            (mp.pi, 0.2, -0.4),
            (0.5, -0.2, mp.pi - mpf("1e-12")),
            (-1.0, 0.4, -mp.pi + mpf("1e-6")),
            (mp.pi, 0.0, mp.pi),
            (-mp.pi + mpf("1e-12"), 1.2, mp.pi - mpf("1e-12")),
            (mp.pi - mpf("1e-6"), -1.0, -mp.pi + mpf("1e-9")),
        )
    ):
        add(f"nearpi_{k}", ypr_quat_mp([yaw, mpf(pitch), roll]))
    scales = (
        ("1e-3", "7.5", "1e5", "1e-200", "1e200")
        if not p.is32
        else ("1e-3", "7.5", "1e5", "1e-20", "1e20")
    )
    for s in scales:
        for k in range(2 if p.is32 else 4):
            add(f"scale_{s}_{k}", [a * mpf(s) for a in rand_unit_quat(rng)])
        e = rand_axis(rng)
        add(
            f"scale_{s}_near180",
            [a * mpf(s) for a in [*(v * mp.sqrt(1 - mpf("1e-18")) for v in e), mpf("1e-9")]],
        )
        add(f"scale_{s}_tiny", [a * mpf(s) for a in aa_quat(e, mpf("1e-12"))])
        lq = lock_quat(p.rnd(mpf("0.3") * mpf(s)), p.rnd(mp.sqrt(mpf("0.41")) * mpf(s)), True)
        add(f"scale_{s}_lock", lq)
        add(
            f"scale_{s}_nearlock",
            [a * mpf(s) for a in ypr_quat_mp([1, mp.pi / 2 - mpf("1e-6"), -2])],
        )
    for k in range(n_random):
        add(f"random_{k}", rand_unit_quat(rng))
    return cases


def ypr_cases(p: Prec, rng: random.Random, n_random: int) -> list[tuple[str, tuple[float, ...]]]:
    cases: list[tuple[str, tuple[float, ...]]] = []

    def add(label: str, v: Iterable[mpf | float]) -> None:
        cases.append((p.prefix + label, p.vec(v)))

    add("zero", [0, 0, 0])
    for i, name in enumerate(("yaw", "pitch", "roll")):
        for label, ang in (
            ("90", mp.pi / 2),
            ("m90", -mp.pi / 2),
            ("180", mp.pi),
            ("m180", -mp.pi),
            ("1e-12", mpf("1e-12")),
            ("1e-5", mpf("1e-5")),
            ("m1e-12", mpf("-1e-12")),
        ):
            v = [mpf(0)] * 3
            v[i] = ang
            add(f"{name}_{label}", v)
    add("all_1e-12", [mpf("1e-12"), mpf("-1e-12"), mpf("1e-12")])
    add("all_1e-5", [mpf("1e-5"), mpf("2e-5"), mpf("-3e-5")])
    for eps in EPSILONS if not p.is32 else EPSILONS[2:]:
        for sign, sv in (("pos", 1), ("neg", -1)):
            for k, (yaw, roll) in enumerate(HEADINGS[:5]):
                add(f"nearlock_{sign}_{eps}_{k}", [yaw, sv * (mp.pi / 2 - mpf(eps)), roll])
    halfpi = p.rnd(mp.pi / 2)  # float64: 6e-17 below π/2; float32: 4e-8 above
    for k, (yaw, roll) in enumerate(HEADINGS[:4]):
        add(f"halfpi_pos_{k}", [yaw, halfpi, roll])
        add(f"halfpi_neg_{k}", [yaw, -halfpi, roll])
        below = -p.up(-halfpi)  # the largest float below the rounded π/2
        add(f"halfpi_below_{k}", [yaw, below, roll])
    near_pi = (mp.pi, -mp.pi, mp.pi - mpf("1e-9"), -mp.pi + mpf("1e-12"), mp.pi - mpf("1e-6"))
    for i, yaw in enumerate(near_pi):
        for j, roll in enumerate(near_pi):
            if (i + j) % 2 == 0:
                add(f"nearpi_{i}_{j}", [yaw, uniform(rng, -1.5, 1.5), roll])
    for k, v in enumerate(
        ((7.0, 0.3, -4.0), (-10.0, 0.1, 20.0), (2 * mp.pi, 0.0, 0.0), (0.0, 0.5, -2 * mp.pi))
    ):
        add(f"wrap_{k}", v)  # angles outside the output ranges are valid inputs
    for k in range(n_random):
        add(
            f"random_{k}",
            [
                uniform(rng, -mp.pi, mp.pi),
                uniform(rng, -mp.pi / 2, mp.pi / 2),
                uniform(rng, -mp.pi, mp.pi),
            ],
        )
    return cases


def axis_angle_cases(
    p: Prec, rng: random.Random, n_random: int
) -> list[tuple[str, tuple[float, ...]]]:
    cases: list[tuple[str, tuple[float, ...]]] = []
    axes: list[tuple[str, list[mpf]]] = [*PRINCIPAL.items(), ("mx", [mpf(-1), mpf(0), mpf(0)])]
    axes += [(f"rand{k}", rand_axis(rng)) for k in range(4)]
    axes += [(f"scale{s}", [a * mpf(s) for a in rand_axis(rng)]) for s in ("1e-3", "7.5", "1e5")]
    angles = {
        "0": mpf(0),
        "1e-12": mpf("1e-12"),
        "1e-5": mpf("1e-5"),
        "0.5": mpf("0.5"),
        "90": mp.pi / 2,
        "m90": -mp.pi / 2,
        "180": mp.pi,
        "180m1e-9": mp.pi - mpf("1e-9"),
        "180p1e-9": mp.pi + mpf("1e-9"),
        "m180": -mp.pi,
        "270": 3 * mp.pi / 2,
        "360": 2 * mp.pi,
        "m1e-12": mpf("-1e-12"),
        "10": mpf(10),
        "m50.5": mpf("-50.5"),
        "100": mpf(100),
    }
    if p.is32:
        axes = axes[:2] + axes[4:6] + axes[-2:]
    for name, e in axes:
        for alabel, ang in angles.items():
            cases.append((f"{p.prefix}{name}_{alabel}", (*p.vec(e), p.rnd(ang))))
    for k in range(n_random):
        cases.append(
            (
                f"{p.prefix}random_{k}",
                (*p.vec(rand_axis(rng)), p.rnd(uniform(rng, -2 * mp.pi, 2 * mp.pi))),
            )
        )
    return cases


def quat_rate_cases(
    p: Prec, rng: random.Random, n_random: int
) -> list[tuple[str, tuple[float, ...]]]:
    cases: list[tuple[str, tuple[float, ...]]] = []

    def omega() -> list[mpf]:
        return [a * mpf(10) ** uniform(rng, -6, 1) for a in rand_axis(rng)]

    def add(label: str, q: Sequence[mpf], w: Sequence[mpf]) -> None:
        cases.append((p.prefix + label, (*p.vec(q), *p.vec(w))))

    add("identity", [0, 0, 0, 1], omega())
    add("omega_zero", rand_unit_quat(rng), [0, 0, 0])
    add("near180", [*(v * mp.sqrt(1 - mpf("1e-18")) for v in rand_axis(rng)), mpf("1e-9")], omega())
    add("lock", [mpf("0.3"), mpf("0.64"), mpf("-0.3"), mpf("0.64")], omega())
    for s in ("1e-3", "7.5", "1e5"):
        for k in range(max(n_random // 10, 3)):
            add(f"scale_{s}_{k}", [a * mpf(s) for a in rand_unit_quat(rng)], omega())
    for k in range(n_random):
        add(f"random_{k}", rand_unit_quat(rng), omega())
    return cases


# --- Euler sequences, MRP, Gibbs vectors ---------------------------------------------------------

# the 24 sequences in scipy's spelling: upper case intrinsic, lower case extrinsic
SEQS = tuple(
    "".join(c.upper() if intrinsic else c for c in (a, b, c3))
    for intrinsic in (True, False)
    for a in "xyz"
    for b in "xyz"
    for c3 in "xyz"
    if a != b and b != c3
)


def seq_columns(seq: str) -> tuple[float, float, float, float]:
    """The table's encoding of a sequence: axis indices (x = 0) and 1.0 for extrinsic."""
    return (*(float("xyz".index(c.lower())) for c in seq), float(seq.islower()))


def seq_intrinsic(seq: str) -> tuple[int, int, int]:
    """Axes of the rotations in the order they compose as q_a q_b q_c (Hamilton): the
    intrinsic axes, or an extrinsic sequence's axes reversed."""
    ax = tuple("xyz".index(c.lower()) for c in seq)
    return ax[::-1] if seq.islower() else ax  # type: ignore[return-value]


def is_proper(seq: str) -> bool:
    return seq[0] == seq[2]


def perm_sign(i: int, j: int) -> int:
    """+1 when (i, j, 3 - i - j) is cyclic (xyz, yzx, zxy), else -1."""
    return 1 if (j - i) % 3 == 1 else -1


def axis_rotation(a: int, t: mpf) -> Mat:
    """Active rotation by t about axis a (what scipy's from_euler multiplies)."""
    c, s_ = mp.cos(t), mp.sin(t)
    m = [[mpf(int(r == k)) for k in range(3)] for r in range(3)]
    u, v = (a + 1) % 3, (a + 2) % 3
    m[u][u], m[u][v], m[v][u], m[v][v] = c, -s_, s_, c
    return m


def euler_matrix(seq: str, angles: Sequence[mpf]) -> Mat:
    """The active matrix of the angles, as the literal product: intrinsic 'ABC' is
    R_A(t1) R_B(t2) R_C(t3), extrinsic 'abc' is R_c(t3) R_b(t2) R_a(t1)."""
    ax = [("xyz".index(c.lower())) for c in seq]
    r = [axis_rotation(a, mpf(t)) for a, t in zip(ax, angles, strict=True)]
    return matmul(r[0], matmul(r[1], r[2])) if seq.isupper() else matmul(r[2], matmul(r[1], r[0]))


def quat_to_euler_ref(seq: str, q: Sequence[float]) -> tuple[list[mpf], mpf, bool]:
    """Angles of seq from the entries of the exact active matrix R = C^T (the classical
    formulas, not the quaternion method under test), and whether the lock rule applied.

    For the composing axes i, j, k with m = 3 - i - j and e = perm_sign(i, j):
    Tait-Bryan R[i][k] = e sin b, R[i][i] = cos b cos c, R[i][j] = -e cos b sin c,
    R[j][k] = -e sin a cos b, R[k][k] = cos a cos b; proper Euler R[i][i] = cos b,
    R[j][i] = sin a sin b, R[m][i] = -e cos a sin b, R[i][j] = sin b sin c,
    R[i][m] = e sin b cos c. At the lock (cos b or sin b exactly 0) the angle that
    scipy sets to 0 is the third of seq: for intrinsic sequences c, for extrinsic a.
    Also returns the distance of the middle angle to the lock, from the same entries
    without the cancellation of pi/2 - |mid|.
    """
    raw = dcm_raw_exact(q)
    r = [[raw[b][a] for b in range(3)] for a in range(3)]  # R = C^T, |q|^2 times
    i, j, k = seq_intrinsic(seq)
    m, e = 3 - i - j, perm_sign(i, j)
    f = to_mpf
    if is_proper(seq):
        lock = r[j][i] == 0 and r[m][i] == 0
        mid = mp.atan2(mp.hypot(f(r[j][i]), f(r[m][i])), f(r[i][i]))
        dist = mp.atan2(mp.hypot(f(r[j][i]), f(r[m][i])), abs(f(r[i][i])))
        if not lock:
            t1 = mp.atan2(f(r[j][i]), -e * f(r[m][i]))
            t3 = mp.atan2(f(r[i][j]), e * f(r[i][m]))
        elif seq.isupper():  # R = R_i(a) R_j(b): column j is R_i(a) e_j
            t1, t3 = mp.atan2(e * f(r[m][j]), f(r[j][j])), mpf(0)
        else:  # R = R_j(b) R_i(c): row j is that of R_i(c)
            t1, t3 = mpf(0), mp.atan2(-e * f(r[j][m]), f(r[j][j]))
    else:
        lock = r[i][i] == 0 and r[i][j] == 0
        mid = mp.atan2(e * f(r[i][k]), mp.hypot(f(r[i][i]), f(r[i][j])))
        dist = mp.atan2(mp.hypot(f(r[i][i]), f(r[i][j])), abs(f(r[i][k])))
        if not lock:
            t1 = mp.atan2(-e * f(r[j][k]), f(r[k][k]))
            t3 = mp.atan2(-e * f(r[i][j]), f(r[i][i]))
        elif seq.isupper():
            t1, t3 = mp.atan2(e * f(r[k][j]), f(r[j][j])), mpf(0)
        else:
            t1, t3 = mpf(0), mp.atan2(e * f(r[j][i]), f(r[j][j]))
    angles = [t1, mid, t3] if seq.isupper() else [t3, mid, t1]
    return angles, dist, lock


def euler_quat_mp(seq: str, angles: Sequence[float | mpf]) -> list[mpf]:
    """The Hamilton product of the elementary quaternions, w >= 0."""
    out = [mpf(0), mpf(0), mpf(0), mpf(1)]
    ax = seq_intrinsic(seq)
    order = angles if seq.isupper() else angles[::-1]
    for a, t in zip(ax, order, strict=True):
        h = mpf(t) / 2
        e = [mpf(0)] * 3
        e[a] = mp.sin(h)
        out = hamilton(out, [*e, mp.cos(h)])
    return [-v for v in out] if out[3] < 0 else out


def hamilton(a: Sequence[mpf], b: Sequence[mpf]) -> list[mpf]:
    """Hamilton product a b, scalar last."""
    av, aw, bv, bw = a[:3], a[3], b[:3], b[3]
    cross = [
        av[1] * bv[2] - av[2] * bv[1],
        av[2] * bv[0] - av[0] * bv[2],
        av[0] * bv[1] - av[1] * bv[0],
    ]
    return [aw * bv[n] + bw * av[n] + cross[n] for n in range(3)] + [
        aw * bw - sum(x * y for x, y in zip(av, bv, strict=True))
    ]


def euler_lock_quat(seq: str, c: float, s_: float, first: bool) -> list[float]:
    """A quaternion exactly at seq's lock in any precision, from a pair (c, s_) with
    c^2 + s_^2 = 1/2 (Tait-Bryan) or 1 (proper): first selects Z1 = 0, else Z2 = 0
    (Z1, Z2 as in c/src/attitude/euler.h)."""
    i, j, k = seq_intrinsic(seq)
    m, e = 3 - i - j, perm_sign(i, j)
    v = [0.0, 0.0, 0.0, 0.0]
    if is_proper(seq):  # Z1 = w + i v_i, Z2 = v_j + i e v_m
        if first:
            v[j], v[m] = c, s_
        else:
            v[3], v[i] = c, s_
    else:  # Z1 = (w + e v_j) + i(v_i + v_k), Z2 = (w - e v_j) + i(v_i - v_k)
        v[3], v[i] = c, s_
        v[j], v[k] = (-e * c, -s_) if first else (e * c, s_)
    return [x + 0.0 for x in v]  # -0.0 from the signs becomes +0.0


def inside_lock(lock: mpf, eps: mpf) -> mpf:
    """The middle angle eps from a lock value, on the side of the valid range."""
    return lock + eps if lock <= 0 else lock - eps


def euler_quat_cases(
    p: Prec, rng: random.Random, seq: str, n_random: int
) -> list[tuple[str, tuple[float, ...]]]:
    cases: list[tuple[str, tuple[float, ...]]] = []

    def add(label: str, q: Iterable[mpf | float], exact: bool = False) -> None:
        """exact: q is already in this precision (keep tiny components)."""
        cases.append((f"{p.prefix}{seq}_{label}", tuple(q) if exact else p.vec(q)))

    locks = (mpf(0), mp.pi) if is_proper(seq) else (mp.pi / 2, -mp.pi / 2)
    add("identity", [0, 0, 0, 1])
    add("identity_neg", [0, 0, 0, -1])
    for label, q in cube_quats():
        if not p.is32 or "_90" in label:  # float32: the exact 90 degree locks only
            add(label, q)
            if q[3] == 0 and label.endswith(("_x", "_yz")):
                add(f"{label}_negzero", [-v for v in q])
    for eps in EPSILONS if not p.is32 else EPSILONS[2:]:
        for side, lock in zip(("lo", "hi"), locks, strict=True):
            for k in range(2):
                mid = inside_lock(lock, mpf(eps))
                t1, t3 = uniform(rng, -mp.pi, mp.pi), uniform(rng, -mp.pi, mp.pi)
                add(f"nearlock_{side}_{eps}_{k}", euler_quat_mp(seq, [t1, mid, t3]))
    i, j, _ = seq_intrinsic(seq)
    m, radius = 3 - i - j, mpf(1) if is_proper(seq) else 1 / mp.sqrt(2)
    for first in (True, False):
        tag = "z1" if first else "z2"
        # the component that moves the lock: w for Tait-Bryan, else a zero of Z1 or Z2
        move = i if first else m
        for k in range(3):
            t = uniform(rng, -mp.pi, mp.pi)
            q = euler_lock_quat(seq, p.rnd(radius * mp.cos(t)), p.rnd(radius * mp.sin(t)), first)
            add(f"lock_{tag}_exact_{k}", q, exact=True)
            if k == 0:  # one rounding from the lock
                q = list(q)
                if is_proper(seq):
                    q[move] = p.up(1.0) - 1.0
                else:
                    q[3] = p.up(q[3])
                add(f"lock_{tag}_ulp", q, exact=True)
        # a subnormal-scale distance from the lock (float32: 1e-30): not locked; and
        # the same distance with the other components at 1e-45 (float32: 1e-7), so
        # that |Z1| |Z2| is below the float range
        for name, scale, tiny in (
            ("tiny", "1", ("1e-300", "1e-30")),
            ("span", "1e-45", ("1e-300", "1e-39")),
        ):
            if p.is32 and name == "span":
                scale = "1e-7"
            q = euler_lock_quat(seq, p.rnd(radius * mpf(scale)), 0.0, first)
            q[i if not is_proper(seq) else move] = p.rnd(mpf(tiny[p.is32]))
            add(f"lock_{tag}_{name}", q, exact=True)
    for k, (t1, t3) in enumerate(
        ((mp.pi, 0.3), (-mp.pi + mpf("1e-12"), mp.pi - mpf("1e-9")), (mp.pi, mp.pi))
    ):
        mid = mpf("1.1") if is_proper(seq) else mpf("0.4")
        add(f"nearpi_{k}", euler_quat_mp(seq, [t1, mid, t3]))
    for name, e in named_axes(rng, 1):
        add(f"tiny_{name}_1e-12", aa_quat(e, mpf("1e-12")))
    e = rand_axis(rng)
    for sign, w in (("pos", mpf("1e-9")), ("neg", mpf("-1e-9")), ("zero", mpf(0))):
        add(f"near180_{sign}", [a * mp.sqrt(1 - w * w) for a in e] + [w])
    for sc in ("1e-20", "1e20") if p.is32 else ("1e-200", "1e200"):
        add(f"scale_{sc}", [a * mpf(sc) for a in rand_unit_quat(rng)])
        t = uniform(rng, -mp.pi, mp.pi)
        r = 1 / mp.sqrt(2) if not is_proper(seq) else mpf(1)
        add(
            f"scale_{sc}_lock",
            euler_lock_quat(
                seq, p.rnd(r * mp.cos(t) * mpf(sc)), p.rnd(r * mp.sin(t) * mpf(sc)), True
            ),
        )
    for k in range(n_random):
        add(f"random_{k}", rand_unit_quat(rng))
    return cases


def euler_angle_cases(
    p: Prec, rng: random.Random, seq: str, n_random: int
) -> list[tuple[str, tuple[float, ...]]]:
    cases: list[tuple[str, tuple[float, ...]]] = []

    def add(label: str, v: Iterable[mpf | float]) -> None:
        cases.append((f"{p.prefix}{seq}_{label}", p.vec(v)))

    add("zero", [0, 0, 0])
    for n in range(3):
        for label, ang in (
            ("90", mp.pi / 2),
            ("180", mp.pi),
            ("m180", -mp.pi),
            ("1e-12", mpf("1e-12")),
        ):
            v = [mpf(0)] * 3
            v[n] = ang
            add(f"angle{n}_{label}", v)
    locks = (mpf(0), mp.pi) if is_proper(seq) else (mp.pi / 2, -mp.pi / 2)
    for side, lock in zip(("lo", "hi"), locks, strict=True):
        for eps in ("0", "1e-12", "1e-6") if not p.is32 else ("0", "1e-6"):
            mid = inside_lock(lock, mpf(eps))
            add(
                f"lock_{side}_{eps}",
                [uniform(rng, -mp.pi, mp.pi), mid, uniform(rng, -mp.pi, mp.pi)],
            )
    add("nearpi", [mp.pi - mpf("1e-9"), mpf("0.7"), -mp.pi + mpf("1e-12")])
    add("wrap", [mpf(7), mpf("-4.5"), mpf(20)])  # outside the output ranges: valid inputs
    mid_range = (mpf(0), mp.pi) if is_proper(seq) else (-mp.pi / 2, mp.pi / 2)
    for k in range(n_random):
        add(
            f"random_{k}",
            [uniform(rng, -mp.pi, mp.pi), uniform(rng, *mid_range), uniform(rng, -mp.pi, mp.pi)],
        )
    return cases


def quat_to_mrp_ref(q: Sequence[float | mpf]) -> list[mpf]:
    """v / (|q| + |w|) on the side w >= 0; w = -0.0 counts as +0 (the core's rule)."""
    v = [mpf(a) for a in q]
    n = mp.sqrt(sum(a * a for a in v))
    s_ = -1 if q[3] < 0 else 1
    return [s_ * a / (n + abs(v[3])) for a in v[:3]]


def mrp_to_quat_ref(p: Sequence[float]) -> list[mpf]:
    v = [mpf(a) for a in p]
    n = sum(a * a for a in v)
    return [2 * a / (1 + n) for a in v] + [(1 - n) / (1 + n)]


def quat_to_gibbs_ref(q: Sequence[float]) -> list[mpf]:
    """v / w; at w = +-0 the IEEE sign of v_i / w, and 0 for v_i = 0."""
    if q[3] == 0:
        ws = math.copysign(1.0, q[3])
        return [mpf(0) if a == 0 else mpf("inf") * (1 if a * ws > 0 else -1) for a in q[:3]]
    return [mpf(a) / mpf(q[3]) for a in q[:3]]


def gibbs_to_quat_ref(g: Sequence[float]) -> list[mpf]:
    return normalized([*g, 1.0])


def vector_cases(
    p: Prec, rng: random.Random, magnitudes: Sequence[str], n_random: int, ball: float
) -> list[tuple[str, tuple[float, ...]]]:
    """Axis-aligned and random vectors of the given lengths, random ones within |v| < ball
    and (n_random // 2 of them) in ball < |v| < 10 ball."""
    cases: list[tuple[str, tuple[float, ...]]] = [(f"{p.prefix}zero", (0.0, 0.0, 0.0))]
    axes = [*PRINCIPAL.items(), ("mz", [mpf(0), mpf(0), mpf(-1)]), ("rand", rand_axis(rng))]
    for name, e in axes:
        for mag in magnitudes:
            cases.append((f"{p.prefix}{name}_{mag}", p.vec(a * mpf(mag) for a in e)))
    for k in range(n_random):
        r = uniform(rng, 0, ball) if k % 3 else uniform(rng, ball, 10 * ball)
        cases.append((f"{p.prefix}random_{k}", p.vec(a * r for a in rand_axis(rng))))
    return cases


def euler_tables(
    rng: random.Random, quats: Sequence[tuple[str, tuple[float, ...]]]
) -> dict[str, int]:
    """quat_to_euler, euler_to_quat, quat_to_mrp, mrp_to_quat, quat_to_gibbs, gibbs_to_quat."""
    counts: dict[str, int] = {}
    q_rows: list[Row] = []
    a_rows: list[Row] = []
    for seq in SEQS:
        cols = seq_columns(seq)
        proper = is_proper(seq)
        for label, q in euler_quat_cases(F64, rng, seq, 16) + euler_quat_cases(F32, rng, seq, 6):
            angles, dist, lock = quat_to_euler_ref(seq, q)
            want = transpose(quat_to_dcm_exact(q))  # the active matrix
            back = euler_matrix(seq, angles)
            check(max_diff(flat(back), flat(want)) < CHECK_TOL, f"{label} angles rebuild R")
            lo, hi = (mpf(0), mp.pi) if proper else (-mp.pi / 2, mp.pi / 2)
            check(
                lo <= angles[1] <= hi and all(-mp.pi < angles[n] <= mp.pi for n in (0, 2)),
                f"{label} ranges",
            )
            check(not lock or angles[2] == 0, f"{label} lock rule")
            check(
                max_diff(
                    flat(quat_to_dcm_mp(euler_quat_mp(seq, angles))), flat(quat_to_dcm_exact(q))
                )
                < CHECK_TOL,
                f"{label} product of the angles",
            )
            if seq == "ZYX":  # the same convention as the yaw/pitch/roll table
                check(max_diff(angles, quat_to_ypr_ref(q)) < CHECK_TOL, f"{label} ZYX is 3-2-1")
            near = min(angles[1], mp.pi - angles[1]) if proper else mp.pi / 2 - abs(angles[1])
            check(abs(dist - near) < CHECK_TOL, f"{label} lock distance")
            q_rows.append((label, (*cols, *q), [*angles, dist]))
        for label, v in euler_angle_cases(F64, rng, seq, 10) + euler_angle_cases(F32, rng, seq, 4):
            qr = euler_quat_mp(seq, v)
            check(
                max_diff(flat(quat_to_dcm_mp(qr)), flat(transpose(euler_matrix(seq, v))))
                < CHECK_TOL,
                f"{label} product vs matrix",
            )
            a_rows.append((label, (*cols, *v), qr))
    seq_cols = ["a0", "a1", "a2", "extrinsic"]
    seq_note = (
        "sequence as axis indices a0 a1 a2 (x = 0, y = 1, z = 2) and extrinsic (1) or"
        " intrinsic (0), as in the label (scipy's spelling)"
    )
    counts["quat_to_euler"] = write_table(
        "quat_to_euler",
        [*seq_cols, *Q_COLS],
        ["first", "second", "third", "lock_distance"],
        q_rows,
        [
            seq_note,
            "angles of q/|q| from the exact matrix entries; exact lock (cos or sin of the middle"
            " angle exactly 0): third = 0",
            "lock_distance: of the middle angle to +-pi/2 (Tait-Bryan) or to 0, pi (proper Euler)",
        ],
    )
    counts["euler_to_quat"] = write_table(
        "euler_to_quat",
        [*seq_cols, "first", "second", "third"],
        Q_COLS,
        a_rows,
        [seq_note, "Hamilton product of the elementary quaternions, q3 >= 0"],
    )
    counts["quat_to_mrp"] = write_table(
        "quat_to_mrp",
        Q_COLS,
        ["p0", "p1", "p2"],
        [(lb, q, quat_to_mrp_ref(q)) for lb, q in quats],
        ["MRP e tan(theta/4) = v / (|q| + |w|) on the side w >= 0 (w = -0.0 as +0): |p| <= 1"],
    )
    counts["quat_to_gibbs"] = write_table(
        "quat_to_gibbs",
        Q_COLS,
        ["g0", "g1", "g2"],
        [(lb, q, quat_to_gibbs_ref(q)) for lb, q in quats],
        ["Gibbs vector v / w; w = +-0: +-inf (IEEE sign of v_i / w), 0 where v_i = 0"],
    )
    mrps = vector_cases(
        F64, rng, ("1e-12", "0.5", "1", "0.999999999", "1.000000001", "2", "1e5"), 20, 1.0
    ) + vector_cases(F32, rng, ("1e-6", "0.5", "1", "2", "1e5"), 9, 1.0)
    for label, v in mrps:  # back to p, or to its shadow -p/|p|^2 when |p| > 1
        n = sum(mpf(a) ** 2 for a in v)
        want = [mpf(a) / (1 if n <= 1 else -n) for a in v]
        check(max_diff(quat_to_mrp_ref(mrp_to_quat_ref(v)), want) < CHECK_TOL, f"MRP of {label}")
    counts["mrp_to_quat"] = write_table(
        "mrp_to_quat",
        ["p0", "p1", "p2"],
        Q_COLS,
        [(lb, v, mrp_to_quat_ref(v)) for lb, v in mrps],
        ["[2 p, 1 - |p|^2] / (1 + |p|^2), no sign change (|p| > 1 gives q3 < 0)"],
    )
    gibbs = vector_cases(
        F64, rng, ("1e-12", "1", "1e9", "1e12", "1e160", "1e300"), 20, 3.0
    ) + vector_cases(F32, rng, ("1e-6", "1", "1e9", "1e30"), 9, 3.0)
    counts["gibbs_to_quat"] = write_table(
        "gibbs_to_quat",
        ["g0", "g1", "g2"],
        Q_COLS,
        [(lb, g, gibbs_to_quat_ref(g)) for lb, g in gibbs],
        ["[g, 1] / sqrt(1 + |g|^2), q3 > 0"],
    )
    return counts


def transpose(c: Mat) -> Mat:
    return [[c[j][i] for j in range(3)] for i in range(3)]


# --- tables -------------------------------------------------------------------------------------

Q_COLS = ["q0", "q1", "q2", "q3"]
YPR_COLS = ["yaw", "pitch", "roll"]
DCM_COLS = [f"c{i}{j}" for i in range(3) for j in range(3)]


def write_table(
    name: str,
    cols_in: Sequence[str],
    cols_out: Sequence[str],
    rows: Sequence[Row],
    notes: Sequence[str],
    exact_out: bool = False,
    script: str = "generate.py",
) -> int:
    labels = [r[0] for r in rows]
    check(len(set(labels)) == len(labels), f"duplicate labels in {name}")
    lines = [
        "# " + " ".join(["label", *cols_in, *cols_out]),
        f"# inputs {len(cols_in)} outputs {len(cols_out)}; inputs exact (float repr), "
        + (
            f"outputs from mpmath {mp.dps}-digit values as float reprs"
            if exact_out
            else f"outputs mpmath {mp.dps}-digit values to {OUT_DIGITS} significant digits"
        ),
        *(f"# {n}" for n in notes),
        f"# written by tests/reference/{script}; do not edit",
    ]
    for label, xin, yout in rows:
        check(
            " " not in label and len(xin) == len(cols_in) and len(yout) == len(cols_out),
            f"row {label}",
        )
        check(all(math.isfinite(v) for v in xin), f"non-finite input in {label}")
        lines.append(
            " ".join(
                [
                    label,
                    *(repr(float(v)) for v in xin),
                    *(repr(float(v)) if exact_out else mp.nstr(v, OUT_DIGITS) for v in yout),
                ]
            )
        )
    (DATA / f"{name}.txt").write_text("\n".join(lines) + "\n")
    return len(rows)


# --- the atan2, sin and cos of c/src/simd/elementary.h -----------------------------------------


def head_tail(v: mpf) -> tuple[float, float]:
    """v as the nearest float64 and the float64 nearest the rest: ulp errors to ~1e-16 ulp."""
    h = float(v)
    return h, float(v - mpf(h))


def wide(rng: random.Random, p: Prec, lo: int, hi: int) -> float:
    """A random input with a random binary exponent in [lo, hi] and a random sign."""
    x = p.rnd(mpf(1 + rng.random()) * mpf(2) ** rng.randint(lo, hi))
    return -x if rng.random() < 0.5 else x


def atan2_cases(p: Prec, rng: random.Random, n: int) -> list[tuple[str, tuple[float, float]]]:
    """(y, x) over the whole range: random exponents (subnormal to huge, every quadrant),
    ratios near the reduction's breakpoints 7/16, 11/16 and 1, and near the axes."""
    emin, emax = (-149, 127) if p.is32 else (-1074, 1023)
    out = []
    for i in range(n):
        out.append(
            (f"{p.prefix}wide_{i}", (wide(rng, p, emin, emax - 1), wide(rng, p, emin, emax - 1)))
        )
    for i in range(n):
        x = wide(rng, p, -30, 30)
        t = mpf(rng.choice(("0.4375", "0.6875", "1"))) * (1 + (rng.random() - 0.5) * mpf(2) ** -20)
        t = t if i % 3 else mpf(rng.random())
        y = p.rnd(abs(x) * t) * (1 if rng.random() < 0.5 else -1)
        out.append((f"{p.prefix}ratio_{i}", (y, x) if i % 2 else (x, y)))
    for i in range(n // 4):
        a, b = wide(rng, p, -20, 20), wide(rng, p, emin, -30)
        out.append((f"{p.prefix}axis_{i}", (b, a) if i % 2 else (a, b)))
    return out


def sincos_cases(p: Prec, rng: random.Random, n: int) -> list[tuple[str, tuple[float]]]:
    """x over the whole range: uniform in one and in a thousand turns, random exponents
    (subnormal to the largest float), and the floats nearest to k pi/2 (where r = x - k pi/2
    is tiny and the argument reduction is tested) and k pi/2 + pi/4 (the reduction's ties)."""
    emin, emax = (-149, 127) if p.is32 else (-1074, 1023)
    kmax = 2**16 if p.is32 else 2**20  # QN_V_TRIG_MAX in units of pi/2
    out = []
    for i in range(n):
        out.append((f"{p.prefix}turn_{i}", (p.rnd(uniform(rng, -mp.pi, mp.pi)),)))
        out.append((f"{p.prefix}turns_{i}", (p.rnd(uniform(rng, -2000 * mp.pi, 2000 * mp.pi)),)))
        out.append((f"{p.prefix}wide_{i}", (wide(rng, p, emin, emax - 1),)))
        k = rng.randint(1, 64) if i % 2 else rng.randint(1, kmax)
        x = p.rnd(k * mp.pi / 2)
        for j, v in enumerate((x, p.up(x), p.rnd(k * mp.pi / 2 + mp.pi / 4))):
            out.append((f"{p.prefix}kpio2_{i}_{j}", (-v if i % 3 == 0 else v,)))
    return out


def vector_function_tables(rng: random.Random) -> dict[str, int]:
    rows_a = atan2_cases(F64, rng, 1000) + atan2_cases(F32, rng, 400)
    rows_s = sincos_cases(F64, rng, 300) + sincos_cases(F32, rng, 150)
    return {
        "atan2": write_table(
            "atan2",
            ["y", "x"],
            ["atan2_head", "atan2_tail"],
            [(lb, v, head_tail(mp.atan2(mpf(v[0]), mpf(v[1])))) for lb, v in rows_a],
            ["atan2(y, x) as the nearest float64 and the float64 nearest the rest"],
            exact_out=True,
        ),
        "sincos": write_table(
            "sincos",
            ["x"],
            ["sin_head", "sin_tail", "cos_head", "cos_tail"],
            [
                (lb, v, head_tail(mp.sin(mpf(v[0]))) + head_tail(mp.cos(mpf(v[0]))))
                for lb, v in rows_s
            ],
            ["sin(x), cos(x), each as the nearest float64 and the float64 nearest the rest"],
            exact_out=True,
        ),
    }


def main() -> None:
    start = time.perf_counter()
    DATA.mkdir(parents=True, exist_ok=True)
    rng = random.Random(SEED)
    counts: dict[str, int] = {}

    quats = quaternion_cases(F64, rng, 200) + quaternion_cases(F32, rng, 40)
    for label, q in quats:
        check_quaternion_case(label, q)
    counts["quat_to_ypr"] = write_table(
        "quat_to_ypr",
        Q_COLS,
        YPR_COLS,
        [(lb, q, quat_to_ypr_ref(q)) for lb, q in quats],
        [
            "3-2-1 angles of q/|q| [rad]; exact lock (C00 = C01 = 0 exactly): roll = 0,"
            " yaw = atan2(-C10, C11)"
        ],
    )
    counts["quat_to_dcm"] = write_table(
        "quat_to_dcm",
        Q_COLS,
        DCM_COLS,
        [(lb, q, flat(quat_to_dcm_exact(q))) for lb, q in quats],
        ["AN002 §3 DCM of q/|q|, row-major, v_body = C v_ned"],
    )
    counts["quat_to_axis_angle"] = write_table(
        "quat_to_axis_angle",
        Q_COLS,
        ["e0", "e1", "e2", "angle"],
        [(lb, q, quat_to_axis_angle_ref(q)) for lb, q in quats],
        [
            "angle in [0, pi]; axis = sign(w) v/|v|; angle 0: axis written as 0 0 1"
            " (any unit axis is valid); w == 0: axis sign ambiguous"
        ],
    )

    yprs = ypr_cases(F64, rng, 200) + ypr_cases(F32, rng, 60)
    ypr_q = []
    for label, v in yprs:
        q, c = ypr_to_quat_ref(v), ypr_to_dcm_ref(v)
        check(
            max_diff(flat(quat_to_dcm_mp(q)), flat(c)) < CHECK_TOL,
            f"ypr_to_quat formula on {label}",
        )
        ypr_q.append((label, v, q))
    counts["ypr_to_quat"] = write_table(
        "ypr_to_quat",
        YPR_COLS,
        Q_COLS,
        ypr_q,
        ["qz(yaw) qy(pitch) qx(roll), scalar last, sign with q3 >= 0"],
    )
    counts["ypr_to_dcm"] = write_table(
        "ypr_to_dcm",
        YPR_COLS,
        DCM_COLS,
        [(lb, v, flat(ypr_to_dcm_ref(v))) for lb, v in yprs],
        ["C = R1(roll) R2(pitch) R3(yaw), row-major"],
    )

    # DCM inputs: the case quaternions' exact DCMs rounded to the input precision
    dq_rows: list[Row] = []
    fwd_rows: list[Row] = []
    lock_rows: list[Row] = []
    entry_gap = {False: mpf(0), True: mpf(0)}
    dcms: list[tuple[str, tuple[float, ...], tuple[float, ...]]] = []
    for label, q in quats:
        if "scale_" in label or label.endswith(("identity_neg", "_negzero")):
            continue  # same rotation as another case once normalised
        p = F32 if label.startswith(F32.prefix) else F64
        c = tuple(p.rnd(v) for v in flat(quat_to_dcm_exact(q)))
        dcms.append((label, q, c))
        if "cube_" in label:  # the same exact DCM with -0.0 zeros: atan2(-0.0, -1) is -π
            dcms.append((f"{label}_negzero", q, tuple(-0.0 if v == 0 else v for v in c)))
    for label, q, c in dcms:
        p = F32 if label.startswith(F32.prefix) else F64
        qr = dcm_to_quat_ref(c)
        if exact_rotation(c):  # both ways agree; the Davenport K is checked on every case already
            check(sign_aligned_diff(qr, normalized(q)) < CHECK_TOL, f"Shepperd on {label}")
        near = quat_to_dcm_mp(qr)
        check(
            max_diff(flat(polar_rotation(c)), flat(near)) < CHECK_TOL,
            f"nearest rotation of {label}",
        )
        dq_rows.append((label, c, qr))
        if mp.hypot(near[0][0], near[0][1]) >= mpf("0.2"):
            ypr = ypr_of_dcm(near, lock=False)
            direct = [mp.atan2(c[1], c[0]), mp.asin(-mpf(c[2])), mp.atan2(c[5], c[8])]
            gap = max(
                abs(mp.atan2(mp.sin(a - b), mp.cos(a - b)))
                for a, b in zip(ypr, direct, strict=True)
            )
            entry_gap[p.is32] = max(entry_gap[p.is32], gap)
            fwd_rows.append((label, c, ypr))
        else:
            lock_rows.append((label, c, quat_to_ypr_ref(q)))
    counts["dcm_to_quat"] = write_table(
        "dcm_to_quat",
        DCM_COLS,
        Q_COLS,
        dq_rows,
        [
            "quaternion (q3 >= 0) of the rotation nearest to C in Frobenius norm"
            " (Davenport K top eigenvector)"
        ],
    )
    counts["dcm_to_ypr"] = write_table(
        "dcm_to_ypr",
        DCM_COLS,
        YPR_COLS,
        fwd_rows,
        [
            "3-2-1 angles of the rotation nearest to C; only cos(pitch) >= 0.2"
            " (lock cases: dcm_to_ypr_lock)"
        ],
    )
    counts["dcm_to_ypr_lock"] = write_table(
        "dcm_to_ypr_lock",
        DCM_COLS,
        YPR_COLS,
        lock_rows,
        [
            "cos(pitch) < 0.2: checked by backward error only; the angles are those of the",
            "rotation the input was rounded from, for information",
        ],
    )

    aas = axis_angle_cases(F64, rng, 40) + axis_angle_cases(F32, rng, 20)
    counts["axis_angle_to_quat"] = write_table(
        "axis_angle_to_quat",
        ["e0", "e1", "e2", "angle"],
        Q_COLS,
        [(lb, v, axis_angle_to_quat_ref(v[:3], v[3])) for lb, v in aas],
        ["[e sin(angle/2), cos(angle/2)] with e = axis/|axis|; no sign canonicalisation"],
    )

    rates = quat_rate_cases(F64, rng, 200) + quat_rate_cases(F32, rng, 60)
    for label, v in rates:
        check_kinematics(label, v[:4], v[4:])
    counts["quat_rate"] = write_table(
        "quat_rate",
        [*Q_COLS, "w0", "w1", "w2"],
        ["qd0", "qd1", "qd2", "qd3"],
        [(lb, v, quat_rate_ref(v[:4], v[4:])) for lb, v in rates],
        ["AN002 §5: qd = 1/2 Xi(q) omega, omega body rate [rad/s], q not normalised"],
    )

    # streams of their own, so that the tables above stay as they were
    counts.update(euler_tables(random.Random(SEED + 1), quats))
    counts.update(vector_function_tables(random.Random(SEED + 1)))

    for name, n in counts.items():
        print(f"{name:20s} {n:4d} rows")
    print(
        "dcm_to_ypr: nearest-rotation vs entry formulas differ by up to"
        f" {mp.nstr(entry_gap[False], 3)} rad (float64 rows),"
        f" {mp.nstr(entry_gap[True], 3)} rad (f32_ rows)"
    )
    print(f"generated in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
