"""Velocity scheduling by a time-step scaling function C_t (paper eq. 1-2, docs/model.md
section 6), and the shortest cycle time that keeps the motor limits.

- :mod:`.ct`: ``C_t`` of eq. 1-2, Table 1's points, the scheduled time grid;
- :mod:`.critical`: the automatic critical points (the peak/RMS rule);
- :mod:`.result`: :class:`ScheduleResult` with its peaks, RMS and limit checks;
- :mod:`.eq2`: scheduling with eq. 2's points; :mod:`.schedule`: :func:`schedule`;
- :mod:`.optimal`: the C_t that minimises the peak (a spline by the interior point of
  :mod:`.ipm` on the rows of :mod:`.lifted`, loaded on first use; eq. 2 by casadi/IPOPT in
  :mod:`.eq2_form`, which alone loads casadi);
- :mod:`.cycle_time`: the C_t methods of the minimum cycle time;
- :mod:`.setpoints`: :func:`resample`, fixed-period motor setpoints of a motion (loads
  scipy.interpolate on first use); :mod:`.axis_limits`: :func:`check_axis_limits`, per-axis
  velocity, acceleration, jerk and torque limits on setpoints or samples.
"""

from typing import Any

from ..defaults import AUTO_GAIN, AUTO_GAIN_TORQUE
from .critical import MERGE_GAP, auto_critical_points
from .ct import CYCLE_TIME_RTOL, TABLE1_POINTS, CriticalPoint, ct, ct_integral, scale_steps
from .eq2 import schedule_ct
from .result import BASES, Basis, ScheduleResult, assemble_result, retime_profiles
from .schedule import schedule

# the optimiser (and casadi for its eq. 2 form) or scipy.interpolate load with these, on first
# access
_LAZY = {
    "optimal_schedule": "optimal",
    "Setpoints": "setpoints",
    "resample": "setpoints",
    "AxisCheck": "axis_limits",
    "AxisExceedance": "axis_limits",
    "AxisLimits": "axis_limits",
    "MOTOR_NAMES": "axis_limits",
    "check_axis_limits": "axis_limits",
    "CycleTimeEntry": "minimum",
    "MinimumCycleTime": "minimum",
}


def __getattr__(name: str) -> Any:
    """The names of :data:`_LAZY`, imported on first access (they load casadi)."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(f".{module}", __name__), name)


__all__ = [
    "AUTO_GAIN",
    "AUTO_GAIN_TORQUE",
    "BASES",
    "MOTOR_NAMES",
    "CYCLE_TIME_RTOL",
    "MERGE_GAP",
    "TABLE1_POINTS",
    "AxisCheck",
    "AxisExceedance",
    "AxisLimits",
    "Basis",
    "CriticalPoint",
    "CycleTimeEntry",
    "MinimumCycleTime",
    "ScheduleResult",
    "Setpoints",
    "assemble_result",
    "auto_critical_points",
    "check_axis_limits",
    "ct",
    "ct_integral",
    "optimal_schedule",
    "resample",
    "retime_profiles",
    "scale_steps",
    "schedule",
    "schedule_ct",
]
