"""Other parameterizations: Euler angles of every sequence (of quaternions and of DCMs),
MRP and Gibbs vectors.

Thin wrappers over the C core's generalized ufuncs (same rules as the other
conversions: leading axes broadcast, float32 stays float32, ``out=``, NaN for
invalid input). Quaternions are scalar-last ``[x, y, z, w]`` and give the attitude
of the body relative to the reference frame (NED), as everywhere in quatnav.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _ext
from ._api import gufunc, to_radians

__all__ = [
    "dcm_to_euler",
    "euler_to_dcm",
    "euler_to_quat",
    "gibbs_to_quat",
    "gimbal_locked",
    "mrp_to_quat",
    "quat_to_euler",
    "quat_to_gibbs",
    "quat_to_mrp",
]

Array = NDArray[np.floating]


def _for_seq(gufuncs: dict[str, Callable[..., Array]], seq: str) -> Callable[..., Array]:
    """The core's gufunc for one sequence (the binding makes one per sequence)."""
    try:
        return gufuncs[seq]
    except (KeyError, TypeError):
        raise ValueError(
            f"seq must be three of the axes x, y, z, all upper case for an intrinsic sequence"
            f" ('ZYX') or all lower case for an extrinsic one ('xyz'), no axis twice in a row;"
            f" got {seq!r}"
        ) from None


@gufunc(_ext.quat_to_euler["XYZ"])
def quat_to_euler(q: ArrayLike, seq: str, degrees: bool = False, out: Array | None = None) -> Array:
    """Euler angles of a quaternion for any of the 24 rotation sequences.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w) of the body attitude relative to
        the reference frame (NED); treated as ``q/|q|``.
    seq : str
        Three axes in scipy's spelling: upper case for an intrinsic sequence, about
        the axes of the rotating body (``"ZYX"``: about z, then the new y, then the
        newer x), lower case for an extrinsic one, about the axes of the fixed
        reference frame (``"xyz"``: about x, then y, then z). Tait-Bryan sequences
        have three different axes, proper Euler sequences repeat the first
        (``"ZXZ"``).
    degrees : bool, default False
        Return degrees instead of radians.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    angles : ndarray, shape (..., 3)
        The three angles in the order of ``seq``. First and third in (-pi, pi];
        second in [-pi/2, pi/2] (Tait-Bryan) or [0, pi] (proper Euler). NaN for a
        zero or non-finite quaternion.

    Raises
    ------
    ValueError
        If ``seq`` is not one of the 24 sequences.

    Notes
    -----
    Defined by ``euler_to_quat(angles, seq) == ±q/|q|``; equal to scipy's
    ``Rotation.from_quat(q).as_euler(seq)`` (scipy's active rotation from body to
    reference is the same attitude). ``quat_to_euler(q, "ZYX")`` is yaw, pitch and
    roll, bit for bit `quat_to_ypr` (the same C code). An extrinsic sequence is the
    reversed intrinsic one with the angles reversed:
    ``quat_to_euler(q, "zyx") == quat_to_euler(q, "XYZ")[..., ::-1]``, exactly except
    at gimbal lock.

    The method is that of Bernardes and Viollet (2022), one code path for every
    sequence and no ``asin``: the angles come from ``atan2`` of terms that are
    exact near the lock, so they are those of the given quaternion up to the lock
    itself. At exact gimbal lock (second angle ±pi/2, or 0 or pi for proper Euler,
    for the given numbers) only the sum or difference of first and third angle is
    defined: the third is set to 0 and the whole rotation is in the first, as scipy
    does, without a tolerance band and without a warning. `gimbal_locked` tells
    how close an attitude is.

    References
    ----------
    .. [1] E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: a
       direct, general and computationally efficient method", PLoS ONE 17(11), 2022.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([30, 10, -5], degrees=True)
    >>> qn.quat_to_euler(q, "ZYX", degrees=True).round(9)
    array([30., 10., -5.])
    >>> qn.quat_to_euler(q, "xyz", degrees=True).round(9)
    array([-5., 10., 30.])

    A proper Euler sequence at its lock, second angle 0: the heading is all in the
    first angle.

    >>> qn.quat_to_euler(qn.euler_to_quat([0.3, 0.0, 0.2], "ZXZ"), "ZXZ").round(12)
    array([0.5, 0. , 0. ])
    """
    core = _ext.quat_to_euler_degrees if degrees else _ext.quat_to_euler
    return _for_seq(core, seq)(q, out=out)


