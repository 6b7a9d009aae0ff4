"""The AN002 conversions: thin wrappers over the C core's generalized ufuncs.

Every function broadcasts over leading axes, keeps float32 as float32 (other
inputs compute in float64), accepts ``out=`` and returns NaN where the input is
invalid. The math lives in the C core (``c/src``); nothing here re-implements it.
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from . import _ext
from ._api import Array, gufunc

__all__ = [
    "axis_angle_to_quat",
    "dcm_to_quat",
    "dcm_to_ypr",
    "quat_rate",
    "quat_to_axis_angle",
    "quat_to_dcm",
    "quat_to_ypr",
    "ypr_to_dcm",
    "ypr_to_quat",
]


@gufunc(_ext.axis_angle_to_quat)
def axis_angle_to_quat(
    axis: ArrayLike, angle: ArrayLike, degrees: bool = False, out: Array | None = None
) -> Array:
    """Quaternion of a rotation by ``angle`` about a principal axis (AN002 §1, §2).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Principal axis; normalized inside, so any non-zero length is accepted.
    angle : array_like, shape (...)
        Principal angle in radians (degrees with ``degrees=True``).
    degrees : bool, default False
        ``angle`` is in degrees.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        ``[e sin(angle/2), cos(angle/2)]`` with ``e = axis/|axis|``, scalar-last order
        (x, y, z, w). The sign is the formula's: angles beyond pi give ``q[..., 3] < 0``.
        A zero or non-finite axis, or a non-finite angle, gives NaN.

    See Also
    --------
    quat_to_axis_angle : The inverse.

    Examples
    --------
    A quarter turn about the down axis (z, NED) is a yaw of 90 degrees:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.axis_angle_to_quat([0, 0, 2], np.pi / 2).round(12)
    array([0.        , 0.        , 0.70710678, 0.70710678])
    >>> qn.axis_angle_to_quat([0, 0, 1], 90, degrees=True).round(12)
    array([0.        , 0.        , 0.70710678, 0.70710678])
    """
    return (_ext.axis_angle_to_quat_degrees if degrees else _ext.axis_angle_to_quat)(
        axis, angle, out=out
    )


@gufunc(_ext.quat_to_axis_angle)
def quat_to_axis_angle(
    q: ArrayLike, degrees: bool = False, out: tuple[Array, Array] | None = None
) -> tuple[Array, Array]:
    """Principal axis and angle of a quaternion.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); treated as ``q/|q|``.
    degrees : bool, default False
        Return the angle in degrees instead of radians.
    out : tuple of two ndarrays, shapes (..., 3) and (...), optional
        Where to write axis and angle.

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit principal axis; ``[0, 0, 1]`` when the angle is 0.
    angle : ndarray, shape (...)
        Principal angle in radians, in [0, pi] (degrees, in [0, 180], with
        ``degrees=True``).

    Notes
    -----
    Defined by ``axis_angle_to_quat(axis, angle) == ±q/|q|``. The angle is
    ``2 atan2(|v|, |w|)``, which keeps full relative precision for rotations as
    small as 1e-300 rad (``2 acos(w)`` loses all of it below 1e-8 rad).

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn

    A quaternion and its negative are the same attitude; the angle stays in [0, pi]:

    >>> axis, angle = qn.quat_to_axis_angle([0.6 * np.sin(2.5), 0.8 * np.sin(2.5), 0, np.cos(2.5)])
    >>> axis.round(12) + 0.0, round(float(angle), 12)
    (array([-0.6, -0.8,  0. ]), 1.28318530718)
    >>> round(float(qn.quat_to_axis_angle([0, 0, 1, 1], degrees=True)[1]), 12)
    90.0
    """
    core = _ext.quat_to_axis_angle_degrees if degrees else _ext.quat_to_axis_angle
    return core(q) if out is None else core(q, out=out)


@gufunc(_ext.quat_to_ypr)
def quat_to_ypr(q: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Yaw, pitch and roll (3-2-1) of a quaternion (AN002 §2).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w) of the body attitude relative to
        the reference frame (NED); treated as ``q/|q|``.
    degrees : bool, default False
        Return degrees instead of radians.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    ypr : ndarray, shape (..., 3)
        ``[yaw, pitch, roll]``: yaw about z (down), then pitch about the new y, then
        roll about the new x. Yaw and roll in (-pi, pi], pitch in [-pi/2, pi/2].
        NaN for a zero or non-finite quaternion.

    Notes
    -----
    Defined by ``quat_to_dcm(q) == R1(roll) @ R2(pitch) @ R3(yaw)`` (see
    `ypr_to_dcm`); equal to scipy's ``Rotation.from_quat(q).as_euler('ZYX')``.

    AN002's formulas take ``asin`` of a value that can round past ±1 (NaN) and
    lose half the digits near pitch = ±90°. This uses the method of Bernardes and
    Viollet (2022) instead: pitch, yaw and roll come from ``atan2`` of exactly
    computed terms, so the angles are those of the given quaternion up to the
    gimbal lock itself. Only at exact lock, where yaw and roll are not separately
    defined, roll is set to 0 and the whole heading is in yaw; there is no
    tolerance band around it.

    References
    ----------
    .. [1] VectorNav, "Quaternion Math", application note AN002.
    .. [2] E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: a
       direct, general and computationally efficient method", PLoS ONE 17(11), 2022.

    Examples
    --------
    Nose 30 degrees east of north, level:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> half = np.radians(30) / 2
    >>> qn.quat_to_ypr([0, 0, np.sin(half), np.cos(half)], degrees=True).round(9)
    array([30.,  0.,  0.])

    Arrays of any leading shape:

    >>> qn.quat_to_ypr(np.tile([0.0, 0.0, 0.0, 1.0], (2, 5, 1))).shape
    (2, 5, 3)
    """
    return (_ext.quat_to_ypr_degrees if degrees else _ext.quat_to_ypr)(q, out=out)


