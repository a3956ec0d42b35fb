"""``POST /v1/schedule``: velocity scheduling of a trajectory (eq. 1-2)."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Body, Query
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.routing import CSV_OPENAPI, CsvOrJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.schedule import (
    SCHEDULE_EXAMPLES,
    ScheduleRequest,
    ScheduleResponse,
    ScheduleSummary,
)
from ..services.common import release_task
from ..services.schedule import run_schedule
from ..store import StoreDep

__all__ = ["router"]

router = APIRouter(tags=["scheduling"], route_class=CsvOrJSONRoute)


@router.post(
    "/schedule",
    operation_id="schedule_trajectory",
    summary="Schedule the velocity along a trajectory",
    response_model=ScheduleResponse | ScheduleSummary,
    responses={
        404: {"model": ErrorBody, "description": "robot names no stored profile or revision"},
        413: {"model": ErrorBody, "description": "body or sample count over the limit"},
        422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
        503: {"model": ErrorBody, "description": "the robot profile database is unavailable"},
    },
    openapi_extra=CSV_OPENAPI,
)
async def schedule_trajectory(
    body: Annotated[ScheduleRequest, Body(openapi_examples=SCHEDULE_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
    include: Annotated[
        Literal["full", "summary"],
        Query(description="'summary': only cycle time, critical points, peaks and limits"),
    ] = "full",
) -> Response:
    """Re-time the trajectory with the time-step scaling function ``C_t`` so that its peak
    motor torque (or acceleration) drops while the cycle time is kept. Every pose is kept;
    only the time grid changes. Every default equals the library's (``pmc_core.schedule``).

    The body may also be ``text/csv`` (header ``t,x,y,z,phi``: a PLC log or a spreadsheet
    export), with units and options in the query; its errors name the CSV line.
    """
    content = await run_in_threadpool(
        run_schedule,
        body,
        max_samples=settings.max_samples,
        store=store,
        summary=include == "summary",
    )
    return Response(
        content, media_type="application/json", background=release_task(len(body.trajectory.times))
    )
