"""The shortest cycle time keeping the motor limits, four ways: the three C_t methods of
:mod:`pmc_core.scheduling.cycle_time` and TOPP-RA's time-optimal duration.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import (
    CYCLE_TIME_LIMIT,
    DEFAULT_COMPUTE_LIMIT,
    DEFAULT_DISCRETIZATION,
    DEFAULT_GRIDPOINTS,
    DEFAULT_KNOTS,
)
from ..errors import ParameterError, PmcError
from ..params import PMCParameters, limit_vector
from ..scheduling.minimum import CycleTimeEntry, CycleTimeStatus, MinimumCycleTime
from ..trajectory import PoseTrajectory
from .compare import check_options, time_optimal
from .solve import Deadline, build_segments

Array = NDArray[np.float64]

__all__ = ["minimum_cycle_time"]


def _toppra(
    trajectory: PoseTrajectory, P: PMCParameters, wrench: Any, tau_lim: Array, w_lim: Array,
    compute_limit: float,
) -> CycleTimeEntry:  # fmt: skip
    """TOPP-RA's time-optimal duration under the limits (one solve, no comparison around it)."""
    t0 = time.perf_counter()
    try:
        check_options(DEFAULT_GRIDPOINTS, compute_limit, wrench, DEFAULT_DISCRETIZATION)
        deadline = Deadline(float(compute_limit))
        _, segs = build_segments(
            trajectory, P, wrench, tau_lim, w_lim, gridpoints=DEFAULT_GRIDPOINTS,
            interpolation=DEFAULT_DISCRETIZATION == "interpolation",
        )  # fmt: skip
        m, _ = time_optimal(segs, P, wrench, tau_lim, w_lim, deadline)
    except PmcError as exc:
        return CycleTimeEntry(status=CycleTimeStatus.FAILED, message=str(exc),
                              compute_ms=1e3 * (time.perf_counter() - t0))  # fmt: skip
    return CycleTimeEntry(
        status=CycleTimeStatus(m.status), cycle_time=m.duration, peak_torque=m.peak_torque_dense,
        peak_speed=m.peak_speed, within_limits=m.within_limits, message=m.message,
        compute_ms=1e3 * (time.perf_counter() - t0),
        limit_exceedance=m.limit_exceedance, gridpoints=sum(len(s.grid) for s in segs),
    )  # fmt: skip


def minimum_cycle_time(
    trajectory: PoseTrajectory,
    *,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    torque_limit: ArrayLike | float | None = None,
    velocity_limit: ArrayLike | float | None = None,
    max_jerk_ratio: float | None = None,
    knots: int = DEFAULT_KNOTS,
    time_limit: float = CYCLE_TIME_LIMIT,
    toppra: bool = True,
    toppra_compute_limit: float = DEFAULT_COMPUTE_LIMIT,
) -> MinimumCycleTime:
    """Shortest cycle time keeping the motor torque and speed limits, four ways (module doc).

    Parameters
    ----------
    trajectory : PoseTrajectory
        The path (its poses; its timing is the unscheduled shape, scaled).
    params : PMCParameters, optional
        Robot; defaults to the trajectory's.
    wrench : array_like (6,), optional
        Constant external wrench ``[n; f]`` on the peppermill at C.
    torque_limit, velocity_limit : float or array_like (4,), optional
        Motor limits (N m, rad/s); defaults ``params.tau_max``, ``params.omega_max``.
    max_jerk_ratio : float, optional
        ``ct_optimal`` only: peak motor jerk at most this times the unscheduled trajectory's
        at the same cycle time.
    knots : int
        Spline coefficients of ``ct_optimal``.
    time_limit : float
        Compute budget of the ``ct_optimal`` solve (s).
    toppra : bool
        Include TOPP-RA's time-optimal duration.

    Returns
    -------
    MinimumCycleTime
    """
    t_start = time.perf_counter()
    if not isinstance(trajectory, PoseTrajectory):
        raise ParameterError("trajectory: expected a PoseTrajectory", field="trajectory")
    if max_jerk_ratio is not None and not (np.isfinite(max_jerk_ratio) and max_jerk_ratio > 0):
        raise ParameterError(f"max_jerk_ratio: must be > 0, got {max_jerk_ratio}",
                             field="max_jerk_ratio")  # fmt: skip
    if isinstance(knots, bool) or int(knots) != knots or not 4 <= knots <= 400:
        raise ParameterError(f"knots: expected an integer in [4, 400], got {knots}", field="knots")
    if not (np.isfinite(time_limit) and time_limit > 0):
        raise ParameterError(f"time_limit: must be > 0 s, got {time_limit}", field="time_limit")
    P = trajectory.params if params is None else params
    tau_lim = limit_vector(torque_limit, P.tau_max, "torque_limit")
    w_lim = limit_vector(velocity_limit, P.omega_max, "velocity_limit")
    from ..scheduling.cycle_time import ct_cycle_times  # defers casadi (IPOPT) to first use

    methods = ct_cycle_times(
        trajectory, P, wrench=wrench, tau_lim=tau_lim, w_lim=w_lim,
        max_jerk_ratio=max_jerk_ratio, knots=int(knots), time_limit=float(time_limit),
    )  # fmt: skip
    if toppra:
        methods["toppra_time_optimal"] = _toppra(
            trajectory, P, wrench, tau_lim, w_lim, toppra_compute_limit
        )
    return MinimumCycleTime(
        methods=methods, torque_limit=tau_lim, velocity_limit=w_lim,
        compute_ms=1e3 * (time.perf_counter() - t_start),
    )  # fmt: skip
