"""rotation_between, the degenerate and primary-pair cases of align, and power.

References: mpmath at 50 digits (tests/reference/generate_align.py), scipy's
``Rotation.align_vectors`` for the single-pair, parallel and infinite-weight cases, and
scipy's ``Rotation.__pow__``. scipy's rotation is active: ``align_vectors(a, b)`` finds R
with ``R b ≈ a``, and ``to_body(q, v) == R(q).T v``, so with ``a = v_ref`` and
``b = v_body`` its ``R.as_quat()`` is quatnav's ``q`` (up to sign).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np
import pytest
from helpers import DTYPES, IDENTITY, K, eps, f64, reference_angle, reference_dcm, unit
from scipy.spatial.transform import Rotation
from test_reference import load, select

import quatnav as qn

GRAVITY_NED = np.array([0.0, 0.0, 9.81])
MAGNETIC_NED = np.array([0.2, 0.01, 0.45])


def no_warnings(f: Callable[[], np.ndarray]) -> np.ndarray:
    with warnings.catch_warnings(), np.errstate(all="warn"):
        warnings.simplefilter("error")
        return f()


def quat_errors(got: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row: |Δ vector part| relative to |vector part| (absolute where it is 0), and
    |Δ w|."""
    got, ref = f64(got), f64(ref)
    dv = np.linalg.norm(got[:, :3] - ref[:, :3], axis=1)
    nv = np.linalg.norm(ref[:, :3], axis=1)
    return np.where(nv > 0, dv / np.where(nv > 0, nv, 1), dv), np.abs(got[:, 3] - ref[:, 3])


# --- rotation_between ------------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_rotation_between_reference(dtype: type) -> None:
    """Against mpmath, including nearly parallel and antiparallel pairs (angle 1e-15 from
    0 and from pi) and exact 180-degree pairs: the small parts to relative precision."""
    t = select(load("align_rotation_between"), dtype)
    a, b = t.inputs[:, :3].astype(dtype), t.inputs[:, 3:].astype(dtype)
    got = qn.rotation_between(a, b)
    assert got.dtype == dtype
    ev, ew = quat_errors(got, t.outputs)
    # the scalar part relative to itself: near 180 degrees it is the small one
    ew_rel = ew / np.maximum(np.abs(t.outputs[:, 3]), np.finfo(dtype).tiny)
    assert np.max(ev) <= K * eps(dtype), t.labels[np.argmax(ev)]
    assert np.max(ew_rel) <= K * eps(dtype), t.labels[np.argmax(ew_rel)]
    exact = np.char.find(t.labels, "180") >= 0
    assert np.all(got[exact, 3] == 0)


def test_rotation_between_180_axis_rule() -> None:
    """Exactly 180 degrees: about unit(v_ref x e_k), k the first smallest |component|."""
    down, up = [0, 0, 9.81], [0, 0, -1]
    np.testing.assert_array_equal(qn.rotation_between(down, up), [0, 1, 0, 0])  # pitch axis
    np.testing.assert_array_equal(qn.rotation_between([1, 0, 0], [-2, 0, 0]), [0, 0, 1, 0])
    h = np.sqrt(0.5)
    np.testing.assert_allclose(qn.rotation_between([1, 1, 0], [-1, -1, 0]), [h, -h, 0, 0])
    # v_ref and -v_ref: one axis, so the result depends on the line alone
    v = np.array([0.3, -2.0, 0.7])
    np.testing.assert_array_equal(qn.rotation_between(v, -v), qn.rotation_between(-v, v))


def test_rotation_between_is_scipys_single_vector_alignment(rng: np.random.Generator) -> None:
    a = rng.standard_normal((200, 3))
    b = rng.standard_normal((200, 3)) * rng.uniform(0.1, 10, (200, 1))
    got = qn.rotation_between(a, b)
    for k in range(200):
        r, _ = Rotation.align_vectors(unit(a[k])[None], unit(b[k])[None])
        assert reference_angle(got[k], r.as_quat()) <= 1e-14
    assert np.all(got[:, 3] >= 0)


