"""The C_t that minimises the peak motor torque at a fixed cycle time .

The scheduled motion keeps every pose sample and changes only the time steps,
``dt'_k = C_k dt_k`` (docs/model.md section 6). Take the path parameter ``s`` to be the
*original* time ``t``. A re-timing ``t'(t)`` with ``s1 = dt'/dt``, ``s2 = d^2t'/dt^2`` at each
sample has ``s_dot = 1/s1`` and ``s_ddot = -s2/s1^3``, so the scheduled torque at sample ``k`` is

    tau_k = a_k (-s2_k / s1_k^3) + b_k / s1_k^2 + c_k + f_k / s1_k,

with ``a, b, c`` from **one** call of :func:`pmc_core.dynamics.path_coefficients` on the original
samples and ``f = b_motor psi_dot`` the viscous term (eq. 4, ``delta``). The time map's
derivatives ``s_n`` are the grid derivatives (:class:`pmc_core.differentiation.GridDerivative`)
of the scheduled grid ``t' = t_0 + cumsum(C dt)``, exactly as :func:`pmc_core.scheduling.schedule`
computes them, so ``s_n = D_n (C dt)`` with banded matrices ``D_n``: the torque is an explicit,
exactly differentiable function of the parameters of ``C``, and the optimum's torque is the
one :func:`~pmc_core.scheduling.schedule` itself would report for that grid. The motor jerk
follows the same way (:func:`pmc_core.scheduling.retime_profiles`).

Minimax in epigraph form::

    min Z   s.t.  (tau_km / tau_ref) in [-Z, Z]                  every sample k, motor m
                  |jerk_km / jerk_0| <= max_jerk_ratio          (optional)
                  sum_k C_k dt_k = T,   C_k >= ct_min > 0,   C_k <= ct_max (optional)

Two forms of ``C``:

``form="spline"`` (default)
    ``C = sum_j w_j B_j(t)``, a clamped cubic B-spline with ``knots`` coefficients on uniform
    knots over ``[0, T]`` (by default :data:`~pmc_core.defaults.OPTIMAL_KNOTS`, at most one
    knot span per :data:`~pmc_core.defaults.OPTIMAL_SAMPLES_PER_SPAN` steps). ``B_j >= 0``
    and ``sum_j B_j = 1``, so ``ct_min <= w_j <= ct_max`` bounds ``C`` everywhere (the
    convex-hull property) with simple bounds, and the cycle time is one linear equality.
    Solved by a primal-dual interior-point method on every sample and motor at once
    (:func:`~pmc_core.scheduling.ipm.solve_ipm`): each row depends on ``w`` through its
    sample's ``(s1, s2, s3)`` only, so a Newton step is one dense solve of the size of ``w``
    (:mod:`pmc_core.scheduling.lifted`). Start: the least-squares fit of the automatic C_t.
``form="eq2"``
    The paper's eq. 2 with ``bumps`` critical points ``(t_i/T, A_i, B_i/T)``, normalised on the
    grid as :func:`~pmc_core.scheduling.scale_steps` does; solved by IPOPT through casadi on an
    active set of the rows (:func:`~pmc_core.scheduling.minimax.solve_active`); start: the
    automatic points.

The result is a normal :class:`~pmc_core.scheduling.ScheduleResult` with ``status``:
``"optimal"`` (the solver converged), ``"improved"`` (stopped early, e.g. when the iteration
budget ``max_iterations`` ran out, at a feasible point better than the automatic schedule) or
``"not_improved"`` (the automatic schedule is returned, the message says why); ``optimizer``
holds the details (:class:`~pmc_core.scheduling.measures.OptimizerInfo`).

Deterministic: the solve stops on its tolerance or its iteration budget (Newton steps of the
interior point, IPOPT's ``max_iter`` for eq. 2), never on the wall clock, so the same input
gives bit-identical numbers on an idle and on a loaded machine.
A caller that needs a wall-clock limit aborts around the call (the service answers 504).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import (
    CT_MIN,
    DEFAULT_MAX_ITERATIONS,
    MAX_ITERATIONS_LIMIT,
    OPTIMAL_KNOTS,
    OPTIMAL_SAMPLES_PER_SPAN,
)
from ..errors import SchedulingError
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .ct import CriticalPoint
from .eq2 import schedule_ct
from .ipm import IpmProblem, solve_ipm
from .lifted import RowFamily, SplineRows, jerk_coefficients, torque_coefficients
from .measures import OptimizerInfo, ScheduleStatus
from .result import Basis, ScheduleResult
from .retime import retimed_uniformly, schedule_from_factors
from .splines import (
    IPOPT_SUCCESS,
    SPLINE_DEGREE,
    Solved,
    ipopt_outcome,
    retiming_coefficients,
    spline_basis,
    spline_fit,
)

Array = NDArray[np.float64]

__all__ = ["IMPROVEMENT_RTOL", "JERK_RTOL", "default_knots", "optimal_schedule"]


Form = Literal["spline", "eq2"]


#: The optimum must beat the automatic schedule's peak by this fraction to be kept.
IMPROVEMENT_RTOL = 1e-6
#: Tolerance on the jerk cap, checked on the full grid after the solve.
JERK_RTOL = 1e-4
#: ``s1 = dt'/dt >= S1_MIN_FRACTION * ct_min`` at every constrained sample: without it the
#: one-sided stencil at an end could fold (``s1 <= 0``), and such a C_t cannot be applied.
S1_MIN_FRACTION = 0.5


def _check_options(
    form: str,
    knots: int | None,
    bumps: int | None,
    max_jerk_ratio: float | None,
    ct_bounds: tuple[float | None, float | None],
    max_iterations: int,
) -> tuple[float, float]:
    if form not in ("spline", "eq2"):
        raise SchedulingError(f"form: expected 'spline' or 'eq2', got {form!r}", field="form")
    if knots is not None and (
        isinstance(knots, bool) or int(knots) != knots or not 4 <= knots <= 400
    ):
        raise SchedulingError(f"knots: expected an integer in [4, 400], got {knots}", field="knots")
    if bumps is not None and (
        isinstance(bumps, bool) or int(bumps) != bumps or not 1 <= bumps <= 20
    ):
        raise SchedulingError(f"bumps: expected an integer in [1, 20], got {bumps}", field="bumps")
    if max_jerk_ratio is not None and not (np.isfinite(max_jerk_ratio) and max_jerk_ratio > 0):
        raise SchedulingError(
            f"max_jerk_ratio: must be > 0, got {max_jerk_ratio}", field="max_jerk_ratio"
        )
    if (
        isinstance(max_iterations, bool)
        or int(max_iterations) != max_iterations
        or not 1 <= max_iterations <= MAX_ITERATIONS_LIMIT
    ):
        raise SchedulingError(
            f"max_iterations: expected an integer in [1, {MAX_ITERATIONS_LIMIT}], "
            f"got {max_iterations}",
            field="max_iterations",
        )
    lo = CT_MIN if ct_bounds[0] is None else float(ct_bounds[0])
    hi = np.inf if ct_bounds[1] is None else float(ct_bounds[1])
    if not (np.isfinite(lo) and lo > 0 and lo < hi):
        raise SchedulingError(
            f"ct_bounds: expected 0 < lower < upper, got {ct_bounds}", field="ct_bounds"
        )
    if not lo <= 1.0 <= hi:
        raise SchedulingError(
            f"ct_bounds: {ct_bounds} must contain 1 (C_t averages 1 over the cycle)",
            field="ct_bounds",
        )
    return lo, hi


def default_knots(samples: int) -> int:
    """Coefficients of the spline form on a grid of ``samples``: :data:`OPTIMAL_KNOTS`, fewer
    where a knot span would hold under :data:`OPTIMAL_SAMPLES_PER_SPAN` steps (the C_t then
    varies faster than the grid resolves), at least 4."""
    spans = (samples - 1) // OPTIMAL_SAMPLES_PER_SPAN
    return int(max(4, min(OPTIMAL_KNOTS, spans + SPLINE_DEGREE)))


def optimal_schedule(
    trajectory: PoseTrajectory,
    *,
    basis: Basis = "torque",
    params: PMCParameters | None = None,
    cycle_time: float | None = None,
    wrench: ArrayLike | None = None,
    gain: float | None = None,
    form: Form = "spline",
    knots: int | None = None,
    bumps: int | None = None,
    max_jerk_ratio: float | None = None,
    ct_bounds: tuple[float | None, float | None] = (None, None),
    max_iterations: int = DEFAULT_MAX_ITERATIONS,
) -> ScheduleResult:
    """The ``C_t`` that minimises the peak motor torque at the cycle time (module doc).

    Parameters
    ----------
    trajectory, basis, params, cycle_time, wrench, gain
        As :func:`pmc_core.scheduling.schedule`; ``basis`` is the minimised quantity (motor
        torque, or motor acceleration) and ``gain`` that of the automatic warm start.
    form : {"spline", "eq2"}
        The family of ``C_t`` (module doc).
    knots : int, optional
        Coefficients of the spline form, 4-400; default :func:`default_knots` of the grid
        (:data:`~pmc_core.defaults.OPTIMAL_KNOTS` on 1001 samples).
    bumps : int, optional
        Critical points of the eq. 2 form; default: as many as the automatic rule finds.
    max_jerk_ratio : float, optional
        Cap on the peak motor jerk (largest over the motors) relative to the unscheduled
        trajectory's, e.g. 2.0.
    ct_bounds : (lower, upper)
        Bounds on ``C_t`` (each ``None`` for the default :data:`CT_MIN` / none); must
        contain 1.
    max_iterations : int
        Iteration budget of the solve (Newton steps; IPOPT's ``max_iter`` for eq. 2), 1 to
        :data:`~pmc_core.defaults.MAX_ITERATIONS_LIMIT`; default
        :data:`~pmc_core.defaults.DEFAULT_MAX_ITERATIONS` (200). When it runs out the status
        is ``"improved"`` (a better C_t than the automatic one) or ``"not_improved"``; the
        wall clock never stops the solve.

    Returns
    -------
    ScheduleResult
        ``status`` ``"optimal"``, ``"improved"`` or ``"not_improved"`` (then the automatic
        schedule), ``optimizer`` with the solver's report.
    """
    lo, hi = _check_options(form, knots, bumps, max_jerk_ratio, ct_bounds, max_iterations)
    auto = schedule_ct(
        trajectory, critical_points="auto", basis=basis, params=params, cycle_time=cycle_time,
        wrench=wrench, gain=gain,
    )  # fmt: skip
    P = trajectory.params if params is None else params
    T = auto.cycle_time
    base = retimed_uniformly(trajectory, P, T)
    t = base.times
    J = base.joints
    y_auto = auto.torque_scheduled if basis == "torque" else auto.scheduled.psi_ddot
    assert y_auto is not None
    peak_auto = float(np.abs(y_auto).max())
    jerk0 = float(np.abs(J.psi_dddot).max())
    jerk_auto = float(np.abs(auto.scheduled.psi_dddot).max()) / jerk0 if jerk0 > 0 else 0.0
    y_orig = auto.torque_original if basis == "torque" else J.psi_ddot
    assert y_orig is not None
    ref = max(float(np.abs(y_orig).max()), 1e-12)
    cap = max_jerk_ratio if max_jerk_ratio is not None and jerk0 > 0 else None
    abcf = retiming_coefficients(base, P, wrench, basis)
    if form == "spline":
        k = default_knots(t.size) if knots is None else int(knots)
        solved = _solve_spline(t, T, k, lo, hi, auto.ct, abcf, ref, J, jerk0, cap,
                               int(max_iterations))  # fmt: skip
    else:
        from .eq2_form import solve_eq2  # casadi loads with it, for this form only

        solved = solve_eq2(t, T, auto.critical_points, bumps, lo, hi, ct_bounds, abcf, ref,
                           J, jerk0, cap, S1_MIN_FRACTION * lo, int(max_iterations))  # fmt: skip
    factor, points, ret, iterations, model_peak, solver, form_info = solved
    info = OptimizerInfo(
        form=form, solver=solver, return_status=ret, iterations=iterations,
        max_iterations=int(max_iterations), max_jerk_ratio=cap,
        ct_bounds=(lo, None if not np.isfinite(hi) else hi), model_peak=model_peak,
        auto_peak=peak_auto, auto_jerk_ratio=jerk_auto, basis=basis,
        **form_info,
    )  # fmt: skip
    cand, reason = _candidate(base, P, wrench, basis, T, factor, points, auto.torque_original)
    if cand is not None:
        y1 = cand.torque_scheduled if basis == "torque" else cand.scheduled.psi_ddot
        assert y1 is not None
        peak = float(np.abs(y1).max())
        jr = float(np.abs(cand.scheduled.psi_dddot).max()) / jerk0 if jerk0 > 0 else 0.0
        info = replace(info, peak=peak, jerk_ratio=jr)
        auto_breaks_cap = cap is not None and jerk_auto > cap * (1.0 + JERK_RTOL)
        if cap is not None and jr > cap * (1.0 + JERK_RTOL):
            reason = f"its peak jerk is {jr:.4g} x the unscheduled one, above max_jerk_ratio"
        elif ct_bounds != (None, None) and (
            factor.min() < lo * (1.0 - 1e-6) or factor.max() > hi * (1.0 + 1e-6)
        ):
            reason = "its C_t leaves ct_bounds"
        elif not (peak < peak_auto * (1.0 - IMPROVEMENT_RTOL) or auto_breaks_cap):
            reason = f"its peak {peak:.6g} does not beat the automatic {peak_auto:.6g}"
    if cand is not None and reason is None:
        status = ScheduleStatus.OPTIMAL if ret in IPOPT_SUCCESS else ScheduleStatus.IMPROVED
        outcome = ipopt_outcome(ret, iterations, int(max_iterations), SOLVER_NAMES[solver])
        msg = f"{outcome}: peak {info.peak:.6g} vs automatic {peak_auto:.6g}"
        return replace(cand, status=status, message=msg, optimizer=info)
    outcome = ipopt_outcome(ret, iterations, int(max_iterations), SOLVER_NAMES[solver])
    msg = f"{outcome}; the automatic schedule is kept: {reason}"
    if cap is not None and jerk_auto > cap * (1.0 + JERK_RTOL):
        msg += f" (the automatic schedule's peak jerk is {jerk_auto:.4g} x, above the cap)"
    return replace(auto, status=ScheduleStatus.NOT_IMPROVED, message=msg, optimizer=info)


#: The solvers' names in :class:`OptimizerInfo` and in the messages.
SOLVER_NAMES = {"ipm": "interior point", "ipopt": "IPOPT"}


def _solve_spline(
    t: Array,
    T: float,
    knots: int,
    lo: float,
    hi: float,
    auto_ct: Array,
    abcf: tuple[Array, ...],
    ref: float,
    J: Any,
    jerk0: float,
    cap: float | None,
    max_iterations: int,
) -> Solved:
    """The spline form on uniform breakpoints, by the interior point on every sample, from the
    least-squares fit of the automatic C_t: ``(factor, [], status, iterations, model peak,
    "ipm", the form's fields of OptimizerInfo)``."""
    dt = np.diff(t)
    Bm = spline_basis(t[:-1] - t[0], T, knots)
    w0 = np.clip(spline_fit(Bm, auto_ct), lo, hi)
    w0 = np.clip(w0 * (T / float(dt @ Bm @ w0)), lo, hi)
    torque = RowFamily(np.stack(abcf) / ref, torque_coefficients)
    jerk = None
    if cap is not None:
        jerk = RowFamily(np.stack((J.psi_dot, J.psi_ddot, J.psi_dddot)) / jerk0, jerk_coefficients)
    rows = SplineRows(t, Bm)
    if jerk is not None and cap is not None and cap >= 1.0:
        # a start far above the cap leaves the elastic V large and the solve stalls (from
        # the TOPP-RA bound's time map, jerk ~250 x: 300 steps); the unscheduled timing
        # (w = 1) has a jerk ratio of exactly 1
        if float(np.abs(jerk.value(jerk.coefficients(rows.u(w0), False))).max()) > cap:
            w0 = np.ones(knots)
    problem = IpmProblem(rows, torque, jerk, cap, S1_MIN_FRACTION * lo, lo, hi, T)
    res = solve_ipm(problem, w0, max_iterations)
    fields = {"coefficients": res.w.tolist(),
              "knots": np.linspace(0.0, 1.0, knots - SPLINE_DEGREE + 1).tolist(),
              "degree": SPLINE_DEGREE}  # fmt: skip
    return Bm @ res.w, [], res.status, res.iterations, res.peak * ref, "ipm", fields


def _candidate(
    base: PoseTrajectory,
    P: PMCParameters,
    wrench: ArrayLike | None,
    basis: Basis,
    T: float,
    factor: Array,
    points: list[CriticalPoint],
    tau0: Array | None,
) -> tuple[ScheduleResult | None, str | None]:
    """The optimiser's schedule, or ``None`` and why it cannot be one."""
    if not bool(np.isfinite(factor).all() and (factor > 0).all()):
        return None, "the optimiser returned a non-positive C_t"
    try:
        return schedule_from_factors(base, P, wrench, basis, T, factor, points, tau0), None
    except SchedulingError as exc:  # e.g. a C_t the grid cannot resolve: not the caller's
        return None, f"its C_t cannot be applied on this grid ({exc.message})"
