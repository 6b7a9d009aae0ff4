"""Operations on attitudes: compose, invert, rotate vectors, compare, interpolate, average.

Thin wrappers over the C core's generalized ufuncs (same rules as the conversions:
leading axes broadcast, float32 stays float32, ``out=``, NaN for invalid input).
Quaternions are scalar-last ``[x, y, z, w]``; ``quat_to_dcm(q)`` maps reference
(NED) vectors to body vectors.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from . import _ext
from ._api import Array, gufunc

__all__ = [
    "align",
    "angle_between",
    "conjugate",
    "mean",
    "multiply",
    "normalize",
    "power",
    "quat_to_rotvec",
    "random",
    "rotation_between",
    "rotvec_to_quat",
    "slerp",
    "to_body",
    "to_ref",
]


@gufunc(_ext.multiply)
def multiply(p: ArrayLike, q: ArrayLike, out: Array | None = None) -> Array:
    """Compose two attitudes.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions in scalar-last order (x, y, z, w): ``p`` the attitude of a frame B
        relative to a frame A, ``q`` that of A relative to the reference frame N.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    r : ndarray, shape (..., 4)
        The attitude of B relative to N, defined by
        ``quat_to_dcm(r) == quat_to_dcm(p) @ quat_to_dcm(q)``. Norms multiply; nothing
        is normalized.

    Notes
    -----
    In Hamilton's product this is ``q p``; in scipy's terms
    ``(Rotation.from_quat(q) * Rotation.from_quat(p)).as_quat()`` (up to sign).

    Examples
    --------
    Two yaws of 30 degrees make one of 60:

    >>> import quatnav as qn
    >>> yaw30 = qn.ypr_to_quat([30, 0, 0], degrees=True)
    >>> qn.quat_to_ypr(qn.multiply(yaw30, yaw30), degrees=True).round(9)
    array([60.,  0.,  0.])
    """
    return _ext.multiply(p, q, out=out)


@gufunc(_ext.conjugate)
def conjugate(q: ArrayLike, out: Array | None = None) -> Array:
    """The inverse attitude: ``[-x, -y, -z, w]``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w).
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)
        ``multiply(q, conjugate(q)) == |q|² [0, 0, 0, 1]``; for unit ``q``,
        ``quat_to_dcm(conjugate(q)) == quat_to_dcm(q).T``.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.conjugate([0.1, 0.2, 0.3, 0.9])
    array([-0.1, -0.2, -0.3,  0.9])
    """
    return _ext.conjugate(q, out=out)


@gufunc(_ext.normalize)
def normalize(q: ArrayLike, canonical: bool = False, out: Array | None = None) -> Array:
    """Unit quaternion ``q/|q|``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w), any finite non-zero norm
        (1e-300 to 1e300 included).
    canonical : bool, default False
        Also choose the sign: ``q[..., 3] >= 0``, and where ``q[..., 3] == 0`` the first
        non-zero component positive, so that each attitude has one representation.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternion; ``q`` itself where ``|q|²`` already rounds to 1. NaN for a
        zero or non-finite ``q``.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.normalize([0.0, 0.0, -3.0, -4.0], canonical=True)
    array([0. , 0. , 0.6, 0.8])
    """
    if canonical:
        return _ext.normalize_canonical(q, out=out)
    return _ext.normalize(q, out=out)


@gufunc(_ext.to_body)
def to_body(q: ArrayLike, v_ref: ArrayLike, out: Array | None = None) -> Array:
    """A reference-frame vector in body axes: ``quat_to_dcm(q) @ v_ref``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Attitude of the body relative to the reference frame, scalar-last; treated as
        ``q/|q|``.
    v_ref : array_like, shape (..., 3)
        Vector in reference-frame (NED) axes.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    v_body : ndarray, shape (..., 3)
        The same vector in body axes, computed without forming the matrix.

    Examples
    --------
    Gravity as the accelerometer of a body pitched 90 degrees nose-up sees it
    (its x axis points up):

    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([0, 90, 0], degrees=True)
    >>> qn.to_body(q, [0, 0, 9.81]).round(12) + 0.0
    array([-9.81,  0.  ,  0.  ])
    """
    return _ext.to_body(q, v_ref, out=out)


@gufunc(_ext.to_ref)
def to_ref(q: ArrayLike, v_body: ArrayLike, out: Array | None = None) -> Array:
    """A body-frame vector in reference axes: ``quat_to_dcm(q).T @ v_body``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Attitude of the body relative to the reference frame, scalar-last; treated as
        ``q/|q|``.
    v_body : array_like, shape (..., 3)
        Vector in body axes.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    v_ref : ndarray, shape (..., 3)
        The same vector in reference-frame (NED) axes; ``to_ref(q, to_body(q, v)) == v``.

    Examples
    --------
    The nose (body x) of an aircraft heading east points east:

    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([90, 0, 0], degrees=True)
    >>> qn.to_ref(q, [1, 0, 0]).round(12) + 0.0
    array([0., 1., 0.])
    """
    return _ext.to_ref(q, v_body, out=out)


@gufunc(_ext.rotvec_to_quat)
def rotvec_to_quat(r: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Quaternion of a rotation vector ``r = angle * axis``.

    Parameters
    ----------
    r : array_like, shape (..., 3)
        Rotation vector in radians (degrees with ``degrees=True``).
    degrees : bool, default False
        ``r`` is in degrees.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        ``axis_angle_to_quat(r/|r|, |r|)``, the identity for ``r = 0``; exact to
        rounding for ``|r|`` from 1e-300 up.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> qn.rotvec_to_quat([0, 0, np.pi / 2]).round(12)
    array([0.        , 0.        , 0.70710678, 0.70710678])
    >>> qn.rotvec_to_quat([0, 0, 90], degrees=True).round(12)
    array([0.        , 0.        , 0.70710678, 0.70710678])
    """
    return (_ext.rotvec_to_quat_degrees if degrees else _ext.rotvec_to_quat)(r, out=out)


