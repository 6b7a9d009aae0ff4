"""quatnav.dask: the gufuncs on dask arrays and convert_logs, on a real distributed cluster.

The cluster is a ``dask.distributed.LocalCluster`` of two worker processes with one
thread each, on the loopback interface. Every value computed there must equal,
bit for bit, what one numpy call in this process gives on the whole input.
"""

from __future__ import annotations

import hashlib
import inspect
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

import quatnav as qn
import quatnav.vn as vn
from quatnav import _ext, simulate
from quatnav.cli import main

dask = pytest.importorskip("dask")
da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("dask.distributed")
qd = pytest.importorskip("quatnav.dask")

# quatnav functions that are no array maps (nothing to do on dask arrays)
NOT_ARRAY_FUNCTIONS = {"get_num_threads", "set_num_threads", *qn._ON_FIRST_USE}


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            memory_limit="6GiB",
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal dtype, shape and bits (NaN payloads and the sign of zero included)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    kind = f"u{a.dtype.itemsize}"
    return bool(np.array_equal(a.view(kind), b.view(kind)))


def digest(block: np.ndarray) -> np.ndarray:
    """The BLAKE2b digest of a block's bytes, as a one-element array (for map_blocks)."""
    data = np.ascontiguousarray(block).view(np.uint8)
    return np.array([hashlib.blake2b(data).hexdigest()], dtype=object)


# -- the table ---------------------------------------------------------------------------


def test_every_gufunc_function_has_a_dask_version_or_a_reason() -> None:
    for name in qn.__all__:
        if name in NOT_ARRAY_FUNCTIONS:
            continue
        assert (name in qd.__all__) != (name in qd.UNSUPPORTED), name
    for name, reason in qd.UNSUPPORTED.items():
        with pytest.raises(AttributeError, match=reason[:30]):
            getattr(qd, name)


def test_table_signatures_are_the_gufuncs() -> None:
    """Where the numpy function calls a gufunc of the same name on its array arguments
    alone, the table's signature is that gufunc's (written with fixed sizes)."""
    checked = 0
    for name in qd.__all__:
        wrapper = getattr(qd, name)
        ext = getattr(_ext, name, None)
        if isinstance(ext, dict):  # one gufunc per Euler sequence, all of one signature
            ext = next(iter(ext.values()))
        if (
            hasattr(wrapper, "signature")
            and ext is not None
            and ext.nin == len(wrapper.signature.split("->")[0].split("),("))
        ):
            assert ext.signature == wrapper.signature, name
            checked += 1
    assert checked >= 18


def test_keywords_are_those_of_numpy() -> None:
    for name in qd.__all__:
        wrapper = getattr(qd, name)
        if not hasattr(wrapper, "signature"):
            continue
        numpy_params = [p for p in inspect.signature(getattr(qn, name)).parameters if p != "out"]
        assert list(inspect.signature(wrapper).parameters) == numpy_params, name


def test_core_axes_are_rechunked_and_loop_chunks_kept() -> None:
    q = da.ones((10, 4), chunks=(3, 1))
    ypr = qd.quat_to_ypr(q)
    assert ypr.chunks == ((3, 3, 3, 1), (3,))
    assert qd.quat_to_dcm(q).chunks == ((3, 3, 3, 1), (3,), (3,))


def test_errors_before_any_task() -> None:
    q = da.ones((10, 4), chunks=5)
    with pytest.raises(ValueError, match="core dimension"):
        qd.quat_to_ypr(da.ones((10, 3), chunks=5))
    with pytest.raises(TypeError, match="out"):
        qd.quat_to_ypr(q, out=np.empty((10, 3)))
    with pytest.raises(ValueError, match="'exp' or 'rk4'"):
        qd.propagate(q, da.ones((10, 3)), 0.1, method="euler")
    with pytest.raises(ValueError, match="exactly one of t"):
        qd.integrate(q[0], da.ones((10, 3)))
    with pytest.raises(TypeError, match="numpy array, not a dask one"):
        qd.mean(q, weights=da.ones(10))
    with pytest.raises(ValueError, match="leading axes"):
        qd.mean(q, axis=1)


def test_dtypes_follow_numpy() -> None:
    q = da.ones((4, 4), chunks=2)
    assert qd.quat_to_ypr(q.astype(np.float32)).dtype == np.float32
    assert qd.quat_to_ypr(q.astype(np.float32)).compute(scheduler="sync").dtype == np.float32
    assert qd.quat_to_ypr(q.astype(np.int64)).dtype == np.float64
    axis, angle = qd.quat_to_axis_angle(q.astype(np.float32))
    assert axis.dtype == angle.dtype == np.float32


