"""Tests of quatnav._euler: Euler sequences, MRP and Gibbs vectors, against scipy,
identities and edge cases.

scipy's ``Rotation.from_quat(q)`` (active, body to reference) is the same attitude as
quatnav's q, so for each of the 24 sequences
``quat_to_euler(q, seq) == Rotation.from_quat(q).as_euler(seq)``, and
``quat_to_mrp(q) == Rotation.from_quat(q).as_mrp()``. float64 must agree to 1e-12,
float32 inputs to a few float32 epsilons of scipy in float64 on the same numbers; the
first and third angles are compared with their conditioning, 1/sin of the distance of
the middle angle to the lock. Inside scipy's lock band the angles are not unique and
the matrices they give are compared instead.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np
import pytest
from helpers import (
    DTYPES,
    EPS32,
    K32,
    flat_tol,
    scipy_euler,
    scipy_matrix_of_euler,
    unit,
)
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

import quatnav as qn

N = 100_000
# scipy sets the third angle to 0 within ~1e-7 rad of the lock; compare matrices there
SCIPY_BAND = 1e-6
INTRINSIC = [a + b + c for a in "XYZ" for b in "XYZ" for c in "XYZ" if a != b and b != c]
SEQS = INTRINSIC + [s.lower() for s in INTRINSIC]


def is_proper(seq: str) -> bool:
    return seq[0] == seq[2]


def lock_values(seq: str) -> tuple[float, float]:
    return (0.0, np.pi) if is_proper(seq) else (np.pi / 2, -np.pi / 2)


def lock_distance(seq: str, mid: np.ndarray) -> np.ndarray:
    """Distance of the middle angle to +-pi/2 (Tait-Bryan) or to 0, pi (proper)."""
    return np.minimum(mid, np.pi - mid) if is_proper(seq) else np.pi / 2 - np.abs(mid)


def euler_tolerance(dtype: type, seq: str, mid: np.ndarray) -> np.ndarray:
    """(n, 3): the outer angles' errors grow like eps / sin(distance to the lock)."""
    eps = np.finfo(np.float64).eps if dtype == np.float64 else EPS32
    base = flat_tol(dtype)
    outer = base + K32 * eps / np.maximum(np.sin(lock_distance(seq, mid)), 1e-300)
    return np.stack([outer, np.full_like(mid, base), outer], axis=-1)


def composing_axes(seq: str) -> tuple[int, int, int]:
    """Axes in the order q_a q_b q_c compose (Hamilton): intrinsic as written, extrinsic
    reversed."""
    ax = tuple("xyz".index(c) for c in seq.lower())
    return ax[::-1] if seq.islower() else ax  # type: ignore[return-value]


def exact_lock_quats(seq: str, n: int, rng: np.random.Generator, dtype: type) -> np.ndarray:
    """Quaternions exactly at the lock in dtype (test-only, from the components).

    With the composing axes i, j, k, m = 3 - i - j and s = +1 for cyclic (i, j, m):
    proper Euler is locked where w = v_i = 0 or v_j = v_m = 0; Tait-Bryan where
    w = -s v_j, v_i = -v_k or w = s v_j, v_i = v_k.
    """
    i, j, k = composing_axes(seq)
    m, s = 3 - i - j, 1.0 if (j - i) % 3 == 1 else -1.0
    t = rng.uniform(-np.pi, np.pi, n)
    r = 1.0 if is_proper(seq) else np.sqrt(0.5)
    c, d = (r * np.cos(t)).astype(dtype), (r * np.sin(t)).astype(dtype)
    first = rng.random(n) < 0.5
    q = np.zeros((n, 4), dtype)
    if is_proper(seq):
        q[:, j], q[:, m] = np.where(first, c, 0), np.where(first, d, 0)
        q[:, 3], q[:, i] = np.where(first, 0, c), np.where(first, 0, d)
    else:
        sign = np.where(first, -1, 1).astype(dtype)
        q[:, 3], q[:, i], q[:, j], q[:, k] = c, d, sign * dtype(s) * c, sign * d
    return q


