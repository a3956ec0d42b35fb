"""Logging of the service: one JSON object per line on stdout (``PMC_LOG_FORMAT=json``, the
Docker image's), or plain text (``text``, ``make run``'s), uvicorn's own loggers included.

:func:`logging_config` is the :func:`logging.config.dictConfig` that :func:`app.server.serve`
hands to uvicorn, which applies it in every worker process before it builds the app.

Every record carries ``request_id`` (and ``traceparent``, when the client sent one) of the
request it was logged for (:mod:`app.core.telemetry`), so one id finds every line of a
request: its access line, its warnings and the traceback of a 500. JSON lines come from
``python-json-logger``; their keys: ``time``, ``level``, ``logger``, ``message``,
``request_id``, and on access lines ``method``, ``route``, ``path``, ``status``,
``duration_ms``, ``samples``, ``client``; a traceback is ``exc_info``.
"""

from __future__ import annotations

import logging
from typing import Any, Literal

from .context import current_request

__all__ = ["LogFormat", "RequestIdFilter", "TextFormatter", "logging_config"]

LogFormat = Literal["json", "text"]


class RequestIdFilter(logging.Filter):
    """Makes sure a record has ``request_id`` (records made before
    :func:`app.core.telemetry.install_log_records` ran, by uvicorn at startup, have none)."""

    def filter(self, record: logging.LogRecord) -> bool:
        if not hasattr(record, "request_id"):
            info = current_request()
            record.request_id = info.request_id if info is not None else None
        return True


class TextFormatter(logging.Formatter):
    """``time level logger [request_id] message``; ``-`` outside a request."""

    def format(self, record: logging.LogRecord) -> str:
        if getattr(record, "request_id", None) is None:
            record.request_id = "-"
        return super().format(record)


def logging_config(fmt: LogFormat = "text", level: str = "info") -> dict[str, Any]:
    """The dictConfig of the service's loggers (``app``, ``pmc``, ``uvicorn``...) in ``fmt``."""
    numeric = "DEBUG" if level in ("debug", "trace") else level.upper()
    formatter: dict[str, Any]
    if fmt == "json":
        formatter = {
            "()": "pythonjsonlogger.orjson.OrjsonFormatter",
            "fmt": "%(levelname)s %(name)s %(message)s %(request_id)s",
            "rename_fields": {"levelname": "level", "name": "logger"},
            "timestamp": "time",
        }
    else:
        formatter = {
            "()": "app.core.logs.TextFormatter",
            "fmt": "%(asctime)s %(levelname)s %(name)s [%(request_id)s] %(message)s",
        }
    logger = {"handlers": ["stdout"], "level": numeric, "propagate": False}
    return {
        "version": 1,
        "disable_existing_loggers": False,
        "filters": {"request_id": {"()": "app.core.logs.RequestIdFilter"}},
        "formatters": {"pmc": formatter},
        "handlers": {
            "stdout": {
                "class": "logging.StreamHandler",
                "stream": "ext://sys.stdout",
                "formatter": "pmc",
                "filters": ["request_id"],
            }
        },
        "loggers": {
            "app": logger,
            "pmc": logger,
            "pmc_core": logger,
            "uvicorn": logger,
            "uvicorn.error": {"level": numeric, "propagate": True},
            "uvicorn.access": {"handlers": [], "level": "WARNING", "propagate": False},
        },
    }
