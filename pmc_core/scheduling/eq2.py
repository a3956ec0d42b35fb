"""Scheduling with eq. 2's critical points: automatic (the peak/RMS rule) or given."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import AUTO_GAIN, AUTO_GAIN_TORQUE
from ..dynamics.inverse import motor_torques
from ..errors import SchedulingError
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .critical import auto_critical_points
from .ct import CriticalPoint, check_points, scale_steps
from .measures import Limits, PeakStats, RmsStats
from .result import Basis, ScheduleResult, assemble_result, retime_motion
from .retime import retimed_uniformly

Array = NDArray[np.float64]

__all__ = ["schedule_ct"]


#: Time steps (s) inside which float64 holds the grid derivatives (they divide by step^4).
_STEP_RANGE = (1e-60, 1e60)


def _check_finite(
    peaks: dict[str, PeakStats],
    rms: dict[str, RmsStats],
    limits: Limits,
    wrench: ArrayLike | None,
    *,
    times_field: str,
    extreme: bool = False,
) -> None:
    """Raise when float64 overflowed, naming the input that did it; the result would carry NaN.

    The peaks, RMS and peak speeds are maxima and means over every sample, so a NaN or inf
    anywhere shows in them (no extra pass over the (N, 4) arrays). The original motion
    overflowing is the time scale's fault (a 1e-300 s cycle: ``times_field``), its torques the
    wrench's or the robot's; the scheduled ones alone overflowing are the critical points',
    unless the steps are ``extreme`` (outside ``_STEP_RANGE``: the time scale again).
    """

    def finite(name: str, which: str) -> bool:
        values = [getattr(peaks[name], which), getattr(rms[name], which)]
        if name == "acceleration":
            values.append(getattr(limits, which).peak_speed)
        return all(bool(np.isfinite(v).all()) for v in values)

    if not finite("acceleration", "original") or (
        extreme and not all(finite(name, "scheduled") for name in peaks)
    ):
        raise SchedulingError(
            f"{times_field}: the motor profiles overflow float64 at this time scale",
            field=times_field,
        )
    if "torque" in peaks and not finite("torque", "original"):
        field = "wrench" if wrench is not None else "robot"
        raise SchedulingError(f"{field}: the motor torques overflow float64", field=field)
    if not all(finite(name, "scheduled") for name in peaks):
        raise SchedulingError(
            "critical_points: the scheduled motor profiles overflow float64 "
            "(C_t varies too much); lower A_i or widen B_i",
            field="critical_points",
        )


def schedule_ct(
    trajectory: PoseTrajectory,
    *,
    critical_points: str | Sequence[CriticalPoint] = "auto",
    basis: Basis = "torque",
    params: PMCParameters | None = None,
    cycle_time: float | None = None,
    wrench: ArrayLike | None = None,
    gain: float | None = None,
) -> ScheduleResult:
    """Schedule with eq. 2's critical points, automatic or given (eq. 1-2).

    Parameters as :func:`pmc_core.scheduling.schedule`, but for ``critical_points``:
    ``"auto"`` (the rule of :mod:`pmc_core.scheduling.critical` on ``basis``) or a sequence of
    ``(t_i/T, A_i, B_i/T)``; the basis is checked by the caller.

    Returns
    -------
    ScheduleResult
        Every pose kept; the cycle time kept to :data:`CYCLE_TIME_RTOL`.
    """
    P = trajectory.params if params is None else params
    T = trajectory.duration if cycle_time is None else float(cycle_time)
    if not (np.isfinite(T) and T > 0):
        raise SchedulingError(f"cycle_time: must be > 0, got {cycle_time}", field="cycle_time")
    base = retimed_uniformly(trajectory, P, T)
    use_torque = basis == "torque"
    tau0 = None
    if use_torque:
        tau0 = motor_torques(base, params=P, wrench=wrench)  # base's limbs: its joints' too
    if isinstance(critical_points, str):
        if critical_points != "auto":
            raise SchedulingError(
                f"critical_points: expected 'auto' or a list of (t/T, A, B/T), "
                f"got {critical_points!r}",
                field="critical_points",
            )
        signal = tau0 if tau0 is not None else base.joints.psi_ddot
        if gain is None:
            gain = AUTO_GAIN_TORQUE if use_torque else AUTO_GAIN
        points = auto_critical_points(base.times, signal, gain=gain)
    else:
        points = check_points(critical_points)
    times_field = "times" if cycle_time is None else "cycle_time"
    # Grid derivatives divide by step^4: beyond these steps float64 breaks them, and a failure
    # of the scheduled grid is the time scale's fault, not the critical points'.
    step = T / (len(base.times) - 1)
    extreme = not _STEP_RANGE[0] < step < _STEP_RANGE[1]
    try:
        new_times, factor = scale_steps(base.times, T, points)
        moved = retime_motion(base, new_times, poses=use_torque)
    except SchedulingError as exc:
        if extreme and exc.field == "critical_points":
            raise SchedulingError(
                f"{times_field}: time steps of {step:.3g} s are beyond float64's range for "
                "the grid derivatives",
                field=times_field,
            ) from exc
        raise
    result = assemble_result(
        base,
        new_times,
        factor,
        points,
        T,
        basis,
        P,
        wrench,
        tau0,
        moved.joints,
        moved.velocities,
        moved.accelerations,
        trajectory=base.with_times(new_times, check=False),  # scale_steps checked the grid
        limbs=moved.limbs,
    )
    _check_finite(
        result.peaks, result.rms, result.limits, wrench,
        times_field=times_field, extreme=extreme,
    )  # fmt: skip
    return result
