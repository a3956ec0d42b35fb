"""The shortest cycle time at which a path keeps the motor torque and speed limits.

Four ways to time the same pose path, side by side:

``unscheduled``
    The trajectory scaled uniformly, ``t' = t / u``. With the path parameter ``s`` = the
    original time (see :mod:`pmc_core.scheduling.nlp`), ``s1 = 1/u`` and ``s2 = 0``, so
    ``tau(u) = b u^2 + f u + c`` per sample and motor and the speed is ``u psi_dot``: the
    largest ``u`` reached from rest (``u = 0``) before any torque or speed crosses its limit is
    the first positive root of those quadratics, in closed form. ``T_min = T_0 / u``.
``ct_auto``
    :func:`pmc_core.scheduling.schedule` with the automatic critical points at each trial
    cycle time (the points depend on it), bisected on ``T``: the smallest feasible ``T`` found
    from a feasible upper bracket (the peak is not guaranteed monotone in ``T``).
``ct_optimal``
    One NLP with the spline form of :mod:`pmc_core.scheduling.optimal` without the cycle-time
    equality: ``min T = sum_k C_k dt_k`` subject to ``|tau_km| <= tau_max_m``, ``|psi_dot_km / s1_k|
    <= omega_max_m`` (and optionally the jerk cap, relative to the unscheduled trajectory at
    the same ``T``), warm-started from the unscheduled minimum (which is feasible); it stops
    on its iteration budget (``max_iterations``, IPOPT's ``max_iter``), never on the clock:
    ``not_converged`` when the budget runs out at a feasible point.
``toppra_time_optimal``
    TOPP-RA's time-optimal duration under the same limits
    (:func:`pmc_core.topp.compare.time_optimal`, one solve): the physical limit of any re-timing.

Every entry is measured again on its own re-timed trajectory (peak torque and speed at every
sample) and says whether it keeps the limits. Every method stops on a count (bisection
steps, IPOPT iterations), so the entries are the same on an idle and on a loaded machine;
the compute time of each is reported apart from them (``method_ms``).
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse

from ..dynamics import inverse_dynamics
from ..params import PMCParameters, check_limits
from ..trajectory import PoseTrajectory
from .eq2 import schedule_ct
from .minimum import CycleTimeEntry, CycleTimeStatus
from .nlp import (
    IPOPT_SUCCESS,
    casadi_sparse,
    ipopt_outcome,
    motor_jerk_expr,
    motor_torque_expr,
    retiming_coefficients,
    spline_basis,
)
from .result import ScheduleResult
from .retime import retimed_uniformly, schedule_from_factors
from .timemap import TimeMap

Array = NDArray[np.float64]

__all__ = ["BISECTION_RTOL", "LIMIT_RTOL", "ct_cycle_times"]


#: Relative width at which the bisection of ``ct_auto`` stops.
BISECTION_RTOL = 1e-5
#: Relative slack on the limits when a result is checked (IPOPT's constraint tolerance).
LIMIT_RTOL = 1e-6


def _measure(
    tau: Array, speed: Array, tau_lim: Array, w_lim: Array
) -> tuple[Array, Array, str, bool]:
    pt, ps = np.abs(tau).max(axis=0), np.abs(speed).max(axis=0)
    v = check_limits(pt, ps, tau_lim, w_lim)
    rt, rs = v.torque_ratio, v.speed_ratio  # kept to LIMIT_RTOL: IPOPT's constraint tolerance
    near = max(rt, rs) * (1.0 - 1e-3)
    binding = "+".join(n for n, r in (("torque", rt), ("speed", rs)) if r >= near)
    ok = rt <= 1.0 + LIMIT_RTOL and rs <= 1.0 + LIMIT_RTOL
    return pt, ps, binding, ok


def _first_root(q2: Array, q1: Array, q0: Array) -> Array:
    """Smallest root ``u > 0`` of ``q2 u^2 + q1 u + q0`` (``inf`` if none), elementwise."""
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = q1 * q1 - 4.0 * q2 * q0
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        quad = np.abs(q2) > 1e-300
        r1 = np.where(quad, (-q1 - sq) / (2.0 * q2), np.where(q1 != 0, -q0 / q1, np.nan))
        r2 = np.where(quad, (-q1 + sq) / (2.0 * q2), np.nan)
    r = np.stack((r1, r2))
    r = np.where(np.isfinite(r) & (r > 0), r, np.inf)
    return r.min(axis=0)


def _unscheduled(
    base: PoseTrajectory, abcf: tuple[Array, ...], tau_lim: Array, w_lim: Array
) -> tuple[float, str]:
    """Largest uniform speed-up ``u`` from rest keeping the limits (module doc), or a reason."""
    _, b, c, f = abcf
    if (np.abs(c) > tau_lim).any():
        k, m = np.unravel_index(int(np.argmax(np.abs(c) / tau_lim)), c.shape)
        return 0.0, f"the static load {abs(c[k, m]):.4g} N m at sample {k} exceeds the limit"
    u_tau = min(
        float(_first_root(b, f, c - tau_lim).min()), float(_first_root(b, f, c + tau_lim).min())
    )
    w = np.abs(base.joints.psi_dot).max(axis=0)
    u_w = float(np.min(np.where(w > 0, w_lim / np.where(w > 0, w, 1.0), np.inf)))
    return min(u_tau, u_w), ""


def _entry_from(res: ScheduleResult, tau_lim: Array, w_lim: Array, **kw: Any) -> CycleTimeEntry:
    assert res.torque_scheduled is not None
    pt, ps, binding, ok = _measure(res.torque_scheduled, res.scheduled.psi_dot, tau_lim, w_lim)
    return CycleTimeEntry(
        cycle_time=res.cycle_time, peak_torque=pt, peak_speed=ps, binding=binding,
        within_limits=ok, **kw,
    )  # fmt: skip


def _auto(
    trajectory: PoseTrajectory, P: PMCParameters, wrench: Any, tau_lim: Array, w_lim: Array,
    t_hi: float,
) -> CycleTimeEntry:  # fmt: skip
    def run(T: float) -> tuple[bool, ScheduleResult]:
        res = schedule_ct(
            trajectory,
            critical_points="auto",
            basis="torque",
            params=P,
            cycle_time=T,
            wrench=wrench,
        )
        assert res.torque_scheduled is not None
        return _measure(res.torque_scheduled, res.scheduled.psi_dot, tau_lim, w_lim)[3], res

    hi = t_hi
    ok, best = run(hi)
    grow = 0
    while not ok and grow < 40:
        hi *= 1.1
        grow += 1
        ok, best = run(hi)
    if not ok:
        return CycleTimeEntry(status=CycleTimeStatus.FAILED, message="no feasible cycle time found")
    lo = 0.5 * hi
    while run(lo)[0] and lo > 1e-6:
        hi, lo = lo, 0.5 * lo
    ok, best = run(hi)
    evals = 0
    while hi - lo > BISECTION_RTOL * hi:
        mid = 0.5 * (lo + hi)
        ok, res = run(mid)
        evals += 1
        if ok:
            hi, best = mid, res
        else:
            lo = mid
    return _entry_from(
        best, tau_lim, w_lim, status=CycleTimeStatus.OK,
        message=f"bisection on T with the automatic critical points ({evals} schedules)",
        critical_points=[list(p) for p in best.critical_points],
    )  # fmt: skip


def _optimal(
    base: PoseTrajectory, P: PMCParameters, wrench: Any, abcf: tuple[Array, ...],
    tau_lim: Array, w_lim: Array, knots: int, max_jerk_ratio: float | None,
    max_iterations: int,
) -> CycleTimeEntry:  # fmt: skip
    a, b, c, f = abcf
    t = base.times
    T0 = base.duration
    dt = np.diff(t)
    n = t.shape[0]
    J = base.joints
    Bm = spline_basis(t[:-1] - t[0], T0, knots)
    Bh = sparse.csr_matrix(Bm * dt[:, None])
    w = ca.MX.sym("w", knots)
    s1, s2, s3 = (ca.mtimes(casadi_sparse(D @ Bh), w) for D in TimeMap(t).D)
    Tn = ca.mtimes(ca.DM(dt @ Bm).T, w) / T0  # the new cycle time / T0
    lim = ca.DM(np.broadcast_to(tau_lim, (n, 4)))
    y = motor_torque_expr(abcf, s1, s2, lim)
    # |psi_dot / s1| <= omega_max is linear: s1 >= max_m |psi_dot_m| / omega_max_m
    smin = (np.abs(J.psi_dot) / w_lim).max(axis=1)
    u0 = _unscheduled(base, abcf, tau_lim, w_lim)[0]
    # At an exact rest (psi_dot = 0: a motion in closed form, pmc_core.motions) no torque or
    # speed row involves s1, and the solve could take it through 0 (the grid then no longer
    # resolves the time map): bound it there as lbx bounds C_t. Sampled motions have no exact
    # zero (the grid derivative at a rest is ~1e-6 rad/s), so their problem is unchanged.
    smin = np.where(smin > 0.0, smin, 1e-3 / u0)
    g = [ca.vec(y**2), ca.DM(smin) / s1]
    ubg = [np.ones(4 * n), np.ones(n)]
    jerk0 = float(np.abs(J.psi_dddot).max())
    lbg_extra = 0
    if max_jerk_ratio is not None and jerk0 > 0:
        jk = motor_jerk_expr(J, jerk0, s1, s2, s3)
        # unscheduled at the same T: jerk0 / Tn^3, so |jk| Tn^3 <= ratio; Tn enters as its
        # own variable (one equality) so each row stays local in w (a sparse Jacobian)
        tv = ca.MX.sym("T")
        g.append(ca.vec((jk * tv**3) ** 2))
        ubg.append(np.full(4 * n, max_jerk_ratio**2))
        g.append(tv - Tn)
        lbg_extra = 1
    x0 = np.full(knots, 1.0 / u0)
    lbx, ubx = np.full(knots, 1e-3 / u0), np.full(knots, np.inf)
    lbg = np.full(sum(len(u) for u in ubg), -np.inf)
    if lbg_extra:
        w = ca.vertcat(w, tv)
        x0, lbx, ubx = np.r_[x0, 1.0 / u0], np.r_[lbx, 0.0], np.r_[ubx, np.inf]
        ubg.append(np.zeros(1))
        lbg = np.r_[lbg, 0.0]
    solver = ca.nlpsol(
        "min_cycle_time", "ipopt", {"x": w, "f": Tn, "g": ca.vertcat(*g)},
        {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.tol": 1e-9,
         "ipopt.acceptable_tol": 1e-6, "ipopt.max_iter": max_iterations},
    )  # fmt: skip
    sol = solver(
        x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=np.concatenate(ubg),
    )  # fmt: skip
    st = solver.stats()
    ret = str(st.get("return_status", "unknown"))
    iterations = int(st.get("iter_count", -1))
    ws = np.asarray(sol["x"]).ravel()[:knots]
    factor = Bm @ ws
    T_opt = float(factor @ dt)
    if not (np.isfinite(T_opt) and T_opt > 0 and (factor > 0).all()):
        return CycleTimeEntry(
            status=CycleTimeStatus.FAILED,
            message=f"{ipopt_outcome(ret, iterations, max_iterations)}: no usable solution",
        )
    res = schedule_from_factors(
        retimed_uniformly(base, P, T_opt), P, wrench, "torque", T_opt, factor, [],
        _tau_uniform(base, P, wrench, T_opt),
    )  # fmt: skip
    status = CycleTimeStatus.OK if ret in IPOPT_SUCCESS else CycleTimeStatus.NOT_CONVERGED
    entry = _entry_from(
        res, tau_lim, w_lim, status=status,
        message=f"{ipopt_outcome(ret, iterations, max_iterations)} (spline C_t, {knots} "
        "coefficients)",
        coefficients=(ws * (T0 / T_opt)).tolist(), iterations=iterations,
        times=res.times,
    )  # fmt: skip
    if not entry.within_limits:
        msg = entry.message + "; the result breaks a limit"
        entry = replace(entry, status=CycleTimeStatus.FAILED, message=msg)
    return entry


def _tau_uniform(base: PoseTrajectory, P: PMCParameters, wrench: Any, T: float) -> Array:
    u = base.duration / T
    return inverse_dynamics(
        base.poses, base.velocities * u, base.accelerations * u * u, P, wrench, check=False
    )


def ct_cycle_times(
    trajectory: PoseTrajectory,
    P: PMCParameters,
    *,
    wrench: ArrayLike | None,
    tau_lim: Array,
    w_lim: Array,
    max_jerk_ratio: float | None,
    knots: int,
    max_iterations: int,
) -> tuple[dict[str, CycleTimeEntry], dict[str, float]]:
    """The minimum cycle times of ``unscheduled``, ``ct_auto`` and ``ct_optimal`` (module doc),
    for limits and options already checked (:func:`pmc_core.topp.minimum_cycle_time`), and
    the compute time of each (ms), kept apart from the entries."""
    t0 = time.perf_counter()
    base = retimed_uniformly(trajectory, P, trajectory.duration)
    abcf = retiming_coefficients(base, P, wrench, "torque")
    methods: dict[str, CycleTimeEntry] = {}
    method_ms: dict[str, float] = {}

    u, why = _unscheduled(base, abcf, tau_lim, w_lim)
    if u <= 0:
        for name in ("unscheduled", "ct_auto", "ct_optimal"):
            methods[name] = CycleTimeEntry(status=CycleTimeStatus.INFEASIBLE, message=why)
    else:
        T_u = base.duration / u
        res = schedule_ct(
            trajectory, critical_points=[], basis="torque", params=P, cycle_time=T_u, wrench=wrench
        )
        methods["unscheduled"] = _entry_from(
            res, tau_lim, w_lim, status=CycleTimeStatus.OK,
            message="uniform time scaling, first crossing of a limit in closed form",
        )  # fmt: skip
        method_ms["unscheduled"] = 1e3 * (time.perf_counter() - t0)
        t0 = time.perf_counter()
        methods["ct_auto"] = _auto(trajectory, P, wrench, tau_lim, w_lim, T_u)
        method_ms["ct_auto"] = 1e3 * (time.perf_counter() - t0)
        t0 = time.perf_counter()
        methods["ct_optimal"] = _optimal(
            base, P, wrench, abcf, tau_lim, w_lim, int(knots), max_jerk_ratio,
            int(max_iterations),
        )  # fmt: skip
        method_ms["ct_optimal"] = 1e3 * (time.perf_counter() - t0)
    return methods, method_ms
