"""``POST /v1/cycle-time/minimum``: request -> :func:`pmc_core.minimum_cycle_time` -> answer.
casadi loads on the first request, not in every idle worker."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from pmc_core.io.json import cycle_time_json

from ..schemas.cycle_time import MinimumCycleTimeRequest
from ..store import RobotStore
from .common import (
    build_meta,
    encode,
    optional_array,
    request_options,
    request_trajectory,
)

if TYPE_CHECKING:
    from pmc_core.scheduling.minimum import MinimumCycleTime

__all__ = ["encode_cycle_time", "run_minimum_cycle_time"]


def run_minimum_cycle_time(
    req: MinimumCycleTimeRequest, *, max_samples: int, store: RobotStore
) -> bytes:
    """Validate, compute with the library's defaults for everything not given, encode."""
    # toppra (with matplotlib) and casadi load on the first request, not in every idle worker
    from pmc_core.topp.cycle_time import minimum_cycle_time

    started = time.perf_counter()
    trajectory, robot = request_trajectory(
        req, max_samples=max_samples, store=store, cycle_time=False
    )
    params = robot.params
    r = minimum_cycle_time(
        trajectory, params=params, wrench=optional_array(req.wrench),
        torque_limit=req.torque_limit, velocity_limit=req.velocity_limit,
        max_jerk_ratio=req.max_jerk_ratio, knots=req.knots,
        max_iterations=req.max_iterations,
        toppra=req.toppra,
    )  # fmt: skip
    answer = encode_cycle_time(r, req)
    options = request_options(
        req, torque_limit=answer.get("torque_limit"), velocity_limit=answer.get("velocity_limit")
    )
    answer["meta"] = build_meta(robot, options, started=started, method_ms=r.method_ms)
    return encode(answer)


def encode_cycle_time(r: MinimumCycleTime, req: MinimumCycleTimeRequest) -> dict[str, Any]:
    """The response of ``POST /v1/cycle-time/minimum`` from the library's result."""
    return cycle_time_json(r, length_unit=req.units.length, angle_unit=req.units.angle)
