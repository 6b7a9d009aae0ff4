"""VectorNav records as ROS 2 messages: ``sensor_msgs/msg/Imu`` and ``MagneticField``.

``quatnav convert LOG -o flight.mcap`` writes one MCAP file (what ``ros2 bag play -s mcap``
and Foxglove open); ``-o flight/`` (a path ending in ``/``) a rosbag2 folder, its
``metadata.yaml`` and ``flight.mcap`` (rosbag2's default storage). Both through
`rosbags <https://gitlab.com/ternaris/rosbags>`_, which carries the standard ROS 2 message
types and needs no ROS installation: ``pip install 'quatnav[ros]'``.

Topics: `TOPIC_IMU` (``/imu/data``, one ``sensor_msgs/msg/Imu`` per record) and, where
the records carry a magnetometer, `TOPIC_MAG` (``/imu/mag``, ``sensor_msgs/msg/
MagneticField``), both with ``frame_id`` `FRAME_ID`. Frames are those of REP 103/105
(`quatnav.interop`): the orientation is that of the body's forward-left-up axes in an
east-north-up world (`quatnav.interop.ned_frd_to_enu_flu`), vectors are in FLU body axes
(`quatnav.interop.frd_to_flu`). `imu_arrays` says how each field is filled.
"""

from __future__ import annotations

import functools
import numbers
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from . import interop, vn
from ._convert import RATE, LogSummary, UsageError, attitude_of, check_output, convert

__all__ = [
    "DEFAULT_RATE",
    "FRAME_ID",
    "SUFFIX",
    "TESLA_PER_GAUSS",
    "TOPIC_IMU",
    "TOPIC_MAG",
    "BagSink",
    "ImuArrays",
    "check_folder",
    "imu_arrays",
    "is_folder",
    "is_ros_output",
    "write",
]

#: The topic of the ``sensor_msgs/msg/Imu`` messages (imu_tools' and robot_localization's
#: name for an IMU with orientation).
TOPIC_IMU = "/imu/data"
#: The topic of the ``sensor_msgs/msg/MagneticField`` messages.
TOPIC_MAG = "/imu/mag"
#: ``header.frame_id`` of every message: the sensor's body frame (REP 145's name).
FRAME_ID = "imu_link"
#: Records per second assumed for the stamps of records that carry no time (Hz), as
#: ``quatnav plot --rate``.
DEFAULT_RATE = 50.0
#: The output suffix of a single MCAP file.
SUFFIX = ".mcap"
#: 1 G = 1e-4 T: VectorNav reports the magnetic field in Gauss, ROS in tesla.
TESLA_PER_GAUSS = 1e-4

_IMU = "sensor_msgs/msg/Imu"
_MAG = "sensor_msgs/msg/MagneticField"
# the fields read, named as quatnav.vn names them (body FRD axes, the sensor's units)
_ACCEL = tuple(name for name, _ in vn.BINARY_FIELDS["common.accel"])
_MAG_FIELDS = tuple(name for name, _ in vn.BINARY_FIELDS["imu.mag"])
_YPR_U = tuple(name for name, _ in vn.BINARY_FIELDS["attitude.ypr_uncertainty"])
# the INS messages' one attitude uncertainty (vn.FIELDS["INS"]), degrees
_ATT_U = "att_uncertainty"
# the diagonal of a row-major 3 x 3 covariance
_DIAGONAL = [0, 4, 8]
# ROS's stamp: sec is an int32
_MAX_STAMP_NS = (2**31 - 1) * 10**9


class ImuArrays(NamedTuple):
    """The content of the messages of ``n`` records (`imu_arrays`), field by field."""

    #: header stamps in ns (int64): ``sec = stamp // 10**9``, ``nanosec = stamp % 10**9``
    stamp: np.ndarray
    #: the record field the stamps come from (``"time_startup"``, ...; `quatnav.vn.
    #: RecordTime.source`), or None: from the sample rate
    stamps_from: str | None
    #: (n, 4) ``x, y, z, w``: body FLU relative to ENU; ``[0, 0, 0, 1]`` where unknown
    orientation: np.ndarray
    #: (n, 9) row-major, rad^2; all zeros where unknown, element 0 = -1 without orientation
    orientation_covariance: np.ndarray
    #: (n, 3) rad/s about the FLU axes; zeros where the records have none
    angular_velocity: np.ndarray
    #: (n, 9) zeros (VectorNav reports no rate uncertainty); element 0 = -1 without rates
    angular_velocity_covariance: np.ndarray
    #: (n, 3) m/s^2 in FLU axes, gravity's reaction included (at rest +9.8 up)
    linear_acceleration: np.ndarray
    #: (n, 9) zeros; element 0 = -1 without accelerations
    linear_acceleration_covariance: np.ndarray
    #: (n, 3) tesla in FLU axes, or None: the records carry no magnetometer
    magnetic_field: np.ndarray | None


