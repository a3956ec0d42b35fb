"""``POST /v1/schedule/plot`` and ``POST /v1/compare/toppra/plot``: the figures of a request.

The body is the JSON endpoint's own (:class:`~app.schemas.schedule.ScheduleRequest`,
:class:`~app.schemas.compare.CompareToppraRequest`, or ``text/csv`` as ``POST /v1/schedule``
takes it); the answer is ``image/png`` or ``image/svg+xml``, chosen by ``format=`` or else by
``Accept``, of ``width`` x ``height`` pixels. Figures are in SI units and radians whatever the
request's ``units`` (the axes say so). Scheduling, comparing and drawing are
:mod:`app.services.plots`.
"""

from __future__ import annotations

import functools
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Body, Header, Query
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.budget import request_started, run_within_budget
from ..core.deps import SettingsDep
from ..core.routing import CSV_OPENAPI, CsvOrJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.compare import COMPARE_EXAMPLES, CompareToppraRequest
from ..schemas.schedule import SCHEDULE_EXAMPLES, ScheduleRequest
from ..services.common import RequestRobot
from ..services.plots import MEDIA, choose_format, render_compare, render_schedule
from ..store import StoreDep

__all__ = ["router"]

# bodies as the JSON endpoints take them, or text/csv as POST /v1/schedule does
router = APIRouter(tags=["plots"], route_class=CsvOrJSONRoute)

Format = Literal["png", "svg"]
_IMAGE_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        # typed as binary (PNG) and text (SVG), so that generators keep the answer:
        # openapi-python-client maps them by openapi/python-client.yaml (README, Client)
        "content": {
            "image/png": {"schema": {"type": "string", "format": "binary"}},
            "image/svg+xml": {"schema": {"type": "string"}},
        },
        "description": "the figure, of width x height pixels",
    },
    404: {"model": ErrorBody, "description": "robot names no stored profile or revision"},
    406: {"model": ErrorBody, "description": "Accept names neither image/png nor image/svg+xml"},
    413: {"model": ErrorBody, "description": "body or sample count over the limit"},
    422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
    501: {"model": ErrorBody, "description": "matplotlib (extra 'plots') is not installed"},
    503: {"model": ErrorBody, "description": "the robot profile database is unavailable"},
}

#: The schedule body's examples that have a figure (not those asking for setpoints).
PLOT_EXAMPLES = {
    name: example
    for name, example in SCHEDULE_EXAMPLES.items()
    if not {"output", "axis_limits"} & set(example["value"])
}

FormatQuery = Annotated[
    Format | None, Query(description="image format; default: by the Accept header, else png")
]
WidthQuery = Annotated[int, Query(ge=200, le=4000, description="image width (px)")]
HeightQuery = Annotated[int, Query(ge=200, le=3000, description="image height (px)")]
AcceptHeader = Annotated[str | None, Header(include_in_schema=False)]


def _image(data: bytes, fmt: str, robot: RequestRobot) -> Response:
    """The figure; ``X-Robot`` says which robot it was computed for (``meta.robot`` of the
    JSON answers): ``name@revision sha256``, ``-`` for no name or revision."""
    who = f"{robot.name or '-'}@{robot.revision or '-'} {robot.sha256}"
    return Response(
        data, media_type=MEDIA[fmt], headers={"Cache-Control": "no-store", "X-Robot": who}
    )


@router.post(
    "/schedule/plot",
    operation_id="plot_schedule",
    summary="Figure of a velocity schedule (torques, accelerations or C_t)",
    response_class=Response,
    responses=_IMAGE_RESPONSES,
    openapi_extra=CSV_OPENAPI,
)
async def plot_schedule(
    body: Annotated[ScheduleRequest, Body(openapi_examples=PLOT_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
    kind: Annotated[
        Literal["torque", "acceleration", "ct"] | None,
        Query(
            description="'torque': motor torques before/after with the limit (paper Fig. 5b, "
            "the default with basis 'torque'); 'acceleration': motor accelerations (Fig. 5a, "
            "the default with basis 'acceleration'); 'ct': C_t with its critical points "
            "(Fig. 4)"
        ),
    ] = None,
    format: FormatQuery = None,
    width: WidthQuery = 1200,
    height: HeightQuery = 800,
    accept: AcceptHeader = None,
) -> Response:
    """The body of ``POST /v1/schedule``; the answer is the figure instead of the numbers."""
    fmt = choose_format(format, accept)
    data, robot = await run_in_threadpool(
        render_schedule,
        body,
        kind=kind,
        fmt=fmt,
        width=width,
        height=height,
        max_samples=settings.max_samples,
        store=store,
    )
    return _image(data, fmt, robot)


@router.post(
    "/compare/toppra/plot",
    operation_id="plot_compare_toppra",
    summary="Figure of C_t against TOPP-RA: torque against normalised time per method",
    response_class=Response,
    responses={
        **_IMAGE_RESPONSES,
        504: {"model": ErrorBody, "description": "the compute budget ran out"},
    },
    openapi_extra=CSV_OPENAPI,
)
async def plot_compare_toppra(
    body: Annotated[CompareToppraRequest, Body(openapi_examples=COMPARE_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
    format: FormatQuery = None,
    width: WidthQuery = 1200,
    height: HeightQuery = 800,
    accept: AcceptHeader = None,
) -> Response:
    """The body of ``POST /v1/compare/toppra``; the answer is the largest motor torque
    against normalised time per method, the bound and the torque limit as lines.
    ``compute_limit`` is the wall-clock time the request may take, the figure included."""
    fmt = choose_format(format, accept)
    started = request_started()
    data, robot = await run_within_budget(
        body.compute_limit,
        started,
        functools.partial(
            render_compare, body, fmt=fmt, width=width, height=height,
            max_samples=settings.max_samples, store=store, started=started,
        ),
    )  # fmt: skip
    return _image(data, fmt, robot)
