"""Tests of quatnav._threads: the thread count of the batch loops, from
QUATNAV_NUM_THREADS or set_num_threads, and the batch code chosen for the CPU.

That the result does not depend on the thread count is test_gufunc.py's.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable

import pytest

import quatnav as qn
from quatnav import _ext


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
