"""Re-timings of a trajectory: uniformly to a cycle time, or by per-step factors."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .ct import grid_from_steps
from .result import Basis, ScheduleResult, assemble_result, retime_motion

Array = NDArray[np.float64]


def retimed_uniformly(trajectory: PoseTrajectory, P: PMCParameters, T: float) -> PoseTrajectory:
    """The trajectory re-timed uniformly to ``T`` with robot ``P`` (as :func:`schedule`)."""
    if P is trajectory.params and abs(T - trajectory.duration) <= 1e-15 * T:
        return trajectory
    t = trajectory.times
    return trajectory.with_times(
        t[0] + (t - t[0]) * (T / trajectory.duration), check=False, params=P
    )


def schedule_from_factors(
    base: PoseTrajectory,
    P: PMCParameters,
    wrench: ArrayLike | None,
    basis: Basis,
    T: float,
    factor: Array,
    points: list[tuple[float, float, float]],
    tau0: Array | None,
) -> ScheduleResult:
    """A :class:`ScheduleResult` for per-step factors ``factor``, built as :func:`schedule`
    (status ``ok``; the optimiser replaces it with its own verdict)."""
    dt = np.diff(base.times)
    factor = factor * (T / float(np.dot(factor, dt)))  # the cycle time on the grid exactly
    new_times = grid_from_steps(float(base.times[0]), factor * dt, T)
    moved = retime_motion(base, new_times, poses=basis == "torque")
    return assemble_result(
        base, new_times, factor, points, T, basis, P, wrench, tau0, moved.joints,
        moved.velocities, moved.accelerations, trajectory=base.with_times(new_times),
        limbs=moved.limbs,
    )  # fmt: skip
