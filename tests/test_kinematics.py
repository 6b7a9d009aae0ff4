"""Tests of quatnav._kinematics: body_rate, propagate, integrate, apply_delta_theta, resample.

The accuracy test is coning motion. With cone half-angle α, rate Ω, a = sin(α/2),
b = cos(α/2), the attitude

    q(t) = [0, a cos Ωt, a sin Ωt, b]

is a rotation by α about the horizontal axis [0, cos Ωt, sin Ωt], which turns about x at
the rate Ω. Its body rate follows from inverting AN002 §5 (q̇ = ½ Ξ(q) ω, Ξᵀ Ξ = |q|² I):
ω = 2 (w q̇_v - q̇_w v - v × q̇_v) for unit q, v = q[:3], w = q[3]. Here q̇_v = aΩ [0,
-sin Ωt, cos Ωt], q̇_w = 0 and v × q̇_v = [a²Ω, 0, 0], so (2ab = sin α, 2a² = 1 - cos α)

    ω(t) = [-2Ω sin²(α/2), -Ω sin α sin Ωt, Ω sin α cos Ωt],

a rate vector of constant length coning about body x. Its exact angle increments
Δθ = ∫ω dt over [t1, t2] (what VectorNav's DeltaTheta integrates) are

    Δθ = [-2Ω sin²(α/2) (t2 - t1), sin α (cos Ωt2 - cos Ωt1), sin α (sin Ωt2 - sin Ωt1)].

test_coning_motion_is_consistent checks all three against quatnav and quadrature.

Error orders measured here (α = 10°, 2 Hz, 10 s; printed by the tests, see -s):

- RK4 needs the rate at mid-steps. A cubic through 4 neighbouring samples misses it by
  (3/128)(Ωh)⁴ of itself; for this cone that shrinks the transverse rate by ~4e-6 and
  leaves 1.4e-5 rad of drift in 10 s at h = 0.01 s (RK4 on the exact rate: 9.5e-7).
  quatnav uses the quintic through 6 samples, whose error is RK4's own: fourth order,
  ×16 per halving of h.
- Delta-theta: the classic two-sample correction φ_k = Δθ_k + (1/12) Δθ_{k-1} × Δθ_k
  (first sample uncorrected) leaves a one-time error sin²α (Ωh)³/12 from the first
  sample plus a drift sin²α (Ωh)⁵/60 per step: 2.1e-5 rad at h = 0.01 s, above BOUND
  (2e-6). quatnav uses Ignagni's optimized correction from two previous
  increments (documented in apply_delta_theta), whose drift is negligible; what remains
  is the transverse per-step error of any correction of second order in Δθ, O(h⁴) per
  step, which rotates with the cone and so sums to a bounded oscillation of O(h³): the
  error falls ×8 per halving of h (third order). The plain sum of rotation vectors
  drifts by (1/12) sin²α (Ωh)³ per step: second order.

The coning motion and the ``reference_*`` functions (test-only implementations written
from the definitions and the documented algorithms) are in helpers.py.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from helpers import (
    ALPHA,
    BIG_OMEGA,
    DTYPES,
    FAST,
    IDENTITY,
    K,
    cast,
    coning_dtheta,
    coning_omega,
    coning_q,
    coning_qdot,
    eps,
    f64,
    omegas,
    quats,
    reference_angle,
    reference_body_rate,
    reference_compose,
    reference_integrate,
    reference_rk4_step,
    reference_rotvec,
    unit,
    with_edges,
)
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation, Slerp

import quatnav as qn

DURATION = 10.0
BOUND = 2e-6  # rad, for RK4 and coning-corrected delta-theta at dt = 0.01 s


def coning_grid(dt: float) -> np.ndarray:
    return np.arange(round(DURATION / dt) + 1) * dt


def rk4_fine(q: np.ndarray, omega: np.ndarray, dt: float, steps: int) -> np.ndarray:
    """Integrate quat_rate (the library's AN002 §5) at a constant rate with tiny RK4 steps."""
    h = dt / steps
    q = f64(q)
    for _ in range(steps):
        k1 = qn.quat_rate(q, omega)
        k2 = qn.quat_rate(q + h / 2 * k1, omega)
        k3 = qn.quat_rate(q + h / 2 * k2, omega)
        k4 = qn.quat_rate(q + h * k3, omega)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return q


# --- strategies and named cases ------------------------------------------------

steps = st.floats(-0.1, 0.1)

EDGE = {
    "identity, yaw rate": (IDENTITY, np.array([0.0, 0.0, 1.0])),
    "180 deg about x, oblique rate": (np.array([1.0, 0.0, 0.0, 0.0]), np.array([1.0, -2.0, 3.0])),
    "w = 1e-12, pitch rate": (np.array([0.6, 0.0, 0.8, 1e-12]), np.array([0.0, 5.0, 0.0])),
    "zero rate, non-unit": (1e3 * np.array([0.1, -0.2, 0.3, 0.9]), np.zeros(3)),
    "tiny rate 1e-10": (np.array([0.1, 0.2, -0.3, -0.9]), np.array([1e-10, 0.0, -1e-10])),
}


def test_coning_motion_is_consistent() -> None:
    """The derivation in the module docstring, checked three ways."""
    t = np.linspace(0.0, 1.0, 201)
    q, qdot, omega = coning_q(t), coning_qdot(t), coning_omega(t)
    np.testing.assert_allclose(qn.quat_rate(q, omega), qdot, rtol=0, atol=1e-14)
    np.testing.assert_allclose(qn.body_rate(q, qdot), omega, rtol=0, atol=1e-14)
    # dq/dt itself, by central differences of q(t).
    h = 1e-6
    np.testing.assert_allclose((coning_q(t + h) - coning_q(t - h)) / (2 * h), qdot, atol=1e-8)
    # The increments are the integrals of the rate (8-point Gauss-Legendre per interval).
    x, w = np.polynomial.legendre.leggauss(8)
    t1, t2 = t[:-1], t[1:]
    nodes = 0.5 * (t2 - t1)[:, None] * x + 0.5 * (t1 + t2)[:, None]
    quad = 0.5 * (t2 - t1)[:, None] * np.einsum("k,nkj->nj", w, coning_omega(nodes))
    np.testing.assert_allclose(coning_dtheta(t1, t2), quad, rtol=0, atol=1e-15)


# --- body_rate -----------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, omega=omegas)
@with_edges(("q", "omega"), EDGE)
@FAST
def test_body_rate_inverts_quat_rate(dtype: type, q: np.ndarray, omega: np.ndarray) -> None:
    """body_rate(q, quat_rate(q, ω)) == ω for any non-zero q (quat_rate is linear in q)."""
    q, omega = cast(q, dtype), cast(omega, dtype)
    got = qn.body_rate(q, qn.quat_rate(q, omega))
    assert got.dtype == dtype and got.shape == (3,)
    scale = max(1.0, float(np.linalg.norm(f64(omega))))
    np.testing.assert_allclose(got, omega, rtol=0, atol=2 * K * eps(dtype) * scale)


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, qdot=arrays(np.float64, 4, elements=st.floats(-10.0, 10.0, width=64)))
@FAST
def test_body_rate_formula(dtype: type, q: np.ndarray, qdot: np.ndarray) -> None:
    """2 Ξ(q)ᵀ q̇ / |q|²: any q̇, and the part of q̇ along q (a change of norm) is no rate."""
    q, qdot = cast(q, dtype), cast(qdot, dtype)
    got = qn.body_rate(q, qdot)
    scale = max(1.0, float(np.linalg.norm(f64(qdot)) / np.linalg.norm(f64(q))))
    tol = K * eps(dtype) * scale
    np.testing.assert_allclose(got, reference_body_rate(q, qdot), rtol=0, atol=tol)
    radial = cast(f64(qdot) + 0.75 * f64(q), dtype)
    np.testing.assert_allclose(qn.body_rate(q, radial), got, rtol=0, atol=2 * tol)


