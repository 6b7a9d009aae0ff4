"""Tests of quatnav._attitude: the AN002 conversions between quaternion, yaw/pitch/roll,
DCM and axis-angle, and the quaternion rate.

Each conversion is checked by its defining identities, round trips and named edge
cases (hypothesis, float64 and float32, tolerances K * eps(dtype) times 1/cos(pitch)
where Euler angles are ill-conditioned), against AN002's own formulas and scipy
(helpers.reference_* and helpers.scipy_*), and against a real VN-310's own numbers.
Accuracy against the mpmath tables is test_reference.py's; the gufunc contract
(broadcasting, out=, layouts, dtypes) is test_gufunc.py's.
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from helpers import (
    DTYPES,
    EDGE_QUATS,
    EPS32,
    FAST,
    HALF_PI,
    K32,
    K,
    axes,
    cast,
    cross_matrix,
    eps,
    f64,
    flat_tol,
    omegas,
    quat_property,
    quats,
    reference_dcm,
    reference_dcm_to_quat,
    reference_elementary_dcm,
    reference_exact_step,
    reference_quat_rate,
    reference_ypr,
    scipy_dcm,
    scipy_euler,
    scipy_ypr,
    unit,
    with_edges,
)
from hypothesis import assume, example, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

import quatnav as qn

EDGE_YPR: dict[str, np.ndarray] = {
    "zero": np.zeros(3),
    "yaw exactly pi": np.array([np.pi, 0.0, 0.0]),
    "roll exactly pi": np.array([0.0, 0.0, np.pi]),
    "yaw and roll -pi + 1e-15": np.array([-np.pi + 1e-15, 0.1, -np.pi + 1e-15]),
    "1e-5 rad angles": np.array([1e-5, -1e-5, 1e-5]),
    "near gimbal lock (1e-7 rad)": np.array([0.3, HALF_PI - 1e-7, -2.0]),
    "near gimbal lock (-1e-7 rad)": np.array([-2.5, -HALF_PI + 1e-7, 1.0]),
    "exact gimbal lock": np.array([0.5, HALF_PI, 0.0]),
}


principal_ypr = st.tuples(
    st.floats(-np.pi, np.pi), st.floats(-HALF_PI, HALF_PI), st.floats(-np.pi, np.pi)
).map(np.array)
any_ypr = arrays(np.float64, 3, elements=st.floats(-10.0, 10.0, width=64))


def ypr_tol(dtype: type, pitch: float) -> np.ndarray:
    """Yaw/roll carry the 1/cos(pitch) conditioning of the 3-2-1 sequence."""
    e = K * eps(dtype)
    cond = e / max(np.cos(pitch), 1e-300)
    return np.array([e + cond, e, e + cond])


LOCK_COS = 1e-6  # closer than this to +-90 deg only the matrix is compared


# --- quaternion <-> DCM ----------------------------------------------------


@quat_property
def test_dcm_quat_round_trip(dtype: type, q: np.ndarray, quat_sign_err: Callable) -> None:
    q = cast(q, dtype)
    C = qn.quat_to_dcm(q)
    back = qn.dcm_to_quat(C)
    assert back.dtype == dtype
    assert quat_sign_err(back, unit(q)) <= K * eps(dtype)
    assert back[3] >= 0


@quat_property
def test_quat_to_dcm_is_rotation_and_an002(dtype: type, q: np.ndarray) -> None:
    C = qn.quat_to_dcm(cast(q, dtype))
    tol = K * eps(dtype)
    assert np.max(np.abs(C @ C.T - np.eye(3))) <= tol
    assert abs(np.linalg.det(f64(C)) - 1) <= tol
    assert np.max(np.abs(C - reference_dcm(cast(q, dtype)))) <= tol


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats)
@FAST
def test_dcm_to_quat_matches_an002_when_trace_positive(
    dtype: type, q: np.ndarray, quat_sign_err: Callable
) -> None:
    # |w| raised to at least |v|, so that 4 w^2 > |q|^2: trace(C) > 0 (filtering for it
    # with assume() discards so many examples that Hypothesis's health check fails)
    q = q.copy()
    q[3] = np.copysign(abs(q[3]) + np.linalg.norm(q[:3]), q[3])
    C = reference_dcm(q)
    assert np.trace(C) > 0
    got = qn.dcm_to_quat(cast(C, dtype))
    assert quat_sign_err(got, reference_dcm_to_quat(f64(cast(C, dtype)))) <= K * eps(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, sigma=st.sampled_from([1e-9, 1e-5, 1e-2, 0.2]), seed=st.integers(0, 2**32 - 1))
@FAST
def test_dcm_to_quat_orthonormalize_is_nearest_rotation(
    dtype: type, q: np.ndarray, sigma: float, seed: int, quat_sign_err: Callable
) -> None:
    """Against the SVD nearest rotation U diag(1, 1, det) V^T (Frobenius norm)."""
    noise = np.random.default_rng(seed).standard_normal((3, 3))
    M = cast(reference_dcm(q) + sigma * noise, dtype)
    got = qn.dcm_to_quat(M, orthonormalize=True)
    assert got.dtype == dtype
    if np.linalg.det(f64(M)) <= 0:
        assert np.all(np.isnan(got))
        return
    u, s, vt = np.linalg.svd(f64(M))
    nearest = u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt
    expected = Rotation.from_matrix(nearest.T).as_quat()
    # Sensitivity of the optimal quaternion ~ condition number of M.
    assert quat_sign_err(got, expected) <= 4 * K * eps(dtype) * s[0] / s[2]
    assert abs(np.linalg.norm(f64(got)) - 1) <= K * eps(dtype)
    assert got[3] >= 0


@quat_property
def test_orthonormalize_leaves_rotations_alone(
    dtype: type, q: np.ndarray, quat_sign_err: Callable
) -> None:
    C = qn.quat_to_dcm(cast(q, dtype))
    a = qn.dcm_to_quat(C, orthonormalize=True)
    b = qn.dcm_to_quat(C)
    assert quat_sign_err(a, b) <= K * eps(dtype)


# --- yaw, pitch, roll ------------------------------------------------------


def assert_ypr_in_range(ypr: np.ndarray) -> None:
    """yaw, roll in (-pi, pi], pitch in [-pi/2, pi/2], the bounds rounded to ypr's dtype."""
    pi, half_pi = ypr.dtype.type(np.pi), ypr.dtype.type(HALF_PI)
    yaw, pitch, roll = ypr
    assert -pi < yaw <= pi, f"yaw {yaw!r} outside (-pi, pi]"
    assert -half_pi <= pitch <= half_pi, f"pitch {pitch!r} outside [-pi/2, pi/2]"
    assert -pi < roll <= pi, f"roll {roll!r} outside (-pi, pi]"


