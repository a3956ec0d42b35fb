"""``/docs`` (Swagger UI) and ``/redoc`` served with local assets, for air-gapped networks.

The JavaScript, CSS and favicon come from the ``fastapi-offline`` package's files, mounted
under ``/static/docs``; the pages reference no other host (a test checks it).
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from fastapi import APIRouter, Request
from fastapi.openapi.docs import (
    get_redoc_html,
    get_swagger_ui_html,
    get_swagger_ui_oauth2_redirect_html,
)
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

__all__ = ["ASSETS_PREFIX", "docs_assets", "router"]

#: Where the docs assets are mounted.
ASSETS_PREFIX = "/static/docs"

router = APIRouter(include_in_schema=False)


def docs_assets() -> StaticFiles:
    """Static files of Swagger UI and ReDoc, from the installed ``fastapi_offline`` package."""
    return StaticFiles(directory=Path(str(files("fastapi_offline") / "static")))


def _root(request: Request) -> str:
    return str(request.scope.get("root_path", "")).rstrip("/")


@router.get("/docs")
async def swagger_ui(request: Request) -> HTMLResponse:
    root = _root(request)
    return get_swagger_ui_html(
        openapi_url=f"{root}{request.app.openapi_url}",
        title=f"{request.app.title} - Swagger UI",
        swagger_js_url=f"{root}{ASSETS_PREFIX}/swagger-ui-bundle.js",
        swagger_css_url=f"{root}{ASSETS_PREFIX}/swagger-ui.css",
        swagger_favicon_url=f"{root}{ASSETS_PREFIX}/favicon.png",
        oauth2_redirect_url=f"{root}/docs/oauth2-redirect",
        # no syntax highlighting of answers: it froze the page for minutes on the 0.1-1 MB
        # answers a schedule or a motion is
        swagger_ui_parameters={
            "validatorUrl": None,
            "tryItOutEnabled": True,
            "syntaxHighlight": False,
        },
    )


@router.get("/docs/oauth2-redirect")
async def swagger_ui_redirect() -> HTMLResponse:
    return get_swagger_ui_oauth2_redirect_html()


@router.get("/redoc")
async def redoc(request: Request) -> HTMLResponse:
    root = _root(request)
    return get_redoc_html(
        openapi_url=f"{root}{request.app.openapi_url}",
        title=f"{request.app.title} - ReDoc",
        redoc_js_url=f"{root}{ASSETS_PREFIX}/redoc.standalone.js",
        redoc_favicon_url=f"{root}{ASSETS_PREFIX}/favicon.png",
        with_google_fonts=False,
    )