def test_body_rate_named() -> None:
    np.testing.assert_array_equal(qn.body_rate(IDENTITY, [0, 0, 0.5, 0]), [0, 0, 1])
    # A pure change of norm is no rotation.
    np.testing.assert_array_equal(qn.body_rate([0.1, 0.2, 0.3, 0.9], [0.1, 0.2, 0.3, 0.9]), 0)


# --- propagate -----------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, omega=omegas, dt=steps)
@with_edges(("q", "omega"), EDGE, dt=0.01)
@FAST
def test_propagate_exp_is_the_exponential_step(
    dtype: type, q: np.ndarray, omega: np.ndarray, dt: float, quat_sign_err: Callable
) -> None:
    """propagate(q, ω, dt) == normalize(multiply(rotvec_to_quat(ω dt), q)): q(t) = q(0) ⊗
    exp(ω t / 2) in Hamilton's product, the solution of AN002 §5 at a constant rate."""
    q, omega, dt_ = cast(q, dtype), cast(omega, dtype), cast(dt, dtype)
    got = qn.propagate(q, omega, dt_)
    assert got.dtype == dtype and got.shape == (4,)
    tol = K * eps(dtype)
    assert abs(np.linalg.norm(f64(got)) - 1) <= tol
    step = reference_rotvec(f64(omega) * f64(dt_))
    np.testing.assert_allclose(got, unit(reference_compose(step, unit(q))), rtol=0, atol=tol)
    via_api = qn.normalize(qn.multiply(qn.rotvec_to_quat(omega * dt_), q))
    assert quat_sign_err(got, via_api) <= 2 * tol
    # The same attitude in matrix form: C(t + dt) = exp(-[ω dt ×]) C(t).
    rot = Rotation.from_rotvec(f64(omega) * f64(dt_)).as_matrix().T
    np.testing.assert_allclose(
        qn.quat_to_dcm(got), rot @ qn.quat_to_dcm(f64(q)), rtol=0, atol=4 * tol
    )


