"""The one place where errors become HTTP responses with the body ``{code, message, detail}``.

- :class:`pmc_core.PmcError` (bad data, unreachable pose, bad option) -> 422, naming the request
  field (``trajectory.poses``, ``robot.tau_max``, ...), the sample index and the limb; one
  that is also a :class:`TimeoutError` (a spent compute budget,
  ``pmc_core.topp.ComputeLimitError``) -> 504, same body (:func:`pmc_status`);
- request validation (pydantic) -> 422, same body;
- :class:`ApiError` (401, 413, ...) -> its status;
- Starlette's HTTP errors (404, 405) -> JSON with the same body;
- anything else -> 500 with a generic body; the traceback is logged, never sent.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Mapping
from dataclasses import fields
from typing import Any

import orjson
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import Response
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import Match

from pmc_core import PmcError, PMCParameters

from .context import current_request

__all__ = [
    "LOG_FIELD_PATHS",
    "ApiError",
    "api_field",
    "error_body",
    "error_response",
    "install_error_handlers",
    "pmc_error_detail",
    "pmc_status",
    "relocate",
    "unexpected_error",
    "validation_detail",
]

log = logging.getLogger("app")

_ROBOT_FIELDS = frozenset(f.name for f in fields(PMCParameters))
# Library argument names -> where they sit in the request.
_FIELD_PATHS = {
    "poses": "trajectory.poses",
    "motors": "trajectory.motors",
    "times": "trajectory.times",
    "payload": "payload",
}
#: The same for a motor log (``POST /v1/robots/{name}/identify``): the arguments of
#: :func:`pmc_core.identify` (``times`` is the log's here, not a trajectory's).
LOG_FIELD_PATHS = {
    "times": "log.times",
    "psi": "log.motors",
    "torque": "log.torques",
    "cutoff_hz": "cutoff_hz",
}
_SHAPE_FIELDS = frozenset({"trajectory.poses", "log.motors", "log.torques", "motion.points"})
_HTTP_CODES = {
    400: "bad_request",
    401: "unauthorized",
    403: "forbidden",
    404: "not_found",
    405: "method_not_allowed",
    406: "not_acceptable",
    413: "payload_too_large",
    415: "unsupported_media_type",
}


_METHODS = ("GET", "HEAD", "POST", "PUT", "PATCH", "DELETE")


class ApiError(Exception):
    """An error the service itself raises, with its HTTP status."""

    def __init__(
        self,
        status: int,
        code: str,
        message: str,
        detail: dict[str, Any] | None = None,
        headers: dict[str, str] | None = None,
    ):
        super().__init__(message)
        self.status = status
        self.code = code
        self.message = message
        self.detail = detail or {}
        self.headers = headers


def api_field(name: str | None) -> str | None:
    """Request path of a library name (``poses`` -> ``trajectory.poses``, ``G`` -> ``robot.G``)."""
    if name is None:
        return None
    if name in _FIELD_PATHS:
        return _FIELD_PATHS[name]
    if name in _ROBOT_FIELDS:
        return f"robot.{name}"
    return name


def relocate(exc: PmcError, paths: Mapping[str, str]) -> PmcError:
    """``exc`` with its field (and the message's leading name) moved to the request path
    ``paths`` gives it, for a route whose body does not use :data:`_FIELD_PATHS`' places:
    ``psi[12]: NaN or inf`` becomes ``log.motors[12]: NaN or inf``. Raise the result."""
    name = exc.field
    if name is None or name not in paths:
        return exc
    where = paths[name]
    exc.field = where
    if exc.message.startswith(name) and exc.message[len(name) : len(name) + 1] in (":", "[", ","):
        exc.message = where + exc.message[len(name) :]
        exc.args = (exc.message,)
    return exc


def error_body(code: str, message: str, detail: dict[str, Any] | None = None) -> dict[str, Any]:
    """The one error body; ``detail.request_id`` is the request's (:mod:`.telemetry`)."""
    detail = dict(detail or {})
    info = current_request()
    if info is not None:
        detail["request_id"] = info.request_id
    return {"code": code, "message": message, "detail": detail}


def _dumps(body: dict[str, Any]) -> bytes:
    try:
        return orjson.dumps(body)
    except TypeError:  # an int beyond 64 bits echoed from the request (?samples=10**30)
        return json.dumps(body, default=str).encode("utf-8")


def error_response(
    status: int,
    code: str,
    message: str,
    detail: dict[str, Any] | None = None,
    headers: dict[str, str] | None = None,
) -> Response:
    return Response(
        _dumps(error_body(code, message, detail)),
        status_code=status,
        media_type="application/json",
        headers=headers,
    )


def pmc_status(exc: PmcError) -> int:
    """HTTP status of a library error, by the builtin it also is: a :class:`TimeoutError`
    (the compute budget ran out) is 504, anything else is invalid input, 422. Keyed on the
    builtin so that the app need not import the heavy module that defines the error."""
    return 504 if isinstance(exc, TimeoutError) else 422


def pmc_error_detail(exc: PmcError) -> dict[str, Any]:
    detail = dict(exc.to_detail())
    if "field" in detail:
        detail["field"] = api_field(str(detail["field"]))
    return detail


def _is_tag(part: object) -> bool:
    # pydantic names union members in ``loc`` ("literal['auto']", "list[CriticalPoint]")
    return isinstance(part, str) and ("[" in part or "(" in part)


def validation_detail(errors: list[dict[str, Any]]) -> tuple[str, dict[str, Any]]:
    """Message and detail of a pydantic validation failure; the deepest error leads.

    ``detail.field`` is the request field up to the first list index (``trajectory.poses``),
    ``detail.index`` that index (the sample), ``detail.path`` the full location.
    """
    cleaned = []
    for err in errors:
        loc = [p for p in err.get("loc", ()) if not _is_tag(p)]
        where = "body"
        if loc and loc[0] in ("body", "query", "path", "header"):
            where, loc = str(loc[0]), loc[1:]
        if err.get("type") == "json_invalid":
            ctx = err.get("ctx") or {}
            pos = loc[0] if loc and isinstance(loc[0], int) else None
            reason = str(ctx.get("error", "")) if isinstance(ctx, dict) else ""
            message = "body: invalid JSON" + (f" at character {pos}" if pos is not None else "")
            message += f" ({reason})" if reason else ""
            return message, {"field": "body", "type": "json_invalid", "position": pos}
        first_int = next((i for i, p in enumerate(loc) if isinstance(p, int)), len(loc))
        field = ".".join(str(p) for p in loc[:first_int]) or where
        path = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc).lstrip(".")
        cleaned.append(
            {
                "where": where,
                "field": field,
                "path": path or where,
                "depth": len(loc),
                "index": loc[first_int] if first_int < len(loc) else None,
                "type": str(err.get("type", "invalid")),
                "msg": str(err.get("msg", "invalid")),
            }
        )
    if not cleaned:
        return "invalid request", {}
    lead = max(cleaned, key=lambda e: int(e["depth"] or 0))
    detail: dict[str, Any] = {"field": lead["field"], "path": lead["path"], "type": lead["type"]}
    if lead["index"] is not None:
        detail["index"] = lead["index"]
    if lead["where"] != "body":
        detail["in"] = lead["where"]
    detail["errors"] = [
        {"path": e["path"], "type": e["type"], "msg": e["msg"]} for e in cleaned[:20]
    ]
    return f"{lead['path']}: {lead['msg']}", detail