def _check_rate(rate: float) -> float:
    """``rate`` as a float, if it is a positive number (of Hz)."""
    if not (isinstance(rate, numbers.Real) and np.isfinite(rate) and rate > 0):
        raise UsageError(f"the sample rate must be a positive number of Hz, not {rate!r}")
    return float(rate)


def _place(records: np.ndarray, k: int) -> str:
    """Where record ``k`` is in its log, for a message."""
    return f"the record at byte {int(records['offset'][k])} (line {int(records['line'][k])})"


def _own(records: np.ndarray, fields: dict[str, str], names: tuple[str, ...], unit: str) -> Any:
    """The records' values of ``names`` stacked on a last axis, if all are there in ``unit``."""
    if not all(fields.get(n) == unit for n in names):
        return None
    return np.stack([records[n] for n in names], axis=-1).astype(np.float64)


def _covariance(n: int, known: bool) -> np.ndarray:
    """Unknown covariances: zeros, element 0 = -1 where the quantity itself is missing."""
    cov = np.zeros((n, 9))
    if not known:
        cov[:, 0] = -1.0
    return cov


def imu_arrays(
    records: np.ndarray,
    fields: tuple[tuple[str, str], ...],
    rate: float = DEFAULT_RATE,
    first: int = 0,
) -> ImuArrays:
    """The ``sensor_msgs/msg/Imu`` and ``MagneticField`` content of VectorNav records.

    Parameters
    ----------
    records : numpy structured array
        Records of one kind, as `quatnav.vn.read` gives them (``log.messages[kind]``).
    fields : tuple of (str, str)
        Their ``(column, unit)``, as `quatnav.vn.Log.fields`.
    rate : float, default `DEFAULT_RATE`
        Records per second, for the stamps of records that carry no time.
    first : int, default 0
        The index of the first record in its log (for records read in batches): the
        stamp of record ``k`` without time is ``k / rate`` s.

    Returns
    -------
    ImuArrays
        Per record, in ROS's frames and units (REP 103): see the Notes.

    Raises
    ------
    UsageError
        A time that is not finite or outside ROS's stamps (0 to 2^31 s); a ``rate``
        that is not positive.

    Notes
    -----
    **Stamps.** The records' own time, `quatnav.vn.record_time`'s first source
    (``time_startup``, ``time_gps``, ``gps_week+gps_tow``, ``gps_tow``), as it is:
    time since the sensor started, or GPS time (no epoch or leap seconds added). A
    record without time (ASCII output without a GPS time, or with only the ``,T``
    trailer, whose unit register 30 sets) is stamped ``k / rate`` from 0.

    **Orientation.** ``ned_frd_to_enu_flu(q)`` of the record's quaternion, or of the one
    ``quatnav convert`` computes from its DCM, else its yaw, pitch and roll. Its
    covariance, from the attitude uncertainty the sensor reports (the Attitude
    group's YprU, yaw, pitch and roll standard deviations in degrees; else an INS
    message's one ``att_uncertainty``) is the diagonal ``(σ_roll², σ_pitch²,
    σ_yaw²)`` in rad² on the FLU x, y, z axes. Two approximations: the three errors
    are taken as independent, and small rotations about the body axes stand for
    Euler-angle errors. The variances need no change of frame: ROS roll, pitch and
    yaw are VectorNav's roll, minus its pitch and 90° minus its yaw. VectorNav's ROS
    1 driver (github.com/dawonn/vectornav, master, ``fill_imu_message``) fills the
    diagonal the same way; its ROS 2 driver (branch ros2) takes the covariance
    from a parameter instead. Without such an output the covariance is all zeros
    (unknown); a record without attitude has element 0 = -1, as the message
    definition asks, and orientation ``[0, 0, 0, 1]``.

    **Vectors.** The body rate (``rate_x`` ..) and the acceleration (``accel_x`` ..:
    the accelerometer's specific force, gravity's reaction included, as REP 145
    wants) with `quatnav.interop.frd_to_flu`; the magnetic field (``mag_x`` ..) also
    times `TESLA_PER_GAUSS`. All compensated outputs: the uncompensated ones
    (``uncomp_*``) are not written. VectorNav reports no uncertainty for them:
    covariance zeros, or element 0 = -1 where the records lack the vector.

    Examples
    --------
    A ``$VNYMR`` record, level and facing north, at rest:

    >>> import quatnav.vn as vn
    >>> from quatnav import ros
    >>> ymr = [0, 0, 0, 0.2, 0, 0.4, 0, 0, -9.81, 0, 0, 0.1]  # ypr, mag, accel, rate
    >>> log = vn.read(vn.format_ascii("YMR", ymr).encode())
    >>> m = ros.imu_arrays(log.messages["YMR"], log.fields["YMR"])
    >>> m.stamp, m.stamps_from  # no time in the record: from the rate
    (array([0]), None)
    >>> m.orientation.round(6)  # ROS yaw 90°: facing north
    array([[0.      , 0.      , 0.707107, 0.707107]])
    >>> m.linear_acceleration + 0.0, m.angular_velocity + 0.0  # FLU: up is +z; right turn -z
    (array([[0.  , 0.  , 9.81]]), array([[ 0. ,  0. , -0.1]]))
    >>> m.magnetic_field + 0.0  # tesla
    array([[ 2.e-05,  0.e+00, -4.e-05]])
    >>> m.orientation_covariance[0, 0], m.angular_velocity_covariance[0, 0]  # unknown: 0
    (np.float64(0.0), np.float64(0.0))
    """
    _check_rate(rate)
    n = len(records)
    units = dict(fields)
    time = vn.record_time(records, fields)
    if time.unit in ("ns", "s") and time.values is not None:
        values = time.values  # ns: exact integers
        if time.unit == "s":  # the ASCII time of week: the nearest ns
            if not np.isfinite(values).all():
                k = int(np.argmin(np.isfinite(values)))
                raise UsageError(f"{_place(records, k)} has no {time.source} time")
            values = np.rint(values * 1e9)
        stamp, stamps_from = values.astype(np.int64), time.source
    else:  # no time, or serial_count, whose unit register 30 decides
        stamp = np.rint(np.arange(first, first + n, dtype=np.float64) * 1e9 / rate)
        stamp, stamps_from = stamp.astype(np.int64), None
    outside = (stamp < 0) | (stamp > _MAX_STAMP_NS)
    if outside.any():
        k = int(np.argmax(outside))
        raise UsageError(
            f"{_place(records, k)} has time {stamp[k]} ns, outside ROS stamps (0 to 2^31 s)"
        )

    q = attitude_of(records)
    orientation = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    orientation_covariance = _covariance(n, q is not None)
    if q is not None:
        orientation = interop.ned_frd_to_enu_flu(q)
        ypr_u = _own(records, units, _YPR_U, "deg")
        if ypr_u is not None:
            sigma = np.radians(ypr_u[:, ::-1])  # roll, pitch, yaw on x, y, z
            orientation_covariance[:, _DIAGONAL] = sigma**2
        elif units.get(_ATT_U) == "deg":
            sigma = np.radians(records[_ATT_U].astype(np.float64))
            orientation_covariance[:, _DIAGONAL] = sigma[:, None] ** 2

    vectors = []
    for names, unit in ((RATE, "rad/s"), (_ACCEL, "m/s^2")):
        v = _own(records, units, names, unit)
        vectors.append((np.zeros((n, 3)) if v is None else interop.frd_to_flu(v), v is not None))
    (rate_flu, has_rate), (accel_flu, has_accel) = vectors
    mag = _own(records, units, _MAG_FIELDS, "Gauss")
    return ImuArrays(
        stamp=stamp,
        stamps_from=stamps_from,
        orientation=orientation,
        orientation_covariance=orientation_covariance,
        angular_velocity=rate_flu,
        angular_velocity_covariance=_covariance(n, has_rate),
        linear_acceleration=accel_flu,
        linear_acceleration_covariance=_covariance(n, has_accel),
        magnetic_field=None if mag is None else interop.frd_to_flu(mag * TESLA_PER_GAUSS),
    )


