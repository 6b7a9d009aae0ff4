"""quatnav.interop: the bridges to other conventions, checked against the other libraries.

Each row of the table in docs/CONVENTIONS.md ("Other libraries") that names an installable
library is checked here against that library: scipy, numpy-quaternion (``import
quaternion``), pyquaternion and transforms3d. ROS has no Python library to call here; its
rows are checked against REP 103's axis definitions written out as matrices and against a
``reference_*`` implementation of tf2's fixed-axis roll-pitch-yaw (written from its
definition, not copied). MATLAB cannot run here; its rows are checked against the example
outputs printed in MathWorks' documentation (at the four decimals printed there).

Every bridge also carries one physically described attitude: nose 30° east of north, 10°
nose up, right wing 5° down (yaw 30°, pitch 10°, roll 5°), and the directions of the
body's axes follow from that description alone (``AXES_NED`` below), not from quatnav.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyquaternion
import pytest
import quaternion as npq
import transforms3d
from helpers import reference_tf2_rpy_quat
from scipy.spatial.transform import Rotation

import quatnav as qn
from quatnav import interop

N = 10_000
TOL = 1e-12
DEG = np.pi / 180

# --- The physical attitude: nose 30° east of north, 10° nose up, right wing 5° down. ---
YAW, PITCH, ROLL = 30 * DEG, 10 * DEG, 5 * DEG
_cy, _sy = np.cos(YAW), np.sin(YAW)
_cp, _sp = np.cos(PITCH), np.sin(PITCH)
_cr, _sr = np.cos(ROLL), np.sin(ROLL)
#: The body's FRD axes in NED (rows: nose, right wing, belly). The nose is 10° above the
#: horizon towards heading 30°; the right wing dips 5° below the horizon (down component
#: +cos10 sin5); the belly completes the right-handed triad.
NOSE_NED = np.array([_cp * _cy, _cp * _sy, -_sp])
RIGHT_WING_NED = np.array([_cy * _sp * _sr - _sy * _cr, _sy * _sp * _sr + _cy * _cr, _cp * _sr])
AXES_NED = np.stack([NOSE_NED, RIGHT_WING_NED, np.cross(NOSE_NED, RIGHT_WING_NED)])
#: The same in ROS terms: base_link's FLU axes (nose, left wing, roof) in ENU. The nose
#: is 10° up towards 60° north of east; the left wing rises 5° (up component +cos10 sin5).
NOSE_ENU = np.array([_cp * _sy, _cp * _cy, _sp])
LEFT_WING_ENU = np.array(
    [-(_sy * _sp * _sr + _cy * _cr), -(_cy * _sp * _sr - _sy * _cr), _cp * _sr]
)
AXES_ENU = np.stack([NOSE_ENU, LEFT_WING_ENU, np.cross(NOSE_ENU, LEFT_WING_ENU)])
E = np.eye(3)


def attitude() -> np.ndarray:
    """quatnav's quaternion of the physical attitude."""
    return qn.ypr_to_quat([YAW, PITCH, ROLL])


def test_physical_description_is_consistent() -> None:
    """The expected vectors say what the words say (so the tests below mean something)."""
    assert np.allclose(AXES_NED @ AXES_NED.T, E, atol=TOL)
    assert np.linalg.det(AXES_NED) == pytest.approx(1.0, abs=TOL)
    assert NOSE_NED[2] < 0 and RIGHT_WING_NED[2] == pytest.approx(np.cos(PITCH) * np.sin(ROLL))
    assert np.degrees(np.arctan2(NOSE_NED[1], NOSE_NED[0])) == pytest.approx(30.0, abs=1e-12)

    # The same directions in ENU (east = NED y, north = NED x, up = -NED z); FLU's left
    # wing and roof are FRD's right wing and belly reversed.
    def enu(v_ned: np.ndarray) -> np.ndarray:
        return np.array([v_ned[1], v_ned[0], -v_ned[2]])

    assert np.allclose(AXES_ENU[0], enu(AXES_NED[0]), rtol=0, atol=TOL)
    assert np.allclose(AXES_ENU[1], -enu(AXES_NED[1]), rtol=0, atol=TOL)
    assert np.allclose(AXES_ENU[2], -enu(AXES_NED[2]), rtol=0, atol=TOL)
    assert AXES_ENU[1, 2] == pytest.approx(np.cos(PITCH) * np.sin(ROLL))  # left wing up


