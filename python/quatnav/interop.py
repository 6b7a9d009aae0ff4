"""Bridges to other attitude conventions: scalar-first libraries, scipy, ROS.

quatnav's quaternion ``[x, y, z, w]`` of a body frame relative to a reference frame
holds the same four numbers as the quaternion that scipy, Eigen and ROS store for the
orientation of that body in that reference frame: all of them use Hamilton's product
and the sign convention of ``[e sin(θ/2), cos(θ/2)]``. They differ from quatnav only in
what their rotation *matrix* means (it maps body vectors to the reference frame, the
transpose of quatnav's ``C``), and scalar-first libraries (MATLAB, numpy-quaternion,
pyquaternion, transforms3d, Eigen's four-number constructor) in the storage order. ROS
differs in the frames as well: FLU body axes in an ENU world instead of FRD in NED.
docs/CONVENTIONS.md, section "Other libraries", has the table for each library.

The math is the C core's (`quatnav.multiply`, `quatnav.quat_to_ypr`, ...); this module
only reorders, wraps and names. scipy is imported only by `to_scipy` and `from_scipy`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ._api import Array, into
from ._attitude import quat_to_ypr
from ._operations import multiply, normalize

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

__all__ = [
    "enu_flu_to_ned_frd",
    "frd_to_flu",
    "from_scalar_first",
    "from_scipy",
    "ned_frd_to_enu_flu",
    "ros_ypr",
    "to_scalar_first",
    "to_scipy",
]

_S = float(np.sqrt(0.5))
#: FLU components of a body vector from its FRD components (and back): a half turn about
#: the forward axis keeps x and flips y and z.
_FLU_FROM_FRD = np.array([1.0, -1.0, -1.0])
# Both frame changes are half turns, written as quatnav quaternions ("B relative to A").
# The signs are chosen so that the conversion is [x + y, x - y, w - z, w + z] / sqrt(2):
# the identity (nose north, level) becomes [0, 0, sin 45°, cos 45°], w > 0.
#: FLU relative to FRD: half a turn about the forward axis.
_Q_FLU_FRD = np.array([-1.0, 0.0, 0.0, 0.0])
#: NED relative to ENU: half a turn about the horizontal axis halfway between north and east.
_Q_NED_ENU = np.array([_S, _S, 0.0, 0.0])


def _float_array(q: ArrayLike) -> Array:
    """``q`` as a floating array with a last axis of 4 (floating dtypes are kept)."""
    arr = np.asarray(q)
    if not np.issubdtype(arr.dtype, np.floating):
        arr = arr.astype(np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise ValueError(f"expected quaternions of shape (..., 4), got shape {arr.shape}")
    return arr


def to_scalar_first(q: ArrayLike, out: Array | None = None) -> Array:
    """Reorder quatnav quaternions ``[x, y, z, w]`` to scalar-first ``[w, x, y, z]``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions in quatnav's scalar-last order (x, y, z, w).
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)
        A new array (or ``out``) ``[w, x, y, z]``: the same four numbers, nothing normalized and no
        sign changed. Floating inputs keep their dtype; others become float64.

    See Also
    --------
    from_scalar_first : The inverse.

    Notes
    -----
    This is the order of MATLAB's Aerospace Toolbox, numpy-quaternion
    (``quaternion.from_float_array``), pyquaternion (``Quaternion(array=...)``),
    transforms3d and Eigen's ``Quaternion(w, x, y, z)`` constructor. For all of these,
    and for quatnav, the quaternion of a body attitude is the same; what differs is
    whether their matrix maps reference vectors to body vectors (MATLAB's ``quat2dcm``,
    like `quatnav.quat_to_dcm`) or body vectors to the reference frame (the others:
    ``quat_to_dcm(q).T``). See docs/CONVENTIONS.md, "Other libraries".

    Examples
    --------
    A yaw of 90 degrees (nose east):

    >>> import quatnav as qn
    >>> from quatnav import interop
    >>> q = qn.ypr_to_quat([90, 0, 0], degrees=True)
    >>> interop.to_scalar_first(q).round(12) + 0.0
    array([0.70710678, 0.        , 0.        , 0.70710678])

    Any leading shape:

    >>> interop.to_scalar_first([[0, 0, 0, 1], [1, 0, 0, 0]])
    array([[1., 0., 0., 0.],
           [0., 1., 0., 0.]])
    """
    return into(out, _float_array(q)[..., [3, 0, 1, 2]])


def from_scalar_first(q: ArrayLike, out: Array | None = None) -> Array:
    """Reorder scalar-first quaternions ``[w, x, y, z]`` to quatnav's ``[x, y, z, w]``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions in scalar-first order (w, x, y, z), e.g. from MATLAB,
        numpy-quaternion, pyquaternion or transforms3d.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)
        A new array (or ``out``) ``[x, y, z, w]``: the same four numbers, nothing normalized and no
        sign changed. Floating inputs keep their dtype; others become float64.

    See Also
    --------
    to_scalar_first : The inverse.

    Examples
    --------
    MATLAB's ``angle2quat(0.7854, 0.1, 0)`` (yaw, pitch, roll) prints
    ``0.9227 -0.0191 0.0462 0.3822``; the same attitude in quatnav:

    >>> import quatnav as qn
    >>> from quatnav import interop
    >>> q = interop.from_scalar_first([0.9227, -0.0191, 0.0462, 0.3822])
    >>> qn.quat_to_ypr(q).round(3)
    array([0.785, 0.1  , 0.   ])
    """
    return into(out, _float_array(q)[..., [1, 2, 3, 0]])


def to_scipy(q: ArrayLike) -> Rotation:
    """The same attitude as a `scipy.spatial.transform.Rotation`.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternions in scalar-last order (x, y, z, w) of the body attitude relative to
        the reference frame (NED); treated as ``q/|q|``. Recent scipy versions also
        accept more leading axes.

    Returns
    -------
    scipy.spatial.transform.Rotation
        ``Rotation.from_quat(q)``: scipy stores the same scalar-last quaternion, and its
        rotation is active, from the body to the reference frame:
        ``r.as_matrix() == quat_to_dcm(q).T``, ``r.apply(v_body) == to_ref(q, v_body)``,
        ``r.as_euler('ZYX') == quat_to_ypr(q)``.

    Raises
    ------
    ImportError
        If scipy is not installed (it is an optional dependency of quatnav).
    ValueError
        From scipy, for a zero or non-finite quaternion.

    See Also
    --------
    from_scipy : The inverse.

    Notes
    -----
    Composition reverses in writing: ``to_scipy(multiply(p, q)) == to_scipy(q) *
    to_scipy(p)`` (scipy's ``a * b`` applies ``b`` first, to body vectors).

    Examples
    --------
    Nose 30° east of north, 10° nose up, right wing 5° down:

    >>> import quatnav as qn
    >>> from quatnav import interop
    >>> r = interop.to_scipy(qn.ypr_to_quat([30, 10, 5], degrees=True))
    >>> r.as_euler("ZYX", degrees=True).round(12)
    array([30., 10.,  5.])

    The nose (body x axis) in NED coordinates:

    >>> r.apply([1, 0, 0]).round(6)
    array([ 0.852869,  0.492404, -0.173648])
    """
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(np.asarray(q))


def from_scipy(r: Rotation, canonical: bool = False, out: Array | None = None) -> Array:
    """quatnav quaternions of a `scipy.spatial.transform.Rotation`.

    Parameters
    ----------
    r : scipy.spatial.transform.Rotation
        A rotation, single or stacked, read as scipy defines it: active, taking body
        vectors into the reference frame.
    canonical : bool, default False
        Choose the sign with `quatnav.normalize`'s rule (``w >= 0``, and where
        ``w == 0`` the first non-zero component positive), so that each attitude gives
        one quaternion whatever scipy holds.
    out : ndarray, shape r.as_quat().shape, optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape r.as_quat().shape, i.e. (4,) or (N, 4)
        Unit quaternions in scalar-last order (x, y, z, w) of the body attitude relative
        to the reference frame: ``quat_to_dcm(q) == r.as_matrix().T``. Without
        ``canonical`` the sign is the one scipy stores: the sign given to
        ``Rotation.from_quat`` (so ``from_scipy(to_scipy(q)) == q/|q|``, sign
        included), and otherwise whatever scipy's constructors and products produce,
        which may have ``w < 0``.

    See Also
    --------
    to_scipy : The inverse.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> from quatnav import interop
    >>> from scipy.spatial.transform import Rotation
    >>> r = Rotation.from_euler("ZYX", [30, 10, 5], degrees=True)
    >>> q = interop.from_scipy(r)
    >>> qn.quat_to_ypr(q, degrees=True).round(12)
    array([30., 10.,  5.])

    The sign is kept unless ``canonical=True``:

    >>> interop.from_scipy(Rotation.from_quat([0, 0, -0.6, -0.8]))
    array([ 0. ,  0. , -0.6, -0.8])
    >>> interop.from_scipy(Rotation.from_quat([0, 0, -0.6, -0.8]), canonical=True)
    array([0. , 0. , 0.6, 0.8])
    """
    q = np.asarray(r.as_quat())
    return normalize(q, canonical=True, out=out) if canonical else into(out, q)


def _ned_frd_enu_flu_swap(q: ArrayLike, out: Array | None) -> Array:
    # FLU rel. ENU = (FLU rel. FRD) composed with (FRD rel. NED) composed with (NED rel.
    # ENU). The way back would use the two constants' conjugates, but the conjugate of a
    # half turn is its negative and the two signs cancel: the map is its own inverse, and
    # this one formula serves both directions.
    arr = _float_array(q)
    dtype = np.float32 if arr.dtype == np.float32 else np.float64
    return multiply(multiply(_Q_FLU_FRD.astype(dtype), arr), _Q_NED_ENU.astype(dtype), out=out)


def ned_frd_to_enu_flu(q: ArrayLike, out: Array | None = None) -> Array:
    """A VectorNav attitude (FRD body in NED) as a ROS orientation (FLU body in ENU).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        quatnav quaternions in scalar-last order (x, y, z, w) of the body axes
        forward-right-down (FRD) relative to north-east-down (NED): what a VectorNav
        sensor reports.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q_ros : ndarray, shape (..., 4)
        The orientation of ``base_link`` (axes forward-left-up, FLU, REP 103) in an
        east-north-up (ENU) world frame, in ROS's meaning: the ``x, y, z, w`` fields of
        a ``geometry_msgs/Quaternion``, Hamilton's product, rotating ``base_link``
        vectors into the world frame (``tf2::quatRotate(q_ros, v_flu) == v_enu``).
        float32 stays float32; other inputs compute in float64.

    See Also
    --------
    enu_flu_to_ned_frd : The inverse.
    ros_ypr : ROS yaw, pitch and roll of ``q_ros``.

    Notes
    -----
    ROS's quaternion is quatnav's quaternion of FLU relative to ENU (see the module
    docstring), so the conversion is a change of both frames,
    ``q_ros = multiply(multiply(q_flu_frd, q), q_ned_enu)`` with two constant half
    turns; in closed form ``q_ros = [x + y, x - y, w - z, w + z] / sqrt(2)``. It is
    linear in ``q`` (norm and sign follow ``q``; a continuous series stays continuous)
    and it is its own inverse.

    Vectors change frames by permutation and sign: ``v_enu = [v_e, v_n, -v_d]`` from
    NED, ``v_flu = [v_f, -v_r, -v_d]`` from FRD (body rates for ``sensor_msgs/Imu``
    too). The angles: ROS yaw ``= pi/2 - yaw`` (counter-clockwise from east), ROS
    pitch ``= -pitch`` (positive nose down), ROS roll ``= roll``.

    References
    ----------
    .. [1] REP 103, "Standard Units of Measure and Coordinate Conventions".
    .. [2] REP 105, "Coordinate Frames for Mobile Platforms".

    Examples
    --------
    Level, nose north: in ROS a yaw of 90° about up.

    >>> import quatnav as qn
    >>> from quatnav import interop
    >>> interop.ned_frd_to_enu_flu([0.0, 0.0, 0.0, 1.0]).round(12) + 0.0
    array([0.        , 0.        , 0.70710678, 0.70710678])

    Nose 30° east of north, 10° nose up, right wing 5° down; ``to_ref`` takes
    ``base_link`` vectors into ENU, as tf2 does with ``q_ros``:

    >>> q_ros = interop.ned_frd_to_enu_flu(qn.ypr_to_quat([30, 10, 5], degrees=True))
    >>> qn.to_ref(q_ros, [1, 0, 0]).round(6)  # the nose: east, north, up
    array([0.492404, 0.852869, 0.173648])
    >>> interop.ros_ypr(q_ros, degrees=True).round(12)
    array([ 60., -10.,   5.])
    """
    return _ned_frd_enu_flu_swap(q, out)


def enu_flu_to_ned_frd(q_ros: ArrayLike, out: Array | None = None) -> Array:
    """A ROS orientation (FLU body in ENU) as a VectorNav attitude (FRD body in NED).

    Parameters
    ----------
    q_ros : array_like, shape (..., 4)
        ROS orientations: the ``x, y, z, w`` fields of a ``geometry_msgs/Quaternion``
        of ``base_link`` (forward-left-up, REP 103) in an east-north-up world frame,
        Hamilton's product, rotating ``base_link`` vectors into the world frame.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        quatnav quaternions in scalar-last order (x, y, z, w) of the body axes
        forward-right-down relative to north-east-down; ``quat_to_ypr(q)`` are
        VectorNav's yaw (clockwise from north), pitch (nose up) and roll (right wing
        down). float32 stays float32; other inputs compute in float64.

    See Also
    --------
    ned_frd_to_enu_flu : The inverse (the same map: each is its own inverse).

    Notes
    -----
    ``enu_flu_to_ned_frd(ned_frd_to_enu_flu(q)) == q`` to rounding, sign included; the
    closed form is again ``[x + y, x - y, w - z, w + z] / sqrt(2)`` of ``q_ros``.

    Examples
    --------
    A ROS orientation with yaw 60° (counter-clockwise from east) is nose 30° east of
    north:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> from quatnav import interop
    >>> q_ros = [0.0, 0.0, np.sin(np.pi / 6), np.cos(np.pi / 6)]
    >>> qn.quat_to_ypr(interop.enu_flu_to_ned_frd(q_ros), degrees=True).round(12) + 0.0
    array([30.,  0.,  0.])
    """
    return _ned_frd_enu_flu_swap(q_ros, out)


def ros_ypr(q_ros: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """ROS yaw, pitch and roll (REP 103) of a ROS orientation.

    Parameters
    ----------
    q_ros : array_like, shape (..., 4)
        ROS orientations (``x, y, z, w`` of ``base_link`` in ENU), e.g. from
        `ned_frd_to_enu_flu`; treated as ``q_ros/|q_ros|``.
    degrees : bool, default False
        Return degrees instead of radians.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 3)
        ``[yaw, pitch, roll]`` in this order (tf2's ``getRPY`` returns them as roll,
        pitch, yaw): yaw about up, counter-clockwise from east (90° facing north), pitch
        about the left axis (positive nose down), roll about the forward axis
        (positive right side down). The rotation is ``Rz(yaw) Ry(pitch) Rx(roll)``
        applied to ``base_link`` vectors, REP 103's fixed-axis roll, pitch, yaw about
        X, Y, Z. Ranges as `quatnav.quat_to_ypr`: yaw, roll in (-pi, pi], pitch in
        [-pi/2, pi/2].

    Notes
    -----
    This is `quatnav.quat_to_ypr` applied to ``q_ros``: the 3-2-1 sequence means the
    same in both conventions once the frames are named. Its inverse is
    `quatnav.ypr_to_quat` (which gives what tf2's ``setRPY(roll, pitch, yaw)``
    gives, up to sign). For a VectorNav attitude with yaw ψ, pitch θ, roll φ,
    ``ros_ypr(ned_frd_to_enu_flu(q)) == [pi/2 - ψ, -θ, φ]`` (yaw wrapped into
    (-pi, pi]).

    Examples
    --------
    >>> import quatnav as qn
    >>> from quatnav import interop
    >>> q = qn.ypr_to_quat([30, 10, 5], degrees=True)  # VectorNav: yaw, pitch, roll
    >>> interop.ros_ypr(interop.ned_frd_to_enu_flu(q), degrees=True).round(12)
    array([ 60., -10.,   5.])
    """
    return quat_to_ypr(q_ros, degrees=degrees, out=out)


def frd_to_flu(v_frd: ArrayLike, out: Array | None = None) -> Array:
    """Body vectors from forward-right-down (VectorNav) to forward-left-up axes (ROS).

    Parameters
    ----------
    v_frd : array_like, shape (..., 3)
        Vectors in a VectorNav sensor's body axes (x forward, y right, z down): body
        rates, accelerations, magnetic fields, in any unit.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    v_flu : ndarray, shape (..., 3)
        The same vectors in REP 103 body axes (``base_link``: x forward, y left, z up),
        ``[x, -y, -z]``, in the same unit. Sign changes only, so exact; float32 stays
        float32, other inputs become float64.

    Notes
    -----
    FLU and FRD differ by half a turn about the forward axis, so the map is its own
    inverse: ``frd_to_flu(frd_to_flu(v)) == v``. It is the body-frame half of
    `ned_frd_to_enu_flu`: ``to_ref(ned_frd_to_enu_flu(q), frd_to_flu(v))`` is the ENU
    form of the NED vector ``to_ref(q, v)``. A body rate keeps its meaning under the
    map (both frames are right-handed): a rate about FRD's down axis is minus the same
    rate about FLU's up axis.

    Examples
    --------
    A sensor at rest, nearly level: its accelerometer reads the reaction to gravity,
    up, which is -z in FRD and +z in FLU (as ``sensor_msgs/Imu`` expects it):

    >>> from quatnav import interop
    >>> interop.frd_to_flu([0.12, -0.05, -9.81])
    array([0.12, 0.05, 9.81])
    """
    arr = np.asarray(v_frd)
    if not np.issubdtype(arr.dtype, np.floating):
        arr = arr.astype(np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"expected vectors of shape (..., 3), got shape {arr.shape}")
    return np.multiply(arr, _FLU_FROM_FRD.astype(arr.dtype), out=out)
