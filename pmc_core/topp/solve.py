"""TOPP-RA solves of rest-to-rest segments, with the viscous-friction fixed point and a compute
budget.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import toppra.algorithm as talgo
from numpy.typing import ArrayLike, NDArray
from toppra.exceptions import ToppraError

from ..defaults import MIN_SEGMENT_INTERVALS
from ..dynamics.path import path_coefficients
from ..errors import PmcError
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
    "ComputeLimitError",
    "Deadline",
    "Segment",
    "Solution",
    "solve_segment",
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


class ComputeLimitError(PmcError, TimeoutError):
    """The comparison did not finish within its compute budget."""

    code = "compute_limit_exceeded"

    def __init__(self, limit: float, stage: str):
        super().__init__(
            f"compute_limit: the TOPP-RA comparison exceeded its budget of {limit:g} s "
            f"(while computing {stage}); raise compute_limit or lower gridpoints",
            field="compute_limit",
        )
        self.limit = limit
        self.stage = stage

    def to_detail(self) -> dict[str, object]:
        d = super().to_detail()
        d.update(limit_s=self.limit, stage=self.stage)
        return d


class Deadline:
    def __init__(self, limit: float):
        self.limit = limit
        self.end = time.perf_counter() + limit

    def check(self, stage: str) -> None:
        if time.perf_counter() > self.end:
            raise ComputeLimitError(self.limit, stage)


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
        cls = talgo.TOPPRAsd if fixed else talgo.TOPPRA
        return cls(
            [self.torque, self.speed],
            self.path,
            gridpoints=self.grid,
            solver_wrapper="seidel",
            parametrizer="ParametrizeConstAccel",
        )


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
