"""``schedule()``: the one entry point of velocity scheduling (paper eq. 1-2).

It dispatches on ``critical_points``: eq. 2's points, automatic or given
(:func:`pmc_core.scheduling.eq2.schedule_ct`), or the C_t that minimises the peak
(:func:`pmc_core.scheduling.optimal.optimal_schedule`, which starts from the automatic
schedule). Both return the same :class:`~pmc_core.scheduling.result.ScheduleResult`.
"""

from __future__ import annotations

from collections.abc import Sequence

from numpy.typing import ArrayLike

from ..defaults import DEFAULT_MAX_ITERATIONS
from ..errors import SchedulingError
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .ct import CriticalPoint
from .eq2 import schedule_ct
from .result import BASES, Basis, ScheduleResult

__all__ = ["schedule"]


def schedule(
    trajectory: PoseTrajectory,
    *,
    critical_points: str | Sequence[CriticalPoint] = "auto",
    basis: Basis = "torque",
    params: PMCParameters | None = None,
    cycle_time: float | None = None,
    wrench: ArrayLike | None = None,
    gain: float | None = None,
    max_jerk_ratio: float | None = None,
    max_iterations: int = DEFAULT_MAX_ITERATIONS,
) -> ScheduleResult:
    """Schedule the velocity along a trajectory with ``C_t`` (eq. 1-2).

    Parameters
    ----------
    trajectory : PoseTrajectory
        The path and its original timing.
    critical_points : "auto", "optimal" or sequence of (t_i/T, A_i, B_i/T)
        ``"auto"`` applies the rule of :mod:`pmc_core.scheduling.critical` on ``basis``;
        ``"optimal"`` minimises the peak of ``basis``
        (:func:`~pmc_core.scheduling.optimal.optimal_schedule`, default options).
    basis : {"torque", "acceleration"}
        Signal the automatic rule looks at. Torques use the 11-body dynamics.
    params : PMCParameters, optional
        Robot; defaults to the trajectory's.
    cycle_time : float, optional
        ``T`` (s); default ``trajectory.duration``. When it differs, the trajectory is first
        re-timed uniformly to ``T`` (that is the "original" of the result).
    wrench : array_like (6,) or (N, 6), optional
        External wrench ``[n; f]`` on the peppermill at C, for the torques.
    gain : float, optional
        Gain of the automatic rule; default :data:`~pmc_core.defaults.AUTO_GAIN_TORQUE` on
        torques, :data:`~pmc_core.defaults.AUTO_GAIN` on accelerations.
    max_jerk_ratio : float, optional
        ``"optimal"`` only: cap on the peak motor jerk relative to the unscheduled one.
    max_iterations : int
        ``"optimal"`` only: the solve's iteration budget (Newton steps, 1 to
        :data:`~pmc_core.defaults.MAX_ITERATIONS_LIMIT`, default
        :data:`~pmc_core.defaults.DEFAULT_MAX_ITERATIONS`); the solve never stops on the wall
        clock, so the result does not depend on the machine's load.

    Returns
    -------
    ScheduleResult
        Every pose kept; the cycle time kept to :data:`~pmc_core.scheduling.ct.CYCLE_TIME_RTOL`.

    Raises
    ------
    SchedulingError
        Naming the option (``basis``, ``critical_points``, ``cycle_time``, ...) at fault.
    """
    if basis not in BASES:
        raise SchedulingError(
            f"basis: expected 'torque' or 'acceleration', got {basis!r}", field="basis"
        )
    if isinstance(critical_points, str) and critical_points == "optimal":
        from .optimal import optimal_schedule  # defers the optimiser to the first use

        return optimal_schedule(
            trajectory, basis=basis, params=params, cycle_time=cycle_time, wrench=wrench,
            gain=gain, max_jerk_ratio=max_jerk_ratio, max_iterations=max_iterations,
        )  # fmt: skip
    if max_jerk_ratio is not None:
        raise SchedulingError(
            "max_jerk_ratio: applies only to critical_points='optimal'", field="max_jerk_ratio"
        )
    return schedule_ct(
        trajectory, critical_points=critical_points, basis=basis, params=params,
        cycle_time=cycle_time, wrench=wrench, gain=gain,
    )  # fmt: skip
