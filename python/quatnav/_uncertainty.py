"""SO(3) Jacobians and attitude uncertainty, for error-state filters.

Thin wrappers over the C core's generalized ufuncs (leading axes broadcast, float32
stays float32, ``out=``, NaN for invalid input). An error-state filter carries the
attitude error as a body-frame rotation vector ``delta_theta``, defined by

    ``q_true == multiply(rotvec_to_quat(delta_theta), q_est)``,

the kind of rotation vector that a gyro's body-frame angle increment is: a body
rate ``omega`` for ``dt`` seconds moves the attitude by ``delta_theta = omega * dt``
(`propagate`, `apply_delta_theta`). Quaternions are scalar-last ``[x, y, z, w]``.
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from . import _ext
from ._api import Array, gufunc, to_radians

__all__ = [
    "error_cov_to_ypr_cov",
    "so3_left_jacobian",
    "so3_left_jacobian_inverse",
    "so3_right_jacobian",
    "so3_right_jacobian_inverse",
    "ypr_cov_to_error_cov",
    "ypr_error_jacobian",
    "ypr_std_to_error_cov",
]


@gufunc(_ext.so3_right_jacobian)
def so3_right_jacobian(phi: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Right Jacobian of the rotation-vector exponential: the body-frame error that a
    change of a rotation vector makes.

    Parameters
    ----------
    phi : array_like, shape (..., 3)
        Rotation vector ``angle * axis`` in radians (degrees with ``degrees=True``),
        any finite value.
    degrees : bool, default False
        ``phi`` is in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    J_r : ndarray, shape (..., 3, 3)
        Defined by, to first order in a small change ``d`` (radians),
        ``rotvec_to_quat(phi + d) ~= multiply(rotvec_to_quat(J_r @ d), rotvec_to_quat(phi))``:
        ``J_r @ d`` is the body-frame error of the attitude ``rotvec_to_quat(phi)``.
        ``J_r = I - (1 - cos t) / t² [phi×] + (t - sin t) / t³ [phi×]²`` with
        ``t = |phi|``; series where that cancels, so small angles are exact.
        All NaN for a non-finite ``phi``.

    Notes
    -----
    ``so3_left_jacobian(phi) == so3_right_jacobian(-phi) == J_r.T``.

    References
    ----------
    .. [1] T. D. Barfoot, "State Estimation for Robotics", Cambridge University Press,
       2017, §7.1.3.
    .. [2] J. Sola, J. Deray and D. Atchuthan, "A micro Lie theory for state estimation
       in robotics", arXiv:1812.01537, 2018, eqs. 143-146.

    Examples
    --------
    A change of the rotation vector along its own axis is the same change of the
    attitude, in any frame:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.so3_right_jacobian([0, 0, 90], degrees=True) @ np.array([0.0, 0.0, 1.0])
    array([0., 0., 1.])
    """
    return _ext.so3_right_jacobian(to_radians(phi, degrees), out=out)


