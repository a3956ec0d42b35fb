"""Per-axis limits of a drive: velocity, acceleration, jerk and torque per motor
(:func:`check_axis_limits`), on fixed-period setpoints or on a schedule's samples.

A drive rejects setpoints over its axis limits; each quantity is checked per motor (order
``1L, 1R, 2L, 2R``, :data:`MOTOR_NAMES`) against one number or four, and the answer says the
peak, the limit, whether it is kept and where it is first exceeded.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..dynamics import inverse_dynamics
from ..errors import ParameterError
from ..params import PMCParameters
from .result import ScheduleResult
from .setpoints import Setpoints

Array = NDArray[np.float64]

__all__ = ["MOTOR_NAMES", "AXIS_QUANTITIES", "AxisExceedance", "AxisCheck", "AxisLimits"]
__all__ += ["check_axis_limits"]

#: Motor names in the order of ``psi`` (docs/model.md section 1); exceedances name these.
MOTOR_NAMES: tuple[str, ...] = ("1L", "1R", "2L", "2R")
#: The quantities checked, with their units.
AXIS_QUANTITIES: dict[str, str] = {
    "velocity": "rad/s",
    "acceleration": "rad/s^2",
    "jerk": "rad/s^3",
    "torque": "N m",
}

Limit = float | Sequence[float] | ArrayLike | None


@dataclass(frozen=True)
class AxisExceedance:
    """The first tick (or sample) where a limit is exceeded: its time (s) and the motor
    (a name of :data:`MOTOR_NAMES`; the lowest in that order when several exceed at once)."""

    time: float
    motor: str


@dataclass(frozen=True)
class AxisCheck:
    """One quantity: ``peak`` (4,) max ``|value|`` per motor; ``limit`` (4,) or ``None`` (not
    checked); ``ok``; ``first_exceedance`` or ``None``."""

    peak: Array
    limit: Array | None
    ok: bool
    first_exceedance: AxisExceedance | None


@dataclass(frozen=True)
class AxisLimits:
    """The per-axis check of one motion, a :class:`AxisCheck` per quantity."""

    velocity: AxisCheck
    acceleration: AxisCheck
    jerk: AxisCheck
    torque: AxisCheck

    @property
    def ok(self) -> bool:
        """Whether every checked limit is kept."""
        return all(getattr(self, q).ok for q in AXIS_QUANTITIES)


def _limit_of(name: str, value: Limit) -> Array | None:
    if value is None:
        return None
    if isinstance(value, bool | np.bool_):
        raise ParameterError(f"{name}: expected a number or 4 numbers, got {value!r}", field=name)
    if isinstance(value, numbers.Real):
        arr = np.full(4, float(value))
    else:
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(
                f"{name}: expected a number or 4 numbers, got {value!r}", field=name
            ) from None
        if arr.shape != (4,):
            raise ParameterError(
                f"{name}: expected a number or 4 numbers (motors 1L, 1R, 2L, 2R), got shape "
                f"{arr.shape}",
                field=name,
            )
    if not (np.isfinite(arr).all() and (arr > 0).all()):
        raise ParameterError(
            f"{name}: limits must be finite and > 0, got {arr.tolist()}", field=name
        )
    return arr


def _check(times: Array, values: Array, limit: Array | None) -> AxisCheck:
    mag = np.abs(values)
    peak = mag.max(axis=0)
    if limit is None:
        return AxisCheck(peak, None, True, None)
    over = mag > limit
    rows = over.any(axis=1)
    if not rows.any():
        return AxisCheck(peak, limit, True, None)
    k = int(np.argmax(rows))
    motor = MOTOR_NAMES[int(np.argmax(over[k]))]
    return AxisCheck(peak, limit, False, AxisExceedance(float(times[k]), motor))


def _signals(
    motion: Setpoints | ScheduleResult,
    which: str,
    P: PMCParameters | None,
    wrench: ArrayLike | None,
) -> tuple[Array, Array, Array, Array, Array, PMCParameters]:
    """``times, psi_dot, psi_ddot, psi_dddot, torque`` of the motion, and its robot."""
    if isinstance(motion, Setpoints):
        return (
            motion.times, motion.psi_dot, motion.psi_ddot, motion.psi_dddot, motion.torque,
            motion.params,
        )  # fmt: skip
    if not isinstance(motion, ScheduleResult):
        raise ParameterError(
            f"motion: expected Setpoints or a ScheduleResult, got {type(motion).__name__}",
            field="motion",
        )
    if which not in ("scheduled", "original"):
        raise ParameterError(
            f"which: expected 'scheduled' or 'original', got {which!r}", field="which"
        )
    robot = motion.trajectory.params if P is None else P
    base = motion.trajectory.with_times(motion.original_times, check=False)
    if which == "original":
        times, prof, tau = base.times, motion.original, motion.torque_original
        if tau is None or P is not None or wrench is not None:
            tau = inverse_dynamics(
                base.poses, base.velocities, base.accelerations, robot, wrench, check=False
            )
    else:
        times, prof, tau = motion.times, motion.scheduled, motion.torque_scheduled
        if tau is None or P is not None or wrench is not None:
            xv, xa = motion.pose_rates
            tau = inverse_dynamics(base.poses, xv, xa, robot, wrench, check=False)
    return times, prof.psi_dot, prof.psi_ddot, prof.psi_dddot, tau, robot


def check_axis_limits(
    motion: Setpoints | ScheduleResult,
    *,
    velocity: Limit = None,
    acceleration: Limit = None,
    jerk: Limit = None,
    torque: Limit = None,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    which: Literal["scheduled", "original"] = "scheduled",
) -> AxisLimits:
    """Check per-axis velocity, acceleration, jerk and torque limits.

    Parameters
    ----------
    motion : Setpoints or ScheduleResult
        Setpoints (their ticks; the jerk is the quintic interpolant's, by the chain rule:
        :attr:`Setpoints.psi_dddot`) or a schedule (its samples; the jerk is the library's
        grid differentiation re-timed, :attr:`ScheduleResult.scheduled`).
    velocity, acceleration, jerk, torque : float, 4 floats or None
        Limits on ``|psi_dot|`` (rad/s), ``|psi_ddot|`` (rad/s²), ``|psi_dddot|`` (rad/s³)
        and ``|tau|`` (N m), one for every motor or one per motor (``1L, 1R, 2L, 2R``).
        ``None``: ``velocity`` and ``torque`` take the robot's ``omega_max`` and ``tau_max``
        (so they are always checked); ``acceleration`` and ``jerk`` are not checked.
    params : PMCParameters, optional
        Robot of the defaults (and, for a schedule, of the torques); default the motion's.
    wrench : array_like (6,) or (N, 6), optional
        For a schedule only: the wrench of its torques (they are recomputed when given; a
        schedule on the acceleration basis has none, so they are computed then too).
    which : {"scheduled", "original"}
        For a schedule: its scheduled or its original (unscheduled) motion.

    Returns
    -------
    AxisLimits
        Per quantity ``peak`` (4,), ``limit`` (4,) or ``None``, ``ok`` and
        ``first_exceedance`` (time, motor name) or ``None``.

    Raises
    ------
    ParameterError
        Naming the limit (``velocity``, ...) that is not a positive number or four.
    """
    times, vel, acc, jrk, tau, robot = _signals(motion, which, params, wrench)
    P = robot if params is None else params
    velocity = P.omega_max if velocity is None else velocity
    torque = P.tau_max if torque is None else torque
    limits = {
        "velocity": _limit_of("velocity", velocity),
        "acceleration": _limit_of("acceleration", acceleration),
        "jerk": _limit_of("jerk", jerk),
        "torque": _limit_of("torque", torque),
    }
    values = {"velocity": vel, "acceleration": acc, "jerk": jrk, "torque": tau}
    return AxisLimits(**{q: _check(times, values[q], limits[q]) for q in AXIS_QUANTITIES})
