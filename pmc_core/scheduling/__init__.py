"""Velocity scheduling by a time-step scaling function C_t (paper eq. 1-2, docs/model.md
section 6), and the shortest cycle time that keeps the motor limits.

- :mod:`.ct`: ``C_t`` of eq. 1-2, Table 1's points, the scheduled time grid;
- :mod:`.critical`: the automatic critical points (the peak/RMS rule);
- :mod:`.result`: :class:`ScheduleResult` with its peaks, RMS and limit checks;
- :mod:`.eq2`: scheduling with eq. 2's points; :mod:`.schedule`: :func:`schedule`;
- :mod:`.optimal`: the C_t that minimises the peak (casadi/IPOPT, loaded on first use);
- :mod:`.cycle_time`: the C_t methods of the minimum cycle time.
"""

from typing import Any

from ..defaults import AUTO_GAIN, AUTO_GAIN_TORQUE
from .critical import MERGE_GAP, auto_critical_points
from .ct import CYCLE_TIME_RTOL, TABLE1_POINTS, CriticalPoint, ct, ct_integral, scale_steps
from .eq2 import schedule_ct
from .result import BASES, Basis, ScheduleResult, assemble_result, retime_profiles
from .schedule import schedule

# casadi (IPOPT) loads with these, on first access
_LAZY = {
    "optimal_schedule": "optimal",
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
    "CYCLE_TIME_RTOL",
    "MERGE_GAP",
    "TABLE1_POINTS",
    "Basis",
    "CriticalPoint",
    "CycleTimeEntry",
    "MinimumCycleTime",
    "ScheduleResult",
    "assemble_result",
    "auto_critical_points",
    "ct",
    "ct_integral",
    "optimal_schedule",
    "retime_profiles",
    "scale_steps",
    "schedule",
    "schedule_ct",
]
