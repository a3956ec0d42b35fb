"""``POST /v1/schedule/plot`` and ``POST /v1/compare/toppra/plot``: the figures of a request.

The body is the JSON endpoint's own (:class:`~app.schemas.schedule.ScheduleRequest`,
:class:`~app.schemas.compare.CompareToppraRequest`, or ``text/csv`` as ``POST /v1/schedule``
takes it), converted by the same helpers; the answer
is ``image/png`` or ``image/svg+xml``, chosen by ``format=`` or else by ``Accept``, of
``width`` x ``height`` pixels. Figures are in SI units and radians whatever the request's
``units`` (the axes say so). Drawing is :mod:`pmc_core.plots`; matplotlib is the optional
``plots`` extra: without it these routes answer 501.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Header, Query
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.errors import ApiError
from ..core.routing import CSV_OPENAPI, CsvOrJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.compare import CompareToppraRequest
from ..schemas.schedule import ScheduleRequest
from ..service import schedule_request
from .compare import compare_request

__all__ = ["choose_format", "router"]

# bodies as the JSON endpoints take them, or text/csv as POST /v1/schedule does
router = APIRouter(tags=["plots"], route_class=CsvOrJSONRoute)

Format = Literal["png", "svg"]
_MEDIA = {"png": "image/png", "svg": "image/svg+xml"}
_IMAGE_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "content": {"image/png": {}, "image/svg+xml": {}},
        "description": "the figure, of width x height pixels",
    },
    406: {"model": ErrorBody, "description": "Accept names neither image/png nor image/svg+xml"},
    413: {"model": ErrorBody, "description": "body or sample count over the limit"},
    422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
    501: {"model": ErrorBody, "description": "matplotlib (extra 'plots') is not installed"},
}

FormatQuery = Annotated[
    Format | None, Query(description="image format; default: by the Accept header, else png")
]
WidthQuery = Annotated[int, Query(ge=200, le=4000, description="image width (px)")]
HeightQuery = Annotated[int, Query(ge=200, le=3000, description="image height (px)")]
AcceptHeader = Annotated[str | None, Header(include_in_schema=False)]


def choose_format(fmt: str | None, accept: str | None) -> str:
    """``format=`` if given, else the ``Accept`` media type of highest q among PNG and SVG
    (``image/*``, ``*/*`` and no header mean PNG); 406 when it names neither."""
    if fmt is not None:
        return fmt
    if not accept:
        return "png"
    best: tuple[float, int, str] | None = None
    for part in accept.split(","):
        media, *opts = (x.strip() for x in part.split(";"))
        q = 1.0
        for o in opts:
            if o.startswith("q="):
                try:
                    q = float(o[2:])
                except ValueError:
                    q = 0.0
        kind = {"image/png": "png", "image/svg+xml": "svg", "image/*": "png", "*/*": "png"}.get(
            media.lower()
        )
        if kind is None or q <= 0:
            continue
        # highest q wins; on a tie an explicit type beats a wildcard, then the first listed
        rank = (q, 0 if "*" in media else 1)
        if best is None or rank > best[:2]:
            best = (rank[0], rank[1], kind)
    if best is None:
        raise ApiError(
            406,
            "not_acceptable",
            f"Accept {accept[:80]!r}: this route answers image/png or image/svg+xml",
            {"field": "Accept", "available": list(_MEDIA.values())},
        )
    return best[2]


def _plots() -> Any:
    try:
        import matplotlib  # noqa: F401

        from pmc_core import plots
    except ImportError as exc:
        raise ApiError(
            501, "plots_unavailable", f"figures need matplotlib (extra 'plots'): {exc}"
        ) from exc
    return plots


def _image(data: bytes, fmt: str) -> Response:
    return Response(data, media_type=_MEDIA[fmt], headers={"Cache-Control": "no-store"})


def render_schedule(
    req: ScheduleRequest,
    *,
    kind: str | None,
    fmt: str,
    width: int,
    height: int,
    max_samples: int,
) -> bytes:
    """Schedule as ``POST /v1/schedule`` does, then draw ``kind``."""
    plots = _plots()
    result = schedule_request(req, max_samples=max_samples)
    kind = kind or ("torque" if result.torque_original is not None else "acceleration")
    if kind == "torque" and result.torque_original is None:
        raise ApiError(
            422, "invalid_option", "kind: 'torque' needs basis 'torque'", {"field": "kind"}
        )
    draw = {
        "torque": plots.torque_figure,
        "acceleration": plots.acceleration_figure,
        "ct": plots.ct_figure,
    }[kind]
    data: bytes = draw(result, fmt=fmt, width=width, height=height)
    return data


@router.post(
    "/schedule/plot",
    operation_id="plot_schedule",
    summary="Figure of a velocity schedule (torques, accelerations or C_t)",
    response_class=Response,
    responses=_IMAGE_RESPONSES,
    openapi_extra=CSV_OPENAPI,
)
async def plot_schedule(
    body: ScheduleRequest,
    settings: SettingsDep,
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
    data = await run_in_threadpool(
        render_schedule,
        body,
        kind=kind,
        fmt=fmt,
        width=width,
        height=height,
        max_samples=settings.max_samples,
    )
    return _image(data, fmt)


def render_compare(
    req: CompareToppraRequest, *, fmt: str, width: int, height: int, max_samples: int
) -> bytes:
    """Compare as ``POST /v1/compare/toppra`` does, then draw torque per method."""
    plots = _plots()
    r, trajectory, params = compare_request(req, max_samples=max_samples)
    data: bytes = plots.toppra_figure(
        r, trajectory, params=params, fmt=fmt, width=width, height=height
    )
    return data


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
    body: CompareToppraRequest,
    settings: SettingsDep,
    format: FormatQuery = None,
    width: WidthQuery = 1200,
    height: HeightQuery = 800,
    accept: AcceptHeader = None,
) -> Response:
    """The body of ``POST /v1/compare/toppra``; the answer is the largest motor torque
    against normalised time per method, the bound and the torque limit as lines."""
    fmt = choose_format(format, accept)
    data = await run_in_threadpool(
        render_compare,
        body,
        fmt=fmt,
        width=width,
        height=height,
        max_samples=settings.max_samples,
    )
    return _image(data, fmt)
