"""What the test modules share: the independent reference implementations (named
``reference_*``, in float64, written from AN002 or from first principles; not the
library's code), the scipy oracles (``scipy_*``), the analytic coning motion, the
named edge cases and the hypothesis strategies.

The conventions under test (docs/CONVENTIONS.md): q = [x, y, z, w] scalar last,
v_body = C @ v_ref, yaw-pitch-roll 3-2-1. scipy is scalar last too but active: its
matrix maps body vectors into the reference frame, so quatnav's DCM is scipy's matrix
transposed and quatnav's yaw/pitch/roll is scipy's intrinsic "ZYX" sequence.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

DTYPES = [np.float64, np.float32]
K = 8  # roundings allowed per conversion or operation, in units of eps(dtype)
FAST = settings(max_examples=120, deadline=None)
HALF_PI = np.pi / 2
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def eps(dtype: type) -> float:
    return float(np.finfo(dtype).eps)


def f64(x: Any) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)


def cast(x: Any, dtype: type) -> np.ndarray:
    return np.asarray(x).astype(dtype)


def unit(q: Any) -> np.ndarray:
    q = f64(q)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def norm(x: Any) -> np.ndarray:
    """Euclidean norm over the last axis without underflow (|x| = 1e-300 stays 1e-300)."""
    x = f64(x)
    m = np.max(np.abs(x), axis=-1, keepdims=True)
    scaled = np.divide(x, m, out=np.zeros_like(x), where=m > 0)
    return (m * np.linalg.norm(scaled, axis=-1, keepdims=True))[..., 0]


def cross_matrix(w: np.ndarray) -> np.ndarray:
    """[w x], so that cross_matrix(w) @ v == np.cross(w, v)."""
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


# --- AN002, term by term -----------------------------------------------------------------


def reference_dcm(q: np.ndarray) -> np.ndarray:
    """AN002 section 3 (q0..q3 = x, y, z, w) on q/|q|; broadcasts over leading axes."""
    q0, q1, q2, q3 = np.moveaxis(unit(q), -1, 0)
    rows = [
        [q3**2 + q0**2 - q1**2 - q2**2, 2 * (q0 * q1 + q3 * q2), 2 * (q0 * q2 - q3 * q1)],
        [2 * (q0 * q1 - q3 * q2), q3**2 - q0**2 + q1**2 - q2**2, 2 * (q1 * q2 + q3 * q0)],
        [2 * (q0 * q2 + q3 * q1), 2 * (q1 * q2 - q3 * q0), q3**2 - q0**2 - q1**2 + q2**2],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def reference_ypr(q: np.ndarray) -> np.ndarray:
    """AN002 section 2 (tan^-1 read as the quadrant-correct atan2)."""
    q0, q1, q2, q3 = unit(q)
    yaw = np.arctan2(2 * (q0 * q1 + q3 * q2), q3**2 - q2**2 - q1**2 + q0**2)
    pitch = np.arcsin(np.clip(-2 * (q0 * q2 - q1 * q3), -1, 1))
    roll = np.arctan2(2 * (q1 * q2 + q0 * q3), q3**2 + q2**2 - q1**2 - q0**2)
    return np.array([yaw, pitch, roll])


def reference_dcm_to_quat(C: np.ndarray) -> np.ndarray:
    """AN002 section 4; only valid (well conditioned) for trace(C) > 0."""
    q3 = 0.5 * np.sqrt(C[0, 0] + C[1, 1] + C[2, 2] + 1)
    return np.array(
        [
            (C[1, 2] - C[2, 1]) / (4 * q3),
            (C[2, 0] - C[0, 2]) / (4 * q3),
            (C[0, 1] - C[1, 0]) / (4 * q3),
            q3,
        ]
    )


def reference_quat_rate(q: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """AN002 section 5: q_dot = 1/2 Xi(q) [0, w], Xi = [[w I + [v x]], [-v^T]], so
    q_dot_v = 1/2 (w omega - omega x v); broadcasts."""
    q, omega = f64(q), f64(omega)
    v, w = q[..., :3], q[..., 3:]
    return 0.5 * np.concatenate(
        [w * omega - np.cross(omega, v), -np.sum(v * omega, axis=-1, keepdims=True)], axis=-1
    )


def reference_elementary_dcm(ypr: np.ndarray) -> np.ndarray:
    """C = R1(roll) R2(pitch) R3(yaw), the frame rotations of AN002 section 3."""
    yaw, pitch, roll = f64(ypr)

    def frame(axis: int, a: float) -> np.ndarray:
        i, j = (axis + 1) % 3, (axis + 2) % 3  # cyclic, so R2 gets -sin at [0, 2]
        m = np.eye(3)
        m[i, i] = m[j, j] = np.cos(a)
        m[i, j], m[j, i] = np.sin(a), -np.sin(a)
        return m

    return frame(0, roll) @ frame(1, pitch) @ frame(2, yaw)


def reference_axis_angle(axis: Any, angle: float) -> np.ndarray:
    """[e sin(angle/2), cos(angle/2)], e = axis/|axis| (AN002 section 1)."""
    e = unit(axis)
    return np.append(e * np.sin(angle / 2), np.cos(angle / 2))


def reference_rotvec(r: np.ndarray) -> np.ndarray:
    """[e sin(theta/2), cos(theta/2)] for r = theta e (identity for r = 0); broadcasts."""
    r = f64(r)
    theta = np.linalg.norm(r, axis=-1, keepdims=True)
    safe = np.where(theta > 0, theta, 1.0)
    scale = np.where(theta > 0, np.sin(theta / 2) / safe, 0.5)
    return np.concatenate([r * scale, np.cos(theta / 2)], axis=-1)


# --- the Hamilton product and what is built on it ------------------------------------------


def reference_hamilton(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a b, scalar last, in float64 (broadcasts)."""
    a, b = f64(a), f64(b)
    av, aw, bv, bw = a[..., :3], a[..., 3:], b[..., :3], b[..., 3:]
    vec = aw * bv + bw * av + np.cross(av, bv)
    return np.concatenate([vec, aw * bw - np.sum(av * bv, axis=-1, keepdims=True)], axis=-1)