@pytest.mark.parametrize("seed", range(5))
def test_propagate_exp_matches_fine_integration(seed: int) -> None:
    """The exponential step is the limit of integrating quat_rate with tiny steps."""
    rng = np.random.default_rng(seed)
    q = qn.random(1, rng)[0]
    omega, dt = rng.uniform(-3, 3, 3), 0.2
    fine = rk4_fine(q, omega, dt, 2000)
    # RK4 error ~ (|ω| dt/2000)^5/1920 per step: far below rounding.
    assert reference_angle(qn.propagate(q, omega, dt), fine) <= 2e-14


@pytest.mark.parametrize("dtype", DTYPES)
@given(q=quats, omega=omegas, dt=steps)
@with_edges(("q", "omega"), EDGE, dt=0.02)
@FAST
def test_propagate_rk4(dtype: type, q: np.ndarray, omega: np.ndarray, dt: float) -> None:
    """One classical RK4 step of AN002 §5, normalized. At a constant rate it rotates about
    ω by 2 atan2(x (1 - x²/6), 1 - x²/2 + x⁴/24), x = |ω dt|/2: short of the exact angle
    by (|ω| dt)⁵/1920 to leading order."""
    q, omega, dt_ = cast(q, dtype), cast(omega, dtype), cast(dt, dtype)
    got = qn.propagate(q, omega, dt_, method="rk4")
    assert got.dtype == dtype
    tol = K * eps(dtype)
    assert abs(np.linalg.norm(f64(got)) - 1) <= tol
    w64, h = f64(omega), float(f64(dt_))
    expected = reference_rk4_step(unit(q), w64, w64, w64, h)
    np.testing.assert_allclose(got, expected, rtol=0, atol=tol)
    x = np.linalg.norm(w64) * abs(h)
    if x <= 0.5:
        model = x**5 / 1920
        err = reference_angle(got, qn.propagate(f64(q), w64, h))
        assert abs(err - model) <= 0.1 * model + 4 * tol