@quat_property
def test_quat_to_ypr_range_and_matrix(dtype: type, q: np.ndarray) -> None:
    q = cast(q, dtype)
    ypr = qn.quat_to_ypr(q)
    assert ypr.dtype == dtype
    assert_ypr_in_range(ypr)
    # The angles describe the same attitude, even at gimbal lock.
    back = qn.ypr_to_dcm(f64(ypr))
    assert np.max(np.abs(back - reference_dcm(q))) <= K * eps(dtype)


@quat_property
def test_quat_to_ypr_matches_an002_formulas(
    dtype: type, q: np.ndarray, angle_err: Callable
) -> None:
    q = cast(q, dtype)
    ref = reference_ypr(q)
    # AN002's arcsin pitch loses digits near lock; compare where it is sound.
    assume(np.cos(ref[1]) > 1e-3)
    err = angle_err(qn.quat_to_ypr(q), ref)
    reference_err = K * eps(np.float64) / np.cos(ref[1])
    assert np.all(err <= ypr_tol(dtype, ref[1]) + reference_err)


@pytest.mark.parametrize("dtype", DTYPES)
@given(ypr=principal_ypr)
@with_edges("ypr", EDGE_YPR)
@FAST
def test_ypr_quat_round_trip(dtype: type, ypr: np.ndarray, angle_err: Callable) -> None:
    ypr = cast(ypr, dtype)
    # Rounding to float32 can push pitch just past pi/2, out of the range.
    assume(abs(f64(ypr)[1]) <= HALF_PI)
    q = qn.ypr_to_quat(ypr)
    assert q.dtype == dtype
    assert abs(np.linalg.norm(f64(q)) - 1) <= K * eps(dtype) and q[3] >= 0
    back = qn.quat_to_ypr(q)
    assert_ypr_in_range(back)
    pitch = f64(ypr)[1]
    if np.cos(pitch) > LOCK_COS:
        assert np.all(angle_err(back, ypr) <= ypr_tol(dtype, pitch))
    else:
        assert angle_err(back[1], ypr[1]) <= K * eps(dtype)
        np.testing.assert_allclose(
            qn.ypr_to_dcm(f64(back)), reference_elementary_dcm(ypr), rtol=0, atol=K * eps(dtype)
        )


@pytest.mark.parametrize("dtype", DTYPES)
@given(ypr=any_ypr)
@with_edges("ypr", EDGE_YPR)
@FAST
def test_ypr_to_dcm_consistent(dtype: type, ypr: np.ndarray) -> None:
    ypr = cast(ypr, dtype)
    C = qn.ypr_to_dcm(ypr)
    assert C.dtype == dtype
    tol = K * eps(dtype)
    np.testing.assert_allclose(C, reference_elementary_dcm(ypr), rtol=0, atol=tol)
    np.testing.assert_allclose(C, qn.quat_to_dcm(qn.ypr_to_quat(ypr)), rtol=0, atol=tol)
    assert np.max(np.abs(C @ C.T - np.eye(3))) <= tol
    assert abs(np.linalg.det(f64(C)) - 1) <= tol