# -- every function on the cluster -------------------------------------------------------


def _inputs(signature: str, rng: np.random.Generator, dtype: type) -> list[Any]:
    """Chunked random inputs for a table signature: 1001 loop elements in chunks of 500,
    series of 40, the first input's cores in chunks of 2 (so that they must be rechunked);
    3x3 inputs are rotation matrices plus noise."""
    args = []
    for k, arg in enumerate(signature.split("->")[0].split("),(")):
        core = [40 if d == "n" else int(d) for d in arg.strip("()").split(",") if d]
        x = rng.standard_normal((1001, *core))
        if core == [3, 3]:
            x = qn.quat_to_dcm(rng.standard_normal((1001, 4))) + 1e-3 * x
        elif not core:
            x = rng.uniform(-1.0, 2.0, 1001)  # slerp's t, propagate's dt, an angle
        split = 2 if k == 0 else -1
        args.append(da.from_array(x.astype(dtype), chunks=(500, *(split for _ in core))))
    return args


# keywords to run each function with: the defaults and the others (integrate needs t or dt)
KEYWORDS: dict[str, list[dict[str, Any]]] = {
    "quat_to_ypr": [{}, {"degrees": True}],
    "ypr_to_quat": [{}, {"degrees": True}],
    "ypr_to_dcm": [{}, {"degrees": True}],
    "dcm_to_ypr": [{}, {"degrees": True}],
    "dcm_to_quat": [{}, {"orthonormalize": True}],
    "normalize": [{}, {"canonical": True}],
    "propagate": [{}, {"method": "rk4"}],
    "apply_delta_theta": [{}, {"coning": False}],
    "align": [{}, {"weights": np.linspace(0.5, 2.0, 40)}],
    "integrate": [{"dt": 0.01}, {"t": np.cumsum(np.linspace(0.01, 0.02, 40))}],
    "quat_to_euler": [{"seq": "ZYX"}, {"seq": "xzx", "degrees": True}],
    "euler_to_quat": [{"seq": "XYZ"}, {"seq": "zyz", "degrees": True}],
    "gimbal_locked": [{"seq": "ZYX", "tol": 0.3}, {"seq": "zxz", "tol": 20.0, "degrees": True}],
    # DCM and Euler angles of any sequence
    "dcm_to_euler": [{"seq": "ZYX"}, {"seq": "yxy", "degrees": True}],
    "euler_to_dcm": [{"seq": "xyz"}, {"seq": "ZXZ", "degrees": True}],
}


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_every_function_on_the_cluster_is_numpy_bit_for_bit(client: Any, dtype: type) -> None:
    rng = np.random.default_rng(6)
    cases = []  # (what, lazy result, numpy's result)
    for name in qd.__all__:
        wrapper = getattr(qd, name)
        if not hasattr(wrapper, "signature"):
            continue
        for kw in KEYWORDS.get(name, [{}]):
            args = _inputs(wrapper.signature, rng, dtype)
            numpy_args = dask.compute(*args, scheduler="sync")
            cases.append(
                (f"{name} {kw}", wrapper(*args, **kw), getattr(qn, name)(*numpy_args, **kw))
            )
    q = da.from_array(rng.standard_normal((7, 300, 4)).astype(dtype), chunks=(2, 100, 2))
    numpy_q = q.compute(scheduler="sync")
    weights = rng.uniform(0, 1, 7)
    for kw in ({"axis": 1}, {"axis": 0, "weights": weights}, {"axis": -1}):
        cases.append((f"mean {kw}", qd.mean(q, **kw), qn.mean(numpy_q, **kw)))
    got = dask.compute(*(lazy for _, lazy, _ in cases), scheduler=client)
    for (what, _, expected), result in zip(cases, got, strict=True):
        if not isinstance(expected, tuple):
            expected, result = (expected,), (result,)
        for e, g in zip(expected, result, strict=True):
            assert same_bits(g, e), (what, dtype)


# -- ten million quaternions -------------------------------------------------------------

N = 10_000_000
CHUNK = 250_000  # blocks of 8 MB in, 18 MB out: the workers' allocator reuses them


