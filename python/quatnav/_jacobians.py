"""Analytic Jacobians of the conversions and operations, for attitude filters (EKFs).

Each ``<function>_jacobian`` is the plain derivative in R^n of ``<function>`` as the
core computes it: ``J[..., i, k] = d out_i / d in_k``, with the outputs and inputs in
their usual order (``q = [x, y, z, w]`` scalar-last; ``[yaw, pitch, roll]``; ``C[i, j]``
row-major). Where a function treats a quaternion as ``q/|q|`` (every conversion from
a quaternion, `to_body`, `to_ref`) the derivative includes that normalization, so
``J @ q == 0`` for a function of the attitude alone and ``J(s q) == J(q) / s``: the
derivative along the unit sphere is ``J`` itself on a unit ``q``.

Singularities: where the derivative does not exist every entry is NaN (exact gimbal
lock for `quat_to_ypr_jacobian`; exactly 180 degrees, ``w == 0``, for
`quat_to_rotvec_jacobian` and `quat_to_mrp_jacobian`, where the rotation vector and the
MRP jump to their negatives); where only a formula would divide by zero the exact limit
is returned (angle 0 for the rotation vector, by small-angle series). Functions of two
inputs return both Jacobians, one array each, as numpy's ``divmod`` returns two.

No ``degrees=``: a Jacobian in degrees is this one times ``180/pi`` for each output
angle and ``pi/180`` for each input angle, which is one product for the caller
(``np.degrees(J)`` for `quat_to_ypr_jacobian`, ``np.radians(J)`` for
`ypr_to_quat_jacobian`). Leading axes broadcast, float32 stays float32, ``out=``.
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from . import _ext
from ._api import Array, gufunc

__all__ = [
    "mrp_to_quat_jacobian",
    "multiply_jacobian",
    "quat_rate_jacobian",
    "quat_to_dcm_jacobian",
    "quat_to_mrp_jacobian",
    "quat_to_rotvec_jacobian",
    "quat_to_ypr_jacobian",
    "rotvec_to_quat_jacobian",
    "to_body_jacobian",
    "to_ref_jacobian",
    "ypr_to_quat_jacobian",
]


@gufunc(_ext.quat_to_ypr_jacobian)
def quat_to_ypr_jacobian(q: ArrayLike, out: Array | None = None) -> Array:
    """Derivative of `quat_to_ypr`: d(yaw, pitch, roll) / d(q0, q1, q2, q3).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); any non-zero norm.
    out : ndarray, shape (..., 3, 4), optional
        Where to write the result.

    Returns
    -------
    J : ndarray, shape (..., 3, 4)
        ``J[..., i, k] = d ypr_i / d q_k`` in rad per unit of q, with ``J @ q == 0``.
        NaN at exact gimbal lock (cos(pitch) == 0 for the given q), where yaw and roll
        are no functions of q and pitch has a kink; the rows of yaw and roll grow as
        1/cos(pitch) towards it. NaN for a zero or non-finite q.

    Notes
    -----
    From the two complex terms of the conversion (Bernardes and Viollet 2022),
    ``Z1 = (w - y) + i(z + x)`` and ``Z2 = (w + y) + i(z - x)``: yaw is
    ``arg Z1 + arg Z2``, roll ``arg Z1 - arg Z2`` and pitch
    ``pi/2 - 2 atan2(|Z1|, |Z2|)``, whose derivatives keep full precision up to the
    lock. In degrees: ``np.degrees(J)``.

    Examples
    --------
    At the identity a small q1, q2, q3 is half of roll, pitch and yaw:

    >>> import quatnav as qn
    >>> qn.quat_to_ypr_jacobian([0, 0, 0, 1]) + 0.0  # + 0.0: no -0.0 shown
    array([[0., 0., 2., 0.],
           [0., 2., 0., 0.],
           [2., 0., 0., 0.]])
    """
    return _ext.quat_to_ypr_jacobian(q, out=out)


@gufunc(_ext.ypr_to_quat_jacobian)
def ypr_to_quat_jacobian(ypr: ArrayLike, out: Array | None = None) -> Array:
    """Derivative of `ypr_to_quat`: d(q0, q1, q2, q3) / d(yaw, pitch, roll).

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        Yaw, pitch, roll (3-2-1) in radians, any finite values.
    out : ndarray, shape (..., 4, 3), optional
        Where to write the result.

    Returns
    -------
    J : ndarray, shape (..., 4, 3)
        Columns ``1/2 e_z q``, ``1/2 u q`` with ``u = [-sin yaw, cos yaw, 0]`` and
        ``1/2 q e_x`` (Hamilton products, vectors as pure quaternions) of the ``q``
        that `ypr_to_quat` returns: the derivative of the sign it picks (q3 >= 0).
        NaN for a non-finite angle.

    Notes
    -----
    For angles in degrees, ``np.radians(J)`` is the derivative per degree.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.ypr_to_quat_jacobian([0, 0, 0]) + 0.0
    array([[0. , 0. , 0.5],
           [0. , 0.5, 0. ],
           [0.5, 0. , 0. ],
           [0. , 0. , 0. ]])
    """
    return _ext.ypr_to_quat_jacobian(ypr, out=out)


@gufunc(_ext.quat_to_dcm_jacobian)
def quat_to_dcm_jacobian(q: ArrayLike, out: Array | None = None) -> Array:
    """Derivative of `quat_to_dcm`: d C[i, j] / d q_k.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); any non-zero norm.
    out : ndarray, shape (..., 3, 3, 4), optional
        Where to write the result.

    Returns
    -------
    J : ndarray, shape (..., 3, 3, 4)
        ``J[..., i, j, k] = d C_ij / d q_k`` of ``C = quat_to_dcm(q)``: with AN002's
        matrix ``R(q) = |q|^2 C``, ``(dR_ij/dq_k - 2 q_k C_ij) / |q|^2``, so
        ``J @ q == 0``. NaN for a zero or non-finite q.

    Examples
    --------
    ``J @ dq`` is the change of the matrix for a small change ``dq``:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> J = qn.quat_to_dcm_jacobian([0, 0, 0, 1])
    >>> J @ [0, 0, 1e-3, 0] + 0.0
    array([[ 0.   ,  0.002,  0.   ],
           [-0.002,  0.   ,  0.   ],
           [ 0.   ,  0.   ,  0.   ]])
    """
    return _ext.quat_to_dcm_jacobian(q, out=out)


@gufunc(_ext.quat_to_rotvec_jacobian)
def quat_to_rotvec_jacobian(q: ArrayLike, out: Array | None = None) -> Array:
    """Derivative of `quat_to_rotvec`: d r / d(q0, q1, q2, q3).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); any non-zero norm.
    out : ndarray, shape (..., 3, 4), optional
        Where to write the result.

    Returns
    -------
    J : ndarray, shape (..., 3, 4)
        ``J @ q == 0``. At angle 0 the limit ``[2/w I, 0]`` (a series near it, exact
        to rounding); NaN at exactly 180 degrees (``w == 0``, either sign), where the
        rotation vector jumps from ``r`` to ``-r``; NaN for a zero or non-finite q.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.quat_to_rotvec_jacobian([0, 0, 0, 1]) + 0.0
    array([[2., 0., 0., 0.],
           [0., 2., 0., 0.],
           [0., 0., 2., 0.]])
    """
    return _ext.quat_to_rotvec_jacobian(q, out=out)


@gufunc(_ext.rotvec_to_quat_jacobian)
def rotvec_to_quat_jacobian(r: ArrayLike, out: Array | None = None) -> Array:
    """Derivative of `rotvec_to_quat`: d(q0, q1, q2, q3) / d r.

    Parameters
    ----------
    r : array_like, shape (..., 3)
        Rotation vector (angle times unit axis) in radians, any finite value.
    out : ndarray, shape (..., 4, 3), optional
        Where to write the result.

    Returns
    -------
    J : ndarray, shape (..., 4, 3)
        Smooth everywhere: ``[I/2; 0]`` at ``r = 0``, by series near it. NaN for a
        non-finite r.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.rotvec_to_quat_jacobian([0, 0, 0]) + 0.0
    array([[0.5, 0. , 0. ],
           [0. , 0.5, 0. ],
           [0. , 0. , 0.5],
           [0. , 0. , 0. ]])
    """
    return _ext.rotvec_to_quat_jacobian(r, out=out)


@gufunc(_ext.quat_to_mrp_jacobian)
def quat_to_mrp_jacobian(q: ArrayLike, out: Array | None = None) -> Array:
    """Derivative of `quat_to_mrp`: d p / d(q0, q1, q2, q3).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w); any non-zero norm.
    out : ndarray, shape (..., 3, 4), optional
        Where to write the result.

    Returns
    -------
    J : ndarray, shape (..., 3, 4)
        ``J @ q == 0``. NaN at exactly 180 degrees (``w == 0``, either sign), where
        the shadow set switches and ``p`` jumps to ``-p``; NaN for a zero or
        non-finite q.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.quat_to_mrp_jacobian([0, 0, 0, 1]) + 0.0
    array([[0.5, 0. , 0. , 0. ],
           [0. , 0.5, 0. , 0. ],
           [0. , 0. , 0.5, 0. ]])
    """
    return _ext.quat_to_mrp_jacobian(q, out=out)


@gufunc(_ext.mrp_to_quat_jacobian)
def mrp_to_quat_jacobian(p: ArrayLike, out: Array | None = None) -> Array:
    """Derivative of `mrp_to_quat`: d(q0, q1, q2, q3) / d p.

    Parameters
    ----------
    p : array_like, shape (..., 3)
        Modified Rodrigues parameters, any finite value.
    out : ndarray, shape (..., 4, 3), optional
        Where to write the result.

    Returns
    -------
    J : ndarray, shape (..., 4, 3)
        ``2/(1+|p|^2) [I - 2 p p^T/(1+|p|^2); -2 p^T/(1+|p|^2)]``, smooth everywhere
        and tending to 0 as ``|p| -> inf`` (360 degrees). NaN for a non-finite p.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.mrp_to_quat_jacobian([0, 0, 1]) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0.,  1.,  0.],
           [ 0.,  0.,  0.],
           [ 0.,  0., -1.]])
    """
    return _ext.mrp_to_quat_jacobian(p, out=out)


@gufunc(_ext.to_body_jacobian)
def to_body_jacobian(
    q: ArrayLike, v_ref: ArrayLike, out: tuple[Array, Array] | None = None
) -> tuple[Array, Array]:
    """Derivatives of `to_body` with respect to the quaternion and to the vector.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Attitude, scalar-last; treated as ``q/|q|``.
    v_ref : array_like, shape (..., 3)
        Vector in reference-frame (NED) axes.
    out : tuple of two ndarrays, shapes (..., 3, 4) and (..., 3, 3), optional
        Where to write the two Jacobians.

    Returns
    -------
    wrt_q : ndarray, shape (..., 3, 4)
        ``d to_body(q, v_ref) / d q = quat_to_dcm_jacobian(q) @ v_ref`` contracted over
        ``j``, with ``wrt_q @ q == 0``.
    wrt_v : ndarray, shape (..., 3, 3)
        ``d to_body(q, v_ref) / d v_ref = quat_to_dcm(q)``.

    NaN in both for a zero or non-finite q or a non-finite vector.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([0.3, -0.2, 1.0])
    >>> wrt_q, wrt_v = qn.to_body_jacobian(q, [0, 0, 9.81])
    >>> wrt_q.shape, bool(np.allclose(wrt_v, qn.quat_to_dcm(q)))
    ((3, 4), True)
    """
    core = _ext.to_body_jacobian
    return core(q, v_ref) if out is None else core(q, v_ref, out=out)


@gufunc(_ext.to_ref_jacobian)
def to_ref_jacobian(
    q: ArrayLike, v_body: ArrayLike, out: tuple[Array, Array] | None = None
) -> tuple[Array, Array]:
    """Derivatives of `to_ref` with respect to the quaternion and to the vector.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Attitude, scalar-last; treated as ``q/|q|``.
    v_body : array_like, shape (..., 3)
        Vector in body axes.
    out : tuple of two ndarrays, shapes (..., 3, 4) and (..., 3, 3), optional
        Where to write the two Jacobians.

    Returns
    -------
    wrt_q : ndarray, shape (..., 3, 4)
        ``d to_ref(q, v_body) / d q``, the transposed DCM's Jacobian applied to
        ``v_body``, with ``wrt_q @ q == 0``.
    wrt_v : ndarray, shape (..., 3, 3)
        ``d to_ref(q, v_body) / d v_body = quat_to_dcm(q).T``.

    NaN in both for a zero or non-finite q or a non-finite vector.

    Examples
    --------
    >>> import quatnav as qn
    >>> wrt_q, wrt_v = qn.to_ref_jacobian([0, 0, 0, 1], [1, 0, 0])
    >>> wrt_q + 0.0
    array([[ 0.,  0.,  0.,  0.],
           [ 0.,  0.,  2.,  0.],
           [ 0., -2.,  0.,  0.]])
    """
    core = _ext.to_ref_jacobian
    return core(q, v_body) if out is None else core(q, v_body, out=out)


@gufunc(_ext.multiply_jacobian)
def multiply_jacobian(
    p: ArrayLike, q: ArrayLike, out: tuple[Array, Array] | None = None
) -> tuple[Array, Array]:
    """Derivatives of `multiply` with respect to each factor.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions in scalar-last order, as for ``multiply(p, q)``.
    out : tuple of two ndarrays, shapes (..., 4, 4), optional
        Where to write the two Jacobians.

    Returns
    -------
    wrt_p, wrt_q : ndarray, shape (..., 4, 4)
        ``multiply`` is bilinear: ``multiply(p, q) == wrt_p @ p == wrt_q @ q``;
        ``wrt_p`` is the matrix of ``multiply(., q)`` (Hamilton's left product by q)
        and ``wrt_q`` that of ``multiply(p, .)``. NaN in both if any component of p
        or q is not finite.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> p, q = qn.ypr_to_quat([0.1, 0.2, 0.3]), qn.ypr_to_quat([-1.0, 0.5, 2.0])
    >>> wrt_p, wrt_q = qn.multiply_jacobian(p, q)
    >>> bool(np.allclose(wrt_p @ p, qn.multiply(p, q))), bool(np.allclose(wrt_q @ q, wrt_p @ p))
    (True, True)
    """
    core = _ext.multiply_jacobian
    return core(p, q) if out is None else core(p, q, out=out)


@gufunc(_ext.quat_rate_jacobian)
def quat_rate_jacobian(
    q: ArrayLike, omega: ArrayLike, out: tuple[Array, Array] | None = None
) -> tuple[Array, Array]:
    """Derivatives of `quat_rate` with respect to the quaternion and to the body rate.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (the rate is linear in q, not normalized).
    omega : array_like, shape (..., 3)
        Body-frame angular rate in rad/s.
    out : tuple of two ndarrays, shapes (..., 4, 4) and (..., 4, 3), optional
        Where to write the two Jacobians.

    Returns
    -------
    wrt_q : ndarray, shape (..., 4, 4)
        ``1/2 Omega(omega)``, with ``quat_rate(q, omega) == wrt_q @ q``.
    wrt_omega : ndarray, shape (..., 4, 3)
        ``1/2 Xi(q)`` of AN002 §5, with ``quat_rate(q, omega) == wrt_omega @ omega``.

    NaN in both for a zero or non-finite q or a non-finite rate.

    Examples
    --------
    >>> import quatnav as qn
    >>> wrt_q, wrt_omega = qn.quat_rate_jacobian([0, 0, 0, 1], [0.0, 0.0, 0.2])
    >>> wrt_omega + 0.0
    array([[0.5, 0. , 0. ],
           [0. , 0.5, 0. ],
           [0. , 0. , 0.5],
           [0. , 0. , 0. ]])
    """
    core = _ext.quat_rate_jacobian
    return core(q, omega) if out is None else core(q, omega, out=out)
