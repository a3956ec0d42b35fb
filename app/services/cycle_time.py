"""``POST /v1/cycle-time/minimum``: request -> :func:`pmc_core.minimum_cycle_time` -> answer.
casadi loads on the first request, not in every idle worker."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from pmc_core.units import ANGLE_TO_RAD

from ..schemas.cycle_time import MinimumCycleTimeRequest
from .common import (
    build_trajectory,
    check_samples,
    encode,
    optional_array,
    request_robot,
    trajectory_samples,
)

if TYPE_CHECKING:
    from pmc_core.scheduling.cycle_time import CycleTimeEntry, MinimumCycleTime

__all__ = ["encode_cycle_time", "run_minimum_cycle_time"]


def run_minimum_cycle_time(req: MinimumCycleTimeRequest, *, max_samples: int) -> bytes:
    """Validate, compute with the library's defaults for everything not given, encode."""
    from pmc_core.topp.cycle_time import minimum_cycle_time  # casadi loads on first use

    check_samples(trajectory_samples(req.trajectory), max_samples)
    params = request_robot(req.robot, req.payload)
    trajectory = build_trajectory(req.trajectory, req.units, params, req.cos_beta_max)
    r = minimum_cycle_time(
        trajectory, params=params, wrench=optional_array(req.wrench),
        torque_limit=req.torque_limit, velocity_limit=req.velocity_limit,
        max_jerk_ratio=req.max_jerk_ratio, knots=req.knots, time_limit=req.time_limit,
        toppra=req.toppra,
    )  # fmt: skip
    return encode(encode_cycle_time(r, req))


def _entry(e: CycleTimeEntry, angle: float) -> dict[str, Any]:
    return {
        "status": e.status, "message": e.message, "cycle_time": e.cycle_time,
        "frequency": e.frequency, "peak_torque": e.peak_torque,
        "peak_speed": None if e.peak_speed is None else e.peak_speed * angle,
        "binding": e.binding, "within_limits": e.within_limits, "compute_ms": e.compute_ms,
    }  # fmt: skip


def encode_cycle_time(r: MinimumCycleTime, req: MinimumCycleTimeRequest) -> dict[str, Any]:
    """The response of ``POST /v1/cycle-time/minimum`` from the library's result."""
    angle = 1.0 / ANGLE_TO_RAD[req.units.angle]
    return {
        "methods": {k: _entry(e, angle) for k, e in r.methods.items()},
        "torque_limit": r.torque_limit, "velocity_limit": r.velocity_limit,
        "compute_ms": r.compute_ms, "units": req.units.model_dump(),
    }  # fmt: skip
