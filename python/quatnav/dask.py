"""quatnav on dask arrays, and many VectorNav logs converted on a dask cluster.

Every function of quatnav that maps arrays through one of its generalized ufuncs
has a version here with the same name, arguments and keywords:
``quatnav.dask.quat_to_ypr(q, degrees=True)`` takes a dask array of shape
``(..., 4)`` (scalar-last quaternions ``[x, y, z, w]``) and returns a lazy dask
array of shape ``(..., 3)``. Each block is computed by the numpy function itself
(`quatnav.quat_to_ypr`), so the values are bitwise those of one numpy call on the
whole array, for any chunking and any scheduler, on one machine or many.

Chunks
------
The leading (loop) axes keep whatever chunks they have, and that is where the
parallelism is. The core axes (the last ones, which the signature names: the 4 of
a quaternion, the 3 x 3 of a DCM, the ``n`` samples of a series) must each be a
single chunk, since the C core needs a whole quaternion or a whole series in one
call; they are rechunked into one chunk when they are not. For fixed-size cores
that costs nothing worth noting (store ``(N, 4)`` arrays with chunks like
``(1_000_000, 4)`` and nothing moves).

Series
------
`integrate`, `apply_delta_theta`, `mean` and `align` have a series axis of ``n``
samples. Each step of an integration needs the attitude after the previous one,
and splitting a mean or a Wahba problem into partial sums would change its
rounding, so the series axis is not split: one block holds whole series, and what
runs in parallel is the leading axes, i.e. many independent series (flights,
windows, epochs). A single series of 10^8 samples is supported and exact, but runs
as one task.

Not supported
-------------
`resample` and `random` have no dask version (see `UNSUPPORTED` for why and what
to use instead); ``quatnav.dask.resample`` raises an AttributeError that says so.

Logs
----
`convert_logs` reads many logs in parallel, one task per log, and writes one
Parquet file each with the columns of ``quatnav convert``.

Needs dask (``pip install 'quatnav[dask]'``); ``import quatnav`` does not import it.

Examples
--------
>>> import dask.array as da
>>> import quatnav.dask as qd
>>> q = qd.normalize(da.random.default_rng(1).standard_normal((10, 4), chunks=(5, 4)))
>>> ypr = qd.quat_to_ypr(q, degrees=True)
>>> ypr.shape, ypr.chunks
((10, 3), ((5, 5), (3,)))
>>> bool((abs(ypr[:, 1]) <= 90).all().compute(scheduler="synchronous"))
True
"""

from __future__ import annotations

import functools
import inspect
import os
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

try:
    import dask
    import dask.array as da
except ImportError as e:  # pragma: no cover - the dask extra is missing
    raise ImportError("quatnav.dask needs dask: pip install 'quatnav[dask]'") from e

import quatnav

from . import _api, _operations
from ._api import Core
from ._convert import LogSummary, UsageError, convert, outputs_of

#: The functions of quatnav without a dask version, and why.
UNSUPPORTED: dict[str, str] = {
    "resample": (
        "its output blocks are new times, each of which needs the whole series (q and its times), "
        "which is no core dimension of a gufunc; resample with numpy, or call "
        "quatnav.dask.slerp on the neighbouring samples"
    ),
    "random": (
        "it makes arrays instead of mapping them; "
        "normalize(da.random.default_rng(seed).standard_normal((n, 4), chunks=...), "
        "canonical=True) gives uniform attitudes, the same for a seed on any cluster"
    ),
}