@pytest.mark.parametrize("dtype", DTYPES)
def test_rotation_between_defining_identity(dtype: type, rng: np.random.Generator) -> None:
    """to_body(q, a/|a|) == b/|b|, and the angle of q is the angle between a and b."""
    a = rng.standard_normal((500, 3)).astype(dtype)
    b = rng.standard_normal((500, 3)).astype(dtype) * dtype(3)
    q = qn.rotation_between(a, b)
    np.testing.assert_allclose(qn.to_body(q, unit(a)), unit(b), rtol=0, atol=K * eps(dtype))
    angle = np.arctan2(np.linalg.norm(np.cross(f64(a), f64(b)), axis=1), np.sum(f64(a) * f64(b), 1))
    np.testing.assert_allclose(qn.angle_between(IDENTITY, q), angle, rtol=0, atol=K * eps(dtype))
    axis = q[:, :3]  # perpendicular to both directions
    assert np.max(np.abs(np.sum(f64(axis) * unit(a), 1))) <= K * eps(dtype)


@pytest.mark.parametrize("dtype", DTYPES)
def test_rotation_between_contract(dtype: type, rng: np.random.Generator) -> None:
    a = rng.standard_normal((4, 1, 3)).astype(dtype)
    b = rng.standard_normal((5, 3)).astype(dtype)
    got = qn.rotation_between(a, b)
    assert got.shape == (4, 5, 4) and got.dtype == dtype
    np.testing.assert_array_equal(got[2, 3], qn.rotation_between(a[2, 0], b[3]))
    out = np.full((4, 5, 4), np.nan, dtype)
    assert qn.rotation_between(a, b, out=out) is out
    np.testing.assert_array_equal(out, got)
    bad = np.array([[0, 0, 0], [np.nan, 0, 1], [np.inf, 0, 0], [1, 2, 3]], dtype)
    r = no_warnings(lambda: qn.rotation_between(bad, [1, 0, 0]))
    assert np.all(np.isnan(r[:3])) and not np.isnan(r[3]).any()
    assert np.all(np.isnan(no_warnings(lambda: qn.rotation_between([1, 0, 0], bad[:3]))))


# --- align: one pair, parallel pairs, an infinite weight ---------------------------------


def test_align_one_pair_is_rotation_between(rng: np.random.Generator) -> None:
    """scipy: "if a single vector is given ... the shortest distance rotation"."""
    for _ in range(50):
        r, b = rng.standard_normal(3), rng.standard_normal(3) * 4
        got = qn.align([r], [b])
        # align normalizes the pair first: a few roundings apart, as every other path
        assert reference_angle(got, qn.rotation_between(r, b)) <= K * eps(np.float64)
        scipy, _ = Rotation.align_vectors(unit(r)[None], unit(b)[None])
        assert reference_angle(got, scipy.as_quat()) <= 1e-14
    # exactly antiparallel: the same 180-degree rotation, bit for bit
    np.testing.assert_array_equal(qn.align([[0, 0, 9.81]], [[0, 0, -1.0]]), [0, 1, 0, 0])
    v = np.array([0.3, -2.0, 0.7])
    np.testing.assert_array_equal(qn.align([v], [-3 * v]), qn.rotation_between(v, -v))


def test_align_parallel_pairs(rng: np.random.Generator) -> None:
    """Pairs along one line in each frame (any lengths, either way along it): the
    rotation about that line is free, and the smallest one is taken."""
    r, b = unit(rng.standard_normal(3)), unit(rng.standard_normal(3))
    v_ref = np.array([r, -2 * r, 0.5 * r])
    v_body = np.array([3 * b, -b, 7 * b])
    got = qn.align(v_ref, v_body, [1.0, 2.0, 0.5])
    assert reference_angle(got, qn.rotation_between(r, b)) <= 1e-15
    # inconsistent along the line: the heavier direction wins
    got = qn.align([r, -r], [b, b], [1.0, 3.0])
    assert reference_angle(got, qn.rotation_between(-r, b)) <= 1e-15


