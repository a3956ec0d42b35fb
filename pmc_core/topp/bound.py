"""The lowest peak torque any re-timing of a path can have at a cycle time.

Two methods, which agree to the solvers' tolerances: ``"convex"`` (the default), one conic
program (:mod:`.convex`); ``"bisection"``, a root search over the common torque limit whose
TOPP-RA time-optimal duration is the cycle time (its cross-check).
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq
from toppra.constraint import DiscretizationType

from ..params import PMCParameters
from .convex import fastest_duration, solve_convex_bound
from .evaluate import toppra_entry
from .result import CompareStatus, MethodResult
from .solve import (
    FRICTION_MAX_ITERATIONS,
    FRICTION_RTOL,
    Deadline,
    Segment,
    Solution,
    solve_segments,
)

Array = NDArray[np.float64]

__all__ = ["BOUND_DURATION_RTOL", "BOUND_METHODS", "BoundMethod", "min_peak_bound"]


#: The bound's time-optimal duration matches the cycle time to this relative tolerance.
BOUND_DURATION_RTOL = 1e-7

BoundMethod = Literal["convex", "bisection"]
#: The methods of :func:`min_peak_bound`.
BOUND_METHODS: tuple[BoundMethod, ...] = ("convex", "bisection")


def min_peak_bound(
    segs: list[Segment],
    P: PMCParameters,
    wrench: Any,
    T: float,
    w_lim: Array,
    deadline: Deadline,
    t0: float,
    *,
    method: BoundMethod = "convex",
) -> MethodResult:
    """Smallest common peak torque of a re-timing of ``segs`` whose duration (segments summed)
    is ``T``, with its profile measured like every TOPP-RA entry.

    ``method="convex"``: one conic program (:func:`~pmc_core.topp.convex.solve_convex_bound`).
    ``method="bisection"``: the smallest common torque limit whose TOPP-RA time-optimal
    duration is ``T`` (:func:`_bisection`).
    """
    if method not in BOUND_METHODS:
        raise ValueError(f"method: expected one of {BOUND_METHODS}, got {method!r}")
    if method == "bisection":
        return _bisection(segs, P, wrench, T, w_lim, deadline, t0)
    d_min = fastest_duration(segs)  # the speed limits alone
    if d_min > T:
        return _unreachable(T, d_min, t0)
    interpolation = segs[0].torque.discretization_type == DiscretizationType.Interpolation
    res = solve_convex_bound(segs, P.b_motor, T, deadline, interpolation=interpolation)
    if isinstance(res, str):
        return MethodResult(
            status=CompareStatus.FAILED,
            compute_ms=1e3 * (time.perf_counter() - t0),
            message=f"the convex bound program was not solved: {res}",
        )
    return toppra_entry(
        segs,
        res.solutions,
        P,
        wrench,
        np.full(4, res.value),
        w_lim,
        t0,
        "lowest common peak torque at the cycle time, one convex program on the TOPP-RA grid "
        f"(speed limits kept, friction {res.friction.replace('_', ' ')}), the fastest "
        "profile at that peak",
        value=res.value,
        optimal_duration=float(T),
    )


def _bisection(
    segs: list[Segment],
    P: PMCParameters,
    wrench: Any,
    T: float,
    w_lim: Array,
    deadline: Deadline,
    t0: float,
) -> MethodResult:
    """Smallest common torque limit whose time-optimal duration (segments summed) is ``T``.

    Root of ``log(D(limit) / T)`` by Brent's method (bisection-safeguarded), ``D`` the sum of
    the segments' TOPP-RA time-optimal durations, monotone in the limit. The friction offset
    is frozen during one root search and updated from its solution until the bound moves
    less than :data:`~pmc_core.topp.solve.FRICTION_RTOL` (the outer fixed point).
    """
    static = max(float(np.abs(s.torque.c).max()) for s in segs)
    start: list[Array | None] = [None] * len(segs)
    last: list[list[Solution]] = []

    def duration(limit: float) -> float:
        for s in segs:
            s.torque.set_limit(np.full(4, limit))
        sols = solve_segments(
            segs, P.b_motor, deadline, "min_peak_bound", start=start, fixed_friction=True
        )
        if isinstance(sols, str):
            return np.inf
        last[:] = [sols]
        return float(sum(s.duration for s in sols))

    def f(limit: float) -> float:
        return float(np.log(min(duration(limit), 1e300) / T))

    d_min = duration(1e6 * max(static, 1.0))  # the speed limits alone
    if d_min > T:
        return _unreachable(T, d_min, t0)
    floor = static * (1.0 + 1e-9) + 1e-12
    lo, hi = floor, 2.0 * static + 1.0
    while f(hi) > 0:
        lo, hi = hi, 2.0 * hi
    value = prev = np.nan
    sols: list[Solution] = []
    for _ in range(FRICTION_MAX_ITERATIONS):
        try:
            value = brentq(f, lo, hi, xtol=1e-12, rtol=BOUND_DURATION_RTOL)
        except ValueError as exc:  # lost bracket (solver noise at a feasibility edge)
            return MethodResult(
                status=CompareStatus.FAILED,
                compute_ms=1e3 * (time.perf_counter() - t0),
                message=f"bound search lost its bracket [{lo:.6g}, {hi:.6g}] N m: {exc}",
            )
        duration(value)
        sols = last[0]
        if abs(value - prev) <= FRICTION_RTOL * value:
            break
        prev = value
        start[:] = [s.sd for s in sols]
        step = 4.0 * max(abs(value - lo), abs(hi - value)) if np.isnan(prev) else 0.0
        width = max(1e-6 * value, 4.0 * abs(value - prev), min(step, 0.02 * value))
        lo, hi = max(floor, value - width), value + width
        while f(lo) <= 0 and lo > floor:
            lo = max(floor, value - 4.0 * (value - lo))
        while f(hi) > 0:
            hi = value + 4.0 * (hi - value)
    lim = np.full(4, value)
    return toppra_entry(
        segs,
        sols,
        P,
        wrench,
        lim,
        w_lim,
        t0,
        "smallest common torque limit whose TOPP-RA time-optimal duration is the cycle time "
        "(speed limits kept)",
        value=float(value),
        optimal_duration=float(T),
    )


def _unreachable(T: float, d_min: float, t0: float) -> MethodResult:
    return MethodResult(
        status=CompareStatus.DURATION_UNREACHABLE,
        optimal_duration=d_min,
        message=f"cycle_time {T:.6g} s is shorter than {d_min:.6g} s, the fastest "
        "re-timing under the speed limits with unlimited torque",
        compute_ms=1e3 * (time.perf_counter() - t0),
    )