@gufunc(_ext.so3_left_jacobian)
def so3_left_jacobian(phi: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Left Jacobian of the rotation-vector exponential: the reference-frame error that
    a change of a rotation vector makes.

    Parameters
    ----------
    phi : array_like, shape (..., 3)
        Rotation vector ``angle * axis`` in radians (degrees with ``degrees=True``),
        any finite value.
    degrees : bool, default False
        ``phi`` is in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    J_l : ndarray, shape (..., 3, 3)
        Defined by, to first order in a small change ``d`` (radians),
        ``rotvec_to_quat(phi + d) ~= multiply(rotvec_to_quat(phi), rotvec_to_quat(J_l @ d))``.
        ``J_l(phi) == J_r(-phi) == J_r(phi).T == R @ J_r(phi)`` with
        ``R = quat_to_dcm(rotvec_to_quat(phi)).T``, the matrix from body to reference
        axes. All NaN for a non-finite ``phi``.

    References
    ----------
    .. [1] T. D. Barfoot, "State Estimation for Robotics", Cambridge University Press,
       2017, §7.1.3.
    .. [2] J. Sola, J. Deray and D. Atchuthan, "A micro Lie theory for state estimation
       in robotics", arXiv:1812.01537, 2018, eqs. 143-146.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> phi = np.array([0.3, -0.2, 0.9])
    >>> R = qn.quat_to_dcm(qn.rotvec_to_quat(phi)).T
    >>> np.allclose(qn.so3_left_jacobian(phi), R @ qn.so3_right_jacobian(phi), atol=1e-15)
    True
    """
    return _ext.so3_left_jacobian(to_radians(phi, degrees), out=out)


@gufunc(_ext.so3_right_jacobian_inverse)
def so3_right_jacobian_inverse(
    phi: ArrayLike, degrees: bool = False, out: Array | None = None
) -> Array:
    """Inverse of the right Jacobian: the change of a rotation vector that a body-frame
    error makes.

    Parameters
    ----------
    phi : array_like, shape (..., 3)
        Rotation vector ``angle * axis`` in radians (degrees with ``degrees=True``),
        any finite value.
    degrees : bool, default False
        ``phi`` is in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``J_r(phi)^-1``: to first order in a small body-frame error ``e`` (radians),
        ``quat_to_rotvec(multiply(rotvec_to_quat(e), rotvec_to_quat(phi))) ~= phi + J_r^-1 @ e``
        (for ``|phi| < pi``, where `quat_to_rotvec` returns ``phi`` itself).
        ``I + [phi×] / 2 + (1 / t² - cot(t/2) / (2 t)) [phi×]²``, ``t = |phi|``: the
        coefficient written with ``cot(t/2)`` instead of ``(1 + cos t) / sin t``, which
        is 0/0 at pi, so it is exact as the angle approaches pi; series for small
        angles. Singular only at ``t = 2 pi`` (entries grow without bound near it).
        All NaN for a non-finite ``phi``.

    References
    ----------
    .. [1] T. D. Barfoot, "State Estimation for Robotics", Cambridge University Press,
       2017, §7.1.3.
    .. [2] J. Sola, J. Deray and D. Atchuthan, "A micro Lie theory for state estimation
       in robotics", arXiv:1812.01537, 2018, eqs. 143-146.

    Examples
    --------
    Half a turn about z:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> Jinv = qn.so3_right_jacobian_inverse([0, 0, np.pi])
    >>> np.allclose(Jinv @ qn.so3_right_jacobian([0, 0, np.pi]), np.eye(3), atol=1e-15)
    True
    """
    return _ext.so3_right_jacobian_inverse(to_radians(phi, degrees), out=out)


@gufunc(_ext.so3_left_jacobian_inverse)
def so3_left_jacobian_inverse(
    phi: ArrayLike, degrees: bool = False, out: Array | None = None
) -> Array:
    """Inverse of the left Jacobian: the change of a rotation vector that a
    reference-frame error makes.

    Parameters
    ----------
    phi : array_like, shape (..., 3)
        Rotation vector ``angle * axis`` in radians (degrees with ``degrees=True``),
        any finite value.
    degrees : bool, default False
        ``phi`` is in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``J_l(phi)^-1 == J_r(-phi)^-1``: to first order in a small reference-frame
        error ``e``, ``quat_to_rotvec(multiply(rotvec_to_quat(phi), rotvec_to_quat(e)))
        ~= phi + J_l^-1 @ e``. Exact for small angles and as the angle approaches pi;
        singular only at ``|phi| = 2 pi``. All NaN for a non-finite ``phi``.

    References
    ----------
    .. [1] T. D. Barfoot, "State Estimation for Robotics", Cambridge University Press,
       2017, §7.1.3.
    .. [2] J. Sola, J. Deray and D. Atchuthan, "A micro Lie theory for state estimation
       in robotics", arXiv:1812.01537, 2018, eqs. 143-146.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> phi = [0.3, -0.2, 0.9]
    >>> np.array_equal(qn.so3_left_jacobian_inverse(phi),
    ...                qn.so3_right_jacobian_inverse(np.negative(phi)))
    True
    """
    return _ext.so3_left_jacobian_inverse(to_radians(phi, degrees), out=out)


@gufunc(_ext.ypr_error_jacobian)
def ypr_error_jacobian(ypr: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """The body-frame error made by a change of yaw, pitch and roll:
    ``M = d delta_theta / d(yaw, pitch, roll)``.

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        Yaw, pitch, roll (3-2-1) in radians (degrees with ``degrees=True``), any
        finite angles.
    degrees : bool, default False
        ``ypr`` is in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    M : ndarray, shape (..., 3, 3)
        Defined by, to first order in a small change ``d`` of the angles (radians),
        ``ypr_to_quat(ypr + d) ~= multiply(rotvec_to_quat(M @ d), ypr_to_quat(ypr))``:
        the matrix that maps yaw/pitch/roll rates to body rates,
        ``[[-sin p, 0, 1], [cos p sin r, cos r, 0], [cos p cos r, -sin r, 0]]``, without
        unit. ``det M == -cos(pitch)``: singular at pitch ±90°. All NaN for a
        non-finite angle.

    Examples
    --------
    A yaw rate of a level body is a body rate about its z (down) axis:

    >>> import quatnav as qn
    >>> qn.ypr_error_jacobian([30, 0, 0], degrees=True) @ [1.0, 0.0, 0.0]
    array([0., 0., 1.])
    """
    return _ext.ypr_error_jacobian(to_radians(ypr, degrees), out=out)


@gufunc(_ext.ypr_cov_to_error_cov)
def ypr_cov_to_error_cov(
    ypr: ArrayLike, cov_ypr: ArrayLike, degrees: bool = False, out: Array | None = None
) -> Array:
    """Covariance of the body-frame error from a covariance of yaw, pitch, roll.

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        The attitude: yaw, pitch, roll (3-2-1) in radians (degrees with
        ``degrees=True``), any finite angles.
    cov_ypr : array_like, shape (..., 3, 3)
        Covariance of yaw, pitch, roll, in rad² (deg² with ``degrees=True``), symmetric.
    degrees : bool, default False
        ``ypr`` is in degrees and the covariances in deg².
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``M @ cov_ypr @ M.T`` with ``M = ypr_error_jacobian(ypr)``, first order: the
        covariance of ``delta_theta`` in ``q_true == multiply(rotvec_to_quat(delta_theta),
        q_est)``, in the unit of ``cov_ypr`` (rad², or deg² with ``degrees=True``; ``M``
        has no unit). Exactly symmetric (of the symmetric part of ``cov_ypr``). All NaN
        for a non-finite input.

    Examples
    --------
    Level, a yaw uncertainty is an uncertainty about the body's z axis:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.ypr_cov_to_error_cov([45, 0, 0], np.diag([4.0, 0.0, 0.0]), degrees=True)
    array([[0., 0., 0.],
           [0., 0., 0.],
           [0., 0., 4.]])
    """
    return _ext.ypr_cov_to_error_cov(to_radians(ypr, degrees), cov_ypr, out=out)


@gufunc(_ext.error_cov_to_ypr_cov)
def error_cov_to_ypr_cov(
    ypr: ArrayLike, cov_theta: ArrayLike, degrees: bool = False, out: Array | None = None
) -> Array:
    """Covariance of yaw, pitch, roll from the covariance of the body-frame error.

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        The attitude: yaw, pitch, roll (3-2-1) in radians (degrees with
        ``degrees=True``), pitch inside (-90°, 90°).
    cov_theta : array_like, shape (..., 3, 3)
        Covariance of the body-frame error ``delta_theta``
        (``q_true == multiply(rotvec_to_quat(delta_theta), q_est)``), in rad² (deg² with
        ``degrees=True``), symmetric.
    degrees : bool, default False
        ``ypr`` is in degrees and the covariances in deg².
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``Minv @ cov_theta @ Minv.T`` with ``Minv`` the inverse of
        ``ypr_error_jacobian(ypr)``, first order; the inverse of `ypr_cov_to_error_cov`.
        In the unit of ``cov_theta``; exactly symmetric. Yaw and roll variances grow as
        ``1 / cos²(pitch)`` towards the lock. NaN for a pitch outside (-π/2, π/2), with
        π/2 as rounded to the input's precision (at ±90° exactly, as `quat_to_ypr` gives
        it at the lock, yaw and roll are no separate angles), and for non-finite input.

    Examples
    --------
    An error of 1° (1 sigma) about every body axis, at 60° nose up:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> cov = qn.error_cov_to_ypr_cov([10, 60, 0], np.eye(3), degrees=True)
    >>> np.sqrt(np.diag(cov)).round(6)  # yaw, pitch, roll sigma in degrees
    array([2., 1., 2.])
    >>> qn.error_cov_to_ypr_cov([10, 90, 0], np.eye(3), degrees=True)[0]
    array([nan, nan, nan])
    """
    return _ext.error_cov_to_ypr_cov(to_radians(ypr, degrees), cov_theta, out=out)


@gufunc(_ext.ypr_std_to_error_cov)
def ypr_std_to_error_cov(
    ypr: ArrayLike, std_ypr: ArrayLike, degrees: bool = False, out: Array | None = None
) -> Array:
    """Covariance of the body-frame error from yaw, pitch, roll standard deviations,
    as a VectorNav sensor reports them (YprU).

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        The attitude: yaw, pitch, roll (3-2-1) in radians (degrees with
        ``degrees=True``), any finite angles.
    std_ypr : array_like, shape (..., 3)
        Standard deviations of yaw, pitch and roll, taken as independent, in radians
        (degrees with ``degrees=True``: VectorNav's YprU output, the columns
        ``yaw_u``, ``pitch_u``, ``roll_u`` of `quatnav.vn`).
    degrees : bool, default False
        ``ypr`` and ``std_ypr`` are in degrees, and the result in deg².
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``ypr_cov_to_error_cov(ypr, diag(std_ypr²))``: the covariance of the
        body-frame error, in rad² (deg² with ``degrees=True``; multiply by
        ``(pi / 180)²`` for a filter in radians). All NaN for a negative, NaN or
        infinite standard deviation or a non-finite angle.

    Examples
    --------
    A record with yaw, pitch, roll (10°, 20°, 30°) and YprU (0.5°, 0.1°, 0.1°): the
    yaw uncertainty, about the vertical, spreads over the tilted body's axes.

    >>> import numpy as np
    >>> import quatnav as qn
    >>> cov = qn.ypr_std_to_error_cov([10, 20, 30], [0.5, 0.1, 0.1], degrees=True)
    >>> np.sqrt(np.diag(cov)).round(3)  # degrees, about body x, y, z
    array([0.198, 0.25 , 0.41 ])
    >>> cov_rad2 = cov * np.radians(1.0) ** 2  # for a filter in radians
    """
    return _ext.ypr_std_to_error_cov(to_radians(ypr, degrees), std_ypr, out=out)
