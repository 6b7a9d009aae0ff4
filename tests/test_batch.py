"""The batch loops (the core's qn_*_n with vector code, split over threads).

Every element is the function of its own input alone: the result must not
depend, to the bit, on the number of threads, on where an element sits in the
array (a whole vector block or the padded tail), or on the memory layout.
Their accuracy is test_reference.py's business, through the same loops.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable, Iterator

import numpy as np
import pytest

import quatnav as qn
from quatnav import _ext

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
    elif kind == "ypr":
        x = rng.uniform(-4, 4, (n, 3))
        x[6::71, 0] = 1e7  # beyond the vector argument reduction
        x[7::67, 2] = np.inf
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
}
DTYPES = [np.float64, np.float32]


@pytest.fixture
def threads() -> Iterator[Callable[[int], None]]:
    yield qn.set_num_threads
    qn.set_num_threads(None)


def assert_bitwise(got: np.ndarray, expected: np.ndarray) -> None:
    assert got.dtype == expected.dtype and got.shape == expected.shape
    assert got.tobytes() == expected.tobytes()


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
    assert_bitwise(func(*(a[::-1] for a in args))[::-1], packed)
    out = np.empty((packed.shape[0], *packed.shape[1:-1], 2 * packed.shape[-1]), dtype)[..., ::2]
    func(*args, out=out)
    assert_bitwise(np.ascontiguousarray(out), packed)
    first = [a[:1] for a in args]
    broadcast = func(*(np.broadcast_to(f, a.shape) for f, a in zip(first, args, strict=True)))
    assert_bitwise(broadcast, np.broadcast_to(func(*first), packed.shape).copy())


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
            assert_bitwise(part, whole[start : start + n])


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