def test_ten_million_quaternions_on_the_cluster(client: Any) -> None:
    """quat_to_ypr (degrees) and quat_to_dcm of 10^7 quaternions, made on the workers from
    a seeded random dask array, equal one numpy call here on the same 10^7, bit for bit.

    The workers send back a BLAKE2b digest of each output block rather than 960 MB of
    values; equal digests of every block are equal bits.
    """
    x = da.random.default_rng(2024).standard_normal((N, 4), chunks=(CHUNK, 4))
    ypr = qd.quat_to_ypr(x, degrees=True)
    dcm = qd.quat_to_dcm(x)
    digests = [
        ypr.map_blocks(digest, drop_axis=1, chunks=(1,), dtype=object),
        dcm.map_blocks(digest, drop_axis=[1, 2], chunks=(1,), dtype=object),
    ]
    futures = client.compute(digests)  # runs on the cluster while this process works

    # the same input here (the same seeded graph, computed without the cluster) and one
    # numpy call of each function on all of it; one buffer serves both outputs
    local = np.empty((N, 4))
    da.store(x, local, scheduler="sync")
    buffer = np.empty(N * 9)
    expected_ypr = qn.quat_to_ypr(local, degrees=True, out=buffer[: N * 3].reshape(N, 3))
    ypr_digests = [digest(expected_ypr[i : i + CHUNK])[0] for i in range(0, N, CHUNK)]
    expected_dcm = qn.quat_to_dcm(local, out=buffer.reshape(N, 3, 3))
    dcm_digests = [digest(expected_dcm[i : i + CHUNK])[0] for i in range(0, N, CHUNK)]

    got_ypr, got_dcm = client.gather(futures)
    assert len(got_ypr) == len(got_dcm) == N // CHUNK
    differ = [i for i, (g, e) in enumerate(zip(got_ypr, ypr_digests, strict=True)) if g != e]
    differ += [i for i, (g, e) in enumerate(zip(got_dcm, dcm_digests, strict=True)) if g != e]
    assert not differ, f"blocks {differ} differ from the single-process result"
    # and one block's values, compared directly
    first = qd.quat_to_dcm(x[:CHUNK]).compute()
    assert same_bits(first, expected_dcm[:CHUNK])
    assert -90 <= expected_ypr[:, 1].min() and expected_ypr[:, 1].max() <= 90


# -- a folder of logs --------------------------------------------------------------------


def dcm_packets(trajectory: tuple[np.ndarray, np.ndarray, np.ndarray]) -> bytes:
    """Binary packets whose attitude is a DCM only: converted, its quaternion and angles
    are computed from it."""
    t, q, omega = trajectory
    return b"".join(
        vn.format_binary(
            {
                "common.time_startup": round(ti * 1e9),
                "common.angular_rate": w,
                "attitude.dcm": qn.quat_to_dcm(qi),
            }
        )
        for ti, qi, w in zip(t, q, omega, strict=True)
    )


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """Simulated logs of every kind, and logs that cannot be converted."""
    d = tmp_path_factory.mktemp("logs")
    ymr = simulate.recording(40.0, 50.0, "YMR", seed=1)
    damaged = ymr.replace("$VNYMR", "$VNYMR;", 3).replace("*", "#", 2) + "\x00\x01junk"
    files = {
        "ymr.log": ymr.encode(),
        "qmr.log": simulate.recording(30.0, 40.0, "QMR", seed=2).encode(),
        "binary.bin": simulate.binary_recording(20.0, 50.0, seed=3),
        "dcm.bin": dcm_packets(simulate.trajectory(10.0, 20.0)),
        "damaged.log": damaged.encode(),
        "both.log": simulate.binary_recording(5.0, 20.0, seed=4)
        + simulate.recording(5.0, 10.0, "YMR", seed=4).encode(),
        "empty.log": b"",
        "no-attitude.log": b"hello\r\n" + vn.format_ascii("MAR", [0.0] * 9).encode(),
    }
    for name, data in files.items():
        (d / name).write_bytes(data)
    return [d / name for name in files] + [d / "missing.log"]


def test_convert_logs_on_the_cluster_is_quatnav_convert(
    client: Any, logs: list[Path], tmp_path: Path
) -> None:
    out = tmp_path / "parquet"
    summaries = qd.convert_logs(logs, out, scheduler=client)
    assert [s.path for s in summaries] == [str(p) for p in logs]
    for log, s in zip(logs, summaries, strict=True):
        reference = tmp_path / f"reference-{log.stem}.parquet"
        status = main(["convert", str(log), "-o", str(reference), "--to", "ypr,quat,rate"])
        if status != 0:  # quatnav convert refuses it: reported, nothing written
            assert s.output is None and s.records is None and s.error, s
            assert not (out / f"{log.stem}.parquet").exists()
            continue
        assert s.error is None and s.output == str(out / f"{log.stem}.parquet")
        got, expected = pd.read_parquet(s.output), pd.read_parquet(reference)
        assert list(got.columns) == list(expected.columns)
        read = vn.read(log)
        time = read.time(s.message)
        timed = ["time_startup_ns"] if time.source == "time_startup" else []
        first = ["line", *timed, "yaw_deg", "pitch_deg", "roll_deg"]
        assert list(got.columns)[: len(first)] == first
        if timed:  # the record's own time, exact
            assert got["time_startup_ns"].dtype == np.int64
            np.testing.assert_array_equal(got["time_startup_ns"], time.values)
        for column in got.columns:
            assert same_bits(got[column].to_numpy(), expected[column].to_numpy()), column
        assert s.records == len(got) == len(read.messages[s.message])
        assert s.rejected_runs == len(read.rejected)
        assert s.rejected_bytes == int(read.rejected["length"].sum())
    by_name = {Path(s.path).name: s for s in summaries}
    assert by_name["damaged.log"].rejected_runs > 0 and by_name["damaged.log"].records > 0
    # 100 packets against 50 lines: the packets' kind, named as vn.read names it
    assert by_name["both.log"].message == by_name["binary.bin"].message
    assert by_name["both.log"].message in vn.read(logs[2]).messages
    assert by_name["both.log"].records == 100
    assert by_name["dcm.bin"].records == 200 and by_name["dcm.bin"].error is None
    assert "is empty" in by_name["empty.log"].error
    assert "no such file" in by_name["missing.log"].error
    assert "no VectorNav records with attitude" in by_name["no-attitude.log"].error


