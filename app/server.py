"""``serve()``: start uvicorn from the settings (``make run``, ``python -m app``)."""

from __future__ import annotations

import sys

import uvicorn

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
        "access_log": settings.access_log,
        "proxy_headers": True,
        "server_header": False,
    }


def serve() -> int:
    """Run the service until interrupted; prints where the docs are. Returns an exit code."""
    settings = get_settings()
    print(
        f"PMC trajectory service: docs at {settings.docs_url} "
        f"({settings.workers} worker(s); Ctrl-C stops)",
        flush=True,
    )
    uvicorn.run("app.main:create_app", **uvicorn_options(settings))  # type: ignore[arg-type]
    return 0


if __name__ == "__main__":
    sys.exit(serve())
