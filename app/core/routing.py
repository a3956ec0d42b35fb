"""The route classes of the JSON routes, and the ``text/csv`` body they may also take.

:class:`FastJSONRoute` parses JSON bodies with orjson (3x faster than ``json`` on large pose
arrays). Bodies orjson rejects are re-read by :mod:`json`, which also accepts the ``NaN`` /
``Infinity`` tokens Python clients write, so that such samples reach the library's check and
get its error naming the sample index instead of a bare decode error.

:class:`CsvOrJSONRoute` (``/v1/schedule`` and the plot routes) also takes a ``text/csv`` body
(a PLC log of poses ``t,x,y,z,phi`` or of motor angles ``t,psi1,psi2,psi3,psi4``, a
spreadsheet export): it becomes the same JSON body before validation (:func:`csv_body`);
:data:`CSV_OPENAPI` documents it on each route that takes it, and
:data:`CSV_OUTPUT_OPENAPI` the ``output`` options of ``/v1/schedule``'s in the query.
"""

from __future__ import annotations

import json
import math
import typing
from collections.abc import Callable, Coroutine, Mapping
from typing import Any, ClassVar

import orjson
from fastapi import Request, Response
from fastapi.routing import APIRoute
from pydantic import BaseModel
from starlette.concurrency import run_in_threadpool
from starlette.requests import ClientDisconnect

from pmc_core.io.csv import (
    MOTOR_CSV_HEADER,
    CsvError,
    motor_csv_trajectory,
    parse_csv,
    parse_motor_csv,
    rows_trajectory,
)
from pmc_core.units import ANGLE_TO_RAD, LENGTH_TO_M, pose_scale

from .arrays import parse_arrays
from .errors import ApiError
from .names import REF_PATTERN

__all__ = [
    "CLIENT_CLOSED",
    "CSV_BODY_FIELD",
    "CSV_DEFAULTS",
    "CSV_OPENAPI",
    "CSV_OPTIONS",
    "CSV_OUTPUT",
    "CSV_OUTPUT_OPENAPI",
    "CSV_QUERY",
    "CSV_STORE_OPENAPI",
    "CsvOrJSONRoute",
    "FastJSONRoute",
    "csv_body",
    "decode_csv",
    "json_body_query",
    "query_number",
]


class _FastJSONRequest(Request):
    #: ``trajectory`` fields parsed straight into arrays (:mod:`app.core.arrays`), if any
    arrays: Mapping[str, int | None] | None = None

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
            else:
                if self.arrays is not None:
                    parse_arrays(self._json, self.arrays)
        return self._json


def _parsed_arrays(annotation: Any) -> Mapping[str, int | None] | None:
    """The fields of the body's ``trajectory`` that parse into arrays: its model's
    ``parsed_arrays`` (:class:`app.schemas.common.TrajectoryInput`), else None."""
    model = _submodel(annotation)
    field = model.model_fields.get("trajectory") if model is not None else None
    sub = _submodel(field.annotation) if field is not None else None
    arrays = getattr(sub, "parsed_arrays", None)
    return arrays if isinstance(arrays, Mapping) else None


#: The status logged for a request whose client left before it was computed (nginx's
#: "client closed request"); nothing is sent, there is nobody to send it to.
CLIENT_CLOSED = 499