def test_convert_logs_options_and_refusals(logs: list[Path], tmp_path: Path) -> None:
    ymr = logs[0]
    (s,) = qd.convert_logs([ymr], tmp_path, to="ypr,dcm", degrees=False, scheduler="sync")
    main(["convert", str(ymr), "-o", str(tmp_path / "ref.parquet"), "--to", "ypr,dcm", "--radians"])
    got, expected = pd.read_parquet(s.output), pd.read_parquet(tmp_path / "ref.parquet")
    assert list(got.columns) == ["line", "yaw_rad", "pitch_rad", "roll_rad"] + [
        f"c{i}{j}" for i in range(3) for j in range(3)
    ]
    assert all(same_bits(got[c].to_numpy(), expected[c].to_numpy()) for c in got.columns)
    (s,) = qd.convert_logs([ymr], tmp_path / "a" / "b", message="MAR", scheduler="sync")
    assert s.output is None and s.error.startswith("no MAR records")
    (s,) = qd.convert_logs([logs[1]], tmp_path, to=["rate", "quat"], scheduler="threads")
    assert list(pd.read_parquet(s.output).columns)[:2] == ["line", "rate_x_rad_s"]
    with pytest.raises(ValueError, match="outputs are a list"):
        qd.convert_logs([ymr], tmp_path, to=("ypr", "euler"))
    with pytest.raises(ValueError, match="several logs would be written to"):
        qd.convert_logs([ymr, ymr.with_suffix(".bin")], tmp_path)
    assert qd.convert_logs([], tmp_path) == []


def test_cluster_example_runs_locally(tmp_path: Path) -> None:
    example = Path(__file__).parents[1] / "examples" / "dask_cluster.py"
    command = [sys.executable, str(example), "--local", "--workers", "1", "-n", "20000"]
    run = subprocess.run(
        [*command, "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert "20000 attitudes in 1 blocks" in run.stdout
    assert len(list((tmp_path / "parquet").glob("*.parquet"))) == 6


def test_convert_logs_every_field_is_quatnav_convert(logs: list[Path], tmp_path: Path) -> None:
    """fields="all" writes what --message KIND --fields all writes, integers kept; a
    log without that kind, or no message, is reported."""
    binary = logs[2]
    (kind,) = vn.read(binary).messages
    summaries = qd.convert_logs(
        [binary, logs[0]], tmp_path / "out", to=(), message=kind, fields="all", scheduler="sync"
    )
    s, missing = summaries
    reference = tmp_path / "reference.parquet"
    args = ["convert", str(binary), "-o", str(reference), "--message", kind, "--fields", "all"]
    assert main(args) == 0
    got, expected = pd.read_parquet(s.output), pd.read_parquet(reference)
    pd.testing.assert_frame_equal(got, expected)
    assert list(got.columns[:3]) == ["line", "offset", "time_startup_ns"]
    assert got["time_startup_ns"].dtype == np.int64 and "mag_x_Gauss" in got.columns
    assert s.message == kind and s.records == 1000
    assert missing.output is None and missing.error.startswith(f"no {kind} records")
    (s,) = qd.convert_logs([binary], tmp_path, to=(), fields="all", scheduler="sync")
    assert s.error.startswith("--fields all needs --message KIND")
    with pytest.raises(ValueError, match="--fields takes 'all'"):
        qd.convert_logs([binary], tmp_path, fields="every")
    with pytest.raises(ValueError, match="outputs are a list"):
        qd.convert_logs([binary], tmp_path, to=())
