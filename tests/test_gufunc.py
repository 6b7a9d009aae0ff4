"""The numpy generalized-ufunc contract of every gufunc-backed function.

Broadcasting, out=, memory layouts, dtypes, shape errors, degrees, invalid
rows (NaN out, no warning, neighbours untouched), large batches, and the batch
loops' promise that every element is the function of its own input alone (the
same bits for any number of threads, layout, offset or length). Values are
checked for consistency with the plain contiguous float64 call; their accuracy
is the business of the module's own test file and of test_reference.py.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import quatnav as qn
from quatnav import _api, _ext

CORE = {
    "quat": (4,),
    "ypr": (3,),
    "dcm": (3, 3),
    "axis": (3,),
    "angle": (),
    "omega": (3,),
    "vec": (3,),
    "scalar": (),
}


@dataclass(frozen=True)
class Spec:
    func: Callable[..., Any]
    inputs: tuple[str, ...]
    outputs: tuple[tuple[int, ...], ...]
    kwargs: tuple[tuple[str, Any], ...] = ()

    def __call__(self, *args: Any, **kw: Any) -> Any:
        return self.func(*args, **dict(self.kwargs), **kw)


SPECS = {
    "quat_to_ypr": Spec(qn.quat_to_ypr, ("quat",), ((3,),)),
    "quat_to_ypr_deg": Spec(qn.quat_to_ypr, ("quat",), ((3,),), (("degrees", True),)),
    "ypr_to_quat": Spec(qn.ypr_to_quat, ("ypr",), ((4,),)),
    "quat_to_dcm": Spec(qn.quat_to_dcm, ("quat",), ((3, 3),)),
    "dcm_to_quat": Spec(qn.dcm_to_quat, ("dcm",), ((4,),)),
    "dcm_to_quat_ortho": Spec(qn.dcm_to_quat, ("dcm",), ((4,),), (("orthonormalize", True),)),
    "ypr_to_dcm": Spec(qn.ypr_to_dcm, ("ypr",), ((3, 3),)),
    "dcm_to_ypr": Spec(qn.dcm_to_ypr, ("dcm",), ((3,),)),
    "dcm_to_ypr_deg": Spec(qn.dcm_to_ypr, ("dcm",), ((3,),), (("degrees", True),)),
    "quat_to_axis_angle": Spec(qn.quat_to_axis_angle, ("quat",), ((3,), ())),
    "axis_angle_to_quat": Spec(qn.axis_angle_to_quat, ("axis", "angle"), ((4,),)),
    "quat_rate": Spec(qn.quat_rate, ("quat", "omega"), ((4,),)),
    "multiply": Spec(qn.multiply, ("quat", "quat"), ((4,),)),
    "conjugate": Spec(qn.conjugate, ("quat",), ((4,),)),
    "normalize": Spec(qn.normalize, ("quat",), ((4,),)),
    "normalize_canonical": Spec(qn.normalize, ("quat",), ((4,),), (("canonical", True),)),
    "to_body": Spec(qn.to_body, ("quat", "vec"), ((3,),)),
    "to_ref": Spec(qn.to_ref, ("quat", "vec"), ((3,),)),
    "rotvec_to_quat": Spec(qn.rotvec_to_quat, ("vec",), ((4,),)),
    "quat_to_rotvec": Spec(qn.quat_to_rotvec, ("quat",), ((3,),)),
    "angle_between": Spec(qn.angle_between, ("quat", "quat"), ((),)),
    "slerp": Spec(qn.slerp, ("quat", "quat", "scalar"), ((4,),)),
    "power": Spec(qn.power, ("quat", "scalar"), ((4,),)),
}
# the functions whose every input kind has invalid values in BAD (a zero vector, for
# one, is a valid input of to_body)
INVALID_NAMES = [
    "quat_to_ypr",
    "quat_to_ypr_deg",
    "ypr_to_quat",
    "quat_to_dcm",
    "dcm_to_quat",
    "dcm_to_quat_ortho",
    "ypr_to_dcm",
    "dcm_to_ypr",
    "dcm_to_ypr_deg",
    "quat_to_axis_angle",
    "axis_angle_to_quat",
    "quat_rate",
]
NAMES = list(SPECS)
LEADS = [(), (5,), (2, 3, 4)]
DTYPES = [np.float64, np.float32]


def make_arg(kind: str, rng: np.random.Generator, lead: tuple[int, ...]) -> np.ndarray:
    n = int(np.prod(lead))
    if kind == "quat":
        q = rng.standard_normal((n, 4))
        arr = q / np.linalg.norm(q, axis=1, keepdims=True) * rng.uniform(0.5, 2, (n, 1))
    elif kind == "dcm":
        arr = Rotation.from_quat(rng.standard_normal((n, 4))).as_matrix().transpose(0, 2, 1)
    elif kind == "angle":
        arr = rng.uniform(-4, 4, n)
    elif kind == "scalar":
        arr = rng.uniform(-0.5, 1.5, n)
    elif kind == "vec":
        arr = rng.uniform(-2, 2, (n, 3))
    else:
        arr = rng.uniform(-3, 3, (n, 3))
    return arr.reshape(lead + CORE[kind])


def make_args(spec: Spec, rng: np.random.Generator, lead: tuple[int, ...]) -> list[np.ndarray]:
    return [make_arg(kind, rng, lead) for kind in spec.inputs]


def as_tuple(result: Any) -> tuple[np.ndarray, ...]:
    return result if isinstance(result, tuple) else (result,)


def assert_same(got: Any, expected: Any) -> None:
    for g, e in zip(as_tuple(got), as_tuple(expected), strict=True):
        np.testing.assert_array_equal(g, e)


@pytest.mark.parametrize("lead", LEADS, ids=str)
@pytest.mark.parametrize("name", NAMES)
def test_broadcast_leading_axes(name: str, lead: tuple[int, ...], rng: np.random.Generator) -> None:
    spec = SPECS[name]
    args = make_args(spec, rng, lead)
    got = as_tuple(spec(*args))
    for g, core in zip(got, spec.outputs, strict=True):
        assert isinstance(g, np.ndarray) or core == ()
        assert np.shape(g) == lead + core
    # Each element is the function of its own row alone.
    for idx in np.ndindex(*lead):
        row = as_tuple(spec(*(a[idx] for a in args)))
        for g, r in zip(got, row, strict=True):
            np.testing.assert_array_equal(np.asarray(g)[idx], r)


def test_broadcast_between_arguments(rng: np.random.Generator) -> None:
    axis = make_arg("axis", rng, ())
    angles = make_arg("angle", rng, (7,))
    q = qn.axis_angle_to_quat(axis, angles)
    assert q.shape == (7, 4)
    for i in range(7):
        np.testing.assert_array_equal(q[i], qn.axis_angle_to_quat(axis, angles[i]))
    axes = make_arg("axis", rng, (2, 1))
    assert qn.axis_angle_to_quat(axes, angles).shape == (2, 7, 4)
    assert qn.axis_angle_to_quat(axes, 0.5).shape == (2, 1, 4)

    quats = make_arg("quat", rng, (5, 1))
    omegas = make_arg("omega", rng, (3,))
    rate = qn.quat_rate(quats, omegas)
    assert rate.shape == (5, 3, 4)
    np.testing.assert_array_equal(rate[4, 2], qn.quat_rate(quats[4, 0], omegas[2]))
    assert qn.quat_rate(quats[0, 0], omegas).shape == (3, 4)

    p = make_arg("quat", rng, (4, 1))
    q = make_arg("quat", rng, (3,))
    assert qn.multiply(p, q).shape == (4, 3, 4)
    np.testing.assert_array_equal(qn.multiply(p, q)[2, 1], qn.multiply(p[2, 0], q[1]))
    assert qn.to_body(q, make_arg("vec", rng, (4, 1))).shape == (4, 3, 3)
    assert qn.angle_between(p, q).shape == (4, 3)
    assert qn.slerp(p, q, 0.5).shape == (4, 3, 4)


def empty_outputs(spec: Spec, lead: tuple[int, ...], dtype: type, strided: bool) -> tuple:
    """Output arrays filled with garbage; optionally every-other-element views."""
    outs = []
    for core in spec.outputs:
        shape = lead + core
        if strided:
            outs.append(np.full((*shape[:-1], 2 * shape[-1]), 7.0, dtype)[..., ::2])
        else:
            outs.append(np.full(shape, 7.0, dtype))
    return tuple(outs)


@pytest.mark.parametrize("strided", [False, True], ids=["contiguous", "strided"])
@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", NAMES)
def test_out(name: str, dtype: type, strided: bool, rng: np.random.Generator) -> None:
    spec = SPECS[name]
    lead = (6,)
    args = [a.astype(dtype) for a in make_args(spec, rng, lead)]
    kept = [a.copy() for a in args]
    expected = spec(*args)
    outs = empty_outputs(spec, lead, dtype, strided)
    if strided:
        assert not outs[0].flags.c_contiguous
    result = spec(*args, out=outs if len(outs) > 1 else outs[0])
    for r, o in zip(as_tuple(result), outs, strict=True):
        assert r is o, "the returned object must be the out array itself"
    assert_same(outs if len(outs) > 1 else outs[0], expected)
    for a, k in zip(args, kept, strict=True):
        np.testing.assert_array_equal(a, k, err_msg="input was modified")


def test_out_transposed_dcm(rng: np.random.Generator) -> None:
    q = make_arg("quat", rng, (8,))
    out = np.empty((8, 3, 3)).transpose(0, 2, 1)  # Fortran-ordered core block
    assert qn.quat_to_dcm(q, out=out) is out
    np.testing.assert_array_equal(out, qn.quat_to_dcm(q))


def layout_view(x: np.ndarray, layout: str) -> np.ndarray:
    """The same values as x in an odd memory layout ("reversed" reverses the rows)."""
    if layout == "strided":
        return np.repeat(x, 2, axis=0)[::2]
    if layout == "fortran":
        return np.asfortranarray(x)
    return x[::-1]


@pytest.mark.parametrize("layout", ["strided", "fortran", "reversed", "core reversed"])
@pytest.mark.parametrize("name", NAMES)
def test_noncontiguous_inputs(name: str, layout: str, rng: np.random.Generator) -> None:
    spec = SPECS[name]
    args = make_args(spec, rng, (9,))
    if layout == "core reversed":
        # Negative strides inside the core dimensions: compare with a contiguous copy.
        views = [a[..., ::-1] if a.ndim > 1 else a for a in args]
        assert_same(spec(*views), spec(*(np.ascontiguousarray(v) for v in views)))
        return
    views = [layout_view(a, layout) for a in args]
    if layout == "strided":
        assert not views[0].flags.c_contiguous
    got = as_tuple(spec(*views))
    if layout == "reversed":
        got = tuple(g[::-1] for g in got)
    assert_same(got, spec(*args))


def test_transposed_dcm_input(rng: np.random.Generator) -> None:
    C = make_arg("dcm", rng, (9,))
    view = np.ascontiguousarray(C.transpose(0, 2, 1)).transpose(0, 2, 1)
    assert not view.flags.c_contiguous
    np.testing.assert_array_equal(qn.dcm_to_quat(view), qn.dcm_to_quat(C))
    np.testing.assert_array_equal(qn.dcm_to_ypr(view), qn.dcm_to_ypr(C))


def unaligned_copy(x: np.ndarray) -> np.ndarray:
    buf = np.zeros(x.nbytes + 1, np.uint8)[1:]
    y = buf.view(x.dtype).reshape(x.shape)
    y[...] = x
    return y


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", NAMES)
def test_unaligned_and_big_endian_inputs(name: str, dtype: type, rng: np.random.Generator) -> None:
    spec = SPECS[name]
    args = [a.astype(dtype) for a in make_args(spec, rng, (7,))]
    expected = spec(*args)
    unaligned = [unaligned_copy(a) for a in args]
    assert not unaligned[0].flags.aligned
    assert_same(spec(*unaligned), expected)
    swapped = [a.astype(np.dtype(dtype).newbyteorder(">")) for a in args]
    got = spec(*swapped)
    for g in as_tuple(got):
        assert np.asarray(g).dtype == np.dtype(dtype), "result in native byte order"
    assert_same(got, expected)


# Integer-valued but valid inputs (non-unit quaternions, exact rotation matrices).
INT_ARGS = {
    "quat": [[1, 2, 3, 4], [0, 0, 0, 1], [-1, 0, 2, 0], [3, -1, 1, -2]],
    "ypr": [[1, 0, -2], [3, 1, 1], [0, 0, 0], [-3, -1, 2]],
    "dcm": [
        np.eye(3),
        [[0, 1, 0], [-1, 0, 0], [0, 0, 1]],
        [[1, 0, 0], [0, 0, 1], [0, -1, 0]],
        [[0, 0, -1], [0, 1, 0], [1, 0, 0]],
    ],
    "axis": [[0, 0, 1], [1, 2, 3], [-4, 0, 1], [0, 5, 0]],
    "angle": [0, 1, 2, 3],
    "omega": [[1, 2, 3], [0, 0, 0], [-1, 0, 4], [2, 2, -2]],
    "vec": [[1, 2, 3], [0, 0, 0], [-1, 0, 4], [2, 2, -2]],
    "scalar": [0, 1, 2, 3],
}


@pytest.mark.parametrize(
    ("in_dtype", "out_dtype"),
    [
        (np.float32, np.float32),
        (np.float64, np.float64),
        (np.int64, np.float64),
        (np.int32, np.float64),
    ],
)
@pytest.mark.parametrize("name", NAMES)
def test_dtype(name: str, in_dtype: type, out_dtype: type) -> None:
    spec = SPECS[name]
    typed = [np.asarray(INT_ARGS[kind]).astype(in_dtype) for kind in spec.inputs]
    got = as_tuple(spec(*typed))
    for g in got:
        assert np.asarray(g).dtype == out_dtype
    assert np.all(np.isfinite(np.concatenate([np.ravel(g) for g in got])))
    if out_dtype == np.float64:
        assert_same(got, spec(*(a.astype(np.float64) for a in typed)))


@pytest.mark.skipif(np.lib.NumpyVersion(np.__version__) < "2.0.0", reason="NEP 50 is numpy 2")
def test_python_scalars_and_lists() -> None:
    assert qn.quat_to_ypr([0, 0, 0, 1]).dtype == np.float64
    q32 = qn.axis_angle_to_quat(np.array([0, 0, 1], np.float32), 0.5)
    assert q32.dtype == np.float32, "a Python float does not promote float32 (NEP 50)"
    rate = qn.quat_rate(np.array([0, 0, 0, 1], np.float32), np.array([1, 2, 3], np.float64))
    assert rate.dtype == np.float64


@pytest.mark.parametrize(
    ("func", "args"),
    [
        (qn.quat_to_ypr, [np.zeros((5, 3))]),
        (qn.quat_to_ypr, [np.zeros(3)]),
        (qn.quat_to_ypr, [1.0]),
        (qn.quat_to_dcm, [np.zeros((2, 5))]),
        (qn.quat_to_axis_angle, [np.zeros(3)]),
        (qn.ypr_to_quat, [np.zeros(4)]),
        (qn.ypr_to_dcm, [np.zeros((2, 2))]),
        (qn.dcm_to_quat, [np.zeros((3, 4))]),
        (qn.dcm_to_quat, [np.zeros(9)]),
        (qn.dcm_to_ypr, [np.zeros((4, 4))]),
        (qn.axis_angle_to_quat, [np.zeros(4), 1.0]),
        (qn.axis_angle_to_quat, [np.zeros((5, 3)), np.zeros(6)]),
        (qn.quat_rate, [np.zeros(4), np.zeros(4)]),
        (qn.quat_rate, [np.zeros(3), np.zeros(3)]),
        (qn.quat_rate, [np.zeros((5, 4)), np.zeros((6, 3))]),
    ],
)
def test_wrong_shapes_raise(func: Callable, args: list) -> None:
    with pytest.raises(ValueError):
        func(*args)


def test_wrong_out_shape_raises() -> None:
    q = np.tile([0.0, 0.0, 0.0, 1.0], (5, 1))
    with pytest.raises(ValueError):
        qn.quat_to_ypr(q, out=np.empty((5, 4)))
    with pytest.raises(ValueError):
        qn.quat_to_dcm(q, out=np.empty((4, 3, 3)))


@pytest.mark.parametrize("dtype", DTYPES)
def test_degrees(dtype: type, rng: np.random.Generator) -> None:
    eps = np.finfo(dtype).eps
    q = make_arg("quat", rng, (50,)).astype(dtype)
    C = make_arg("dcm", rng, (50,)).astype(dtype)
    for func, x in ((qn.quat_to_ypr, q), (qn.dcm_to_ypr, C)):
        deg = func(x, degrees=True)
        assert deg.dtype == dtype
        np.testing.assert_allclose(deg, np.degrees(func(x)), rtol=2 * eps, atol=0)
    ypr_deg = rng.uniform(-400, 400, (50, 3)).astype(dtype)
    for func in (qn.ypr_to_quat, qn.ypr_to_dcm):
        deg = func(ypr_deg, degrees=True)
        assert deg.dtype == dtype
        np.testing.assert_allclose(deg, func(np.radians(ypr_deg)), rtol=0, atol=4 * eps)
    np.testing.assert_allclose(
        qn.ypr_to_dcm(np.array([90, 0, 0], dtype), degrees=True) @ [1, 0, 0],
        [0, -1, 0],
        atol=4 * eps,
    )


# Invalid values per input kind: each must turn its whole output row into NaN.
BAD = {
    "quat": [
        [0, 0, 0, 0],
        [np.nan, 0, 0, 1],
        [0, 0, 0, np.inf],
        [-np.inf, 0, 0, 1],
        [np.inf] * 4,
        [np.nan] * 4,
    ],
    "ypr": [[np.nan, 0, 0], [0, np.inf, 0], [0, 0, -np.inf]],
    "axis": [[0, 0, 0], [np.nan, 0, 1], [np.inf, 0, 0]],
    "angle": [np.nan, np.inf, -np.inf],
    "omega": [[np.nan, 0, 0], [0, np.inf, 0]],
    "dcm": [
        np.zeros((3, 3)),  # det 0
        np.diag([1.0, 1.0, -1.0]),  # reflection, det -1
        -np.eye(3),  # det -1
        np.array([[1.0, 0, 0], [0, 1, 0], [0, 1, 0]]),  # singular
        np.where(np.eye(3) > 0, np.nan, 0.0),
        np.array([[1.0, 0, 0], [0, 1, np.inf], [0, 0, 1]]),
    ],
}


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", INVALID_NAMES)
def test_invalid_rows_are_nan_without_warnings(
    name: str, dtype: type, rng: np.random.Generator
) -> None:
    spec = SPECS[name]
    for position, kind in enumerate(spec.inputs):
        bad = np.asarray(BAD[kind], dtype=dtype)
        if name == "quat_rate" and kind == "quat":
            # quat_rate is linear in q: q = 0 is a valid input with rate 0.
            bad = bad[np.any(bad != 0, axis=1)]
        nbad = len(bad)
        args = [a.astype(dtype) for a in make_args(spec, rng, (2 * nbad + 1,))]
        good = [a.copy() for a in args]
        rows = np.arange(1, 2 * nbad, 2)  # bad rows interleaved with good ones
        args[position][rows] = bad
        with warnings.catch_warnings(), np.errstate(all="warn"):
            warnings.simplefilter("error")  # any RuntimeWarning fails the test
            got = as_tuple(spec(*args))
            expected = as_tuple(spec(*good))
        others = np.setdiff1d(np.arange(2 * nbad + 1), rows)
        for g, e in zip(got, expected, strict=True):
            g = np.asarray(g)
            flat = g[rows].reshape(nbad, -1)
            assert np.all(np.isnan(flat)), f"{kind} input {bad[~np.isnan(flat).all(1)]} -> {flat}"
            np.testing.assert_array_equal(g[others], np.asarray(e)[others])


@pytest.mark.parametrize("name", NAMES)
def test_large_batch_matches_row_by_row(name: str, rng: np.random.Generator) -> None:
    spec = SPECS[name]
    n = 1_000_000
    args = make_args(spec, rng, (n,))
    got = as_tuple(spec(*args))
    for i in rng.choice(n, 100, replace=False):
        row = as_tuple(spec(*(a[i] for a in args)))
        for g, r in zip(got, row, strict=True):
            np.testing.assert_array_equal(g[i], r)


def test_single_inputs_return_arrays() -> None:
    q = np.array([0.0, 0.0, 0.0, 1.0])
    ypr = qn.quat_to_ypr(q)
    assert isinstance(ypr, np.ndarray) and ypr.shape == (3,)
    assert qn.quat_to_dcm(q).shape == (3, 3)
    assert qn.dcm_to_quat(np.eye(3)).shape == (4,)
    assert qn.dcm_to_ypr(np.eye(3)).shape == (3,)
    assert qn.ypr_to_quat(np.zeros(3)).shape == (4,)
    assert qn.ypr_to_dcm(np.zeros(3)).shape == (3, 3)
    assert qn.quat_rate(q, np.zeros(3)).shape == (4,)
    assert qn.axis_angle_to_quat([0, 0, 1], 0.0).shape == (4,)
    axis, angle = qn.quat_to_axis_angle(q)
    assert axis.shape == (3,) and np.shape(angle) == ()


@pytest.mark.parametrize("dtype", DTYPES)
def test_euler_sequences_contract(dtype: type, random_quats: Callable[..., np.ndarray]) -> None:
    """Leading shapes, out=, non-contiguous input, dtype kept, invalid rows NaN, no warning."""
    q = random_quats(24, dtype).reshape(2, 3, 4, 4)
    flat = q.reshape(-1, 4)
    for seq in ("XYZ", "zxz"):
        got = qn.quat_to_euler(q, seq)
        assert got.shape == (2, 3, 4, 3) and got.dtype == dtype
        assert np.array_equal(got.reshape(-1, 3), qn.quat_to_euler(flat, seq))
        out = np.empty((2, 3, 4, 3), dtype)
        assert qn.quat_to_euler(q, seq, out=out) is out
        strided = np.asfortranarray(flat)[::2]
        assert np.array_equal(qn.quat_to_euler(strided, seq), qn.quat_to_euler(flat[::2], seq))
        back = qn.euler_to_quat(got, seq)
        assert back.shape == (2, 3, 4, 4) and back.dtype == dtype
    for fn, width in ((qn.quat_to_mrp, 3), (qn.quat_to_gibbs, 3)):
        r = fn(q)
        assert r.shape == (2, 3, 4, width) and r.dtype == dtype
    bad = flat.copy()
    bad[[1, 5, 9]] = [[0, 0, 0, 0], [np.nan, 0, 0, 1], [np.inf, 0, 0, 1]]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for fn in (
            lambda x: qn.quat_to_euler(x, "ZXZ"),
            lambda x: qn.quat_to_euler(x, "xzy"),
            qn.quat_to_mrp,
            qn.quat_to_gibbs,
        ):
            r, ref = fn(bad), fn(flat)
            assert np.all(np.isnan(r[[1, 5, 9]]))
            keep = np.setdiff1d(np.arange(24), [1, 5, 9])
            assert np.array_equal(r[keep], ref[keep])
        for fn in (lambda a: qn.euler_to_quat(a, "YXY"), qn.mrp_to_quat, qn.gibbs_to_quat):
            r = fn(np.array([[0, 0, 0], [np.nan, 0, 0]], dtype))
            assert r.dtype == dtype and np.all(np.isnan(r[1])) and not np.isnan(r[0]).any()


# --- the batch loops (the core's qn_*_n with vector code, split over threads) ------------

N_LARGE = 3 * 65536 + 1001  # above the threshold of three threads, and no whole vector block


def inputs(kind: str, n: int, dtype: type, rng: np.random.Generator) -> np.ndarray:
    if kind == "quat":
        x = rng.standard_normal((n, 4)) * rng.uniform(0.5, 2, (n, 1))
        x[1::97] = 0  # invalid
        x[2::89, 0] = np.nan
        x[3::83] *= 1e30 if dtype is np.float32 else 1e100  # squares overflow: rescaled
        x[4::79] = [0.5, 0.5, -0.5, 0.5]  # exact gimbal lock
    elif kind == "dcm":
        x = qn.quat_to_dcm(inputs("quat", n, np.float64, rng))
        x[5::73, 1] *= -1  # a reflection: invalid
    elif kind == "dcm_lock":  # dcm_to_ypr's exact lock (C00 = C01 = 0) and next to it
        x = inputs("dcm", n, dtype, rng).astype(np.float64)
        x[9::59, 0, :] = [0, 0, -1]
        x[10::53, 0, :2] *= 1e-9
    elif kind == "fraction":  # slerp's t, propagate's dt
        x = rng.uniform(-0.5, 1.5, n)
        x[::7] = 0
        x[1::7] = 1
        x[2::11] = 0.5
        x[3::101] = np.nan
        x[4::103] = np.inf
        x[5::107] = 1e30
    elif kind == "ypr":
        x = rng.uniform(-4, 4, (n, 3))
        x[6::71, 0] = 1e7  # beyond the vector argument reduction
        x[7::67, 2] = np.inf
    elif kind == "rotation":  # quaternions at and next to 180 degrees, w < 0, tiny angles
        x = inputs("quat", n, dtype, rng).astype(np.float64)
        x[9::59, 3] = 0  # exactly 180 degrees
        x[10::53, 3] = -0.0
        x[11::47, 3] *= -1
        x[12::43, :3] *= 1e-20  # a tiny angle, whose vector part is rescaled
        x[13::41, 3] *= 1e-300 if dtype is np.float64 else 1e-35
        x[14::37] = [0, 0, 0, -1]
    elif kind == "rotvec":  # rotation vectors, MRPs (a shadow beyond 1), Gibbs vectors, rates
        x = rng.standard_normal((n, 3)) * 2
        x[8::61] = 0
        x[9::59, 1] = np.inf  # a Gibbs vector at 180 degrees
        x[10::53, 2] = -np.inf
        x[11::47] *= 1e30 if dtype is np.float32 else 1e200  # squares overflow
        x[12::43] *= 1e-30 if dtype is np.float32 else 1e-200
        x[13::41] *= 1e7  # beyond the vector argument reduction
        x[14::37, 0] = np.nan
    elif kind == "angle":  # angles and time steps
        x = rng.uniform(-4, 4, n)
        x[6::71] = 1e7
        x[7::67] = np.inf
        x[8::61] = 0
        x[9::59] = np.nan
    elif kind == "proper":  # the middle angle at and next to proper Euler's locks, 0 and pi
        x = inputs("ypr", n, dtype, rng).astype(np.float64)
        x[11::47, 1] = 0
        x[12::43, 1] = np.pi + 1e-9
    elif kind == "quat_lock":  # at the locks of the sequences below: w = 0 and x = 0 (XYX)
        x = inputs("quat", n, dtype, rng).astype(np.float64)
        x[13::41, [0, 3]] = 0
        x[14::37, [1, 2]] = 0  # y = z = 0
        x[15::31, 0] *= 1e-12
    else:
        x = rng.standard_normal((n, 3))
        x[8::61] = 0
    return x.astype(dtype)


BATCH: dict[str, tuple[Callable[..., np.ndarray], tuple[str, ...]]] = {
    "quat_to_ypr": (qn.quat_to_ypr, ("quat",)),
    "ypr_to_quat": (qn.ypr_to_quat, ("ypr",)),
    "quat_to_dcm": (qn.quat_to_dcm, ("quat",)),
    "dcm_to_quat": (qn.dcm_to_quat, ("dcm",)),
    "multiply": (qn.multiply, ("quat", "quat")),
    "to_body": (qn.to_body, ("quat", "vec")),
    "to_ref": (qn.to_ref, ("quat", "vec")),
    "normalize": (qn.normalize, ("quat",)),
    "conjugate": (qn.conjugate, ("quat",)),
    "axis_angle_to_quat": (qn.axis_angle_to_quat, ("rotvec", "angle")),
    "quat_to_axis_angle": (qn.quat_to_axis_angle, ("rotation",)),
    "rotvec_to_quat": (qn.rotvec_to_quat, ("rotvec",)),
    "quat_to_rotvec": (qn.quat_to_rotvec, ("rotation",)),
    "quat_to_mrp": (qn.quat_to_mrp, ("rotation",)),
    "mrp_to_quat": (qn.mrp_to_quat, ("rotvec",)),
    "quat_to_gibbs": (qn.quat_to_gibbs, ("rotation",)),
    "gibbs_to_quat": (qn.gibbs_to_quat, ("rotvec",)),
    "propagate": (qn.propagate, ("rotation", "rotvec", "angle")),
    "ypr_to_dcm": (qn.ypr_to_dcm, ("ypr",)),
    "dcm_to_ypr": (qn.dcm_to_ypr, ("dcm_lock",)),
    # a few of the 24 sequences (the C test checks them all): Tait-Bryan and proper Euler,
    # intrinsic and extrinsic
    **{
        f"quat_to_euler_{seq}": (_ext.quat_to_euler[seq], ("quat_lock",))
        for seq in ("XYZ", "zyx", "XYX", "zxz", "YZX")
    },
    **{
        f"euler_to_quat_{seq}": (_ext.euler_to_quat[seq], (kind,))
        for seq, kind in (("XYZ", "ypr"), ("zyx", "ypr"), ("XYX", "proper"), ("zxz", "proper"))
    },
    "normalize_canonical": (lambda q, **kw: qn.normalize(q, canonical=True, **kw), ("quat",)),
    "quat_rate": (qn.quat_rate, ("quat", "vec")),
    "body_rate": (qn.body_rate, ("quat", "quat")),
    "propagate_rk4": (
        lambda q, w, dt, **kw: qn.propagate(q, w, dt, method="rk4", **kw),
        ("quat", "vec", "fraction"),
    ),
    "angle_between": (qn.angle_between, ("quat", "quat")),
    "slerp": (qn.slerp, ("quat", "quat", "fraction")),
}


def assert_bitwise(got: Any, expected: Any) -> None:
    """The same bytes, output by output (quat_to_axis_angle has two)."""
    for g, e in zip(as_tuple(got), as_tuple(expected), strict=True):
        assert g.dtype == e.dtype and g.shape == e.shape
        assert g.tobytes() == e.tobytes()


def each_output(result: Any, f: Callable[[np.ndarray], np.ndarray]) -> Any:
    out = tuple(f(r) for r in as_tuple(result))
    return out if isinstance(result, tuple) else out[0]


def take(result: Any, index: Any) -> Any:
    return each_output(result, lambda r: r[index])


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", BATCH)
def test_threads_give_the_same_bits(
    name: str, dtype: type, rng: np.random.Generator, threads: Callable[[int], None]
) -> None:
    func, kinds = BATCH[name]
    args = [inputs(k, N_LARGE, dtype, rng) for k in kinds]
    threads(1)
    one = func(*args)
    for n in (2, 3, 5):
        threads(n)
        assert_bitwise(func(*args), one)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", BATCH)
def test_layouts_give_the_same_bits(
    name: str, dtype: type, rng: np.random.Generator, threads: Callable[[int], None]
) -> None:
    """Strided, reversed and broadcast operands (through the loop's buffer) against packed."""
    func, kinds = BATCH[name]
    threads(2)
    args = [inputs(k, N_LARGE, dtype, rng) for k in kinds]
    packed = func(*args)
    strided = [np.repeat(a, 2, axis=0)[::2] for a in args]
    assert not strided[0].flags.c_contiguous
    assert_bitwise(func(*strided), packed)
    assert_bitwise(take(func(*(a[::-1] for a in args)), slice(None, None, -1)), packed)
    # every other element of a wider array (of the rows, for an output without core axes)
    out = each_output(packed, lambda p: np.empty((*p.shape[:-1], 2 * p.shape[-1]), dtype)[..., ::2])
    func(*args, out=out)
    assert_bitwise(each_output(out, np.ascontiguousarray), packed)
    first = [a[:1] for a in args]
    broadcast = func(*(np.broadcast_to(f, a.shape) for f, a in zip(first, args, strict=True)))
    expected = each_output(func(*first), lambda r: np.broadcast_to(r, (len(args[0]), *r.shape[1:])))
    assert_bitwise(broadcast, each_output(expected, np.copy))


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", BATCH)
def test_each_element_alone(name: str, dtype: type, rng: np.random.Generator) -> None:
    """Any n and any offset: whole vector blocks and the padded tail agree."""
    func, kinds = BATCH[name]
    args = [inputs(k, 41, dtype, rng) for k in kinds]
    whole = func(*args)
    for start in range(0, 9):
        for n in (1, 2, 3, 5, 7, 8, 9, 17):
            part = func(*(a[start : start + n] for a in args))
            assert_bitwise(part, take(whole, slice(start, start + n)))


# --- degrees=True converts inside the loop, with numpy's own products --------------------
#
# Each function's result in degrees must be, bit for bit, np.degrees of its result in
# radians (outputs) or its result for np.radians of the input (inputs), on one and two
# threads, for packed, strided and reversed operands and into a strided out=.

# function, input kinds, the inputs that are angles, the outputs that are angles
DEGREES: dict[str, tuple[Callable[..., Any], tuple[str, ...], tuple[int, ...], tuple[int, ...]]] = {
    "quat_to_ypr": (qn.quat_to_ypr, ("quat",), (), (0,)),
    "ypr_to_quat": (qn.ypr_to_quat, ("ypr",), (0,), ()),
    "axis_angle_to_quat": (qn.axis_angle_to_quat, ("rotvec", "angle"), (1,), ()),
    "quat_to_axis_angle": (qn.quat_to_axis_angle, ("rotation",), (), (1,)),
    "rotvec_to_quat": (qn.rotvec_to_quat, ("rotvec",), (0,), ()),
    "quat_to_rotvec": (qn.quat_to_rotvec, ("rotation",), (), (0,)),
    "angle_between": (qn.angle_between, ("quat", "quat"), (), (0,)),
    "ypr_to_dcm": (qn.ypr_to_dcm, ("ypr",), (0,), ()),
    "dcm_to_ypr": (qn.dcm_to_ypr, ("dcm_lock",), (), (0,)),
    **{
        f"quat_to_euler_{seq}": (partial(qn.quat_to_euler, seq=seq), ("quat_lock",), (), (0,))
        for seq in ("XYZ", "zxz")
    },
    **{
        f"euler_to_quat_{seq}": (partial(qn.euler_to_quat, seq=seq), ("ypr",), (0,), ())
        for seq in ("zyx", "XYX")
    },
}


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", DEGREES)
def test_degrees_are_numpys_conversion(
    name: str, dtype: type, rng: np.random.Generator, threads: Callable[[int], None]
) -> None:
    func, kinds, angle_in, angle_out = DEGREES[name]
    args = [inputs(k, N_LARGE, dtype, rng) for k in kinds]
    with np.errstate(over="ignore"):  # degrees of huge angles overflow float32: inf
        args = [np.degrees(a) if i in angle_in else a for i, a in enumerate(args)]
        radians = func(*(np.radians(a) if i in angle_in else a for i, a in enumerate(args)))
        expected = tuple(
            np.degrees(r) if i in angle_out else r for i, r in enumerate(as_tuple(radians))
        )
    expected = expected if isinstance(radians, tuple) else expected[0]
    for count in (1, 2):
        threads(count)
        assert_bitwise(func(*args, degrees=True), expected)
    assert_bitwise(func(*(np.repeat(a, 2, axis=0)[::2] for a in args), degrees=True), expected)
    assert_bitwise(
        take(func(*(a[::-1] for a in args), degrees=True), slice(None, None, -1)), expected
    )
    outs = tuple(
        np.empty(
            (e.shape[0], *e.shape[1:-1], 2 * e.shape[-1]) if e.ndim > 1 else 2 * e.shape[0], dtype
        )
        for e in as_tuple(expected)
    )
    strided = tuple(o[..., ::2] if o.ndim > 1 else o[::2] for o in outs)
    func(*args, degrees=True, out=strided if isinstance(expected, tuple) else strided[0])
    assert_bitwise(tuple(np.ascontiguousarray(o) for o in strided), as_tuple(expected))


# --- the batch functions give the bits of the single-value functions ----------------------
#
# The binding reaches the batch qn_quat_to_ypr_n and qn_ypr_to_quat_n through quat_to_ypr
# and ypr_to_quat, and the batch qn_quat_to_euler_n and qn_euler_to_quat_n (the kernels of
# each axis triple, entered by the sequence) through the 24-sequence gufuncs; "ZYX" is yaw,
# pitch, roll, so the two must agree bit for bit, on the reference inputs and on random
# ones of every kind. That each batch function has the bits of its single-value function
# is checked by the C test c/tests/attitude/test_scalar_batch.h, which calls both.

REFERENCE_DATA = Path(__file__).parent / "reference" / "data"
N_SCALAR_BATCH = 200_000


def reference_inputs(name: str, count: int) -> np.ndarray:
    """The first `count` numbers after the label of each row of a reference table."""
    rows = [
        line.split()[1 : 1 + count]
        for line in (REFERENCE_DATA / f"{name}.txt").read_text().splitlines()
        if line and not line.startswith("#")
    ]
    return np.array(rows, dtype=np.float64)


def mixed_quats(rng: np.random.Generator, n: int, dtype: type) -> np.ndarray:
    """Non-unit, unit rounded to float32, next to and at the 3-2-1 lock, tiny and huge."""
    q = rng.uniform(-1, 1, (n, 4))
    kind = rng.integers(0, 6, n)
    unit = kind == 0
    q[unit] = (q[unit] / np.linalg.norm(q[unit], axis=1, keepdims=True)).astype(np.float32)
    near = kind == 1  # w - y and x + z small (pitch near +90 degrees)
    small = np.ldexp(rng.uniform(-1, 1, (n, 2)), -rng.integers(0, 50, (n, 2)))
    q[near, 1] = q[near, 3] + small[near, 0]
    q[near, 2] = -q[near, 0] + small[near, 1]
    at = kind == 2
    q[at, 1], q[at, 2] = q[at, 3], -q[at, 0]
    scaled = kind == 3
    e = 600 if dtype == np.float64 else 60
    q[scaled] *= np.ldexp(1.0, rng.integers(-e, e, (scaled.sum(), 1)))
    q[rng.integers(0, n, n // 1000), 0] = np.nan
    return q


def mixed_angles(rng: np.random.Generator, n: int, dtype: type) -> np.ndarray:
    """Within a few turns, tiny, at a quarter turn, large, now and then NaN or infinite."""
    a = rng.uniform(-4, 4, (n, 3))
    kind = rng.integers(0, 5, (n, 3))
    a[kind == 0] *= 1e-30
    a[kind == 1] = np.pi / 2 + np.ldexp(a[kind == 1], -rng.integers(0, 50, (kind == 1).sum()))
    a[kind == 2] *= 1e6 if dtype == np.float64 else 1e4
    a[rng.integers(0, n, n // 1000), 1] = np.inf
    a[rng.integers(0, n, n // 1000), 2] = np.nan
    return a


# batch gufunc, the single-value gufunc of the same C function, reference table, its inputs
PAIRS = {
    "quat_to_ypr": (_ext.quat_to_ypr, _ext.quat_to_euler["ZYX"], 4, mixed_quats),
    "ypr_to_quat": (_ext.ypr_to_quat, _ext.euler_to_quat["ZYX"], 3, mixed_angles),
}


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("count", [1, 2])
@pytest.mark.parametrize("name", PAIRS)
def test_batch_is_the_single_value_function(
    name: str, dtype: type, count: int, rng: np.random.Generator, threads: Callable[[int], None]
) -> None:
    """On one and two threads, float64 and float32: the same bytes."""
    batch, single, nin, random_inputs = PAIRS[name]
    threads(count)
    x = np.concatenate([reference_inputs(name, nin), random_inputs(rng, N_SCALAR_BATCH, dtype)])
    with np.errstate(over="ignore", invalid="ignore"):  # reference rows beyond float32: inf
        x = x.astype(dtype)
        assert batch(x).tobytes() == single(x).tobytes()


def direct_gufuncs() -> dict[str, Any]:
    """Every gufunc of `_ext` with a direct call for one element, by name."""
    found = {}
    for name in dir(_ext):
        value = getattr(_ext, name)
        for key, g in value.items() if isinstance(value, dict) else [("", value)]:
            if type(g).__name__ == "gufunc":
                found[f"{name}[{key}]" if key else name] = g
    return found


DIRECT = direct_gufuncs()


def one_element_inputs(g: Any, dtype: type, rng: np.random.Generator) -> list[list[np.ndarray]]:
    """Sets of one-element inputs for g: contiguous; strided views and transposes; NaN."""
    ins, _ = _api.parse(g.signature)
    plain = [rng.uniform(-2, 2, core).astype(dtype) for core in ins]
    strided = [np.repeat(a[..., None], 2, axis=-1)[..., 1] if a.ndim else a for a in plain]
    transposed = [a.T for a in plain]
    nan = [np.full(a.shape, np.nan, dtype) for a in plain]
    return [plain, strided, transposed, nan]


def test_every_gufunc_without_a_named_dimension_has_a_direct_call() -> None:
    for name in ["quat_to_ypr", "quat_to_ypr_degrees", "multiply", "quat_to_axis_angle"]:
        assert name in DIRECT
    assert "quat_to_euler[XYZ]" in DIRECT and "euler_to_quat_degrees[zxz]" in DIRECT
    for name in ["mean", "align", "resample", "integrate_rk4"]:
        assert name not in DIRECT and isinstance(getattr(_ext, name), np.ufunc)
    for g in DIRECT.values():  # it stands for its ufunc
        assert isinstance(g.ufunc, np.ufunc) and g.signature == g.ufunc.signature
        assert (g.nin, g.nout, g.__name__, repr(g)) == (
            g.ufunc.nin,
            g.ufunc.nout,
            g.ufunc.__name__,
            repr(g.ufunc),
        )


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("name", sorted(DIRECT))
def test_direct_call_is_the_ufuncs_call(name: str, dtype: type, rng: np.random.Generator) -> None:
    """One element, by the direct call and by numpy's: the same bits, dtype and type
    (a 0-d result is a numpy scalar in both), with and without out=None."""
    g = DIRECT[name]
    for args in one_element_inputs(g, dtype, rng):
        expected = as_tuple(g.ufunc(*args))
        calls = [as_tuple(g(*args))]
        if g.nout == 1:  # numpy takes out=None for one output only
            calls.append(as_tuple(g(*args, out=None)))
        for got in calls:
            assert [type(r) for r in got] == [type(r) for r in expected]
            for r, e in zip(got, expected, strict=True):
                assert r.dtype == e.dtype and r.shape == e.shape
                assert np.asarray(r).tobytes() == np.asarray(e).tobytes()


def test_calls_the_direct_path_leaves_to_the_ufunc() -> None:
    """Lists, leading axes, mixed dtypes, given outputs, out=None for two outputs and bad
    shapes: numpy's own rules."""
    q = np.array([0.1, 0.2, 0.3, 0.9])
    expected = _ext.quat_to_ypr.ufunc(q)
    np.testing.assert_array_equal(_ext.quat_to_ypr(q.tolist()), expected)
    np.testing.assert_array_equal(_ext.quat_to_ypr(q[None]), expected[None])
    out = np.empty(3, np.float32)
    assert _ext.quat_to_ypr(q, out=out) is out
    np.testing.assert_array_equal(out, expected.astype(np.float32))
    mixed = _ext.to_body(q.astype(np.float32), np.ones(3))
    assert mixed.dtype == np.float64
    np.testing.assert_array_equal(mixed, _ext.to_body.ufunc(q.astype(np.float32), np.ones(3)))
    with pytest.raises(ValueError):
        _ext.quat_to_ypr(np.ones(3))
    for g in (_ext.quat_to_axis_angle, _ext.quat_to_axis_angle.ufunc):
        with pytest.raises(TypeError, match="tuple"):
            g(q, out=None)