def test_physical_attitude_in_quatnav() -> None:
    q = attitude()
    for axis in range(3):
        assert np.allclose(qn.to_ref(q, E[axis]), AXES_NED[axis], rtol=0, atol=TOL)
    assert np.allclose(qn.quat_to_dcm(q), AXES_NED, rtol=0, atol=TOL)  # rows: body axes


# --- scalar order ---------------------------------------------------------------------


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_scalar_first_round_trip(dtype: type, random_quats: Callable) -> None:
    q = random_quats(24, dtype).reshape(2, 3, 4, 4)
    first = interop.to_scalar_first(q)
    assert first.dtype == dtype and first.shape == q.shape
    assert np.array_equal(first[..., 0], q[..., 3])
    assert np.array_equal(first[..., 1:], q[..., :3])
    back = interop.from_scalar_first(first)
    assert np.array_equal(back, q)
    first[..., 0] = 7.0  # a new array, not a view of q
    assert not np.any(q == 7.0)


def test_scalar_first_lists_and_shapes() -> None:
    assert interop.to_scalar_first([0, 0, 0, 1]).tolist() == [1.0, 0.0, 0.0, 0.0]
    assert interop.from_scalar_first([1, 2, 3, 4]).dtype == np.float64
    with pytest.raises(ValueError, match=r"\(\.\.\., 4\)"):
        interop.to_scalar_first([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"\(\.\.\., 4\)"):
        interop.from_scalar_first(1.0)


# --- scipy ----------------------------------------------------------------------------


def test_scipy_round_trip_keeps_sign(rng: np.random.Generator, random_quats: Callable) -> None:
    q = random_quats(N) * rng.uniform(0.1, 10.0, (N, 1))
    unit = q / np.linalg.norm(q, axis=1, keepdims=True)
    back = interop.from_scipy(interop.to_scipy(q))
    assert np.max(np.abs(back - unit)) <= 1e-15
    canon = interop.from_scipy(interop.to_scipy(q), canonical=True)
    assert np.max(np.abs(canon - qn.normalize(q, canonical=True))) <= 1e-15
    assert np.all(canon[:, 3] >= 0)
    single = interop.from_scipy(interop.to_scipy(q[0]))
    assert single.shape == (4,)


def test_scipy_table_row(random_quats: Callable, quat_sign_err: Callable) -> None:
    """scipy: same four numbers; as_matrix() == quat_to_dcm(q).T; r(q) * r(p) == multiply(p, q)."""
    q, p = random_quats(N), random_quats(N)
    r = interop.to_scipy(q)
    assert np.array_equal(r.as_quat(), Rotation.from_quat(q).as_quat())
    assert np.max(np.abs(r.as_matrix() - qn.quat_to_dcm(q).transpose(0, 2, 1))) <= TOL
    v = np.random.default_rng(1).standard_normal((N, 3))
    assert np.max(np.abs(r.apply(v) - qn.to_ref(q, v))) <= TOL * 10
    composed = (interop.to_scipy(q) * interop.to_scipy(p)).as_quat()
    assert np.max(quat_sign_err(qn.multiply(p, q), composed)) <= TOL


def test_scipy_physical_attitude(quat_sign_err: Callable) -> None:
    """The attitude built in scipy from the words, and in quatnav, give the same axes."""
    r = Rotation.from_euler("ZYX", [30, 10, 5], degrees=True)
    q = interop.from_scipy(r)
    assert quat_sign_err(q, attitude()) <= TOL
    assert np.allclose(r.apply(E), AXES_NED, rtol=0, atol=TOL)
    assert np.allclose(interop.to_scipy(attitude()).apply(E), AXES_NED, rtol=0, atol=TOL)
    assert np.allclose(qn.to_ref(q, E), AXES_NED, rtol=0, atol=TOL)
    assert np.allclose(qn.to_body(q, AXES_NED), E, rtol=0, atol=TOL)
    assert np.allclose(qn.quat_to_ypr(q), [YAW, PITCH, ROLL], rtol=0, atol=TOL)


# --- numpy-quaternion (import quaternion) ---------------------------------------------


def test_numpy_quaternion_table_row(random_quats: Callable, quat_sign_err: Callable) -> None:
    """from_float_array(to_scalar_first(q)); as_rotation_matrix == quat_to_dcm(q).T; Q_q * Q_p."""
    q, p = random_quats(N), random_quats(N)
    Q = npq.from_float_array(interop.to_scalar_first(q))
    P = npq.from_float_array(interop.to_scalar_first(p))
    assert np.array_equal(interop.from_scalar_first(npq.as_float_array(Q)), q)
    dcm_t = qn.quat_to_dcm(q).transpose(0, 2, 1)
    assert np.max(np.abs(npq.as_rotation_matrix(Q) - dcm_t)) <= TOL
    composed = interop.from_scalar_first(npq.as_float_array(Q * P))
    assert np.max(quat_sign_err(qn.multiply(p, q), composed)) <= TOL


def test_numpy_quaternion_physical_attitude(quat_sign_err: Callable) -> None:
    yaw = npq.from_rotation_vector([0, 0, YAW])
    pitch = npq.from_rotation_vector([0, PITCH, 0])
    roll = npq.from_rotation_vector([ROLL, 0, 0])
    Q = yaw * pitch * roll  # intrinsic z, then the new y, then the new x
    q = interop.from_scalar_first(npq.as_float_array(Q))
    assert quat_sign_err(q, attitude()) <= TOL
    assert np.allclose(npq.rotate_vectors(Q, E), AXES_NED, rtol=0, atol=TOL)
    Q_from_quatnav = npq.from_float_array(interop.to_scalar_first(attitude()))
    assert np.allclose(npq.rotate_vectors(Q_from_quatnav, E), AXES_NED, rtol=0, atol=TOL)


# --- pyquaternion ---------------------------------------------------------------------


def test_pyquaternion_table_row(random_quats: Callable, quat_sign_err: Callable) -> None:
    """Quaternion(array=to_scalar_first(q)); rotation_matrix == quat_to_dcm(q).T; Q_q * Q_p."""
    q, p = random_quats(500), random_quats(500)
    v = np.random.default_rng(2).standard_normal((500, 3))
    for qi, pi, vi in zip(q, p, v, strict=True):
        Q = pyquaternion.Quaternion(array=interop.to_scalar_first(qi))
        P = pyquaternion.Quaternion(array=interop.to_scalar_first(pi))
        assert np.array_equal(interop.from_scalar_first(Q.elements), qi)
        assert np.max(np.abs(Q.rotation_matrix - qn.quat_to_dcm(qi).T)) <= TOL
        assert np.max(np.abs(np.asarray(Q.rotate(vi)) - qn.to_ref(qi, vi))) <= TOL * 10
        composed = interop.from_scalar_first((Q * P).elements)
        assert quat_sign_err(qn.multiply(pi, qi), composed) <= TOL


def test_pyquaternion_physical_attitude(quat_sign_err: Callable) -> None:
    Q = (
        pyquaternion.Quaternion(axis=[0, 0, 1], angle=YAW)
        * pyquaternion.Quaternion(axis=[0, 1, 0], angle=PITCH)
        * pyquaternion.Quaternion(axis=[1, 0, 0], angle=ROLL)
    )
    q = interop.from_scalar_first(Q.elements)
    assert quat_sign_err(q, attitude()) <= TOL
    for axis in range(3):
        assert np.allclose(Q.rotate(E[axis]), AXES_NED[axis], rtol=0, atol=TOL)
    Q_from_quatnav = pyquaternion.Quaternion(array=interop.to_scalar_first(attitude()))
    assert np.allclose(Q_from_quatnav.rotate(E[0]), NOSE_NED, rtol=0, atol=TOL)


# --- transforms3d ---------------------------------------------------------------------


def test_transforms3d_table_row(random_quats: Callable, quat_sign_err: Callable) -> None:
    """quat2mat(to_scalar_first(q)) == quat_to_dcm(q).T; qmult(q, p); Euler 'rzyx' == 'sxyz'."""
    t3q, t3e = transforms3d.quaternions, transforms3d.euler
    q, p = random_quats(500), random_quats(500)
    ypr = qn.quat_to_ypr(q)
    for qi, pi, (yaw, pitch, roll) in zip(q, p, ypr, strict=True):
        qs, ps = interop.to_scalar_first(qi), interop.to_scalar_first(pi)
        assert np.max(np.abs(t3q.quat2mat(qs) - qn.quat_to_dcm(qi).T)) <= TOL
        composed = interop.from_scalar_first(t3q.qmult(qs, ps))
        assert quat_sign_err(qn.multiply(pi, qi), composed) <= TOL
        # Rotating axes z, y, x is static axes x, y, z with the angles reversed.
        assert quat_sign_err(t3e.euler2quat(yaw, pitch, roll, "rzyx"), qs) <= TOL
        assert quat_sign_err(t3e.euler2quat(roll, pitch, yaw, "sxyz"), qs) <= TOL
        mat = t3e.euler2mat(yaw, pitch, roll, "rzyx")
        assert np.max(np.abs(mat - qn.ypr_to_dcm([yaw, pitch, roll]).T)) <= TOL


def test_transforms3d_physical_attitude(quat_sign_err: Callable) -> None:
    qs = transforms3d.euler.euler2quat(YAW, PITCH, ROLL, "rzyx")
    assert quat_sign_err(interop.from_scalar_first(qs), attitude()) <= TOL
    for axis in range(3):
        rotated = transforms3d.quaternions.rotate_vector(E[axis], qs)
        assert np.allclose(rotated, AXES_NED[axis], rtol=0, atol=TOL)
    back = transforms3d.euler.quat2euler(interop.to_scalar_first(attitude()), "rzyx")
    assert np.allclose(back, [YAW, PITCH, ROLL], rtol=0, atol=TOL)


# --- ROS (REP 103 / 105) --------------------------------------------------------------

#: ENU coordinates from NED ones (REP 103: X east, Y north, Z up).
ENU_FROM_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
#: FLU coordinates from FRD ones (REP 103 body: x forward, y left, z up).
FLU_FROM_FRD = np.diag([1.0, -1.0, -1.0])


def test_ros_physical_attitude(quat_sign_err: Callable) -> None:
    """Nose 30° east of north, 10° up, right wing 5° down, through ROS's frames."""
    q_ros = interop.ned_frd_to_enu_flu(attitude())
    # ROS's meaning of q_ros (Hamilton, active, x y z w, as tf2 and scipy): base_link
    # vectors into ENU. Nose, left wing, roof:
    r = Rotation.from_quat(q_ros)
    assert np.allclose(r.apply(E), AXES_ENU, rtol=0, atol=TOL)
    assert np.allclose(r.apply(E[0]), [_cp * _sy, _cp * _cy, _sp], rtol=0, atol=TOL)
    assert r.apply(E[1])[2] == pytest.approx(np.cos(PITCH) * np.sin(ROLL), abs=TOL)
    assert np.allclose(qn.to_ref(q_ros, E), AXES_ENU, rtol=0, atol=TOL)
    # In ROS's own angles: yaw 60° counter-clockwise from east, pitch -10° (nose up is
    # negative about the left axis), roll 5°; built as tf2 builds it.
    ros_angles = [60 * DEG, -10 * DEG, 5 * DEG]
    assert np.allclose(interop.ros_ypr(q_ros), ros_angles, rtol=0, atol=TOL)
    tf2_q = reference_tf2_rpy_quat(roll=5 * DEG, pitch=-10 * DEG, yaw=60 * DEG)
    assert quat_sign_err(tf2_q, q_ros) <= TOL
    # and back to VectorNav's terms
    back = interop.enu_flu_to_ned_frd(tf2_q)
    assert np.allclose(qn.quat_to_ypr(back), [YAW, PITCH, ROLL], rtol=0, atol=TOL)


def test_ros_frames_as_matrices(random_quats: Callable) -> None:
    """R_ros = ENU_FROM_NED @ C.T @ FRD_FROM_FLU: a base_link vector goes to FRD, then NED,
    then ENU."""
    q = random_quats(N)
    R_ros = Rotation.from_quat(interop.ned_frd_to_enu_flu(q)).as_matrix()
    expected = ENU_FROM_NED @ qn.quat_to_dcm(q).transpose(0, 2, 1) @ FLU_FROM_FRD.T
    assert np.max(np.abs(R_ros - expected)) <= TOL
    # the inverse, from ROS orientations
    q_ros = random_quats(N)
    C = qn.quat_to_dcm(interop.enu_flu_to_ned_frd(q_ros))
    expected_C = FLU_FROM_FRD.T @ Rotation.from_quat(q_ros).as_matrix().transpose(0, 2, 1)
    assert np.max(np.abs(C - expected_C @ ENU_FROM_NED)) <= TOL


def test_ros_closed_form_and_round_trip(rng: np.random.Generator, random_quats: Callable) -> None:
    q = random_quats(N) * rng.uniform(0.1, 10.0, (N, 1))  # linear: norms carry through
    x, y, z, w = q.T
    closed = np.stack([x + y, x - y, w - z, w + z], axis=-1) / np.sqrt(2)
    q_ros = interop.ned_frd_to_enu_flu(q)
    scale = np.linalg.norm(q, axis=1, keepdims=True)
    assert np.max(np.abs(q_ros - closed) / scale) <= 1e-15
    back = interop.enu_flu_to_ned_frd(q_ros)
    assert np.max(np.abs(back - q) / scale) <= 1e-15  # sign included
    assert np.max(np.abs(interop.ned_frd_to_enu_flu(back) - q_ros) / scale) <= 1e-15


def test_ros_named_attitudes() -> None:
    """Level, nose north is ROS yaw 90°; nose east is ROS yaw 0; the map is linear in sign."""
    s = np.sqrt(0.5)
    assert np.allclose(interop.ned_frd_to_enu_flu([0, 0, 0, 1]), [0, 0, s, s], rtol=0, atol=1e-16)
    east = qn.ypr_to_quat([90, 0, 0], degrees=True)
    assert np.allclose(interop.ned_frd_to_enu_flu(east), [0, 0, 0, 1], rtol=0, atol=1e-15)
    assert np.allclose(interop.ned_frd_to_enu_flu(-east), -interop.ned_frd_to_enu_flu(east))
    assert np.allclose(interop.ros_ypr(interop.ned_frd_to_enu_flu(east)), 0, atol=1e-15)


def test_ros_body_vectors_frd_to_flu(rng: np.random.Generator, random_quats: Callable) -> None:
    """frd_to_flu is FLU_FROM_FRD @ v, exactly, its own inverse, and the body half of
    ned_frd_to_enu_flu: a body vector taken into the world frame is the same vector in
    ENU whichever frames it went through."""
    v = rng.normal(0, 3, (N, 3))
    flu = interop.frd_to_flu(v)
    np.testing.assert_array_equal(flu, v @ FLU_FROM_FRD.T)
    np.testing.assert_array_equal(interop.frd_to_flu(flu), v)
    q = random_quats(N)
    in_enu = qn.to_ref(interop.ned_frd_to_enu_flu(q), flu)
    assert np.max(np.abs(in_enu - qn.to_ref(q, v) @ ENU_FROM_NED.T)) <= 1e-13
    assert interop.frd_to_flu(v.astype(np.float32)).dtype == np.float32
    assert interop.frd_to_flu([1, 2, 3]).tolist() == [1.0, -2.0, -3.0]
    out = np.empty((N, 3))
    assert interop.frd_to_flu(v, out=out) is out
    np.testing.assert_array_equal(out, flu)
    with pytest.raises(ValueError, match="shape"):
        interop.frd_to_flu(np.zeros((2, 4)))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_ros_dtype_and_shapes(dtype: type, random_quats: Callable) -> None:
    q = random_quats(24).reshape(2, 3, 4, 4)
    got = interop.ned_frd_to_enu_flu(q.astype(dtype))
    assert got.dtype == dtype and got.shape == q.shape
    tol = TOL if dtype == np.float64 else 8 * float(np.finfo(np.float32).eps)
    assert np.max(np.abs(got - interop.ned_frd_to_enu_flu(q))) <= tol
    assert interop.enu_flu_to_ned_frd(got).dtype == dtype
    assert interop.ned_frd_to_enu_flu([0, 0, 0, 1]).dtype == np.float64


def test_ros_ypr_expression(
    random_quats: Callable, angle_err: Callable, quat_sign_err: Callable
) -> None:
    """ros_ypr(ned_frd_to_enu_flu(q)) == [pi/2 - yaw, -pitch, roll]; ypr_to_quat inverts it
    as tf2's setRPY would."""
    q = random_quats(N)
    yaw, pitch, roll = qn.quat_to_ypr(q).T
    got = interop.ros_ypr(interop.ned_frd_to_enu_flu(q))
    free = np.cos(pitch) > 1e-3  # yaw and roll are ill-conditioned only at the lock
    assert free.sum() > 0.99 * N
    expected = np.stack([np.pi / 2 - yaw, -pitch, roll], axis=-1)
    assert np.max(angle_err(got[free], expected[free])) <= TOL
    assert np.all((got[:, 0] > -np.pi) & (got[:, 0] <= np.pi))
    degrees = interop.ros_ypr(interop.ned_frd_to_enu_flu(q), degrees=True)
    assert np.max(np.abs(degrees - np.degrees(got))) <= 1e-12
    tf2_q = np.array([reference_tf2_rpy_quat(r, p, y) for y, p, r in got[:200]])
    assert np.max(quat_sign_err(qn.ypr_to_quat(got[:200]), tf2_q)) <= TOL


# --- MATLAB Aerospace Toolbox (documented examples) -----------------------------------

#: Examples printed in MathWorks' Aerospace Toolbox reference pages (quat2dcm, angle2quat,
#: quat2angle, dcm2quat, quatrotate), to the four decimals printed there.
MATLAB_PRINTED = 5e-5


def test_matlab_documented_examples() -> None:
    """quat2dcm(qm) == quat_to_dcm(from_scalar_first(qm)); angle2quat(y, p, r) ==
    to_scalar_first(ypr_to_quat([y, p, r])); quat2angle(qm) == quat_to_ypr(...);
    dcm2quat(C) == to_scalar_first(dcm_to_quat(C)); quatrotate(qm, v) == to_body(...)."""
    qm = np.array([[1, 0, 1, 0], [1, 0.5, 0.3, 0.1]])  # scalar first, not normalized
    q = interop.from_scalar_first(qm)
    dcm = [
        [[0, 0, -1], [0, 1, 0], [1, 0, 0]],
        [[0.8519, 0.3704, -0.3704], [0.0741, 0.6148, 0.7852], [0.5185, -0.6963, 0.4963]],
    ]
    assert np.max(np.abs(qn.quat_to_dcm(q) - dcm)) <= MATLAB_PRINTED
    angle2quat = interop.to_scalar_first(qn.ypr_to_quat([0.7854, 0.1, 0.0]))
    assert np.max(np.abs(angle2quat - [0.9227, -0.0191, 0.0462, 0.3822])) <= MATLAB_PRINTED
    assert np.max(np.abs(qn.quat_to_ypr(q[0]) - [0, 1.5708, 0])) <= MATLAB_PRINTED
    swap = np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]])
    dcm2quat = interop.to_scalar_first(qn.dcm_to_quat(swap))
    assert np.max(np.abs(dcm2quat - [0, 0.7071, 0.7071, 0])) <= MATLAB_PRINTED
    rotated = qn.to_body(q, [[1, 1, 1], [2, 3, 4]])
    assert np.max(np.abs(rotated - [[-1, 1, 1], [1.3333, 5.1333, 0.9333]])) <= MATLAB_PRINTED
    assert np.max(np.abs(qn.to_body(q[0], [2, 3, 4]) - [-4, 3, 2])) <= 1e-15
    assert np.max(np.abs(qn.to_body(q[1], [1, 1, 1]) - [0.8519, 1.4741, 0.3185])) <= MATLAB_PRINTED


