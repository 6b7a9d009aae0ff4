"""Shared fixtures for the quatnav test suite.

Conventions under test (docs/CONVENTIONS.md): q = [x, y, z, w] scalar last,
v_body = C @ v_ref, yaw-pitch-roll 3-2-1.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

import quatnav as qn

#: Environment variable naming a folder laid out like shared/data/vectornav.
VECTORNAV_ENV = "QUATNAV_VECTORNAV_DATA"


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Map angles (or angle differences) into [-pi, pi)."""
    return (np.asarray(a, dtype=np.float64) + np.pi) % (2 * np.pi) - np.pi


def unit_quaternions(rng: np.random.Generator, n: int, dtype: type = np.float64) -> np.ndarray:
    """n quaternions uniform on SO(3) (normalised 4-D Gaussians), both signs of w.

    float32 results are rounded *after* normalising, so they are near-unit but
    their float64 value is exactly what the implementation sees.
    """
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.astype(dtype)


@pytest.fixture
def rng() -> np.random.Generator:
    """A fixed-seed generator: every run tests the same attitudes."""
    return np.random.default_rng(0x5EED_0A_02)


@pytest.fixture
def random_quats(rng: np.random.Generator) -> Callable[..., np.ndarray]:
    """Factory: random_quats(n, dtype=np.float64) -> (n, 4) unit quaternions."""

    def make(n: int, dtype: type = np.float64) -> np.ndarray:
        return unit_quaternions(rng, n, dtype)

    return make


@pytest.fixture(scope="session")
def angle_err() -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """|a - b| for angles, measured modulo 2*pi (so pi and -pi agree)."""

    def err(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.abs(wrap_angle(np.asarray(a, np.float64) - np.asarray(b, np.float64)))

    return err


@pytest.fixture(scope="session")
def quat_sign_err() -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """Row-wise max |a - s b| with s = +-1 chosen per row (q and -q are one attitude)."""

    def err(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a = np.asarray(a, np.float64)
        b = np.asarray(b, np.float64)
        plus = np.max(np.abs(a - b), axis=-1)
        minus = np.max(np.abs(a + b), axis=-1)
        return np.minimum(plus, minus)

    return err


@pytest.fixture(scope="session")
def vectornav_dir() -> Path:
    """The real-sensor data folder from $QUATNAV_VECTORNAV_DATA, else skip.

    The data is not part of the repository (shared/data/vectornav/README.md),
    so its absence is a skip with the reason shown by `pytest -rs`, never a
    failure and never a silent pass.
    """
    value = os.environ.get(VECTORNAV_ENV)
    if not value:
        pytest.skip(f"{VECTORNAV_ENV} is not set; point it at shared/data/vectornav")
    path = Path(value)
    if not path.is_dir():
        pytest.skip(f"{VECTORNAV_ENV}={value!r} is not a directory")
    return path


@pytest.fixture
def threads() -> Iterator[Callable[[int], None]]:
    """quatnav.set_num_threads, with the default restored after the test."""
    yield qn.set_num_threads
    qn.set_num_threads(None)
