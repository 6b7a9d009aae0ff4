"""The Jacobians of quatnav._jacobians against mpmath and against their identities.

The references (tests/reference/data/jacobians_<function>.txt, written by
tests/reference/generate_jacobians.py) are mpmath's numerical derivatives at 50 digits
of the reference functions. Errors are normwise: the largest entry error over the
largest entry of the reference Jacobian of that input.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import DTYPES, cast, eps
from test_reference import Table, as_input, load, result, select

import quatnav as qn

# normwise relative error, 16 roundings, up to the singularities (measured: 6e-16 and 3e-7)
TOL = {dtype: 16 * eps(dtype) for dtype in DTYPES}

# name: (function, input sizes, output shapes)
FUNCTIONS = {
    "quat_to_ypr": (qn.quat_to_ypr_jacobian, (4,), [(3, 4)]),
    "ypr_to_quat": (qn.ypr_to_quat_jacobian, (3,), [(4, 3)]),
    "quat_to_dcm": (qn.quat_to_dcm_jacobian, (4,), [(3, 3, 4)]),
    "quat_to_rotvec": (qn.quat_to_rotvec_jacobian, (4,), [(3, 4)]),
    "rotvec_to_quat": (qn.rotvec_to_quat_jacobian, (3,), [(4, 3)]),
    "quat_to_mrp": (qn.quat_to_mrp_jacobian, (4,), [(3, 4)]),
    "mrp_to_quat": (qn.mrp_to_quat_jacobian, (3,), [(4, 3)]),
    "to_body": (qn.to_body_jacobian, (4, 3), [(3, 4), (3, 3)]),
    "to_ref": (qn.to_ref_jacobian, (4, 3), [(3, 4), (3, 3)]),
    "multiply": (qn.multiply_jacobian, (4, 4), [(4, 4), (4, 4)]),
    "quat_rate": (qn.quat_rate_jacobian, (4, 3), [(4, 4), (4, 3)]),
}
SCALE_INVARIANT = ["quat_to_ypr", "quat_to_dcm", "quat_to_rotvec", "quat_to_mrp"]


def call(name: str, x: np.ndarray) -> np.ndarray:
    """The Jacobian of ``name`` on flat inputs, as the reference table's rows:
    (n, nout * nin), two-input functions with the first input's columns first."""
    func, sizes, outs = FUNCTIONS[name]
    args = np.split(x, np.cumsum(sizes)[:-1], axis=-1)
    got = func(*args)
    if len(outs) == 1:
        return got.reshape(len(x), -1)
    nrows = outs[0][0]
    return np.concatenate([g.reshape(len(x), nrows, -1) for g in got], axis=-1).reshape(len(x), -1)


def as_tuple(result: np.ndarray | tuple[np.ndarray, ...]) -> tuple[np.ndarray, ...]:
    return result if isinstance(result, tuple) else (result,)


