"""The outcome of a minimum-cycle-time search: one entry per method, with its status.

Light on purpose (numpy only): the TOPP-RA side and the service read these types without
loading casadi, which :mod:`pmc_core.scheduling.cycle_time` needs for its optimal method.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["CYCLE_TIME_MESSAGES", "CycleTimeEntry", "CycleTimeStatus", "MinimumCycleTime"]


class CycleTimeStatus(StrEnum):
    """How the minimum cycle time of one method came out (:attr:`CycleTimeEntry.status`)."""

    OK = "ok"
    INFEASIBLE = "infeasible"
    NOT_CONVERGED = "not_converged"
    FAILED = "failed"


#: What each :class:`CycleTimeStatus` means (the entry's ``message`` adds the particulars).
CYCLE_TIME_MESSAGES: dict[CycleTimeStatus, str] = {
    CycleTimeStatus.OK: "the shortest cycle time keeping the limits",
    CycleTimeStatus.INFEASIBLE: "no cycle time keeps the limits: a static load exceeds them",
    CycleTimeStatus.NOT_CONVERGED: "a feasible cycle time, not proven minimal (e.g. the "
    "iteration budget max_iterations ran out)",
    CycleTimeStatus.FAILED: "the method gave no usable cycle time",
}


@dataclass(frozen=True)
class CycleTimeEntry:
    """The minimum cycle time of one method.

    Attributes
    ----------
    status : CycleTimeStatus
        ``ok``, ``infeasible`` (no cycle time keeps the limits: the static load exceeds
        the torque limit), ``not_converged`` (the result is feasible but not proven minimal,
        e.g. the iteration budget ran out) or ``failed`` (:data:`CYCLE_TIME_MESSAGES`).
    cycle_time : float or None
        Shortest cycle time found (s).
    peak_torque, peak_speed : ndarray (4,) or None
        Per motor on the trajectory timed to ``cycle_time`` (N m, rad/s).
    binding : str or None
        ``"torque"``, ``"speed"`` or ``"torque+speed"``: which limit is reached.
    within_limits : bool or None
    message : str
    critical_points : list of (t/T, A, B/T) or None
        ``ct_auto``: the automatic points at the shortest cycle time.
    times : ndarray (N,) or None
        ``ct_optimal``: the grid of the shortest schedule (s).
    coefficients : list of float or None
        ``ct_optimal``: the spline coefficients of its C_t, scaled to average 1.
    iterations : int or None
        ``ct_optimal``: IPOPT's iterations.
    gridpoints : int or None
        ``toppra_time_optimal``: gridpoints used, summed over the segments.
    limit_exceedance : float or None
        ``toppra_time_optimal``: ``max(peak_dense / limit) - 1`` between the gridpoints.
    """

    status: CycleTimeStatus
    cycle_time: float | None = None
    peak_torque: Array | None = None
    peak_speed: Array | None = None
    binding: str | None = None
    within_limits: bool | None = None
    message: str = ""
    critical_points: list[list[float]] | None = None
    times: Array | None = None
    coefficients: list[float] | None = None
    iterations: int | None = None
    gridpoints: int | None = None
    limit_exceedance: float | None = None

    @property
    def frequency(self) -> float | None:
        """``1 / cycle_time`` (Hz)."""
        return None if not self.cycle_time else 1.0 / self.cycle_time


@dataclass(frozen=True)
class MinimumCycleTime:
    """Outcome of :func:`minimum_cycle_time`: ``methods`` keyed ``unscheduled``, ``ct_auto``,
    ``ct_optimal``, ``toppra_time_optimal``; the limits used (4,).

    The wall-clock times are kept apart from the answer's numbers (which do not depend on
    the machine's load): ``method_ms`` per method and ``compute_ms`` in total (ms).
    """

    methods: dict[str, CycleTimeEntry]
    torque_limit: Array
    velocity_limit: Array
    compute_ms: float
    method_ms: dict[str, float] = field(default_factory=dict)
