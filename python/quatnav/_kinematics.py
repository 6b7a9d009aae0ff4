"""Kinematics: AN002 §5 put to use on body rates and angle increments.

Thin wrappers over the C core. The body rate ``omega`` is the angular rate of
the body relative to the reference frame, in body axes, in rad/s (a VectorNav
sensor's angular-rate output); quaternions are scalar-last ``[x, y, z, w]``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _ext
from ._api import Array, gufunc, to_radians

__all__ = ["apply_delta_theta", "body_rate", "integrate", "propagate", "resample"]


@gufunc(_ext.body_rate)
def body_rate(q: ArrayLike, qdot: ArrayLike, out: Array | None = None) -> Array:
    """Body angular rate from a quaternion and its time derivative.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternion in scalar-last order (x, y, z, w).
    qdot : array_like, shape (..., 4)
        Its time derivative, in 1/s.
    out : ndarray, shape (..., 3), optional
        Where to write the result.

    Returns
    -------
    omega : ndarray, shape (..., 3)
        Body rate in rad/s, the inverse of `quat_rate`:
        ``body_rate(q, quat_rate(q, omega)) == omega``, computed as
        ``2 Ξ(q)ᵀ q̇ / |q|²``.

    Examples
    --------
    >>> import quatnav as qn
    >>> qn.body_rate([0, 0, 0, 1], [0, 0, 0.5, 0]) + 0.0
    array([0., 0., 1.])
    """
    return _ext.body_rate(q, qdot, out=out)


@gufunc(_ext.propagate)
def propagate(
    q: ArrayLike, omega: ArrayLike, dt: ArrayLike, method: str = "exp", out: Array | None = None
) -> Array:
    """Advance an attitude by one step at a constant body rate.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Attitude at the start of the step, scalar-last.
    omega : array_like, shape (..., 3)
        Body rate in rad/s, constant over the step.
    dt : array_like, shape (...)
        Step length in seconds.
    method : {"exp", "rk4"}, default "exp"
        ``"exp"``: the exponential-map step, exact for a constant rate:
        ``normalize(multiply(rotvec_to_quat(omega * dt), q))``. ``"rk4"``: one
        classical Runge-Kutta step of AN002 §5, then normalized.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)
        The unit attitude quaternion at the end of the step.

    Notes
    -----
    ``d/dt quat_to_dcm(q) = -[ω×] quat_to_dcm(q)`` gives, at a constant rate,
    ``C(t + dt) = exp(-[ω dt ×]) C(t)``, and ``exp(-[r×])`` is the DCM of the
    rotation vector ``r``: hence the exponential step.

    Examples
    --------
    Yawing at 90 deg/s for one second:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> q = qn.propagate([0, 0, 0, 1], [0, 0, np.radians(90)], 1.0)
    >>> qn.quat_to_ypr(q, degrees=True).round(9)
    array([90.,  0.,  0.])
    """
    if method == "exp":
        return _ext.propagate(q, omega, dt, out=out)
    if method == "rk4":
        return _ext.propagate_rk4(q, omega, dt, out=out)
    raise ValueError(f"method must be 'exp' or 'rk4', not {method!r}")


def _times(n: int, t: ArrayLike | None, dt: float | None) -> NDArray[np.float64]:
    """The sample times of a series of ``n`` samples, given as ``t`` or as ``dt``."""
    if (t is None) == (dt is None):
        raise ValueError("give exactly one of t (sample times) and dt (uniform step)")
    if t is None:
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be positive and finite, not {dt!r}")
        return np.arange(n, dtype=np.float64) * dt
    times = np.asarray(t, dtype=np.float64)
    if times.shape[-1:] != (n,):
        raise ValueError(f"t has shape {times.shape}; expected {n} sample times")
    if not np.all(np.diff(times, axis=-1) > 0):
        raise ValueError("t must be strictly increasing")
    return times


@gufunc(_ext.integrate_rk4)
def integrate(
    q0: ArrayLike,
    omega: ArrayLike,
    *,
    t: ArrayLike | None = None,
    dt: float | None = None,
    out: Array | None = None,
) -> Array:
    """Integrate a recorded body-rate series into the attitude at every sample time.

    Parameters
    ----------
    q0 : array_like, shape (..., 4)
        Attitude at the first sample, scalar-last.
    omega : array_like, shape (..., n, 3)
        Body rate in rad/s at each sample time.
    t : array_like, shape (..., n), optional
        Sample times of the series in seconds, strictly increasing (need not be
        uniform). Give ``t`` or ``dt``, as in `resample`.
    dt : float, optional
        Uniform sample interval in seconds, instead of ``t``: the samples are at
        ``0, dt, 2 dt, ...``.
    out : ndarray, shape (..., n, 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., n, 4)
        Unit attitude at every sample time; ``q[..., 0, :] == normalize(q0)``.

    Raises
    ------
    ValueError
        If neither or both of ``t`` and ``dt`` are given, ``t`` is not strictly
        increasing or does not have ``n`` samples, or ``dt`` is not positive.

    Notes
    -----
    One classical Runge-Kutta step of AN002 §5 per sample interval. RK4 needs the
    rate halfway between samples, which a recording does not have. It is taken from
    the polynomial of degree 5 through the six samples around the interval
    (one-sided at the ends, lower degree for shorter series): the rate is assumed
    smooth on the scale of a few samples, i.e. sampled well above its bandwidth. The
    degree is what keeps RK4's own accuracy: for a 10° cone at 2 Hz, 10 s at 100 Hz,
    the attitude error is 9e-7 rad and falls with the fourth power of the interval,
    where a cubic through four samples would give 1.4e-5 rad and linear
    interpolation 5e-3 rad.

    Examples
    --------
    A constant yaw rate of 10 deg/s, sampled at 100 Hz for one second:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> omega = np.tile([0, 0, np.radians(10)], (101, 1))
    >>> q = qn.integrate([0, 0, 0, 1], omega, dt=0.01)
    >>> qn.quat_to_ypr(q[-1], degrees=True).round(9)
    array([10.,  0.,  0.])

    The same at the sample times a sensor stamped, written into an array of one's own:

    >>> out = np.empty((101, 4))
    >>> _ = qn.integrate([0, 0, 0, 1], omega, t=np.linspace(0.0, 1.0, 101), out=out)
    >>> qn.quat_to_ypr(out[-1], degrees=True).round(9)
    array([10.,  0.,  0.])
    """
    w = np.asarray(omega)
    if w.ndim < 2 or w.shape[-1] != 3:
        raise ValueError(f"omega has shape {w.shape}; expected (..., n, 3)")
    return _ext.integrate_rk4(q0, np.ascontiguousarray(w), _times(w.shape[-2], t, dt), out=out)


@gufunc(_ext.apply_delta_theta)
def apply_delta_theta(
    q0: ArrayLike,
    dtheta: ArrayLike,
    coning: bool = True,
    degrees: bool = False,
    out: Array | None = None,
) -> Array:
    """Integrate angle increments (VectorNav's DeltaTheta) into attitudes.

    Parameters
    ----------
    q0 : array_like, shape (..., 4)
        Attitude before the first increment, scalar-last.
    dtheta : array_like, shape (..., n, 3)
        Angle increments in radians (degrees with ``degrees=True``), body axes: the
        integral of the body rate over each sample interval.
    coning : bool, default True
        Add the rotation of the rate's axis within each interval (coning), from the
        neighbouring increments; ``False`` composes the increments as plain rotation
        vectors.
    degrees : bool, default False
        ``dtheta`` is in degrees, as VectorNav sends it.
    out : ndarray, shape (..., n, 4), optional
        Where to write the result.

    Returns
    -------
    q : ndarray, shape (..., n, 4)
        Unit attitude after each increment.

    Notes
    -----
    With ``phi_k`` the corrected increment,
    ``q[k] = normalize(multiply(rotvec_to_quat(phi_k), q[k-1]))``. The correction is
    ``(7/60) dθ[k-1] × dθ[k] - (1/60) dθ[k-2] × dθ[k]``, after Ignagni's optimized
    coning algorithms: exact for a linearly changing rate and, for pure coning,
    accurate to fifth order in cone rate × interval. The first two increments have
    no two predecessors and use ``(7/60) dθ[k] × dθ[k+1] - (1/60) dθ[k] × dθ[k+2]``
    instead, so their attitudes depend on the two increments that follow (a
    streaming caller gets them two samples late). For a 10° cone at 2 Hz over 10 s
    at 100 Hz the attitude error is 3e-7 rad, against 5e-3 rad without correction
    (the classical two-sample 1/12 correction: 1.6e-5 rad).

    References
    ----------
    .. [1] M. B. Ignagni, "Efficient class of optimized coning compensation
       algorithms", J. Guidance, Control, and Dynamics 19(2), 1996.
    .. [2] P. G. Savage, "Strapdown inertial navigation integration algorithm
       design, part 1: attitude algorithms", J. Guidance, Control, and Dynamics
       21(1), 1998.

    Examples
    --------
    Ten increments of 1 degree of roll, in degrees as VectorNav sends them:

    >>> import numpy as np
    >>> import quatnav as qn
    >>> q = qn.apply_delta_theta([0, 0, 0, 1], np.tile([1.0, 0, 0], (10, 1)), degrees=True)
    >>> qn.quat_to_ypr(q[-1], degrees=True).round(9)
    array([ 0.,  0., 10.])
    """
    d = np.ascontiguousarray(to_radians(dtheta, degrees))
    if coning:
        return _ext.apply_delta_theta(q0, d, out=out)
    return _ext.apply_delta_theta_plain(q0, d, out=out)


def resample(
    q: ArrayLike,
    t_new: ArrayLike,
    *,
    t: ArrayLike | None = None,
    dt: float | None = None,
    out: Array | None = None,
) -> Array:
    """Interpolate an attitude time series onto new times (slerp between samples).

    Parameters
    ----------
    q : array_like, shape (n, 4)
        Attitudes of the series, scalar-last, n >= 2; signs may flip from sample to
        sample (each pair is interpolated on its shorter arc).
    t_new : array_like, shape (m,)
        Times to interpolate at, on the clock of ``t`` (or from the first sample,
        with ``dt``).
    t : array_like, shape (n,), optional
        Sample times of the series in seconds, strictly increasing (need not be
        uniform). Give ``t`` or ``dt``, as in `integrate`.
    dt : float, optional
        Uniform sample interval in seconds, instead of ``t``: the samples are at
        ``0, dt, 2 dt, ...``.
    out : ndarray, shape (m, 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (m, 4)
        Unit attitudes at ``t_new``, equal to ``±normalize(q[i])`` at ``t_new ==
        t[i]``. NaN for times outside ``[t[0], t[-1]]`` (no extrapolation).

    Raises
    ------
    ValueError
        If ``q`` is not of shape (n, 4) with n >= 2, or the times are invalid as in
        `integrate`.

    Examples
    --------
    >>> import numpy as np
    >>> import quatnav as qn
    >>> q = qn.ypr_to_quat([[0, 0, 0], [90, 0, 0]], degrees=True)
    >>> qn.quat_to_ypr(qn.resample(q, [0.25, 2.0], t=[0.0, 1.0]), degrees=True).round(9)
    array([[22.5,  0. ,  0. ],
           [ nan,  nan,  nan]])
    >>> qn.quat_to_ypr(qn.resample(q, [0.5], dt=2.0), degrees=True).round(9)
    array([[22.5,  0. ,  0. ]])
    """
    quats = np.asarray(q)
    if quats.ndim != 2 or quats.shape[1] != 4 or quats.shape[0] < 2:
        raise ValueError(f"q has shape {quats.shape}; expected (n, 4) with n >= 2")
    times = _times(quats.shape[0], t, dt)
    if times.ndim != 1:
        raise ValueError(f"t has shape {times.shape}; expected ({quats.shape[0]},)")
    new = np.asarray(t_new, dtype=np.float64)
    # the core searches each time from the last one's interval and slerps the pairs in
    # vector code: no index, fraction or gathered copy of the series in memory
    if new.ndim == 0:  # one time: the gufunc's (m) wants an axis
        one = _ext.resample(quats, times, new[None], out=None if out is None else out[None])
        return one[0] if out is None else out
    return _ext.resample(quats, times, new, out=out)
