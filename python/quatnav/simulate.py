"""A realistic recording of a VectorNav sensor in motion, for demos and tests.

The body rate is a smooth, known function of time (a slow turn with superposed
oscillations about all three axes); the attitude is its integral by quatnav's
own RK4 at 1 kHz (error far below the printed digits); the sensors see gravity
and the Earth's field rotated into the body, plus Gaussian noise of the size a
VN-100 shows, and print them as the firmware does (ASCII lines) or send them
as binary packets.
"""

from __future__ import annotations

import math
import os

import numpy as np

from . import _attitude, _kinematics, _operations, vn

__all__ = [
    "BINARY_OUTPUT",
    "GRAVITY_NED",
    "MAG_NED",
    "binary_recording",
    "check_size",
    "recording",
    "trajectory",
]

#: Specific force at rest in NED [m/s^2]: the accelerometer reads -g along down.
GRAVITY_NED = np.array([0.0, 0.0, -9.80665])
#: A mid-latitude magnetic field in NED [Gauss].
MAG_NED = np.array([0.21, -0.01, 0.43])
_INTERNAL_RATE = 1000.0  # Hz, of the integration
# peak bytes per integration step and per output record, measured with tracemalloc
# (the records' text or packets included) and rounded up
_BYTES_PER_STEP = 80
_BYTES_PER_RECORD = 700


def _steps(rate: float) -> int:
    """Integration steps per output sample: at least one, at rates above 1 kHz too."""
    return max(1, round(_INTERNAL_RATE / rate))


