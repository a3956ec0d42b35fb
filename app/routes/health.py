"""Health and metrics: ``/healthz`` (alive), ``/readyz`` (warmed up), ``/metrics``."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse, PlainTextResponse
from starlette.concurrency import run_in_threadpool

from ..core.errors import ApiError
from ..core.metrics import CONTENT_TYPE
from ..schemas.common import Health
from ..services.health import readiness

__all__ = ["router"]

router = APIRouter(tags=["health"])


@router.get("/healthz", operation_id="get_health", summary="Liveness", response_model=Health)
async def get_health() -> dict[str, object]:
    """Answers as long as the event loop runs, also while large requests compute."""
    return {"status": "ok", "checks": {}}


@router.get(
    "/readyz",
    operation_id="get_readiness",
    summary="Readiness",
    response_model=Health,
    responses={503: {"model": Health, "description": "not ready (warming up or failed)"}},
)
async def get_readiness(request: Request) -> JSONResponse:
    """200 once the library has scheduled a small cycle on every basis at startup and while
    the robot profile database answers (check ``database``)."""
    checks: dict[str, str] = getattr(request.app.state, "checks", {})
    if checks:  # warmed up: is the database there too?
        checks = {**checks, "database": await run_in_threadpool(request.app.state.store.check)}
    body, status = readiness(checks)
    return JSONResponse(body, status_code=status)


@router.get(
    "/metrics",
    operation_id="get_metrics",
    summary="Prometheus metrics",
    response_class=PlainTextResponse,
    responses={200: {"content": {"text/plain": {}}, "description": "Prometheus text format"}},
)
async def get_metrics(request: Request) -> PlainTextResponse:
    """Request counts, latency and sample histograms per route, summed over every worker
    (prometheus_client's multiprocess mode when the service runs several), and the build's
    versions. 404 when the service runs with ``PMC_TELEMETRY=false``."""
    metrics = request.app.state.metrics
    if metrics is None:
        raise ApiError(404, "not_found", "metrics are off (PMC_TELEMETRY=false)")
    return PlainTextResponse(metrics.render(), media_type=CONTENT_TYPE)
