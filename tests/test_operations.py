"""Tests of quatnav._operations: compose, invert, normalize, rotate vectors, rotation
vectors, distance, slerp, mean, vector alignment (Wahba) and random attitudes.

Each function is checked against its defining identity (docs/CONVENTIONS.md), against an
independent oracle and on named edge cases (identity, 180°, p = ±q, tiny angles, non-unit
inputs), in float64 and float32. The oracles are scipy.spatial.transform (scalar last, but
its matrix maps body to reference: quatnav's DCM is scipy's matrix transposed, so
``multiply(p, q)`` is scipy's ``r(q) * r(p)``) and the ``reference_*`` functions of
helpers.py. The gufunc contract is test_gufunc.py's.

Tolerances are K * eps(dtype), relative to the natural scale of the result.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from helpers import (
    DTYPES,
    EDGE_QUATS,
    FAST,
    IDENTITY,
    K,
    axes,
    cast,
    eps,
    f64,
    norm,
    quat_property,
    quats,
    reference_align,
    reference_angle,
    reference_axis_angle,
    reference_compose,
    reference_dcm,
    reference_mean,
    reference_slerp,
    unit,
    vectors,
    with_edges,
)
from hypothesis import assume, example, given
from hypothesis import strategies as st
from scipy import stats
from scipy.spatial.transform import Rotation, Slerp

import quatnav as qn


def assert_equal_up_to_sign(got: np.ndarray, expected: np.ndarray) -> None:
    """Bit-exact equality with +expected or -expected, row by row."""
    got, expected = np.asarray(got), np.asarray(expected)
    plus = np.all(got == expected, axis=-1)
    minus = np.all(got == -expected, axis=-1)
    assert np.all(plus | minus), f"got {got!r}, expected ±{expected!r} exactly"


# --- named edge cases ------------------------------------------------------

P0 = unit([0.3, -0.5, 0.1, 0.8])

EDGE_PAIRS: dict[str, tuple[np.ndarray, np.ndarray]] = {
    "identity, identity": (IDENTITY, IDENTITY),
    "identity, 180 deg about x": (IDENTITY, np.array([1.0, 0.0, 0.0, 0.0])),
    "180 deg apart, oblique": (P0, reference_compose(reference_axis_angle([0, 3, 4], np.pi), P0)),
    "almost 180 deg apart (w = 1e-12)": (IDENTITY, np.array([0.6, 0.0, 0.8, 1e-12])),
    "p = q": (P0, P0.copy()),
    "p = -q": (P0, -P0),
    "1e-10 rad apart": (P0, reference_compose(reference_axis_angle([1, 2, 3], 1e-10), P0)),
    "1e-10 rad apart, q negated": (
        P0,
        -reference_compose(reference_axis_angle([-3, 1, 2], 1e-10), P0),
    ),
    "90 deg apart, non-unit": (2e3 * P0, 1e-3 * np.array([0.0, 0.0, 1.0, 1.0])),
}


# --- multiply, conjugate ---------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@given(p=quats, q=quats)
@with_edges(("p", "q"), EDGE_PAIRS)
@FAST
def test_multiply_composes_dcms(dtype: type, p: np.ndarray, q: np.ndarray) -> None:
    """quat_to_dcm(multiply(p, q)) == quat_to_dcm(p) @ quat_to_dcm(q); no normalization."""
    p, q = cast(p, dtype), cast(q, dtype)
    m = qn.multiply(p, q)
    assert m.dtype == dtype and m.shape == (4,)
    scale = np.linalg.norm(f64(p)) * np.linalg.norm(f64(q))
    tol = K * eps(dtype)
    np.testing.assert_allclose(
        qn.quat_to_dcm(f64(m)), reference_dcm(p) @ reference_dcm(q), rtol=0, atol=tol
    )
    np.testing.assert_allclose(m, reference_compose(p, q), rtol=0, atol=tol * scale)
    # Norms multiply: |p q| = |p| |q|.
    assert abs(np.linalg.norm(f64(m)) - scale) <= tol * scale


def test_multiply_matches_scipy(random_quats: Callable, quat_sign_err: Callable) -> None:
    p, q = random_quats(2000), random_quats(2000)
    expected = (Rotation.from_quat(q) * Rotation.from_quat(p)).as_quat()
    assert np.all(quat_sign_err(qn.multiply(p, q), expected) <= 1e-15)


@quat_property
def test_multiply_identity_is_exact(dtype: type, q: np.ndarray) -> None:
    q = cast(q, dtype)
    one = IDENTITY.astype(dtype)
    np.testing.assert_array_equal(qn.multiply(one, q), q)
    np.testing.assert_array_equal(qn.multiply(q, one), q)


@pytest.mark.parametrize("dtype", DTYPES)
def test_multiply_associative_not_commutative(dtype: type, random_quats: Callable) -> None:
    a, b, c = (random_quats(200, dtype) for _ in range(3))
    left = qn.multiply(qn.multiply(a, b), c)
    right = qn.multiply(a, qn.multiply(b, c))
    np.testing.assert_allclose(left, right, rtol=0, atol=2 * K * eps(dtype))
    # The order matters, and it is the DCM order (checked above), not the reverse.
    assert np.min(np.max(np.abs(f64(qn.multiply(a, b)) - f64(qn.multiply(b, a))), -1)) > 1e-3


def test_multiply_order_named() -> None:
    """Yaw 90° then pitch 90° (3-2-1): C = R2(pitch) R3(yaw) = C(pitch) C(yaw)."""
    yaw, pitch = reference_axis_angle([0, 0, 1], np.pi / 2), reference_axis_angle([0, 1, 0], 1.0)
    np.testing.assert_allclose(
        qn.multiply(pitch, yaw), qn.ypr_to_quat([np.pi / 2, 1.0, 0.0]), rtol=0, atol=1e-15
    )


@quat_property
def test_conjugate_is_inverse(dtype: type, q: np.ndarray) -> None:
    q = cast(q, dtype)
    c = qn.conjugate(q)
    assert c.dtype == dtype
    np.testing.assert_array_equal(c, q * np.array([-1, -1, -1, 1], dtype))
    n2 = float(f64(q) @ f64(q))
    tol = K * eps(dtype) * n2
    np.testing.assert_allclose(qn.multiply(q, c), n2 * IDENTITY, rtol=0, atol=tol)
    np.testing.assert_allclose(qn.multiply(c, q), n2 * IDENTITY, rtol=0, atol=tol)
    np.testing.assert_allclose(qn.quat_to_dcm(c), reference_dcm(q).T, rtol=0, atol=K * eps(dtype))


# --- normalize -------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, exponent=st.integers(-300, 300))
@with_edges("q", EDGE_QUATS, exponent=300)
@with_edges("q", EDGE_QUATS, exponent=-300)
@FAST
def test_normalize_any_norm(dtype: type, q: np.ndarray, exponent: int) -> None:
    """|normalize(s q)| = 1 and the direction is that of q, for |s q| from 1e-300 to 1e300
    (1e-30 to 1e30 in float32)."""
    s = 10.0 ** (exponent if dtype == np.float64 else exponent // 10)
    scaled = cast(f64(q) * s, dtype)
    assume(np.all(np.isfinite(scaled)) and np.any(scaled != 0))
    got = qn.normalize(scaled)
    assert got.dtype == dtype
    tol = K * eps(dtype)
    assert abs(np.linalg.norm(f64(got)) - 1) <= tol
    np.testing.assert_allclose(got, unit(q), rtol=0, atol=tol)


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats)
@with_edges("q", EDGE_QUATS)
@with_edges(
    "q",
    {
        "w = 0, x < 0": np.array([-0.6, 0.8, 0.0, 0.0]),
        "w = 0, x = 0, y < 0": np.array([0.0, -0.6, 0.8, 0.0]),
        "w = -0.0, z < 0": np.array([0.0, 0.0, -1.0, -0.0]),
        "w = 0, x = -0.0, y = 0, z < 0": np.array([-0.0, 0.0, -2.0, 0.0]),
    },
)
@FAST
def test_normalize_canonical(dtype: type, q: np.ndarray) -> None:
    """canonical=True is ±normalize(q), exactly, with q3 >= 0 (q3 = 0: first nonzero > 0)."""
    q = cast(q, dtype)
    plain = qn.normalize(q)
    canon = qn.normalize(q, canonical=True)
    assert canon.dtype == dtype
    assert_equal_up_to_sign(canon, plain)
    assert canon[3] >= 0
    if canon[3] == 0:
        first = canon[np.flatnonzero(canon)[0]]
        assert first > 0, f"{canon!r}: first nonzero component must be positive"
    np.testing.assert_array_equal(qn.normalize(-q, canonical=True), canon)


@pytest.mark.parametrize(
    ("q", "expected"),
    [
        ([0.0, 0.0, 0.0, -2.0], [0.0, 0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
        ([0.0, 0.0, -3.0, -0.0], [0.0, 0.0, 1.0, 0.0]),
        ([0.0, -0.6, 0.8, 0.0], [0.0, 0.6, -0.8, 0.0]),
        ([3e-300, 0.0, 0.0, -4e-300], [-0.6, 0.0, 0.0, 0.8]),
        ([3e300, 0.0, 0.0, -4e300], [-0.6, 0.0, 0.0, 0.8]),
    ],
)
def test_normalize_canonical_named(q: list[float], expected: list[float]) -> None:
    np.testing.assert_allclose(qn.normalize(q, canonical=True), expected, rtol=0, atol=2e-16)


@pytest.mark.parametrize("canonical", [False, True])
@pytest.mark.parametrize("dtype", DTYPES)
def test_normalize_invalid_is_nan(dtype: type, canonical: bool) -> None:
    bad = [[0, 0, 0, 0], [0, 0, 0, -0.0], [np.nan, 0, 0, 1], [0, np.inf, 0, 1], [0, 0, 0, -np.inf]]
    good = [0.1, 0.2, 0.3, 0.9]
    q = np.array([good, *bad, good], dtype)
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        got = qn.normalize(q, canonical=canonical)
    assert np.all(np.isnan(got[1:-1]))
    np.testing.assert_allclose(got[[0, -1]], np.tile(unit(good), (2, 1)), atol=K * eps(dtype))


# --- to_body, to_ref -------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, v=vectors)
@with_edges("q", EDGE_QUATS, v=np.array([1.0, -2.0, 0.5]))
@FAST
def test_to_body_to_ref(dtype: type, q: np.ndarray, v: np.ndarray) -> None:
    """to_body(q, v) == quat_to_dcm(q) @ v and to_ref(q, v) == quat_to_dcm(q).T @ v."""
    q, v = cast(q, dtype), cast(v, dtype)
    body, ref = qn.to_body(q, v), qn.to_ref(q, v)
    assert body.dtype == dtype and ref.dtype == dtype
    C = reference_dcm(q)
    # Relative to |v| (2 max|v_i| >= |v| without underflow), but subnormal vectors only
    # have absolute precision.
    tiny = 4 * K * float(np.finfo(dtype).smallest_subnormal)
    tol = K * eps(dtype) * 2 * float(np.max(np.abs(f64(v)))) + tiny
    np.testing.assert_allclose(body, C @ f64(v), rtol=0, atol=tol)
    np.testing.assert_allclose(ref, C.T @ f64(v), rtol=0, atol=tol)
    np.testing.assert_allclose(qn.to_ref(q, body), v, rtol=0, atol=2 * tol)
    np.testing.assert_allclose(qn.to_body(q, ref), v, rtol=0, atol=2 * tol)


@pytest.mark.parametrize("scale", [1e-200, 1e-3, 1e3, 1e200])
def test_to_body_treats_q_as_unit(scale: float) -> None:
    q, v = np.array([0.1, -0.2, 0.3, 0.9]), np.array([1.0, -2.0, 0.5])
    np.testing.assert_allclose(qn.to_body(scale * q, v), reference_dcm(q) @ v, atol=1e-15 * 3)
    np.testing.assert_allclose(qn.to_ref(scale * q, v), reference_dcm(q).T @ v, atol=1e-15 * 3)


def test_to_body_matches_scipy(random_quats: Callable, rng: np.random.Generator) -> None:
    q, v = random_quats(5000), rng.uniform(-10, 10, (5000, 3))
    r = Rotation.from_quat(q)
    np.testing.assert_allclose(qn.to_body(q, v), r.apply(v, inverse=True), rtol=0, atol=1e-13)
    np.testing.assert_allclose(qn.to_ref(q, v), r.apply(v), rtol=0, atol=1e-13)


def test_to_body_named() -> None:
    """After a yaw of 90° north is the body's -y axis; nose up 90°: down is body -x."""
    yaw90 = qn.ypr_to_quat([90, 0, 0], degrees=True)
    pitch90 = qn.ypr_to_quat([0, 90, 0], degrees=True)
    np.testing.assert_allclose(qn.to_body(yaw90, [1, 0, 0]), [0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(qn.to_ref(yaw90, [0, -1, 0]), [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(qn.to_body(pitch90, [0, 0, 1]), [-1, 0, 0], atol=1e-15)


@pytest.mark.parametrize("func", ["to_body", "to_ref"])
def test_to_body_invalid_q_is_nan(func: str) -> None:
    q = np.array([[0.0, 0, 0, 1], [0, 0, 0, 0], [np.nan, 0, 0, 1], [np.inf, 0, 0, 1]])
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        got = getattr(qn, func)(q, [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(got[0], [1, 2, 3])
    assert np.all(np.isnan(got[1:]))


# --- rotation vectors ------------------------------------------------------


@pytest.mark.parametrize(
    ("dtype", "angles"),
    [
        (np.float64, st.floats(1e-300, np.pi)),
        (np.float32, st.floats(1e-30, float(np.nextafter(np.float32(np.pi), 0)))),
    ],
    ids=["float64", "float32"],
)
@given(data=st.data(), e=axes)
@FAST
def test_rotvec_round_trip(dtype: type, angles: Any, data: Any, e: np.ndarray) -> None:
    """rotvec_to_quat(θ e) == axis_angle_to_quat(e, θ); quat_to_rotvec inverts it to
    relative precision for θ from 1e-300 (1e-30 in float32) up to π."""
    theta = data.draw(
        angles | st.sampled_from([1e-300, 1e-200, 1e-10, 1e-5, np.pi - 1e-12, np.pi]),
        label="theta",
    )
    r = cast(unit(e) * theta, dtype)
    r64 = f64(r)
    angle = float(norm(r64))
    assume(0 < angle <= np.pi and np.all(np.isfinite(r)))
    q = qn.rotvec_to_quat(r)
    assert q.dtype == dtype
    tol = K * eps(dtype)
    # [e sin(θ/2), cos(θ/2)], with the vector part to relative precision.
    expected = np.append(r64 * (np.sin(angle / 2) / angle), np.cos(angle / 2))
    assert norm(f64(q[:3]) - expected[:3]) <= tol * norm(expected[:3])
    assert abs(f64(q[3]) - expected[3]) <= tol
    back = qn.quat_to_rotvec(q)
    assert back.dtype == dtype
    if angle < np.pi - 1e-6:
        assert norm(f64(back) - r64) <= 2 * tol * angle
    else:  # at π the sign of the axis is the rounding's choice
        assert min(norm(f64(back) - r64), norm(f64(back) + r64)) <= 2 * tol
    assert norm(f64(back)) <= np.pi * (1 + K * eps(dtype))


@pytest.mark.parametrize("theta", [1e-300, 1e-100, 1e-20, 1e-10, 1e-5, 1.0, 3.0, np.pi])
def test_rotvec_matches_scipy(theta: float) -> None:
    e = unit([[1, 2, 3], [-3, 0.5, 1], [0, 0, -1], [0.6, -0.8, 0]])
    r = e * theta
    q = qn.rotvec_to_quat(r)
    expected = Rotation.from_rotvec(r).as_quat()
    np.testing.assert_allclose(q[:, :3], expected[:, :3], rtol=4 * eps(np.float64), atol=0)
    np.testing.assert_allclose(q[:, 3], expected[:, 3], rtol=0, atol=2 * eps(np.float64))
    np.testing.assert_allclose(qn.quat_to_rotvec(q), r, rtol=K * eps(np.float64), atol=0)


@quat_property
def test_quat_to_rotvec_any_quaternion(dtype: type, q: np.ndarray, quat_sign_err: Callable) -> None:
    """|quat_to_rotvec(q)| in [0, π], the same for q and -q, and it gives back ±q/|q|."""
    q = cast(q, dtype)
    r = qn.quat_to_rotvec(q)
    assert r.dtype == dtype
    angle = norm(f64(r))
    assert angle <= np.pi * (1 + K * eps(dtype))
    tol = K * eps(dtype)
    tiny = K * float(np.finfo(dtype).smallest_subnormal)  # subnormal r: absolute precision
    assert abs(angle - reference_angle(IDENTITY, q)) <= tol * angle + tiny
    assert quat_sign_err(qn.rotvec_to_quat(r), unit(q)) <= tol
    if angle < np.pi - 1e-6:
        np.testing.assert_array_equal(qn.quat_to_rotvec(-q), r)
    scipy = Rotation.from_quat(f64(q)).as_rotvec()
    if angle < np.pi - 1e-6:
        assert norm(f64(r) - scipy) <= tol * angle + tiny


@given(e=axes, angle=st.floats(np.pi + 1e-6, 2 * np.pi - 1e-6))
@FAST
def test_rotvec_beyond_pi_wraps(e: np.ndarray, angle: float) -> None:
    """θ e with θ in (π, 2π) is the rotation (2π - θ) about -e."""
    r = unit(e) * angle
    back = qn.quat_to_rotvec(qn.rotvec_to_quat(r))
    np.testing.assert_allclose(back, r * (1 - 2 * np.pi / angle), rtol=0, atol=K * 4e-16)


@pytest.mark.parametrize("dtype", DTYPES)
def test_rotvec_zero_is_identity(dtype: type) -> None:
    np.testing.assert_array_equal(qn.rotvec_to_quat(np.zeros(3, dtype)), IDENTITY)
    np.testing.assert_array_equal(qn.quat_to_rotvec(IDENTITY.astype(dtype)), np.zeros(3))
    np.testing.assert_array_equal(qn.quat_to_rotvec(-IDENTITY.astype(dtype)), np.zeros(3))
    assert qn.rotvec_to_quat(np.zeros(3, dtype)).dtype == dtype


# --- angle_between ---------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@given(p=quats, q=quats)
@with_edges(("p", "q"), EDGE_PAIRS)
@FAST
def test_angle_between(dtype: type, p: np.ndarray, q: np.ndarray) -> None:
    """Angle of the relative attitude in [0, π]; symmetric, sign-independent,
    invariant under composing both with the same rotation on either side."""
    p, q = cast(p, dtype), cast(q, dtype)
    a = qn.angle_between(p, q)
    assert np.asarray(a).dtype == dtype and np.shape(a) == ()
    tol = K * eps(dtype)
    assert 0 <= a <= dtype(np.pi)
    assert abs(a - reference_angle(p, q)) <= tol
    assert abs(qn.angle_between(q, p) - a) <= tol
    assert qn.angle_between(-p, q) == a
    assert qn.angle_between(p, -q) == a
    r = cast(unit([0.2, -0.7, 0.4, 0.5]), dtype)
    assert abs(qn.angle_between(qn.multiply(r, p), qn.multiply(r, q)) - a) <= 4 * tol
    assert abs(qn.angle_between(qn.multiply(p, r), qn.multiply(q, r)) - a) <= 4 * tol
    assert qn.angle_between(p, p) <= tol


@pytest.mark.parametrize("theta", [1e-100, 1e-15, 1e-10, 1e-8, 1e-5, 3.0, np.pi - 1e-12])
def test_angle_between_tiny_and_large_angles(theta: float, random_quats: Callable) -> None:
    """From the identity the angle has relative precision; between rotated copies of a
    random attitude the absolute error is ~1e-16 (acos of a dot product gives 0 at 1e-10)."""
    for e in ([1, 2, 3], [0, 0, -1], [-0.3, 0.9, 0.1]):
        q = reference_axis_angle(e, theta)
        assert abs(qn.angle_between(IDENTITY, q) - theta) <= 4 * eps(np.float64) * theta
        assert abs(qn.angle_between(q, -IDENTITY) - theta) <= 4 * eps(np.float64) * theta
    p = random_quats(200)
    rel = reference_axis_angle([1, -2, 0.5], theta)
    q = reference_compose(np.broadcast_to(rel, p.shape), p)
    err = np.abs(qn.angle_between(p, q) - theta)
    assert np.max(err) <= K * eps(np.float64), f"max error {np.max(err):.3g} rad at {theta=}"


def test_angle_between_matches_scipy(random_quats: Callable) -> None:
    p, q = random_quats(5000), random_quats(5000)
    expected = (Rotation.from_quat(p).inv() * Rotation.from_quat(q)).magnitude()
    np.testing.assert_allclose(qn.angle_between(p, q), expected, rtol=0, atol=1e-14)


def test_angle_between_invalid_is_nan() -> None:
    p = np.array([[0.0, 0, 0, 1], [0, 0, 0, 0], [np.nan, 0, 0, 1], [0, 0, np.inf, 1]])
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        got = qn.angle_between(p, [0.0, 0.0, 1.0, 1.0])
    assert abs(got[0] - np.pi / 2) <= 4 * eps(np.float64)
    assert np.all(np.isnan(got[1:]))


# --- slerp -----------------------------------------------------------------


def wrapped(angle: np.ndarray) -> np.ndarray:
    """The rotation angle in [0, π] of a rotation by `angle` about a fixed axis."""
    a = np.abs(angle) % (2 * np.pi)
    return np.minimum(a, 2 * np.pi - a)


@pytest.mark.parametrize("dtype", DTYPES)
@given(p=quats, q=quats)
@with_edges(("p", "q"), EDGE_PAIRS)
@FAST
def test_slerp_endpoints_are_exact(dtype: type, p: np.ndarray, q: np.ndarray) -> None:
    p, q = cast(p, dtype), cast(q, dtype)
    s0, s1 = qn.slerp(p, q, 0.0), qn.slerp(p, q, 1.0)
    assert s0.dtype == dtype and s1.dtype == dtype
    np.testing.assert_array_equal(s0, qn.normalize(p))
    assert_equal_up_to_sign(s1, qn.normalize(q))


@pytest.mark.parametrize("dtype", DTYPES)
@given(p=quats, q=quats, t=st.floats(-1.5, 2.5))
@with_edges(("p", "q"), EDGE_PAIRS, t=0.3)
@with_edges(("p", "q"), EDGE_PAIRS, t=-0.7)
@with_edges(("p", "q"), EDGE_PAIRS, t=2.0)
@example(p=P0, q=EDGE_PAIRS["1e-10 rad apart"][1], t=0.3).via("1e-10 rad apart, t = 0.3")
@example(p=P0, q=EDGE_PAIRS["1e-10 rad apart"][1], t=-2.0).via("1e-10 rad apart, t = -2")
@example(p=IDENTITY, q=reference_axis_angle([1, 1, 0], 1.0), t=3.0).via("t = 3")
@FAST
def test_slerp_constant_speed_on_great_circle(
    dtype: type, p: np.ndarray, q: np.ndarray, t: float, quat_sign_err: Callable
) -> None:
    """Unit result at angle |t| θ from p and |1 - t| θ from q, θ = angle_between(p, q);
    for t outside [0, 1] it extrapolates along the same great circle."""
    p, q = cast(p, dtype), cast(q, dtype)
    t = float(cast(t, dtype))
    s = qn.slerp(p, q, cast(t, dtype))
    assert s.dtype == dtype and np.all(np.isfinite(s))
    s64 = f64(s)
    tol = K * eps(dtype) * (1 + abs(t))
    assert abs(np.linalg.norm(s64) - 1) <= K * eps(dtype)
    theta = reference_angle(p, q)
    assert abs(reference_angle(s64, p) - wrapped(t * theta)) <= tol
    assert abs(reference_angle(s64, q) - wrapped((1 - t) * theta)) <= tol
    if theta < np.pi - 1e-6:  # the shortest path is unique: compare with the definition
        assert quat_sign_err(s64, reference_slerp(p, q, t)) <= tol
        assert quat_sign_err(qn.slerp(p, -q, cast(t, dtype)), s64) <= tol


@pytest.mark.parametrize("dtype", DTYPES)
@given(p=quats, t=st.floats(-2.0, 3.0))
@with_edges("p", EDGE_QUATS, t=0.4)
@with_edges("p", EDGE_QUATS, t=-1.5)
@FAST
def test_slerp_same_attitude_returns_p(dtype: type, p: np.ndarray, t: float) -> None:
    """p = q and p = -q: no 0/0, the result is p itself."""
    p, t_ = cast(p, dtype), cast(t, dtype)
    expected = qn.normalize(p)
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        for q in (p, -p, p * dtype(3.0)):
            s = qn.slerp(p, q, t_)
            np.testing.assert_allclose(s, expected, rtol=0, atol=K * eps(dtype))


def test_slerp_matches_scipy(random_quats: Callable, rng: np.random.Generator) -> None:
    keys = random_quats(1001)
    times = np.arange(1000) + rng.uniform(0, 1, 1000)
    expected = Slerp(np.arange(1001.0), Rotation.from_quat(keys))(times)
    got = qn.slerp(keys[:-1], keys[1:], times - np.arange(1000))  # exact fractions of times
    np.testing.assert_allclose(
        qn.quat_to_dcm(got), expected.as_matrix().swapaxes(-1, -2), rtol=0, atol=1e-13
    )


def test_slerp_broadcasts_t() -> None:
    p, q = IDENTITY, reference_axis_angle([0, 0, 1], 2.0)
    t = np.linspace(-0.5, 1.5, 9)
    s = qn.slerp(p, q, t)
    assert s.shape == (9, 4)
    # About the fixed axis z the slerp is the rotation by 2 t.
    np.testing.assert_allclose(qn.quat_to_rotvec(s)[:, 2], 2 * t, rtol=0, atol=1e-15)
    np.testing.assert_allclose(qn.quat_to_rotvec(s)[:, :2], 0, atol=1e-16)
    assert qn.slerp(np.stack([p, q]), q, t[:, None]).shape == (9, 2, 4)


def test_slerp_180_degrees() -> None:
    """Exactly 180° apart both ways are shortest; the result is on a half great circle."""
    for q in ([1.0, 0, 0, 0], [0, 0.6, 0.8, 0]):
        for t in (0.25, 0.5, 0.75):
            s = qn.slerp(IDENTITY, q, t)
            assert abs(qn.angle_between(s, IDENTITY) - t * np.pi) <= 4e-16 * 4
            assert abs(qn.angle_between(s, q) - (1 - t) * np.pi) <= 4e-16 * 4
            axis, _ = qn.quat_to_axis_angle(s)
            assert min(np.abs(axis - q[:3]).max(), np.abs(axis + q[:3]).max()) <= 1e-15


# --- mean ------------------------------------------------------------------


def clustered(rng: np.random.Generator, center: np.ndarray, n: int, sigma: float) -> np.ndarray:
    """n attitudes rotated from center by Gaussian rotation vectors (std sigma)."""
    d = rng.normal(0.0, sigma, (n, 3))
    rel = np.stack([reference_axis_angle(v, np.linalg.norm(v)) for v in d])
    return reference_compose(rel, np.broadcast_to(center, (n, 4)))


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize(
    ("n", "sigma", "weighted"),
    [(2, 0.5, False), (3, 2.0, True), (10, 0.1, False), (50, 1.0, True), (200, 3.0, False)],
)
def test_mean_matches_eigh_reference(
    dtype: type, n: int, sigma: float, weighted: bool, rng: np.random.Generator
) -> None:
    for _ in range(5):
        q = clustered(rng, unit(rng.standard_normal(4)), n, sigma)
        q *= rng.choice([-1.0, 1.0], (n, 1)) * rng.uniform(0.1, 10, (n, 1))  # sign, norm free
        q = cast(q, dtype)
        w = cast(rng.uniform(0.1, 3.0, n), dtype) if weighted else None
        got = qn.mean(q) if w is None else qn.mean(q, weights=w)
        assert got.shape == (4,) and got.dtype == dtype
        expected, gap = reference_mean(q, w)
        total = n if w is None else float(np.sum(w))
        # Eigenvector sensitivity: |dq| <= |dM| / gap, |dM| ~ sqrt(n) eps total (sums).
        tol = K * eps(dtype) * (1 + np.sqrt(n) * total / gap)
        np.testing.assert_allclose(got, expected, rtol=0, atol=tol)
        assert got[3] >= 0 and abs(np.linalg.norm(f64(got)) - 1) <= K * eps(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_mean_independent_of_signs_and_norms(dtype: type, rng: np.random.Generator) -> None:
    q = cast(clustered(rng, P0, 30, 0.7), dtype)
    ref = qn.mean(q)
    for _ in range(10):
        flips = cast(rng.choice([-1.0, 1.0], (30, 1)), dtype)
        np.testing.assert_allclose(qn.mean(q * flips), ref, rtol=0, atol=K * eps(dtype))
    scaled = cast(f64(q) * rng.uniform(1e-3, 1e3, (30, 1)), dtype)
    np.testing.assert_allclose(qn.mean(scaled), ref, rtol=0, atol=4 * K * eps(dtype))


def test_mean_weights(rng: np.random.Generator) -> None:
    q = clustered(rng, P0, 8, 0.5)
    w = np.array([1.0, 2.0, 0.0, 3.0, 1.0, 0.0, 2.0, 1.0])
    got = qn.mean(q, weights=w)
    tol = 1e-14
    # Scale invariance; integer weights = repeated samples; zero weight = left out.
    np.testing.assert_allclose(qn.mean(q, weights=7.5 * w), got, rtol=0, atol=tol)
    np.testing.assert_allclose(qn.mean(np.repeat(q, w.astype(int), axis=0)), got, atol=tol)
    np.testing.assert_allclose(qn.mean(q[w > 0], weights=w[w > 0]), got, rtol=0, atol=tol)
    np.testing.assert_allclose(qn.mean(q, weights=np.ones(8)), qn.mean(q), rtol=0, atol=tol)
    # All the weight on one sample: that sample.
    one = np.zeros(8)
    one[3] = 2.0
    np.testing.assert_allclose(qn.mean(q, weights=one), qn.normalize(q[3], canonical=True))


def test_mean_axis(rng: np.random.Generator) -> None:
    q = np.stack([clustered(rng, unit(rng.standard_normal(4)), 6, 0.4) for _ in range(5)])
    assert q.shape == (5, 6, 4)
    along1 = qn.mean(q, axis=1)
    assert along1.shape == (5, 4)
    for i in range(5):
        np.testing.assert_allclose(along1[i], qn.mean(q[i]), rtol=0, atol=1e-15)
    along0 = qn.mean(q, axis=0)
    assert along0.shape == (6, 4)
    for j in range(6):
        np.testing.assert_allclose(along0[j], qn.mean(q[:, j]), rtol=0, atol=1e-15)
    np.testing.assert_allclose(qn.mean(q), along0, rtol=0, atol=0)
    # Weights of the shape q.shape[:-1] weight each quaternion.
    w = np.random.default_rng(5).uniform(0.1, 2.0, (5, 6))
    weighted = qn.mean(q, weights=w, axis=1)
    for i in range(5):
        np.testing.assert_allclose(weighted[i], qn.mean(q[i], weights=w[i]), rtol=0, atol=1e-15)


def test_mean_of_perturbed_copies(rng: np.random.Generator) -> None:
    """Small rotations d_i of q: the mean is q rotated by the mean of d_i (to O(sigma^2))."""
    sigma, n = 1e-3, 100
    for _ in range(5):
        center = unit(rng.standard_normal(4))
        d = rng.normal(0.0, sigma, (n, 3))
        rel = np.stack([reference_axis_angle(v, np.linalg.norm(v)) for v in d])
        copies = reference_compose(rel, np.broadcast_to(center, (n, 4)))
        got = qn.mean(copies * rng.choice([-1.0, 1.0], (n, 1)))
        md = d.mean(axis=0)
        expected = reference_compose(reference_axis_angle(md, np.linalg.norm(md)), center)
        assert reference_angle(got, center) <= 5 * sigma / np.sqrt(n)
        assert reference_angle(got, expected) <= sigma**2


def test_mean_of_two_is_slerp_midpoint(random_quats: Callable, quat_sign_err: Callable) -> None:
    """M = p p^T + q q^T has the top eigenvector (p + q)/|p + q| (p.q >= 0): the midpoint."""
    p, q = random_quats(50), random_quats(50)
    for i in range(50):
        pair = np.stack([p[i], -q[i]])
        mid = qn.mean(pair)
        _, gap = reference_mean(pair)
        tol = K * eps(np.float64) * (1 + 2 / gap)
        assert quat_sign_err(mid, reference_slerp(p[i], q[i], 0.5)) <= tol


def test_mean_not_unique_is_nan() -> None:
    """Two attitudes 180° apart (equal weights): every attitude on the arc between them is
    a mean; documented as NaN."""
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        got = qn.mean(np.stack([IDENTITY, [1.0, 0.0, 0.0, 0.0]]))
    assert np.all(np.isnan(got))


def test_mean_single_and_identical() -> None:
    q = np.array([[0.1, 0.2, -0.3, -0.9]])
    tol = K * eps(np.float64)
    np.testing.assert_allclose(qn.mean(q), -unit(q[0]), rtol=0, atol=tol)
    np.testing.assert_allclose(qn.mean(np.tile(q, (7, 1))), -unit(q[0]), rtol=0, atol=tol)
    np.testing.assert_allclose(qn.mean(np.stack([IDENTITY, -IDENTITY])), IDENTITY, atol=tol)


@pytest.mark.parametrize(
    ("q", "w"),
    [
        ([[0.0, 0, 0, 1], [np.nan, 0, 0, 1]], None),
        ([[0.0, 0, 0, 1], [0, 0, np.inf, 1]], None),
        ([[0.0, 0, 0, 1], [0, 0, 1, 1]], [0.0, 0.0]),
        ([[0.0, 0, 0, 1], [0, 0, 1, 1]], [1.0, -0.5]),
        ([[0.0, 0, 0, 1], [0, 0, 1, 1]], [1.0, np.nan]),
    ],
    ids=["NaN input", "inf input", "zero total weight", "negative weight", "NaN weight"],
)
def test_mean_invalid_is_nan(q: list, w: list | None) -> None:
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        got = qn.mean(np.array(q), weights=None if w is None else np.array(w))
    assert got.shape == (4,) and np.all(np.isnan(got))


def test_mean_invalid_group_leaves_others_alone(rng: np.random.Generator) -> None:
    q = np.stack([clustered(rng, P0, 4, 0.3) for _ in range(3)], axis=1)  # (4, 3, 4)
    q[2, 1, 0] = np.nan
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        got = qn.mean(q, axis=0)
    assert np.all(np.isnan(got[1]))
    np.testing.assert_allclose(got[[0, 2]], [qn.mean(q[:, 0]), qn.mean(q[:, 2])], atol=1e-15)


# --- align (Wahba's problem) -----------------------------------------------

GRAVITY_NED = np.array([0.0, 0.0, 9.81])
MAGNETIC_NED = np.array([0.2, 0.01, 0.45])


@pytest.mark.parametrize("dtype", DTYPES)
def test_align_gravity_and_magnetic_field_exact(
    dtype: type, random_quats: Callable, quat_sign_err: Callable
) -> None:
    """Gravity and the magnetic field seen in the body of a known attitude give it back."""
    v_ref = np.stack([GRAVITY_NED, MAGNETIC_NED])
    # Both vector pairs are ~24° apart: the attitude is ~1/sin(24°) times the inputs' error.
    tol = 4 * K * eps(dtype) / np.sin(np.radians(24))
    for q in random_quats(200):
        v_body = reference_dcm(q) @ v_ref.T
        got = qn.align(cast(v_ref, dtype), cast(v_body.T, dtype))
        assert got.shape == (4,) and got.dtype == dtype
        assert abs(np.linalg.norm(f64(got)) - 1) <= K * eps(dtype) and got[3] >= 0
        assert reference_angle(got, q) <= tol
        assert quat_sign_err(got, q) <= tol


def test_align_named() -> None:
    """Level, heading east: gravity stays body down, north (magnetic) is on the body's left."""
    q = qn.align([[0, 0, 9.81], [1, 0, 0]], [[0, 0, 9.81], [0, -1, 0]])
    np.testing.assert_allclose(qn.quat_to_ypr(q), [np.pi / 2, 0, 0], atol=1e-15)


def test_align_noisy_matches_scipy(random_quats: Callable, rng: np.random.Generator) -> None:
    """Against scipy's align_vectors(a, b), which finds R minimizing sum w |a - R b|^2.

    With a = v_ref and b = v_body the error |v_ref - R v_body| = |R^T v_ref - v_body|, so
    R^T = quat_to_dcm(q): R is scipy's matrix of q, i.e. q == R.as_quat() (up to sign).
    Unit directions are given to scipy, as align uses unit directions.
    """
    sigma = 1e-3
    v_ref = np.stack([GRAVITY_NED, MAGNETIC_NED, [1.0, -2.0, 0.3]])
    for q in random_quats(100):
        v_body = (reference_dcm(q) @ unit(v_ref).T).T + rng.normal(0, sigma, (3, 3))
        v_body *= rng.uniform(0.5, 20, (3, 1))  # lengths do not matter
        w = rng.uniform(0.2, 2.0, 3)
        for weights in (None, w):
            got = qn.align(v_ref, v_body, weights=weights)
            r, _ = Rotation.align_vectors(unit(v_ref), unit(v_body), weights=weights)
            assert reference_angle(got, r.as_quat()) <= 1e-12
            assert reference_angle(got, reference_align(v_ref, v_body, weights)) <= 1e-12
            assert reference_angle(got, q) <= 10 * sigma


def test_align_two_noisy_gravity_magnetic(random_quats: Callable, rng: np.random.Generator) -> None:
    sigma = 1e-4
    v_ref = np.stack([GRAVITY_NED, MAGNETIC_NED])
    for q in random_quats(100):
        v_body = (reference_dcm(q) @ v_ref.T).T
        v_body += rng.normal(0, sigma, (2, 3)) * np.linalg.norm(v_ref, axis=1, keepdims=True)
        got = qn.align(v_ref, v_body)
        assert reference_angle(got, reference_align(v_ref, v_body)) <= 1e-12
        assert reference_angle(got, q) <= 20 * sigma


def test_align_weights(random_quats: Callable, rng: np.random.Generator) -> None:
    q = random_quats(1)[0]
    v_ref = rng.standard_normal((5, 3))
    v_body = (reference_dcm(q) @ v_ref.T).T + rng.normal(0, 0.05, (5, 3))
    w = np.array([1.0, 0.0, 2.0, 0.0, 0.5])
    got = qn.align(v_ref, v_body, weights=w)
    kept = w > 0
    assert reference_angle(got, qn.align(v_ref[kept], v_body[kept], weights=w[kept])) <= 1e-14
    assert reference_angle(got, qn.align(v_ref, v_body, weights=3 * w)) <= 1e-14
    assert reference_angle(got, reference_align(v_ref, v_body, w)) <= 1e-13
    assert reference_angle(qn.align(v_ref, v_body), qn.align(v_ref, v_body, np.ones(5))) <= 1e-15


def test_align_batch(random_quats: Callable) -> None:
    """Many problems in one call: pairs on axis -2, (k, n, 3) -> (k, 4); the reference
    vectors broadcast against the batch."""
    q = random_quats(20)
    v_ref = np.stack([GRAVITY_NED, MAGNETIC_NED])
    v_body = np.einsum("kij,nj->kni", reference_dcm(q), v_ref)
    got = qn.align(v_ref, v_body)
    assert got.shape == (20, 4)
    assert np.max(reference_angle(got, q)) <= 1e-14
    for k in (0, 7, 19):
        np.testing.assert_array_equal(got[k], qn.align(v_ref, v_body[k]))
    np.testing.assert_array_equal(qn.align(np.broadcast_to(v_ref, v_body.shape), v_body), got)


@pytest.mark.parametrize(
    ("v_ref", "v_body", "weights"),
    [
        ([[0, 0, 1.0], [0, 0, -1.0]], [[0, 1.0, 0], [0, 1.0, 0]], None),
        ([[0, 0, 1.0], [1.0, 0, 0]], [[0, 1.0, 0], [1.0, 0, 0]], [0.0, 0.0]),
        ([[0, 0, 1.0], [1.0, 0, 0]], [[0, 1.0, 0], [np.nan, 0, 0]], None),
        ([[0, 0, 1.0], [1.0, 0, 0]], [[0, 1.0, 0], [1.0, 0, 0]], [np.inf, np.inf]),
        ([[0, 0, 1.0], [1.0, 0, 0]], [[0, 1.0, 0], [1.0, 0, 0]], [1.0, -1.0]),
    ],
    ids=["pairs that cancel", "zero weights", "NaN vector", "two infinite weights", "negative"],
)
def test_align_undetermined_or_invalid_is_nan(v_ref: list, v_body: list, weights: list) -> None:
    """One pair and parallel pairs have an answer (tests/test_align_power.py); these not."""
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        got = qn.align(np.array(v_ref), np.array(v_body), weights)
    assert got.shape == (4,) and np.all(np.isnan(got))


# --- random ----------------------------------------------------------------


def test_random_shape_unit_reproducible() -> None:
    a = qn.random(1000, np.random.default_rng(42))
    b = qn.random(1000, np.random.default_rng(42))
    assert a.shape == (1000, 4) and a.dtype == np.float64
    np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(np.linalg.norm(a, axis=1) - 1)) <= 2 * eps(np.float64)
    assert not np.array_equal(a, qn.random(1000, np.random.default_rng(43)))
    assert np.all(a[:, 3] >= 0)  # documented: one representation per attitude
    assert qn.random((2, 3), np.random.default_rng(0)).shape == (2, 3, 4)
    c = qn.random(5)  # a fresh generator when rng is None
    assert c.shape == (5, 4) and np.allclose(np.linalg.norm(c, axis=1), 1, rtol=0, atol=1e-15)


def test_random_is_uniform() -> None:
    """Haar measure on SO(3): the rotation angle θ has CDF (θ - sin θ)/π (density
    (1 - cos θ)/π), measured from any fixed attitude; a rotated vector is uniform on the
    sphere (each component uniform on [-1, 1]); E[q q^T] = I/4."""
    n = 20000
    q = qn.random(n, np.random.default_rng(2024))

    def angle_cdf(x: np.ndarray) -> np.ndarray:
        return (x - np.sin(x)) / np.pi

    for fixed in (IDENTITY, P0):
        theta = reference_angle(np.broadcast_to(fixed, q.shape), q)
        assert stats.kstest(theta, angle_cdf).pvalue > 1e-3
    for v in ([0, 0, 1.0], [1.0, 0, 0]):
        body = np.einsum("nij,j->ni", reference_dcm(q), v)
        for comp in body.T:
            assert stats.kstest(comp, stats.uniform(-1, 2).cdf).pvalue > 1e-3
    np.testing.assert_allclose(q.T @ q / n, np.eye(4) / 4, rtol=0, atol=0.01)


# --- degrees= -----------------------------------------------------------------


def test_rotvec_degrees(rng: np.random.Generator) -> None:
    r_deg = rng.uniform(-170, 170, (50, 3))
    np.testing.assert_array_equal(
        qn.rotvec_to_quat(r_deg, degrees=True), qn.rotvec_to_quat(np.radians(r_deg))
    )
    q = qn.random(50, rng)
    np.testing.assert_array_equal(
        qn.quat_to_rotvec(q, degrees=True), np.degrees(qn.quat_to_rotvec(q))
    )


def test_angle_between_degrees(rng: np.random.Generator) -> None:
    p, q = qn.random(50, rng), qn.random(50, rng)
    np.testing.assert_array_equal(
        qn.angle_between(p, q, degrees=True), np.degrees(qn.angle_between(p, q))
    )
    single = qn.angle_between([0, 0, 0, 1], [0, 0, 1, 1], degrees=True)  # a 0-d result
    assert np.ndim(single) == 0 and float(single) == pytest.approx(90, rel=1e-15)
    out = np.empty(())
    assert qn.angle_between([0, 0, 0, 1], [1, 0, 0, 0], degrees=True, out=out) is out
    assert float(out) == 180.0