def _available_memory() -> int | None:
    """Bytes of memory free for a new allocation (Linux's MemAvailable), if known."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_size(duration: float, rate: float, available: int | None = None) -> int:
    """The number of records of a recording, after checking that it can be made.

    Parameters
    ----------
    duration : float
        Length of the recording in s.
    rate : float
        Output rate in Hz.
    available : int, optional
        Bytes of memory the recording may use; default: what the machine has free now.

    Returns
    -------
    int
        ``round(duration * rate)``.

    Raises
    ------
    ValueError
        Naming the limit, for a duration or rate that is not a positive finite number,
        a recording of no records, or one whose memory (the 1 kHz integration and the
        records' text) exceeds ``available`` bytes.

    Examples
    --------
    >>> check_size(30, 50)
    1500
    >>> check_size(1e12, 50, available=16 * 10**9)
    Traceback (most recent call last):
    ...
    ValueError: --duration 1e+12 at 50 Hz is 5e+13 records, about 1.2e+08 GB of memory; \
16 GB are available, enough for 1.4e+05 s at this rate
    """
    for name, value in (("--duration", duration), ("--rate", rate)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive number, not {value!r}")
    records = duration * rate
    if round(records) < 1:
        raise ValueError(f"--duration {duration:g} at {rate:g} Hz is less than one record")
    steps = max(1.0, _INTERNAL_RATE / rate)  # a float: infinite at a subnormal rate
    per_second = rate * (steps * _BYTES_PER_STEP + _BYTES_PER_RECORD)
    needed = duration * per_second
    available = _available_memory() if available is None else available
    if available is not None and needed > available:
        raise ValueError(
            f"--duration {duration:g} at {rate:g} Hz is {records:.2g} records, about "
            f"{needed / 1e9:.2g} GB of memory; {available / 1e9:.3g} GB are available, "
            f"enough for {available / per_second:.2g} s at this rate"
        )
    return round(records)


def body_rate(t: np.ndarray) -> np.ndarray:
    """The true body rate [rad/s] at times t: a slow turn plus oscillations."""
    t = np.asarray(t, dtype=np.float64)[..., None]
    amp = np.array([0.35, 0.25, 0.15])
    freq = np.array([0.23, 0.17, 0.05])
    phase = np.array([0.0, 1.0, 2.0])
    turn = np.array([0.0, 0.0, 0.05])
    return turn + amp * np.sin(2 * np.pi * freq * t + phase)


def trajectory(duration: float, rate: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The true motion of the simulated sensor, sampled at ``rate`` Hz.

    Parameters
    ----------
    duration : float
        Length in s.
    rate : float
        Sample rate in Hz.

    Returns
    -------
    t : ndarray, shape (n,)
        Times in s from 0, ``n = round(duration * rate)``.
    q : ndarray, shape (n, 4)
        Attitudes, scalar-last (x, y, z, w): yaw 35°, pitch 2°, roll -1° at ``t = 0``,
        then the integral (RK4 at 1 kHz) of the body rate.
    omega : ndarray, shape (n, 3)
        True body rates in rad/s.

    Examples
    --------
    >>> from quatnav import simulate
    >>> t, q, omega = simulate.trajectory(1.0, 10)
    >>> t.shape, q.shape, omega.shape
    ((10,), (10, 4), (10, 3))
    >>> q[0].round(6)
    array([-0.013569,  0.01402 ,  0.300794,  0.95349 ])
    """
    n_out = round(duration * rate)
    step = _steps(rate)
    t_fine = np.arange(n_out * step) / (rate * step)
    q0 = _attitude.ypr_to_quat([35.0, 2.0, -1.0], degrees=True)
    q_fine = _kinematics.integrate(q0, body_rate(t_fine), dt=1 / (rate * step))
    return t_fine[::step], q_fine[::step], body_rate(t_fine[::step])


def _measurements(
    duration: float, rate: float, seed: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Times, true attitudes and body rates, and the noisy magnetometer [Gauss],
    accelerometer [m/s^2] and gyro [rad/s] readings."""
    rng = np.random.default_rng(seed)
    t, q, omega = trajectory(duration, rate)
    n = len(q)
    mag = _operations.to_body(q, MAG_NED) + rng.normal(0, 2e-3, (n, 3))
    accel = _operations.to_body(q, GRAVITY_NED) + rng.normal(0, 1.5e-2, (n, 3))
    gyro = omega + rng.normal(0, 1e-3, (n, 3))
    return t, q, omega, mag, accel, gyro


def recording(duration: float, rate: float, message: str = "YMR", seed: int = 1) -> str:
    """The recording as the sensor would print it: ``$VNYMR`` or ``$VNQMR`` lines.

    Parameters
    ----------
    duration : float
        Length in s.
    rate : float
        Output rate in Hz.
    message : {"YMR", "QMR"}, default "YMR"
        The message: yaw, pitch and roll in degrees, or the quaternion; then the
        magnetometer [Gauss], accelerometer [m/s^2] and gyro [rad/s] readings, with noise.
    seed : int, default 1
        Seed of the noise.

    Returns
    -------
    str
        One line per record, each with its checksum and CR LF, as `vn.format_ascii`
        writes them.

    Raises
    ------
    ValueError
        For a message other than YMR and QMR.

    Examples
    --------
    >>> from quatnav import simulate
    >>> lines = simulate.recording(0.1, 50).splitlines()
    >>> len(lines), lines[0][:40]
    (5, '$VNYMR,+035.000,+002.000,-001.000,+00.15')
    """
    _, q, _, mag, accel, gyro = _measurements(duration, rate, seed)
    if message == "YMR":
        head = _attitude.quat_to_ypr(q, degrees=True)
    elif message == "QMR":
        head = _operations.normalize(q)
    else:
        raise ValueError(f"message must be YMR or QMR, not {message!r}")
    rows = np.hstack([head, mag, accel, gyro])
    return "".join(vn.format_ascii(message, row) for row in rows)


#: The fields of `binary_recording`'s packets (common group), a usual VN-100 setup.
BINARY_OUTPUT = (
    "common.time_startup",
    "common.quaternion",
    "common.angular_rate",
    "common.accel",
    "common.mag_pres",
)
_STARTUP_NS = 12_345_000_000  # the sensor was switched on this long before the recording


def binary_recording(duration: float, rate: float, seed: int = 1) -> bytes:
    """The same recording as binary packets of the fields `BINARY_OUTPUT`.

    TimeStartup counts ns from the sensor's power-up; MagPres adds a temperature
    of 25 degC and a pressure of 101.325 kPa with noise.

    Parameters
    ----------
    duration : float
        Length in s.
    rate : float
        Output rate in Hz.
    seed : int, default 1
        Seed of the noise.

    Returns
    -------
    bytes
        One packet per record, as `vn.format_binary` writes them.

    Examples
    --------
    >>> import quatnav.vn as vn
    >>> from quatnav import simulate
    >>> log = vn.read(simulate.binary_recording(0.1, 50))
    >>> kind = log.messages["common.0531"]
    >>> len(kind), kind.dtype.names[:5]
    (5, ('time_startup', 'qx', 'qy', 'qz', 'qw'))
    """
    rng = np.random.default_rng(seed + 1)
    t, q, _, mag, accel, gyro = _measurements(duration, rate, seed)
    n = len(q)
    time_ns = _STARTUP_NS + np.round(t * 1e9).astype(np.int64)
    temp = 25.0 + rng.normal(0, 0.05, n)
    pressure = 101.325 + rng.normal(0, 0.01, n)
    q = _operations.normalize(q)
    return b"".join(
        vn.format_binary(
            dict(
                zip(
                    BINARY_OUTPUT,
                    (time_ns[k], q[k], gyro[k], accel[k], [*mag[k], temp[k], pressure[k]]),
                    strict=True,
                )
            )
        )
        for k in range(n)
    )
