"""``POST /v1/cycle-time/minimum``: the shortest cycle time keeping the motor limits."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.routing import FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.cycle_time import (
    CYCLE_TIME_EXAMPLES,
    MinimumCycleTimeRequest,
    MinimumCycleTimeResponse,
)
from ..services.cycle_time import run_minimum_cycle_time
from ..store import StoreDep

__all__ = ["router"]

router = APIRouter(tags=["cycle time"], route_class=FastJSONRoute)


@router.post(
    "/cycle-time/minimum",
    operation_id="minimum_cycle_time",
    summary="Shortest cycle time keeping the motor torque and speed limits, four ways",
    response_model=MinimumCycleTimeResponse,
    responses={
        404: {"model": ErrorBody, "description": "robot names no stored profile or revision"},
        413: {"model": ErrorBody, "description": "body or sample count over the limit"},
        422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
        503: {"model": ErrorBody, "description": "the robot profile database is unavailable"},
        504: {"model": ErrorBody, "description": "the TOPP-RA solve's compute budget ran out"},
    },
)
async def minimum_cycle_time_route(
    body: Annotated[MinimumCycleTimeRequest, Body(openapi_examples=CYCLE_TIME_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
) -> Response:
    """The shortest cycle time at which the path keeps the motor torque and speed limits:
    unscheduled (uniform scaling), automatic C_t, optimal C_t and TOPP-RA's time-optimal
    duration, side by side (``pmc_core.minimum_cycle_time``)."""
    content = await run_in_threadpool(
        run_minimum_cycle_time, body, max_samples=settings.max_samples, store=store
    )
    return Response(content, media_type="application/json")