class FastJSONRoute(APIRoute):
    """JSON bodies parsed by orjson (the module docstring); a request whose client has gone
    before its body could be read is answered :data:`CLIENT_CLOSED` (to nobody).

    Before, FastAPI turned that ClientDisconnect into a 400 whose exception chain held the
    partial body in reference cycles, which the raised young-generation threshold of the
    workers (:data:`app.main.GC_YOUNG`) let pile up: 42 MB over 3000 disconnecting clients
    (bench/fault_test.py --only disconnect), now 2.4 MB."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()
        annotation = self.body_field.field_info.annotation if self.body_field else None
        request_class = type(
            "_BodyRequest", (_FastJSONRequest,), {"arrays": _parsed_arrays(annotation)}
        )
        has_body = self.body_field is not None

        async def fast_json_handler(request: Request) -> Response:
            req = request_class(request.scope, request.receive)
            if has_body:
                try:  # read here (the handler gets it from the request's cache), so that a
                    # client gone mid-upload is a 499 without FastAPI's 400 and exception chain
                    await req.body()
                except ClientDisconnect:
                    return Response(status_code=CLIENT_CLOSED)
            return await handler(req)

        return fast_json_handler


#: Query parameters of a ``text/csv`` body (a JSON body has these fields in itself).
CSV_OPTIONS = ("basis", "cycle_time", "gain", "payload", "robot")
#: Query parameters of a ``text/csv`` body that are the JSON body's ``output.<name>``
#: (``/v1/schedule``: the fixed-period setpoints; routes without ``output`` ignore them).
CSV_OUTPUT = ("period", "samples", "fields", "decimals", "offset", "limit")
#: Where each query parameter of a ``text/csv`` body sits in the JSON body.
CSV_BODY_FIELD: dict[str, tuple[str, ...]] = {
    "length_unit": ("units", "length"),
    "angle_unit": ("units", "angle"),
    **{name: (name,) for name in CSV_OPTIONS},
    **{name: ("output", name) for name in CSV_OUTPUT},
    "label": ("label",),  # POST /v1/schedules only (the routes without one skip it)
}
#: Every query parameter of a ``text/csv`` body.
CSV_QUERY = frozenset(CSV_BODY_FIELD)
#: Their defaults, for the text/csv body (said in the descriptions, not as schema defaults).
CSV_DEFAULTS = {"length_unit": "m", "angle_unit": "rad"}

# Why the spec gives these parameters no `default`: Swagger UI's "Try it out" and generated
# clients (openapi-python-client) send every query parameter that has one, so a JSON body came
# with ?length_unit=m&angle_unit=rad and, under the old rule (any of them beside a JSON body
# is a 422, because a parameter the server does not read must never be silently ignored),
# every call from the docs page failed. Now the defaults live in the descriptions, and with a
# JSON body a value that agrees with the body (or with the body's default) is accepted: it
# changes nothing, so nothing is ignored. A value that disagrees is still a 422 naming both
# the query parameter and the body field (:func:`json_body_query`).
_CSV_NOTE = (
    "With a JSON body: accepted when equal to the body's {field} (or its default), else 422."
)
#: OpenAPI of the CSV body and its query parameters.
CSV_OPENAPI: dict[str, Any] = {
    "requestBody": {
        "content": {
            "text/csv": {
                # binary: a file, which generators type (openapi-python-client: File)
                "schema": {
                    "type": "string",
                    "format": "binary",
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
            "description": "text/csv bodies: unit of x, y, z (m | mm; default m). "
            + _CSV_NOTE.format(field="units.length"),
            "schema": {"type": "string", "enum": ["m", "mm"]},
        },
        {
            "name": "angle_unit",
            "in": "query",
            "required": False,
            "description": "text/csv bodies: unit of phi and of the answer's angles (rad | "
            "deg; default rad). " + _CSV_NOTE.format(field="units.angle"),
            "schema": {"type": "string", "enum": ["rad", "deg"]},
        },
    ]
    + [
        {
            "name": name,
            "in": "query",
            "required": False,
            "description": f"text/csv bodies: as the JSON body's '{name}' (same default). "
            + _CSV_NOTE.format(field=f"'{name}'"),
            "schema": {"type": "string" if name == "basis" else "number"},
        }
        for name in CSV_OPTIONS
        if name != "robot"
    ]
    + [
        {
            "name": "robot",
            "in": "query",
            "required": False,
            "description": "text/csv bodies: the stored robot profile to compute for, by name "
            "('cell-7': its latest revision) or pinned ('cell-7@3'); default the built-in "
            "robot. " + _CSV_NOTE.format(field="'robot'"),
            # no example: Swagger UI's Try it out would send it beside every JSON body
            "schema": {"type": "string", "pattern": REF_PATTERN, "maxLength": 74},
        }
    ],
}


_OUTPUT_TYPES = {"period": "number", "samples": "integer", "decimals": "integer",
                 "offset": "integer", "limit": "integer", "fields": "string"}  # fmt: skip
#: OpenAPI of the ``output`` query parameters of a ``text/csv`` body (``/v1/schedule``).
CSV_OUTPUT_OPENAPI: dict[str, Any] = {
    **CSV_OPENAPI,
    "parameters": CSV_OPENAPI["parameters"]
    + [
        {
            "name": name,
            "in": "query",
            "required": False,
            "description": f"text/csv bodies: as the JSON body's 'output.{name}'"
            + (" (comma-separated, e.g. psi,psi_dot)" if name == "fields" else "")
            + "; any of them asks for setpoints. "
            + _CSV_NOTE.format(field=f"'output.{name}'"),
            "schema": {"type": _OUTPUT_TYPES[name]},
        }
        for name in CSV_OUTPUT
    ],
}


#: OpenAPI of ``POST /v1/schedules``' CSV body: that of ``/v1/schedule`` and the ``label``.
CSV_STORE_OPENAPI: dict[str, Any] = {
    **CSV_OUTPUT_OPENAPI,
    "parameters": CSV_OUTPUT_OPENAPI["parameters"]
    + [
        {
            "name": "label",
            "in": "query",
            "required": False,
            "description": "text/csv bodies: as the JSON body's 'label' (1-64 characters). "
            + _CSV_NOTE.format(field="'label'"),
            "schema": {"type": "string", "minLength": 1, "maxLength": 64},
        }
    ],
}


def _csv_header(text: str) -> tuple[str, ...]:
    """The lower-cased cells of the first line that is neither blank nor a comment."""
    for raw in text.splitlines():
        line = raw.strip().lstrip("\ufeff")
        if line and not line.startswith("#"):
            return tuple(c.strip().lower() for c in line.split(","))
    return ()


def _csv_trajectory(text: str, units: Mapping[str, Any]) -> dict[str, Any]:
    """The body's ``trajectory`` of a CSV, in the request's units as written: poses, or
    motor angles when the header is ``t,psi1,psi2,psi3,psi4``; checked with the library's
    defaults so that its errors name the CSV line."""
    if _csv_header(text) == MOTOR_CSV_HEADER:
        times, psi, _ = parse_motor_csv(text, source="body")  # as written
        motor_csv_trajectory(text, angle_unit=units["angle"], source="body")  # lines
        return {"times": times, "motors": psi}
    times, poses, lines = parse_csv(text, source="body")  # as written, in the request units
    scale = pose_scale(units["length"], units["angle"])
    rows_trajectory(times, poses * scale, lines, source="body")  # checked, with line numbers
    return {"times": times, "poses": poses}


def query_number(value: str, kind: type[float] | type[int] = float) -> Any:
    """A numeric query string as the JSON body would carry it. Unparsable strings stay
    strings, so that the schema's own error names the field; so do inf and nan, which the
    JSON hop would write as null, i.e. "the default", silently dropping the option."""
    try:
        number = kind(value)
    except ValueError:
        return value
    return number if math.isfinite(number) else value


def decode_csv(data: bytes) -> str:
    """A ``text/csv`` body's text (a BOM dropped); not UTF-8 is a :class:`CsvError`."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CsvError(f"not UTF-8 text ({exc.reason})", line=None, source="body") from None