def is_folder(output: str | os.PathLike[str]) -> bool:
    """Whether ``output`` names a rosbag2 folder: a path that ends in ``/``."""
    return str(output).endswith(("/", os.sep))


def is_ros_output(output: str | os.PathLike[str]) -> bool:
    """Whether ``output`` is ROS 2: a ``.mcap`` file or a rosbag2 folder (`is_folder`)."""
    return is_folder(output) or Path(output).suffix.lower() == SUFFIX


def check_folder(output: str | os.PathLike[str]) -> None:
    """Raise a `UsageError` naming why a rosbag2 folder cannot be made at ``output``.

    The folder must be new (as ``ros2 bag record`` wants it), in a folder that exists
    and can be written in.

    Examples
    --------
    >>> from quatnav import ros
    >>> ros.check_folder("/")
    Traceback (most recent call last):
    ...
    quatnav._convert.UsageError: cannot write '/': it exists (a rosbag2 folder is made new)
    """
    p = Path(output)
    name = repr(str(output))
    if p.exists() or p.is_symlink():
        raise UsageError(f"cannot write {name}: it exists (a rosbag2 folder is made new)")
    parent = p.parent
    if not parent.is_dir():
        raise UsageError(f"cannot write {name}: the folder {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"cannot write {name}: permission denied in {str(parent)!r}")


def _rosbags() -> tuple[Any, Any]:
    """rosbags' rosbag2 module and its typestore of ROS 2's message types, or the
    one-line error that says how to get them."""
    try:
        from rosbags import rosbag2, typesys
    except ImportError as e:
        raise UsageError("ROS 2 output needs rosbags (pip install 'quatnav[ros]')") from e
    return rosbag2, _typestore(typesys)


@functools.cache
def _typestore(typesys: Any) -> Any:
    # Jazzy's types, which are Humble's through Kilted's for these (sensor_msgs has not
    # changed); made once, since building a typestore takes a tenth of a second
    return typesys.get_typestore(typesys.Stores.ROS2_JAZZY)


class BagSink:
    """The messages of one kind's records, written batch by batch into a bag.

    The bag is written in a temporary folder beside the output (hidden,
    ``.OUT.*.part``); `commit` moves it into place: its MCAP file to ``out`` for a
    ``.mcap`` output, the folder itself for a rosbag2 folder. Leaving the ``with``
    block without `commit` removes it, as `quatnav._convert.Sink` does for tables.
    Memory holds one batch's arrays (`imu_arrays`); each message is serialized and
    written in turn, and rosbags writes the MCAP file in chunks of 1 MB.

    Parameters
    ----------
    out : path
        ``NAME.mcap``, or ``NAME/`` for a rosbag2 folder (`is_folder`).
    rate : float, optional
        Records per second for the stamps of records without time (`DEFAULT_RATE`).
    """

    def __init__(self, out: str | os.PathLike[str], rate: float | None = None) -> None:
        self.rosbag2, self.store = _rosbags()
        self.folder = is_folder(out)
        self.out = Path(out)
        if not self.folder and self.out.suffix.lower() != SUFFIX:
            raise UsageError(f"a ROS 2 output is NAME{SUFFIX} or a folder NAME/, not {out!r}")
        self.rate = DEFAULT_RATE if rate is None else _check_rate(rate)
        self.temp: Path | None = None
        self.writer: Any = None
        self.topics: dict[str, Any] = {}
        self.records = 0
        self.counts: dict[str, int] = {}
        self.stamps_from: str | None = None

    def __enter__(self) -> BagSink:
        try:
            self.temp = Path(
                tempfile.mkdtemp(dir=self.out.parent, prefix=f".{self.out.name}.", suffix=".part")
            )
            name = self.out.name if self.folder else self.out.stem
            self.writer = self.rosbag2.Writer(
                self.temp / name, version=9, storage_plugin=self.rosbag2.StoragePlugin.MCAP
            )
            self.writer.open()
        except OSError as e:
            self.__exit__()
            raise UsageError(f"cannot write {str(self.out)!r}: {e.strerror or e}") from e
        return self

    def __exit__(self, *exc: object) -> None:
        writer, self.writer = self.writer, None
        if writer is not None and writer.storage is not None:
            writer.abort()
        if self.temp is not None:
            shutil.rmtree(self.temp, ignore_errors=True)
            self.temp = None

    def write_records(self, records: np.ndarray, fields: tuple[tuple[str, str], ...]) -> None:
        """Append the messages of a batch of records (`imu_arrays`), record by record."""
        m = imu_arrays(records, fields, self.rate, first=self.records)
        if not self.topics:
            self.topics[TOPIC_IMU] = self.writer.add_connection(
                TOPIC_IMU, _IMU, typestore=self.store
            )
            if m.magnetic_field is not None:
                self.topics[TOPIC_MAG] = self.writer.add_connection(
                    TOPIC_MAG, _MAG, typestore=self.store
                )
        self.stamps_from = m.stamps_from
        types = self.store.types
        header, stamp_of = types["std_msgs/msg/Header"], types["builtin_interfaces/msg/Time"]
        quaternion, vector = (
            types["geometry_msgs/msg/Quaternion"],
            types["geometry_msgs/msg/Vector3"],
        )
        imu, mag = types[_IMU], types[_MAG]
        no_covariance = np.zeros(9)
        serialize, write = self.store.serialize_cdr, self.writer.write
        imu_topic, mag_topic = self.topics[TOPIC_IMU], self.topics.get(TOPIC_MAG)
        for k, t in enumerate(m.stamp.tolist()):
            head = header(stamp=stamp_of(sec=t // 10**9, nanosec=t % 10**9), frame_id=FRAME_ID)
            message = imu(
                header=head,
                orientation=quaternion(*m.orientation[k].tolist()),
                orientation_covariance=m.orientation_covariance[k],
                angular_velocity=vector(*m.angular_velocity[k].tolist()),
                angular_velocity_covariance=m.angular_velocity_covariance[k],
                linear_acceleration=vector(*m.linear_acceleration[k].tolist()),
                linear_acceleration_covariance=m.linear_acceleration_covariance[k],
            )
            write(imu_topic, t, serialize(message, _IMU))
            if mag_topic is not None and m.magnetic_field is not None:
                field = vector(*m.magnetic_field[k].tolist())
                message = mag(
                    header=head, magnetic_field=field, magnetic_field_covariance=no_covariance
                )
                write(mag_topic, t, serialize(message, _MAG))
        self.records += len(records)
        self.counts = {topic: self.records for topic in self.topics}

    def summary(self) -> str:
        """What was written, for the command line's last line: topics and the stamps' source."""
        topics = " and ".join(f"{n} {topic}" for topic, n in self.counts.items())
        where = (
            f"stamps from {self.stamps_from}"
            if self.stamps_from is not None
            else f"stamps at {self.rate:g} Hz from 0 (the records carry no time)"
        )
        return f"{topics or 'no'} messages; {where}"

    def commit(self) -> None:
        """Finish the bag and move it to ``out``."""
        assert self.temp is not None and self.writer is not None
        try:
            self.writer.close()
            bag = self.writer.path
            os.replace(bag if self.folder else bag / f"{bag.name}{SUFFIX}", self.out)
        except OSError as e:
            raise UsageError(f"cannot write {str(self.out)!r}: {e.strerror or e}") from e
        finally:
            self.__exit__()


def write(
    path: str | os.PathLike[str],
    output: str | os.PathLike[str],
    message: str | None = None,
    rate: float | None = None,
    allow_no_checksum: bool = False,
    progress: Callable[[int, int | None], None] | None = None,
    batch_bytes: int | None = None,
) -> LogSummary:
    """Write a VectorNav log's records of one kind as ROS 2 messages (``quatnav convert``).

    Parameters
    ----------
    path : path
        The log.
    output : path
        ``NAME.mcap``: one MCAP file; ``"NAME/"``, a string ending in ``/`` (a `Path`
        drops it): a new rosbag2 folder with its ``metadata.yaml`` and ``NAME.mcap``.
    message : str, optional
        The kind, as ``quatnav convert --message`` takes it; by default the kind with
        attitude that has most records.
    rate : float, optional
        Records per second for the stamps of records without time (`DEFAULT_RATE`).
    allow_no_checksum, progress, batch_bytes
        As for `quatnav.vn.read_batches`.

    Returns
    -------
    LogSummary
        The kind and its records; ``ros`` says the topics written and where the stamps
        came from.

    Notes
    -----
    The log is read once, in batches, and each batch's messages written as they are
    made (`BagSink`); the output appears complete, or not at all. Message contents:
    `imu_arrays`.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import quatnav.vn as vn
    >>> from quatnav import ros
    >>> folder = Path(tempfile.mkdtemp())
    >>> packets = [
    ...     vn.format_binary({"common.time_startup": 10**7 * k, "common.quaternion": [0, 0, 0, 1]})
    ...     for k in range(3)
    ... ]
    >>> _ = (folder / "flight.bin").write_bytes(b"".join(packets))
    >>> done = ros.write(folder / "flight.bin", folder / "flight.mcap")
    >>> done.records, done.ros
    (3, '3 /imu/data messages; stamps from time_startup')
    """
    if is_folder(output):
        check_folder(output)
    else:
        check_output(output, (SUFFIX,), path)
    return convert(
        path,
        output,
        (),
        True,
        message,
        allow_no_checksum=allow_no_checksum,
        progress=progress,
        batch_bytes=batch_bytes,
        rate=rate,
    )