@gufunc(_ext.quat_to_rotvec)
def quat_to_rotvec(q: ArrayLike, degrees: bool = False, out: Array | None = None) -> Array:
    """Rotation vector ``angle * axis`` of a quaternion, with the angle in [0, pi].

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); treated as ``q/|q|``.
    degrees : bool, default False
        Return degrees instead of radians.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    r : ndarray, shape (..., 3)
        The inverse of `rotvec_to_quat`: ``rotvec_to_quat(r) == ±q/|q|``, with full
        relative precision for rotations as small as 1e-300 rad; in radians (degrees
        with ``degrees=True``).

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.quat_to_rotvec(qn.rotvec_to_quat([1e-12, 0, 0]))
    array([1.e-12, 0.e+00, 0.e+00])
    >>> qn.quat_to_rotvec([0, 0, 1, 1], degrees=True).round(12)
    array([ 0.,  0., 90.])
    """
    return (_ext.quat_to_rotvec_degrees if degrees else _ext.quat_to_rotvec)(q, out=out)


@gufunc(_ext.angle_between)
def angle_between(
    p: ArrayLike, q: ArrayLike, degrees: bool = False, out: Array | None = None
) -> Array:
    """Rotation angle between two attitudes, in [0, pi].

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions in scalar-last order; each treated as unit, either sign.
    degrees : bool, default False
        Return degrees (in [0, 180]) instead of radians.
    out : ndarray, shape (...), optional
        Where to write the result.

    Returns
    -------
    angle : ndarray, shape (...)
        The angle of the rotation that takes one attitude to the other, in radians
        (degrees with ``degrees=True``).

    Notes
    -----
    Computed as ``4 atan2(|a - b|, |a + b|)`` of the unit quaternions (``b`` on the
    side of ``a``), not as ``2 acos(|a·b|)``: the differences of nearly equal
    components are exact, so an angle of 1e-10 rad comes out to rounding, where
    ``acos`` would return noise of about 1e-8.

    Examples
    --------
    A roll difference of 1e-8 degrees, to the last digit:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> p = qn.ypr_to_quat([10, 0, 0], degrees=True)
    >>> q = qn.ypr_to_quat([10, 0, 1e-8], degrees=True)
    >>> float(qn.angle_between(p, q, degrees=True))
    1e-08
    """
    return (_ext.angle_between_degrees if degrees else _ext.angle_between)(p, q, out=out)


