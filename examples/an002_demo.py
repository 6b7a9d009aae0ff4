"""Worked example of AN002 "Quaternion Math" (run by ``make demo``).

Takes attitudes as a VectorNav sensor reports them (yaw, pitch, roll in degrees)
and as quaternions (scalar last), converts them through every representation
of the note, and prints one table: the quaternion, the DCM, back to yaw/pitch/
roll, the principal axis and angle, and the quaternion rate for a body rate.
Includes the cases where the note's own formulas break: 180-degree rotations
(its DCM-to-quaternion formula divides by zero) and pitch at and near 90
degrees (its asin loses digits, and yaw and roll become ambiguous).
"""

from __future__ import annotations

import numpy as np

import quatnav as qn

# (name, yaw, pitch, roll) in degrees, as the sensor prints them
ATTITUDES_YPR = [
    ("level, north", 0.0, 0.0, 0.0),
    ("heading east", 90.0, 0.0, 0.0),
    ("climb 30, bank 45", -135.0, 30.0, 45.0),
    ("inverted (roll 180)", 10.0, 0.0, 180.0),
    ("heading south (yaw 180)", 180.0, 0.0, 0.0),
    ("pitch 89.9999", 40.0, 89.9999, 15.0),
    ("pitch 90 (in degrees)", 40.0, 90.0, 15.0),
]
# quaternions [x, y, z, w] straight from a sensor's $VNQTN output
ATTITUDES_QUAT = [
    ("180 about [1,1,1]/sqrt3", np.array([1.0, 1.0, 1.0, 0.0]) / np.sqrt(3)),
    ("w = 1e-12 (almost 180)", np.array([0.6, 0.0, 0.8, 1e-12])),
    ("1e-5 rad about x", np.array([np.sin(0.5e-5), 0.0, 0.0, np.cos(0.5e-5)])),
    ("exact lock: w = y, x = -z", np.array([0.3, 0.5, -0.3, 0.5]) / np.sqrt(0.68)),
]
BODY_RATE = np.array([0.1, -0.2, 0.3])  # rad/s, body frame, as in $VNQMR


def main() -> None:
    names = [a[0] for a in ATTITUDES_YPR] + [a[0] for a in ATTITUDES_QUAT]
    q = np.concatenate(
        [
            qn.ypr_to_quat(np.array([a[1:] for a in ATTITUDES_YPR]), degrees=True),
            np.array([a[1] for a in ATTITUDES_QUAT]),
        ]
    )
    C = qn.quat_to_dcm(q)  # AN002 §3
    q_back = qn.dcm_to_quat(C)  # AN002 §4, largest pivot
    ypr = qn.quat_to_ypr(q, degrees=True)  # AN002 §2
    ypr_from_dcm = qn.dcm_to_ypr(C, degrees=True)
    axis, angle = qn.quat_to_axis_angle(q, degrees=True)
    qdot = qn.quat_rate(q, BODY_RATE)  # AN002 §5

    np.set_printoptions(precision=6, suppress=True, sign=" ")
    print("quatnav worked example of VectorNav AN002 (quaternion scalar last: x, y, z, w)")
    print(f"body rate for q-dot: {BODY_RATE} rad/s\n")
    header = (
        f"{'attitude':<26}{'quaternion [x y z w]':<44}{'yaw/pitch/roll [deg]':<36}"
        f"{'axis':<27}{'angle':>9}"
    )
    print(header)
    print("-" * len(header))
    for i, name in enumerate(names):
        quat = " ".join(f"{v:10.7f}" for v in q[i])
        angles = " ".join(f"{v:11.6f}" for v in ypr[i])
        ax = " ".join(f"{v:8.5f}" for v in axis[i])
        print(f"{name:<26}{quat:<44}{angles:<36}{ax:<27}{angle[i]:9.4f}")

    print("\nround trips (max abs differences; quaternions compared up to sign)")
    sign = np.where(np.sum(q_back * q, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    print(f"  dcm_to_quat(quat_to_dcm(q)) - q       : {np.abs(sign * q_back - q).max():.1e}")
    print(
        "  ypr_to_dcm(dcm_to_ypr(C)) - C         : "
        f"{np.abs(qn.ypr_to_dcm(ypr_from_dcm, degrees=True) - C).max():.1e}"
    )
    print(
        "  axis_angle_to_quat(axis, angle) - q   : "
        f"{np.abs(qn.axis_angle_to_quat(axis, angle, degrees=True) - q).max():.1e}"
    )

    print("\nDCM of 'climb 30, bank 45' (v_body = C v_ref, rows = body axes in NED):")
    print(C[2])
    print("\nq-dot of 'climb 30, bank 45' for the body rate above [1/s]:")
    print(qdot[2])
    print(
        "\nNear pitch 90 only yaw - roll is well defined: 'pitch 90 (in degrees)' is off the"
        "\nlock by a rounding error, and its yaw and roll are the exact ones of that quaternion,"
        "\nwith yaw - roll = 40 - 15 = 25 degrees kept. At the exact lock (last row) roll is 0"
        "\nand the whole heading is in yaw."
    )


if __name__ == "__main__":
    main()
