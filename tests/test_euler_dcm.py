"""Tests of dcm_to_euler and euler_to_dcm (quatnav._euler), all 24 sequences: the mpmath
references of tests/reference/generate_euler_dcm.py, backward stability near and at the
lock, the identities with the quaternion path and with yaw, pitch, roll, scipy, and the
array contract (float32, out=, shapes, NaN).

quatnav's C maps reference to body; scipy's matrix maps body to reference, so
``euler_to_dcm(a, seq) == Rotation.from_euler(seq, a).as_matrix().T`` and
``dcm_to_euler(C, seq) == Rotation.from_matrix(C.T).as_euler(seq)``.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from helpers import DTYPES, eps
from scipy.spatial.transform import Rotation
from test_euler import SEQS
from test_reference import (
    PI_TEXT,
    TOL_ANGLE,
    TOL_BACKWARD,
    TOL_UNIT,
    as_input,
    assert_rows,
    assert_within,
    by_seq,
    load,
    result,
    select,
    wrapped,
)

import quatnav as qn


def is_proper(seq: str) -> bool:
    return seq[0] == seq[2]


def lock_values(seq: str) -> tuple[float, float]:
    return (0.0, np.pi) if is_proper(seq) else (np.pi / 2, -np.pi / 2)


def random_angles(rng: np.random.Generator, seq: str, n: int) -> np.ndarray:
    lo, hi = (0.0, np.pi) if is_proper(seq) else (-np.pi / 2, np.pi / 2)
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    a[:, 1] = rng.uniform(lo, hi, n)
    return a


def near_lock_angles(rng: np.random.Generator, seq: str, n: int) -> np.ndarray:
    """The middle angle 10^-16 .. 10^-2 inside either lock value."""
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    lock = np.array(lock_values(seq))[rng.integers(0, 2, n)]
    d = 10.0 ** rng.uniform(-16, -2, n)
    a[:, 1] = np.where(lock > 0, lock - d, lock + d)
    return a


def in_range(seq: str, a: np.ndarray, dtype: type) -> np.ndarray:
    pi, half_pi = float(dtype(np.pi)), float(dtype(np.pi / 2))
    ok = (np.abs(a[..., 0]) <= pi) & (np.abs(a[..., 2]) <= pi)
    mid = a[..., 1]
    return ok & (((mid >= 0) & (mid <= pi)) if is_proper(seq) else (np.abs(mid) <= half_pi))


# --- the mpmath references ----------------------------------------------------------------------


def dcm_to_euler_by_seq(t, dtype: type) -> np.ndarray:
    got = np.empty((len(t.labels), 3))
    for seq, rows in by_seq(t).items():
        c = as_input(t.inputs[rows, 4:], dtype).reshape(-1, 3, 3)
        got[rows] = result(qn.dcm_to_euler(c, seq), dtype)
    return got


@pytest.mark.parametrize("dtype", DTYPES)
def test_dcm_to_euler_reference(dtype: type) -> None:
    """Away from the lock the angles; near it the middle angle and the backward error; at
    the exact lock the lock rule (third angle exactly 0)."""
    t = select(load("euler_dcm"), dtype, skip_f32_in_float64=True)
    assert len(by_seq(t)) == 24
    got = dcm_to_euler_by_seq(t, dtype)
    ref = t.outputs
    ok = np.ones(len(t.labels), bool)
    for seq, rows in by_seq(t).items():
        ok[rows] = in_range(seq, got[rows], dtype)
    for col in (0, 2):  # an exact 180 degrees is +pi, not the dtype's -pi
        ok &= (t.outputs_text[:, col] != PI_TEXT) | (got[:, col] != -float(dtype(np.pi)))
    assert_rows("dcm_to_euler output range", t, ok, got)
    lock = np.char.find(t.labels.astype(str), "_lock_") >= 0
    near = np.char.find(t.labels.astype(str), "nearlock") >= 0
    assert lock.sum() == 48 and near.any()  # 24 sequences, both sides
    err = np.max(np.abs(wrapped(got - ref)), axis=-1)
    tol = TOL_ANGLE[dtype]
    free = ~lock & ~near
    assert_within(f"dcm_to_euler {np.dtype(dtype)}", t, np.where(free, err, 0), tol, got, ref)
    # the middle angle is well-conditioned up to and at the lock
    err_mid = np.abs(got[:, 1] - ref[:, 1])
    assert_within(f"dcm_to_euler middle {np.dtype(dtype)}", t, err_mid, tol, got, ref)
    assert_rows("dcm_to_euler lock rule", t, ~lock | (got[:, 2] == 0), got)
    assert_within(
        f"dcm_to_euler at the lock {np.dtype(dtype)}", t, np.where(lock, err, 0), tol, got, ref
    )
    back = np.empty((len(t.labels), 9))
    for seq, rows in by_seq(t).items():
        back[rows] = result(qn.euler_to_dcm(dtype(got[rows]), seq), dtype).reshape(-1, 9)
    err_back = np.max(np.abs(back - t.inputs[:, 4:]), axis=-1)
    what = f"euler_to_dcm(dcm_to_euler(C)) - C {np.dtype(dtype)}"
    assert_within(what, t, err_back, TOL_BACKWARD[dtype], back, t.inputs[:, 4:])


@pytest.mark.parametrize("dtype", DTYPES)
def test_euler_to_dcm_reference(dtype: type) -> None:
    t = select(load("euler_dcm_matrix"), dtype)
    assert len(by_seq(t)) == 24
    got = np.empty((len(t.labels), 9))
    for seq, rows in by_seq(t).items():
        a = as_input(t.inputs[rows, 4:], dtype)
        got[rows] = result(qn.euler_to_dcm(a, seq), dtype).reshape(-1, 9)
    err = np.max(np.abs(got - t.outputs), axis=-1)
    assert_within(f"euler_to_dcm {np.dtype(dtype)}", t, err, TOL_UNIT[dtype], got, t.outputs)


# --- backward stability, lock rule, identities ---------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("seq", SEQS)
def test_round_trip_near_and_at_lock(seq: str, dtype: type) -> None:
    """euler_to_dcm(dcm_to_euler(C)) == C to rounding for random C, C 1e-16 .. 1e-2 from
    the lock on both sides, and C exactly at it (third angle 0 there)."""
    rng = np.random.default_rng(sum(map(ord, seq)))
    a = np.concatenate([random_angles(rng, seq, 200), near_lock_angles(rng, seq, 400)])
    c = qn.euler_to_dcm(a.astype(dtype), seq)
    exact_a = a[:100].copy()  # the lock itself: the ulp-sized entries made exact zeros
    exact_a[:, 1] = np.array(lock_values(seq))[np.arange(100) % 2]
    exact = qn.euler_to_dcm(exact_a.astype(dtype), seq)
    exact[np.abs(exact) < 1e-5] = 0
    for cs, locked in ((c, False), (exact, True)):
        got = qn.dcm_to_euler(cs, seq)
        assert got.dtype == dtype and in_range(seq, got, dtype).all()
        back = qn.euler_to_dcm(got, seq)
        assert np.max(np.abs(back.astype(float) - cs)) <= 4 * eps(dtype)
        if locked:
            assert (got[:, 2] == 0).all()


@pytest.mark.parametrize("seq", SEQS)
def test_agrees_with_the_quaternion_path(seq: str) -> None:
    """dcm_to_euler(quat_to_dcm(q)) == quat_to_euler(q) where the angles are
    well-conditioned; euler_to_dcm(a) == quat_to_dcm(euler_to_quat(a)) everywhere."""
    rng = np.random.default_rng(7)
    q = rng.normal(size=(2000, 4))
    c = qn.quat_to_dcm(q)
    got, want = qn.dcm_to_euler(c, seq), qn.quat_to_euler(q, seq)
    far = ~qn.gimbal_locked(q, seq, 0.05)
    assert far.sum() > 1500
    np.testing.assert_allclose(wrapped(got - want)[far], 0, atol=2e-13)
    a = np.concatenate([random_angles(rng, seq, 500), near_lock_angles(rng, seq, 500)])
    np.testing.assert_allclose(
        qn.euler_to_dcm(a, seq), qn.quat_to_dcm(qn.euler_to_quat(a, seq)), rtol=0, atol=2e-15
    )


def test_zyx_is_ypr_bit_for_bit() -> None:
    rng = np.random.default_rng(3)
    a = np.concatenate([random_angles(rng, "ZYX", 1000), near_lock_angles(rng, "ZYX", 1000)])
    for dtype in (np.float64, np.float32):
        c = qn.ypr_to_dcm(a.astype(dtype))
        assert qn.euler_to_dcm(a.astype(dtype), "ZYX").tobytes() == c.tobytes()
        assert qn.dcm_to_euler(c, "ZYX").tobytes() == qn.dcm_to_ypr(c).tobytes()
        c[::7, 0, :2] = 0  # exact locks
        assert qn.dcm_to_euler(c, "ZYX").tobytes() == qn.dcm_to_ypr(c).tobytes()
        deg = np.degrees(a).astype(dtype)
        assert (
            qn.euler_to_dcm(deg, "ZYX", degrees=True).tobytes()
            == qn.ypr_to_dcm(deg, degrees=True).tobytes()
        )
        assert (
            qn.dcm_to_euler(c, "ZYX", degrees=True).tobytes()
            == qn.dcm_to_ypr(c, degrees=True).tobytes()
        )


@pytest.mark.parametrize("seq", SEQS)
def test_scipy(seq: str) -> None:
    rng = np.random.default_rng(11)
    a = random_angles(rng, seq, 500)
    want = Rotation.from_euler(seq, a).as_matrix().swapaxes(-1, -2)
    np.testing.assert_allclose(qn.euler_to_dcm(a, seq), want, rtol=0, atol=2e-15)
    np.testing.assert_allclose(
        qn.euler_to_dcm(np.degrees(a), seq, degrees=True), want, rtol=0, atol=2e-15
    )
    q = rng.normal(size=(500, 4))
    c = qn.quat_to_dcm(q)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy's gimbal-lock notice
        ref = Rotation.from_matrix(c.swapaxes(-1, -2)).as_euler(seq)
    far = ~qn.gimbal_locked(q, seq, 0.05)
    np.testing.assert_allclose(wrapped(qn.dcm_to_euler(c, seq) - ref)[far], 0, atol=1e-12)
    got_deg = qn.dcm_to_euler(c, seq, degrees=True)
    np.testing.assert_allclose(wrapped(np.radians(got_deg) - ref)[far], 0, atol=1e-12)


def test_non_orthonormal_and_invalid() -> None:
    """A positive multiple of a rotation gives its angles, bit for bit; a non-finite
    entry, a reflection or a singular matrix gives NaN, and so does a non-finite angle."""
    c = qn.euler_to_dcm([[0.3, 0.2, -0.1], [2.0, 1.0, 3.0]], "XZX")
    for seq in SEQS:
        assert qn.dcm_to_euler(2 * c, seq).tobytes() == qn.dcm_to_euler(c, seq).tobytes()
        bad = np.stack([c[0]] * 4)
        bad[0, 1, 1] = np.nan
        bad[1, 2, 0] = np.inf
        bad[2] = -bad[2]  # det -1
        bad[3] = 0
        assert np.isnan(qn.dcm_to_euler(bad, seq)).all()
        nan_a = qn.euler_to_dcm([[np.nan, 0, 0], [0, np.inf, 0], [0, 0, -np.inf]], seq)
        assert np.isnan(nan_a).all()


def test_bad_seq() -> None:
    for f, x in ((qn.dcm_to_euler, np.eye(3)), (qn.euler_to_dcm, np.zeros(3))):
        for seq in ("ZZX", "zyX", "xy", "XYZW", 3):
            with pytest.raises(ValueError, match="seq must be"):
                f(x, seq)


# --- the array contract -----------------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_dtype_shape_out(dtype: type) -> None:
    rng = np.random.default_rng(5)
    a = random_angles(rng, "yxy", 30).reshape(2, 5, 3, 3).astype(dtype)
    c = qn.euler_to_dcm(a, "yxy")
    assert c.dtype == dtype and c.shape == (2, 5, 3, 3, 3)
    got = qn.dcm_to_euler(c, "yxy")
    assert got.dtype == dtype and got.shape == a.shape
    out_c = np.empty_like(c)
    assert qn.euler_to_dcm(a, "yxy", out=out_c) is out_c
    np.testing.assert_array_equal(out_c, c)
    out_a = np.empty_like(a)
    assert qn.dcm_to_euler(c, "yxy", degrees=True, out=out_a) is out_a
    np.testing.assert_allclose(out_a, np.degrees(got), rtol=4 * eps(dtype), atol=1e-4)
    # strided views: a transposed DCM is another rotation's matrix, the same loop
    ct = c.swapaxes(-1, -2)
    np.testing.assert_array_equal(qn.dcm_to_euler(ct, "yxy"), qn.dcm_to_euler(ct.copy(), "yxy"))
    assert qn.euler_to_dcm(np.float32([0.1, 0.2, 0.3]), "ZYX").dtype == np.float32
    assert qn.euler_to_dcm([0.1, 0.2, 0.3], "ZYX").dtype == np.float64
