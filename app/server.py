"""``serve()``: start uvicorn from the settings (``make run``, ``python -m app``)."""

from __future__ import annotations

import logging
import logging.config
import os
import sys
import tempfile

import uvicorn

from .core.logs import logging_config
from .core.settings import Settings, get_settings

__all__ = ["serve", "uvicorn_options"]


def uvicorn_options(settings: Settings) -> dict[str, object]:
    """Keyword arguments of :func:`uvicorn.run` for these settings."""
    return {
        "factory": True,
        "host": settings.host,
        "port": settings.port,
        "workers": settings.workers,
        "log_level": settings.log_level,
        "log_config": logging_config(settings.log_format, settings.log_level),
        # the access line is the service's own (app.core.telemetry: with the request id)
        "access_log": False,
        "proxy_headers": True,
        "server_header": False,
    }


def serve() -> int:
    """Run the service until interrupted; prints where the docs are. Returns an exit code."""
    settings = get_settings()
    if settings.workers > 1 and not os.environ.get("PROMETHEUS_MULTIPROC_DIR"):
        # the workers write their metrics here and /metrics sums them (app.core.metrics);
        # a fresh directory per start, so that no old counts are summed in
        os.environ["PROMETHEUS_MULTIPROC_DIR"] = tempfile.mkdtemp(prefix="pmc-metrics-")
    options = uvicorn_options(settings)
    logging.config.dictConfig(options["log_config"])  # type: ignore[arg-type]
    logging.getLogger("app").info(
        "PMC trajectory service: docs at %s, console at %s (%d worker(s); Ctrl-C stops)",
        settings.docs_url,
        settings.docs_url.removesuffix("/docs") + "/console",
        settings.workers,
    )
    uvicorn.run("app.main:create_app", **options)  # type: ignore[arg-type]
    return 0


if __name__ == "__main__":
    sys.exit(serve())
