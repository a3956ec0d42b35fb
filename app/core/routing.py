"""The route classes of the JSON routes, and the ``text/csv`` body they may also take.

:class:`FastJSONRoute` parses JSON bodies with orjson (3x faster than ``json`` on large pose
arrays). Bodies orjson rejects are re-read by :mod:`json`, which also accepts the ``NaN`` /
``Infinity`` tokens Python clients write, so that such samples reach the library's check and
get its error naming the sample index instead of a bare decode error.

:class:`CsvOrJSONRoute` (``/v1/schedule`` and the plot routes) also takes a ``text/csv`` body
(a PLC log, a spreadsheet export): it becomes the same JSON body before validation
(:func:`csv_body`); :data:`CSV_OPENAPI` documents it on each route that takes it.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Coroutine, Mapping
from typing import Any

import orjson
from fastapi import Request, Response
from fastapi.routing import APIRoute
from starlette.concurrency import run_in_threadpool

from pmc_core.io.csv import CsvError, parse_csv, rows_trajectory
from pmc_core.units import ANGLE_TO_RAD, LENGTH_TO_M, pose_scale

from .errors import ApiError

__all__ = [
    "CSV_OPENAPI",
    "CSV_OPTIONS",
    "CSV_QUERY",
    "CsvOrJSONRoute",
    "FastJSONRoute",
    "csv_body",
    "json_body_query",
]


class _FastJSONRequest(Request):
    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            body = await self.body()
            try:
                self._json = orjson.loads(body)
            except orjson.JSONDecodeError as strict:  # a json.JSONDecodeError: 422
                try:
                    self._json = json.loads(body)  # NaN, Infinity; raises JSONDecodeError
                except json.JSONDecodeError:
                    raise
                except (ValueError, RecursionError):  # not UTF-8, too deep, int too long
                    raise strict from None  # orjson's message says why
        return self._json


class FastJSONRoute(APIRoute):
    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def fast_json_handler(request: Request) -> Response:
            return await handler(_FastJSONRequest(request.scope, request.receive))

        return fast_json_handler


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
    scale = pose_scale(units["length"], units["angle"])
    rows_trajectory(times, poses * scale, lines, source="body")  # checked, with line numbers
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