@gufunc(_ext.slerp)
def slerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, out: Array | None = None) -> Array:
    """Spherical linear interpolation between two attitudes, on the shorter arc.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions in scalar-last order; treated as unit.
    t : array_like, shape (...)
        Interpolation parameter, broadcast against ``p`` and ``q``. Values outside
        [0, 1] extrapolate along the same arc at the same angular rate.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)
        ``normalize(p)`` exactly at ``t = 0``, ``±normalize(q)`` exactly at ``t = 1``
        (``q`` is negated when that is the shorter way), and the attitude at angle
        ``t * angle_between(p, q)`` from ``p`` toward ``q`` between them. No 0/0
        when ``p == ±q``.

    Examples
    --------
    Halfway from heading 0 to heading 90:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> north, east = qn.ypr_to_quat([[0, 0, 0], [90, 0, 0]], degrees=True)
    >>> qn.quat_to_ypr(qn.slerp(north, east, [0.5, 1.5]), degrees=True).round(9)
    array([[ 45.,   0.,   0.],
           [135.,   0.,   0.]])
    """
    return _ext.slerp(p, q, t, out=out)


@gufunc(_ext.power)
def power(q: ArrayLike, t: ArrayLike, out: Array | None = None) -> Array:
    """Fractional rotation: the rotation by ``t`` times the angle of ``q``, about its axis.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); treated as ``q/|q|``, either sign.
    t : array_like, shape (...)
        The fraction of the angle, any finite real (negative: the other way), broadcast
        against ``q``.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)
        ``slerp(identity, normalize(q, canonical=True), t)``: the rotation by
        ``t * angle`` about the axis of ``q``, on the shorter arc (the angle of ``q``
        taken in [0, pi], so ``q`` and ``-q`` give the same result; at 180 degrees the
        axis of the canonical sign, first non-zero component positive). The identity at
        ``t = 0``, ``normalize(q, canonical=True)`` at ``t = 1``, ``conjugate`` of it at
        ``t = -1`` (to rounding), and ``multiply(power(q, s), power(q, t)) ==
        power(q, s + t)``. Full relative precision for tiny angles. NaN for an invalid
        ``q`` or a non-finite ``t``.

    Examples
    --------
    Half of a 90-degree yaw, and the half composed with itself:

    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([90, 0, 0], degrees=True)
    >>> half = qn.power(q, 0.5)
    >>> qn.quat_to_ypr(half, degrees=True).round(9)
    array([45.,  0.,  0.])
    >>> qn.angle_between(qn.multiply(half, half), q) < 1e-15
    np.True_
    """
    return _ext.power(q, t, out=out)


@gufunc(_ext.rotation_between)
def rotation_between(v_ref: ArrayLike, v_body: ArrayLike, out: Array | None = None) -> Array:
    """The smallest rotation that takes one direction to another.

    Parameters
    ----------
    v_ref : array_like, shape (..., 3)
        A direction in reference-frame (NED) axes; any finite non-zero length.
    v_body : array_like, shape (..., 3)
        The direction it is to have in body axes; any finite non-zero length.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        The attitude of smallest angle with ``to_body(q, v_ref / |v_ref|) ==
        v_body / |v_body|``, so that ``angle_between(identity, q)`` is the angle between
        the two vectors; its axis is perpendicular to both. Unit and canonical as
        ``normalize(q, canonical=True)`` (``q3 >= 0``). NaN for a zero or non-finite
        vector.

    Notes
    -----
    At exactly 180 degrees every axis perpendicular to ``v_ref`` is as short; the one
    taken is ``v_ref × e_k``, ``e_k`` the unit vector of the axis of the smallest
    ``|v_ref[k]|`` (the first of equal ones), normalized and with its first non-zero
    component positive: for ``v_ref = [0, 0, 1]`` (down) the axis is ``[0, 1, 0]``.

    The quaternion is ``[b × a, |a||b| + a·b]`` normalized (``a = v_ref``,
    ``b = v_body``), with the cross product computed exactly to rounding (Kahan's
    ``ab - cd`` with fma) and, beyond 90 degrees, the scalar part as
    ``|b × a|² / (|a||b| - a·b)``: full precision for nearly parallel and nearly
    antiparallel vectors alike.

    Examples
    --------
    Gravity straight down in the reference frame, measured along the body's x axis (the
    nose points down):

    >>> import quatnav as qn
    >>> q = qn.rotation_between([0, 0, 9.81], [9.81, 0, 0])
    >>> qn.quat_to_ypr(q, degrees=True).round(9) + 0.0
    array([  0., -90.,   0.])
    >>> qn.to_body(q, [0, 0, 1]).round(15) + 0.0
    array([1., 0., 0.])
    """
    return _ext.rotation_between(v_ref, v_body, out=out)


