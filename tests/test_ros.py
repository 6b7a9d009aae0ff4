"""ROS 2 output (quatnav.ros, ``quatnav convert -o X.mcap``, ``-o X/``), read back with
rosbags, the library that wrote it: message counts, topics, stamps, frames, covariances.

Frames (REP 103): the orientation is interop.ned_frd_to_enu_flu of the log's quaternion,
vectors interop.frd_to_flu of the sensor's, the field in tesla.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import quatnav as qn
import quatnav.vn as vn
from quatnav import interop, ros
from quatnav._convert import UsageError, attitude_of
from quatnav.cli import main

rosbag2 = pytest.importorskip("rosbags.rosbag2", reason="quatnav[ros] (rosbags) not installed")
typesys = pytest.importorskip("rosbags.typesys")

STORE = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
DEG = np.pi / 180


def read_bag(path: Path) -> dict[str, list[tuple[int, Any]]]:
    """Every message of a bag (a .mcap file or a rosbag2 folder) by topic, as
    (log time, message), checking each connection's type."""
    types = {ros.TOPIC_IMU: "sensor_msgs/msg/Imu", ros.TOPIC_MAG: "sensor_msgs/msg/MagneticField"}
    got: dict[str, list[tuple[int, Any]]] = {}
    with rosbag2.Reader(path) as reader:
        for connection in reader.connections:
            assert connection.msgtype == types[connection.topic]
            got[connection.topic] = []
        for connection, t, data in reader.messages():
            message = STORE.deserialize_cdr(data, connection.msgtype)
            got[connection.topic].append((t, message))
    return got


def stamps(messages: list[tuple[int, Any]]) -> np.ndarray:
    """The header stamps in ns; each equal to its message's log time."""
    ns = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for _, m in messages]
    assert ns == [t for t, _ in messages]
    return np.array(ns, dtype=np.int64)


def vec(messages: list[tuple[int, Any]], name: str) -> np.ndarray:
    return np.array(
        [[getattr(m, name).x, getattr(m, name).y, getattr(m, name).z] for _, m in messages]
    )


def quats(messages: list[tuple[int, Any]]) -> np.ndarray:
    o = [m.orientation for _, m in messages]
    return np.array([[q.x, q.y, q.z, q.w] for q in o])


def cov(messages: list[tuple[int, Any]], name: str) -> np.ndarray:
    return np.array([getattr(m, name) for _, m in messages])


def binary_log(n: int = 20, ypr_u: bool = True) -> bytes:
    """n packets at 100 Hz from 12.345 s: time, quaternion, rates, acceleration, mag and
    pressure, and (ypr_u) the Attitude group's yaw, pitch, roll uncertainty."""
    rng = np.random.default_rng(7)
    q = qn.random(n, rng)
    packets = []
    for k in range(n):
        fields: dict[str, Any] = {
            "common.time_startup": 12_345_000_000 + 10_000_000 * k,
            "common.quaternion": q[k],
            "common.angular_rate": rng.normal(0, 1, 3),
            "common.accel": rng.normal([0, 0, -9.8], 0.5),
            "common.mag_pres": [*rng.normal(0, 0.5, 3), 25.0, 101.3],
        }
        if ypr_u:
            fields["attitude.ypr_uncertainty"] = [2.0 + k / 10, 0.5, 0.25 + k / 100]
        packets.append(vn.format_binary(fields))
    return b"".join(packets)


