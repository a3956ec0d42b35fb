"""``/v1/schedules``: a schedule computed once and stored; a PLC reads its setpoints page by
page (``GET .../setpoints?period=0.004&max_bytes=20000``), every replica the same bytes.

``POST /v1/schedules`` takes the body of ``POST /v1/schedule`` (JSON, or a ``text/csv`` body
with the same query parameters) and a ``label``; the id is content-addressed, so the same
request answers the stored one (200) without computing. The robot revision is the one
resolved at the POST: a later ``PUT /v1/robots/{name}`` changes nothing stored.
"""

from __future__ import annotations

import functools
from typing import Annotated

from fastapi import APIRouter, Body, Header, Path, Query
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.names import NAME_PATTERN
from ..core.routing import CSV_STORE_OPENAPI, CsvOrJSONRoute, FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.schedules import (
    LABEL_MAX,
    STORE_EXAMPLES,
    ScheduleList,
    ScheduleStoreRequest,
    StoredSchedule,
    StoredScheduleCreated,
    StoredSetpointsPage,
)
from ..services.schedule_pages import MIN_PAGE_BYTES, PageQuery, setpoints_page_of
from ..services.schedules import delete_schedule, get_schedule, list_schedules, store_schedule
from ..services.setpoints import CSV_MEDIA, choose_media
from ..store import SchedulesDep, StoreDep

__all__ = ["router"]

router = APIRouter(prefix="/schedules", tags=["schedules"], route_class=FastJSONRoute)

IdPath = Annotated[
    str,
    Path(
        description="the stored schedule's id (32 hex digits); anything else is 404",
        max_length=200,
        openapi_examples={"example": {"summary": "an id", "value": "0" * 32}},
    ),
]
_E404 = {"model": ErrorBody, "description": "no such stored schedule (unknown_schedule)"}
_E422 = {"model": ErrorBody, "description": "an invalid query parameter (named)"}
_E503 = {"model": ErrorBody, "description": "the database is unavailable (Retry-After)"}
_ETAG = {"ETag": {"description": "the representation's (immutable)", "schema": {"type": "string"}}}
_CAM = {
    "schema": {"type": "string"},
    "example": '# meta.service_version: "0.1.0"\n# ...\n# page.offset: 0\n# page.count: 250\n'
    "# page.total: 251\n# page.next_offset: 250\n# pmc cam table: 251 ticks, period 0.004 s, "
    "ticks 0..249\n# ...\nt,psi1,psi2,psi3,psi4\n0.000000,1325.280101,...",
}