def test_propagate_zero_rate_reverse_and_broadcast(random_quats: Callable) -> None:
    q = random_quats(50)
    np.testing.assert_allclose(
        qn.propagate(q, np.zeros(3), 0.1), q, rtol=0, atol=4 * eps(np.float64)
    )
    np.testing.assert_allclose(qn.propagate(3 * q, [1.0, 2.0, 3.0], 0.0), q, atol=4e-16 * 2)
    omega = np.array([0.3, -1.2, 2.5])
    back = qn.propagate(qn.propagate(q, omega, 0.37), omega, -0.37)
    assert np.max(reference_angle(back, q)) <= 4e-16 * 4
    dts = np.array([0.0, 0.1, 0.2])
    assert qn.propagate(q[:, None], omega, dts).shape == (50, 3, 4)
    assert qn.propagate(q[0], omega, dts, method="rk4").shape == (3, 4)
    out = np.empty((50, 4))
    assert qn.propagate(q, omega, 0.1, out=out) is out
    np.testing.assert_array_equal(out, qn.propagate(q, omega, 0.1))


def test_propagate_unknown_method() -> None:
    with pytest.raises(ValueError):
        qn.propagate(IDENTITY, [0.0, 0.0, 1.0], 0.1, method="euler")


def test_propagate_exp_long_run() -> None:
    """10^5 exponential steps at a constant rate about a fixed axis stay within 1e-12 rad
    of the exact attitude, with unit norm within 1e-15 at every step."""
    q0 = unit([0.3, -0.1, 0.7, 0.6])
    axis = unit([1.0, 2.0, 3.0])
    omega, dt, n = 0.7 * axis, 0.01, 100_000
    got = np.empty((n, 4))
    q = q0
    for k in range(n):
        q = qn.propagate(q, omega, dt)
        got[k] = q
    angles = np.linalg.norm(omega) * dt * np.arange(1, n + 1)  # 700 rad in total
    steps_exact = np.concatenate(
        [axis * np.sin(angles / 2)[:, None], np.cos(angles / 2)[:, None]], axis=1
    )
    exact = reference_compose(steps_exact, q0)
    err = reference_angle(got, exact)
    print(
        f"\n10^5 exp steps: max error {err.max():.2e} rad, "
        f"max |norm - 1| {np.max(np.abs(np.linalg.norm(got, axis=1) - 1)):.1e}"
    )
    assert err.max() <= 1e-12
    assert np.max(np.abs(np.linalg.norm(got, axis=1) - 1)) <= 1e-15


# --- integrate -----------------------------------------------------------------


def integrate_coning_error(dt: float, **kw: Any) -> float:
    t = coning_grid(dt)
    got = qn.integrate(coning_q(0.0), coning_omega(t), dt=dt, **kw)
    assert got.shape == (len(t), 4)
    return float(np.max(reference_angle(got, coning_q(t))))


def test_integrate_coning_accuracy() -> None:
    """A 10° cone at 2 Hz, 10 s sampled at 100 Hz: RK4 within 2e-6 rad."""
    err = integrate_coning_error(0.01)
    print(f"\nintegrate (RK4), coning, dt = 0.01 s: max error {err:.3e} rad")
    assert err <= BOUND


def test_integrate_coning_convergence() -> None:
    """Fourth order: halving dt divides the error by ~16 (at least 10 asserted)."""
    e1, e2 = integrate_coning_error(0.01), integrate_coning_error(0.005)
    print(f"\nintegrate (RK4): {e1:.3e} (0.01 s) / {e2:.3e} (0.005 s) = x{e1 / e2:.2f}")
    assert e1 / e2 >= 10


@pytest.mark.parametrize("jitter", [0.0, 0.2])
def test_integrate_follows_documented_algorithm(jitter: float) -> None:
    """RK4 per interval with the mid-step rate from the quintic through 6 samples around
    the interval (shifted inward at the ends), on uniform and jittered sample times."""
    rng = np.random.default_rng(3)
    h = 0.01 * (1 + jitter * rng.uniform(-1, 1, 300))
    t = np.concatenate([[0.0], np.cumsum(h)])
    omega = coning_omega(t)
    got = qn.integrate(coning_q(0.0), omega, t=t)
    expected = reference_integrate(coning_q(0.0), omega, t)
    assert np.max(reference_angle(got, expected)) <= 1e-12
    err = np.max(reference_angle(got, coning_q(t)))
    print(f"\nintegrate, coning over 3 s, dt jitter {jitter:.0%}: max error {err:.2e} rad")
    assert err <= BOUND


