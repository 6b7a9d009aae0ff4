"""One API shape: degrees= wherever angles go in or out, out= on every array function,
the same time arguments for integrate and resample, and the tables derived from the
gufuncs (dask wrappers, the package's public names)."""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import quatnav as qn
from quatnav import _api, _attitude, _euler, _ext, _kinematics, _operations, _threads, interop

PUBLIC = [getattr(qn, name) for name in qn.__all__] + [
    getattr(interop, name) for name in interop.__all__
]
ARRAY_FUNCTIONS = [f for f in PUBLIC if "Array" in str(inspect.signature(f).return_annotation)]


def documented_sections(func: Callable[..., Any]) -> str:
    """The Parameters and Returns sections of a numpydoc docstring."""
    doc = inspect.getdoc(func) or ""
    sections = re.split(r"\n(\w[\w ]*)\n-+\n", "\n" + doc)
    named = dict(zip(sections[1::2], sections[2::2], strict=True))
    return named.get("Parameters", "") + named.get("Returns", "")


def test_api_shape_every_array_function_has_out() -> None:
    assert len(ARRAY_FUNCTIONS) >= 38
    for func in ARRAY_FUNCTIONS:
        params = list(inspect.signature(func).parameters)
        assert params[-1] == "out", func.__name__


def test_api_shape_angles_in_or_out_have_degrees() -> None:
    """Body rates are rad/s as the sensor sends them; angles (radians) have degrees=."""
    with_angles = [f for f in PUBLIC if "radians" in documented_sections(f)]
    assert len(with_angles) >= 14
    for func in with_angles:
        param = inspect.signature(func).parameters.get("degrees")
        assert param is not None and param.default is False, func.__name__
    with_degrees = [f for f in PUBLIC if "degrees" in inspect.signature(f).parameters]
    assert with_degrees == with_angles


def test_api_shape_no_parameter_with_one_allowed_value() -> None:
    assert "method" not in inspect.signature(qn.integrate).parameters
    with pytest.raises(TypeError, match="method"):
        qn.integrate([0, 0, 0, 1], np.zeros((5, 3)), dt=0.1, method="rk4")


# -- degrees= on the functions that gained it -----------------------------------------


def test_api_shape_degrees_axis_angle(rng: np.random.Generator) -> None:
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


def test_api_shape_degrees_axis_angle_into_out() -> None:
    out = (np.empty((2, 3)), np.empty(2))
    got = qn.quat_to_axis_angle([[0, 0, 1, 1], [1, 0, 0, 0]], degrees=True, out=out)
    assert got[0] is out[0] and got[1] is out[1]
    np.testing.assert_allclose(out[1], [90, 180], rtol=1e-15)


def test_api_shape_degrees_rotvec(rng: np.random.Generator) -> None:
    r_deg = rng.uniform(-170, 170, (50, 3))
    np.testing.assert_array_equal(
        qn.rotvec_to_quat(r_deg, degrees=True), qn.rotvec_to_quat(np.radians(r_deg))
    )
    q = qn.random(50, rng)
    np.testing.assert_array_equal(
        qn.quat_to_rotvec(q, degrees=True), np.degrees(qn.quat_to_rotvec(q))
    )


def test_api_shape_degrees_angle_between(rng: np.random.Generator) -> None:
    p, q = qn.random(50, rng), qn.random(50, rng)
    np.testing.assert_array_equal(
        qn.angle_between(p, q, degrees=True), np.degrees(qn.angle_between(p, q))
    )
    single = qn.angle_between([0, 0, 0, 1], [0, 0, 1, 1], degrees=True)  # a 0-d result
    assert np.ndim(single) == 0 and float(single) == pytest.approx(90, rel=1e-15)
    out = np.empty(())
    assert qn.angle_between([0, 0, 0, 1], [1, 0, 0, 0], degrees=True, out=out) is out
    assert float(out) == 180.0


@pytest.mark.parametrize("coning", [True, False])
def test_api_shape_degrees_delta_theta(rng: np.random.Generator, coning: bool) -> None:
    d_deg = rng.normal(0, 0.5, (3, 40, 3))
    np.testing.assert_array_equal(
        qn.apply_delta_theta([0, 0, 0, 1], d_deg, coning=coning, degrees=True),
        qn.apply_delta_theta([0, 0, 0, 1], np.radians(d_deg), coning=coning),
    )


# -- out= on the functions that gained it ---------------------------------------------


GAINED_OUT = [
    "integrate",
    "apply_delta_theta",
    "resample",
    "random",
    "to_scalar_first",
    "from_scalar_first",
    "ned_frd_to_enu_flu",
    "enu_flu_to_ned_frd",
]


def _series(rng: np.random.Generator) -> dict[str, tuple[Callable[..., Any], tuple, dict]]:
    """The calls that gained out=, each with its arguments."""
    q = qn.random(8, rng)
    return {
        "integrate": (qn.integrate, (q[:2], rng.normal(0, 1, (2, 30, 3))), {"dt": 0.01}),
        "apply_delta_theta": (qn.apply_delta_theta, (q[0], rng.normal(0, 0.01, (30, 3))), {}),
        "resample": (qn.resample, (q, np.linspace(0.0, 7.0, 20)), {"t": np.arange(8.0)}),
        "random": (qn.random, ((5, 2), np.random.default_rng(3)), {}),
        "to_scalar_first": (interop.to_scalar_first, (q,), {}),
        "from_scalar_first": (interop.from_scalar_first, (q,), {}),
        "ned_frd_to_enu_flu": (interop.ned_frd_to_enu_flu, (q,), {}),
        "enu_flu_to_ned_frd": (interop.enu_flu_to_ned_frd, (q,), {}),
    }


