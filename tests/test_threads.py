"""Tests of quatnav._threads: the thread count of the batch loops, from
QUATNAV_NUM_THREADS or set_num_threads, and the batch code chosen for the CPU.

Then the same results from threads at once (gufuncs, log readers, stream parsers)
while the count changes, and a parser shared by two threads.
"""

from __future__ import annotations

import contextlib
import gc
import io
import itertools
import os
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest

import quatnav as qn
import quatnav.vn as vn
from quatnav import _ext


def _while_the_count_changes(
    counts: list[int], pause: float, work: list[Callable[[], None]]
) -> None:
    """Runs each of ``work`` on a thread of its own while another sets the thread count
    to ``counts`` over and over (``pause`` seconds apart), until all of them are done."""
    stop = threading.Event()

    def change_threads() -> None:
        for n in itertools.cycle(counts):
            if stop.is_set():
                return
            qn.set_num_threads(n)
            time.sleep(pause)

    changer = threading.Thread(target=change_threads)
    workers = [threading.Thread(target=w) for w in work]
    changer.start()
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    stop.set()
    changer.join()


def test_batch_isa_and_threads_from_the_environment() -> None:
    assert _ext.batch_isa() in {"avx512", "avx2+fma", "neon", "scalar"}
    code = "import quatnav as qn; print(qn.get_num_threads(), qn.quat_to_ypr([0, 0, 0, 1]))"
    env = dict(os.environ, QUATNAV_NUM_THREADS="3")
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.split()[0] == "3"


def test_set_num_threads_checks_its_argument(threads: Callable[[int], None]) -> None:
    with pytest.raises(ValueError):
        threads(0)
    with pytest.raises(ValueError):
        _ext.set_num_threads(0)
    threads(1)
    assert qn.get_num_threads() == 1


# ---- many threads at once, with the thread count changing under them ----

#: Elements per gufunc call: several of the team's pieces (65536 elements) each.
_BATCH = 200_000


def _log_bytes() -> tuple[bytes, bytes]:
    """An ASCII log and a binary one, each larger than a parse piece (512 kB) so that
    `vn.read` shares it out, with a damaged record now and then."""
    rng = np.random.default_rng(13)
    q = qn.random(2000, rng)
    ascii_records = [vn.format_ascii("QTN", v, "crc" if k % 2 else "xor") for k, v in enumerate(q)]
    ascii_records[7] = ascii_records[7].replace("*", "0*")
    ascii_block = "".join(ascii_records).encode()
    binary_records = [
        vn.format_binary({"common.time_startup": k * 10**7, "common.quaternion": v})
        for k, v in enumerate(q)
    ]
    binary_block = b"".join(binary_records) + b"\xfa\x01junk"
    return ascii_block * (1_200_000 // len(ascii_block) + 1), binary_block * (
        1_200_000 // len(binary_block) + 1
    )


def _same_log(a: vn.Log, b: vn.Log) -> bool:
    return (
        a.messages.keys() == b.messages.keys()
        and all(a.messages[k].tobytes() == b.messages[k].tobytes() for k in a.messages)
        and a.rejected.tobytes() == b.rejected.tobytes()
    )


def _messages(data: bytes) -> list[vn.Record]:
    return list(vn.iter_messages(io.BytesIO(data), chunk_size=65536))


def test_threads_at_once_give_the_single_thread_results(
    threads: Callable[[int], None], random_quats: Callable[..., np.ndarray]
) -> None:
    """Gufuncs in float32 and float64, `vn.read` of ASCII and binary logs (default and
    explicit threads) and `vn.iter_messages`, each on threads of its own while one more
    keeps changing `set_num_threads`: every result is the single-threaded one, bit for bit."""
    ascii_log, binary_log = _log_bytes()
    inputs = {
        dtype: (random_quats(_BATCH, dtype), random_quats(_BATCH, dtype))
        for dtype in (np.float32, np.float64)
    }
    gufuncs: list[tuple[str, Callable[..., np.ndarray], int]] = [
        ("quat_to_ypr", qn.quat_to_ypr, 1),
        ("quat_to_dcm", qn.quat_to_dcm, 1),
        ("multiply", qn.multiply, 2),
    ]
    tasks: dict[str, Callable[[], Any]] = {}
    for name, fn, arity in gufuncs:
        for dtype, (p, q) in inputs.items():
            args = (p, q)[:arity]
            tasks[f"{name} {dtype.__name__}"] = lambda fn=fn, args=args: fn(*args).tobytes()
    tasks["read ascii"] = lambda: vn.read(ascii_log)
    tasks["read binary, 3 threads"] = lambda: vn.read(binary_log, threads=3)
    tasks["read binary"] = lambda: vn.read(binary_log)
    tasks["read ascii, 2 threads"] = lambda: vn.read(ascii_log, threads=2)
    small = ascii_log[:20_000] + binary_log[:20_000]
    tasks["iter_messages"] = lambda: _messages(small)

    threads(1)
    expected = {name: task() for name, task in tasks.items()}
    assert len(expected["read ascii"].messages["QTN"]) > 1000
    assert len(expected["read binary"].messages) == 1
    assert len(expected["read ascii"].rejected) > 0

    failures: list[str] = []

    def run(name: str) -> None:
        try:
            for _ in range(4):
                got = tasks[name]()
                same = (
                    _same_log(got, expected[name])
                    if name.startswith("read")
                    else got == expected[name]
                )
                if not same:
                    failures.append(name)
        except Exception as e:  # reported as a failure below
            failures.append(f"{name}: {e!r}")

    _while_the_count_changes(
        [1, 2, 7, 3, 64, 1, 4, 2], 0.0005, [lambda name=name: run(name) for name in tasks]
    )
    assert failures == []


