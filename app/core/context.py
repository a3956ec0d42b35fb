"""The request being served, in a context variable: its id, its ``traceparent`` and what
the services learn about it (its sample count). The thread-pool work of a request inherits
it; :mod:`app.core.telemetry` sets it, :func:`app.core.errors.error_body` and every log
record (:func:`install_log_records`) read it."""

from __future__ import annotations

import logging
import re
import time
from contextvars import ContextVar, Token
from dataclasses import dataclass, field

__all__ = [
    "REQUEST_ID_HEADER",
    "RequestInfo",
    "current_request",
    "enter_request",
    "install_log_records",
    "leave_request",
    "note_samples",
    "valid_request_id",
    "valid_traceparent",
]

REQUEST_ID_HEADER = "X-Request-ID"
_REQUEST_ID = re.compile(r"[A-Za-z0-9._:-]{1,128}")
_TRACEPARENT = re.compile(r"[0-9a-f]{2}-[0-9a-f]{32}-[0-9a-f]{16}-[0-9a-f]{2}")


@dataclass
class RequestInfo:
    """The request being served (mutable: the services add what they learn)."""

    request_id: str
    traceparent: str | None = None
    samples: int | None = None
    #: :func:`time.perf_counter` when the request arrived
    started: float = field(default_factory=time.perf_counter)


_current: ContextVar[RequestInfo | None] = ContextVar("pmc_request", default=None)


def current_request() -> RequestInfo | None:
    """The request this code runs for (None outside a request)."""
    return _current.get()


def note_samples(samples: int) -> None:
    """Record the request's trajectory sample count (for its log line and metrics)."""
    info = _current.get()
    if info is not None:
        info.samples = samples


def install_log_records() -> None:
    """Make every log record carry ``request_id`` (and ``traceparent``) of the request it is
    logged for, whatever handler formats it (uvicorn's, pytest's or
    :mod:`app.core.logs`'): the record factory adds them. Idempotent."""
    previous = logging.getLogRecordFactory()
    if getattr(previous, "_pmc", False):
        return

    def factory(*args: object, **kwargs: object) -> logging.LogRecord:
        record = previous(*args, **kwargs)
        info = _current.get()
        record.request_id = info.request_id if info is not None else None
        if info is not None and info.traceparent is not None:
            record.traceparent = info.traceparent
        return record

    factory._pmc = True  # type: ignore[attr-defined]
    logging.setLogRecordFactory(factory)


def valid_request_id(value: str | None) -> bool:
    return value is not None and _REQUEST_ID.fullmatch(value) is not None


def valid_traceparent(value: str | None) -> bool:
    return value is not None and _TRACEPARENT.fullmatch(value) is not None


def enter_request(info: RequestInfo) -> Token[RequestInfo | None]:
    return _current.set(info)


def leave_request(token: Token[RequestInfo | None]) -> None:
    _current.reset(token)