@pytest.mark.parametrize("n", [1, 2, 3, 5, 7])
def test_integrate_short_series(n: int) -> None:
    """Fewer than 6 samples: the polynomial through all of them (documented)."""
    rng = np.random.default_rng(n)
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.008, 0.012, n - 1))])
    omega = coning_omega(t)
    got = qn.integrate(coning_q(0.0), omega, t=t)
    assert got.shape == (n, 4)
    assert np.max(reference_angle(got, reference_integrate(coning_q(0.0), omega, t))) <= 1e-15


def test_integrate_first_row_t_and_dt(rng: np.random.Generator) -> None:
    q0 = np.array([0.1, -0.2, 0.3, -0.9]) * 5
    omega = rng.uniform(-1, 1, (50, 3))
    by_dt = qn.integrate(q0, omega, dt=0.02)
    by_t = qn.integrate(q0, omega, t=0.02 * np.arange(50))
    np.testing.assert_array_equal(by_dt[0], qn.normalize(q0))
    np.testing.assert_allclose(by_t, by_dt, rtol=0, atol=1e-15)
    assert np.max(np.abs(np.linalg.norm(by_dt, axis=1) - 1)) <= 2 * eps(np.float64)
    # A time offset changes nothing.
    np.testing.assert_allclose(
        qn.integrate(q0, omega, t=1000.0 + 0.02 * np.arange(50)), by_dt, rtol=0, atol=1e-12
    )


def test_integrate_constant_rate() -> None:
    """At a constant rate the interpolation is exact: only RK4's own error is left, which
    about a fixed axis adds up to n (|ω| dt)⁵/1920."""
    q0 = unit([0.3, -0.1, 0.7, 0.6])
    omega, dt, n = np.array([0.6, -0.8, 0.0]), 0.01, 1001  # |ω| = 1 rad/s
    got = qn.integrate(q0, np.tile(omega, (n, 1)), dt=dt)
    exact = np.stack([qn.propagate(q0, omega, k * dt) for k in range(n)])
    err = reference_angle(got, exact)
    bound = (n - 1) * (np.linalg.norm(omega) * dt) ** 5 / 1920
    assert err[-1] <= 1.1 * bound + 1e-13
    assert np.max(err) <= 1.1 * bound + 1e-13


def test_integrate_batch(rng: np.random.Generator) -> None:
    q0 = qn.random(3, rng)
    omega = rng.uniform(-2, 2, (3, 40, 3))
    got = qn.integrate(q0, omega, dt=0.01)
    assert got.shape == (3, 40, 4)
    for i in range(3):
        np.testing.assert_allclose(got[i], qn.integrate(q0[i], omega[i], dt=0.01), atol=1e-16)


@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"t": np.arange(10.0), "dt": 1.0},
        {"t": np.array([0.0, 1, 2, 2, 3, 4, 5, 6, 7, 8])},
        {"t": np.array([0.0, 1, 2, 3, 4, 5, 6, 7, 9, 8])},
    ],
    ids=["neither t nor dt", "both t and dt", "repeated time", "decreasing time"],
)
def test_integrate_argument_errors(kwargs: dict) -> None:
    with pytest.raises(ValueError):
        qn.integrate(IDENTITY, np.zeros((10, 3)), **kwargs)


# --- apply_delta_theta -----------------------------------------------------------


def delta_theta_coning_error(dt: float, coning: bool = True) -> float:
    t = coning_grid(dt)
    got = qn.apply_delta_theta(coning_q(0.0), coning_dtheta(t[:-1], t[1:]), coning=coning)
    assert got.shape == (len(t) - 1, 4)
    # got[k] is the attitude after increment k, at t[k + 1].
    return float(np.max(reference_angle(got, coning_q(t[1:]))))