# --- quat_to_euler against scipy -------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_quat_to_euler_matches_scipy(
    seq: str, dtype: type, random_quats: Callable[..., np.ndarray], angle_err: Callable
) -> None:
    q = random_quats(N, dtype)
    got = qn.quat_to_euler(q, seq)
    assert got.dtype == dtype and got.shape == (N, 3)
    ref = scipy_euler(q, seq)
    free = lock_distance(seq, ref[:, 1]) > SCIPY_BAND
    assert free.sum() > 0.99 * N
    err = angle_err(got[free], ref[free])
    tol = euler_tolerance(dtype, seq, ref[free, 1])
    worst = np.argmax(np.max(err / tol, axis=1))
    assert np.all(err <= tol), f"{seq}: q={q[free][worst]!r} got={got[free][worst]!r}"
    lo, hi = (0, np.pi) if is_proper(seq) else (-np.pi / 2, np.pi / 2)
    assert np.all((got[:, 1] >= lo) & (got[:, 1] <= hi))
    assert np.all(np.abs(got[:, [0, 2]]) <= np.float32(np.pi))
    # whatever scipy calls locked: the angles must still describe the attitude
    if (~free).any():
        back = scipy_matrix_of_euler(got[~free], seq)
        assert np.max(np.abs(back - Rotation.from_quat(q[~free]).as_matrix())) <= 4 * flat_tol(
            dtype
        )


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_quat_to_euler_at_gimbal_lock(
    seq: str, dtype: type, rng: np.random.Generator, angle_err: Callable
) -> None:
    """Up to and at each lock of the sequence: the middle angle agrees with scipy, the
    matrix of the angles is the attitude's, and at the exact lock the third angle is 0
    as in scipy (whose first angle then agrees too)."""
    n = 1000
    lock = rng.choice(lock_values(seq), n)
    gap = np.concatenate([[0.0, 0.0, 1e-15, 1e-12], 10.0 ** rng.uniform(-16, -6, n - 4)])
    mid = np.where(lock > 0, lock - gap, lock + gap) if not is_proper(seq) else np.abs(lock - gap)
    angles = np.stack([rng.uniform(-np.pi, np.pi, n), mid, rng.uniform(-np.pi, np.pi, n)], -1)
    exact = exact_lock_quats(seq, 200, rng, dtype)
    q = np.concatenate([Rotation.from_euler(seq, angles).as_quat().astype(dtype), exact])
    got = qn.quat_to_euler(q, seq)
    ref = scipy_euler(q, seq)
    assert np.all(angle_err(got[:, 1], ref[:, 1]) <= flat_tol(dtype)), "middle angle"
    back = scipy_matrix_of_euler(got, seq)
    want = Rotation.from_quat(q.astype(np.float64)).as_matrix()
    assert np.max(np.abs(back - want)) <= 4 * flat_tol(dtype)
    assert np.all(qn.gimbal_locked(q, seq, 1e-5))
    at = got[n:]
    assert np.all(at[:, 2] == 0) and np.all(qn.gimbal_locked(exact, seq, 0))
    assert np.all(ref[n:, 2] == 0)
    assert np.all(angle_err(at[:, 0], ref[n:, 0]) <= flat_tol(dtype))


@pytest.mark.parametrize("dtype", DTYPES)
def test_zyx_is_quat_to_ypr_bit_for_bit(
    dtype: type, random_quats: Callable[..., np.ndarray], rng: np.random.Generator
) -> None:
    q = random_quats(N, dtype) * rng.uniform(0.1, 10, (N, 1)).astype(dtype)
    q[:200] = exact_lock_quats("ZYX", 200, rng, dtype)
    assert qn.quat_to_euler(q, "ZYX").tobytes() == qn.quat_to_ypr(q).tobytes()
    ypr = rng.uniform(-7, 7, (N, 3)).astype(dtype)
    assert qn.euler_to_quat(ypr, "ZYX").tobytes() == qn.ypr_to_quat(ypr).tobytes()