async def store_schedule_route(
    body: Annotated[ScheduleStoreRequest, Body(openapi_examples=STORE_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
    schedules: SchedulesDep,
) -> Response:
    """The body of ``POST /v1/schedule`` (and a ``label``): schedule it once and store the
    result under an id that is the hash of the canonical request, the robot's full parameter
    set (the revision resolved now) and the library version. 201 with ``Location``; the same
    request again is 200 with the stored one, nothing recomputed. Its setpoints are read by
    ``GET /v1/schedules/{id}/setpoints``, a page at a time."""
    content, created, sid = await run_in_threadpool(
        functools.partial(
            store_schedule, body, max_samples=settings.max_samples, store=store,
            schedules=schedules,
        )
    )  # fmt: skip
    return Response(
        content,
        status_code=201 if created else 200,
        media_type="application/json",
        headers={"Location": f"/v1/schedules/{sid}"},
    )


router.add_api_route(
    "",
    store_schedule_route,
    methods=["POST"],
    operation_id="store_schedule",
    summary="Compute a schedule once and store it (content-addressed)",
    status_code=201,
    response_model=StoredScheduleCreated,
    responses={
        200: {"model": StoredScheduleCreated, "description": "stored before: the same one"},
        201: {
            "headers": {"Location": {"description": "the schedule", "schema": {"type": "string"}}},
            "description": "stored now",
        },  # fmt: skip
        404: {"model": ErrorBody, "description": "robot names no stored profile or revision"},
        413: {"model": ErrorBody, "description": "body, sample or tick count over the limit"},
        422: {"model": ErrorBody, "description": "what POST /v1/schedule rejects; nothing stored"},
        503: _E503,
    },
    openapi_extra=CSV_STORE_OPENAPI,
    route_class_override=CsvOrJSONRoute,  # a JSON body or a text/csv trajectory
)


@router.get(
    "",
    operation_id="list_schedules",
    summary="Stored schedules, newest first",
    response_model=ScheduleList,
    responses={
        404: {"model": ErrorBody, "description": "after names no stored schedule"},
        422: _E422,
        503: _E503,
    },  # fmt: skip
)
async def list_schedules_route(
    schedules: SchedulesDep,
    robot: Annotated[
        str | None, Query(pattern=NAME_PATTERN, description="only those of this robot profile")
    ] = None,
    label: Annotated[
        str | None, Query(min_length=1, max_length=LABEL_MAX, description="only this label")
    ] = None,
    limit: Annotated[int, Query(ge=1, le=500, description="most schedules on the page")] = 50,
    after: Annotated[
        str | None,
        Query(max_length=200, description="the last id of the previous page (its 'next')"),
    ] = None,
) -> Response:
    """Newest first, keyset-paginated: ``next`` is the same query after the last one here,
    so no schedule is repeated or skipped when others are stored meanwhile."""
    content = await run_in_threadpool(
        functools.partial(
            list_schedules, schedules, robot=robot, label=label, limit=limit, after=after
        )
    )
    return Response(content, media_type="application/json")


@router.get(
    "/{schedule_id}",
    operation_id="get_schedule",
    summary="A stored schedule: its summary, meta, label and canonical request",
    response_model=StoredSchedule,
    responses={
        200: {"headers": _ETAG, "description": "the stored schedule"},
        304: {"description": "If-None-Match names its ETag"},
        404: _E404,
        422: _E422,
        503: _E503,
    },  # fmt: skip
)
async def get_schedule_route(
    schedule_id: IdPath,
    schedules: SchedulesDep,
    if_none_match: Annotated[str | None, Header(description="an ETag of it: 304")] = None,
) -> Response:
    """Immutable: the same bytes every time (no request id in it), ``ETag`` ``"<id>"``."""
    content = await run_in_threadpool(get_schedule, schedules, schedule_id)
    etag = f'"{schedule_id}"'
    headers = {"ETag": etag, "Cache-Control": "public, max-age=86400"}
    if if_none_match is not None and etag in [t.strip() for t in if_none_match.split(",")]:
        return Response(status_code=304, headers=headers)
    return Response(content, media_type="application/json", headers=headers)


@router.delete(
    "/{schedule_id}",
    operation_id="delete_schedule",
    summary="Delete a stored schedule",
    status_code=204,
    response_class=Response,
    responses={404: _E404, 422: _E422, 503: _E503},
)
async def delete_schedule_route(schedule_id: IdPath, schedules: SchedulesDep) -> Response:
    """Gone: its id and its pages answer 404 ``unknown_schedule`` from now on (the same
    request stored again gets the same id back)."""
    await run_in_threadpool(delete_schedule, schedules, schedule_id)
    return Response(status_code=204)


@router.get(
    "/{schedule_id}/setpoints",
    operation_id="get_schedule_setpoints",
    summary="A page of a stored schedule's fixed-period setpoints (JSON or the cam table)",
    response_model=StoredSetpointsPage,
    responses={
        200: {
            "headers": {
                **_ETAG,
                "Link": {"description": 'the next page: rel="next"', "schema": {"type": "string"}},
            },
            "content": {"text/csv": _CAM},
            "description": "the page: JSON, or with Accept: text/csv the cam table of its ticks",
        },
        304: {"description": "If-None-Match names its ETag"},
        404: _E404,
        413: {"model": ErrorBody, "description": "more ticks than the service's sample limit"},
        422: {
            "model": ErrorBody,
            "description": "bad period, samples, fields, decimals, "
            "offset, limit or max_bytes (too small for one tick: the size one needs)",
        },
        503: _E503,
    },  # fmt: skip
)
async def get_schedule_setpoints_route(
    schedule_id: IdPath,
    settings: SettingsDep,
    schedules: SchedulesDep,
    period: Annotated[
        float | None,
        Query(
            gt=0.0,
            description="tick spacing (s), dividing the cycle time; default the stored output's",
        ),
    ] = None,  # fmt: skip
    samples: Annotated[
        int | None, Query(ge=2, description="number of ticks instead of a period")
    ] = None,
    fields: Annotated[
        str | None,
        Query(
            description="comma-separated subset of poses, psi, psi_dot, psi_ddot, torque; "
            "default the stored output's, else psi,psi_dot,torque"
        ),
    ] = None,  # fmt: skip
    decimals: Annotated[int | None, Query(ge=0, le=17, description="round every number")] = None,
    offset: Annotated[int, Query(ge=0, le=2**31 - 1, description="the page's first tick")] = 0,
    limit: Annotated[int | None, Query(ge=1, le=2**31 - 1, description="most ticks")] = None,
    max_bytes: Annotated[
        int | None,
        Query(
            ge=MIN_PAGE_BYTES,
            le=2**31 - 1,
            description="the page holds as many whole ticks as fit in this many bytes",
        ),
    ] = None,  # fmt: skip
    accept: Annotated[str | None, Header(include_in_schema=False)] = None,
    if_none_match: Annotated[str | None, Header(description="an ETag of it: 304")] = None,
) -> Response:
    """Resampled from the stored schedule (never re-solved) at ``period`` (or ``samples``):
    the same header and rows as ``POST /v1/schedule`` gives with the same ``output``. Every
    page says where the next starts (JSON ``next_offset``, the cam table's
    ``# page.next_offset`` line, a ``Link: <...>; rel="next"`` header); every cam-table page
    is a whole table of its ticks, and the pages' rows concatenate to the whole table's. A
    page is immutable: the same bytes from any replica at any time (``ETag``, 304)."""
    csv = choose_media(accept, has_output=True) == "csv"
    q = PageQuery(
        period=period, samples=samples,
        fields=None if fields is None else [f.strip() for f in fields.split(",")],
        decimals=decimals, offset=offset, limit=limit, max_bytes=max_bytes,
    )  # fmt: skip
    body, headers = await run_in_threadpool(
        functools.partial(
            setpoints_page_of, schedules, schedule_id, q, csv=csv,
            max_samples=settings.max_samples, if_none_match=if_none_match,
        )
    )  # fmt: skip
    if body is None:
        return Response(status_code=304, headers=headers)
    return Response(body, media_type=CSV_MEDIA if csv else "application/json", headers=headers)
