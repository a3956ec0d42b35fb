"""``POST /v1/cycle-time/minimum``: the shortest cycle time keeping the motor limits."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from fastapi import APIRouter
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.routing import FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.cycle_time import MinimumCycleTimeRequest, MinimumCycleTimeResponse
from ..service import ANGLE_TO_RAD, _check_size, _robot, build_trajectory, encode

if TYPE_CHECKING:
    from pmc_core.scheduling.cycle_time import CycleTimeEntry

__all__ = ["router", "run_minimum_cycle_time"]

router = APIRouter(tags=["cycle time"], route_class=FastJSONRoute)


def _entry(e: CycleTimeEntry, angle: float) -> dict[str, Any]:
    return {
        "status": e.status, "message": e.message, "cycle_time": e.cycle_time,
        "frequency": e.frequency, "peak_torque": e.peak_torque,
        "peak_speed": None if e.peak_speed is None else e.peak_speed * angle,
        "binding": e.binding, "within_limits": e.within_limits, "compute_ms": e.compute_ms,
    }  # fmt: skip


def run_minimum_cycle_time(req: MinimumCycleTimeRequest, *, max_samples: int) -> bytes:
    """Validate, compute with the library's defaults for everything not given, encode."""
    from pmc_core.topp.cycle_time import minimum_cycle_time  # casadi loads on first use

    _check_size(len(req.trajectory.times), len(req.trajectory.poses), max_samples)
    params = _robot(req)  # type: ignore[arg-type]  # same fields as ScheduleRequest
    trajectory = build_trajectory(req, params)  # type: ignore[arg-type]
    r = minimum_cycle_time(
        trajectory, params=params, wrench=None if req.wrench is None else np.asarray(req.wrench),
        torque_limit=req.torque_limit, velocity_limit=req.velocity_limit,
        max_jerk_ratio=req.max_jerk_ratio, knots=req.knots, time_limit=req.time_limit,
        toppra=req.toppra,
    )  # fmt: skip
    angle = 1.0 / ANGLE_TO_RAD[req.units.angle]
    return encode({
        "methods": {k: _entry(e, angle) for k, e in r.methods.items()},
        "torque_limit": r.torque_limit, "velocity_limit": r.velocity_limit,
        "compute_ms": r.compute_ms, "units": req.units.model_dump(),
    })  # fmt: skip


@router.post(
    "/cycle-time/minimum",
    operation_id="minimum_cycle_time",
    summary="Shortest cycle time keeping the motor torque and speed limits, four ways",
    response_model=MinimumCycleTimeResponse,
    responses={
        413: {"model": ErrorBody, "description": "body or sample count over the limit"},
        422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
    },
)
async def minimum_cycle_time_route(
    body: MinimumCycleTimeRequest, settings: SettingsDep
) -> Response:
    """The shortest cycle time at which the path keeps the motor torque and speed limits:
    unscheduled (uniform scaling), automatic C_t, optimal C_t and TOPP-RA's time-optimal
    duration, side by side (``pmc_core.minimum_cycle_time``)."""
    content = await run_in_threadpool(
        run_minimum_cycle_time, body, max_samples=settings.max_samples
    )
    return Response(content, media_type="application/json")
