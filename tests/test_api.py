"""Tests of quatnav._api and of the API's one shape: degrees= wherever angles go in or
out, out= on every array function, no parameter with a single allowed value, the
public names declared once, signatures read from the gufuncs; and the README's
function tables against the package.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import quatnav as qn
from quatnav import (
    _api,
    _attitude,
    _euler,
    _ext,
    _jacobians,
    _kinematics,
    _operations,
    _threads,
    _uncertainty,
    _view,
    interop,
)

# the attitude math (quatnav.view, which writes a page, is tested in tests/test_view.py)
MATH = [name for name in qn.__all__ if name not in qn._ON_FIRST_USE]
PUBLIC = [getattr(qn, name) for name in MATH] + [getattr(interop, name) for name in interop.__all__]
ARRAY_FUNCTIONS = [f for f in PUBLIC if "Array" in str(inspect.signature(f).return_annotation)]


def documented_sections(func: Callable[..., Any]) -> str:
    """The Parameters and Returns sections of a numpydoc docstring."""
    doc = inspect.getdoc(func) or ""
    sections = re.split(r"\n(\w[\w ]*)\n-+\n", "\n" + doc)
    named = dict(zip(sections[1::2], sections[2::2], strict=True))
    return named.get("Parameters", "") + named.get("Returns", "")


def test_every_array_function_has_out() -> None:
    assert len(ARRAY_FUNCTIONS) >= 38
    for func in ARRAY_FUNCTIONS:
        params = list(inspect.signature(func).parameters)
        assert params[-1] == "out", func.__name__


def test_angles_in_or_out_have_degrees() -> None:
    """Body rates are rad/s as the sensor sends them; angles (radians) have degrees=.
    Not the Jacobians of the conversions: their units in degrees are one product for the
    caller (see quatnav._jacobians). The SO(3) Jacobians and M take angles and give
    matrices without a unit, so they have degrees= for their angles."""
    jacobians = [getattr(qn, name) for name in _jacobians.__all__]
    assert all("degrees" not in inspect.signature(f).parameters for f in jacobians)
    with_angles = [f for f in PUBLIC if "radians" in documented_sections(f) and f not in jacobians]
    assert len(with_angles) >= 14
    for func in with_angles:
        param = inspect.signature(func).parameters.get("degrees")
        assert param is not None and param.default is False, func.__name__
    with_degrees = [f for f in PUBLIC if "degrees" in inspect.signature(f).parameters]
    assert with_degrees == with_angles


def test_no_parameter_with_one_allowed_value() -> None:
    assert "method" not in inspect.signature(qn.integrate).parameters
    with pytest.raises(TypeError, match="method"):
        qn.integrate([0, 0, 0, 1], np.zeros((5, 3)), dt=0.1, method="rk4")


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
def test_out_written_and_returned(rng: np.random.Generator, name: str) -> None:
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
def test_out_checked(rng: np.random.Generator, name: str) -> None:
    func, args, kwargs = _series(rng)[name]
    shape = np.shape(func(*args, **kwargs))
    with pytest.raises(ValueError):
        func(*args, **kwargs, out=np.empty((*shape[:-1], 3)))
    with pytest.raises(TypeError):
        func(*args, **kwargs, out=np.empty(shape, np.int64))


def test_public_names_declared_once() -> None:
    modules = (
        _attitude,
        _euler,
        _jacobians,
        _kinematics,
        _operations,
        _threads,
        _uncertainty,
        _view,
    )
    names = [name for m in modules for name in m.__all__]
    assert qn.__all__ == names
    assert len(set(names)) == len(names)
    for m in modules:
        for name in m.__all__:
            assert getattr(qn, name) is getattr(m, name)


def test_gufunc_parameters_exist() -> None:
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
def test_keyword_variants_share_a_signature(variants: list[np.ufunc]) -> None:
    """A function that picks its gufunc by a keyword has one signature whichever it picks."""
    assert len({g.signature for g in variants}) == 1


def test_signature_restricted_to_the_arrays() -> None:
    assert _api.signature(qn.align) == "(n,3),(n,3)->(4)"
    assert _ext.align.signature == "(n,3),(n,3),(n)->(4)"
    assert _api.signature(qn.gimbal_locked) == "(4),()->()"
    assert _api.signature(qn.gimbal_locked, leading=True) == "(4)->()"
    assert _api.signature(qn.integrate) == "(4),(n,3)->(n,4)"
    assert _api.signature(qn.quat_to_axis_angle) == "(4)->(3),()"


def test_gufunc_marks_need_matching_names() -> None:
    def two(a: Any, b: Any) -> Any:
        return a

    with pytest.raises(TypeError, match="3 gufunc inputs, 2 named"):
        _api.gufunc(_ext.slerp)(two)


# --- the README's function tables -----------------------------------------------------
#
# The README's function tables against the package: the same functions, parameters and shapes.
#
# Every public function of quatnav is in a table of README.md whose header is
# ``| function | shapes | what |``, every entry of those tables is a public function,
# the parameters written there are the function's (``out=``, which every array function
# takes, left out), and the shapes are the core signature of the gufunc it wraps.

README = Path(__file__).resolve().parents[1] / "README.md"
HEADER = "| function | shapes | what |"


def readme_rows() -> list[tuple[list[tuple[str, str]], str]]:
    """Each row of the function tables: its ``(name, parameters)`` entries and shapes."""
    rows = []
    in_table = False
    for line in README.read_text(encoding="utf-8").splitlines():
        if line.strip() == HEADER:
            in_table = True
            continue
        if not line.startswith("|"):
            in_table = False
        if not in_table or line.startswith("|---"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        entries = re.findall(r"`(\w+)\(([^`]*)\)`", cells[0])
        assert entries, f"no function in the README row {line!r}"
        rows.append((entries, cells[1]))
    return rows


def stated_parameters(func: Callable[..., Any]) -> str:
    """The parameters of ``func`` as the README writes them: no annotations, no out."""
    sig = inspect.signature(func)
    params = [p.replace(annotation=p.empty) for p in sig.parameters.values() if p.name != "out"]
    text = str(sig.replace(parameters=params, return_annotation=sig.empty))
    return text[1:-1].replace("'", '"')


def expected_shapes(funcs: list[Callable[..., Any]]) -> str:
    """The README's spelling of the core signatures of ``funcs``: one signature, or
    ``a<->b`` for a pair of inverses."""
    signatures = [_api.signature(f) for f in funcs]
    if len(set(signatures)) == 1:
        return signatures[0]
    forward, backward = signatures
    ins, outs = forward.split("->")
    assert backward == f"{outs}->{ins}", f"{forward} and {backward} are no pair of inverses"
    return f"{ins}<->{outs}"


ROWS = readme_rows()
PUBLIC_NAMES = {name for name in MATH if callable(getattr(qn, name))}


def test_readme_has_the_function_tables() -> None:
    assert len(ROWS) >= 20


def test_every_public_function_is_in_a_readme_table() -> None:
    listed = {name for entries, _ in ROWS for name, _ in entries}
    assert PUBLIC_NAMES - listed == set(), "public functions missing from the README tables"
    assert listed - PUBLIC_NAMES == set(), "README table entries that are no public function"


@pytest.mark.parametrize(
    ("name", "params"), [e for entries, _ in ROWS for e in entries], ids=lambda x: str(x)
)
def test_readme_parameters_are_the_functions(name: str, params: str) -> None:
    assert params == stated_parameters(getattr(qn, name))


def backed(entries: list[tuple[str, str]]) -> bool:
    """Whether the functions of a row wrap gufuncs (random, resample and the thread
    settings do not: the README's shapes of those are prose)."""
    kinds = {hasattr(getattr(qn, name), "gufunc") for name, _ in entries}
    assert len(kinds) == 1, f"{entries}: a row mixes gufunc-backed functions and others"
    return kinds.pop()


GUFUNC_ROWS = [(entries, shapes) for entries, shapes in ROWS if backed(entries)]


def test_most_rows_state_gufunc_shapes() -> None:
    assert len(GUFUNC_ROWS) >= len(ROWS) - 3


@pytest.mark.parametrize(
    ("entries", "shapes"),
    GUFUNC_ROWS,
    ids=[",".join(n for n, _ in entries) for entries, _ in GUFUNC_ROWS],
)
def test_readme_shapes_are_the_gufunc_signatures(
    entries: list[tuple[str, str]], shapes: str
) -> None:
    funcs = [getattr(qn, name) for name, _ in entries]
    assert shapes.replace(" ", "") == expected_shapes(funcs)
