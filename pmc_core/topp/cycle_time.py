"""The shortest cycle time keeping the motor limits, four ways: the three C_t methods of
:mod:`pmc_core.scheduling.cycle_time` and TOPP-RA's time-optimal duration.

Every method stops on a count (bisection steps, IPOPT's ``max_iterations``, TOPP-RA's
friction fixed point), never on the wall clock: the same request gives the same numbers on
an idle and on a loaded machine. ``toppra_compute_limit`` is a wall-clock guard only: when it
is spent the call raises :class:`~pmc_core.topp.solve.ComputeLimitError` (the service's 504),
it never changes an entry.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import (
    CYCLE_TIME_MAX_ITERATIONS,
    DEFAULT_COMPUTE_LIMIT,
    DEFAULT_DISCRETIZATION,
    DEFAULT_GRIDPOINTS,
    DEFAULT_KNOTS,
    MAX_ITERATIONS_LIMIT,
)
from ..errors import ParameterError, PmcError
from ..params import PMCParameters, limit_vector
from ..scheduling.minimum import CycleTimeEntry, CycleTimeStatus, MinimumCycleTime
from ..trajectory import PoseTrajectory
from .compare import check_options, time_optimal
from .solve import ComputeLimitError, Deadline, build_segments

Array = NDArray[np.float64]

__all__ = ["minimum_cycle_time"]


def _toppra(
    trajectory: PoseTrajectory, P: PMCParameters, wrench: Any, tau_lim: Array, w_lim: Array,
    compute_limit: float,
) -> CycleTimeEntry:  # fmt: skip
    """TOPP-RA's time-optimal duration under the limits (one solve, no comparison around it);
    a spent ``compute_limit`` raises (:class:`ComputeLimitError`), it is not an entry."""
    try:
        check_options(DEFAULT_GRIDPOINTS, compute_limit, wrench, DEFAULT_DISCRETIZATION)
        deadline = Deadline(float(compute_limit))
        _, segs = build_segments(
            trajectory, P, wrench, tau_lim, w_lim, gridpoints=DEFAULT_GRIDPOINTS,
            interpolation=DEFAULT_DISCRETIZATION == "interpolation",
        )  # fmt: skip
        m, _ = time_optimal(segs, P, wrench, tau_lim, w_lim, deadline)
    except ComputeLimitError:
        raise  # the wall clock aborts (504); it must not turn into a load-dependent entry
    except PmcError as exc:
        return CycleTimeEntry(status=CycleTimeStatus.FAILED, message=str(exc))
    return CycleTimeEntry(
        status=CycleTimeStatus(m.status), cycle_time=m.duration, peak_torque=m.peak_torque_dense,
        peak_speed=m.peak_speed, within_limits=m.within_limits, message=m.message,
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
    max_iterations: int = CYCLE_TIME_MAX_ITERATIONS,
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
    max_iterations : int
        Iteration budget of the ``ct_optimal`` solve (IPOPT's ``max_iter``), 1 to
        :data:`~pmc_core.defaults.MAX_ITERATIONS_LIMIT`, default
        :data:`~pmc_core.defaults.CYCLE_TIME_MAX_ITERATIONS` (300); when it runs out the
        entry is ``not_converged``. The solve never stops on the wall clock.
    toppra : bool
        Include TOPP-RA's time-optimal duration.
    toppra_compute_limit : float
        Wall-clock guard of the TOPP-RA solve (s): spent, it raises, never changes an entry.

    Returns
    -------
    MinimumCycleTime
        The entries, and apart from them the compute time of each (``method_ms``).

    Raises
    ------
    ParameterError
        On an invalid limit or option, named.
    ComputeLimitError
        When ``toppra_compute_limit`` is spent.
    """
    t_start = time.perf_counter()
    if not isinstance(trajectory, PoseTrajectory):
        raise ParameterError("trajectory: expected a PoseTrajectory", field="trajectory")
    if max_jerk_ratio is not None and not (np.isfinite(max_jerk_ratio) and max_jerk_ratio > 0):
        raise ParameterError(f"max_jerk_ratio: must be > 0, got {max_jerk_ratio}",
                             field="max_jerk_ratio")  # fmt: skip
    if isinstance(knots, bool) or int(knots) != knots or not 4 <= knots <= 400:
        raise ParameterError(f"knots: expected an integer in [4, 400], got {knots}", field="knots")
    if (
        isinstance(max_iterations, bool)
        or int(max_iterations) != max_iterations
        or not 1 <= max_iterations <= MAX_ITERATIONS_LIMIT
    ):
        raise ParameterError(
            f"max_iterations: expected an integer in [1, {MAX_ITERATIONS_LIMIT}], "
            f"got {max_iterations}",
            field="max_iterations",
        )
    P = trajectory.params if params is None else params
    tau_lim = limit_vector(torque_limit, P.tau_max, "torque_limit")
    w_lim = limit_vector(velocity_limit, P.omega_max, "velocity_limit")
    from ..scheduling.cycle_time import ct_cycle_times  # defers casadi (IPOPT) to first use

    methods, method_ms = ct_cycle_times(
        trajectory, P, wrench=wrench, tau_lim=tau_lim, w_lim=w_lim,
        max_jerk_ratio=max_jerk_ratio, knots=int(knots), max_iterations=int(max_iterations),
    )  # fmt: skip
    if toppra:
        t0 = time.perf_counter()
        methods["toppra_time_optimal"] = _toppra(
            trajectory, P, wrench, tau_lim, w_lim, toppra_compute_limit
        )
        method_ms["toppra_time_optimal"] = 1e3 * (time.perf_counter() - t0)
    return MinimumCycleTime(
        methods=methods, torque_limit=tau_lim, velocity_limit=w_lim,
        compute_ms=1e3 * (time.perf_counter() - t_start), method_ms=method_ms,
    )  # fmt: skip