def reference_compose(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The quaternion of C(p) C(q) in this convention: the Hamilton product q p.

    (C(q) = R(q)^T with R the active matrix of the Hamilton product, so
    C(p) C(q) = (R(q) R(p))^T.)
    """
    return reference_hamilton(q, p)


def reference_angle(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Angle of the relative attitude, 2 atan2(|v|, |w|) of conj(p) q, in float64."""
    p, q = unit(p), unit(q)
    conj = p * np.array([-1.0, -1.0, -1.0, 1.0])
    rel = reference_hamilton(conj, q)
    return 2 * np.arctan2(norm(rel[..., :3]), np.abs(rel[..., 3]))


def reference_exact_step(q: np.ndarray, omega: np.ndarray, t: float) -> np.ndarray:
    """q(t) under a constant *body* rate: q(t) = q (x) exp(omega t / 2)."""
    rate = np.linalg.norm(omega)
    if rate == 0:
        return q.copy()
    half = 0.5 * rate * t
    return reference_hamilton(q, np.append(omega / rate * np.sin(half), np.cos(half)))


def reference_slerp(p: np.ndarray, q: np.ndarray, t: float) -> np.ndarray:
    """p moved by the fraction t of the shortest rotation that takes it to q.

    d = conj(p) q (Hamilton) with d_w >= 0, so q = p d = reference_compose(d, p) and
    the result is p d^t (d^t: the same axis, t times the angle).
    """
    p, q = unit(p), unit(q)
    d = reference_hamilton(p * np.array([-1.0, -1.0, -1.0, 1.0]), q)
    if d[3] < 0:
        d = -d
    half = np.arctan2(np.linalg.norm(d[:3]), d[3])
    if half == 0:
        return p
    axis = d[:3] / np.linalg.norm(d[:3])
    return reference_hamilton(p, np.append(axis * np.sin(t * half), np.cos(t * half)))


def reference_mean(q: np.ndarray, w: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """Markley et al. 2007 with numpy's eigh: top eigenvector of sum w q q^T, and the gap."""
    q = unit(q)
    w = np.ones(len(q)) if w is None else f64(w)
    M = np.einsum("i,ij,ik->jk", w, q, q)
    vals, vecs = np.linalg.eigh(M)
    top = vecs[:, -1]
    return top * np.sign(top[3]), float(vals[-1] - vals[-2])


def reference_align(v_ref: np.ndarray, v_body: np.ndarray, w: np.ndarray | None = None):
    """Wahba by SVD (Markley 1988): C maximizing sum w b^T C r over rotations."""
    r, b = unit(v_ref), unit(v_body)
    w = np.ones(len(r)) if w is None else f64(w)
    B = np.einsum("i,ij,ik->jk", w, b, r)
    u, _, vt = np.linalg.svd(B)
    C = u @ np.diag([1.0, 1.0, np.linalg.det(u) * np.linalg.det(vt)]) @ vt
    return Rotation.from_matrix(C.T).as_quat()


def reference_tf2_rpy_quat(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """[x, y, z, w] of tf2's setRPY: fixed axes, roll about X, then pitch about Y, then yaw
    about Z (REP 103), i.e. Rz(yaw) Ry(pitch) Rx(roll) acting on base_link vectors; written
    from that definition as the Hamilton product of the three axis quaternions."""
    x, y, z = np.eye(3)
    return reference_hamilton(
        reference_hamilton(reference_axis_angle(z, yaw), reference_axis_angle(y, pitch)),
        reference_axis_angle(x, roll),
    )


# --- kinematics ----------------------------------------------------------------------------


def reference_body_rate(q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    """omega = 2 Xi(q)^T q_dot / |q|^2 = 2 (w q_dot_v - q_dot_w v - v x q_dot_v) / |q|^2."""
    q, d = f64(q), f64(qdot)
    v, w, dv, dw = q[..., :3], q[..., 3:], d[..., :3], d[..., 3:]
    return 2 * (w * dv - dw * v - np.cross(v, dv)) / np.sum(q * q, axis=-1, keepdims=True)


def reference_rk4_step(q, w0, w_mid, w1, h):
    """One classical RK4 step of q_dot = quat_rate(q, omega(t)), then normalized."""
    k1 = reference_quat_rate(q, w0)
    k2 = reference_quat_rate(q + h / 2 * k1, w_mid)
    k3 = reference_quat_rate(q + h / 2 * k2, w_mid)
    k4 = reference_quat_rate(q + h * k3, w1)
    return unit(q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4))


def reference_mid_rate(t: np.ndarray, omega: np.ndarray, k: int, points: int) -> np.ndarray:
    """Rate at the middle of [t_k, t_k+1] from the Lagrange polynomial through `points`
    samples centred on the interval, shifted inward at the ends (fewer if the series is
    shorter)."""
    n = len(t)
    points = min(points, n)
    start = min(max(k - (points // 2 - 1), 0), n - points)
    nodes = t[start : start + points]
    x = 0.5 * (t[k] + t[k + 1])
    weights = np.array(
        [
            np.prod([(x - nodes[m]) / (nodes[i] - nodes[m]) for m in range(points) if m != i])
            for i in range(points)
        ]
    )
    return weights @ omega[start : start + points]


def reference_integrate(q0, omega, t, points: int = 6) -> np.ndarray:
    """integrate()'s documented algorithm: RK4 per interval, mid-step rate from the
    polynomial through `points` samples (6: the quintic of the docstring)."""
    q = unit(q0)
    out = [q]
    for k in range(len(t) - 1):
        mid = reference_mid_rate(t, omega, k, points)
        q = reference_rk4_step(q, omega[k], mid, omega[k + 1], t[k + 1] - t[k])
        out.append(q)
    return np.array(out)


# --- coning motion (GUIDE.md; derived in test_kinematics.py) ------------------------------

ALPHA = np.radians(10.0)  # cone half-angle
BIG_OMEGA = 2 * np.pi * 2.0  # coning rate, rad/s


def coning_q(t: np.ndarray, alpha: float = ALPHA, rate: float = BIG_OMEGA) -> np.ndarray:
    a, b = np.sin(alpha / 2), np.cos(alpha / 2)
    t = f64(t)
    return np.stack([0 * t, a * np.cos(rate * t), a * np.sin(rate * t), b + 0 * t], axis=-1)


def coning_qdot(t: np.ndarray, alpha: float = ALPHA, rate: float = BIG_OMEGA) -> np.ndarray:
    a = np.sin(alpha / 2)
    t = f64(t)
    return np.stack(
        [0 * t, -a * rate * np.sin(rate * t), a * rate * np.cos(rate * t), 0 * t], axis=-1
    )


def coning_omega(t: np.ndarray, alpha: float = ALPHA, rate: float = BIG_OMEGA) -> np.ndarray:
    t = f64(t)
    return np.stack(
        [
            -2 * rate * np.sin(alpha / 2) ** 2 + 0 * t,
            -rate * np.sin(alpha) * np.sin(rate * t),
            rate * np.sin(alpha) * np.cos(rate * t),
        ],
        axis=-1,
    )


def coning_dtheta(t1: np.ndarray, t2: np.ndarray, alpha: float = ALPHA, rate: float = BIG_OMEGA):
    t1, t2 = f64(t1), f64(t2)
    return np.stack(
        [
            -2 * rate * np.sin(alpha / 2) ** 2 * (t2 - t1),
            np.sin(alpha) * (np.cos(rate * t2) - np.cos(rate * t1)),
            np.sin(alpha) * (np.sin(rate * t2) - np.sin(rate * t1)),
        ],
        axis=-1,
    )


# --- scipy as the oracle -------------------------------------------------------------------


def scipy_euler(q: np.ndarray, seq: str, degrees: bool = False) -> np.ndarray:
    """scipy's Euler angles of q (its gimbal-lock notice silenced)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return Rotation.from_quat(f64(q)).as_euler(seq, degrees=degrees)


def scipy_ypr(q: np.ndarray, degrees: bool = False) -> np.ndarray:
    return scipy_euler(q, "ZYX", degrees)


def scipy_dcm(q: np.ndarray) -> np.ndarray:
    """C with v_body = C v_ref: scipy's active matrix of q/|q|, transposed."""
    return Rotation.from_quat(f64(q)).as_matrix().swapaxes(-1, -2)


def scipy_matrix_of_euler(angles: np.ndarray, seq: str) -> np.ndarray:
    return Rotation.from_euler(seq, f64(angles)).as_matrix()


# --- named edge cases and strategies -------------------------------------------------------


def from_ypr(yaw: float, pitch: float, roll: float) -> np.ndarray:
    return Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_quat()


EDGE_QUATS: dict[str, np.ndarray] = {
    "identity": IDENTITY,
    "w = 1e-12 (almost 180 deg)": np.array([0.6, 0.0, 0.8, 1e-12]),
    "exactly 180 deg about x": np.array([1.0, 0.0, 0.0, 0.0]),
    "exactly 180 deg about z": np.array([0.0, 0.0, 1.0, 0.0]),
    "exactly 180 deg about z, -0.0 scalar": np.array([0.0, 0.0, -1.0, -0.0]),
    "exactly 180 deg oblique": np.array([0.0, 0.6, 0.8, 0.0]),
    "1e-5 rad rotation": np.array([0.0, 0.6 * np.sin(5e-6), 0.8 * np.sin(5e-6), np.cos(5e-6)]),
    "1e-10 rad rotation": reference_axis_angle([1, 2, 3], 1e-10),
    "subnormal vector part (2e-323 rad)": np.array([5e-324, 5e-324, 5e-324, 1.0]),
    "float32-subnormal vector part": np.array([1.4e-45, 1.4e-45, 1.4e-45, 1.0]),
    "exact gimbal lock +90 (non-unit)": np.array([0.0, 1.0, 0.0, 1.0]),
    "exact gimbal lock -90 (non-unit)": np.array([0.0, 1.0, 0.0, -1.0]),
    "exact gimbal lock +90 with heading": np.array([-0.5, 0.5, 0.5, 0.5]),
    "near gimbal lock (1e-7 rad)": from_ypr(0.3, HALF_PI - 1e-7, -2.0),
    "near gimbal lock (-1e-9 rad)": from_ypr(-2.5, -HALF_PI + 1e-9, 1.0),
    "non-unit x1e3": 1e3 * np.array([0.1, -0.2, 0.3, 0.9]),
    "non-unit x1e-3": 1e-3 * np.array([0.1, -0.2, 0.3, 0.9]),
    "negative scalar": np.array([0.1, 0.2, -0.3, -0.9]),
}


def with_edges(names: str | tuple[str, ...], table: dict[str, Any], **fixed: Any) -> Callable:
    """Attach every entry of `table` as a named hypothesis @example: the value goes to the
    argument `names` (a tuple of values for a tuple of names), `fixed` to the others."""
    keys = (names,) if isinstance(names, str) else names

    def deco(f: Callable) -> Callable:
        for label, value in table.items():
            values = (value,) if isinstance(names, str) else value
            f = example(**dict(zip(keys, values, strict=True)), **fixed).via(label)(f)
        return f

    return deco


finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False, width=64)
quats = arrays(np.float64, 4, elements=finite).filter(lambda q: np.linalg.norm(q) > 1e-3)
axes = arrays(np.float64, 3, elements=finite).filter(lambda e: np.linalg.norm(e) > 1e-3)
omegas = arrays(np.float64, 3, elements=st.floats(-20.0, 20.0, width=64))
vectors = arrays(np.float64, 3, elements=st.floats(-100.0, 100.0, width=64))

# --- tolerances against scipy --------------------------------------------------------------

TOL64 = 1e-12  # float64 against scipy
EPS32 = float(np.finfo(np.float32).eps)
# float32: headroom for a dozen roundings in a conversion (argument sums of four
# products, atan2/sqrt ulps), against scipy in float64 on the same float32 numbers
K32 = 8


def flat_tol(dtype: type) -> float:
    return TOL64 if dtype == np.float64 else K32 * EPS32


def quat_property(f: Callable) -> Callable:
    """A property of one quaternion q, in float64 and float32: hypothesis' quaternions
    and every named edge case of EDGE_QUATS."""
    f = with_edges("q", EDGE_QUATS)(FAST(f))
    return pytest.mark.parametrize("dtype", DTYPES)(given(q=quats)(f))


# --- VectorNav sentences in the shapes real files keep them ----------------------------------
# (built at test time from the real captures, which never enter the repository)

NMEA_GGA = b"$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n"
NMEA_RMC = b"$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\r\n"


def capture_sentences(path: Any) -> list[bytes]:
    """The complete ``$VN`` sentences of a capture file, without their line ends."""
    lines = path.read_bytes().splitlines()
    return [ln for ln in lines if re.fullmatch(rb"\$VN[A-Z]{3},[^*$]*\*[0-9A-F]{2}", ln)]


def sentence_values(sentences: list[bytes]) -> np.ndarray:
    """The numbers printed in each sentence, read by Python (an oracle of the parser)."""
    return np.array([[float(v) for v in s.split(b"*")[0].split(b",")[1:]] for s in sentences])


def csv_cells(sentences: list[bytes], line_end_inside: bool = False) -> bytes:
    """A spreadsheet or ROS export: one row per sentence, the sentence in a quoted cell
    (closed right after its checksum, or after the sentence's own CR LF)."""
    end = b"\r\n" if line_end_inside else b""
    rows = [b"index,time,raw\n"]
    rows += [b'%d,%.3f,"%s%s"\n' % (k, 0.05 * k, s, end) for k, s in enumerate(sentences)]
    return b"".join(rows)
