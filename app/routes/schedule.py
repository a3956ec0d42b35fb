"""``POST /v1/schedule``: velocity scheduling of a trajectory (eq. 1-2)."""

from __future__ import annotations

import functools
from typing import Annotated, Literal

from fastapi import APIRouter, Body, Query, Request
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.routing import CSV_OUTPUT_OPENAPI, CsvOrJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.schedule import (
    SCHEDULE_EXAMPLES,
    ScheduleRequest,
    ScheduleResponse,
    ScheduleSetpoints,
    ScheduleSummary,
)
from ..services.common import input_samples, release_task
from ..services.schedule import run_schedule, runs_inline
from ..services.setpoints import CSV_MEDIA, choose_media

__all__ = ["router"]

router = APIRouter(tags=["scheduling"], route_class=CsvOrJSONRoute)


#: The cam table in the spec: the 200's second media type (JSON stays the first).
_CAM_TABLE = {
    "schema": {
        "type": "string",
        "description": "with an output and Accept: text/csv: '#' comment lines (the JSON "
        "answer's meta, one '# meta.<key>: <compact JSON>' line per key; then tick count, "
        "period, motor order, units), the header t,psi1,psi2,psi3,psi4,psi_dot1,... (the "
        "output's fields, motors 1L, 1R, 2L, 2R), one tick a line",
    },
    "example": '# meta.request_id: "3f2a..."\n# meta.service_version: "..."\n# ...\n'
    "# pmc cam table: 251 ticks, period 0.004 s, ticks 0..250\n"
    "# motor columns 1..4 are motors 1L, 1R, 2L, 2R\n# units: t s; psi rad\n# ...\n"
    "t,psi1,psi2,psi3,psi4\n0.000000,-0.623370,-0.623370,-0.510596,-0.510596\n...",
}
_INCLUDE = (
    "which answer: 'full' (default): everything (times, ct, trajectory, joints, torques, "
    "rms), plus setpoints with an output; 'summary': cycle time, critical points, peaks, "
    "limits, status, no motion; 'setpoints' (needs output, else 422): the summary and "
    "setpoints, no dense arrays. Each also carries axis_limits when the body gives it"
)


@router.post(
    "/schedule",
    operation_id="schedule_trajectory",
    summary="Schedule the velocity along a trajectory",
    response_model=ScheduleResponse | ScheduleSetpoints | ScheduleSummary,
    responses={
        200: {
            "description": "JSON (by include), or with an output and Accept: text/csv the "
            "cam table (meta as '# meta.<key>: <JSON>' lines, then the units, then the header)",
            "content": {"text/csv": _CAM_TABLE},
        },
        404: {"model": ErrorBody, "description": "robot names no stored profile or revision"},
        406: {
            "model": ErrorBody,
            "description": "Accept allows only text/csv, and the body has no output",
        },
        413: {"model": ErrorBody, "description": "body, sample or tick count over the limit"},
        422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
        503: {"model": ErrorBody, "description": "the robot profile database is unavailable"},
    },
    openapi_extra=CSV_OUTPUT_OPENAPI,
)
async def schedule_trajectory(
    body: Annotated[ScheduleRequest, Body(openapi_examples=SCHEDULE_EXAMPLES)],
    request: Request,
    include: Annotated[
        Literal["full", "summary", "setpoints"], Query(description=_INCLUDE)
    ] = "full",
) -> Response:
    """Re-time the trajectory with the time-step scaling function ``C_t`` so that its peak
    motor torque (or acceleration) drops while the cycle time is kept. Every pose is kept;
    only the time grid changes. Every default equals the library's (``pmc_core.schedule``).

    For a PLC: ``output`` resamples the schedule at a fixed period into motor setpoints
    (``pmc_core.resample``), answered as ``setpoints`` (a stateless page: ``offset``,
    ``limit``) or, with ``Accept: text/csv``, as the cam table; ``axis_limits`` checks
    per-motor velocity, acceleration, jerk and torque limits (on the setpoints when
    ``output`` is given, else on the samples). The trajectory may be motor angles
    (``trajectory.motors``) instead of poses.

    The body may also be ``text/csv`` (header ``t,x,y,z,phi``, or ``t,psi1,psi2,psi3,psi4``
    for a motor-axis log: a PLC log or a spreadsheet export), with units and options in the
    query; its errors name the CSV line.
    """
    # the settings, the store and Accept straight from the request, not as dependencies
    # (SettingsDep, StoreDep, a Header): FastAPI resolves each one anew on every request,
    # ~0.1 ms of a ~3 ms schedule; none of them is in the spec
    state = request.app.state
    media = choose_media(request.headers.get("accept"), has_output=body.output is not None)
    run = functools.partial(
        run_schedule,
        body,
        max_samples=state.settings.max_samples,
        store=state.store,
        include=include,
        media=media,
    )
    content = run() if runs_inline(body) else await run_in_threadpool(run)
    return Response(
        content,
        media_type=CSV_MEDIA if media == "csv" else "application/json",
        headers={"Vary": "Accept"},
        background=release_task(input_samples(body)),
    )
