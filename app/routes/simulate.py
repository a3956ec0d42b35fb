"""``POST /v1/simulate``: closed-loop simulation of the PMC under PID or LQR (issue 6)."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Body, Query
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.routing import FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.simulate import SIMULATE_EXAMPLES, SimulateRequest, SimulateResponse
from ..services.simulate import run_simulate
from ..store import StoreDep

__all__ = ["router"]

router = APIRouter(tags=["control"], route_class=FastJSONRoute)


@router.post(
    "/simulate",
    operation_id="simulate_closed_loop",
    summary="Simulate the closed loop (PID or normalised-variable LQR) on the 11-body model",
    response_model=SimulateResponse,
    responses={
        404: {"model": ErrorBody, "description": "robot names no stored profile or revision"},
        413: {"model": ErrorBody, "description": "sample count over the limit"},
        422: {
            "model": ErrorBody,
            "description": "invalid motion, weights or option, or too many controller samples",
        },
        503: {"model": ErrorBody, "description": "the robot profile database is unavailable"},
    },
)
async def simulate(
    body: Annotated[SimulateRequest, Body(openapi_examples=SIMULATE_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
    include: Annotated[
        Literal["full", "summary"],
        Query(description="'summary': only the scalars, no time series"),
    ] = "full",
) -> Response:
    """Track the desired motion with the sampled controller (zero-order hold, torque
    saturation, optional encoder quantisation, seeded noise and unknown payload) on the full
    11-body forward dynamics; answer the peaks and tracking errors and, unless
    ``include=summary``, decimated time series. A run whose plant leaves the workspace
    answers 200 with ``summary.status`` saying so."""
    content = await run_in_threadpool(
        run_simulate,
        body,
        max_samples=settings.max_samples,
        store=store,
        summary=include == "summary",
    )
    return Response(content, media_type="application/json")
