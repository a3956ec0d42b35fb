"""``create_app()``: routers, middleware, error handlers, offline docs, stable operationIds.

Run it with ``python -m app`` (see :mod:`app.server`) or
``uvicorn --factory app.main:create_app``.
"""

from __future__ import annotations

import gc
import logging
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import APIRouter, Depends, FastAPI
from fastapi.middleware.cors import CORSMiddleware
from starlette.concurrency import run_in_threadpool

from pmc_core import __version__ as core_version

from . import __version__
from .core.deps import require_api_key
from .core.errors import install_error_handlers
from .core.metrics import Metrics
from .core.middleware import ApiKeyMiddleware, BodyLimitMiddleware
from .core.settings import Settings, get_settings
from .core.telemetry import TelemetryMiddleware
from .routes import (
    compare,
    cycle_time,
    docs,
    health,
    plots,
    robots,
    schedule,
    schedules,
    simulate,
    trajectories,
)
from .schemas.common import ErrorBody
from .services.health import warm_up
from .store import Database, RobotStore, ScheduleStore

__all__ = ["GC_YOUNG", "create_app"]

#: Allocations (less deallocations) of tracked objects between two collections of the
#: youngest generation in a worker (CPython's default: 700); see :func:`_lifespan`.
GC_YOUNG = 50_000

DESCRIPTION = """\
Velocity scheduling of the Peppermill Carrier (PMC): POST a pose trajectory, get a re-timed
grid that lowers the peak motor torque while keeping the cycle time (the paper's time-step
scaling function C_t, eq. 1-2), with motor profiles, torques, peaks and limit checks.

Errors have one body `{code, message, detail}`; `detail.field` names the request field,
`detail.index` the first offending sample and `detail.limb` the limb.
When the service runs with `PMC_API_KEY`, every `/v1` route needs header `X-API-Key`.
"""


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
    log = logging.getLogger("app")
    db: Database = app.state.db
    try:  # the schema; a database down now is retried by /readyz (503 until it answers)
        await run_in_threadpool(db.open)
    except Exception as exc:
        log.error("database %s unreachable: %s", db.url.render_as_string(), exc)
    app.state.checks = await run_in_threadpool(warm_up)
    # Everything alive now (modules, numpy/scipy/casadi state) lives as long as the process:
    # move it out of the collector's generations, so that a full collection, which the
    # many short-lived lists of a request body trigger now and then, does not scan ~1e5
    # objects (a 25 ms pause, the p99 latency otherwise).
    gc.collect()
    gc.freeze()
    # A 1001-sample body is ~1000 lists (orjson's, until the arrays replace them): at the
    # default threshold (700) the youngest generation was collected 1-2 times per request,
    # each time scanning the body's live lists and promoting them into the older
    # generations, whose collections then scanned them again (~0.2 ms a request). With
    # room for a whole body, a request's objects are mostly freed (by reference count)
    # before a collection sees them; cyclic garbage waits at most GC_YOUNG allocations.
    _, older, oldest = gc.get_threshold()
    gc.set_threshold(GC_YOUNG, older, oldest)
    for check, state in app.state.checks.items():
        if state != "ok":
            log.error("warm-up check %s %s", check, state)
    yield
    db.dispose()
    Metrics.worker_exit()


def create_app(settings: Settings | None = None) -> FastAPI:
    """The service; ``settings`` default to the environment's (:func:`get_settings`)."""
    settings = settings or get_settings()
    app = FastAPI(
        title="PMC trajectory service",
        version=__version__,
        description=DESCRIPTION,
        docs_url=None,
        redoc_url=None,
        lifespan=_lifespan,
    )
    app.state.settings = settings
    app.state.metrics = Metrics(__version__, core_version) if settings.telemetry else None
    app.state.checks = {}
    app.state.core_version = core_version
    app.state.db = db = Database(settings.database)  # connects at startup (lifespan)
    app.state.store = RobotStore(db)
    app.state.schedules = ScheduleStore(
        db, max_count=settings.schedule_max, ttl_s=settings.schedule_ttl
    )

    v1 = APIRouter(
        prefix="/v1",
        dependencies=[Depends(require_api_key)],
        responses={401: {"model": ErrorBody, "description": "missing or invalid X-API-Key"}},
    )
    v1.include_router(schedule.router)
    v1.include_router(schedules.router)
    v1.include_router(trajectories.router)
    v1.include_router(robots.router)
    v1.include_router(simulate.router)
    v1.include_router(compare.router)
    v1.include_router(cycle_time.router)
    v1.include_router(plots.router)
    app.include_router(v1)
    app.include_router(health.router)
    app.include_router(docs.router)
    app.mount(docs.ASSETS_PREFIX, docs.docs_assets(), name="docs-assets")

    install_error_handlers(app)
    app.add_middleware(BodyLimitMiddleware, max_bytes=settings.max_body_bytes)
    app.add_middleware(ApiKeyMiddleware, api_key=settings.api_key)  # 401 before the body
    if settings.cors_origin_list:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=settings.cors_origin_list,
            allow_methods=["GET", "POST", "PUT", "DELETE"],
            allow_headers=["Content-Type", "X-API-Key", "If-Match", "X-Request-ID", "traceparent"],
            expose_headers=["ETag", "Location", "X-Robot", "X-Request-ID"],
        )
    if settings.telemetry:  # outermost: ids and timing cover the 401s and 413s too
        app.add_middleware(
            TelemetryMiddleware, metrics=app.state.metrics, access=settings.access_log
        )
    return app