def test_binary_log_every_field(tmp_path: Path) -> None:
    """Timed packets with everything: stamps are time_startup, orientation
    ned_frd_to_enu_flu of the packets' quaternions, vectors in FLU, the field in tesla,
    orientation covariance diag(roll, pitch, yaw uncertainty)^2 in rad^2."""
    log_path = tmp_path / "flight.bin"
    log_path.write_bytes(binary_log())
    log = vn.read(log_path)
    ((kind, rec),) = log.messages.items()
    done = ros.write(log_path, tmp_path / "flight.mcap")
    assert (done.message, done.records) == (kind, 20)
    assert done.ros == "20 /imu/data and 20 /imu/mag messages; stamps from time_startup"
    bag = read_bag(tmp_path / "flight.mcap")
    imu, mag = bag[ros.TOPIC_IMU], bag[ros.TOPIC_MAG]
    assert len(imu) == len(mag) == 20
    np.testing.assert_array_equal(stamps(imu), rec["time_startup"])
    np.testing.assert_array_equal(stamps(mag), rec["time_startup"])
    assert imu[3][1].header.stamp.sec == 12 and imu[3][1].header.stamp.nanosec == 375_000_000
    assert {m.header.frame_id for _, m in imu + mag} == {"imu_link"}
    q = np.stack([rec[c] for c in ("qx", "qy", "qz", "qw")], axis=-1)
    np.testing.assert_array_equal(quats(imu), interop.ned_frd_to_enu_flu(q))
    frd = {n: np.stack([rec[f"{n}_{a}"] for a in "xyz"], axis=-1) for n in ("rate", "accel", "mag")}
    flip = np.array([1.0, -1.0, -1.0])
    np.testing.assert_array_equal(vec(imu, "angular_velocity"), frd["rate"] * flip)
    np.testing.assert_array_equal(vec(imu, "linear_acceleration"), frd["accel"] * flip)
    assert np.all(vec(imu, "linear_acceleration")[:, 2] > 7)  # gravity's reaction: up
    np.testing.assert_array_equal(vec(mag, "magnetic_field"), frd["mag"] * 1e-4 * flip)
    expected = np.zeros((20, 9))
    expected[:, 0] = (rec["roll_u"] * DEG) ** 2
    expected[:, 4] = (rec["pitch_u"] * DEG) ** 2
    expected[:, 8] = (rec["yaw_u"] * DEG) ** 2
    np.testing.assert_allclose(cov(imu, "orientation_covariance"), expected, rtol=1e-15, atol=0)
    assert expected[5, 8] == pytest.approx((2.5 * DEG) ** 2, rel=1e-7)  # yaw_u 2.5 deg
    for name in ("angular_velocity_covariance", "linear_acceleration_covariance"):
        np.testing.assert_array_equal(cov(imu, name), 0.0)  # unknown
    np.testing.assert_array_equal(cov(mag, "magnetic_field_covariance"), 0.0)


def test_missing_quantities_are_marked(tmp_path: Path) -> None:
    """A quaternion-only kind: orientation covariance all zeros (unknown), rates and
    accelerations marked missing (element 0 = -1), no MagneticField topic. A kind
    without attitude (MAR, asked for): orientation marked missing and [0, 0, 0, 1]."""
    q = qn.random(6, np.random.default_rng(2))
    text = "".join(vn.format_ascii("QTN", list(x)) for x in q)
    text += vn.format_ascii("MAR", [0.2, 0.0, 0.4, 0.1, 0.2, -9.8, 0.01, 0.02, 0.03])
    (tmp_path / "qtn.log").write_text(text)
    ros.write(tmp_path / "qtn.log", tmp_path / "qtn.mcap")
    bag = read_bag(tmp_path / "qtn.mcap")
    assert list(bag) == [ros.TOPIC_IMU]
    imu = bag[ros.TOPIC_IMU]
    log = vn.read(tmp_path / "qtn.log")
    np.testing.assert_array_equal(
        quats(imu), interop.ned_frd_to_enu_flu(attitude_of(log.messages["QTN"]))
    )
    np.testing.assert_array_equal(cov(imu, "orientation_covariance"), 0.0)
    for name in ("angular_velocity_covariance", "linear_acceleration_covariance"):
        expected = np.zeros((6, 9))
        expected[:, 0] = -1.0
        np.testing.assert_array_equal(cov(imu, name), expected)
        np.testing.assert_array_equal(vec(imu, name.removesuffix("_covariance")), 0.0)

    done = ros.write(tmp_path / "qtn.log", tmp_path / "mar.mcap", message="MAR")
    assert (done.message, done.records) == ("MAR", 1)
    bag = read_bag(tmp_path / "mar.mcap")
    ((_, imu),) = bag[ros.TOPIC_IMU]
    assert [imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w] == [
        0.0,
        0.0,
        0.0,
        1.0,
    ]
    assert imu.orientation_covariance.tolist() == [-1.0] + [0.0] * 8
    assert imu.linear_acceleration_covariance.tolist() == [0.0] * 9
    assert [imu.linear_acceleration.x, imu.linear_acceleration.z] == [0.1, 9.8]
    ((_, field),) = bag[ros.TOPIC_MAG]
    assert [field.magnetic_field.x, field.magnetic_field.y] == pytest.approx([0.2e-4, 0.0])
    assert field.magnetic_field.z == pytest.approx(-0.4e-4, rel=1e-12)