def _query_value(name: str, value: str) -> Any:
    """A query string as the JSON body would carry it (:func:`query_number`)."""
    if name == "robot":  # a profile name: the body's own schema checks its pattern
        return value
    if name in ("basis", "fields"):
        return [f.strip() for f in value.split(",")] if name == "fields" else value
    return query_number(value, float if name in ("period", *CSV_OPTIONS) else int)


def csv_body(
    data: bytes, query: Mapping[str, str], *, output: bool = False, label: bool = False
) -> dict[str, Any]:
    """The JSON body of a ``text/csv`` request: trajectory from the CSV (checked, errors with
    the line), units and options from the query (``output``: also ``output.<name>`` from
    :data:`CSV_OUTPUT`; ``label``: the stored schedule's ``label``); critical points 'auto'."""
    text = decode_csv(data)
    units = {
        "length": query.get("length_unit", CSV_DEFAULTS["length_unit"]),
        "angle": query.get("angle_unit", CSV_DEFAULTS["angle_unit"]),
    }
    if units["length"] not in LENGTH_TO_M or units["angle"] not in ANGLE_TO_RAD:
        raise CsvError(
            f"length_unit must be m|mm and angle_unit rad|deg, got {units}",
            line=None,
            source="query",
            field="units",
        )
    body: dict[str, Any] = {"trajectory": _csv_trajectory(text, units), "units": units}
    for name in CSV_OPTIONS:
        if name in query:
            body[name] = _query_value(name, query[name])
    if output and any(name in query for name in CSV_OUTPUT):
        body["output"] = {n: _query_value(n, query[n]) for n in CSV_OUTPUT if n in query}
    if label and "label" in query:
        body["label"] = query["label"]
    return body