@pytest.mark.parametrize("seq", INTRINSIC)
def test_extrinsic_is_reversed_intrinsic(
    seq: str, random_quats: Callable[..., np.ndarray], rng: np.random.Generator
) -> None:
    """'cba' is 'ABC' with the angles reversed, exactly (the C core runs one code path for
    both); at the lock each sequence keeps its own third angle 0."""
    rev = seq[::-1].lower()
    q = random_quats(10_000)
    a = rng.uniform(-4, 4, (10_000, 3))
    pairs = [
        (qn.quat_to_euler(q, rev), qn.quat_to_euler(q, seq)[:, ::-1]),
        (qn.euler_to_quat(a[:, ::-1], rev), qn.euler_to_quat(a, seq)),
    ]
    for got, want in pairs:
        assert np.array_equal(got, want)
    locked = exact_lock_quats(seq, 100, rng, np.float64)
    assert qn.gimbal_locked(locked, rev, 0).all(), "the same lock set"
    ea, er = qn.quat_to_euler(locked, seq), qn.quat_to_euler(locked, rev)
    assert np.all(ea[:, 2] == 0) and np.all(er[:, 2] == 0)


# --- euler_to_quat, round trips --------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_euler_to_quat_matches_scipy(
    seq: str, dtype: type, rng: np.random.Generator, quat_sign_err: Callable
) -> None:
    angles = rng.uniform(-2 * np.pi, 2 * np.pi, (N, 3)).astype(dtype)  # any angles
    got = qn.euler_to_quat(angles, seq)
    assert got.dtype == dtype and np.all(got[:, 3] >= 0)
    ref = Rotation.from_euler(seq, angles.astype(np.float64)).as_quat()
    assert np.max(quat_sign_err(got, ref)) <= flat_tol(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_round_trips(
    seq: str,
    dtype: type,
    random_quats: Callable[..., np.ndarray],
    rng: np.random.Generator,
    quat_sign_err: Callable,
    angle_err: Callable,
) -> None:
    """euler_to_quat(quat_to_euler(q)) == ±q to a few roundings; and back to the angles
    when they are in the principal ranges and 0.1 rad from the lock (where the
    conditioning amplifies the roundings of q by up to 1/sin(0.1) = 10)."""
    eps = float(np.finfo(dtype).eps)
    n = 20_000
    q = random_quats(n, dtype)
    back = qn.euler_to_quat(qn.quat_to_euler(q, seq), seq)
    assert np.max(quat_sign_err(back, q)) <= 4 * eps
    lo, hi = (0.1, np.pi - 0.1) if is_proper(seq) else (-np.pi / 2 + 0.1, np.pi / 2 - 0.1)
    a = np.stack(
        [rng.uniform(-3.1, 3.1, n), rng.uniform(lo, hi, n), rng.uniform(-3.1, 3.1, n)], -1
    ).astype(dtype)
    again = qn.quat_to_euler(qn.euler_to_quat(a, seq), seq)
    assert np.max(angle_err(again, a)) <= 64 * eps


@settings(max_examples=300, deadline=None)
@given(
    q=arrays(np.float64, 4, elements=st.floats(-1e6, 1e6, allow_subnormal=False)),
    seq=st.sampled_from(SEQS),
)
def test_round_trips_property(q: np.ndarray, seq: str) -> None:
    """Any finite non-zero q, any sequence: the angles, the MRP and the Gibbs vector all
    lead back to ±q/|q|."""
    assume(np.linalg.norm(q) > 1e-100)
    want = unit(q)

    def sign_err(got: np.ndarray) -> float:
        return float(min(np.max(np.abs(got - want)), np.max(np.abs(got + want))))

    assert sign_err(qn.euler_to_quat(qn.quat_to_euler(q, seq), seq)) <= 4e-15
    assert sign_err(qn.mrp_to_quat(qn.quat_to_mrp(q))) <= 4e-15
    g = qn.quat_to_gibbs(q)
    if np.isfinite(g).all():  # infinite (180°, or |v/w| beyond the floats): only the signs
        assert sign_err(qn.gibbs_to_quat(g)) <= 4e-15


def test_components_spanning_the_exponent_range() -> None:
    """|Z1| |Z2| of the method below the floats (1e-345): the angles are still those of
    the exact input (found by hypothesis; before the fix quat_to_ypr gave (0, 90°, 0))."""
    q = np.array([1e-45, 3e-300, -1e-45, 4e-300])
    assert np.allclose(qn.quat_to_ypr(q), [-np.pi / 2, np.pi / 2, np.pi / 2], rtol=0, atol=1e-15)
    want = unit(q)
    for seq in SEQS:
        back = qn.euler_to_quat(qn.quat_to_euler(q, seq), seq)
        assert min(np.max(np.abs(back - want)), np.max(np.abs(back + want))) <= 4e-16


def test_degrees(random_quats: Callable[..., np.ndarray]) -> None:
    q = random_quats(1000)
    for seq in ("ZYX", "zxz", "YXZ"):
        assert np.array_equal(
            qn.quat_to_euler(q, seq, degrees=True), np.degrees(qn.quat_to_euler(q, seq))
        )
        a = qn.quat_to_euler(q, seq)
        assert np.allclose(
            qn.euler_to_quat(np.degrees(a), seq, degrees=True),
            qn.euler_to_quat(a, seq),
            rtol=0,
            atol=1e-15,
        )
    assert np.array_equal(
        qn.gimbal_locked(q, "ZYX", 10, degrees=True), qn.gimbal_locked(q, "ZYX", np.radians(10))
    )


# --- gimbal_locked ---------------------------------------------------------------------------


@pytest.mark.parametrize("seq", SEQS)
def test_gimbal_locked_is_the_middle_angles_distance(
    seq: str, random_quats: Callable[..., np.ndarray]
) -> None:
    q = random_quats(N)
    dist = lock_distance(seq, scipy_euler(q, seq)[:, 1])
    for tol in (0.05, 0.3):
        got = qn.gimbal_locked(q, seq, tol)
        assert got.dtype == np.bool_
        clear = np.abs(dist - tol) > 1e-12
        assert np.array_equal(got[clear], dist[clear] <= tol)
        assert 0 < got.sum() < N
    assert not qn.gimbal_locked(q, seq, 0).any()
    assert qn.gimbal_locked(q, seq, np.pi / 2).all()


def test_gimbal_locked_broadcasts_tol_and_rejects_invalid() -> None:
    q = qn.ypr_to_quat([[0, 89.9, 0], [0, 45, 0]], degrees=True)
    got = qn.gimbal_locked(q[:, None, :], "ZYX", np.radians([0.05, 0.2, 50]))
    assert got.shape == (2, 3)
    assert got.tolist() == [[False, True, True], [False, False, True]]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        bad = qn.gimbal_locked([[0, 0, 0, 0], [np.nan, 0, 0, 1], [0, 0, 0, 1]], "ZYZ", 1.0)
    assert bad.tolist() == [False, False, True]
    assert not qn.gimbal_locked([0, 0, 0, 1], "ZYX", np.nan)


# --- the gufunc contract and errors ----------------------------------------------------------


@pytest.mark.parametrize(
    "seq", ["zyxz", "ZyX", "", "ZZX", "xyy", "abc", "XY", "ZYX ", None, 3, ["Z", "Y", "X"]]
)
def test_bad_sequence_is_a_value_error(seq: object) -> None:
    for call in (
        lambda: qn.quat_to_euler([0, 0, 0, 1], seq),  # type: ignore[arg-type]
        lambda: qn.euler_to_quat([0, 0, 0], seq),  # type: ignore[arg-type]
        lambda: qn.gimbal_locked([0, 0, 0, 1], seq, 0.1),  # type: ignore[arg-type]
    ):
        with pytest.raises(ValueError, match="upper case for an intrinsic sequence"):
            call()


# --- MRP ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_mrp_matches_scipy(dtype: type, random_quats: Callable[..., np.ndarray]) -> None:
    q = random_quats(N, dtype)  # both signs of w
    got = qn.quat_to_mrp(q)
    assert got.dtype == dtype
    assert np.all(np.linalg.norm(got.astype(np.float64), axis=-1) <= 1 + 4 * np.finfo(dtype).eps)
    ref = Rotation.from_quat(q.astype(np.float64)).as_mrp()
    assert np.max(np.abs(got - ref)) <= flat_tol(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_mrp_to_quat_matches_scipy_and_shadow(
    dtype: type, rng: np.random.Generator, quat_sign_err: Callable
) -> None:
    p = (rng.standard_normal((N, 3)) * rng.uniform(0, 1.5, (N, 1))).astype(dtype)
    got = qn.mrp_to_quat(p)
    assert got.dtype == dtype
    ref = Rotation.from_mrp(p.astype(np.float64)).as_quat()
    assert np.max(quat_sign_err(got, ref)) <= flat_tol(dtype)
    n2 = np.sum(p.astype(np.float64) ** 2, axis=-1)
    assert np.array_equal(got[:, 3] < 0, n2 > 1)  # the formula's sign: q3 < 0 on the shadow
    shadow = (-p.astype(np.float64) / n2[:, None]).astype(dtype)
    assert np.max(np.abs(qn.mrp_to_quat(shadow) + got)) <= 4 * flat_tol(dtype)


def test_mrp_is_e_tan_quarter_angle_and_round_trips(
    random_quats: Callable[..., np.ndarray], quat_sign_err: Callable
) -> None:
    q = random_quats(N)
    axis, angle = qn.quat_to_axis_angle(q)
    p = qn.quat_to_mrp(q)
    assert np.max(np.abs(p - axis * np.tan(angle / 4)[:, None])) <= 1e-15
    back = qn.mrp_to_quat(p)
    assert np.all(back[:, 3] >= 0)
    assert np.max(quat_sign_err(back, q)) <= 1e-15


def test_mrp_at_180_degrees() -> None:
    """|p| == 1 exactly; q and -q (w = +-0) give p and -p, both the same attitude."""
    e = np.array([0.48, -0.6, 0.64])
    p = qn.quat_to_mrp(np.append(e, 0.0))
    assert np.array_equal(p, e)
    assert np.array_equal(qn.quat_to_mrp(np.append(-e, -0.0)), -e)  # w = -0 counts as +0
    assert np.array_equal(qn.mrp_to_quat(e), np.append(e, 0.0))
    # across the 180 degree switch the MRP jumps to the other side of the unit sphere
    near = qn.quat_to_mrp([[*(e * np.sqrt(1 - 1e-18)), 1e-9], [*(e * np.sqrt(1 - 1e-18)), -1e-9]])
    assert np.allclose(near[0], e, atol=2e-9) and np.allclose(near[1], -e, atol=2e-9)


# --- Gibbs vectors ----------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_gibbs_is_v_over_w(dtype: type, random_quats: Callable[..., np.ndarray]) -> None:
    q = random_quats(N, dtype)
    got = qn.quat_to_gibbs(q)
    assert got.dtype == dtype
    assert np.array_equal(got, q[:, :3] / q[:, 3:])  # one correctly rounded division each
    assert np.array_equal(qn.quat_to_gibbs(-q), got)
    # e tan(theta/2), where tan is well-conditioned in the angle (up to 120 degrees)
    axis, angle = qn.quat_to_axis_angle(q.astype(np.float64))
    some = angle < 2 * np.pi / 3
    g = axis[some] * np.tan(angle[some] / 2)[:, None]
    assert np.max(np.abs(got[some] - g)) <= 16 * float(np.finfo(dtype).eps)


def test_gibbs_at_180_degrees_is_infinite_not_nan() -> None:
    q = np.array([[1.0, 0, 0, 0], [-1.0, -0.0, -0.0, -0.0], [0.6, 0, -0.8, 0], [0, 0, 1, -0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no divide-by-zero warning either
        g = qn.quat_to_gibbs(q)
    assert not np.isnan(g).any()
    inf = np.inf
    assert g.tolist() == [[inf, 0, 0], [inf, 0, 0], [inf, 0, -inf], [0, 0, -inf]]
    back = qn.gibbs_to_quat(g)
    h = np.sqrt(0.5)
    assert np.allclose(back, [[1, 0, 0, 0], [1, 0, 0, 0], [h, 0, -h, 0], [0, 0, -1, 0]], atol=1e-16)


@pytest.mark.parametrize("dtype", DTYPES)
def test_gibbs_round_trip_and_huge(
    dtype: type, random_quats: Callable[..., np.ndarray], quat_sign_err: Callable
) -> None:
    q = random_quats(N, dtype)
    back = qn.gibbs_to_quat(qn.quat_to_gibbs(q))
    assert back.dtype == dtype and np.all(back[:, 3] >= 0)
    assert np.max(quat_sign_err(back, q)) <= 4 * float(np.finfo(dtype).eps)
    huge = np.array([[1e300, 0, -1e300], [0, 1e200, 0]])
    assert np.allclose(qn.gibbs_to_quat(huge), [[np.sqrt(0.5), 0, -np.sqrt(0.5), 0], [0, 1, 0, 0]])