@gufunc(_ext.ypr_to_quat)
def ypr_to_quat(ypr: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Quaternion of yaw, pitch and roll (3-2-1).

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        ``[yaw, pitch, roll]`` in radians (degrees with ``degrees=True``); any finite
        values, not only the principal ranges.
    degrees : bool, default False
        The angles are in degrees.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        Unit quaternion in scalar-last order (x, y, z, w) with ``q[..., 3] >= 0``.

    Notes
    -----
    The inverse of `quat_to_ypr`: ``quat_to_dcm(q) == ypr_to_dcm(ypr)``. In
    quaternion products, ``q = qz(yaw) qy(pitch) qx(roll)``.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.ypr_to_quat([90, 0, 0], degrees=True).round(12)
    array([0.        , 0.        , 0.70710678, 0.70710678])
    """
    return (_ext.ypr_to_quat_degrees if degrees else _ext.ypr_to_quat)(ypr, out=out)


@gufunc(_ext.quat_to_dcm)
def quat_to_dcm(q: ArrayLike, out: Array | None = None) -> Array:
    """Direction cosine matrix of a quaternion (AN002 §3).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); treated as ``q/|q|``.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    C : ndarray, shape (..., 3, 3)
        The matrix that maps reference-frame (NED) vectors to body-frame vectors,
        ``v_body = C @ v_ref``; ``C[..., i, j]`` is AN002's ``C_ij``. NaN for a zero
        or non-finite quaternion.

    Notes
    -----
    For unit q, ``C = (w² - |v|²) I + 2 v vᵀ - 2 w [v×]`` with ``v = (x, y, z)``; it
    equals ``Rotation.from_quat(q).as_matrix().T`` in scipy, whose matrix maps the
    other way.

    Examples
    --------
    After a yaw of 90 degrees, north lies along the body's -y axis:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> C = qn.quat_to_dcm(qn.ypr_to_quat([90, 0, 0], degrees=True))
    >>> (C @ [1.0, 0.0, 0.0]).round(12) + 0.0
    array([ 0., -1.,  0.])
    """
    return _ext.quat_to_dcm(q, out=out)


@gufunc(_ext.dcm_to_quat)
def dcm_to_quat(C: ArrayLike, orthonormalize: bool = False, out: Array | None = None) -> Array:
    """Quaternion of a direction cosine matrix (AN002 §4, robustly).

    Parameters
    ----------
    C : array_like, shape (..., 3, 3)
        Matrix with ``v_body = C @ v_ref``.
    orthonormalize : bool, default False
        Return the quaternion of the rotation matrix nearest to ``C`` in the
        Frobenius norm (Bar-Itzhack 2000), for matrices that have drifted or were
        rounded to float32. Without it ``C`` is assumed to be a rotation matrix.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        Unit quaternion in scalar-last order (x, y, z, w) with ``q[..., 3] >= 0`` and
        ``quat_to_dcm(q) == C``. NaN when ``C`` has a non-finite entry or
        ``det(C) <= 0`` (singular or a reflection: not an attitude).

    Notes
    -----
    AN002's trace formula divides by ``4 q3``, which is zero for every 180°
    rotation. This uses the largest of the four pivots ``1 + trace``, ``1 + 2 C00 -
    trace``, ... (Shepperd 1978; Markley 2008) and is exact to rounding for every
    rotation. With ``orthonormalize=True`` the result is the eigenvector of
    Davenport's K matrix of ``C`` for its largest eigenvalue.

    References
    ----------
    .. [1] S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance and
       Control 1(3), 1978.
    .. [2] F. L. Markley, "Unit quaternion from rotation matrix", J. Guidance,
       Control, and Dynamics 31(2), 2008.
    .. [3] I. Y. Bar-Itzhack, "New method for extracting the quaternion from a
       rotation matrix", J. Guidance, Control, and Dynamics 23(6), 2000.

    Examples
    --------
    A 180 degree roll, where AN002's formula divides by zero:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.dcm_to_quat(np.diag([1.0, -1.0, -1.0]))
    array([1., 0., 0., 0.])
    >>> drifted = qn.quat_to_dcm([0.1, 0.2, 0.3, 0.9]) + 1e-4
    >>> q = qn.dcm_to_quat(drifted, orthonormalize=True)
    >>> float(np.linalg.norm(q))
    1.0
    """
    if orthonormalize:
        return _ext.dcm_to_quat_nearest(C, out=out)
    return _ext.dcm_to_quat(C, out=out)


@gufunc(_ext.ypr_to_dcm)
def ypr_to_dcm(ypr: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Direction cosine matrix of yaw, pitch and roll (3-2-1), directly.

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        ``[yaw, pitch, roll]`` in radians (degrees with ``degrees=True``).
    degrees : bool, default False
        The angles are in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    C : ndarray, shape (..., 3, 3)
        ``C = R1(roll) @ R2(pitch) @ R3(yaw)``, ``v_body = C @ v_ref``, with
        ``R3(a) = [[c, s, 0], [-s, c, 0], [0, 0, 1]]``,
        ``R2(a) = [[c, 0, -s], [0, 1, 0], [s, 0, c]]``,
        ``R1(a) = [[1, 0, 0], [0, c, s], [0, -s, c]]`` (c = cos a, s = sin a).

    Examples
    --------
    Pitching the nose up by 90 degrees puts the down axis along body +x:

    >>> import quatnav as qn
    >>> C = qn.ypr_to_dcm([0, 90, 0], degrees=True)
    >>> (C @ [0.0, 0.0, 1.0]).round(12) + 0.0
    array([-1.,  0.,  0.])
    """
    return (_ext.ypr_to_dcm_degrees if degrees else _ext.ypr_to_dcm)(ypr, out=out)


