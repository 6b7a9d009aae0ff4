"""quatnav view: the offline replay page, and the attitude it draws in a real browser.

The browser tests drive headless Chromium (Debian packages ``chromium`` and
``chromium-driver``) with selenium: they seek and play the page and read the body's
points back as drawn, which must be the log's attitude at those times.
"""

from __future__ import annotations

import html
import io
import re
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import quatnav as qn
import quatnav.vn as vn
from quatnav import simulate
from quatnav._convert import UsageError, attitude_of
from quatnav._view import MAX_SAMPLES, decimate
from quatnav.cli import main

pytest.importorskip("plotly", reason="quatnav view needs plotly (pip install quatnav[view])")

SAMPLE = Path(__file__).resolve().parents[1] / "examples" / "data" / "sample-vn100-ymr.log"
CHROMIUM, CHROMEDRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")
MIB = 1 << 20


def coning(n: int, rate: float = 100.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times, quaternions and body rates of a coning motion (tests/helpers' analytic one)."""
    t = np.arange(n) / rate
    alpha, omega = np.radians(20), 2 * np.pi * 0.5
    s = np.sin(alpha / 2)
    q = np.column_stack(
        [0 * t, s * np.cos(omega * t), s * np.sin(omega * t), np.full(n, np.cos(alpha / 2))]
    )
    w = np.column_stack(
        [
            np.full(n, -2 * omega * s**2),
            -omega * np.sin(alpha) * np.sin(omega * t),
            omega * np.sin(alpha) * np.cos(omega * t),
        ]
    )
    return t, q, w


def sources(page: str) -> list[str]:
    """Every src or href of the page's own elements (not of the text its scripts hold)."""
    elements = re.sub(r"(<script[^>]*>).*?</script>", r"\1</script>", page, flags=re.S)
    return re.findall(r"<[a-z]+\s[^>]*?(?:src|href)\s*=\s*[\"']?([^\"' >]+)", elements, re.I)


# --- the page, without a browser -----------------------------------------------------------


def test_page_is_self_contained() -> None:
    t, q, w = coning(500)
    page = qn.view(q, t=t, rates=w)
    assert sources(page.html) == []  # plotly.js and the data are inline
    assert page.html.count("<script") == 3  # plotly.js, the samples, the replay
    assert "Plotly.newPlot" in page.html and "window.quatnavView" in page.html
    assert (page.shown, page.total, page.title) == (500, 500, "500 attitudes")
    assert page.path is None
    frame = re.fullmatch(r'<iframe srcdoc="([^"]*)" style="[^"]*"></iframe>', page._repr_html_())
    assert frame is not None and html.unescape(frame[1]) == page.html  # Jupyter shows it
    assert repr(page) == "View(shown=500, total=500, title='500 attitudes', path=None)"


def test_page_of_a_long_log_is_decimated_and_small(tmp_path: Path) -> None:
    # random attitudes and rates: every run's extremes are distinct samples (the worst case)
    rng = np.random.default_rng(3)
    q, w = qn.random(300_000, rng=rng), rng.standard_normal((300_000, 3))
    page = qn.view(q, tmp_path / "long.html", t=np.arange(300_000) / 800, rates=w)
    assert 19_000 < page.shown <= MAX_SAMPLES and page.total == 300_000
    assert f"; {page.shown} of 300000 samples shown (per 196 samples:" in page.title
    assert f"<title>{page.title}</title>" in page.html
    size = (tmp_path / "long.html").stat().st_size
    assert size == len(page.html.encode()) and size < 10 * MIB  # for any length
    # a smooth motion keeps fewer: its runs' extremes are mostly their ends
    t, q, w = coning(300_000, rate=800.0)
    assert qn.view(q, t=t, rates=w).shown == 4531


def test_view_loads_on_first_use() -> None:
    """``import quatnav`` does not load the page's code, the log readers or plotly."""
    import subprocess

    code = (
        "import sys, quatnav; before = {'quatnav._view', 'quatnav.vn', 'plotly'} & set(sys.modules)"
        "; quatnav.view; print(sorted(before), 'quatnav._view' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout == "[] True\n"


def test_decimate_keeps_each_runs_extremes() -> None:
    rng = np.random.default_rng(5)
    x = rng.standard_normal((6, 100_003)).cumsum(axis=1)
    kept = decimate(x, 1000)
    size = -(-100_003 // (999 // 13))  # 76 runs of 1316 samples
    assert len(kept) <= 1000 and kept[0] == 0 and kept[-1] == 100_002
    assert np.all(np.diff(kept) > 0)
    for start in range(0, 100_003, size):
        run = x[:, start : start + size]
        for c in range(6):
            assert start + np.argmin(run[c]) in kept and start + np.argmax(run[c]) in kept
    np.testing.assert_array_equal(decimate(x[:, :1000], 1000), np.arange(1000))
    with pytest.raises(ValueError, match="at least 14 for 6 channels"):
        decimate(x, 13)


def test_page_of_a_log_shows_its_records(tmp_path: Path) -> None:
    log = vn.read(SAMPLE)
    page = qn.view(log, degrees=False)
    assert page.title == "log: YMR, 1500 records"
    assert "body rate [rad/s]" in page.html and "time [s] at 50 Hz" in page.html
    page = qn.view(SAMPLE, sample_rate=100)
    assert page.title == "sample-vn100-ymr.log: YMR, 1500 records"
    assert "angle [deg]" in page.html and "time [s] at 100 Hz" in page.html


@pytest.mark.parametrize(
    ("source", "kwargs", "error"),
    [
        (np.zeros((5, 3)), {}, r"must be an \(n, 4\) array, n >= 1, not of shape \(5, 3\)"),
        (np.zeros((0, 4)), {}, r"not of shape \(0, 4\)"),
        ([[0, 0, 0, 1], [np.nan, 0, 0, 1]], {}, "1 quaternions are not finite or are zero, the "),
        ([[0, 0, 0, 1], [0, 0, 0, 0]], {}, "first at sample 1"),
        ([[0, 0, 0, 1]] * 3, {"t": [0, 1]}, r"times must be of shape \(3,\), not \(2,\)"),
        ([[0, 0, 0, 1]] * 3, {"t": [0, 2, 1]}, "the times decrease at sample 2"),
        ([[0, 0, 0, 1]] * 3, {"t": [0, np.inf, 1]}, "the times must be finite"),
        ([[0, 0, 0, 1]] * 3, {"rates": np.zeros((3, 2))}, r"rates must be of shape \(3, 3\)"),
        ([[0, 0, 0, 1]] * 3, {"sample_rate": 0.0}, "sample rate must be a positive number"),
        ([[0, 0, 0, 1]] * 3, {"max_samples": 5}, "max_samples must be at least 8 for 3 channels"),
        ("/no/such.log", {}, "cannot read '/no/such.log': no such file"),
    ],
)
def test_bad_input_is_refused(source: Any, kwargs: dict[str, Any], error: str) -> None:
    with pytest.raises(UsageError, match=error):
        qn.view(source, **kwargs)


def test_cli_writes_the_page(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "view.html"
    assert main(["view", str(SAMPLE), "-o", str(out), "--radians"]) == 0
    assert "angle [rad]" in out.read_text()
    assert capsys.readouterr().err == f"{out}: sample-vn100-ymr.log: YMR, 1500 records\n"


@pytest.mark.parametrize(
    ("args", "error"),
    [
        (["{log}", "-o", "{tmp}/v.png"], "unknown output type '.png': use .html"),
        (["{log}", "-o", "{tmp}/no/v.html"], "the folder '{tmp}/no' does not exist"),
        (["{log}", "-o", "{tmp}/v.html", "--rate", "0"], "--rate must be a positive number"),
        (["{tmp}", "-o", "{tmp}/v.html"], "it is a folder, not a log file"),
        (["{log}", "-o", "{tmp}/v.html", "--message", "QMR"], "no QMR records (the log has: YMR)"),
    ],
)
def test_cli_errors(
    args: list[str], error: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["view"] + [a.format(log=SAMPLE, tmp=tmp_path) for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("quatnav: error: ") and err.count("\n") == 1
    assert error.format(tmp=tmp_path) in err
    assert not (tmp_path / "v.html").exists()


def test_cli_without_plotly(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "plotly", None)  # import plotly raises ImportError
    assert main(["view", str(SAMPLE), "-o", str(tmp_path / "v.html")]) == 2
    assert "view needs plotly (pip install quatnav[view])" in capsys.readouterr().err


# --- the page in headless Chromium ---------------------------------------------------------


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """One headless Chromium for the module (a session takes about a second to start)."""
    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        pytest.skip("no headless browser: install the Debian packages chromium, chromium-driver")
    webdriver = pytest.importorskip("selenium.webdriver")
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    # without the background-networking flags a closed network refuses its connections
    for flag in (
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--enable-unsafe-swiftshader",  # WebGL in software, without a GPU (our own page)
        "--window-size=1400,760",
        f"--user-data-dir={tmp_path_factory.mktemp('chromium')}",
    ):
        options.add_argument(flag)
    service = webdriver.ChromeService(executable_path=str(CHROMEDRIVER))
    driver = webdriver.Chrome(options=options, service=service)
    driver.set_script_timeout(30)
    try:
        yield driver
    finally:
        driver.quit()


def open_page(driver: Any, page: Path) -> None:
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get(page.as_uri())
    WebDriverWait(driver, 30).until(lambda d: d.execute_script("return !!window.quatnavView"))


def drawn_attitude(state: dict[str, Any]) -> np.ndarray:
    """The DCM of the body as drawn: each body point p is at C.T @ p in NED, so the points'
    body coordinates P and drawn coordinates N satisfy N = P @ C (least squares)."""
    body = np.array([p for part in state["body"] for p in part["points"]], dtype=float)
    ned = np.array(
        [np.column_stack([part["x"], part["y"], part["z"]]) for part in state["body"]],
        dtype=object,
    )
    drawn = np.concatenate(list(ned)).astype(float)
    C, *_ = np.linalg.lstsq(body, drawn, rcond=None)
    return C


@pytest.fixture(scope="module")
def replay(browser: Any, tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, vn.Log]:
    """The browser showing the page of 20 s of binary packets at 50 Hz (times in ns,
    float32 quaternions), and that log; opened once, as it takes seconds."""
    folder = tmp_path_factory.mktemp("view")
    log = folder / "sim.bin"
    log.write_bytes(simulate.binary_recording(20, 50, seed=2))
    page = folder / "view.html"
    assert main(["view", str(log), "-o", str(page)]) == 0
    open_page(browser, page)
    return browser, vn.read(log)


def test_browser_seeks_and_draws_the_logs_attitude(replay: tuple[Any, vn.Log]) -> None:
    browser, log = replay
    q, t = attitude_of(log.messages["common.0531"]), log.time("common.0531").elapsed
    for at in [0.0, 0.01, 3.21, 7.5, 19.98, 25.0]:
        state = browser.execute_script(f"quatnavView.seek({at}); return quatnavView.state()")
        k = int(np.searchsorted(t, min(at, t[-1]), side="right") - 1)
        assert state["sample"] == k and state["time"] == min(at, t[-1])
        np.testing.assert_allclose(
            state["cursors"], [state["time"]] * 2, atol=1e-3
        )  # drawn in pixels
        np.testing.assert_allclose(drawn_attitude(state), qn.quat_to_dcm(q[k]), atol=1e-6)


def test_browser_plays_and_click_seeks(replay: tuple[Any, vn.Log]) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    browser, log = replay
    q, t = attitude_of(log.messages["common.0531"]), log.time("common.0531").elapsed
    played = browser.execute_async_script(
        "const done = arguments[0]; const start = performance.now();"
        "quatnavView.seek(2); quatnavView.speed(5); quatnavView.play();"
        "const playing = quatnavView.state().playing;"
        "setTimeout(() => { quatnavView.pause(); const s = quatnavView.state();"
        "done({playing, s, seconds: (performance.now() - start) / 1000}); }, 500)"
    )
    state = played["s"]
    assert played["playing"] and not state["playing"]
    # 5x the real time, less the first frame (a frame takes longer on a slow machine)
    assert 2 < state["time"] <= min(2 + 5 * played["seconds"], t[-1])
    k = int(np.searchsorted(t, state["time"], side="right") - 1)
    assert state["sample"] == k
    np.testing.assert_allclose(drawn_attitude(state), qn.quat_to_dcm(q[k]), atol=1e-6)
    # a click in the middle of the angle plot seeks to about the middle of the log
    plot = browser.find_element(By.CSS_SELECTOR, "#plots .nsewdrag")
    ActionChains(browser).move_to_element(plot).click().perform()
    state = browser.execute_script("return quatnavView.state()")
    assert 5 < state["time"] < 15
    np.testing.assert_allclose(state["cursors"], [state["time"]] * 2, atol=1e-3)  # drawn in pixels


def test_browser_screenshot_is_not_blank(replay: tuple[Any, vn.Log], tmp_path: Path) -> None:
    import matplotlib.image

    browser = replay[0]
    browser.execute_async_script(
        "const done = arguments[0]; quatnavView.seek(12.5);"
        "requestAnimationFrame(() => requestAnimationFrame(() => done()))"
    )
    png = browser.get_screenshot_as_png()
    (tmp_path / "view.png").write_bytes(png)
    rgb = matplotlib.image.imread(io.BytesIO(png), format="png")[..., :3]
    height, width = rgb.shape[:2]
    scene = rgb[height // 8 :, : int(width * 0.42)]
    inked = (scene < 0.9).any(axis=2).mean()
    assert inked > 0.02  # the grid, the body and its axes
    red = (np.abs(scene - np.array([0xD6, 0x27, 0x28]) / 255).max(axis=2) < 0.1).sum()
    assert red > 50  # the body's x axis