def test_stamps_from_the_rate_across_batches(tmp_path: Path) -> None:
    """Records without time: k / rate from 0, the same when read in small batches (each
    batch's records go on counting), and as a rosbag2 folder."""
    ypr = np.column_stack([np.linspace(-170, 170, 37), np.full(37, 5.0), np.full(37, -3.0)])
    text = "".join(vn.format_ascii("YPR", list(a)) for a in ypr)
    (tmp_path / "ypr.log").write_text(text)
    one = ros.write(tmp_path / "ypr.log", tmp_path / "one.mcap", rate=40)
    assert one.ros == "37 /imu/data messages; stamps at 40 Hz from 0 (the records carry no time)"
    batched = ros.write(tmp_path / "ypr.log", f"{tmp_path}/bag/", rate=40, batch_bytes=100)
    assert batched.records == 37
    assert sorted(p.name for p in (tmp_path / "bag").iterdir()) == ["bag.mcap", "metadata.yaml"]
    whole, parts = read_bag(tmp_path / "one.mcap"), read_bag(tmp_path / "bag")
    np.testing.assert_array_equal(stamps(whole[ros.TOPIC_IMU]), 25_000_000 * np.arange(37))
    np.testing.assert_array_equal(stamps(parts[ros.TOPIC_IMU]), 25_000_000 * np.arange(37))
    rec = vn.read(tmp_path / "ypr.log").messages["YPR"]  # printed to 0.001 deg
    q = qn.ypr_to_quat(np.stack([rec["yaw"], rec["pitch"], rec["roll"]], axis=-1), degrees=True)
    np.testing.assert_array_equal(quats(whole[ros.TOPIC_IMU]), interop.ned_frd_to_enu_flu(q))
    np.testing.assert_array_equal(quats(parts[ros.TOPIC_IMU]), quats(whole[ros.TOPIC_IMU]))
    ros_ypr = interop.ros_ypr(quats(whole[ros.TOPIC_IMU]), degrees=True)
    np.testing.assert_allclose(ros_ypr[:, 1:], [[-5.0, -3.0]] * 37, atol=1e-12)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bag", "one.mcap", "ypr.log"]


def test_ins_time_of_week_and_attitude_uncertainty(tmp_path: Path) -> None:
    """$VNINS: stamps from its GPS time of week (s, to the nearest ns), orientation
    covariance from its one attitude uncertainty (deg) on all three axes."""
    rows = [
        [
            341_234.5 + k / 20,
            2170,
            0x0002,
            30 + k,
            2.0,
            -1.5,
            37.3,
            -122.0,
            10.0,
            0,
            0,
            0,
            1.5,
            2.0,
            0.1,
        ]
        for k in range(4)
    ]
    (tmp_path / "ins.log").write_text("".join(vn.format_ascii("INS", r) for r in rows))
    done = ros.write(tmp_path / "ins.log", tmp_path / "ins.mcap")
    assert done.ros == "4 /imu/data messages; stamps from gps_tow"
    imu = read_bag(tmp_path / "ins.mcap")[ros.TOPIC_IMU]
    np.testing.assert_array_equal(
        stamps(imu), [341_234_500_000_000 + 50_000_000 * k for k in range(4)]
    )
    expected = np.zeros(9)
    expected[[0, 4, 8]] = (1.5 * DEG) ** 2
    np.testing.assert_allclose(cov(imu, "orientation_covariance"), [expected] * 4, rtol=1e-15)