@gufunc(_ext.euler_to_quat["XYZ"])
def euler_to_quat(
    angles: ArrayLike, seq: str, degrees: bool = False, out: Array | None = None
) -> Array:
    """Quaternion of Euler angles of any of the 24 rotation sequences.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles in the order of ``seq``, in radians (degrees with
        ``degrees=True``); any finite values, not only the principal ranges.
    seq : str
        As in `quat_to_euler`: ``"ZYX"`` intrinsic, ``"xyz"`` extrinsic, ...
    degrees : bool, default False
        The angles are in degrees.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        Unit quaternion in scalar-last order (x, y, z, w) with ``q[..., 3] >= 0``.
        NaN for a non-finite angle.

    Raises
    ------
    ValueError
        If ``seq`` is not one of the 24 sequences.

    Notes
    -----
    With ``qa(t) = [e_a sin(t/2), cos(t/2)]`` the rotation by t about axis a and
    Hamilton products, an intrinsic ``seq = "ABC"`` gives
    ``q = qA(angles[0]) qB(angles[1]) qC(angles[2])`` and an extrinsic ``"abc"``
    gives ``q = qc(angles[2]) qb(angles[1]) qa(angles[0])``. This is scipy's
    ``Rotation.from_euler(seq, angles).as_quat()`` up to sign, and the inverse of
    `quat_to_euler`. ``euler_to_quat(ypr, "ZYX")`` is `ypr_to_quat`, bit for bit.

    Examples
    --------
    Yaw 90 degrees, as the intrinsic z-y-x and the extrinsic x-y-z sequence:

    >>> import quatnav as qn
    >>> qn.euler_to_quat([90, 0, 0], "ZYX", degrees=True).round(12)
    array([0.        , 0.        , 0.70710678, 0.70710678])
    >>> qn.euler_to_quat([0, 0, 90], "xyz", degrees=True).round(12)
    array([0.        , 0.        , 0.70710678, 0.70710678])
    """
    core = _ext.euler_to_quat_degrees if degrees else _ext.euler_to_quat
    return _for_seq(core, seq)(angles, out=out)


