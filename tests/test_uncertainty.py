"""Tests of quatnav._uncertainty: the SO(3) Jacobians of the rotation-vector exponential
and the attitude covariances between yaw/pitch/roll and the body-frame error.

The body-frame error delta_theta of an estimate q_est is defined by
q_true == multiply(rotvec_to_quat(delta_theta), q_est) (docs/CONVENTIONS.md).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from test_reference import DTYPES, load, select

import quatnav as qn

JACOBIANS = [
    qn.so3_right_jacobian,
    qn.so3_left_jacobian,
    qn.so3_right_jacobian_inverse,
    qn.so3_left_jacobian_inverse,
]
TOL_REF = {np.float64: 1e-14, np.float32: 2e-6}  # of the matrix's largest entry (at least 1)


def rel_error(got: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """max |got - ref| over each matrix, relative to max(1, max |ref|)."""
    big = np.maximum(np.abs(ref).max(axis=(-2, -1)), 1)
    return np.abs(got.astype(np.float64) - ref).max(axis=(-2, -1)) / big


def body_error(q: np.ndarray, q_est: np.ndarray) -> np.ndarray:
    """delta_theta with q == multiply(rotvec_to_quat(delta_theta), q_est)."""
    return qn.quat_to_rotvec(qn.multiply(q, qn.conjugate(q_est)))


def apply(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("...ij,...j->...i", m, v)


def unit_axis(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# --- the convention of the body-frame error ------------------------------------------------


def test_body_frame_error_is_the_gyro_increment(rng: np.random.Generator) -> None:
    """A body rate omega for dt moves the attitude by delta_theta = omega dt in
    q_true == multiply(rotvec_to_quat(delta_theta), q_est); the other order gives the
    increment in reference axes instead."""
    q_est = qn.random(200, rng)
    omega = rng.normal(0, 2.0, (200, 3))  # rad/s
    dt = 0.01
    q_true = qn.propagate(q_est, omega, dt)
    np.testing.assert_allclose(body_error(q_true, q_est), omega * dt, rtol=0, atol=1e-15)
    q_inc = np.stack(
        [
            qn.apply_delta_theta(q, (w * dt)[None], coning=False)[0]
            for q, w in zip(q_est[:20], omega[:20], strict=True)
        ]
    )
    np.testing.assert_allclose(body_error(q_inc, q_est[:20]), omega[:20] * dt, atol=1e-15)
    other = qn.quat_to_rotvec(qn.multiply(qn.conjugate(q_est), q_true))
    np.testing.assert_allclose(other, qn.to_ref(q_est, omega * dt), atol=1e-15)
    assert np.abs(other - omega * dt).max() > 1e-3


# --- SO(3) Jacobians --------------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_jacobians_match_mpmath(dtype: type) -> None:
    """1e-8 rad, moderate, near-pi, pi, beyond-pi and 2 pi - 0.5 rad rotation vectors
    (tests/reference/data/so3_jacobians.txt)."""
    t = select(load("so3_jacobians"), dtype)
    phi = t.inputs.astype(dtype)
    ref = t.outputs.reshape(-1, 4, 3, 3)
    for k, func in enumerate(JACOBIANS):
        got = func(phi)
        assert got.dtype == dtype
        err = rel_error(got, ref[:, k])
        assert err.max() <= TOL_REF[dtype], (func.__name__, t.labels[err.argmax()], err.max())


@pytest.mark.parametrize("angle", [1e-8, 1e-3, 0.49, 0.51, 1.0, np.pi - 1e-8, np.pi, 4.0])
def test_inverse_is_the_inverse(rng: np.random.Generator, angle: float) -> None:
    phi = unit_axis(rng, 20) * angle
    eye = np.broadcast_to(np.eye(3), (20, 3, 3))
    jr, jl = qn.so3_right_jacobian(phi), qn.so3_left_jacobian(phi)
    np.testing.assert_allclose(jr @ qn.so3_right_jacobian_inverse(phi), eye, atol=2e-15)
    np.testing.assert_allclose(jl @ qn.so3_left_jacobian_inverse(phi), eye, atol=2e-15)


def test_left_is_right_of_minus_and_rotated(rng: np.random.Generator) -> None:
    """J_l(phi) == J_r(-phi) == J_r(phi)^T == R J_r(phi), R = quat_to_dcm(Exp(phi))^T, the
    matrix from body to reference axes."""
    phi = unit_axis(rng, 100) * rng.uniform(0, 3 * np.pi / 2, (100, 1))
    jr, jl = qn.so3_right_jacobian(phi), qn.so3_left_jacobian(phi)
    np.testing.assert_array_equal(jl, qn.so3_right_jacobian(-phi))
    np.testing.assert_array_equal(
        qn.so3_left_jacobian_inverse(phi), qn.so3_right_jacobian_inverse(-phi)
    )
    np.testing.assert_allclose(jl, np.swapaxes(jr, -1, -2), atol=1e-15)
    body_to_ref = np.swapaxes(qn.quat_to_dcm(qn.rotvec_to_quat(phi)), -1, -2)
    np.testing.assert_allclose(jl, body_to_ref @ jr, atol=2e-15)


@pytest.mark.parametrize("angle", [1e-8, 0.3, 2.0, np.pi - 1e-3])
def test_jacobian_identities_to_first_order(rng: np.random.Generator, angle: float) -> None:
    """rotvec_to_quat(phi + d) ~= multiply(Exp(J_r d), Exp(phi)) ~= multiply(Exp(phi),
    Exp(J_l d)); quat_to_rotvec(multiply(Exp(e), Exp(phi))) ~= phi + J_r^-1 e and
    quat_to_rotvec(multiply(Exp(phi), Exp(e))) ~= phi + J_l^-1 e: the remainders fall
    as the square of the step."""
    phi = unit_axis(rng, 50) * angle
    direction = unit_axis(rng, 50)
    exp = qn.rotvec_to_quat
    q_phi = exp(phi)
    errors = []
    for h in (1e-4, 1e-5):
        d = h * direction
        errors.append(
            [
                qn.angle_between(
                    exp(phi + d), qn.multiply(exp(apply(qn.so3_right_jacobian(phi), d)), q_phi)
                ),
                qn.angle_between(
                    exp(phi + d), qn.multiply(q_phi, exp(apply(qn.so3_left_jacobian(phi), d)))
                ),
                np.linalg.norm(
                    qn.quat_to_rotvec(qn.multiply(exp(d), q_phi))
                    - (phi + apply(qn.so3_right_jacobian_inverse(phi), d)),
                    axis=-1,
                ),
                np.linalg.norm(
                    qn.quat_to_rotvec(qn.multiply(q_phi, exp(d)))
                    - (phi + apply(qn.so3_left_jacobian_inverse(phi), d)),
                    axis=-1,
                ),
            ]
        )
    big, small = np.max(errors[0], axis=1), np.max(errors[1], axis=1)
    assert (big <= 2e-8).all(), big  # |d|^2 = 1e-8: second order
    assert (small <= 2e-10).all(), small


def test_jacobian_series_at_small_angles(rng: np.random.Generator) -> None:
    """At 1e-8 rad the Jacobians are I -+ [phi x]/2 + [phi x]^2 / 6 (or / 12 for the
    inverses) to rounding, and exactly I at 0."""
    phi = unit_axis(rng, 10) * 1e-8
    k = np.array([[[0, -z, y], [z, 0, -x], [-y, x, 0]] for x, y, z in phi])
    eye = np.eye(3)
    np.testing.assert_allclose(qn.so3_right_jacobian(phi), eye - k / 2 + k @ k / 6, atol=1e-23)
    np.testing.assert_allclose(qn.so3_left_jacobian(phi), eye + k / 2 + k @ k / 6, atol=1e-23)
    np.testing.assert_allclose(
        qn.so3_right_jacobian_inverse(phi), eye + k / 2 + k @ k / 12, atol=1e-23
    )
    for func in JACOBIANS:
        np.testing.assert_array_equal(func([0.0, 0.0, 0.0]), eye)


def test_inverse_singular_only_at_two_pi() -> None:
    near = qn.so3_right_jacobian_inverse([0.0, 2 * np.pi - 1e-6, 0.0])
    assert np.isfinite(near).all() and np.abs(near).max() > 1e6
    at_pi = qn.so3_right_jacobian_inverse([0.0, 0.0, np.pi])
    # at pi the coefficient of [phi x]^2 is 1/pi^2: I + [phi x]/2 + [phi x]^2 / pi^2
    k = np.array([[0, -np.pi, 0], [np.pi, 0, 0], [0, 0, 0]])
    np.testing.assert_allclose(at_pi, np.eye(3) + k / 2 + k @ k / np.pi**2, atol=1e-15)


@pytest.mark.parametrize("func", JACOBIANS, ids=lambda f: f.__name__)
def test_jacobian_array_contract(func, rng: np.random.Generator) -> None:
    phi = rng.normal(size=(2, 5, 3))
    got = func(phi)
    assert got.shape == (2, 5, 3, 3)
    np.testing.assert_array_equal(got[1, 3], func(phi[1, 3]))
    np.testing.assert_array_equal(
        func(np.degrees(phi), degrees=True), func(np.radians(np.degrees(phi)))
    )
    out = np.full((2, 5, 3, 3), np.nan)
    assert func(phi, out=out) is out
    np.testing.assert_array_equal(out, got)
    f32 = func(phi.astype(np.float32))
    assert f32.dtype == np.float32
    np.testing.assert_allclose(f32, got, atol=2e-6)
    np.testing.assert_allclose(func(phi[..., ::-1].copy()[..., ::-1]), got)  # non-contiguous
    bad = phi.copy()
    bad[0, 1, 2] = np.nan
    bad[1, 2, 0] = np.inf
    res = func(bad)
    assert np.isnan(res[0, 1]).all() and np.isnan(res[1, 2]).all()
    assert np.isfinite(np.delete(res.reshape(10, 9), [1, 7], axis=0)).all()


# --- yaw/pitch/roll and the body-frame error ----------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_ypr_error_jacobian_matches_mpmath(dtype: type) -> None:
    """M against mpmath's differentiation of delta_theta(ypr + h e_j), including pitch
    +-90 deg (tests/reference/data/so3_ypr_error_jacobian.txt)."""
    t = select(load("so3_ypr_error_jacobian"), dtype)
    got = qn.ypr_error_jacobian(t.inputs.astype(dtype))
    assert got.dtype == dtype
    err = rel_error(got, t.outputs.reshape(-1, 3, 3))
    assert err.max() <= TOL_REF[dtype], (t.labels[err.argmax()], err.max())


@pytest.mark.parametrize("dtype", DTYPES)
def test_covariances_match_mpmath(dtype: type) -> None:
    t = select(load("so3_ypr_cov"), dtype)
    ypr, cov = t.inputs[:, :3].astype(dtype), t.inputs[:, 3:].reshape(-1, 3, 3).astype(dtype)
    ref = t.outputs.reshape(-1, 2, 3, 3)
    tol = {np.float64: 1e-14, np.float32: 1e-5}[dtype]
    for k, func in enumerate([qn.ypr_cov_to_error_cov, qn.error_cov_to_ypr_cov]):
        got = func(ypr, cov)
        assert got.dtype == dtype
        big = np.abs(ref[:, k]).max(axis=(-2, -1))
        err = np.abs(got - ref[:, k]).max(axis=(-2, -1)) / big
        assert err.max() <= tol, (func.__name__, t.labels[err.argmax()], err.max())


def test_ypr_error_jacobian_is_the_first_order_change(rng: np.random.Generator) -> None:
    ypr = np.column_stack(
        [
            rng.uniform(-np.pi, np.pi, 100),
            rng.uniform(-1.5, 1.5, 100),
            rng.uniform(-np.pi, np.pi, 100),
        ]
    )
    d = 1e-5 * unit_axis(rng, 100)
    q = qn.ypr_to_quat(ypr)
    err = qn.angle_between(
        qn.ypr_to_quat(ypr + d),
        qn.multiply(qn.rotvec_to_quat(apply(qn.ypr_error_jacobian(ypr), d)), q),
    )
    assert err.max() <= 1e-9  # second order in |d| = 1e-5
    np.testing.assert_allclose(
        np.linalg.det(qn.ypr_error_jacobian(ypr)), -np.cos(ypr[:, 1]), atol=1e-15
    )


ATTITUDES_DEG = [[0, 0, 0], [30, 10, 5], [-120, 60, 170], [75, -80, -40]]


def sample_cov(x: np.ndarray) -> np.ndarray:
    x = x - x.mean(axis=0)
    return x.T @ x / (len(x) - 1)


def assert_cov_within_sampling(sample: np.ndarray, expected: np.ndarray, n: int) -> None:
    """Each entry within 5 standard errors of a sample covariance of n normal draws,
    sqrt((P_ii P_jj + P_ij^2) / n)."""
    d = np.diag(expected)
    stderr = np.sqrt((np.outer(d, d) + expected**2) / n)
    assert (np.abs(sample - expected) <= 5 * stderr).all(), (sample, expected)


@pytest.mark.parametrize("ypr_deg", ATTITUDES_DEG)
def test_ypr_cov_to_error_cov_monte_carlo(ypr_deg: list[float]) -> None:
    """Sampled yaw, pitch, roll around an attitude, their body-frame errors' covariance;
    N = 100000 and sigmas of about 0.1 deg, so that the first-order terms dominate the
    sampling error."""
    rng = np.random.default_rng(17)
    n = 100_000
    ypr0 = np.radians(ypr_deg)
    a = rng.normal(0, 1, (3, 3)) * 1e-3
    cov_ypr = a @ a.T + np.diag([4e-6, 1e-6, 2e-6])
    samples = rng.multivariate_normal(ypr0, cov_ypr, n)
    errors = body_error(qn.ypr_to_quat(samples), qn.ypr_to_quat(ypr0))
    assert_cov_within_sampling(sample_cov(errors), qn.ypr_cov_to_error_cov(ypr0, cov_ypr), n)


@pytest.mark.parametrize("ypr_deg", ATTITUDES_DEG)
def test_error_cov_to_ypr_cov_monte_carlo(ypr_deg: list[float]) -> None:
    rng = np.random.default_rng(18)
    n = 100_000
    ypr0 = np.radians(ypr_deg)
    a = rng.normal(0, 1, (3, 3)) * 1e-3
    cov_theta = a @ a.T + np.diag([1e-6, 3e-6, 2e-6])
    errors = rng.multivariate_normal(np.zeros(3), cov_theta, n)
    ypr = qn.quat_to_ypr(qn.multiply(qn.rotvec_to_quat(errors), qn.ypr_to_quat(ypr0)))
    d = np.angle(np.exp(1j * (ypr - ypr0)))  # wrapped into (-pi, pi]
    assert_cov_within_sampling(sample_cov(d), qn.error_cov_to_ypr_cov(ypr0, cov_theta), n)


def test_covariance_round_trips_and_symmetry(rng: np.random.Generator) -> None:
    ypr = np.column_stack(
        [
            rng.uniform(-np.pi, np.pi, 200),
            rng.uniform(-1.5, 1.5, 200),
            rng.uniform(-np.pi, np.pi, 200),
        ]
    )
    a = rng.normal(size=(200, 3, 3))
    cov = a @ np.swapaxes(a, -1, -2)
    err = qn.ypr_cov_to_error_cov(ypr, cov)
    np.testing.assert_array_equal(err, np.swapaxes(err, -1, -2))
    back = qn.error_cov_to_ypr_cov(ypr, err)
    np.testing.assert_array_equal(back, np.swapaxes(back, -1, -2))
    scale = np.abs(cov).max(axis=(-2, -1), keepdims=True) / np.cos(ypr[:, 1, None, None]) ** 2
    assert (np.abs(back - cov) <= 1e-14 * scale).all()
    again = qn.ypr_cov_to_error_cov(ypr, qn.error_cov_to_ypr_cov(ypr, cov))
    assert (np.abs(again - cov) <= 1e-14 * scale).all()


def test_ypr_std_is_a_diagonal_covariance(rng: np.random.Generator) -> None:
    ypr = rng.uniform(-1.5, 1.5, (50, 3))
    std = rng.uniform(0, 0.01, (50, 3))
    cov = np.zeros((50, 3, 3))
    cov[:, [0, 1, 2], [0, 1, 2]] = std**2
    np.testing.assert_allclose(
        qn.ypr_std_to_error_cov(ypr, std), qn.ypr_cov_to_error_cov(ypr, cov), rtol=1e-15, atol=0
    )
    np.testing.assert_array_equal(
        qn.ypr_std_to_error_cov(np.degrees(ypr), np.degrees(std), degrees=True),
        qn.ypr_std_to_error_cov(np.radians(np.degrees(ypr)), np.degrees(std)),
    )


@pytest.mark.parametrize("dtype", DTYPES)
def test_error_cov_to_ypr_cov_nan_at_the_lock(dtype: type) -> None:
    """NaN where pitch is +-90 deg as rounded to the precision (and beyond), finite just
    inside; the forward conversion is defined there."""
    half_pi = dtype(np.pi / 2)
    cov = np.eye(3, dtype=dtype) * dtype(1e-4)
    for pitch in (half_pi, -half_pi, dtype(2.0)):
        assert np.isnan(qn.error_cov_to_ypr_cov(np.array([0.3, pitch, 0.1], dtype), cov)).all()
        assert np.isfinite(qn.ypr_cov_to_error_cov(np.array([0.3, pitch, 0.1], dtype), cov)).all()
    inside = np.nextafter(half_pi, dtype(0))
    assert np.isfinite(qn.error_cov_to_ypr_cov(np.array([0.3, inside, 0.1], dtype), cov)).all()
    assert np.isnan(qn.error_cov_to_ypr_cov(np.array([10, 90, 0], dtype), cov, degrees=True)).all()
    assert np.isnan(qn.error_cov_to_ypr_cov(np.array([10, -90, 0], dtype), cov, degrees=True)).all()


@pytest.mark.parametrize(
    "func, second",
    [
        (qn.ypr_cov_to_error_cov, "cov"),
        (qn.error_cov_to_ypr_cov, "cov"),
        (qn.ypr_std_to_error_cov, "std"),
        (qn.ypr_error_jacobian, None),
    ],
    ids=lambda f: getattr(f, "__name__", str(f)),
)
def test_uncertainty_array_contract(func, second: str | None, rng: np.random.Generator) -> None:
    ypr = rng.uniform(-1.5, 1.5, (4, 2, 3))
    args = [ypr]
    if second == "cov":
        a = rng.normal(size=(4, 2, 3, 3)) * 0.01
        args.append(a @ np.swapaxes(a, -1, -2))
    elif second == "std":
        args.append(rng.uniform(0, 0.01, (4, 2, 3)))
    got = func(*args)
    assert got.shape == (4, 2, 3, 3)
    np.testing.assert_array_equal(got[2, 1], func(*(x[2, 1] for x in args)))
    out = np.full(got.shape, np.nan)
    assert func(*args, out=out) is out
    np.testing.assert_array_equal(out, got)
    f32 = func(*(x.astype(np.float32) for x in args))
    assert f32.dtype == np.float32
    np.testing.assert_allclose(f32, got, rtol=1e-5, atol=1e-9)
    np.testing.assert_array_equal(
        func(np.degrees(ypr), *args[1:], degrees=True), func(np.radians(np.degrees(ypr)), *args[1:])
    )
    broadcast = func(ypr[0, 0], *(x[:, :1] for x in args[1:]))  # one attitude, many covariances
    assert broadcast.shape == ((4, 1, 3, 3) if second else (3, 3))
    for k, bad in enumerate([np.nan, np.inf]):
        spoiled = [x.copy() for x in args]
        spoiled[0][k, 0, 2] = bad
        assert np.isnan(func(*spoiled)[k, 0]).all()
        if second:
            spoiled = [x.copy() for x in args]
            spoiled[1][k, 1, ..., 1] = bad
            assert np.isnan(func(*spoiled)[k, 1]).all()
            assert np.isfinite(func(*spoiled)[k, 0]).all()
    if second == "std":
        negative = [args[0], -args[1]]
        assert np.isnan(func(*negative)).all()


# --- real sensor output ------------------------------------------------------------------

VN310 = "vn310-binary-export"
YPR_COLS = [f"Att::YawPitchRoll::{c} [deg]" for c in "YPR"]
YPRU_COLS = [f"Att::YprU::{c} [deg]" for c in "YPR"]


@pytest.mark.parametrize(
    "name", ["static-vn310-imu.csv", "fixedsize-vn310-imu.csv", "dynamicsize-vn310-gnss.csv"]
)
def test_vn310_yprU_to_error_covariance(vectornav_dir: Path, name: str) -> None:
    """The VN-310's own yaw, pitch, roll and YprU (degrees) to the body-frame error
    covariance and back: positive definite, and its yaw/pitch/roll covariance is
    diag(YprU^2) again (also at pitch 86.9 deg in fixedsize). Rows whose YprU is zero
    (dynamicsize, before the filter has converged) are left out."""
    with (vectornav_dir / VN310 / name).open(newline="") as f:
        rows = [r for r in csv.DictReader(f) if all(r.get(c) for c in YPR_COLS + YPRU_COLS)]
    ypr = np.array([[float(r[c]) for c in YPR_COLS] for r in rows])
    std = np.array([[float(r[c]) for c in YPRU_COLS] for r in rows])
    valid = (std > 0).all(axis=-1)
    assert valid.sum() >= 18
    ypr, std = ypr[valid], std[valid]
    cov = qn.ypr_std_to_error_cov(ypr, std, degrees=True)  # deg^2
    assert (np.linalg.eigvalsh(cov) > 0).all()
    back = qn.error_cov_to_ypr_cov(ypr, cov, degrees=True)
    # rounding relative to the largest variance, amplified by 1 / cos^2(pitch)
    scale = std.max(axis=-1) ** 2 / np.cos(np.radians(ypr[:, 1])) ** 2
    err = np.abs(back - np.einsum("ni,ij->nij", std**2, np.eye(3))).max(axis=(-2, -1))
    assert (err <= 1e-14 * scale).all(), (err / scale).max()


def test_ypr_error_jacobian_is_the_chain_of_the_conversion_jacobians(
    rng: np.random.Generator,
) -> None:
    """M^-1 = d(yaw, pitch, roll)/d delta_theta at 0, by the chain rule through
    q_true == multiply(rotvec_to_quat(delta_theta), q): quat_to_ypr_jacobian(q) @
    multiply_jacobian(identity, q)[0] @ rotvec_to_quat_jacobian(0). Two derivations
    written apart (uncertainty.h and jacobians.h) give one matrix."""
    ypr = np.column_stack(
        [rng.uniform(-3, 3, 500), rng.uniform(-1.5, 1.5, 500), rng.uniform(-3, 3, 500)]
    )
    q = qn.ypr_to_quat(ypr)
    identity = np.broadcast_to([0.0, 0.0, 0.0, 1.0], q.shape)
    dq_dtheta = qn.multiply_jacobian(identity, q)[0] @ qn.rotvec_to_quat_jacobian(np.zeros(3))
    chain = qn.quat_to_ypr_jacobian(q) @ dq_dtheta
    got = np.linalg.inv(qn.ypr_error_jacobian(ypr))
    scale = 1 / np.cos(ypr[:, 1])  # yaw and roll rows grow as 1/cos(pitch)
    err = np.abs(got - chain).max(axis=(-2, -1)) / scale
    assert err.max() <= 1e-13, f"worst {err.max():.2e}"