def test_real_vn100_ymr_capture(vectornav_dir: Path, tmp_path: Path) -> None:
    """The VN-100 Rugged's $VNYMR capture (no time): 975 Imu and MagneticField messages
    at the default 50 Hz, orientation from the printed yaw, pitch and roll."""
    path = vectornav_dir / "vn100-rugged-ymr" / "log.txt"
    done = ros.write(path, tmp_path / "ymr.mcap")
    rec = vn.read(path).messages["YMR"]
    assert (done.message, done.records, len(rec)) == ("YMR", 975, 975)
    bag = read_bag(tmp_path / "ymr.mcap")
    imu, mag = bag[ros.TOPIC_IMU], bag[ros.TOPIC_MAG]
    assert len(imu) == len(mag) == 975
    np.testing.assert_array_equal(stamps(imu), 20_000_000 * np.arange(975))
    ypr = np.stack([rec["yaw"], rec["pitch"], rec["roll"]], axis=-1)
    q_ros = interop.ned_frd_to_enu_flu(qn.ypr_to_quat(ypr, degrees=True))
    np.testing.assert_array_equal(quats(imu), q_ros)
    rate = np.stack([rec[f"rate_{a}"] for a in "xyz"], axis=-1)
    np.testing.assert_array_equal(vec(imu, "angular_velocity"), interop.frd_to_flu(rate))
    accel = vec(imu, "linear_acceleration")
    assert 9.0 < np.median(np.linalg.norm(accel, axis=1)) < 10.6
    field = vec(mag, "magnetic_field")
    assert 1e-5 < np.median(np.linalg.norm(field, axis=1)) < 1e-4  # tens of µT


def test_real_vn310_packets(vectornav_dir: Path, tmp_path: Path) -> None:
    """The VN-310 export's fixed-size rows (pitch near +86.9 deg) sent again as binary
    packets with the Attitude group's quaternion and YprU: stamps the export's
    TimeStartup, orientation and covariance from the sensor's own numbers."""
    with (vectornav_dir / "vn310-binary-export" / "fixedsize-vn310-imu.csv").open() as f:
        header, *lines = list(csv.reader(f))
    full = [line for line in lines if len(line) == len(header)]  # the capture's last is cut
    rows = [{h.split(" [")[0]: v for h, v in zip(header, line, strict=True)} for line in full]

    def values(row: dict[str, str], name: str, axes: str = "XYZ") -> list[float]:
        return [float(row[f"{name}::{a}"]) for a in axes]

    packets = [
        vn.format_binary(
            {
                "time.time_startup": int(r["Time::TimeStartup"]),
                "imu.mag": values(r, "IMU::Mag"),
                "imu.accel": values(r, "IMU::Accel"),
                "imu.angular_rate": values(r, "IMU::AngularRate"),
                "attitude.quaternion": values(r, "Att::Quaternion", "xyzw"),  # exported w first
                "attitude.ypr_uncertainty": values(r, "Att::YprU", "YPR"),
            }
        )
        for r in rows
    ]
    (tmp_path / "vn310.bin").write_bytes(b"".join(packets))
    done = ros.write(tmp_path / "vn310.bin", tmp_path / "vn310.mcap")
    assert done.records == len(rows) == 18
    bag = read_bag(tmp_path / "vn310.mcap")
    imu = bag[ros.TOPIC_IMU]
    np.testing.assert_array_equal(stamps(imu), [int(r["Time::TimeStartup"]) for r in rows])
    wire_q = np.float32([values(r, "Att::Quaternion", "xyzw") for r in rows]).astype(np.float64)
    np.testing.assert_array_equal(quats(imu), interop.ned_frd_to_enu_flu(wire_q))
    # the sensor's own pitch (nose up 86.9 deg) is minus ROS pitch (positive nose down)
    pitch = np.array([float(r["Att::YawPitchRoll::P"]) for r in rows])
    assert np.all(pitch > 86.8)
    np.testing.assert_allclose(interop.ros_ypr(quats(imu), degrees=True)[:, 1], -pitch, atol=1e-3)
    sigma = np.float32([values(r, "Att::YprU", "RPY") for r in rows]).astype(np.float64) * DEG
    np.testing.assert_allclose(
        cov(imu, "orientation_covariance")[:, [0, 4, 8]], sigma**2, rtol=1e-15
    )
    assert np.all(vec(imu, "linear_acceleration")[:, 0] > 9.5)  # specific force along the nose
    assert len(bag[ros.TOPIC_MAG]) == 18


def test_imu_arrays_refuse_bad_times_and_rates() -> None:
    log = vn.read(
        vn.format_binary({"common.time_startup": 2**62, "common.quaternion": [0, 0, 0, 1]})
    )
    ((kind, rec),) = log.messages.items()
    with pytest.raises(UsageError, match=r"byte 0 \(line 1\) has time 4611686018427387904 ns, "):
        ros.imu_arrays(rec, log.fields[kind])
    for rate in (0, -1.0, float("nan"), float("inf")):
        with pytest.raises(UsageError, match="positive number of Hz"):
            ros.imu_arrays(rec[:0], (), rate=rate)


