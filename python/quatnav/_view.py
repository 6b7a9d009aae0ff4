"""A recorded attitude replayed in 3D: one self-contained HTML page (plotly, offline).

The page shows a simple vehicle with its body axes (x forward, y right, z down) over a
NED reference grid with north marked, turning as the log did, beside yaw, pitch, roll
and body-rate plots whose cursors follow the replay; play/pause, speed, a time slider,
and a click on a plot seeks there. Everything it needs is inside the file: plotly's
JavaScript bundle (from the plotly Python package), the samples, and a small script
(``_view.js``) that only moves the body and the cursors.

The body is placed with quatnav's own `to_ref`: a body point ``p`` is drawn in NED at
``quat_to_dcm(q).T @ p``; the page holds each sample's body axes in NED
(``to_ref(q, eye(3))``) and sums them, weighted by the point's body coordinates.
"""

from __future__ import annotations

import base64
import html
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _attitude, _operations, vn
from ._convert import QUAT, RATE, YPR, UsageError, at_rate, choose, read_log, table, times

__all__ = ["View", "view"]

#: Most samples a page holds (`decimate`): a page of at most about 8 MB, 4.7 MB of it plotly.js.
MAX_SAMPLES = 20_000

_SCRIPT = Path(__file__).with_name("_view.js")

# the vehicle, in body axes (x forward, y right, z down): a dart, its fin up (-z)
_HULL = np.array(
    [
        [1.0, 0.0, 0.0],  # nose
        [-0.6, -0.8, 0.0],  # left wing tip
        [-0.35, 0.0, 0.0],  # tail
        [-0.6, 0.8, 0.0],  # right wing tip
        [-0.1, 0.0, 0.0],  # fin front
        [-0.6, 0.0, -0.45],  # fin top
    ]
)
_FACES = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 2]])  # left wing, right wing, fin
_FACE_COLORS = ["#9aa7b8", "#9aa7b8", "#e38d2c"]
_AXIS_LENGTH = 1.3
_AXIS_COLORS = {"x": "#d62728", "y": "#2ca02c", "z": "#1f77b4"}
_GRID_DOWN = 1.45  # the reference grid's plane, below the body
_HALF_WIDTH = 1.6  # of the scene's cube


@dataclass(frozen=True)
class View:
    """A replay page: its HTML, what it shows, and where it was written.

    In Jupyter it displays inline (an iframe holding the page).

    Attributes
    ----------
    html : str
        The whole page, self-contained.
    shown, total : int
        Samples on the page, and in the input (``shown < total`` when decimated).
    title : str
        The page's title.
    path : pathlib.Path or None
        The file written, if any.
    """

    html: str = field(repr=False)
    shown: int
    total: int
    title: str
    path: Path | None = None

    def _repr_html_(self) -> str:
        return (
            f'<iframe srcdoc="{html.escape(self.html, quote=True)}" '
            'style="width: 100%; height: 640px; border: none"></iframe>'
        )