def test_the_count_changing_under_running_loops(
    threads: Callable[[int], None], random_quats: Callable[..., np.ndarray]
) -> None:
    """Each loop takes the thread count once and sizes its own team from it, so
    changing the count as fast as Python can, while two threads run team loops one
    after another, changes no bit of their results."""
    q = random_quats(_BATCH, np.float32)
    threads(1)
    expected = qn.quat_to_ypr(q).tobytes()
    wrong: list[int] = []

    def run() -> None:
        wrong.extend(k for k in range(60) if qn.quat_to_ypr(q).tobytes() != expected)

    _while_the_count_changes([2, 64, 1, 5, 3, 8], 0.0, [run, run])
    assert wrong == []


# ---- one parser shared by two threads ----


@contextlib.contextmanager
def _collector_calls(callback: Callable[[], None]) -> Iterator[None]:
    """callback() at (nearly) every allocation: the garbage collector runs on each
    and calls it, which is how a feed's events let other Python code run."""
    threshold = gc.get_threshold()

    def on_collect(phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            callback()

    # a full collection empties the free lists (of tuples, floats, ...), whose reuse does not
    # count as an allocation for the collector: else what ran before decides whether it runs
    gc.collect()
    gc.callbacks.append(on_collect)
    gc.set_threshold(1)
    try:
        yield
    finally:
        gc.set_threshold(*threshold)
        gc.callbacks.remove(on_collect)


def test_a_stream_entered_again_during_feed_raises() -> None:
    """Python code that runs inside a feed (here a collector callback) cannot enter the
    same VnStream: RuntimeError, and the outer feed finishes as if nothing happened."""
    record = vn.format_ascii("YPR", [1.0, 2.0, 3.0]).encode()
    stream = _ext.VnStream()
    errors: list[str] = []

    def feed_again() -> None:
        try:
            stream.feed(record)
        except RuntimeError as e:
            errors.append(str(e))

    with _collector_calls(feed_again):
        events = stream.feed(record * 50)
    assert errors and set(errors) == {"VnStream is in use by another thread"}
    events += stream.finish()  # the last sentence waits for what follows its checksum
    assert [(e[0], e[3], e[4]) for e in events] == [
        ("ascii", (1.0, 2.0, 3.0), k * len(record)) for k in range(50)
    ]


def _share(feed: Callable[[bytes], Any], chunk: bytes, calls: int) -> int:
    """feed(chunk) `calls` times from each of two threads at once, the GIL passed at
    every allocation; returns how many calls went through. Any other outcome than
    success or RuntimeError "... is in use" fails the test."""
    done = [0, 0]
    unexpected: list[str] = []

    def run(k: int) -> None:
        for _ in range(calls):
            try:
                feed(chunk)
                done[k] += 1
            except RuntimeError as e:
                if "is in use" not in str(e):
                    unexpected.append(repr(e))

    with _collector_calls(lambda: time.sleep(0)):
        pair = [threading.Thread(target=run, args=(k,)) for k in range(2)]
        for t in pair:
            t.start()
        for t in pair:
            t.join()
    assert unexpected == []
    return sum(done)


def test_a_shared_stream_gives_whole_calls_or_in_use() -> None:
    """Two threads feeding one VnStream: each call that succeeds parsed its chunk whole,
    so the events are those of one stream fed that many chunks, in order."""
    chunk = b"".join(
        vn.format_ascii("QTN", q).encode() for q in qn.random(20, np.random.default_rng(5))
    )
    shared = _ext.VnStream()
    events: list[tuple[Any, ...]] = []
    fed = _share(lambda c: events.extend(shared.feed(c)), chunk, 30)
    assert 30 <= fed <= 60
    alone = _ext.VnStream()
    expected = [e for _ in range(fed) for e in alone.feed(chunk)]
    assert repr(sorted(events, key=lambda e: e[4])) == repr(expected)  # NaN trailers too


def test_a_shared_reader_gives_whole_calls_or_in_use() -> None:
    """Two threads feeding one VnReader (whose feed parses without the GIL): the rows
    are those of one reader fed as many chunks as went through."""
    chunk = b"".join(
        vn.format_binary({"common.time_startup": k, "common.quaternion": q})
        for k, q in enumerate(qn.random(15_000, np.random.default_rng(6)))
    )
    shared = _ext.VnReader(False, 2)
    fed = _share(shared.feed, chunk, 6)
    assert 6 <= fed <= 12
    alone = _ext.VnReader(False, 1)
    for _ in range(fed):
        alone.feed(chunk)
    got, expected = shared.finish(), alone.finish()
    assert got["rejected"].tobytes() == expected["rejected"].tobytes()
    assert [rows.tobytes() for _, _, rows, _ in got["binary"]] == [
        rows.tobytes() for _, _, rows, _ in expected["binary"]
    ]