@gufunc(_ext.dcm_to_euler["XYZ"])
def dcm_to_euler(C: ArrayLike, seq: str, degrees: bool = False, out: Array | None = None) -> Array:
    """Euler angles of a direction cosine matrix for any of the 24 rotation sequences.

    Parameters
    ----------
    C : array_like, shape (..., 3, 3)
        DCM mapping reference-frame (NED) vectors to body-frame vectors,
        ``v_body = C @ v_ref``.
    seq : str
        As in `quat_to_euler`: upper case intrinsic (``"ZYX"``), lower case
        extrinsic (``"xyz"``), Tait-Bryan or proper Euler (``"ZXZ"``).
    degrees : bool, default False
        Return degrees instead of radians.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    angles : ndarray, shape (..., 3)
        The three angles in the order of ``seq``, with the ranges of
        `quat_to_euler`: first and third in (-pi, pi], second in [-pi/2, pi/2]
        (Tait-Bryan) or [0, pi] (proper Euler). NaN for a matrix with a non-finite
        entry or ``det(C) <= 0``.

    Raises
    ------
    ValueError
        If ``seq`` is not one of the 24 sequences.

    Notes
    -----
    Defined by ``euler_to_dcm(angles, seq) == C``, computed from the entries of C
    directly, not through the quaternion (whose rounding would cost the angles
    near gimbal lock the conditioning the entries give them).
    ``dcm_to_euler(quat_to_dcm(q), seq)`` is ``quat_to_euler(q, seq)`` to rounding
    away from the lock; ``dcm_to_euler(C, "ZYX")`` is `dcm_to_ypr`, bit for bit
    (the same C code). Equal to scipy's ``Rotation.from_matrix(C.T).as_euler(seq)``
    (scipy's matrix maps body to reference, the transpose of quatnav's).

    Every sequence is mapped onto 3-2-1 or 3-2-3 by relabelling the axes (a
    permutation matrix P with ``P.T @ C @ P`` the DCM of the same angles, or of
    the negated ones when P is a reflection), and each of the two is solved as
    `dcm_to_ypr` does: the middle and first angle from one row, the third from
    the sum or difference term of the other rows that is well-conditioned on the
    side of the middle angle. Near the lock the first and third angles are then
    individually as uncertain as C makes them, but the result stays backward
    stable: ``euler_to_dcm(dcm_to_euler(C, seq), seq)`` reproduces C to rounding.
    At exact gimbal lock (in the row of C that holds the middle angle's sine, or
    cosine for proper Euler, the two other entries exactly 0) the third angle is 0
    and the whole rotation is in the first, as in `quat_to_euler`.

    C is taken as given, not orthonormalized: any positive multiple of a rotation
    gives that rotation's angles, and a drifted matrix gives angles from its
    entries as `dcm_to_ypr` does. For the angles of the nearest rotation use
    ``quat_to_euler(dcm_to_quat(C, orthonormalize=True), seq)``.

    References
    ----------
    .. [1] E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: a
       direct, general and computationally efficient method", PLoS ONE 17(11), 2022
       (the reduction of every sequence to two cases by relabelling the axes).

    Examples
    --------
    >>> import quatnav as qn
    >>> C = qn.euler_to_dcm([30, 10, -5], "ZXZ", degrees=True)
    >>> qn.dcm_to_euler(C, "ZXZ", degrees=True).round(9)
    array([30., 10., -5.])

    Pitch 90 degrees as rounded (``cos`` of it is 6e-17, not 0) is one rounding from
    the lock, where the angles are still those the matrix was made of; at the lock
    itself (``C[0, 0] == C[0, 1] == 0``) only yaw - roll is defined, which goes into
    yaw:

    >>> C = qn.ypr_to_dcm([30, 90, 10], degrees=True)
    >>> qn.dcm_to_euler(C, "ZYX", degrees=True).round(6)
    array([30., 90., 10.])
    >>> C[0, :2] = 0.0
    >>> qn.dcm_to_euler(C, "ZYX", degrees=True).round(6)
    array([20., 90.,  0.])
    """
    core = _ext.dcm_to_euler_degrees if degrees else _ext.dcm_to_euler
    return _for_seq(core, seq)(C, out=out)