EDGE_DCMS: dict[str, np.ndarray] = {
    "exact gimbal lock +90, yaw 0": np.array([[0.0, 0, -1], [0, 1, 0], [1, 0, 0]]),
    "exact gimbal lock +90, yaw 90": np.array([[0.0, 0, -1], [-1, 0, 0], [0, 1, 0]]),
    "exact gimbal lock -90, yaw 90": np.array([[0.0, 0, 1], [-1, 0, 0], [0, -1, 0]]),
    "yaw exactly 180, -0.0 entries": np.array([[-1.0, -0.0, 0], [0, -1, 0], [0, 0, 1]]),
    "roll exactly 180, -0.0 entries": np.array([[1.0, 0, 0], [0, -1, -0.0], [0, 0, -1]]),
}


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats)
@with_edges("q", EDGE_QUATS)
@with_edges("q", {k: Rotation.from_matrix(v.T).as_quat() for k, v in EDGE_DCMS.items()})
@FAST
def test_dcm_to_ypr_consistent(dtype: type, q: np.ndarray, angle_err: Callable) -> None:
    C = cast(reference_dcm(q), dtype)
    direct = qn.dcm_to_ypr(C)
    assert direct.dtype == dtype
    assert_ypr_in_range(direct)
    via_quat = qn.quat_to_ypr(qn.dcm_to_quat(C))
    pitch = f64(via_quat)[1]
    assert angle_err(direct[1], via_quat[1]) <= 2 * K * eps(dtype)
    if np.cos(pitch) > LOCK_COS:
        assert np.all(angle_err(direct, via_quat) <= 2 * ypr_tol(dtype, pitch))
    # Near lock yaw and roll are ill-conditioned; the matrix they give is not.
    np.testing.assert_allclose(qn.ypr_to_dcm(f64(direct)), C, rtol=0, atol=K * eps(dtype))


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", list(EDGE_DCMS))
def test_dcm_to_ypr_exact_edges(dtype: type, name: str) -> None:
    C = cast(EDGE_DCMS[name], dtype)
    ypr = qn.dcm_to_ypr(C)
    assert_ypr_in_range(ypr)
    np.testing.assert_allclose(qn.ypr_to_dcm(f64(ypr)), C, rtol=0, atol=K * eps(dtype))
    if "lock" in name:
        assert ypr[2] == 0, "at exact gimbal lock roll is 0 and the heading goes into yaw"


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize(
    ("q", "pitch"),
    [
        ([0.0, 1.0, 0.0, 1.0], HALF_PI),
        ([0.0, 1.0, 0.0, -1.0], -HALF_PI),
        ([-0.5, 0.5, 0.5, 0.5], HALF_PI),
        ([0.5, -0.5, 0.5, 0.5], -HALF_PI),
    ],
)
def test_quat_to_ypr_exact_gimbal_lock(dtype: type, q: list[float], pitch: float) -> None:
    ypr = qn.quat_to_ypr(cast(q, dtype))
    assert ypr[2] == 0, "at exact gimbal lock roll is 0 and the heading goes into yaw"
    assert abs(ypr[1] - pitch) <= K * eps(dtype)
    np.testing.assert_allclose(
        qn.ypr_to_dcm(f64(ypr)), reference_dcm(q), rtol=0, atol=K * eps(dtype)
    )


# --- axis-angle ------------------------------------------------------------


@quat_property
def test_quat_axis_angle_round_trip(dtype: type, q: np.ndarray, quat_sign_err: Callable) -> None:
    q = cast(q, dtype)
    axis, angle = qn.quat_to_axis_angle(q)
    assert axis.dtype == dtype and np.asarray(angle).dtype == dtype
    assert 0 <= angle <= np.pi
    assert np.all(np.isfinite(axis))
    assert abs(np.linalg.norm(f64(axis)) - 1) <= K * eps(dtype)
    assert quat_sign_err(qn.axis_angle_to_quat(axis, angle), unit(q)) <= K * eps(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
@given(e=axes, angle=st.floats(1e-6, np.pi))
@example(e=np.array([0.0, 0.0, 1.0]), angle=np.pi).via("exactly 180 deg")
@example(e=np.array([1.0, 2.0, 3.0]), angle=np.pi - 2e-12).via("w = 1e-12")
@example(e=np.array([0.0, -3.0, 4.0]), angle=1e-5).via("1e-5 rad rotation")
@FAST
def test_axis_angle_quat_round_trip(
    dtype: type, e: np.ndarray, angle: float, quat_sign_err: Callable
) -> None:
    e, angle_t = cast(e, dtype), cast(angle, dtype)
    angle = float(angle_t)
    assume(angle <= np.pi)
    q = qn.axis_angle_to_quat(e, angle_t)
    assert q.dtype == dtype
    # The definition: [e sin(theta/2), cos(theta/2)] with e normalised.
    expected = np.append(unit(e) * np.sin(angle / 2), np.cos(angle / 2))
    assert np.max(np.abs(f64(q) - expected)) <= K * eps(dtype)
    axis, back = qn.quat_to_axis_angle(q)
    # Relative accuracy even at small angles (2 atan2, not 2 acos).
    assert abs(back - angle) <= K * eps(dtype) * angle
    if angle < np.pi:
        np.testing.assert_allclose(axis, unit(e), rtol=0, atol=K * eps(dtype))
    else:
        assert quat_sign_err(axis, unit(e)) <= K * eps(dtype)
    # Negative angle about e is the same rotation as positive about -e.
    assert quat_sign_err(
        qn.axis_angle_to_quat(e, -angle_t), qn.axis_angle_to_quat(-e, angle_t)
    ) <= (K * eps(dtype))


@pytest.mark.parametrize("dtype", DTYPES)
@given(e=axes, angle=st.floats(-10.0, 10.0))
@FAST
def test_rotation_axis_is_fixed(dtype: type, e: np.ndarray, angle: float) -> None:
    """C e = e: the principal axis is the same in the reference and body frames."""
    C = f64(qn.quat_to_dcm(qn.axis_angle_to_quat(cast(e, dtype), cast(angle, dtype))))
    n = unit(cast(e, dtype))
    np.testing.assert_allclose(C @ n, n, rtol=0, atol=K * eps(dtype))
    np.testing.assert_allclose(C.T @ n, n, rtol=0, atol=K * eps(dtype))


def test_identity_axis_angle() -> None:
    axis, angle = qn.quat_to_axis_angle(np.array([0.0, 0.0, 0.0, 1.0]))
    assert angle == 0
    assert np.all(np.isfinite(axis)), "identity is a valid input: the axis must be finite"
    np.testing.assert_array_equal(qn.axis_angle_to_quat(axis, angle), [0, 0, 0, 1])


# --- defining identities of the convention ---------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize(
    ("ypr_deg", "v_ref", "v_body"),
    [
        # yaw 90: heading east, so north is on the body's left (-y).
        ([90, 0, 0], [1, 0, 0], [0, -1, 0]),
        # pitch 90, nose up: north is along body +z (body down).
        ([0, 90, 0], [1, 0, 0], [0, 0, 1]),
        # roll 90, right wing down: down is along body +y.
        ([0, 0, 90], [0, 0, 1], [0, 1, 0]),
    ],
)
def test_elementary_rotations_map_ref_to_body(
    dtype: type, ypr_deg: list[float], v_ref: list[float], v_body: list[float]
) -> None:
    tol = K * eps(dtype)
    ypr = np.radians(ypr_deg).astype(dtype)
    for C in (
        qn.ypr_to_dcm(ypr),
        qn.quat_to_dcm(qn.ypr_to_quat(ypr)),
        qn.ypr_to_dcm(np.array(ypr_deg, dtype), degrees=True),
    ):
        np.testing.assert_allclose(C @ np.array(v_ref, dtype), v_body, rtol=0, atol=tol)