def test_worked_numbers_in_conventions_doc() -> None:
    """The numbers printed in docs/CONVENTIONS.md, "Other libraries" (yaw 30°, pitch 10°,
    roll 5°)."""
    q = attitude()
    assert np.allclose(q, [0.019437, 0.095352, 0.253917, 0.962318], rtol=0, atol=5e-7)
    assert np.allclose(qn.quat_to_ypr(q), [0.523599, 0.174533, 0.087266], rtol=0, atol=5e-7)
    q_ros = interop.ned_frd_to_enu_flu(q)
    assert np.allclose(q_ros, [0.081168, -0.053681, 0.500916, 0.860008], rtol=0, atol=5e-7)
    qm = interop.to_scalar_first(q)
    assert np.allclose(qm, [0.962318, 0.019437, 0.095352, 0.253917], rtol=0, atol=5e-7)
    assert np.allclose(qn.quat_to_dcm(q)[0], [0.852869, 0.492404, -0.173648], rtol=0, atol=5e-7)
    assert np.allclose(qn.quat_to_dcm(q)[1], [-0.484991, 0.870297, 0.085832], rtol=0, atol=5e-7)
    assert np.allclose(qn.quat_to_dcm(q)[2], [0.193389, 0.011015, 0.981060], rtol=0, atol=5e-7)


def test_scipy_import_is_lazy() -> None:
    """quatnav.interop itself imports no scipy (only to_scipy/from_scipy do)."""
    import subprocess
    import sys

    code = "import sys, quatnav.interop; print('scipy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


# --- out= ---------------------------------------------------------------------


def test_from_scipy_out() -> None:
    from scipy.spatial.transform import Rotation

    r = Rotation.from_quat([[0, 0, -0.6, -0.8], [0, 0, 0.6, 0.8]])
    out = np.empty((2, 4))
    assert interop.from_scipy(r, out=out) is out
    np.testing.assert_array_equal(out, interop.from_scipy(r))
    assert interop.from_scipy(r, canonical=True, out=out) is out
    np.testing.assert_array_equal(out, [[0, 0, 0.6, 0.8], [0, 0, 0.6, 0.8]])
