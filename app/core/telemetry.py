"""What ties a request together: its id, its W3C ``traceparent``, its sample count, its log
line and its metrics.

:class:`TelemetryMiddleware` is the outermost middleware. For each HTTP request it

- takes the client's ``X-Request-ID`` when it is valid (1-128 characters of
  ``[A-Za-z0-9._:-]``), else makes a new one (32 hex digits), and answers it in the
  ``X-Request-ID`` header of every answer, errors and 401/413 included;
- accepts a valid ``traceparent`` header (it is logged, never answered);
- keeps both in a :class:`RequestInfo` in a context variable, which the thread-pool work of
  the request inherits: the log filter of :mod:`app.core.logs` puts the id on every log line
  of the request, :func:`app.core.errors.error_body` into ``detail.request_id``, and the
  services note the request's sample count on it;
- times the request into :class:`~app.core.metrics.Metrics` and writes one access-log line
  (``pmc.access``: method, route, status, duration_ms, samples, client).
"""

from __future__ import annotations

import logging
import time
import uuid

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .context import (
    RequestInfo,
    enter_request,
    install_log_records,
    leave_request,
    valid_request_id,
    valid_traceparent,
)
from .errors import unexpected_error
from .metrics import Metrics, route_label

__all__ = ["TelemetryMiddleware"]

access_log = logging.getLogger("pmc.access")


def _client(scope: Scope) -> str | None:
    client = scope.get("client")
    return f"{client[0]}:{client[1]}" if client else None


class TelemetryMiddleware:
    """Request id, access log and metrics of every HTTP request (pure ASGI, outermost)."""

    def __init__(self, app: ASGIApp, metrics: Metrics | None, access: bool = True) -> None:
        install_log_records()
        self.app = app
        self.metrics = metrics
        self.access = access

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        given = trace = None
        for name, value in scope.get("headers", ()):
            if name == b"x-request-id":
                given = value.decode("latin-1")
            elif name == b"traceparent":
                trace = value.decode("latin-1").strip().lower()
        rid = given if given is not None and valid_request_id(given) else uuid.uuid4().hex
        info = RequestInfo(rid, trace if valid_traceparent(trace) else None)
        header = (b"x-request-id", rid.encode("ascii"))
        status = 500
        started = False
        start = time.perf_counter()

        async def send_wrapper(message: Message) -> None:
            nonlocal status, started
            if message["type"] == "http.response.start":
                status, started = int(message["status"]), True
                message["headers"] = [*message.get("headers", ()), header]
            await send(message)

        token = enter_request(info)
        gauge = self.metrics.in_progress if self.metrics is not None else None
        if gauge is not None:
            gauge.inc()
        try:
            try:
                await self.app(scope, receive, send_wrapper)
            except Exception as exc:  # a bug: answered here, where the request id is known
                if started:
                    raise
                response = unexpected_error(
                    str(scope.get("method", "")), str(scope.get("path", "")), exc
                )
                await response(scope, receive, send_wrapper)
        finally:
            seconds = time.perf_counter() - start
            method = str(scope.get("method", "GET"))
            route = route_label(scope)
            if self.metrics is not None and gauge is not None:
                gauge.dec()
                self.metrics.observe(method, route, status, seconds, info.samples)
            if self.access:
                access_log.info(
                    "%s %s %d %.2f ms",
                    method,
                    route,
                    status,
                    seconds * 1e3,
                    extra={
                        "method": method,
                        "route": route,
                        "path": scope.get("path"),
                        "status": status,
                        "duration_ms": round(seconds * 1e3, 3),
                        "samples": info.samples,
                        "client": _client(scope),
                    },
                )
            leave_request(token)