@pytest.mark.parametrize("dtype", DTYPES)
def test_quaternion_definition(dtype: type) -> None:
    """yaw 90 = rotation of +90 deg about z (down): q = [0, 0, sin 45, cos 45]."""
    s = np.sqrt(0.5)
    tol = K * eps(dtype)
    q = qn.axis_angle_to_quat(np.array([0, 0, 2], dtype), dtype(HALF_PI))
    np.testing.assert_allclose(q, [0, 0, s, s], rtol=0, atol=tol)
    np.testing.assert_allclose(qn.ypr_to_quat(np.array([HALF_PI, 0, 0], dtype)), q, atol=tol)
    np.testing.assert_allclose(qn.quat_to_ypr(q), [HALF_PI, 0, 0], rtol=0, atol=tol)
    np.testing.assert_array_equal(qn.quat_to_ypr(np.array([0, 0, 0, 1], dtype)), [0, 0, 0])
    np.testing.assert_array_equal(qn.quat_to_dcm(np.array([0, 0, 0, 1], dtype)), np.eye(3))


@pytest.mark.parametrize(
    ("dtype", "scale"),
    [(np.float64, 1e-200), (np.float64, 1e200), (np.float32, 1e-25), (np.float32, 1e25)],
)
def test_extreme_norm_is_normalised(dtype: type, scale: float) -> None:
    """Any finite non-zero q means q/|q|, even where |q|^2 under/overflows."""
    base = np.array([0.1, -0.2, 0.3, 0.9])
    q = cast(scale * base, dtype)
    tol = K * eps(dtype)
    np.testing.assert_allclose(qn.quat_to_dcm(q), reference_dcm(base), rtol=0, atol=tol)
    np.testing.assert_allclose(qn.quat_to_ypr(q), reference_ypr(base), rtol=0, atol=tol)
    axis, _ = qn.quat_to_axis_angle(q)
    np.testing.assert_allclose(axis, unit(base[:3]), rtol=0, atol=tol)


