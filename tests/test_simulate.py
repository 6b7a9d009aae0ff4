"""quatnav simulate: the recording is what the sensor would print of the true motion."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import quatnav as qn
import quatnav.vn as vn
from quatnav import simulate

SAMPLE = Path(__file__).resolve().parents[1] / "examples" / "data" / "sample-vn100-ymr.log"


def test_shipped_sample_is_the_simulators() -> None:
    """The sample of `make demo` is exactly `quatnav simulate --duration 30 --rate 50 --seed 1`."""
    assert SAMPLE.read_bytes() == simulate.recording(30, 50, "YMR", seed=1).encode()


def test_recording_matches_the_true_motion() -> None:
    _, q, omega = simulate.trajectory(20, 50)
    log = vn.read(simulate.recording(20, 50, "QMR", seed=3).encode())
    assert len(log.rejected) == 0
    qmr = log.messages["QMR"]
    printed = np.column_stack([qmr[f] for f in ("qx", "qy", "qz", "qw")])
    assert np.max(qn.angle_between(printed, q)) < 1e-5  # 6 printed digits
    # the accelerometer sees gravity in the body, the gyro the body rate (plus noise)
    accel = np.column_stack([qmr[f] for f in ("accel_x", "accel_y", "accel_z")])
    gyro = np.column_stack([qmr[f] for f in ("rate_x", "rate_y", "rate_z")])
    assert np.abs(accel - qn.to_body(q, simulate.GRAVITY_NED)).std() < 0.03
    assert np.abs(gyro - omega).std() < 3e-3


def test_trajectory_is_the_integral_of_its_rates() -> None:
    """Integrated at the output rate, the true rates reproduce the attitude (the
    simulator's own 1 kHz integration is far more accurate than this check)."""
    t, q, omega = simulate.trajectory(20, 100)
    again = qn.integrate(q[0], omega, t=t)
    assert np.max(qn.angle_between(again, q)) < 1e-7


def test_binary_recording_is_the_same_motion() -> None:
    """Binary packets carry the attitude and rates as float32, times in ns exactly."""
    t, q, omega = simulate.trajectory(10, 50)
    log = vn.read(simulate.binary_recording(10, 50, seed=3))
    assert len(log.rejected) == 0 and list(log.messages) == ["common.0531"]
    rec = log.messages["common.0531"]  # time, quaternion, rate, accel, mag_pres
    sent = np.column_stack([rec[f] for f in ("qx", "qy", "qz", "qw")])
    assert np.max(qn.angle_between(sent, q)) < 1e-6  # float32
    np.testing.assert_array_equal(rec["time_startup"] - rec["time_startup"][0], np.round(t * 1e9))
    gyro = np.column_stack([rec[f] for f in ("rate_x", "rate_y", "rate_z")])
    assert np.abs(gyro - omega).std() < 3e-3
    # the same noise as the ASCII recording of that seed, to float32
    qmr = vn.read(simulate.recording(10, 50, "QMR", seed=3).encode()).messages["QMR"]
    np.testing.assert_allclose(rec["accel_x"], qmr["accel_x"], atol=1e-3)


def test_rates_above_the_integration_rate_give_every_record() -> None:
    """At 5 kHz, above the 1 kHz integration, each record is still one step."""
    t, q, _ = simulate.trajectory(0.01, 5000)
    assert len(t) == len(q) == 50
    np.testing.assert_allclose(np.diff(t), 1 / 5000)


def test_check_size_refuses_what_memory_cannot_hold() -> None:
    assert simulate.check_size(30, 50, available=10**9) == 1500
    with pytest.raises(ValueError, match=r"is 1e\+08 records, .* 1 GB are available, "):
        simulate.check_size(1e6, 100, available=10**9)
    for duration, rate in ((0, 50), (-1, 50), (float("nan"), 50), (1, float("inf"))):
        with pytest.raises(ValueError, match="must be a positive number"):
            simulate.check_size(duration, rate)
    with pytest.raises(ValueError, match="less than one record"):
        simulate.check_size(0.001, 50)