def test_align_infinite_weight_matches_scipy(random_quats: Callable, rng: np.random.Generator):
    """One infinite weight: the primary pair exactly, the others fitted about it."""
    v_ref = np.stack([GRAVITY_NED, MAGNETIC_NED, [1.0, -2.0, 0.3]])
    for q in random_quats(40):
        v_body = (reference_dcm(q) @ unit(v_ref).T).T + rng.normal(0, 0.02, (3, 3))
        v_body *= rng.uniform(0.5, 20, (3, 1))
        for weights in ([np.inf, 1.0, 1.0], [0.5, np.inf, 2.0], [1.0, 0.2, np.inf]):
            got = qn.align(v_ref, v_body, weights)
            primary = int(np.argmax(weights))
            r, _ = Rotation.align_vectors(unit(v_ref), unit(v_body), weights=weights)
            assert reference_angle(got, r.as_quat()) <= 1e-12
            matched = qn.to_body(got, unit(v_ref[primary]))
            assert np.max(np.abs(matched - unit(v_body[primary]))) <= K * eps(np.float64)
            assert got[3] >= 0 and abs(np.linalg.norm(got) - 1) <= 4 * eps(np.float64)


def test_align_infinite_weight_alone_or_with_parallel_others() -> None:
    """The others leave the rotation about the primary free: the smallest rotation."""
    r, b = np.array([0.0, 0, 9.81]), np.array([0.3, -0.4, 2.0])
    want = qn.rotation_between(r, b)
    np.testing.assert_array_equal(qn.align([r], [b], [np.inf]), want)
    np.testing.assert_array_equal(qn.align([r, 2 * r], [b, b], [np.inf, 5.0]), want)
    np.testing.assert_array_equal(qn.align([r, r], [b, -b], [np.inf, 0.0]), want)
    scipy, _ = Rotation.align_vectors(unit(r)[None], unit(b)[None], weights=[np.inf])
    assert reference_angle(want, scipy.as_quat()) <= 1e-15


@pytest.mark.parametrize("dtype", DTYPES)
def test_align_infinite_weight_batch_and_dtype(
    dtype: type, random_quats: Callable, rng: np.random.Generator
) -> None:
    q = random_quats(30)
    v_ref = np.stack([GRAVITY_NED, MAGNETIC_NED])
    v_body = np.einsum("kij,nj->kni", reference_dcm(q), v_ref) + rng.normal(0, 0.01, (30, 2, 3))
    weights = np.tile([np.inf, 1.0], (30, 1))
    weights[::3] = [1.0, np.inf]  # the primary differs from problem to problem
    got = qn.align(v_ref.astype(dtype), v_body.astype(dtype), weights)
    assert got.shape == (30, 4) and got.dtype == dtype
    for k in (0, 1, 29):
        np.testing.assert_array_equal(
            got[k], qn.align(v_ref.astype(dtype), v_body[k].astype(dtype), weights[k])
        )
    primary = np.where(weights[:, :1] == np.inf, v_ref[0], v_ref[1])
    body = np.where(weights[:, :1] == np.inf, v_body[:, 0], v_body[:, 1])
    err = np.abs(qn.to_body(f64(got), unit(primary)) - unit(body))
    assert np.max(err) <= K * eps(dtype)


def test_align_two_infinite_weights_is_nan() -> None:
    got = no_warnings(lambda: qn.align([[0, 0, 1.0], [1.0, 0, 0]], [[0, 1.0, 0]] * 2, [np.inf] * 2))
    assert np.all(np.isnan(got))


# --- power -------------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", DTYPES)
def test_power_reference(dtype: type) -> None:
    """Against mpmath: tiny angles (down to 1e-300) to relative precision, 180 degrees and
    w < 0 on the shorter arc with the canonical axis, scaled inputs."""
    t = select(load("align_power"), dtype)
    got = qn.power(t.inputs[:, :4].astype(dtype), t.inputs[:, 4].astype(dtype))
    assert got.dtype == dtype
    err = np.max(np.abs(f64(got) - t.outputs), axis=1)
    assert np.max(err) <= K * eps(dtype), t.labels[np.argmax(err)]
    # near the identity the vector part keeps its relative precision
    tiny = np.char.find(t.labels, "tiny") >= 0
    ev, _ = quat_errors(got[tiny], t.outputs[tiny])
    assert np.max(ev) <= K * eps(dtype), t.labels[tiny][np.argmax(ev)]


