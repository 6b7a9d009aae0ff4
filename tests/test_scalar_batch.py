"""The gufuncs of the batch functions give the bits of the C single-value functions.

The binding reaches the single-value qn_quat_to_euler and qn_euler_to_quat through the
24-sequence gufuncs (one element at a time), and the batch qn_quat_to_ypr_n and
qn_ypr_to_quat_n (vector code, on several threads) through quat_to_ypr and ypr_to_quat;
"ZYX" is yaw, pitch, roll, so the two must agree bit for bit, on the reference inputs and
on random ones of every kind. The other batch functions have no single-value gufunc: the
C test c/tests/attitude/test_scalar_batch.h checks them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

import quatnav as qn
from quatnav import _ext

DATA = Path(__file__).parent / "reference" / "data"
DTYPES = [np.float64, np.float32]
N = 200_000


@pytest.fixture
def threads() -> Iterator[Callable[[int], None]]:
    yield qn.set_num_threads
    qn.set_num_threads(None)


def reference_inputs(name: str, count: int) -> np.ndarray:
    """The first `count` numbers after the label of each row of a reference table."""
    rows = [
        line.split()[1 : 1 + count]
        for line in (DATA / f"{name}.txt").read_text().splitlines()
        if line and not line.startswith("#")
    ]
    return np.array(rows, dtype=np.float64)


def random_quats(rng: np.random.Generator, n: int, dtype: type) -> np.ndarray:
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


def random_angles(rng: np.random.Generator, n: int, dtype: type) -> np.ndarray:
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
    "quat_to_ypr": (_ext.quat_to_ypr, _ext.quat_to_euler["ZYX"], 4, random_quats),
    "ypr_to_quat": (_ext.ypr_to_quat, _ext.euler_to_quat["ZYX"], 3, random_angles),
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
    x = np.concatenate([reference_inputs(name, nin), random_inputs(rng, N, dtype)])
    with np.errstate(over="ignore", invalid="ignore"):  # reference rows beyond float32: inf
        x = x.astype(dtype)
        assert batch(x).tobytes() == single(x).tobytes()