@gufunc(_ext.euler_to_dcm["XYZ"])
def euler_to_dcm(
    angles: ArrayLike, seq: str, degrees: bool = False, out: Array | None = None
) -> Array:
    """Direction cosine matrix of Euler angles of any of the 24 rotation sequences.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles in the order of ``seq``, in radians (degrees with
        ``degrees=True``); any finite values, not only the principal ranges.
    seq : str
        As in `quat_to_euler`: ``"ZYX"`` intrinsic, ``"xyz"`` extrinsic, ...
    degrees : bool, default False
        The angles are in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Where to write the result.

    Returns
    -------
    C : ndarray, shape (..., 3, 3)
        DCM mapping reference-frame (NED) vectors to body-frame vectors,
        ``v_body = C @ v_ref``. NaN for a non-finite angle.

    Raises
    ------
    ValueError
        If ``seq`` is not one of the 24 sequences.

    Notes
    -----
    With ``R1, R2, R3`` the frame rotations about x, y, z of `ypr_to_dcm`, an
    intrinsic ``seq = "ABC"`` gives ``C = RC(angles[2]) @ RB(angles[1]) @
    RA(angles[0])`` and an extrinsic ``"abc"`` gives ``C = Ra(angles[0]) @
    Rb(angles[1]) @ Rc(angles[2])``: ``quat_to_dcm(euler_to_quat(angles, seq))``
    to rounding, and scipy's ``Rotation.from_euler(seq, angles).as_matrix().T``.
    ``euler_to_dcm(ypr, "ZYX")`` is `ypr_to_dcm`, bit for bit. The inverse is
    `dcm_to_euler`.

    Examples
    --------
    Yaw 90 degrees: north (x of NED) is on the body's -y axis.

    >>> import quatnav as qn
    >>> qn.euler_to_dcm([90, 0, 0], "ZYX", degrees=True).round(12) + 0.0
    array([[ 0.,  1.,  0.],
           [-1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    >>> qn.euler_to_dcm([0, 0, 90], "xyz", degrees=True).round(12) + 0.0
    array([[ 0.,  1.,  0.],
           [-1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    core = _ext.euler_to_dcm_degrees if degrees else _ext.euler_to_dcm
    return _for_seq(core, seq)(angles, out=out)


@gufunc(_ext.gimbal_locked["XYZ"], "q", "tol")
def gimbal_locked(
    q: ArrayLike,
    seq: str,
    tol: ArrayLike,
    degrees: bool = False,
    out: NDArray[np.bool_] | None = None,
) -> NDArray[np.bool_]:
    """Whether the second Euler angle of ``seq`` is within ``tol`` of gimbal lock.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); treated as ``q/|q|``.
    seq : str
        As in `quat_to_euler`.
    tol : array_like, shape (...)
        Tolerance in radians (degrees with ``degrees=True``).
    degrees : bool, default False
        ``tol`` is in degrees.
    out : ndarray of bool, shape (...), optional
        Where to write the result.

    Returns
    -------
    locked : ndarray of bool, shape (...)
        True where the second angle is within ``tol`` of ±pi/2 (Tait-Bryan) or of 0
        or pi (proper Euler). False for an invalid quaternion.

    Raises
    ------
    ValueError
        If ``seq`` is not one of the 24 sequences.

    Notes
    -----
    Near the lock the first and third angles are ill-conditioned: a change of the
    attitude by ``d`` can move them by about ``d / sin(distance)``. The distance
    is computed exactly for the given quaternion, from the same terms as
    `quat_to_euler`, so ``gimbal_locked(q, seq, 0)`` is True exactly where
    `quat_to_euler` sets the third angle to 0.

    Examples
    --------
    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([[10, 89.99, 0], [10, 45, 0]], degrees=True)
    >>> qn.gimbal_locked(q, "ZYX", 0.1, degrees=True)
    array([ True, False])
    >>> qn.gimbal_locked(q, "XYX", 0.1, degrees=True)
    array([False, False])
    """
    return _for_seq(_ext.gimbal_locked, seq)(q, to_radians(tol, degrees), out=out)


@gufunc(_ext.quat_to_mrp)
def quat_to_mrp(q: ArrayLike, out: Array | None = None) -> Array:
    """Modified Rodrigues parameters of a quaternion.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); treated as ``q/|q|``.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    p : ndarray, shape (..., 3)
        ``p = e tan(theta/4)`` for ``q = [e sin(theta/2), cos(theta/2)]``, i.e.
        ``q[..., :3] / (1 + q[..., 3])``, taken for the sign of q with ``w >= 0``:
        of the two MRP of an attitude (p and its shadow ``-p/|p|²``) the one with
        ``|p| <= 1``. At exactly 180 degrees ``|p| == 1`` and q, -q give p, -p
        (``w = -0.0`` counts as +0). NaN for a zero or non-finite quaternion.

    Notes
    -----
    Equal to scipy's ``Rotation.from_quat(q).as_mrp()``. The inverse is
    `mrp_to_quat`.

    References
    ----------
    .. [1] M. D. Shuster, "A survey of attitude representations", J. Astronautical
       Sciences 41(4), 1993.
    .. [2] H. Schaub and J. L. Junkins, "Stereographic orientation parameters for
       attitude dynamics: a generalization of the Rodrigues parameters",
       J. Astronautical Sciences 44(1), 1996.

    Examples
    --------
    90 degrees about z is ``tan(22.5°) = 0.414...`` along z; 270 degrees is the
    same attitude as -90 degrees:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.quat_to_mrp(qn.axis_angle_to_quat([0, 0, 1], np.pi / 2)).round(12)
    array([0.        , 0.        , 0.41421356])
    >>> qn.quat_to_mrp(qn.axis_angle_to_quat([0, 0, 1], 3 * np.pi / 2)).round(12) + 0.0
    array([ 0.        ,  0.        , -0.41421356])
    """
    return _ext.quat_to_mrp(q, out=out)


@gufunc(_ext.mrp_to_quat)
def mrp_to_quat(p: ArrayLike, out: Array | None = None) -> Array:
    """Quaternion of modified Rodrigues parameters.

    Parameters
    ----------
    p : array_like, shape (..., 3)
        MRP, ``e tan(theta/4)``; any finite vector (``|p| > 1`` is the shadow set).
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        ``[2 p, 1 - |p|²] / (1 + |p|²)``, scalar-last (x, y, z, w), unit.
        ``q[..., 3] >= 0`` exactly when ``|p| <= 1``; the shadow ``-p/|p|²`` gives
        ``-q``, the same attitude. NaN for a non-finite p.

    Notes
    -----
    The inverse of `quat_to_mrp`: ``mrp_to_quat(quat_to_mrp(q)) == ±q/|q|``. Equal
    to scipy's ``Rotation.from_mrp(p).as_quat()`` up to sign.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.mrp_to_quat([0, 0, 1])  # |p| = 1: 180 degrees about z
    array([0., 0., 1., 0.])
    """
    return _ext.mrp_to_quat(p, out=out)


@gufunc(_ext.quat_to_gibbs)
def quat_to_gibbs(q: ArrayLike, out: Array | None = None) -> Array:
    """Gibbs vector (classical Rodrigues parameters) of a quaternion.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); any non-zero scale.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    g : ndarray, shape (..., 3)
        ``g = e tan(theta/2) = q[..., :3] / q[..., 3]``, the same for q and -q.
        Infinite at 180 degrees: where ``w == 0`` the components with non-zero
        ``x, y, z`` are ±inf (the sign of ``v/w``, so q and -q agree) and the others
        0, never NaN (and, as any overflow, ±inf where ``|v/w|`` exceeds the largest
        float). NaN for a zero or non-finite quaternion.

    Notes
    -----
    The classical Rodrigues parameters that VectorNav's SDK offers. Near 180
    degrees ``|g|`` grows without bound, and at 180 degrees an infinite vector keeps
    only the signs of the axis components: `gibbs_to_quat` cannot recover a
    general axis from it. Use `quat_to_mrp` for a representation that is finite for
    every attitude.

    References
    ----------
    .. [1] M. D. Shuster, "A survey of attitude representations", J. Astronautical
       Sciences 41(4), 1993.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.quat_to_gibbs(qn.axis_angle_to_quat([0, 0, 1], np.pi / 2)).round(12)
    array([0., 0., 1.])
    >>> qn.quat_to_gibbs([1.0, 0.0, 0.0, 0.0])  # 180 degrees about x
    array([inf,  0.,  0.])
    """
    return _ext.quat_to_gibbs(q, out=out)


@gufunc(_ext.gibbs_to_quat)
def gibbs_to_quat(g: ArrayLike, out: Array | None = None) -> Array:
    """Quaternion of a Gibbs vector (classical Rodrigues parameters).

    Parameters
    ----------
    g : array_like, shape (..., 3)
        Gibbs vector ``e tan(theta/2)``; infinite components allowed.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        ``[g, 1] / sqrt(1 + |g|²)``, scalar-last (x, y, z, w), unit, ``q[..., 3] >= 0``;
        exact also for huge g. Infinite components (180 degrees) give ``w = 0`` and
        the axis made of their signs (0 for the finite components), normalized.
        NaN if a component is NaN.

    Notes
    -----
    The inverse of `quat_to_gibbs` wherever that is finite:
    ``gibbs_to_quat(quat_to_gibbs(q)) == ±q/|q|``.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.gibbs_to_quat([0, 0, 1]).round(12)  # 90 degrees about z
    array([0.        , 0.        , 0.70710678, 0.70710678])
    >>> qn.gibbs_to_quat([np.inf, 0, 0])
    array([1., 0., 0., 0.])
    """
    return _ext.gibbs_to_quat(g, out=out)
