"""TOPP-RA solves of rest-to-rest segments, with the viscous-friction fixed point and a compute
budget.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import toppra.algorithm as talgo
import toppra.algorithm.reachabilitybased.desired_duration_algorithm as _toppra_sd
from numpy.typing import ArrayLike, NDArray
from toppra.exceptions import ToppraError

from ..deadline import ComputeLimitError, Deadline, check_deadline, current_deadline
from ..defaults import MIN_SEGMENT_INTERVALS
from ..dynamics.path import path_coefficients
from ..kinematics import jacobian
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .constraints import SpeedConstraint, TorqueConstraint
from .path import PosePath, rest_segments, segment_path

Array = NDArray[np.float64]

__all__ = [
    "FRICTION_RTOL",
    "FRICTION_MAX_ITERATIONS",
    "FIXED_DURATION_RTOL",
    "CHECK_EVERY_STAGES",
    "CheckedSolver",
    "ComputeLimitError",
    "Deadline",
    "Segment",
    "Solution",
    "solve_segment",
    "toppra_duration",
    "static_check",
    "solve_segments",
    "build_segments",
]


#: The viscous-friction fixed point stops when ``sd`` changes less than this (relative) ...
FRICTION_RTOL = 1e-7
#: ... or after this many solves.
FRICTION_MAX_ITERATIONS = 12
#: ``TOPPRAsd`` duration tolerance, relative to the segment's desired duration.
FIXED_DURATION_RTOL = 1e-8


def toppra_duration(xs: Array, deltas: Array) -> float:
    """toppra's ``_compute_duration`` (the duration of ``x = sd^2`` on intervals ``deltas``),
    vectorised and bit for bit the same: its loop sums left to right from 0, as ``cumsum``
    does, term by term the same operations. ``TOPPRAsd`` calls it ~30 times per solve in a
    bisection with no stage solve between (a Python loop: 3 ms at 2000 gridpoints, 85 ms
    that no deadline check could interrupt); now it is 30 us, and it checks the deadline.
    """
    check_deadline("a TOPP-RA duration search")
    sds = np.sqrt(xs)
    return float(np.cumsum(2 * deltas / (sds[1:] + sds[:-1] + 1e-9))[-1])


# toppra's own is a Python loop over the gridpoints (see toppra_duration)
_toppra_sd._compute_duration = toppra_duration


@dataclass
class Segment:
    """One rest-to-rest segment: path, grid, coefficients and constraints."""

    path: PosePath
    length: float
    grid: Array
    X: Array
    X1: Array
    X2: Array
    dpsi: Array
    torque: TorqueConstraint
    speed: SpeedConstraint

    def friction_from(self, sd: Array | None, b_motor: float) -> None:
        """Set the friction offset ``b psi'(s) sd(s)`` (zero for ``sd=None``)."""
        if sd is None:
            self.torque.c_extra = np.zeros_like(self.torque.c)
        else:
            self.torque.c_extra = b_motor * self.dpsi * sd[:, None]

    def instance(self, fixed: bool) -> Any:
        """A toppra instance of the segment; with a :func:`current_deadline`, its stage
        solves check it (:class:`CheckedSolver`)."""
        cls = talgo.TOPPRAsd if fixed else talgo.TOPPRA
        inst = cls(
            [self.torque, self.speed],
            self.path,
            gridpoints=self.grid,
            solver_wrapper="seidel",
            parametrizer="ParametrizeConstAccel",
        )
        deadline = current_deadline()
        if deadline is not None:
            inst.solver_wrapper = CheckedSolver(inst.solver_wrapper, deadline)
        return inst


#: Stage solves of one TOPP-RA pass between two checks of the deadline (~0.1-1 ms of work:
#: one pass over 2000 gridpoints is ~4000 stage solves and takes ~0.1 s).
CHECK_EVERY_STAGES = 128


class CheckedSolver:
    """toppra's solver wrapper, checking a :class:`Deadline` every
    :data:`CHECK_EVERY_STAGES` stage solves: a pass over thousands of gridpoints (a Python
    loop inside toppra, each step a solve of its Cython solver) stops within a millisecond
    of the budget instead of at the end of the pass. Everything else is delegated."""

    def __init__(self, inner: Any, deadline: Deadline):
        self._inner = inner
        self._deadline = deadline
        self._solves = 0

    def solve_stagewise_optim(self, *args: Any) -> Any:
        self._solves += 1
        if self._solves % CHECK_EVERY_STAGES == 0:
            self._deadline.check("a TOPP-RA pass")
        return self._inner.solve_stagewise_optim(*args)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


@dataclass
class Solution:
    sd: Array
    u: Array
    duration: float


def _duration(grid: Array, sd: Array) -> float:
    return float(np.sum(2.0 * np.diff(grid) / (sd[1:] + sd[:-1])))


