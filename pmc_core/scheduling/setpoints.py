"""Fixed-period motor setpoints of a motion: what a PLC cam table, a servo interpolator or a
trajectory controller executes (:func:`resample`, :class:`Setpoints`).

The scheduled grid of ``C_t`` is deliberately non-uniform; drives run on a fixed period. The
motion between samples is the piecewise **quintic Hermite** interpolant of the poses through
each sample's pose, pose velocity and pose acceleration (C² in time): the polynomial of
:meth:`scipy.interpolate.BPoly.from_derivatives`, built for all intervals at once in the power
basis and evaluated as a :class:`scipy.interpolate.PPoly`. The motor angles at each tick are
the **exact IK** of the interpolated pose and their rates the exact chain-rule derivatives
(docs/model.md section 2.3), so positions, speeds and accelerations of the four axes are
derivatives of one another and of one C² pose curve through every scheduled pose (see
:data:`INTERPOLATION`).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PPoly, make_interp_spline

from ..dynamics import inverse_dynamics
from ..errors import DimensionError, ParameterError
from ..kinematics import joint_derivatives, limb_states, motor_profiles
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .result import ScheduleResult

Array = NDArray[np.float64]

__all__ = ["INTERPOLATION", "PERIOD_RTOL", "Setpoints", "resample", "pose_curve"]

#: Relative tolerance within which ``period`` must divide the duration.
PERIOD_RTOL = 1e-9

#: What :class:`Setpoints` are (its ``interpolation`` field).
INTERPOLATION = (
    "piecewise quintic Hermite interpolation (C2) of the poses through each sample's pose, "
    "pose velocity and pose acceleration (scipy.interpolate.PPoly); the motor angles at "
    "each tick are the exact IK of the interpolated pose, psi_dot and psi_ddot their exact "
    "chain-rule derivatives, torque the 11-body inverse dynamics at that state. Why for a "
    "PLC: every tick is a valid pose on one C2 curve through every scheduled pose, and the "
    "four axes' positions, velocities and accelerations are derivatives of one another, so a "
    "drive's velocity and torque feed-forward agree with its position setpoints."
)


def pose_curve(times: Array, poses: Array, velocities: Array, accelerations: Array) -> PPoly:
    """The quintic Hermite interpolant (C²) of samples with their first two derivatives.

    On each interval ``[t_k, t_k+1]`` of length ``h``, in the local time ``u = t - t_k``, the
    quintic with value ``y_k``, slope ``v_k`` and curvature ``a_k`` at ``u = 0`` and
    ``y_k+1, v_k+1, a_k+1`` at ``u = h`` is ``y_k + v_k u + a_k u²/2 + c3 u³ + c4 u⁴ + c5 u⁵``
    with, for ``d = y_k+1 - y_k``,
    ``c3 = (20 d - (8 v_k+1 + 12 v_k) h - (3 a_k - a_k+1) h²) / (2 h³)``,
    ``c4 = (-30 d + (14 v_k+1 + 16 v_k) h + (3 a_k - 2 a_k+1) h²) / (2 h⁴)``,
    ``c5 = (12 d - 6 (v_k+1 + v_k) h - (a_k - a_k+1) h²) / (2 h⁵)``:
    the polynomial :meth:`scipy.interpolate.BPoly.from_derivatives` builds (in Bernstein
    form; it loops over intervals in Python, 40 ms at N = 1001), here written at once for
    every interval in the power basis of a :class:`~scipy.interpolate.PPoly`, which evaluates
    it and its derivatives. The differences ``d`` keep the rounding on the scale of the step,
    not of the pose (|x| ~ 0.5 m, its change per step ~ 1e-3 m).

    Parameters
    ----------
    times : ndarray (N,)
        Strictly increasing.
    poses, velocities, accelerations : ndarray (N, 4)
        Values and first two time derivatives at ``times``.

    Returns
    -------
    scipy.interpolate.PPoly
        ``curve(t, nu)`` is the ``nu``-th derivative, shape (M, 4).
    """
    y, v, a = poses, velocities, accelerations
    h = np.diff(times)[:, None]
    d = y[1:] - y[:-1]
    v0, v1, a0, a1 = v[:-1], v[1:], a[:-1], a[1:]
    hv0, hv1 = h * v0, h * v1
    h2a0, h2a1 = (h * h) * a0, (h * h) * a1
    c = np.empty((6, len(times) - 1, y.shape[1]))
    c[0] = (12.0 * d - 6.0 * (hv1 + hv0) - (h2a0 - h2a1)) / (2.0 * h**5)
    c[1] = (-30.0 * d + (14.0 * hv1 + 16.0 * hv0) + (3.0 * h2a0 - 2.0 * h2a1)) / (2.0 * h**4)
    c[2] = (20.0 * d - (8.0 * hv1 + 12.0 * hv0) - (3.0 * h2a0 - h2a1)) / (2.0 * h**3)
    np.multiply(a0, 0.5, out=c[3])
    c[4] = v0
    c[5] = y[:-1]
    return PPoly.construct_fast(c, np.asarray(times, dtype=float))


@dataclass(frozen=True)
class Setpoints:
    """Motor setpoints at a fixed period (the answer of :func:`resample`).

    Attributes
    ----------
    times : ndarray (M,)
        Ticks ``t_j = t_0 + j * period`` (s), both ends of the motion included.
    period : float
        Tick spacing (s).
    poses : ndarray (M, 4)
        Interpolated poses ``[xc, yc, zc, phi]`` (m, rad).
    psi, psi_dot, psi_ddot : ndarray (M, 4)
        Motor angles (exact IK of ``poses``), rates and accelerations (rad, rad/s, rad/s²),
        motor order ``1L, 1R, 2L, 2R``.
    torque : ndarray (M, 4)
        Motor torques of the 11-body model at these states (N m), with the wrench and the
        payload (``params``) of the request.
    interpolation : str
        Which interpolation, and that positions are exact IK of the interpolated poses
        (:data:`INTERPOLATION`).
    curve : scipy.interpolate.PPoly
        The pose interpolant itself (for derivatives between or at the ticks).
    params : PMCParameters
        The robot of the torques.
    """

    times: Array
    period: float
    poses: Array
    psi: Array
    psi_dot: Array
    psi_ddot: Array
    torque: Array
    interpolation: str
    curve: PPoly
    params: PMCParameters

    def __len__(self) -> int:
        return int(self.times.shape[0])

    @cached_property
    def psi_dddot(self) -> Array:
        """Motor jerks (M, 4), rad/s³: the chain rule with the quintic's third derivative.

        The quintic Hermite is C², so its third derivative may jump at a sample; at a tick on
        a sample it is that of the interval starting there.
        """
        t = self.times
        *_, j = joint_derivatives(
            self.poses,
            self.curve(t, 1),
            self.curve(t, 2),
            self.curve(t, 3),
            self.params,
            check=False,
        )
        assert j is not None
        return j


def _is_number(value: object) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def _ticks(
    t0: float, duration: float, period: float | None, samples: int | None
) -> tuple[float, int]:
    """``(period, number of intervals)`` of the request, checked."""
    if (period is None) == (samples is None):
        raise ParameterError("period, samples: give exactly one of them", field="period")
    if samples is not None:
        if not (_is_number(samples) and float(samples).is_integer() and samples >= 2):
            raise ParameterError(
                f"samples: must be an integer >= 2, got {samples!r}", field="samples"
            )
        k = int(samples) - 1
        return duration / k, k
    assert period is not None
    if not (_is_number(period) and math.isfinite(period) and period > 0):
        raise ParameterError(f"period: must be finite and > 0, got {period!r}", field="period")
    n = duration / period
    k = max(1, round(n))
    if abs(k * period - duration) > PERIOD_RTOL * duration:
        lo = max(1, math.floor(n))  # T / lo and T / (lo + 1) bracket the period
        hi = lo + 1
        raise ParameterError(
            f"period: {period:.9g} s does not divide the duration {duration:.9g} s; the "
            f"nearest periods that do are {duration / hi:.9g} s and {duration / lo:.9g} s",
            field="period",
        )
    return float(period), k


def _wrench_at(wrench: ArrayLike | None, times: Array, ticks: Array) -> Array | None:
    """The wrench at the ticks: constant (6,), or per sample (N, 6) linearly interpolated."""
    if wrench is None:
        return None
    w = np.asarray(wrench, dtype=float)
    if w.shape == (6,) or w.shape == (1, 6):
        return w.reshape(6)
    if w.shape != (len(times), 6):
        raise DimensionError("wrench", f"(6,) or ({len(times)}, 6) (one per sample)", w.shape)
    if not np.isfinite(w).all():
        raise ParameterError("wrench: must be finite", field="wrench")
    return np.asarray(make_interp_spline(times, w, k=1)(ticks), dtype=float)


def _motion_states(
    motion: ScheduleResult | PoseTrajectory,
) -> tuple[Array, Array, Array, Array, PMCParameters]:
    """Sample times, poses, pose velocities and accelerations of the motion, and its robot."""
    if isinstance(motion, ScheduleResult):
        traj = motion.trajectory
        xv, xa = motion.pose_rates
        return motion.times, traj.poses, xv, xa, traj.params
    if isinstance(motion, PoseTrajectory):
        return motion.times, motion.poses, motion.velocities, motion.accelerations, motion.params
    raise ParameterError(
        f"motion: expected a ScheduleResult or a PoseTrajectory, got {type(motion).__name__}",
        field="motion",
    )


def resample(
    motion: ScheduleResult | PoseTrajectory,
    *,
    period: float | None = None,
    samples: int | None = None,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
) -> Setpoints:
    """Motor setpoints of a motion at a fixed period.

    Parameters
    ----------
    motion : ScheduleResult or PoseTrajectory
        A schedule (its scheduled motion: the poses on :attr:`ScheduleResult.times`, with the
        pose rates of the schedule's chain rule in time) or a trajectory as sampled.
    period : float, optional
        Tick spacing (s); it must divide the duration ``T`` (relative :data:`PERIOD_RTOL`).
    samples : int, optional
        Number of ticks ``M >= 2`` instead: ``period = T / (M - 1)``. Exactly one of
        ``period`` and ``samples``.
    params : PMCParameters, optional
        Robot (and payload) of the torques; default the motion's.
    wrench : array_like (6,) or (N, 6), optional
        ``[n; f]`` on the peppermill at C; one per sample of the motion is interpolated
        linearly to the ticks.

    Returns
    -------
    Setpoints
        Ticks ``t_j = t_0 + j * period``, ``j = 0 .. M - 1``, both ends included.

    Raises
    ------
    ParameterError
        Naming ``period`` (not finite, not > 0, or not dividing ``T``: the message gives the
        two nearest periods that do), ``samples``, ``motion`` or ``wrench``.
    DimensionError
        A wrench of another shape.

    Notes
    -----
    The interpolation is :func:`pose_curve` (C²); see :data:`INTERPOLATION` for why positions
    are the exact IK of the interpolated poses. At a tick on a sample the setpoints are that
    sample's values, so they equal the dense answer there. The ticks are not re-validated:
    they lie on the interpolant between validated samples.
    """
    times, x, xv, xa, robot = _motion_states(motion)
    P = robot if params is None else params
    t0, t1 = float(times[0]), float(times[-1])
    step, k = _ticks(t0, t1 - t0, period, samples)
    ticks = np.minimum(t0 + step * np.arange(k + 1), t1)
    ticks[-1] = t1
    curve = pose_curve(times, x, xv, xa)
    pose, vel, acc = curve(ticks), curve(ticks, 1), curve(ticks, 2)
    L = limb_states(pose, vel, acc, None, P)  # one limb motion for the joints and the torques
    psi, psi_d, psi_dd, _ = motor_profiles(pose, vel, acc, None, L, P)
    fext = _wrench_at(wrench, times, ticks)
    tau = inverse_dynamics(pose, vel, acc, P, fext, check=False, limbs=L)
    for a in (ticks, pose, psi, psi_d, psi_dd, tau):
        a.setflags(write=False)
    return Setpoints(
        times=ticks,
        period=step,
        poses=pose,
        psi=psi,
        psi_dot=psi_d,
        psi_ddot=psi_dd,
        torque=tau,
        interpolation=INTERPOLATION,
        curve=curve,
        params=P,
    )