def test_delta_theta_coning_accuracy() -> None:
    """The coning-corrected delta-theta integration within 2e-6 rad."""
    err = delta_theta_coning_error(0.01)
    print(f"\napply_delta_theta (coning), dt = 0.01 s: max error {err:.3e} rad")
    assert err <= BOUND


def test_delta_theta_coning_correction_matters() -> None:
    """Without the correction the same data drifts, at second order; with it the error
    falls at third order (the bounded oscillation explained in the module docstring)."""
    corrected = delta_theta_coning_error(0.01), delta_theta_coning_error(0.005)
    plain = delta_theta_coning_error(0.01, False), delta_theta_coning_error(0.005, False)
    print(
        f"\napply_delta_theta coning=True: {corrected[0]:.3e} / {corrected[1]:.3e} "
        f"= x{corrected[0] / corrected[1]:.2f}; coning=False: {plain[0]:.3e} / "
        f"{plain[1]:.3e} = x{plain[0] / plain[1]:.2f}"
    )
    assert plain[0] >= 1000 * corrected[0]
    assert corrected[0] / corrected[1] >= 7  # third order: x8
    assert plain[0] / plain[1] >= 3.5  # second order: x4
    # The plain sum's drift: (1/12) sin²α (Ωh)³ per step (the uncorrected coning term).
    x = BIG_OMEGA * 0.01
    drift = np.sin(ALPHA) ** 2 * x**3 / 12 * round(DURATION / 0.01)
    assert abs(plain[0] - drift) <= 0.05 * drift


def test_delta_theta_recurrence(rng: np.random.Generator, quat_sign_err: Callable) -> None:
    """q[k] = normalize(multiply(rotvec_to_quat(φ_k), q[k-1])): φ_k = Δθ_k without coning;
    φ_k = Δθ_k + (7/60) Δθ_{k-1} × Δθ_k - (1/60) Δθ_{k-2} × Δθ_k with it (k >= 2)."""
    q0 = np.array([0.1, -0.2, 0.3, -0.9]) * 2
    d = rng.normal(0, 0.05, (200, 3))
    plain = qn.apply_delta_theta(q0, d, coning=False)
    prev = unit(q0)
    for k in range(len(d)):
        expected = unit(reference_compose(reference_rotvec(d[k]), prev))
        assert quat_sign_err(plain[k], expected) <= 4 * eps(np.float64)
        prev = plain[k]
    got = qn.apply_delta_theta(q0, d)
    assert np.max(np.abs(np.linalg.norm(got, axis=1) - 1)) <= 2 * eps(np.float64)
    for k in range(2, len(d)):
        phi = d[k] + 7 / 60 * np.cross(d[k - 1], d[k]) - 1 / 60 * np.cross(d[k - 2], d[k])
        expected = unit(reference_compose(reference_rotvec(phi), got[k - 1]))
        assert quat_sign_err(got[k], expected) <= 4 * eps(np.float64)


def test_delta_theta_named(random_quats: Callable) -> None:
    q0 = random_quats(1)[0]
    # No increments: the attitude stays (normalized).
    np.testing.assert_allclose(
        qn.apply_delta_theta(3 * q0, np.zeros((5, 3))),
        np.tile(q0, (5, 1)),
        atol=4 * eps(np.float64),
    )
    # About a fixed axis there is no coning: both give the summed rotation.
    d = np.outer(np.linspace(0.001, 0.02, 100), unit([1.0, -2.0, 0.5]))
    total = np.cumsum(np.linalg.norm(d, axis=1))
    exact = reference_compose(reference_rotvec(unit([1.0, -2.0, 0.5]) * total[:, None]), q0)
    for coning in (True, False):
        got = qn.apply_delta_theta(q0, d, coning=coning)
        assert np.max(reference_angle(got, exact)) <= 1e-14
    # Batches: leading axes of q0 and dtheta.
    q0s, ds = random_quats(2), np.random.default_rng(1).normal(0, 0.01, (2, 30, 3))
    batch = qn.apply_delta_theta(q0s, ds)
    assert batch.shape == (2, 30, 4)
    np.testing.assert_allclose(batch[1], qn.apply_delta_theta(q0s[1], ds[1]), atol=1e-16)


