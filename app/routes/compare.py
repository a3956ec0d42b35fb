"""``POST /v1/compare/toppra``: C_t and TOPP-RA on the same path, and the peak-torque bound."""

from __future__ import annotations

import functools
from typing import Annotated

from fastapi import APIRouter, Body
from fastapi.responses import Response

from ..core.budget import request_started, run_within_budget
from ..core.deps import SettingsDep
from ..core.routing import FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.compare import COMPARE_EXAMPLES, CompareToppraRequest, CompareToppraResponse
from ..services.compare import run_compare
from ..store import StoreDep

__all__ = ["router"]

router = APIRouter(tags=["comparison"], route_class=FastJSONRoute)


@router.post(
    "/compare/toppra",
    operation_id="compare_toppra",
    summary="Compare C_t with TOPP-RA on the same path and bound the peak torque",
    response_model=CompareToppraResponse,
    responses={
        404: {"model": ErrorBody, "description": "robot names no stored profile or revision"},
        413: {"model": ErrorBody, "description": "body or sample count over the limit"},
        422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
        503: {"model": ErrorBody, "description": "the robot profile database is unavailable"},
        504: {"model": ErrorBody, "description": "the compute budget (compute_limit) ran out"},
    },
)
async def compare_toppra_route(
    body: Annotated[CompareToppraRequest, Body(openapi_examples=COMPARE_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
) -> Response:
    """Re-time the trajectory's pose path by C_t (auto and given points) and by TOPP-RA
    (time-optimal, and at the cycle time with TOPPRAsd) under the same 11-body dynamics and
    motor limits, and find the smallest peak motor torque any re-timing can have at the cycle
    time. Infeasible limits, unreachable durations and solver failures are entries with a
    ``status``, not errors; a spent compute budget answers 504: ``compute_limit`` is the
    wall-clock time the request may take from its arrival, whatever the server's load.
    """
    started = request_started()
    content = await run_within_budget(
        body.compute_limit,
        started,
        functools.partial(
            run_compare, body, max_samples=settings.max_samples, store=store, started=started
        ),
    )
    return Response(content, media_type="application/json")
