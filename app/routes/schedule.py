"""``POST /v1/schedule``: velocity scheduling of a trajectory (eq. 1-2)."""

from __future__ import annotations

from collections.abc import Callable, Coroutine, Mapping
from typing import Annotated, Any, Literal

import orjson
from fastapi import APIRouter, Body, Query, Request
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from pmc_core.io.csv import CsvError, parse_csv, rows_trajectory
from pmc_core.units import ANGLE_TO_RAD, LENGTH_TO_M

from ..deps import SettingsDep
from ..errors import ApiError
from ..routing import FastJSONRoute
from ..schemas import (
    SCHEDULE_EXAMPLES,
    ErrorBody,
    ScheduleRequest,
    ScheduleResponse,
    ScheduleSummary,
)
from ..service import release_task, run_schedule

#: Query parameters of a ``text/csv`` body (a JSON body has these fields in itself).
CSV_OPTIONS = ("basis", "cycle_time", "gain", "payload")
#: Every query parameter of a ``text/csv`` body; a JSON body with one of them is a 422 (it
#: was silently ignored: a PLC sending ``?payload=0.5`` got the answer without payload).
CSV_QUERY = frozenset({"length_unit", "angle_unit", *CSV_OPTIONS})
#: OpenAPI of the CSV body and its query parameters.
CSV_OPENAPI: dict[str, Any] = {
    "requestBody": {
        "content": {
            "text/csv": {
                "schema": {
                    "type": "string",
                    "description": "header t,x,y,z,phi, then one sample a "
                    "line (t in s; units by length_unit, angle_unit); # lines are comments",
                },
                "example": "t,x,y,z,phi\n0.0,0.15,0.362132,-0.45,0.0\n...",
            }
        }
    },
    "parameters": [
        {
            "name": "length_unit",
            "in": "query",
            "required": False,
            "description": "text/csv bodies only (422 with a JSON body): unit of x, y, z",
            "schema": {"type": "string", "enum": ["m", "mm"], "default": "m"},
        },
        {
            "name": "angle_unit",
            "in": "query",
            "required": False,
            "description": "text/csv bodies only (422 with a JSON body): unit of phi (and of "
            "the answer's angles)",
            "schema": {"type": "string", "enum": ["rad", "deg"], "default": "rad"},
        },
    ]
    + [
        {
            "name": name,
            "in": "query",
            "required": False,
            "description": f"text/csv bodies only (422 with a JSON body): as the JSON body's "
            f"'{name}'",
            "schema": {"type": "string" if name == "basis" else "number"},
        }
        for name in CSV_OPTIONS
    ],
}


def csv_body(data: bytes, query: Mapping[str, str]) -> dict[str, Any]:
    """The JSON body of a ``text/csv`` request: trajectory from the CSV (checked, errors with
    the line), units and options from the query; critical points 'auto'."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CsvError(f"not UTF-8 text ({exc.reason})", line=None, source="body") from None
    units = {"length": query.get("length_unit", "m"), "angle": query.get("angle_unit", "rad")}
    if units["length"] not in LENGTH_TO_M or units["angle"] not in ANGLE_TO_RAD:
        raise CsvError(
            f"length_unit must be m|mm and angle_unit rad|deg, got {units}",
            line=None,
            source="query",
            field="units",
        )
    times, poses, lines = parse_csv(text, source="body")  # as written, in the request units
    lf, af = LENGTH_TO_M[units["length"]], ANGLE_TO_RAD[units["angle"]]
    rows_trajectory(times, poses * [lf, lf, lf, af], lines, source="body")  # line numbers
    body: dict[str, Any] = {"trajectory": {"times": times, "poses": poses}, "units": units}
    for name in CSV_OPTIONS:
        if name in query:
            value: Any = query[name]
            try:
                value = value if name == "basis" else float(value)
            except ValueError:
                pass  # the schema's own error names the field
            body[name] = value
    return body


def json_body_query(query: Mapping[str, str]) -> None:
    """422 when a query parameter of ``text/csv`` bodies comes with a JSON body."""
    for name in query:
        if name in CSV_QUERY:
            raise ApiError(
                422, "invalid_request",
                f"{name}: query parameter for text/csv bodies only; a JSON body carries "
                f"{'units' if name.endswith('_unit') else name} as a field of the body",
                {"field": name, "in": "query", "type": "csv_only"},
            )  # fmt: skip


class CsvOrJSONRoute(FastJSONRoute):
    """JSON bodies as :class:`FastJSONRoute` parses them; a ``text/csv`` body becomes the same
    JSON body (:func:`csv_body`) before validation, so both take one path from there."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def csv_or_json_handler(request: Request) -> Response:
            ctype = request.headers.get("content-type", "").split(";")[0].strip().lower()
            if ctype != "text/csv":
                json_body_query(request.query_params)
                return await handler(request)
            doc = await run_in_threadpool(csv_body, await request.body(), request.query_params)
            payload = orjson.dumps(doc, option=orjson.OPT_SERIALIZE_NUMPY)
            scope = dict(request.scope)
            scope["headers"] = [
                (k, v)
                for k, v in request.scope["headers"]
                if k not in (b"content-type", b"content-length")
            ] + [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(payload)).encode()),
            ]

            async def receive() -> dict[str, Any]:
                return {"type": "http.request", "body": payload, "more_body": False}

            return await handler(Request(scope, receive))

        return csv_or_json_handler


router = APIRouter(tags=["scheduling"], route_class=CsvOrJSONRoute)


@router.post(
    "/schedule",
    operation_id="schedule_trajectory",
    summary="Schedule the velocity along a trajectory",
    response_model=ScheduleResponse | ScheduleSummary,
    responses={
        413: {"model": ErrorBody, "description": "body or sample count over the limit"},
        422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
    },
    openapi_extra=CSV_OPENAPI,
)
async def schedule_trajectory(
    body: Annotated[ScheduleRequest, Body(openapi_examples=SCHEDULE_EXAMPLES)],
    settings: SettingsDep,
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
        run_schedule, body, max_samples=settings.max_samples, summary=include == "summary"
    )
    return Response(
        content, media_type="application/json", background=release_task(len(body.trajectory.times))
    )