# --- resample ------------------------------------------------------------------


def random_walk(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """A sign-consistent attitude series at strictly increasing, uneven times."""
    t = np.cumsum(rng.uniform(0.5, 1.5, n))
    q = np.empty((n, 4))
    q[0] = qn.random(1, rng)[0]
    for i in range(1, n):
        step = reference_rotvec(rng.normal(0, 0.3, 3))
        q[i] = reference_compose(step, q[i - 1])
    return t, q


def test_resample_exact_at_samples(rng: np.random.Generator) -> None:
    t, q = random_walk(rng, 40)
    q *= rng.uniform(0.5, 2.0, (40, 1))
    got = qn.resample(q, t, t=t)
    norm = qn.normalize(q)
    same = np.all(got == norm, axis=1) | np.all(got == -norm, axis=1)
    assert np.all(same), f"not exactly ±normalize(q) at rows {np.flatnonzero(~same)}"


def test_resample_between_is_slerp(rng: np.random.Generator, quat_sign_err: Callable) -> None:
    t, q = random_walk(rng, 40)
    t_new = np.sort(rng.uniform(t[0], t[-1], 500))
    got = qn.resample(q, t_new, t=t)
    i = np.searchsorted(t, t_new, side="right") - 1
    frac = (t_new - t[i]) / (t[i + 1] - t[i])
    assert np.all(quat_sign_err(got, qn.slerp(q[i], q[i + 1], frac)) <= 4 * eps(np.float64))
    scipy = Slerp(t, Rotation.from_quat(q))(t_new)
    np.testing.assert_allclose(
        qn.quat_to_dcm(got), scipy.as_matrix().swapaxes(-1, -2), rtol=0, atol=1e-13
    )


def test_resample_sign_flips(rng: np.random.Generator, quat_sign_err: Callable) -> None:
    t, q = random_walk(rng, 40)
    flipped = q * np.where(np.arange(40) % 2, -1.0, 1.0)[:, None]
    t_new = np.concatenate([t, rng.uniform(t[0], t[-1], 300)])
    assert np.all(
        quat_sign_err(qn.resample(flipped, t_new, t=t), qn.resample(q, t_new, t=t))
        <= 4 * eps(np.float64)
    )


def test_resample_outside_is_nan(rng: np.random.Generator) -> None:
    t, q = random_walk(rng, 10)
    t_new = np.array([t[0] - 1e-9, t[0], 0.5 * (t[3] + t[4]), t[-1], t[-1] + 1e-9, np.inf])
    got = qn.resample(q, t_new, t=t)
    assert got.shape == (6, 4)
    assert np.all(np.isnan(got[[0, 4, 5]]))
    assert np.all(np.isfinite(got[[1, 2, 3]]))


def slerp_of_searched_pairs(q: np.ndarray, t_new: np.ndarray, t: np.ndarray) -> np.ndarray:
    """resample spelled out in numpy: the interval by searchsorted, the fraction in
    float64, the gathered pairs slerped (NaN fractions outside the series)."""
    i = np.clip(np.searchsorted(t, t_new, side="right") - 1, 0, t.size - 2)
    frac = (t_new - t[i]) / (t[i + 1] - t[i])
    frac = np.where((t_new >= t[0]) & (t_new <= t[-1]), frac, np.nan)
    return qn.slerp(q[i], q[i + 1], frac.astype(q.dtype))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_resample_is_slerp_of_searched_pairs_bit_for_bit(
    rng: np.random.Generator, dtype: type, threads: Callable[[int], None]
) -> None:
    """Sorted, unsorted, faster and slower than the samples, at the samples, outside."""
    n = 5000
    t, q = random_walk(rng, n)
    q = (q * rng.uniform(0.5, 2.0, (n, 1))).astype(dtype)
    t_new = np.concatenate(
        [
            np.sort(rng.uniform(t[0], t[-1], 3 * n)),
            rng.uniform(t[0] - 1, t[-1] + 1, n),
            t,
            np.sort(rng.uniform(t[0], t[-1], n // 7)),
            [t[0], t[-1], np.nan, np.inf, -np.inf],
        ]
    )
    expected = slerp_of_searched_pairs(q, t_new, t)
    for k in (1, 3):
        threads(k)
        got = qn.resample(q, t_new, t=t)
        assert got.dtype == dtype
        assert got.tobytes() == expected.tobytes()
    out = np.empty((t_new.size, 8), dtype)[:, ::2]
    assert qn.resample(np.repeat(q, 2, axis=0)[::2], t_new, t=t, out=out) is out
    assert np.ascontiguousarray(out).tobytes() == expected.tobytes()
    one = qn.resample(q, t_new[7], t=t)
    assert one.shape == (4,) and one.tobytes() == expected[7].tobytes()


@pytest.mark.parametrize(
    "t",
    [np.array([0.0, 1.0, 1.0, 2.0]), np.array([0.0, 2.0, 1.0, 3.0])],
    ids=["repeated time", "decreasing time"],
)
def test_resample_rejects_unordered_times(t: np.ndarray) -> None:
    with pytest.raises(ValueError):
        qn.resample(np.tile(IDENTITY, (4, 1)), [0.5], t=t)


# --- degrees= and the time arguments ------------------------------------------


@pytest.mark.parametrize("coning", [True, False])
def test_delta_theta_degrees(rng: np.random.Generator, coning: bool) -> None:
    d_deg = rng.normal(0, 0.5, (3, 40, 3))
    np.testing.assert_array_equal(
        qn.apply_delta_theta([0, 0, 0, 1], d_deg, coning=coning, degrees=True),
        qn.apply_delta_theta([0, 0, 0, 1], np.radians(d_deg), coning=coning),
    )


def test_time_arguments_of_integrate_and_resample_alike() -> None:
    for func in (qn.integrate, qn.resample):
        params = inspect.signature(func).parameters
        for name in ("t", "dt"):
            assert params[name].kind is inspect.Parameter.KEYWORD_ONLY, func.__name__
            assert params[name].default is None, func.__name__


def test_time_arguments_of_integrate_and_resample_same_meaning(rng: np.random.Generator) -> None:
    q = qn.integrate([0, 0, 0, 1], rng.normal(0, 1, (30, 3)), dt=0.05)
    t_new = np.linspace(0.0, 29 * 0.05, 77)
    np.testing.assert_array_equal(
        qn.resample(q, t_new, dt=0.05), qn.resample(q, t_new, t=0.05 * np.arange(30))
    )
    for func, args in ((qn.integrate, ([0, 0, 0, 1], np.zeros((30, 3)))), (qn.resample, (q, [0]))):
        with pytest.raises(ValueError, match="exactly one of t"):
            func(*args)
        with pytest.raises(ValueError, match="exactly one of t"):
            func(*args, t=np.arange(30.0), dt=1.0)
        with pytest.raises(ValueError, match="strictly increasing"):
            func(*args, t=np.r_[np.arange(29.0), 5.0])
        with pytest.raises(ValueError, match="positive"):
            func(*args, dt=0.0)
        with pytest.raises(TypeError):  # times are keywords: no silent mix-up of the order
            func(*args, np.arange(30.0))


def test_resample_rejects_bad_series() -> None:
    with pytest.raises(ValueError, match=r"expected \(n, 4\)"):
        qn.resample(np.zeros((1, 4)), [0.0], dt=1.0)
    with pytest.raises(ValueError, match=r"expected \(n, 4\)"):
        qn.resample(np.zeros((5, 3)), [0.0], dt=1.0)
    with pytest.raises(ValueError, match="sample times"):
        qn.resample(np.zeros((5, 4)), [0.0], t=np.arange(4.0))
