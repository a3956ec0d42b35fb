"""TOPP-RA on the same path and dynamics as C_t, side by side, with the bound on peak torque.

The comparison re-times one pose path four ways and measures each on the same footing:

* ``ct_auto`` / ``ct_given``: :func:`pmc_core.scheduling.schedule` (paper eq. 1-2);
* ``toppra_time_optimal``: TOPP-RA (Pham & Pham, IEEE T-RO 2018) under the motor torque and
  speed limits;
* ``toppra_fixed_duration``: TOPP-RA with a desired duration (``toppra.algorithm.TOPPRAsd``)
  at the cycle time;
* ``min_peak_bound``: the smallest common motor torque limit whose time-optimal duration is
  the cycle time, i.e. the lowest peak torque any re-timing of this path can have at ``T``
  (up to the grid discretisation, which relaxes the constraint between gridpoints).

How the problem is given to TOPP-RA
-----------------------------------
*Segments.* The cycle is split at its rest points (motor speed zero: both ends and every
interior speed minimum below :data:`~pmc_core.topp.path.REST_RTOL` of the peak, e.g. the
turnaround of the Adept cycle) and every segment is solved rest to rest (``sd = 0`` at both ends).

*Path.* In each segment the pose path ``x(s)`` is a quintic interpolating B-spline through the
trajectory's pose samples, with ``s`` in ``[0, 1]`` the normalised motor-space arc length
``int |psi_dot| dt`` (a parameter whose derivative never vanishes inside a segment, unlike the
original time at a rest). :class:`PosePath` has toppra's ``__call__(s, order)`` interface.

*Dynamics.* ``tau = a(s) sdd + b(s) sd^2 + c(s)`` with ``a, b, c`` from
:func:`pmc_core.dynamics.path_coefficients` in one vectorised call over the gridpoints, handed
to toppra by :class:`TorqueConstraint` (toppra's canonical linear form, ``F v <= g``). *Viscous
friction* ``b_motor psi'(s) sd`` is linear in ``sd`` and has no place in that form: it is added
to ``c(s)`` with ``sd`` of the previous solve, iterated to a fixed point
(:data:`~pmc_core.topp.solve.FRICTION_RTOL`; the first solve is without it) and it is included
in full in every dense torque. *Speed limits* ``|psi'(s)| sd <= omega`` become bounds on
``x = sd^2`` (:class:`SpeedConstraint`), ``psi'(s) = J(x(s)) x'(s)`` with the analytic Jacobian.

*Evaluation.* TOPP-RA's output has a constant ``sdd`` per grid interval (toppra's
``ParametrizeConstAccel``); every TOPP-RA entry is evaluated on it at
:data:`~pmc_core.topp.evaluate.DENSE_PER_INTERVAL` instants per interval with the full inverse
dynamics (friction included): ``peak_torque_dense``, against ``peak_torque_grid`` at the
gridpoints. C_t entries are evaluated at every sample of the scheduled trajectory (a smooth
re-timing). Motor jerk of a TOPP-RA output is impulsive at the gridpoints (``sdd`` jumps); its
``peak_jerk`` is the difference quotient of the motor acceleration between consecutive dense
instants, so it grows as the sampling is refined.

Failures are results: ``status`` is ``"ok"``, ``"infeasible"`` (a limit below the static
load), ``"duration_unreachable"`` (with ``optimal_duration``) or ``"failed"`` (with toppra's
return code). Only a spent compute budget raises (:class:`ComputeLimitError`).

*Determinism.* Every method stops on a count: the friction fixed point on
:data:`~pmc_core.topp.solve.FRICTION_MAX_ITERATIONS`, the optimal C_t on ``max_iterations``,
the bound's root search on its tolerance. The wall clock (``compute_limit``) only aborts, so
an answered comparison has the same numbers on an idle and on a loaded machine; the compute
time of each method is kept apart from them, in :attr:`ToppraComparison.method_ms`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..deadline import Deadline, deadline_scope
from ..defaults import (
    DEFAULT_COMPUTE_LIMIT,
    DEFAULT_DISCRETIZATION,
    DEFAULT_GRIDPOINTS,
    DEFAULT_MAX_ITERATIONS,
    MAX_GRIDPOINTS,
    MIN_SEGMENT_INTERVALS,
)
from ..dynamics.inverse import inverse_dynamics
from ..errors import ParameterError
from ..params import PMCParameters, check_limits, limit_vector
from ..scheduling.ct import CriticalPoint
from ..scheduling.result import Basis
from ..scheduling.schedule import schedule
from ..trajectory import PoseTrajectory
from .bound import min_peak_bound
from .evaluate import toppra_entry
from .result import CompareStatus, MethodResult, Profile, ToppraComparison
from .solve import Segment, Solution, build_segments, solve_segments, static_check

Array = NDArray[np.float64]


__all__ = ["FRICTION_NOTE", "compare_toppra", "check_options", "time_optimal"]


FRICTION_NOTE = (
    "Viscous friction b_motor*psi_dot is linear in sd and cannot enter TOPP-RA's "
    "a*sdd + b*sd^2 + c form: it is added to c(s) as b_motor*psi'(s)*sd(s) with sd of the "
    "previous solve, iterated to a fixed point (the first solve without it); every dense "
    "torque includes it in full."
)


def _ct_entry(
    trajectory: PoseTrajectory,
    points: str | Sequence[CriticalPoint],
    P: PMCParameters,
    T: float,
    torque_limit: Array,
    speed_limit: Array,
    kw: dict[str, Any],
) -> MethodResult:
    options = {} if kw["gain"] is None else {"gain": kw["gain"]}
    if isinstance(points, str) and points == "optimal":
        options["max_jerk_ratio"] = kw.get("max_jerk_ratio")
        options["max_iterations"] = kw["max_iterations"]
    res = schedule(
        trajectory,
        critical_points=points,
        basis=kw["basis"],
        params=P,
        cycle_time=T,
        wrench=kw["wrench"],
        **options,
    )
    tau = res.torque_scheduled
    if tau is None:  # the acceleration basis computes no torques
        tr = res.trajectory
        tau = inverse_dynamics(
            tr.poses, tr.velocities, tr.accelerations, P, kw["wrench"], check=False
        )
    dense = np.abs(tau).max(axis=0)
    speed = np.abs(res.scheduled.psi_dot).max(axis=0)
    verdict = check_limits(dense, speed, torque_limit, speed_limit)
    return MethodResult(
        status=CompareStatus.OK,
        message=(
            f"optimal C_t ({res.status}: {res.message}), "
            if points == "optimal"
            else f"C_t with {len(res.critical_points)} critical points, "
        )
        + "evaluated at "
        "every sample of the scheduled trajectory",
        duration=float(res.times[-1] - res.times[0]),
        peak_torque_dense=dense,
        peak_speed=speed,
        peak_jerk=np.abs(res.scheduled.psi_dddot).max(axis=0),
        limit_exceedance=verdict.torque_exceedance,
        within_limits=verdict.within,
        critical_points=[list(p) for p in res.critical_points],
        profile=Profile(res.times - res.times[0], tau),
    )


def compare_toppra(
    trajectory: PoseTrajectory,
    *,
    critical_points: str | Sequence[CriticalPoint] = "auto",
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    cycle_time: float | None = None,
    torque_limit: ArrayLike | float | None = None,
    velocity_limit: ArrayLike | float | None = None,
    gridpoints: int = DEFAULT_GRIDPOINTS,
    compute_limit: float = DEFAULT_COMPUTE_LIMIT,
    discretization: str = DEFAULT_DISCRETIZATION,
    basis: Basis = "torque",
    gain: float | None = None,
    max_jerk_ratio: float | None = None,
    max_iterations: int = DEFAULT_MAX_ITERATIONS,
    started: float | None = None,
) -> ToppraComparison:
    """Re-time one path by C_t and by TOPP-RA and bound the peak torque (module docstring).

    Parameters
    ----------
    trajectory : PoseTrajectory
        The path (its poses) and its original timing; it must start and end at rest.
    critical_points : "auto", "optimal" or sequence of (t_i/T, A_i, B_i/T)
        For ``ct_given``, or ``"optimal"`` for ``ct_optimal``
        (:mod:`pmc_core.scheduling.optimal`, with ``max_jerk_ratio``); ``ct_auto`` is always
        computed.
    params : PMCParameters, optional
        Robot; defaults to the trajectory's.
    wrench : array_like (6,), optional
        Constant external wrench ``[n; f]`` on the peppermill at C (N m, N).
    cycle_time : float, optional
        ``T`` (s); default ``trajectory.duration``.
    torque_limit, velocity_limit : float or array_like (4,), optional
        Motor limits (N m, rad/s); defaults ``params.tau_max``, ``params.omega_max``.
    gridpoints : int
        TOPP-RA gridpoints over the cycle (default :data:`DEFAULT_GRIDPOINTS`), shared among
        the segments in proportion to their motor-space path length.
    compute_limit : float
        Wall-clock budget (s); exceeding it raises :class:`ComputeLimitError`. It never
        changes a number: every method stops on a count (module doc, *Determinism*). It is
        checked inside every TOPP-RA pass, every conic solve and the dense evaluations
        (:func:`~pmc_core.deadline.current_deadline`), so the call stops within milliseconds
        of it.
    discretization : {"collocation", "interpolation"}
        toppra's scheme: constraints at the start of each grid interval (collocation, the
        default: a relaxation, so the bound is a lower bound of the grid's) or at both ends
        (interpolation: far smaller dense excess, about the same cost).
    basis, gain : as :func:`pmc_core.scheduling.schedule`, for the C_t entries (``gain=None``:
        schedule's default).
    max_jerk_ratio, max_iterations : as :func:`pmc_core.scheduling.schedule`, for
        ``ct_optimal`` only (its jerk cap, and its iteration budget, default
        :data:`~pmc_core.defaults.DEFAULT_MAX_ITERATIONS`).
    started : float, optional
        When the budget began (:func:`time.perf_counter`), e.g. when a request arrived;
        default: now.

    Returns
    -------
    ToppraComparison
        With the compute time of each method apart from the numbers (``method_ms``).

    Raises
    ------
    ParameterError
        On invalid limits, grid, budget or a time-varying wrench.
    ComputeLimitError
        When the budget is spent.
    """
    t_start = time.perf_counter()
    if not isinstance(trajectory, PoseTrajectory):
        raise ParameterError("trajectory: expected a PoseTrajectory", field="trajectory")
    P = trajectory.params if params is None else params
    T = trajectory.duration if cycle_time is None else float(cycle_time)
    if not (np.isfinite(T) and T > 0):
        raise ParameterError(f"cycle_time: must be > 0, got {cycle_time}", field="cycle_time")
    check_options(gridpoints, compute_limit, wrench, discretization)
    tau_lim = limit_vector(torque_limit, P.tau_max, "torque_limit")
    w_lim = limit_vector(velocity_limit, P.omega_max, "velocity_limit")
    if isinstance(critical_points, str) and critical_points not in ("auto", "optimal"):
        raise ParameterError(
            f"critical_points: expected 'auto' or a list of (t/T, A, B/T), got {critical_points!r}",
            field="critical_points",
        )
    deadline = Deadline(float(compute_limit), started=started)
    deadline.check("the start")
    with deadline_scope(deadline):
        return _compare(
            trajectory, critical_points, P, T, tau_lim, w_lim, deadline, t_start,
            {"basis": basis, "gain": gain, "wrench": wrench, "max_jerk_ratio": max_jerk_ratio,
             "max_iterations": max_iterations},
            gridpoints=gridpoints, discretization=discretization,
        )  # fmt: skip


def _compare(
    trajectory: PoseTrajectory,
    critical_points: str | Sequence[CriticalPoint],
    P: PMCParameters,
    T: float,
    tau_lim: Array,
    w_lim: Array,
    deadline: Deadline,
    t_start: float,
    ct_kw: dict[str, Any],
    *,
    gridpoints: int,
    discretization: str,
) -> ToppraComparison:
    """:func:`compare_toppra` once its arguments are checked, inside its deadline's scope."""
    wrench = ct_kw["wrench"]
    methods: dict[str, MethodResult] = {}
    method_ms: dict[str, float] = {}
    t0 = time.perf_counter()
    methods["ct_auto"] = _ct_entry(trajectory, "auto", P, T, tau_lim, w_lim, ct_kw)
    method_ms["ct_auto"] = 1e3 * (time.perf_counter() - t0)
    if not isinstance(critical_points, str) or critical_points == "optimal":
        deadline.check("C_t schedules")
        name = "ct_optimal" if isinstance(critical_points, str) else "ct_given"
        t0 = time.perf_counter()
        methods[name] = _ct_entry(trajectory, critical_points, P, T, tau_lim, w_lim, ct_kw)
        method_ms[name] = 1e3 * (time.perf_counter() - t0)
    deadline.check("C_t schedules")

    t0 = time.perf_counter()
    ranges, segs = build_segments(
        trajectory, P, wrench, tau_lim, w_lim, gridpoints=gridpoints,
        interpolation=discretization == "interpolation",
    )  # fmt: skip
    deadline.check("path coefficients")
    methods["toppra_time_optimal"], opt = time_optimal(segs, P, wrench, tau_lim, w_lim, deadline)
    method_ms["toppra_time_optimal"] = 1e3 * (time.perf_counter() - t0)  # with the segments
    t0 = time.perf_counter()
    methods["toppra_fixed_duration"] = _fixed_duration(
        segs, opt, methods["toppra_time_optimal"], P, wrench, tau_lim, w_lim, T, deadline
    )
    method_ms["toppra_fixed_duration"] = 1e3 * (time.perf_counter() - t0)
    t0 = time.perf_counter()
    methods["min_peak_bound"] = min_peak_bound(segs, P, wrench, T, w_lim, deadline, t0)
    method_ms["min_peak_bound"] = 1e3 * (time.perf_counter() - t0)
    for seg in segs:
        seg.torque.set_limit(tau_lim)

    bound = methods["min_peak_bound"]
    ct_peak = methods["ct_auto"].peak_torque_dense
    ratio = (
        float(ct_peak.max()) / bound.value
        if bound.status == CompareStatus.OK and bound.value and ct_peak is not None
        else None
    )
    return ToppraComparison(
        methods=methods,
        cycle_time=T,
        torque_limit=tau_lim,
        velocity_limit=w_lim,
        gridpoints=sum(len(s.grid) for s in segs),
        segments=ranges,
        ct_auto_over_bound=ratio,
        friction=FRICTION_NOTE,
        discretization=discretization,
        compute_ms=1e3 * (time.perf_counter() - t_start),
        method_ms=method_ms,
    )


def check_options(
    gridpoints: int, compute_limit: float, wrench: ArrayLike | None, discretization: str
) -> None:
    """The TOPP-RA options of :func:`compare_toppra`, each checked with a message naming it."""
    if (
        isinstance(gridpoints, bool)
        or int(gridpoints) != gridpoints
        or not (2 * MIN_SEGMENT_INTERVALS <= gridpoints <= MAX_GRIDPOINTS)
    ):
        raise ParameterError(
            f"gridpoints: expected an integer in [{2 * MIN_SEGMENT_INTERVALS}, "
            f"{MAX_GRIDPOINTS}], got {gridpoints}",
            field="gridpoints",
        )
    if not (np.isfinite(compute_limit) and compute_limit > 0):
        raise ParameterError(
            f"compute_limit: must be > 0 s, got {compute_limit}", field="compute_limit"
        )
    if wrench is not None and np.asarray(wrench, dtype=float).shape != (6,):
        raise ParameterError(
            "wrench: the TOPP-RA comparison takes a constant wrench of shape (6,) (a re-timed "
            f"path has no fixed time to attach a time-varying one to), got shape "
            f"{np.asarray(wrench).shape}",
            field="wrench",
        )
    if discretization not in ("collocation", "interpolation"):
        raise ParameterError(
            f"discretization: expected 'collocation' or 'interpolation', got {discretization!r}",
            field="discretization",
        )


def time_optimal(
    segs: list[Segment],
    P: PMCParameters,
    wrench: Any,
    tau_lim: Array,
    w_lim: Array,
    deadline: Deadline,
) -> tuple[MethodResult, list[Solution] | str | None]:
    """TOPP-RA's time-optimal re-timing under the limits, and its solutions (a message when
    a segment failed, ``None`` when a static load makes the path infeasible)."""
    static = static_check(segs, tau_lim)
    if static is not None:
        return MethodResult(status=CompareStatus.INFEASIBLE, message=static), None
    opt = solve_segments(segs, P.b_motor, deadline, "toppra_time_optimal")
    entry = toppra_entry(
        segs, opt, P, wrench, tau_lim, w_lim, None,
        "time-optimal under the torque and speed limits",
        optimal_duration=None if isinstance(opt, str) else float(sum(s.duration for s in opt)),
    )  # fmt: skip
    return entry, opt


def _fixed_duration(
    segs: list[Segment],
    opt: list[Solution] | str | None,
    fastest: MethodResult,
    P: PMCParameters,
    wrench: Any,
    tau_lim: Array,
    w_lim: Array,
    T: float,
    deadline: Deadline,
) -> MethodResult:
    """TOPP-RA at the cycle time (``TOPPRAsd``), ``T`` shared among the segments in
    proportion to their time-optimal durations."""
    if opt is None:
        return MethodResult(status=CompareStatus.INFEASIBLE, message=fastest.message)
    if isinstance(opt, str):
        return MethodResult(
            status=CompareStatus.FAILED, message=f"time-optimal solve failed: {opt}"
        )
    d_opt = float(sum(s.duration for s in opt))
    if d_opt > T:
        return MethodResult(
            status=CompareStatus.DURATION_UNREACHABLE,
            optimal_duration=d_opt,
            message=f"cycle_time {T:.6g} s is shorter than the time-optimal duration "
            f"{d_opt:.6g} s under these limits",
        )
    desired = [T * s.duration / d_opt for s in opt]
    start = [s.sd * (s.duration / d) for s, d in zip(opt, desired, strict=True)]
    fixed = solve_segments(
        segs, P.b_motor, deadline, "toppra_fixed_duration", desired=desired, start=start
    )
    return toppra_entry(
        segs, fixed, P, wrench, tau_lim, w_lim, None,
        "TOPPRAsd at the cycle time, shared among segments in proportion to their "
        "time-optimal durations",
        optimal_duration=d_opt,
    )  # fmt: skip
