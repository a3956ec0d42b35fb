"""``/console``: the cell engineer's page (a motion in, its schedule as interactive plots out).

Static files of the package (``app/console/``: ``index.html`` and its ES modules, CSS and
the vendored uPlot under ``assets/``), served by the service itself so that the page works
offline next to the cell. The page calls only the public ``/v1`` API of the same origin
(with its "API key" field as ``X-API-Key`` when the service needs one); it is outside
``/v1``, so opening it needs no key, and outside the OpenAPI schema like ``/docs``.
"""

from __future__ import annotations

from functools import cache
from importlib.resources import files
from pathlib import Path

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

__all__ = ["ASSETS_PREFIX", "CONSOLE_DIR", "CONSOLE_PATH", "console_assets", "router"]

#: Where the page is served, and its assets.
CONSOLE_PATH = "/console"
ASSETS_PREFIX = f"{CONSOLE_PATH}/assets"
#: The page's files in the installed package (package data, see pyproject.toml).
CONSOLE_DIR = Path(str(files("app") / "console"))

#: The page may load and call only its own origin (the browser enforces what a test checks);
#: uPlot sizes its elements through the CSSOM, which style-src does not restrict.
_CSP = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
    "connect-src 'self'; form-action 'none'; base-uri 'none'; frame-ancestors 'self'"
)

router = APIRouter(include_in_schema=False)


@cache
def _page() -> str:
    return (CONSOLE_DIR / "index.html").read_text(encoding="utf-8")


def console_assets() -> StaticFiles:
    """The page's scripts, styles and vendored libraries (``app/console/assets``)."""
    return StaticFiles(directory=CONSOLE_DIR / "assets")


@router.api_route(CONSOLE_PATH, methods=["GET", "HEAD"])
async def console(request: Request) -> HTMLResponse:
    """The page, its asset URLs under the proxy's ``root_path``."""
    root = str(request.scope.get("root_path", "")).rstrip("/")
    return HTMLResponse(
        _page().replace("{{root}}", root),
        headers={"Content-Security-Policy": _CSP, "Cache-Control": "no-cache"},
    )