def _run_size(n: int, channels: int, max_samples: int) -> int:
    """The samples of each run of `decimate`."""
    return -(-n // ((max_samples - 1) // (1 + 2 * channels)))


def decimate(channels: np.ndarray, max_samples: int = MAX_SAMPLES) -> np.ndarray:
    """The indices of the samples a page keeps: all of them, or each run's extremes.

    Parameters
    ----------
    channels : ndarray, shape (c, n)
        The plotted channels, sample by sample.
    max_samples : int
        The most indices returned.

    Returns
    -------
    ndarray of int, shape (m,)
        Increasing sample indices, ``m <= max_samples``: ``arange(n)`` when ``n <=
        max_samples``. Otherwise the samples are cut into ``r = ceil(n / s)`` runs of
        ``s = ceil(n / ((max_samples - 1) // (1 + 2c)))`` consecutive samples; each run
        keeps its first sample and, per channel, its first samples of least and of
        greatest value; the last sample is kept too. So every peak of every channel
        stays on the page.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([[0.0, 5, 1, 2, -3, 4, 0, 1, 0, 0]])
    >>> decimate(x, 7)  # two runs of 5: first, min and max of each, and the last
    array([0, 1, 4, 5, 6, 9])
    """
    c, n = channels.shape
    per_run = 1 + 2 * c
    if max_samples < per_run + 1:
        raise ValueError(f"max_samples must be at least {per_run + 1} for {c} channels")
    if n <= max_samples:
        return np.arange(n)
    size = _run_size(n, c, max_samples)
    runs = -(-n // size)
    # padded with the last value, which argmin and argmax find first where it really is
    blocks = np.pad(channels, ((0, 0), (0, runs * size - n)), mode="edge").reshape(c, runs, size)
    starts = np.arange(runs) * size
    extremes = starts + np.concatenate([blocks.argmin(axis=2), blocks.argmax(axis=2)])
    return np.unique(np.concatenate([starts, extremes.ravel(), [n - 1]]))


@dataclass(frozen=True)
class _Samples:
    """What a page replays: times [s], quaternions, plotted channels in display units."""

    t: np.ndarray
    q: np.ndarray
    channels: np.ndarray  # (3 or 6, n): yaw, pitch, roll, then body rates x, y, z
    what: str  # the title's start
    time_label: str


def _plotly() -> Any:
    try:
        import plotly.graph_objects as go
        import plotly.io
        import plotly.offline
        from plotly.subplots import make_subplots
    except ImportError as e:
        raise UsageError("view needs plotly (pip install quatnav[view])") from e
    return go, plotly.io, plotly.offline, make_subplots


def _from_log(log: vn.Log, name: str, message: str | None, rate: float, degrees: bool) -> _Samples:
    kind = choose(log, message)
    records = log.messages[kind]
    cols = table(records, ["ypr", "quat"], degrees)  # yaw, pitch, roll as printed
    unit = "deg" if degrees else "rad"
    channels = np.stack([cols[f"{a}_{unit}"] for a in YPR])
    q = np.column_stack([cols[c] for c in QUAT])
    if all(f in (records.dtype.names or ()) for f in RATE):
        rates = np.stack([records[f] for f in RATE]).astype(np.float64)
        channels = np.concatenate([channels, np.degrees(rates) if degrees else rates])
    t, label = times(log.time(kind), len(records), rate)
    return _Samples(t, q, channels, f"{name}: {kind}, {len(records)} records", label)


def _from_arrays(
    q: ArrayLike, t: ArrayLike | None, rates: ArrayLike | None, rate: float, degrees: bool
) -> _Samples:
    q = np.asarray(q, dtype=np.float64)
    if q.ndim != 2 or q.shape[1] != 4 or len(q) == 0:
        raise UsageError(f"quaternions must be an (n, 4) array, n >= 1, not of shape {q.shape}")
    channels = _attitude.quat_to_ypr(q, degrees=degrees).T
    if rates is not None:
        omega = np.asarray(rates, dtype=np.float64)
        if omega.shape != (len(q), 3):
            raise UsageError(f"rates must be of shape {(len(q), 3)}, not {omega.shape}")
        channels = np.concatenate([channels, (np.degrees(omega) if degrees else omega).T])
    if t is None:
        if not (np.isfinite(rate) and rate > 0):
            raise UsageError(f"the sample rate must be a positive number, not {rate!r}")
        seconds, label = at_rate(len(q), rate)
    else:
        seconds, label = np.asarray(t, dtype=np.float64), "time [s]"
        if seconds.shape != (len(q),):
            raise UsageError(f"times must be of shape {(len(q),)}, not {seconds.shape}")
    return _Samples(seconds, q, channels, f"{len(q)} attitudes", label)


def _check(s: _Samples) -> None:
    bad = ~np.isfinite(s.q).all(axis=1) | (np.abs(s.q).max(axis=1) == 0)
    if bad.any():
        raise UsageError(
            f"{int(bad.sum())} quaternions are not finite or are zero, the first at sample "
            f"{int(np.argmax(bad))}"
        )
    if not np.isfinite(s.t).all():
        raise UsageError("the times must be finite")
    if (np.diff(s.t) < 0).any():
        raise UsageError(f"the times decrease at sample {int(np.argmax(np.diff(s.t) < 0)) + 1}")


def _base64(a: np.ndarray) -> str:
    """Little-endian float64 bytes, which the page reads as a Float64Array."""
    return base64.b64encode(np.ascontiguousarray(a, dtype="<f8").tobytes()).decode("ascii")


def _grid() -> tuple[list[float | None], list[float | None]]:
    """The reference grid's lines in the north-east plane: north and east coordinates."""
    n: list[float | None] = []
    e: list[float | None] = []
    ticks = np.linspace(-1.2, 1.2, 7).tolist()
    for c in ticks:
        n += [c, c, None, -1.2, 1.2, None]
        e += [-1.2, 1.2, None, c, c, None]
    return n, e


def _scene_figure(go: Any) -> Any:
    n, e = _grid()
    down = _GRID_DOWN
    traces = [
        go.Scatter3d(
            x=n,
            y=e,
            z=[None if v is None else down for v in n],
            mode="lines",
            line={"color": "#c8c8c8", "width": 2},
            name="NED grid",
            hoverinfo="skip",
        ),
        go.Scatter3d(
            x=[0, 1.5],
            y=[0, 0],
            z=[down, down],
            mode="lines+text",
            text=["", "N"],
            line={"color": "black", "width": 6},
            textfont={"size": 18, "color": "black"},
            name="north",
            hoverinfo="skip",
        ),
        go.Scatter3d(
            x=[0, 0],
            y=[0, 1.5],
            z=[down, down],
            mode="lines+text",
            text=["", "E"],
            line={"color": "#a0a0a0", "width": 3},
            textfont={"size": 14, "color": "#707070"},
            name="east",
            hoverinfo="skip",
        ),
        go.Mesh3d(
            x=_HULL[:, 0],
            y=_HULL[:, 1],
            z=_HULL[:, 2],
            i=_FACES[:, 0],
            j=_FACES[:, 1],
            k=_FACES[:, 2],
            facecolor=_FACE_COLORS,
            flatshading=True,
            name="body",
            hoverinfo="skip",
        ),
    ]
    for axis, color in _AXIS_COLORS.items():
        traces.append(
            go.Scatter3d(
                x=[0, 0],
                y=[0, 0],
                z=[0, 0],
                mode="lines+text",
                text=["", axis],
                line={"color": color, "width": 7},
                textfont={"color": color, "size": 16},
                name=f"body {axis}",
                hoverinfo="skip",
            )
        )
    half = [-_HALF_WIDTH, _HALF_WIDTH]
    # Drawn as the user expects NED: north forward, east right, down down. Plotly's scene is
    # right-handed with z up, so its z (down) is reversed, and its y (east) too: reversing
    # two axes is a rotation (180 degrees about north), reversing one would mirror the body.
    scene = {
        "xaxis": {"title": {"text": "north"}, "range": half, "showticklabels": False},
        "yaxis": {"title": {"text": "east"}, "range": half[::-1], "showticklabels": False},
        "zaxis": {"title": {"text": "down"}, "range": half[::-1], "showticklabels": False},
        "aspectmode": "cube",
        # from south-west, above; the camera's axes are the drawn ones (west is +y)
        "camera": {"eye": {"x": -1.9, "y": 0.7, "z": 0.55}, "up": {"x": 0, "y": 0, "z": 1}},
    }
    layout = {"scene": scene, "showlegend": False, "margin": {"l": 0, "r": 0, "t": 0, "b": 0}}
    return go.Figure(traces, layout)


def _plots_figure(go: Any, make_subplots: Any, s: _Samples, degrees: bool) -> Any:
    rows = len(s.channels) // 3
    fig = make_subplots(rows=rows, cols=1, shared_xaxes=True, vertical_spacing=0.08)
    names = ["yaw", "pitch", "roll", "x (roll axis)", "y (pitch axis)", "z (yaw axis)"]
    for c in range(len(s.channels)):  # x and y are the page's samples (_view.js)
        fig.add_trace(go.Scatter(name=names[c], mode="lines", line={"width": 1}), c // 3 + 1, 1)
    unit = "deg" if degrees else "rad"
    fig.update_yaxes(title_text=f"angle [{unit}]", row=1, col=1)
    if rows == 2:
        fig.update_yaxes(title_text=f"body rate [{unit}/s]", row=2, col=1)
    fig.update_xaxes(title_text=s.time_label, row=rows, col=1)
    fig.update_layout(
        hovermode="x",
        margin={"l": 60, "r": 10, "t": 30, "b": 50},
        legend={"orientation": "h", "x": 0, "y": 1.0, "yanchor": "bottom"},
    )
    return fig


def _json(value: Any) -> str:
    """JSON safe inside a <script> element."""
    return json.dumps(value, separators=(",", ":")).replace("</", "<\\/")


def view(
    source: str | os.PathLike[str] | vn.Log | ArrayLike,
    path: str | os.PathLike[str] | None = None,
    *,
    t: ArrayLike | None = None,
    rates: ArrayLike | None = None,
    message: str | None = None,
    sample_rate: float = 50.0,
    degrees: bool = True,
    allow_no_checksum: bool = False,
    max_samples: int = MAX_SAMPLES,
) -> View:
    """Replay a recorded attitude in 3D, beside its yaw, pitch, roll and body rates.

    Writes (with ``path``) and returns one self-contained HTML page that works offline:
    a vehicle with its body axes (x forward, y right, z down) turning over a NED grid
    with north marked, play/pause, speed and a time slider, and plots whose cursors
    follow the replay; a click on a plot seeks there. Built on plotly, whose JavaScript
    the page carries. In Jupyter the returned `View` displays inline.

    Parameters
    ----------
    source : path, quatnav.vn.Log or array_like, shape (n, 4)
        A VectorNav log (a file, or as `quatnav.vn.read` gives it), or quaternions in
        scalar-last order (x, y, z, w): the attitude of the body relative to NED.
    path : path, optional
        Where to write the page (``.html``).
    t : array_like, shape (n,), optional
        With quaternions: their times in seconds (non-decreasing); else
        ``arange(n) / sample_rate``.
    rates : array_like, shape (n, 3), optional
        With quaternions: body angular rates in rad/s, plotted below the angles.
    message : str, optional
        With a log: the kind to show (as `quatnav.vn.read` names it); default the
        attitude kind with most records.
    sample_rate : float, default 50
        In Hz, of samples without times (a log whose records carry none, or
        quaternions without ``t``).
    degrees : bool, default True
        Plot angles in degrees and rates in degrees per second, as the sensor prints
        angles; else radians and rad/s.
    allow_no_checksum : bool, default False
        With a log file: accept messages sent with checksums off (``*XX``).
    max_samples : int, default 20000
        The most samples the page holds. A longer input is decimated (`decimate`):
        cut into runs of consecutive samples, each keeping its first sample and the
        samples of least and greatest value of each plotted channel; the title then
        says "N of M samples shown".

    Returns
    -------
    View
        The page and what it shows.

    Raises
    ------
    quatnav._convert.UsageError
        (a ValueError) for a file that is no log, a log without attitude, arrays of the
        wrong shape, quaternions that are not finite or zero, times that are not finite
        or decrease, an unwritable ``path``, or a missing plotly.

    Notes
    -----
    The replay holds each sample's attitude until the next: at time ``t`` the body is
    drawn at the last sample at or before ``t``, each point ``p`` of it at
    ``to_ref(q, p) = quat_to_dcm(q).T @ p`` in NED. The page's ``window.quatnavView``
    has ``seek(t)``, ``play()``, ``pause()``, ``speed(x)`` and ``state()`` (the time,
    the sample, and the body's points as drawn), for scripts and tests.

    Examples
    --------
    >>> import numpy as np, quatnav as qn
    >>> t = np.linspace(0, 10, 501)
    >>> q = qn.ypr_to_quat(np.column_stack([36 * t, 0 * t, 0 * t]), degrees=True)
    >>> page = qn.view(q, t=t)
    >>> page.shown, page.total, page.title
    (501, 501, '501 attitudes')
    >>> page = qn.view(q, t=t, max_samples=101)  # 14 runs of 36 samples
    >>> page.shown, page.title[:40]
    (29, '501 attitudes; 29 of 501 samples shown (')
    """
    go, pio, offline, make_subplots = _plotly()
    if isinstance(source, vn.Log):
        samples = _from_log(source, "log", message, sample_rate, degrees)
    elif isinstance(source, (str, os.PathLike)):
        log = read_log(source, allow_no_checksum)
        samples = _from_log(log, Path(source).name, message, sample_rate, degrees)
    else:
        samples = _from_arrays(source, t, rates, sample_rate, degrees)
    _check(samples)
    try:
        keep = decimate(samples.channels, max_samples)
    except ValueError as e:
        raise UsageError(str(e)) from e
    total, shown = len(samples.t), len(keep)
    title = samples.what
    if shown < total:
        size = _run_size(total, len(samples.channels), max_samples)
        title += (
            f"; {shown} of {total} samples shown "
            f"(per {size} samples: first, least and greatest of each channel)"
        )
    page = _page(go, pio, offline, make_subplots, samples, keep, title, degrees)
    written = None
    if path is not None:
        written = Path(path)
        try:
            written.write_text(page, encoding="utf-8")
        except OSError as e:
            raise UsageError(f"cannot write {str(path)!r}: {e.strerror or e}") from e
    return View(page, shown, total, title, written)


def _page(
    go: Any,
    pio: Any,
    offline: Any,
    make_subplots: Any,
    s: _Samples,
    keep: np.ndarray,
    title: str,
    degrees: bool,
) -> str:
    # each kept sample's body axes in NED: row i is body axis i, to_ref(q, e_i)
    axes = _operations.to_ref(s.q[keep, None, :], np.eye(3))
    body = [{"trace": 3, "points": _HULL.tolist()}]
    body += [
        {"trace": 4 + i, "points": [[0.0, 0.0, 0.0], (_AXIS_LENGTH * np.eye(3)[i]).tolist()]}
        for i in range(3)
    ]
    unit = ("°", "°/s") if degrees else (" rad", " rad/s")
    data = {
        "title": title,
        "t": _base64(s.t[keep]),
        "axes": _base64(axes),
        "columns": [_base64(c[keep]) for c in s.channels],
        "names": ["yaw", "pitch", "roll", "ωx", "ωy", "ωz"][: len(s.channels)],
        "units": [unit[0]] * 3 + [unit[1]] * (len(s.channels) - 3),
        "body": body,
        "scene": json.loads(pio.to_json(_scene_figure(go))),
        "plots": json.loads(pio.to_json(_plots_figure(go, make_subplots, s, degrees))),
        # the plots' subplots and x axes, where _view.js draws the cursors
        "subplots": [["xy", "xaxis"], ["x2y2", "xaxis2"]][: len(s.channels) // 3],
        "config": {"displaylogo": False, "responsive": True},
    }
    return "".join(
        [
            _HEAD.replace("TITLE", html.escape(title)),
            f"<script>{offline.get_plotlyjs()}</script>\n",
            f'<script type="application/json" id="quatnav-data">{_json(data)}</script>\n',
            f"<script>{_SCRIPT.read_text(encoding='utf-8')}</script>\n</body>\n</html>\n",
        ]
    )


_HEAD = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>TITLE</title>
<style>
body { font-family: sans-serif; margin: 8px 12px; }
h1 { font-size: 15px; font-weight: normal; margin: 0 0 6px; }
#controls { display: flex; gap: 10px; align-items: center; font-size: 14px; }
#slider { flex: 1; }
#readout { font-family: monospace; white-space: pre; }
#main { display: flex; height: 560px; }
#scene { width: 42%; }
#plots { flex: 1; }
.cursor { position: absolute; border-left: 1.5px solid black; pointer-events: none; }
</style>
</head>
<body>
<h1>TITLE</h1>
<div id="controls">
<button id="play" type="button">play</button>
<label>speed <select id="speed">
<option>0.1</option><option>0.25</option><option>0.5</option><option selected>1</option>
<option>2</option><option>5</option><option>10</option><option>30</option><option>100</option>
</select>×</label>
<input id="slider" type="range" step="any">
<span id="readout"></span>
</div>
<div id="main"><div id="scene"></div><div id="plots"></div></div>
"""