def __getattr__(name: str) -> Any:
    if name in UNSUPPORTED:
        raise AttributeError(f"quatnav.dask has no {name}: {UNSUPPORTED[name]}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@functools.cache
def _dask_signature(signature: str) -> tuple[str, dict[str, int]]:
    """``signature`` for `dask.array.apply_gufunc`, and its ``output_sizes``.

    dask names every core dimension, and cannot infer the size of an output dimension
    that no input has (its own dtype inference, by calling the function on inputs of
    size 1, fails for the same reason: a quaternion needs 4 components). So every
    fixed size gets a name of its own, the outputs' with their sizes; numpy checks the
    inputs' sizes (see `_apply`). Named dimensions (``n``) stay shared.
    """
    ins, outs = _api.parse(signature)
    sizes: dict[str, int] = {}

    def side(cores: list[Core], prefix: str) -> str:
        args = []
        for i, core in enumerate(cores):
            names = []
            for j, d in enumerate(core):
                if isinstance(d, str):
                    names.append(d)
                    continue
                names.append(f"{prefix}{i}_{j}")
                if prefix == "out":
                    sizes[names[-1]] = d
            args.append(f"({','.join(names)})")
        return ",".join(args)

    return f"{side(ins, 'in')}->{side(outs, 'out')}", sizes


def _shape(core: Core) -> str:
    return "(" + ", ".join(["...", *map(str, core)]) + ")"


def _core_words(ndim: int) -> str:
    if ndim == 0:
        return "one value per element, no core axis"
    return "its last axis is the core" if ndim == 1 else f"its last {ndim} axes are the core"


def _apply(
    func: Callable[..., Any],
    signature: str,
    names: Sequence[str],
    arrays: Sequence[Any],
    kwargs: dict[str, Any],
) -> Any:
    """``func`` on every block of ``arrays`` (dask or array_like), lazily."""
    ins, _ = _api.parse(signature)
    dask_signature, output_sizes = _dask_signature(signature)
    prepared = []
    for name, a, core in zip(names, arrays, ins, strict=True):
        a = da.asarray(a)
        lead = a.ndim - len(core)
        if lead < 0:
            raise ValueError(f"{name} has shape {a.shape}; expected {_shape(core)}")
        if any(len(c) > 1 for c in a.chunks[lead:]):
            a = a.rechunk({axis: -1 for axis in range(lead, a.ndim)})
        prepared.append(a)
    for key, value in kwargs.items():
        if dask.is_dask_collection(value):
            raise TypeError(
                f"{key} applies to every block alike: pass it as a numpy array, not a dask one"
            )
    # The numpy function on no elements: its own type resolution gives the output
    # dtypes (float32 stays float32), and wrong core sizes or keywords fail here, before
    # any task runs, with numpy's message.
    meta = func(
        *(
            np.zeros((0, *a.shape[a.ndim - len(c) :]), a.dtype)
            for a, c in zip(prepared, ins, strict=True)
        ),
        **kwargs,
    )
    # The keywords are bound first, since some (axis) are also apply_gufunc's own. The
    # core axes are single chunks already, so allow_rechunk only lets blockwise align
    # differently chunked loop axes of several inputs.
    return da.apply_gufunc(
        functools.partial(func, **kwargs) if kwargs else func,
        dask_signature,
        *prepared,
        output_sizes=output_sizes,
        meta=meta,
        allow_rechunk=True,
    )


def _example(
    name: str, arrays: Sequence[str], ins: list[Core], outs: list[Core], kwargs: str
) -> str:
    """Doctest lines that run ``name`` on small random dask arrays (6 loop elements in
    chunks of 3, series of 5, cores in chunks of 2 to show the rechunking) and compare
    the result with the numpy function's."""

    def sizes(core: Core) -> list[int]:
        return [5 if isinstance(d, str) else d for d in core]

    lines = [
        "import dask",
        "import dask.array as da",
        "import numpy as np",
        "import quatnav as qn",
        "import quatnav.dask as qd",
        "rng = da.random.default_rng(0)",
    ]
    for arg, core in zip(arrays, ins, strict=True):
        shape = (6, *sizes(core))
        chunks = (3, *(min(s, 2) for s in sizes(core)))
        lines.append(f"{arg} = rng.standard_normal({shape}, chunks={chunks})")
    keywords = [kwargs] if kwargs else []
    lines += [
        f"lazy = qd.{name}({', '.join([*arrays, *keywords])})",
        f"args = dask.compute({', '.join(arrays)}, scheduler='synchronous')",
        f"same = qn.{name}({', '.join(['*args', *keywords])})",
    ]
    out = [">>> " + line for line in lines]
    if len(outs) == 1:
        shape = (6, *sizes(outs[0]))
        chunks = ((3, 3), *((s,) for s in sizes(outs[0])))
        out += [
            ">>> lazy.shape, lazy.chunks",
            repr((shape, chunks)),
            ">>> got = lazy.compute(scheduler='synchronous')",
        ]
        compare = "np.array_equal(got, same, equal_nan=True)"
    else:
        out += [
            ">>> [a.shape for a in lazy]",
            repr([(6, *sizes(c)) for c in outs]),
            ">>> got = dask.compute(*lazy, scheduler='synchronous')",
        ]
        compare = "all(np.array_equal(a, b, equal_nan=True) for a, b in zip(got, same))"
    out += [f">>> bool({compare})", "True"]
    return "\n".join(out)


def _gufunc(func: Callable[..., Any], example: str = "") -> Callable[..., Any]:
    """The dask version of the gufunc-backed public function ``func``.

    Its dask arrays are the leading array parameters of ``func``, with the cores of its
    gufunc's signature (`quatnav._api.signature`); its other parameters apply to every
    block alike. ``example`` is the keywords its doctest passes (e.g. ``"degrees=True"``).
    """
    signature = _api.signature(func, leading=True)
    ins, outs = _api.parse(signature)
    name = func.__name__
    parameters = [p for p in inspect.signature(func).parameters.values() if p.name != "out"]
    arrays = _api.array_params(func, leading=True)
    dask_array = "da.Array | ArrayLike"
    returns = "da.Array" if len(outs) == 1 else f"tuple[{', '.join(['da.Array'] * len(outs))}]"
    call_signature = inspect.Signature(
        [p.replace(annotation=dask_array) if p.name in arrays else p for p in parameters],
        return_annotation=returns,
    )

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        bound = call_signature.bind(*args, **kwargs).arguments
        return _apply(func, signature, arrays, [bound.pop(a) for a in arrays], bound)

    wrapper.__name__ = wrapper.__qualname__ = name
    wrapper.__signature__ = call_signature  # type: ignore[attr-defined]
    wrapper.__doc__ = _docstring(func, signature, parameters, arrays, ins, outs, example)
    wrapper.signature = signature  # type: ignore[attr-defined]
    return wrapper


def _docstring(
    func: Callable[..., Any],
    signature: str,
    parameters: list[inspect.Parameter],
    arrays: list[str],
    ins: list[Core],
    outs: list[Core],
    example: str,
) -> str:
    name = func.__name__
    summary = (inspect.getdoc(func) or name).split("\n\n")[0]
    params = []
    for p, core in zip(parameters, ins, strict=False):
        params.append(f"{p.name} : dask.array.Array or array_like, shape {_shape(core)}")
        params.append(f"    As in `quatnav.{name}`; {_core_words(len(core))}.")
    for p in parameters[len(arrays) :]:
        params.append(f"{p.name} : {p.annotation}, default {p.default!r}")
        params.append(f"    As in `quatnav.{name}`; the same for every block.")
    if len(outs) == 1:
        returns = [f"dask.array.Array, shape {_shape(outs[0])}"]
    else:
        shapes = " and ".join(_shape(c) for c in outs)
        returns = [f"tuple of {len(outs)} dask.array.Array, shapes {shapes}"]
    returns.append("    Lazy; chunked like the leading axes of the inputs, broadcast together.")
    series = any(isinstance(d, str) for core in ins for d in core)
    notes = (
        [
            "Notes",
            "-----",
            "The series axis ``n`` is never split (it is rechunked into one chunk if",
            "needed): each block holds whole series, and the leading axes, independent",
            "series, are what runs in parallel.",
            "",
        ]
        if series
        else []
    )
    lines = [
        summary,
        "",
        f"The dask version of `quatnav.{name}` ({signature}): lazy, one call of it per",
        "block, so the values are bitwise its values on the whole array. The core axes",
        "are made single chunks; the leading axes keep theirs.",
        "",
        "Parameters",
        "----------",
        *params,
        "",
        "Returns",
        "-------",
        *returns,
        "",
        "See Also",
        "--------",
        f"quatnav.{name} : The numpy function, with the full description.",
        "",
        *notes,
        "Examples",
        "--------",
        _example(name, arrays, ins, outs, example),
    ]
    return "\n".join(lines)


# The keywords each generated doctest passes, where the defaults would show less.
_EXAMPLE_KEYWORDS = {
    "quat_to_ypr": "degrees=True",
    "ypr_to_quat": "degrees=True",
    "dcm_to_quat": "orthonormalize=True",
    "normalize": "canonical=True",
    "propagate": "method='rk4'",
    "integrate": "dt=0.01",
    "quat_to_euler": "seq='XYZ', degrees=True",
    "euler_to_quat": "seq='zxz'",
    "gimbal_locked": "seq='ZYX', tol=0.5",
    # DCM and Euler angles of any sequence
    "dcm_to_euler": "seq='zyz', degrees=True",
    "euler_to_dcm": "seq='XYZ'",
}
# mean takes an axis of samples where its gufunc has a series core: written out below.
_BY_HAND = {"mean"}

# The dask version of every public function of quatnav that wraps a gufunc of the core,
# with the cores of that gufunc's own signature.
_GENERATED = [
    name
    for name in quatnav.__all__
    if hasattr(getattr(quatnav, name), "gufunc") and name not in _BY_HAND
]
globals().update(
    {name: _gufunc(getattr(quatnav, name), _EXAMPLE_KEYWORDS.get(name, "")) for name in _GENERATED}
)

__all__ = sorted([*_GENERATED, *_BY_HAND, "UNSUPPORTED", "LogSummary", "convert_logs"])


def mean(q: da.Array | ArrayLike, weights: ArrayLike | None = None, axis: int = 0) -> da.Array:
    """Weighted average attitude (Markley et al. 2007) along one axis of a dask array.

    The dask version of `quatnav.mean`: the sample axis is moved next to the last and
    made one chunk, so each block holds whole series of samples; the other leading
    axes (many independent averages, e.g. windows) keep their chunks and run in
    parallel. The values are bitwise those of `quatnav.mean`.

    Parameters
    ----------
    q : dask.array.Array or array_like, shape (..., 4)
        Quaternions in scalar-last order (x, y, z, w).
    weights : array_like, shape (n,), optional
        One weight per sample along ``axis``, the same for every average (a numpy
        array: it goes to every block). Default: equal weights.
    axis : int, default 0
        The sample axis, among the leading axes of ``q``.

    Returns
    -------
    dask.array.Array, shape ``q.shape`` without ``axis`` and without the last
        Unit quaternions, ``q3 >= 0``, as in `quatnav.mean`.

    See Also
    --------
    quatnav.mean : The numpy function, with the full description.

    Examples
    --------
    Ten windows of 100 attitudes each, averaged per window:

    >>> import dask
    >>> import dask.array as da
    >>> import numpy as np
    >>> import quatnav as qn
    >>> import quatnav.dask as qd
    >>> q = da.random.default_rng(2).standard_normal((10, 100, 4), chunks=(5, 50, 4))
    >>> m = qd.mean(q, axis=1)
    >>> m.shape, m.chunks
    ((10, 4), ((5, 5), (4,)))
    >>> numpy_q = q.compute(scheduler="synchronous")
    >>> bool(np.array_equal(m.compute(scheduler="synchronous"), qn.mean(numpy_q, axis=1)))
    True
    """
    quats = da.asarray(q)
    lead = quats.ndim - 1
    if not -lead <= axis < lead:
        raise ValueError(f"axis {axis} is not one of the {lead} leading axes of q")
    moved = da.moveaxis(quats, axis % lead, -2)
    signature = _api.signature(_operations.mean)
    return _apply(_operations.mean, signature, ["q"], [moved], {"weights": weights, "axis": -1})


def _convert_task(
    path: str,
    output: str,
    outputs: list[str],
    degrees: bool,
    message: str | None,
    allow_no_checksum: bool,
    fields: str | None,
) -> LogSummary:
    """One log of `convert_logs`, on a worker: every failure becomes its summary's error."""
    try:
        Path(output).parent.mkdir(parents=True, exist_ok=True)
        return convert(path, output, outputs, degrees, message, allow_no_checksum, fields=fields)
    except Exception as e:  # a fleet job goes on: the summary reports the log instead
        reason = str(e) if isinstance(e, UsageError) else f"{type(e).__name__}: {e}"
        return LogSummary(path, None, None, None, None, None, error=reason)


def convert_logs(
    paths: Iterable[str | os.PathLike[str]],
    out_dir: str | os.PathLike[str],
    to: Sequence[str] | str = ("ypr", "quat", "rate"),
    degrees: bool = True,
    scheduler: Any = None,
    message: str | None = None,
    allow_no_checksum: bool = False,
    fields: str | None = None,
) -> list[LogSummary]:
    """Convert many VectorNav logs in parallel, one Parquet file each.

    Each log is one task (`dask.delayed`): it is read with `quatnav.vn.read`, its
    attitude message kind chosen and its columns written exactly as
    ``quatnav convert LOG -o OUT.parquet --to ...`` does (the same code).

    Parameters
    ----------
    paths : iterable of path
        The logs (ASCII messages and/or binary packets). On a cluster of several
        machines they are read by the workers, so they must be on a file system that
        every worker sees under the same path.
    out_dir : path
        Where ``<stem of the log>.parquet`` is written for each log (created if
        missing; on a cluster, shared as the logs are). Two logs with the same stem
        are refused rather than written over each other.
    to : sequence of {"ypr", "quat", "dcm", "rate"}, default ("ypr", "quat", "rate")
        The columns, as ``--to`` (a comma-separated string works too): yaw, pitch,
        roll, the quaternion ``qx, qy, qz, qw`` (scalar last), the DCM ``c00 .. c22``
        (``v_body = C v_ref``), the body rate in rad/s, each the record's own values
        where it carries them, else computed as ``quatnav convert`` does; always
        also ``line``, each record's line in the log, and the record's time when it
        has one (``time_startup_ns``, an integer; `quatnav.vn.record_time`). Empty
        (``()``) with ``fields``: the fields only.
    degrees : bool, default True
        Angles in degrees (``False``: radians, as ``--radians``).
    scheduler : distributed.Client, str or None, default None
        Where the tasks run: a ``distributed.Client`` (``Client("tcp://host:8786")``
        or one of a ``LocalCluster``), a scheduler name of `dask.compute`
        (``"threads"``, ``"processes"``, ``"synchronous"``), or None for dask's
        default (the active Client if there is one, else threads).
    message : str, optional
        The message kind to convert in every log, as `quatnav.vn.read` and
        ``quatnav info`` name it (or a binary kind's groups alone, ``"time+imu"``,
        where a log has one kind of them); default: per log, the attitude kind with
        most records.
    allow_no_checksum : bool, default False
        Accept messages sent with checksums off (``*XX``).
    fields : {"all"}, optional
        ``"all"``: also every field of the ``message`` kind, named with its unit
        (``yaw_deg``, ``mag_x_Gauss``), as ``--fields all``; needs ``message``.

    Returns
    -------
    list of LogSummary
        One per log, in the order of ``paths``: ``path``, ``output`` (the file
        written), ``message``, ``records``, ``rejected_runs`` and ``rejected_bytes``
        (what the parser rejected in the whole log). A log that could not be
        converted (missing, empty, unreadable, without attitude records, output not
        writable) has ``output`` and the counts None and ``error`` saying why; no log
        is left out. ``pandas.DataFrame(summaries)`` makes a table of them.

    Raises
    ------
    ValueError
        For an unknown output in ``to`` or ``fields`` other than ``"all"``, or two
        logs that would write the same file.

    Examples
    --------
    >>> import shutil, tempfile
    >>> from pathlib import Path
    >>> from quatnav import simulate
    >>> import quatnav.dask as qd
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / "flight.log").write_text(simulate.recording(2.0, 50.0, seed=3))
    >>> done = qd.convert_logs(
    ...     [folder / "flight.log", folder / "lost.log"], folder / "out", scheduler="synchronous"
    ... )
    >>> [(Path(s.path).name, s.message, s.records, s.rejected_runs) for s in done]
    [('flight.log', 'YMR', 100, 0), ('lost.log', None, None, None)]
    >>> done[1].error.endswith("no such file")
    True
    >>> import pandas as pd
    >>> list(pd.read_parquet(done[0].output).columns)[:5]
    ['line', 'yaw_deg', 'pitch_deg', 'roll_deg', 'qx']
    >>> shutil.rmtree(folder)
    """
    outputs = outputs_of(to.split(",") if isinstance(to, str) else to, fields)
    logs = [os.fspath(p) for p in paths]
    targets = [os.path.join(os.fspath(out_dir), f"{Path(p).stem}.parquet") for p in logs]
    clashes = sorted(t for t, k in Counter(targets).items() if k > 1)
    if clashes:
        raise ValueError(f"several logs would be written to {', '.join(clashes)}")
    tasks = [
        dask.delayed(_convert_task)(
            log, target, outputs, degrees, message, allow_no_checksum, fields
        )
        for log, target in zip(logs, targets, strict=True)
    ]
    return list(dask.compute(*tasks, scheduler=scheduler))