@gufunc(_ext.dcm_to_ypr)
def dcm_to_ypr(C: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Yaw, pitch and roll (3-2-1) of a direction cosine matrix, directly.

    Parameters
    ----------
    C : array_like, shape (..., 3, 3)
        Rotation matrix with ``v_body = C @ v_ref``.
    degrees : bool, default False
        Return degrees instead of radians.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    ypr : ndarray, shape (..., 3)
        ``[yaw, pitch, roll]`` with ``ypr_to_dcm(ypr) == C``; ranges and gimbal-lock
        rule as in `quat_to_ypr`. NaN when ``C`` has a non-finite entry or
        ``det(C) <= 0``.

    Notes
    -----
    Yaw and pitch come from row 0 of ``C``; roll from a combination of rows 1 and
    2 whose argument is well-conditioned on each side of the lock, so that near
    pitch = ±90° ``ypr_to_dcm(dcm_to_ypr(C))`` still reproduces ``C`` to rounding.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.dcm_to_ypr(qn.ypr_to_dcm([30, -20, 10], degrees=True), degrees=True).round(9)
    array([ 30., -20.,  10.])
    """
    return (_ext.dcm_to_ypr_degrees if degrees else _ext.dcm_to_ypr)(C, out=out)


@gufunc(_ext.quat_rate)
def quat_rate(q: ArrayLike, omega: ArrayLike, out: Array | None = None) -> Array:
    """Time derivative of the attitude quaternion from the body angular rate (AN002 §5).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w).
    omega : array_like, shape (..., 3)
        Angular rate of the body relative to the reference frame, in body axes, in
        rad/s (what a VectorNav sensor reports as angular rate).
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    qdot : ndarray, shape (..., 4)
        ``q̇ = ½ Ξ(q) ω``: ``q̇[:3] = ½ (w ω - ω × v)``, ``q̇[3] = -½ v·ω`` with
        ``v = q[:3]``, in 1/s.

    Notes
    -----
    Equivalent to the body-rate equation of the DCM, ``d/dt quat_to_dcm(q) ==
    -[ω×] quat_to_dcm(q)``. Linear in ``q``: it is the rate of the given ``q``
    (the equation preserves its norm), not of ``q/|q|``. A zero or non-finite
    ``q``, or a non-finite ``omega``, gives NaN.

    Examples
    --------
    Yawing at 1 rad/s from level, north-pointing:

    >>> import quatnav as qn
    >>> qn.quat_rate([0, 0, 0, 1], [0, 0, 1]) + 0.0
    array([0. , 0. , 0.5, 0. ])
    """
    return _ext.quat_rate(q, omega, out=out)