def _validation_code(detail: dict[str, Any]) -> str:
    t = detail.get("type", "")
    if t == "json_invalid":
        return "invalid_json"
    if detail.get("field") in _SHAPE_FIELDS and t in ("too_short", "too_long"):
        return "invalid_shape"
    if t == "missing":
        return "missing_field"
    if t == "extra_forbidden":
        return "unknown_field"
    return "invalid_request"


async def _on_pmc_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, PmcError)
    return error_response(pmc_status(exc), exc.code, exc.message, pmc_error_detail(exc))


async def _on_validation_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, RequestValidationError)
    message, detail = validation_detail(list(exc.errors()))
    return error_response(422, _validation_code(detail), message, detail)


async def _on_api_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, ApiError)
    return error_response(exc.status, exc.code, exc.message, exc.detail, exc.headers)


def _allowed_methods(request: Request) -> str:
    """``Allow`` of a 405: every method some route takes on the path. Starlette names only
    the first route's, and a path with one route per method (``/v1/robots/{name}``) has
    more; each method is probed with the routes' own ``matches``."""
    allowed = []
    for method in _METHODS:
        probe = {**request.scope, "method": method}
        if any(route.matches(probe)[0] == Match.FULL for route in request.app.router.routes):
            allowed.append(method)
    return ", ".join(allowed)


async def _on_http_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, StarletteHTTPException)
    headers = dict(exc.headers) if exc.headers else None
    if exc.status_code == 405 and headers is not None and "Allow" in headers:
        headers["Allow"] = _allowed_methods(request) or headers["Allow"]
    code = _HTTP_CODES.get(exc.status_code, f"http_{exc.status_code}")
    if exc.status_code == 404:
        message = f"no route {request.method} {request.url.path}"
    elif exc.status_code == 405:
        message = f"method {request.method} not allowed on {request.url.path}"
    else:
        message = str(exc.detail) if isinstance(exc.detail, str) else code.replace("_", " ")
    return error_response(
        exc.status_code,
        code,
        message,
        {"path": request.url.path},
        headers,
    )


def unexpected_error(method: str, path: str, exc: BaseException) -> Response:
    """The 500 of a bug: the traceback to the log (under the request id), a generic body."""
    log.error("unhandled error on %s %s", method, path, exc_info=exc)
    return error_response(500, "internal_error", "internal server error; the error was logged")


async def _on_unexpected(request: Request, exc: Exception) -> Response:
    # reached only with PMC_TELEMETRY=false: else app.core.telemetry answers it, inside the
    # request's context (this handler runs in Starlette's outermost ServerErrorMiddleware)
    return unexpected_error(request.method, request.url.path, exc)


def install_error_handlers(app: FastAPI) -> None:
    app.add_exception_handler(PmcError, _on_pmc_error)
    app.add_exception_handler(RequestValidationError, _on_validation_error)
    app.add_exception_handler(ApiError, _on_api_error)
    app.add_exception_handler(StarletteHTTPException, _on_http_error)
    app.add_exception_handler(Exception, _on_unexpected)