def _weights(weights: ArrayLike | None, like: np.ndarray) -> Array:
    """Weights for the samples of ``like`` (shape (..., n, core)) as an array of shape
    (..., n), in the precision of ``like`` so that float32 stays float32."""
    dtype = np.float32 if like.dtype == np.float32 else np.float64
    if weights is None:
        return np.ones(like.shape[:-1], dtype)
    return np.broadcast_to(np.asarray(weights, dtype=dtype), like.shape[:-1])


@gufunc(_ext.mean)
def mean(
    q: ArrayLike, weights: ArrayLike | None = None, axis: int = 0, out: Array | None = None
) -> Array:
    """Weighted average attitude (Markley et al. 2007).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions in scalar-last order; each treated as ``q/|q|``, either sign.
    weights : array_like, optional
        Non-negative weights, one per quaternion: shape ``(n,)`` for the ``n``
        quaternions along ``axis``, or ``q.shape[:-1]``. Default: equal weights.
    axis : int, default 0
        The axis of the samples, among the leading axes of ``q`` (negative values
        count from the last of them, so ``-1`` is the axis of length ``q.shape[-2]``).
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape ``q.shape`` without ``axis`` and without the last
        The unit quaternion (``q3 >= 0``) whose attitude matrix minimizes the weighted
        sum of squared Frobenius distances to those of the inputs; the eigenvector of
        ``M = Σ w q qᵀ`` for its largest eigenvalue. NaN when an input is invalid, the
        weights sum to zero or one is negative, or the mean is not unique (e.g. two
        attitudes 180 degrees apart).

    References
    ----------
    .. [1] F. L. Markley, Y. Cheng, J. L. Crassidis, Y. Oshman, "Averaging
       quaternions", J. Guidance, Control, and Dynamics 30(4), 2007.

    Examples
    --------
    The sign of each input does not matter:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([[10, 0, 0], [20, 0, 0], [30, 0, 0]], degrees=True)
    >>> q[1] *= -1
    >>> qn.quat_to_ypr(qn.mean(q), degrees=True).round(9)
    array([20.,  0.,  0.])
    """
    quats = np.asarray(q)
    lead = quats.ndim - 1
    if not -lead <= axis < lead:
        raise ValueError(f"axis {axis} is not one of the {lead} leading axes of q")
    axis %= lead
    w = None if weights is None else np.asarray(weights)
    if w is not None and w.ndim > 1:  # weights laid out like the leading axes of q
        w = np.moveaxis(np.broadcast_to(w, quats.shape[:-1]), axis, -1)
    quats = np.moveaxis(quats, axis, -2)
    return _ext.mean(quats, _weights(w, quats), out=out)