def _submodel(annotation: Any) -> type[BaseModel] | None:
    """The model class inside a field's annotation (``Output | None`` -> ``Output``)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _submodel(arg)
        if found is not None:
            return found
    return None


def _body_value(body: Any, model: type[BaseModel] | None, path: tuple[str, ...]) -> Any:
    """The value at ``path`` of a raw JSON body, or the model's default where it is absent
    (at any depth: ``output`` given without ``fields`` has the default fields)."""
    value: Any = body
    cls = model
    for depth, key in enumerate(path):
        field = cls.model_fields.get(key) if cls is not None else None
        if isinstance(value, dict) and key in value:
            value = value[key]
            cls = _submodel(field.annotation) if field is not None else None
            continue
        if field is None:
            return None
        default = field.get_default(call_default_factory=True)
        for sub in path[depth + 1 :]:
            default = getattr(default, sub, None)
        return default
    return value


def _agrees(query: str, body: Any) -> bool:
    if isinstance(body, bool):
        return query.lower() == str(body).lower()  # ?store=true beside "store": true
    if body is None:
        return False
    if isinstance(body, (int, float)):
        try:
            return float(query) == float(body)
        except ValueError:
            return False
    if isinstance(body, list):  # output.fields: comma-separated in the query
        return [f.strip() for f in query.split(",")] == body
    return query == body


def json_body_query(
    query: Any,
    body: Any = None,
    model: type[BaseModel] | None = None,
    fields: Mapping[str, tuple[str, ...]] = CSV_BODY_FIELD,
) -> None:
    """With a JSON body, a query parameter of ``text/csv`` bodies is accepted only when it
    agrees with the body's field (or its default): a 422 naming both when it conflicts, so
    that a parameter the server does not read is never silently ignored. ``fields`` maps
    the route's CSV query parameters to their places in the JSON body."""
    for name in sorted(fields):
        if name not in query:
            continue
        path = fields[name]
        values = query.getlist(name) if hasattr(query, "getlist") else [query[name]]
        where = ".".join(path)
        if len(values) > 1:
            raise ApiError(
                422, "invalid_request",
                f"{name}: given {len(values)} times in the query",
                {"field": name, "in": "query", "type": "repeated"},
            )  # fmt: skip
        value = _body_value(body, model, path)
        if not _agrees(values[0], value):
            raise ApiError(
                422, "invalid_request",
                f"{name}: query value {values[0]!r} conflicts with the JSON body's {where} "
                f"({value!r}); a JSON body carries {where} as a field of the body (the query "
                f"parameter is for text/csv bodies)",
                {"field": name, "in": "query", "type": "conflict", "body_field": where,
                 "query_value": values[0], "body_value": value},
            )  # fmt: skip


def _replayed(request: Request, body: bytes, content_type: bytes | None) -> Request:
    """A new request with ``body`` (already read from ``request``) and, if given, that
    content type."""
    scope = dict(request.scope)
    if content_type is not None:
        scope["headers"] = [
            (k, v)
            for k, v in request.scope["headers"]
            if k not in (b"content-type", b"content-length")
        ] + [(b"content-type", content_type), (b"content-length", str(len(body)).encode())]

    async def receive() -> dict[str, Any]:
        return {"type": "http.request", "body": body, "more_body": False}

    return Request(scope, receive)


class CsvOrJSONRoute(FastJSONRoute):
    """JSON bodies as :class:`FastJSONRoute` parses them; a ``text/csv`` body becomes the same
    JSON body (:func:`csv_body`) before validation, so both take one path from there.

    A subclass for another CSV format sets :attr:`csv_fields` (its query parameters and
    where each sits in the JSON body) and overrides :meth:`csv_document`."""

    csv_fields: ClassVar[Mapping[str, tuple[str, ...]]] = CSV_BODY_FIELD

    #: the body has ``output`` (``/v1/schedule``): the query may carry its fields too
    csv_output: bool = False
    #: the body has ``label`` (``/v1/schedules``): so may the query
    csv_label: bool = False

    def csv_document(self, data: bytes, query: Mapping[str, str]) -> dict[str, Any]:
        """The JSON body of a ``text/csv`` request (blocking: run in the thread pool)."""
        return csv_body(data, query, output=self.csv_output, label=self.csv_label)

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()
        annotation = self.body_field.field_info.annotation if self.body_field else None
        model: type[BaseModel] | None = (
            annotation
            if isinstance(annotation, type) and issubclass(annotation, BaseModel)
            else None
        )  # the body model: its defaults are what a query value must agree with
        self.csv_output = model is not None and "output" in model.model_fields
        self.csv_label = model is not None and "label" in model.model_fields
        # the CSV query parameters this route's body has (no output.* beside a compare body)
        fields = {
            name: path
            for name, path in self.csv_fields.items()
            if model is None or path[0] in model.model_fields
        }
        document = self.csv_document

        async def csv_or_json_handler(request: Request) -> Response:
            ctype = request.headers.get("content-type", "").split(";")[0].strip().lower()
            if ctype != "text/csv":
                if not any(name in request.query_params for name in fields):
                    return await handler(request)
                data = await request.body()
                try:
                    raw = orjson.loads(data)
                except orjson.JSONDecodeError:
                    try:  # NaN / Infinity tokens, as _FastJSONRequest reads them
                        raw = json.loads(data)
                    except (ValueError, RecursionError):
                        raw = None  # the handler answers the body's own decode error
                if raw is not None:
                    json_body_query(request.query_params, raw, model, fields)
                return await handler(_replayed(request, data, None))
            doc = await run_in_threadpool(document, await request.body(), request.query_params)
            payload = orjson.dumps(doc, option=orjson.OPT_SERIALIZE_NUMPY)
            return await handler(_replayed(request, payload, b"application/json"))

        return csv_or_json_handler