def solve_segment(seg: Segment, desired: float | None = None) -> Solution | str:
    """One TOPP-RA solve, rest to rest; a failure comes back as toppra's return code."""
    try:
        inst = seg.instance(desired is not None)
        if desired is not None:
            inst.set_desired_duration(desired)
            _, sd, _ = inst.compute_parameterization(0.0, 0.0, atol=FIXED_DURATION_RTOL * desired)
        else:
            _, sd, _ = inst.compute_parameterization(0.0, 0.0)
    except (ToppraError, ValueError, ArithmeticError, AssertionError) as exc:
        return f"toppra raised {type(exc).__name__}: {exc}"
    code = inst.problem_data.return_code
    if code != talgo.ParameterizationReturnCode.Ok or sd is None or np.isnan(sd).any():
        return str(code.value)
    sd = np.maximum(np.asarray(sd, dtype=float), 0.0)
    if not (sd[1:-1] > 0).all():
        return "Error: the solution stops inside the segment"
    # the output parametrisation: constant sdd per interval, consistent with sd at both ends
    u = 0.5 * np.diff(sd * sd) / np.diff(seg.grid)
    return Solution(sd, u, _duration(seg.grid, sd))


def static_check(segs: list[Segment], limit: Array) -> str | None:
    """Message when some static load (gravity, wrench) exceeds the torque limit, else None."""
    for k, seg in enumerate(segs):
        over = np.abs(seg.torque.c) - limit[None, :]
        if (over > 0).any():
            i, m = np.unravel_index(int(np.argmax(over)), over.shape)
            return (
                f"torque_limit: the static load on motor {m + 1} is "
                f"{abs(seg.torque.c[i, m]):.6g} N m in segment {k} (s = {seg.grid[i]:.4g}), "
                f"above its limit {limit[m]:.6g} N m: no re-timing can hold the path"
            )
    return None


def solve_segments(
    segs: list[Segment],
    b_motor: float,
    deadline: Deadline,
    stage: str,
    desired: Sequence[float] | None = None,
    start: Sequence[Array | None] | None = None,
    fixed_friction: bool = False,
) -> list[Solution] | str:
    """Every segment, with the friction fixed point; the first failure as a message.

    The friction offset starts from ``start`` (``sd`` per segment, ``None``: without friction)
    and is iterated until ``sd`` changes by less than :data:`FRICTION_RTOL` of its peak
    (at most :data:`FRICTION_MAX_ITERATIONS` solves); ``fixed_friction`` solves once with it.
    """
    out: list[Solution] = []
    for k, seg in enumerate(segs):
        sd_prev = None if start is None else start[k]
        sol: Solution | str = "Error: no solve"
        for _ in range(1 if fixed_friction else FRICTION_MAX_ITERATIONS):
            deadline.check(stage)
            seg.friction_from(sd_prev, b_motor)
            sol = solve_segment(seg, None if desired is None else desired[k])
            if isinstance(sol, str):
                return f"segment {k}: {sol}"
            if sd_prev is not None and float(np.abs(sol.sd - sd_prev).max()) <= (
                FRICTION_RTOL * float(sol.sd.max())
            ):
                break
            sd_prev = sol.sd
        assert not isinstance(sol, str)
        out.append(sol)
    return out


def build_segments(
    trajectory: PoseTrajectory,
    P: PMCParameters,
    wrench: ArrayLike | None,
    tau_lim: Array,
    w_lim: Array,
    *,
    gridpoints: int,
    interpolation: bool,
) -> tuple[list[tuple[int, int]], list[Segment]]:
    """The rest-to-rest segments of ``trajectory``: sample ranges, and each segment's path,
    grid, coefficients and constraints (one vectorised batch per segment).

    ``gridpoints`` are shared among the segments in proportion to their motor-space path
    length, at least :data:`MIN_SEGMENT_INTERVALS` intervals each.
    """
    ranges = rest_segments(trajectory)
    paths = [segment_path(trajectory, i0, i1) for i0, i1 in ranges]
    total = sum(length for _, length in paths)
    segs: list[Segment] = []
    for path, length in paths:
        m = max(MIN_SEGMENT_INTERVALS, int(round((gridpoints - 1) * length / total)))
        grid = np.linspace(0.0, 1.0, m + 1)
        X, X1, X2 = path(grid), path(grid, 1), path(grid, 2)
        a, b, c = path_coefficients(X, X1, X2, P, wrench, check=False)
        dpsi = np.einsum("nij,nj->ni", jacobian(X, P, check=False), X1)
        segs.append(
            Segment(
                path,
                length,
                grid,
                X,
                X1,
                X2,
                dpsi,
                TorqueConstraint(a, b, c, tau_lim, interpolation=interpolation),
                SpeedConstraint(dpsi, w_lim),
            )  # fmt: skip
        )
    return ranges, segs