# --- kinematics ------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, omega=omegas)
@example(q=EDGE_QUATS["identity"], omega=np.array([1.0, -2.0, 3.0])).via("identity")
@example(q=EDGE_QUATS["w = 1e-12 (almost 180 deg)"], omega=np.array([0.0, 5.0, 0.0])).via("w=1e-12")
@example(q=EDGE_QUATS["non-unit x1e3"], omega=np.array([0.0, 0.0, 0.0])).via("zero rate")
@FAST
def test_quat_rate_is_body_rate_equation(dtype: type, q: np.ndarray, omega: np.ndarray) -> None:
    """AN002 section 5 means d/dt quat_to_dcm(q) = -[w x] quat_to_dcm(q).

    Along the exact constant-rate trajectory (reference_exact_step) a central
    difference of quat_to_dcm checks the trajectory is that of body rate w;
    quat_rate must then be the derivative of that trajectory at t = 0.
    """
    q64, w64 = f64(cast(q, dtype)), f64(cast(omega, dtype))
    rate = max(1.0, float(np.linalg.norm(w64)))
    h = 1e-5 / rate
    ahead, behind = reference_exact_step(q64, w64, h), reference_exact_step(q64, w64, -h)
    dC = (qn.quat_to_dcm(ahead) - qn.quat_to_dcm(behind)) / (2 * h)
    # Truncation ~ (rate h)^2 rate, rounding ~ eps / h: both far below 1e-8 rate.
    np.testing.assert_allclose(
        dC, -cross_matrix(w64) @ qn.quat_to_dcm(q64), rtol=0, atol=1e-8 * rate
    )
    got = qn.quat_rate(cast(q, dtype), cast(omega, dtype))
    assert got.dtype == dtype
    scale = np.linalg.norm(q64) * rate
    np.testing.assert_allclose(
        got, (ahead - behind) / (2 * h), rtol=0, atol=(1e-8 + K * eps(dtype)) * scale
    )
    np.testing.assert_allclose(
        got, reference_quat_rate(q64, w64), rtol=0, atol=K * eps(dtype) * scale
    )
    # The identity itself, along q_dot = quat_rate(q, w) (quat_to_dcm ignores |q|).
    step = h * f64(got)
    dC = (qn.quat_to_dcm(q64 + step) - qn.quat_to_dcm(q64 - step)) / (2 * h)
    np.testing.assert_allclose(
        dC,
        -cross_matrix(w64) @ qn.quat_to_dcm(q64),
        rtol=0,
        atol=(1e-8 + 4 * K * eps(dtype)) * rate,
    )


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, omega=omegas, s=st.floats(1e-3, 100.0) | st.floats(-100.0, -1e-3))
@FAST
def test_quat_rate_orthogonal_and_linear(
    dtype: type, q: np.ndarray, omega: np.ndarray, s: float
) -> None:
    """q_dot . q = 0 for unit q, and the rate of s q is s times the rate of q.

    s = 0 is left out: whether q = 0 is "the zero input" (NaN) is not linearity's call.
    """
    u, w = cast(unit(q), dtype), cast(omega, dtype)
    tol = K * eps(dtype) * max(1.0, float(np.linalg.norm(omega)))
    qdot = qn.quat_rate(u, w)
    assert abs(f64(qdot) @ f64(u)) <= tol
    scaled = qn.quat_rate(cast(s * f64(u), dtype), w)
    np.testing.assert_allclose(scaled, s * f64(qdot), rtol=0, atol=tol * max(1.0, abs(s)))


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_rate_coning(dtype: type) -> None:
    """GUIDE.md coning motion: analytic q(t) and its body rate in this convention."""
    alpha, big_omega = np.radians(10.0), 2 * np.pi * 2.0
    t = np.linspace(0.0, 1.0, 101)
    a, b = np.sin(alpha / 2), np.cos(alpha / 2)
    c, s = np.cos(big_omega * t), np.sin(big_omega * t)
    q = np.stack([0 * t, a * c, a * s, b + 0 * t], axis=-1)
    omega = np.stack(
        [
            -2 * big_omega * a**2 + 0 * t,
            -big_omega * np.sin(alpha) * s,
            big_omega * np.sin(alpha) * c,
        ],
        axis=-1,
    )
    dq_dt = np.stack([0 * t, -a * big_omega * s, a * big_omega * c, 0 * t], axis=-1)
    got = qn.quat_rate(q.astype(dtype), omega.astype(dtype))
    np.testing.assert_allclose(got, dq_dt, rtol=0, atol=K * eps(dtype) * big_omega)


# --- against scipy on 10^5 random attitudes ---------------------------------------------

N = 100_000  # random attitudes of the scipy cross-checks
# scipy declares gimbal lock (and moves yaw into roll=0) inside this band.
SCIPY_LOCK_BAND = np.pi / 2 - 1e-6