def test_failure_midway_leaves_nothing(tmp_path: Path) -> None:
    """A time no ROS stamp can hold in the log's last batch: an error naming its line,
    and neither the output nor a temporary bag left behind (nor an old file harmed)."""
    good = binary_log(10, ypr_u=False)
    bad = vn.format_binary(
        {
            "common.time_startup": 2**62,
            "common.quaternion": [0, 0, 0, 1],
            "common.angular_rate": [0, 0, 0],
            "common.accel": [0, 0, -9.8],
            "common.mag_pres": [0, 0, 0, 25, 101],
        }
    )
    (tmp_path / "f.bin").write_bytes(good + bad)
    (tmp_path / "old.mcap").write_bytes(b"old")
    for out in (tmp_path / "old.mcap", f"{tmp_path}/bag/"):
        with pytest.raises(UsageError, match=rf"byte {len(good)} \(line 3\) has time {2**62} ns"):
            ros.write(tmp_path / "f.bin", out, batch_bytes=len(good))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.bin", "old.mcap"]
    assert (tmp_path / "old.mcap").read_bytes() == b"old"


def one_error_line(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("quatnav: error: "), err
    return err.removeprefix("quatnav: error: ").rstrip("\n")


def test_cli_writes_and_summarizes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "f.bin").write_bytes(binary_log(5, ypr_u=False))
    assert main(["convert", str(tmp_path / "f.bin"), "-o", str(tmp_path / "f.mcap")]) == 0
    err = capsys.readouterr().err
    assert err.endswith(
        "5 common.0531 records as 5 /imu/data and 5 /imu/mag messages; stamps from "
        "time_startup; 0 rejected runs (0 bytes)\n"
    )
    assert len(read_bag(tmp_path / "f.mcap")[ros.TOPIC_IMU]) == 5
    out = tmp_path / "f"
    assert main(["convert", str(tmp_path / "f.bin"), "-o", f"{out}/", "--rate", "10"]) == 0
    assert "5 /imu/data" in capsys.readouterr().err and (out / "metadata.yaml").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["{tmp}/none.log", "-o", "{tmp}/x.mcap"], "cannot read '{tmp}/none.log': no such file"),
        (["{log}", "-o", "{tmp}/no/x.mcap"], "cannot write '{tmp}/no/x.mcap': the folder"),
        (["{log}", "-o", "{tmp}/"], "cannot write '{tmp}/': it exists (a rosbag2 folder is"),
        (["{log}", "-o", "{tmp}/no/bag/"], "cannot write '{tmp}/no/bag/': the folder '{tmp}/no'"),
        (["{log}", "-o", "{tmp}/x.mcap", "--to", "quat"], "--to does not apply to ROS 2 output"),
        (["{log}", "-o", "{tmp}/x.mcap", "--radians"], "--radians does not apply to ROS 2"),
        (["{log}", "-o", "{tmp}/x.mcap", "--rate", "0"], "--rate must be a positive number"),
        (["{log}", "-o", "{tmp}/x.csv", "--rate", "50"], "--rate applies to ROS 2 output"),
    ],
)
def test_cli_errors_are_one_line(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "ymr.log"
    log.write_text(vn.format_ascii("YPR", [1.0, 2.0, 3.0]))
    argv = ["convert", *(a.format(tmp=tmp_path, log=log) for a in args)]
    assert one_error_line(argv, capsys).startswith(message.format(tmp=tmp_path))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ymr.log"]  # nothing made


def test_cli_without_rosbags(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "ymr.log"
    log.write_text(vn.format_ascii("YPR", [1.0, 2.0, 3.0]))
    monkeypatch.setitem(sys.modules, "rosbags", None)  # import rosbags fails
    argv = ["convert", str(log), "-o", str(tmp_path / "x.mcap")]
    assert one_error_line(argv, capsys) == (
        "ROS 2 output needs rosbags (pip install 'quatnav[ros]')"
    )
    assert main(["convert", str(log), "-o", str(tmp_path / "x.npz")]) == 0  # tables need none