@pytest.mark.parametrize("name", GAINED_OUT)
def test_api_shape_out_written_and_returned(rng: np.random.Generator, name: str) -> None:
    func, args, kwargs = _series(rng)[name]
    if name == "random":  # the same draws again
        expected = func(args[0], np.random.default_rng(3), **kwargs)
    else:
        expected = func(*args, **kwargs)
    out = np.full(expected.shape, np.nan)
    assert func(*args, **kwargs, out=out) is out
    np.testing.assert_array_equal(out, expected)
    out32 = np.empty(expected.shape, np.float32)  # same_kind casting, as for the gufuncs
    if name == "random":
        args = (args[0], np.random.default_rng(3))
    func(*args, **kwargs, out=out32)
    np.testing.assert_allclose(out32, expected, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("name", GAINED_OUT)
def test_api_shape_out_checked(rng: np.random.Generator, name: str) -> None:
    func, args, kwargs = _series(rng)[name]
    shape = np.shape(func(*args, **kwargs))
    with pytest.raises(ValueError):
        func(*args, **kwargs, out=np.empty((*shape[:-1], 3)))
    with pytest.raises(TypeError):
        func(*args, **kwargs, out=np.empty(shape, np.int64))


def test_api_shape_from_scipy_out() -> None:
    from scipy.spatial.transform import Rotation

    r = Rotation.from_quat([[0, 0, -0.6, -0.8], [0, 0, 0.6, 0.8]])
    out = np.empty((2, 4))
    assert interop.from_scipy(r, out=out) is out
    np.testing.assert_array_equal(out, interop.from_scipy(r))
    assert interop.from_scipy(r, canonical=True, out=out) is out
    np.testing.assert_array_equal(out, [[0, 0, 0.6, 0.8], [0, 0, 0.6, 0.8]])


# -- the time arguments of integrate and resample -------------------------------------


def test_api_shape_time_arguments_alike() -> None:
    for func in (qn.integrate, qn.resample):
        params = inspect.signature(func).parameters
        for name in ("t", "dt"):
            assert params[name].kind is inspect.Parameter.KEYWORD_ONLY, func.__name__
            assert params[name].default is None, func.__name__


def test_api_shape_time_arguments_same_meaning(rng: np.random.Generator) -> None:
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


def test_api_shape_resample_rejects_bad_series() -> None:
    with pytest.raises(ValueError, match=r"expected \(n, 4\)"):
        qn.resample(np.zeros((1, 4)), [0.0], dt=1.0)
    with pytest.raises(ValueError, match=r"expected \(n, 4\)"):
        qn.resample(np.zeros((5, 3)), [0.0], dt=1.0)
    with pytest.raises(ValueError, match="sample times"):
        qn.resample(np.zeros((5, 4)), [0.0], t=np.arange(4.0))


# -- the tables, from one place -------------------------------------------------------


def test_api_shape_public_names_declared_once() -> None:
    modules = (_attitude, _euler, _kinematics, _operations, _threads)
    names = [name for m in modules for name in m.__all__]
    assert qn.__all__ == names
    assert len(set(names)) == len(names)
    for m in modules:
        for name in m.__all__:
            assert getattr(qn, name) is getattr(m, name)


def test_api_shape_gufunc_parameters_exist() -> None:
    backed = [getattr(qn, name) for name in qn.__all__ if hasattr(getattr(qn, name), "gufunc")]
    assert len(backed) >= 30
    for func in backed:
        params = inspect.signature(func).parameters
        assert set(func.gufunc_params) <= set(params), func.__name__
        assert len(func.gufunc_params) == func.gufunc.nin, func.__name__


@pytest.mark.parametrize(
    "variants",
    [
        [_ext.dcm_to_quat, _ext.dcm_to_quat_nearest],
        [_ext.normalize, _ext.normalize_canonical],
        [_ext.propagate, _ext.propagate_rk4],
        [_ext.apply_delta_theta, _ext.apply_delta_theta_plain],
        list(_ext.quat_to_euler.values()),
        list(_ext.euler_to_quat.values()),
        list(_ext.gimbal_locked.values()),
    ],
    ids=["dcm_to_quat", "normalize", "propagate", "apply_delta_theta", "q2e", "e2q", "lock"],
)
def test_api_shape_keyword_variants_share_a_signature(variants: list[np.ufunc]) -> None:
    """A function that picks its gufunc by a keyword has one signature whichever it picks."""
    assert len({g.signature for g in variants}) == 1


def test_api_shape_signature_restricted_to_the_arrays() -> None:
    assert _api.signature(qn.align) == "(n,3),(n,3)->(4)"
    assert _ext.align.signature == "(n,3),(n,3),(n)->(4)"
    assert _api.signature(qn.gimbal_locked) == "(4),()->()"
    assert _api.signature(qn.gimbal_locked, leading=True) == "(4)->()"
    assert _api.signature(qn.integrate) == "(4),(n,3)->(n,4)"
    assert _api.signature(qn.quat_to_axis_angle) == "(4)->(3),()"


def test_api_shape_gufunc_marks_need_matching_names() -> None:
    def two(a: Any, b: Any) -> Any:
        return a

    with pytest.raises(TypeError, match="3 gufunc inputs, 2 named"):
        _api.gufunc(_ext.slerp)(two)