def ypr_tolerance(dtype: type, pitch: np.ndarray) -> np.ndarray:
    """(n, 3) tolerance: yaw and roll errors grow like eps / cos(pitch)."""
    eps = np.finfo(np.float64).eps if dtype == np.float64 else EPS32
    base = flat_tol(dtype)
    cond = 1.0 / np.maximum(np.cos(pitch), 1e-300)
    yaw_roll = base + K32 * eps * cond
    return np.stack([yaw_roll, np.full_like(pitch, base), yaw_roll], axis=-1)


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_ypr_matches_scipy(
    dtype: type, random_quats: Callable[..., np.ndarray], angle_err: Callable
) -> None:
    q = random_quats(N, dtype)
    got = qn.quat_to_ypr(q)
    assert got.dtype == dtype
    ref = scipy_ypr(q)
    free = np.abs(ref[:, 1]) < SCIPY_LOCK_BAND
    assert free.sum() > 0.99 * N
    err = angle_err(got[free], ref[free])
    tol = ypr_tolerance(dtype, ref[free, 1])
    worst = np.argmax(np.max(err / tol, axis=1))
    assert np.all(err <= tol), (
        f"q={q[free][worst]!r} got={got[free][worst]!r} scipy={ref[free][worst]!r}"
    )
    # Whatever scipy calls locked: the angles must still describe the attitude.
    locked = ~free
    if locked.any():
        back = qn.ypr_to_dcm(got[locked].astype(np.float64))
        assert np.max(np.abs(back - scipy_dcm(q[locked]))) <= 4 * flat_tol(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_ypr_degrees_matches_scipy(
    dtype: type, random_quats: Callable, angle_err: Callable
) -> None:
    q = random_quats(1000, dtype)
    ref = scipy_ypr(q, degrees=True)
    got = qn.quat_to_ypr(q, degrees=True)
    err = np.degrees(angle_err(np.radians(got), np.radians(ref)))
    tol = np.degrees(ypr_tolerance(dtype, np.radians(ref[:, 1])))
    assert np.all(err <= tol)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_quat_to_ypr_near_and_in_scipy_lock_band(
    dtype: type, sign: float, rng: np.random.Generator, angle_err: Callable
) -> None:
    """Pitch within 1e-3 rad of +-90 deg, down to exactly 90 deg.

    Outside scipy's band angles are compared (yaw/roll with the 1/cos(pitch)
    conditioning); inside it only pitch and the matrix the angles describe.
    """
    n = 2000
    gap = np.concatenate([[0.0, 1e-15, 1e-12], 10.0 ** rng.uniform(-16, -3, n - 3)])
    ypr = np.stack(
        [rng.uniform(-np.pi, np.pi, n), sign * (np.pi / 2 - gap), rng.uniform(-np.pi, np.pi, n)],
        axis=-1,
    )
    q = Rotation.from_euler("ZYX", ypr).as_quat().astype(dtype)
    got = qn.quat_to_ypr(q)
    ref = scipy_ypr(q)
    pitch_tol = flat_tol(dtype)
    assert np.all(angle_err(got[:, 1], ref[:, 1]) <= pitch_tol), "pitch near lock"
    assert np.all(np.abs(got[:, 1]) <= np.pi / 2)
    free = np.abs(ref[:, 1]) < SCIPY_LOCK_BAND
    err = angle_err(got[free], ref[free])
    assert np.all(err <= ypr_tolerance(dtype, ref[free, 1]))
    # The matrix is well conditioned even where yaw and roll are not.
    back = qn.ypr_to_dcm(got.astype(np.float64))
    assert np.max(np.abs(back - scipy_dcm(q))) <= 4 * flat_tol(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_dcm_matches_scipy(
    dtype: type, rng: np.random.Generator, random_quats: Callable
) -> None:
    # Non-unit on purpose: both sides treat q as q/|q|.
    q = (random_quats(N) * rng.uniform(0.1, 10.0, (N, 1))).astype(dtype)
    got = qn.quat_to_dcm(q)
    assert got.dtype == dtype and got.shape == (N, 3, 3)
    assert np.max(np.abs(got - scipy_dcm(q))) <= flat_tol(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_dcm_to_quat_matches_scipy(
    dtype: type, random_quats: Callable, quat_sign_err: Callable
) -> None:
    C = scipy_dcm(random_quats(N)).astype(dtype)
    got = qn.dcm_to_quat(C)
    assert got.dtype == dtype
    ref = Rotation.from_matrix(C.astype(np.float64).transpose(0, 2, 1)).as_quat()
    assert np.max(quat_sign_err(got, ref)) <= flat_tol(dtype)
    assert np.all(got[:, 3] >= 0)


@pytest.mark.parametrize("dtype", DTYPES)
def test_ypr_to_dcm_matches_scipy(dtype: type, rng: np.random.Generator) -> None:
    # Any angles, not only the principal range: the matrix is defined for all.
    ypr = rng.uniform(-2 * np.pi, 2 * np.pi, (N, 3)).astype(dtype)
    got = qn.ypr_to_dcm(ypr)
    assert got.dtype == dtype
    ref = Rotation.from_euler("ZYX", ypr.astype(np.float64)).as_matrix().transpose(0, 2, 1)
    assert np.max(np.abs(got - ref)) <= flat_tol(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_ypr_to_quat_matches_scipy(
    dtype: type, rng: np.random.Generator, quat_sign_err: Callable
) -> None:
    ypr = rng.uniform(-2 * np.pi, 2 * np.pi, (N, 3)).astype(dtype)
    got = qn.ypr_to_quat(ypr)
    assert got.dtype == dtype
    ref = Rotation.from_euler("ZYX", ypr.astype(np.float64)).as_quat()
    assert np.max(quat_sign_err(got, ref)) <= flat_tol(dtype)
    assert np.all(got[:, 3] >= 0)


@pytest.mark.parametrize("dtype", DTYPES)
def test_dcm_to_ypr_matches_scipy(dtype: type, random_quats: Callable, angle_err: Callable) -> None:
    q = random_quats(N)
    C = scipy_dcm(q).astype(dtype)
    got = qn.dcm_to_ypr(C)
    assert got.dtype == dtype
    ref = scipy_euler(
        Rotation.from_matrix(C.astype(np.float64).transpose(0, 2, 1)).as_quat(), "ZYX"
    )
    free = np.abs(ref[:, 1]) < SCIPY_LOCK_BAND
    err = angle_err(got[free], ref[free])
    assert np.all(err <= ypr_tolerance(dtype, ref[free, 1]))


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_axis_angle_matches_scipy(dtype: type, random_quats: Callable) -> None:
    q = random_quats(N, dtype)
    axis, angle = qn.quat_to_axis_angle(q)
    assert axis.dtype == dtype and angle.dtype == dtype
    assert axis.shape == (N, 3) and angle.shape == (N,)
    assert np.all((angle >= 0) & (angle <= np.pi))
    # scipy's rotation vector has the same [0, pi] angle range.
    ref = Rotation.from_quat(q.astype(np.float64)).as_rotvec()
    tol = flat_tol(dtype)
    assert np.max(np.abs(angle - np.linalg.norm(ref, axis=1))) <= tol * np.pi
    assert np.max(np.abs(axis * angle[:, None] - ref)) <= tol * np.pi


@pytest.mark.parametrize("dtype", DTYPES)
def test_axis_angle_to_quat_matches_scipy(
    dtype: type, rng: np.random.Generator, quat_sign_err: Callable
) -> None:
    axis = (rng.standard_normal((N, 3)) * rng.uniform(0.1, 10, (N, 1))).astype(dtype)
    angle = rng.uniform(-2 * np.pi, 2 * np.pi, N).astype(dtype)
    got = qn.axis_angle_to_quat(axis, angle)
    assert got.dtype == dtype
    a64 = axis.astype(np.float64)
    unit = a64 / np.linalg.norm(a64, axis=1, keepdims=True)
    ref = Rotation.from_rotvec(unit * angle.astype(np.float64)[:, None]).as_quat()
    assert np.max(quat_sign_err(got, ref)) <= flat_tol(dtype)


# --- against the sensor: a real VN-310 (INSTINCT binary-output CSV exports) -------------
#
# quatnav against a real VN-310's own numbers (INSTINCT binary-output CSV exports).
#
# Each record holds the sensor's quaternion and its own yaw/pitch/roll (and, in the
# GNSS file, its DCM), so conversions can be checked against the sensor itself.
# The data folder comes from $QUATNAV_VECTORNAV_DATA (conftest.vectornav_dir);
# without it every test of this section is skipped with the reason.
#
# Tolerance: how well can the sensor's printed numbers agree?
#   * Every value was a float32 on the wire (rounding <= eps32/2 relative) and is
#     printed with 8 significant digits (<= half a unit in the 8th digit).
#   * Quaternion: each component is off by <= eps32/2 + 5e-9 ~ 0.54 eps32, so the
#     attitude it describes is off by <= 2 |dq| <= 2 * 2 * 0.54 eps32 ~ 2.2 eps32 rad.
#   * The sensor computes yaw/pitch/roll from its attitude in float32 with AN002's
#     formulas: a few roundings (~2-4 eps32) in the arguments, amplified by
#     1/cos(pitch) - for yaw and roll because their atan2 arguments have size
#     cos(pitch), for pitch because asin'(x) = 1/cos(pitch). Allow 4 eps32/cos(pitch).
#   * Total: K eps32 / cos(pitch) rad with K = 8 (2.2 + 4, rounded up); a float32
#     quatnav adds its own few roundings of the same kind: K = 12. On top comes the
#     quantization of the printed angle itself (float32 half-ulp + printed digit).
#   * fixedsize (pitch ~ 86.9 deg, 1/cos ~ 19) needs this conditioning; static is
#     level; dynamicsize has roll ~ 90 deg, which is not a singularity of 3-2-1 (it
#     only tests that roll is taken with a quadrant-correct atan2).
#   * DCM entries and quaternion components are bounded by the attitude error
#     (<= 2.2 eps32) plus the sensor's own float32 DCM arithmetic and rounding
#     (~4 eps32; its DCM is AN002 section 3 applied to the un-normalised float32
#     quaternion, so it is scaled by |q|^2 = 1 +- 2e-7): K eps32, no conditioning.

SUBDIR = "vn310-binary-export"
# Complete records per file (README of the data; fixedsize ends in a cut-off line).
FILES = {
    "static-vn310-imu.csv": 690,
    "fixedsize-vn310-imu.csv": 18,
    "dynamicsize-vn310-gnss.csv": 41,
}
DCM_FILE = "dynamicsize-vn310-gnss.csv"
SENSOR_K = {np.float64: 8, np.float32: 12}  # see the section comment

# The export writes w first; VectorNav (and quatnav) order is x, y, z, w.
QUAT_COLS = [f"Att::Quaternion::{c}" for c in "xyzw"]
YPR_COLS = [f"Att::YawPitchRoll::{c} [deg]" for c in "YPR"]
DCM_COLS = [f"Att::DCM::{i}-{j}" for i in range(3) for j in range(3)]


@dataclass(frozen=True)
class Records:
    quat: np.ndarray  # (n, 4) scalar last, as the sensor sent it (float32 values)
    ypr_deg: np.ndarray  # (n, 3) the sensor's own yaw, pitch, roll
    dcm: np.ndarray | None  # (n, 3, 3) the sensor's own DCM, where exported


def read_records(path: Path) -> Records:
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        has_dcm = all(c in header for c in DCM_COLS)
        wanted = QUAT_COLS + YPR_COLS + (DCM_COLS if has_dcm else [])
        missing = [c for c in wanted if c not in header]
        assert not missing, f"{path.name}: no columns {missing}"
        rows = list(reader)
    values = []
    for i, row in enumerate(rows):
        fields = [row.get(c) for c in wanted]
        if all(fields):
            values.append([float(v) for v in fields])
        else:
            # Only a capture's last line may be cut off; anything else is a reader bug.
            assert i == len(rows) - 1, f"{path.name}: incomplete record {i + 1}"
    data = np.array(values)
    return Records(
        quat=data[:, 0:4],
        ypr_deg=data[:, 4:7],
        dcm=data[:, 7:16].reshape(-1, 3, 3) if has_dcm else None,
    )


@pytest.fixture(params=list(FILES), scope="module")
def records(request: pytest.FixtureRequest, vectornav_dir: Path) -> Records:
    path = vectornav_dir / SUBDIR / request.param
    assert path.is_file(), f"{path} is missing from the data folder"
    rec = read_records(path)
    assert len(rec.quat) == FILES[request.param], f"{path.name}: record count"
    return rec


@pytest.fixture(scope="module")
def gnss_records(vectornav_dir: Path) -> Records:
    path = vectornav_dir / SUBDIR / DCM_FILE
    assert path.is_file(), f"{path} is missing from the data folder"
    rec = read_records(path)
    assert rec.dcm is not None, f"{DCM_FILE} should carry Att::DCM columns"
    return rec


def printed_quantum_deg(value: np.ndarray) -> np.ndarray:
    """float32 half-ulp plus half a unit of the 8th significant printed digit."""
    mag = np.maximum(np.abs(value), 1e-30)
    return mag * EPS32 / 2 + 0.5 * 10.0 ** (np.floor(np.log10(mag)) - 7)


def angle_tolerance_deg(ypr_deg: np.ndarray, dtype: type) -> np.ndarray:
    """(n, 3) tolerance for yaw, pitch, roll in degrees (see the section comment)."""
    cond = 1.0 / np.cos(np.radians(ypr_deg[:, 1:2]))
    return np.degrees(SENSOR_K[dtype] * EPS32 * cond) + printed_quantum_deg(ypr_deg)


def assert_within_sensor(err: np.ndarray, tol: np.ndarray, what: str) -> None:
    ratio = err / tol
    worst = np.unravel_index(np.argmax(ratio), ratio.shape)
    assert ratio[worst] <= 1, (
        f"{what}: record {worst[0]} off by {err[worst]:.3g} > tolerance {tol[worst]:.3g}"
    )


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_ypr_matches_sensor(records: Records, dtype: type, angle_err: Callable) -> None:
    got = qn.quat_to_ypr(records.quat.astype(dtype), degrees=True)
    assert got.dtype == dtype
    err = np.degrees(angle_err(np.radians(got), np.radians(records.ypr_deg)))
    assert_within_sensor(err, angle_tolerance_deg(records.ypr_deg, dtype), "yaw/pitch/roll [deg]")


@pytest.mark.parametrize("dtype", DTYPES)
def test_ypr_to_quat_matches_sensor(records: Records, dtype: type, quat_sign_err: Callable) -> None:
    """The sensor's angles back to its quaternion: errors add up over the three angles."""
    got = qn.ypr_to_quat(records.ypr_deg.astype(dtype), degrees=True)
    unit = records.quat / np.linalg.norm(records.quat, axis=1, keepdims=True)
    # A quaternion component moves by at most half the rotation angle error.
    tol = 0.5 * np.radians(angle_tolerance_deg(records.ypr_deg, dtype)).sum(axis=1)
    assert_within_sensor(quat_sign_err(got, unit), tol, "quaternion from sensor yaw/pitch/roll")


@pytest.mark.parametrize("dtype", DTYPES)
def test_quat_to_dcm_matches_sensor_dcm(gnss_records: Records, dtype: type) -> None:
    got = qn.quat_to_dcm(gnss_records.quat.astype(dtype))
    err = np.abs(got - gnss_records.dcm).reshape(-1, 9)
    assert_within_sensor(err, np.full_like(err, SENSOR_K[dtype] * EPS32), "DCM entries")


@pytest.mark.parametrize("dtype", DTYPES)
def test_dcm_to_quat_matches_sensor_quaternion(
    gnss_records: Records, dtype: type, quat_sign_err: Callable
) -> None:
    unit = gnss_records.quat / np.linalg.norm(gnss_records.quat, axis=1, keepdims=True)
    for ortho in (False, True):
        got = qn.dcm_to_quat(gnss_records.dcm.astype(dtype), orthonormalize=ortho)
        assert np.all(got[:, 3] >= 0)
        err = quat_sign_err(got, unit)
        assert_within_sensor(
            err, np.full_like(err, SENSOR_K[dtype] * EPS32), f"quaternion ({ortho=})"
        )


@pytest.mark.parametrize("dtype", DTYPES)
def test_dcm_to_ypr_matches_sensor(gnss_records: Records, dtype: type, angle_err: Callable) -> None:
    got = qn.dcm_to_ypr(gnss_records.dcm.astype(dtype), degrees=True)
    err = np.degrees(angle_err(np.radians(got), np.radians(gnss_records.ypr_deg)))
    assert_within_sensor(err, angle_tolerance_deg(gnss_records.ypr_deg, dtype), "yaw/pitch/roll")


# --- degrees= -----------------------------------------------------------------


def test_axis_angle_degrees(rng: np.random.Generator) -> None:
    axis, angle_deg = rng.standard_normal((50, 3)), rng.uniform(-400, 400, 50)
    np.testing.assert_array_equal(
        qn.axis_angle_to_quat(axis, angle_deg, degrees=True),
        qn.axis_angle_to_quat(axis, np.radians(angle_deg)),
    )
    q = qn.random(50, rng)
    got_axis, got_angle = qn.quat_to_axis_angle(q, degrees=True)
    rad_axis, rad_angle = qn.quat_to_axis_angle(q)
    np.testing.assert_array_equal(got_axis, rad_axis)
    np.testing.assert_array_equal(got_angle, np.degrees(rad_angle))
    assert np.all((got_angle >= 0) & (got_angle <= 180))


def test_quat_to_axis_angle_degrees_into_out() -> None:
    out = (np.empty((2, 3)), np.empty(2))
    got = qn.quat_to_axis_angle([[0, 0, 1, 1], [1, 0, 0, 0]], degrees=True, out=out)
    assert got[0] is out[0] and got[1] is out[1]
    np.testing.assert_allclose(out[1], [90, 180], rtol=1e-15)