def normwise_errors(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    return np.max(np.abs(got - want), axis=-1) / np.max(np.abs(want), axis=-1)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", FUNCTIONS)
def test_against_mpmath(name: str, dtype: type) -> None:
    table: Table = select(load(f"jacobians_{name}"), dtype)
    got = result(call(name, as_input(table.inputs, dtype)), dtype)
    undefined = np.isnan(table.outputs).all(axis=-1)
    assert np.isnan(got[undefined]).all(), f"{table.labels[undefined]}: no derivative, not NaN"
    err = normwise_errors(got[~undefined], table.outputs[~undefined])
    worst = np.argsort(-err)[:4]
    labels = table.labels[~undefined][worst]
    assert err.max() <= TOL[dtype], f"worst {dict(zip(labels, err[worst], strict=True))}"


def test_reference_tables_cover_the_singularities() -> None:
    """Near the singularities as far as the derivative is defined, and NaN at them."""
    labels = {n: set(load(f"jacobians_{n}").labels) for n in FUNCTIONS}
    for group in ("nearlock_pos_1e-12", "lock_pos_ulp", "lock_pos_smallulp", "near180_x_pos"):
        assert any(lb.startswith(group) for lb in labels["quat_to_ypr"]), group
    assert any(lb.startswith("tiny_") for lb in labels["quat_to_rotvec"])
    assert any(lb.startswith("rot180") for lb in labels["quat_to_mrp"])
    for name in ("quat_to_ypr", "quat_to_rotvec", "quat_to_mrp"):
        assert np.isnan(load(f"jacobians_{name}").outputs).all(axis=-1).any(), name


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", SCALE_INVARIANT)
def test_scale_invariant_functions_have_j_q_zero(name: str, dtype: type) -> None:
    rng = np.random.default_rng(7)
    q = cast(rng.normal(size=(50, 4)) * rng.uniform(0.1, 10, size=(50, 1)), dtype)
    func = FUNCTIONS[name][0]
    J = func(q)
    assert J.dtype == dtype
    jq = np.einsum("n...k,nk->n...", J, q).reshape(len(q), -1)
    scale = np.abs(J).reshape(len(q), -1).max(axis=-1) * np.abs(q).max(axis=-1)
    assert (np.abs(jq).max(axis=-1) <= 16 * eps(dtype) * scale).all()
    # J(s q) == J(q) / s, through the core's power-of-two rescaling too
    for s in (2.0**-70, 2.0**60):
        np.testing.assert_allclose(func(q * dtype(s)) * dtype(s), J, rtol=0, atol=0)


def test_rotate_is_the_dcm_jacobian_applied() -> None:
    rng = np.random.default_rng(3)
    q, v = rng.normal(size=(20, 4)), rng.normal(size=(20, 3)) * 5
    D, C = qn.quat_to_dcm_jacobian(q), qn.quat_to_dcm(q)
    jq, jv = qn.to_body_jacobian(q, v)
    np.testing.assert_allclose(jq, np.einsum("nijk,nj->nik", D, v), rtol=0, atol=1e-14 * 5)
    np.testing.assert_array_equal(jv, C)
    jq, jv = qn.to_ref_jacobian(q, v)
    np.testing.assert_allclose(jq, np.einsum("njik,nj->nik", D, v), rtol=0, atol=1e-14 * 5)
    np.testing.assert_array_equal(jv, np.swapaxes(C, -1, -2))
    # the linear part: to_body(q, v) == J_v v
    np.testing.assert_allclose(qn.to_body(q, v), (jv.swapaxes(-1, -2) @ v[..., None])[..., 0])


def test_multiply_jacobians_are_the_product_matrices() -> None:
    rng = np.random.default_rng(4)
    p, q = rng.normal(size=(20, 4)), rng.normal(size=(20, 4))
    jp, jq = qn.multiply_jacobian(p, q)
    r = qn.multiply(p, q)
    np.testing.assert_allclose((jp @ p[..., None])[..., 0], r, rtol=0, atol=1e-14)
    np.testing.assert_allclose((jq @ q[..., None])[..., 0], r, rtol=0, atol=1e-14)
    for k, e in enumerate(np.eye(4)):  # the columns: multiply(e_k, q), multiply(p, e_k)
        np.testing.assert_array_equal(jp[..., k], qn.multiply(e, q))
        np.testing.assert_array_equal(jq[..., k], qn.multiply(p, e))


def test_quat_rate_jacobians_are_an002() -> None:
    rng = np.random.default_rng(5)
    q, w = rng.normal(size=(20, 4)), rng.normal(size=(20, 3))
    jq, jw = qn.quat_rate_jacobian(q, w)
    x, y, z, s = np.moveaxis(q, -1, 0)
    # AN002 §5: qdot = 1/2 M(q) [0, omega], M's last three columns are Xi(q)
    m = np.stack(
        [
            np.stack([s, -z, y], -1),
            np.stack([z, s, -x], -1),
            np.stack([-y, x, s], -1),
            np.stack([-x, -y, -z], -1),
        ],
        -2,
    )
    np.testing.assert_array_equal(jw, m / 2)
    qdot = qn.quat_rate(q, w)
    np.testing.assert_allclose((jq @ q[..., None])[..., 0], qdot, rtol=0, atol=1e-14)
    np.testing.assert_allclose((jw @ w[..., None])[..., 0], qdot, rtol=0, atol=1e-14)


def test_singularities() -> None:
    nan = np.full((3, 4), np.nan)
    # exact gimbal lock, 180 degrees of either sign of w
    np.testing.assert_array_equal(qn.quat_to_ypr_jacobian([0.5, 0.5, -0.5, 0.5]), nan)
    for q in ([0.6, 0.0, -0.8, 0.0], [0.6, 0.0, -0.8, -0.0]):
        np.testing.assert_array_equal(qn.quat_to_rotvec_jacobian(q), nan)
        np.testing.assert_array_equal(qn.quat_to_mrp_jacobian(q), nan)
    # the exact limits
    lim = qn.quat_to_rotvec_jacobian([[0, 0, 0, 2.0], [0, 0, 0, -0.5]])
    np.testing.assert_array_equal(lim[0], np.hstack([np.eye(3), np.zeros((3, 1))]))
    np.testing.assert_array_equal(lim[1], np.hstack([-4 * np.eye(3), np.zeros((3, 1))]))
    np.testing.assert_array_equal(qn.rotvec_to_quat_jacobian([0, 0, 0]), np.eye(4, 3) / 2)
    np.testing.assert_array_equal(qn.mrp_to_quat_jacobian([0, 1e200, 0]), np.zeros((4, 3)))
    # continuous up to the limit and across the switch to the series (|r| = 0.2 and
    # tan(|r|/2) = 0.1), where the closed forms would cancel
    e = np.array([1.0, -2.0, 2.0]) / 3
    for angle in (1e-300, 1e-8, 0.2, 2 * np.arctan(0.1)):
        below, above = angle * (1 - 1e-9) * e, angle * (1 + 1e-9) * e
        np.testing.assert_allclose(
            qn.rotvec_to_quat_jacobian(below), qn.rotvec_to_quat_jacobian(above), rtol=1e-8
        )
        np.testing.assert_allclose(
            qn.quat_to_rotvec_jacobian(qn.rotvec_to_quat(below)),
            qn.quat_to_rotvec_jacobian(qn.rotvec_to_quat(above)),
            rtol=1e-8,
            atol=1e-15,
        )


@pytest.mark.parametrize("name", FUNCTIONS)
def test_nan_input_gives_nan_everywhere(name: str) -> None:
    _, sizes, _ = FUNCTIONS[name]
    x = np.tile([0.1, -0.2, 0.3, 0.9, 0.4, 0.5, -0.6, 0.7], (sum(sizes), 1))[:, : sum(sizes)]
    x[np.arange(sum(sizes)), np.arange(sum(sizes))] = np.nan
    got = call(name, x)
    assert np.isnan(got).all()


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", FUNCTIONS)
def test_shapes_dtype_and_out(name: str, dtype: type) -> None:
    func, sizes, outs = FUNCTIONS[name]
    rng = np.random.default_rng(6)
    args = [cast(rng.normal(size=(2, 5, n)), dtype) for n in sizes]
    args[1:] = [a[0] for a in args[1:]]  # a second input broadcast over the first axis
    got = as_tuple(func(*args))
    for g, shape in zip(got, outs, strict=True):
        assert g.shape == (2, 5, *shape) and g.dtype == dtype
    bufs = tuple(np.empty((2, 5, *shape), dtype) for shape in outs)
    ret = as_tuple(func(*args, out=bufs if len(outs) > 1 else bufs[0]))
    for r, b, g in zip(ret, bufs, got, strict=True):
        assert r is b
        np.testing.assert_array_equal(b, g)
    # a strided input gives the same as a contiguous one, and one element as the batch
    strided = [np.repeat(a, 2, axis=-1)[..., ::2] for a in args]
    for g, s in zip(got, as_tuple(func(*strided)), strict=True):
        np.testing.assert_array_equal(g, s)
    single = as_tuple(func(*[a[0, 0] if a.ndim == 3 else a[0] for a in args]))
    for g, s in zip(got, single, strict=True):
        np.testing.assert_array_equal(g[0, 0], s)