@pytest.mark.parametrize("dtype", DTYPES)
def test_power_identities(dtype: type, random_quats: Callable) -> None:
    q = random_quats(300, dtype) * dtype(1.7)
    q[::2] *= -1  # the sign does not matter
    tol = K * eps(dtype)
    np.testing.assert_array_equal(qn.power(q, 0), np.broadcast_to(IDENTITY, q.shape))
    canonical = qn.normalize(q, canonical=True)
    np.testing.assert_allclose(qn.power(q, 1), canonical, rtol=0, atol=tol)
    np.testing.assert_allclose(qn.power(q, -1), qn.conjugate(canonical), rtol=0, atol=tol)
    half = qn.power(q, 0.5)
    assert np.max(reference_angle(qn.multiply(half, half), q)) <= 2 * tol
    third = qn.power(q, 1 / 3)
    assert np.max(reference_angle(qn.multiply(third, qn.multiply(third, third)), q)) <= 3 * tol
    s, t = dtype(0.3), dtype(-1.4)
    both = qn.multiply(qn.power(q, s), qn.power(q, t))
    assert np.max(reference_angle(both, qn.power(q, s + t))) <= 4 * tol
    np.testing.assert_array_equal(qn.power(-q, 0.3), qn.power(q, 0.3))
    # slerp from the identity, bit for bit (w != 0 here)
    np.testing.assert_array_equal(qn.power(q, 0.3), qn.slerp(IDENTITY.astype(dtype), q, 0.3))
    np.testing.assert_array_equal(qn.power(q, 2.5), qn.slerp(IDENTITY.astype(dtype), q, 2.5))


def test_power_is_scipys_power(random_quats: Callable, rng: np.random.Generator) -> None:
    """scipy's Rotation ** t: t times the rotation vector of angle in [0, pi]."""
    q = random_quats(200)
    t = rng.uniform(-3, 3, 200)
    got = qn.power(q, t)
    for k in range(200):
        want = (Rotation.from_quat(q[k]) ** t[k]).as_quat()
        assert reference_angle(got[k], want) <= 1e-14


def test_power_at_180_degrees_and_tiny_angles() -> None:
    h = np.sqrt(0.5)
    for q in ([1.0, 0, 0, 0], [-1.0, 0, 0, 0], [-1.0, 0, 0, -0.0]):
        np.testing.assert_allclose(qn.power(q, 0.5), [h, 0, 0, h], rtol=0, atol=2e-16)
    got = qn.power([3e-200, 0, 0, -1], 0.5)  # w < 0: the short way, -3e-200 rad
    assert got[0] == -1.5e-200 and got[3] == 1
    got = qn.power(np.array([1e-30, 0, 0, 1], np.float32), np.float32(4))
    assert got.dtype == np.float32 and abs(got[0] / np.float32(4e-30) - 1) <= 2 * eps(np.float32)


@pytest.mark.parametrize("dtype", DTYPES)
def test_power_contract(dtype: type, random_quats: Callable) -> None:
    q = random_quats(5, dtype)
    t = np.array([[0.25], [0.5], [2.0]], dtype)
    got = qn.power(q, t)
    assert got.shape == (3, 5, 4) and got.dtype == dtype
    np.testing.assert_array_equal(got[1, 2], qn.power(q[2], t[1, 0]))
    out = np.full((3, 5, 4), np.nan, dtype)
    assert qn.power(q, t, out=out) is out
    np.testing.assert_array_equal(out, got)
    bad = np.array([[0, 0, 0, 0], [np.nan, 0, 0, 1], [0, np.inf, 0, 1]], dtype)
    assert np.all(np.isnan(no_warnings(lambda: qn.power(bad, 0.5))))
    r = no_warnings(lambda: qn.power(q[0], np.array([np.nan, np.inf, 0.5], dtype)))
    assert np.all(np.isnan(r[:2])) and not np.isnan(r[2]).any()