@gufunc(_ext.align)
def align(
    v_ref: ArrayLike,
    v_body: ArrayLike,
    weights: ArrayLike | None = None,
    out: Array | None = None,
) -> Array:
    """The attitude that best maps reference vectors onto measured body vectors (Wahba).

    Parameters
    ----------
    v_ref : array_like, shape (..., n, 3)
        Known directions in the reference frame (NED), e.g. gravity ``[0, 0, 9.81]``
        and the local magnetic field.
    v_body : array_like, shape (..., n, 3)
        The same directions measured in body axes (accelerometer: the specific force
        is ``-g``, so pass its negative, or pass ``[0, 0, -9.81]`` as reference;
        magnetometer).
    weights : array_like, shape (..., n), optional
        Non-negative weight per pair. Default: equal. At most one may be ``inf``: that
        primary pair is matched exactly, the others as well as that allows (as scipy's
        ``Rotation.align_vectors``).
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., 4)
        Unit quaternion (``q3 >= 0``) minimizing ``Σ w |b̂ - quat_to_dcm(q) r̂|²`` over
        the unit directions (only directions matter), so that
        ``to_body(q, v_ref) ≈ v_body``. Where that leaves the rotation about one
        direction free (a single pair, or all pairs along one line in each frame), the
        smallest of those rotations, `rotation_between` of the line's directions. With
        an infinite weight, ``to_body(q, r_p)`` is parallel to ``b_p`` for the primary
        pair and the rotation about ``b_p`` minimizes the sum over the others (the
        smallest rotation when they leave it free). NaN for an invalid vector or weight
        (negative, NaN, or a second ``inf``) and where the fit is not unique otherwise
        (e.g. all weights zero).

    Notes
    -----
    Davenport's q-method: the eigenvector of the K matrix of ``B = Σ w b̂ r̂ᵀ`` for its
    largest eigenvalue. With an infinite weight, the smallest rotation taking the
    primary reference direction to its body direction, then the rotation about the
    body direction that maximizes ``tr(quat_to_dcm(q) Bᵀ)`` of the others, in closed
    form (the align-constrain solution scipy uses).

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> truth = qn.ypr_to_quat([40, -5, 3], degrees=True)
    >>> ref = np.array([[0, 0, 9.81], [0.2, 0.01, 0.45]])  # gravity, magnetic field
    >>> q = qn.align(ref, qn.to_body(truth, ref))
    >>> qn.quat_to_ypr(q, degrees=True).round(9)
    array([40., -5.,  3.])

    With a disturbed magnetometer, gravity as the primary pair keeps pitch and roll
    exact and lets the magnetometer set only the heading (equal weights tilt them too):

    >>> measured = qn.to_body(truth, ref) + [[0, 0, 0], [0, 0.02, 0]]
    >>> qn.quat_to_ypr(qn.align(ref, measured, [np.inf, 1]), degrees=True).round(6)
    array([35.178819, -5.      ,  3.      ])
    >>> qn.quat_to_ypr(qn.align(ref, measured), degrees=True).round(6)
    array([35.150587, -4.460326,  3.342362])
    """
    r, b = np.broadcast_arrays(np.asarray(v_ref), np.asarray(v_body))
    return _ext.align(r, b, _weights(weights, r), out=out)


def random(
    n: int | tuple[int, ...], rng: np.random.Generator | None = None, out: Array | None = None
) -> Array:
    """Uniformly distributed random attitudes.

    Parameters
    ----------
    n : int or tuple of int
        Number (or shape) of attitudes.
    rng : numpy.random.Generator, optional
        The source of randomness (default: a new ``np.random.default_rng()``); pass a
        seeded one for reproducible results.
    out : ndarray, shape (n, 4), or ``(*n, 4)`` for a tuple ``n``, optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (n, 4), or ``(*n, 4)`` for a tuple ``n``
        Unit quaternions, scalar-last, ``q3 >= 0``, uniform over the rotations (Haar
        measure): normalized four-dimensional Gaussian samples.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> q = qn.random(1000, rng=np.random.default_rng(7))
    >>> q.shape, bool(np.allclose(np.linalg.norm(q, axis=-1), 1))
    ((1000, 4), True)
    """
    rng = np.random.default_rng() if rng is None else rng
    shape = (n,) if np.isscalar(n) else tuple(n)
    return _ext.normalize_canonical(rng.standard_normal((*shape, 4)), out=out)
