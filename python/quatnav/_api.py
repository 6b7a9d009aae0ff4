"""What every public array function shares: units, ``out=`` and the shapes of its arguments.

Each function that wraps a generalized ufunc of the core says so with `gufunc`; the
core shapes of its arguments are then read from that gufunc's own ``signature``, so
that `quatnav.dask` and the README tables are derived from, or checked against, the
C registration instead of restating it.
"""

from __future__ import annotations

import functools
import inspect
import re
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.floating]
Core = tuple[int | str, ...]
F = TypeVar("F", bound=Callable[..., Any])


def to_radians(angles: ArrayLike, degrees: bool) -> ArrayLike:
    """``angles`` in radians, given in degrees when ``degrees``."""
    return np.radians(angles) if degrees else angles


def into(out: np.ndarray | None, result: np.ndarray) -> np.ndarray:
    """``result``, or ``result`` written into ``out`` and ``out`` returned, with the rules
    of a gufunc's ``out=``: ``result`` must broadcast to its shape and cast to its dtype
    with ``casting="same_kind"``, else numpy's ValueError or TypeError says why.

    >>> import numpy as np
    >>> out = np.zeros((2, 4), np.float32)
    >>> into(out, np.array([0.0, 0.0, 0.0, 1.0])) is out
    True
    """
    if out is None:
        return result
    np.copyto(out, result, casting="same_kind")
    return out


def gufunc(core: np.ufunc, *params: str) -> Callable[[F], F]:
    """Mark a public function as the wrapper of the core's gufunc ``core``.

    ``params`` name the function's parameters that are the gufunc's inputs, in its
    order; by default the function's first ``core.nin`` parameters. Where a function
    picks one of several gufuncs by a keyword (``orthonormalize``, ``seq``), they share
    one signature and ``core`` is any of them.
    """

    def mark(func: F) -> F:
        names = params or tuple(inspect.signature(func).parameters)[: core.nin]
        if len(names) != core.nin:
            raise TypeError(f"{func.__name__}: {core.nin} gufunc inputs, {len(names)} named")
        func.gufunc = core  # type: ignore[attr-defined]
        func.gufunc_params = names  # type: ignore[attr-defined]
        return func

    return mark


def _cores(side: str) -> list[Core]:
    """``"(4),(n,3)"`` as ``[(4,), ("n", 3)]``."""
    return [
        tuple(int(d) if d.isdigit() else d for d in arg.split(",") if d)
        for arg in re.findall(r"\(([^)]*)\)", side)
    ]


@functools.cache
def parse(signature: str) -> tuple[list[Core], list[Core]]:
    """The input and output cores of a gufunc signature.

    >>> parse("(4),(n,3)->(n,4)")
    ([(4,), ('n', 3)], [('n', 4)])
    """
    ins, outs = signature.replace(" ", "").split("->")
    return _cores(ins), _cores(outs)


def _format(cores: list[Core]) -> str:
    return ",".join("(" + ",".join(map(str, core)) + ")" for core in cores)


def array_params(func: Callable[..., Any], leading: bool = False) -> list[str]:
    """The required parameters of ``func`` that are inputs of its gufunc: the arrays a
    caller must pass. With ``leading``, only those before its first other parameter
    (what `quatnav.dask` maps over blocks; the others are the same for every block)."""
    mapped = func.gufunc_params  # type: ignore[attr-defined]
    names = []
    for p in inspect.signature(func).parameters.values():
        required = p.default is inspect.Parameter.empty and p.kind is not p.VAR_KEYWORD
        if required and p.name in mapped:
            names.append(p.name)
        elif leading:
            break
    return names


def signature(func: Callable[..., Any], leading: bool = False) -> str:
    """The core signature of the public function ``func`` over `array_params`: its
    gufunc's signature restricted to those inputs, e.g. ``"(n,3),(n,3)->(4)"`` for
    `quatnav.align`, whose gufunc also takes the weights ``(n)``.

    >>> import quatnav as qn
    >>> qn.align.gufunc.signature, signature(qn.align)
    ('(n,3),(n,3),(n)->(4)', '(n,3),(n,3)->(4)')
    >>> signature(qn.gimbal_locked), signature(qn.gimbal_locked, leading=True)
    ('(4),()->()', '(4)->()')
    """
    ins, outs = parse(func.gufunc.signature)  # type: ignore[attr-defined]
    mapped = func.gufunc_params  # type: ignore[attr-defined]
    used = [ins[mapped.index(name)] for name in array_params(func, leading)]
    return f"{_format(used)}->{_format(outs)}"
