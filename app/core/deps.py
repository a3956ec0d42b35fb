"""Dependencies as ``Annotated`` aliases: settings and the optional API key."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request, Security
from fastapi.security import APIKeyHeader

from .middleware import key_error
from .settings import Settings

__all__ = ["SettingsDep", "app_settings", "require_api_key"]

_api_key_header = APIKeyHeader(
    name="X-API-Key",
    auto_error=False,
    scheme_name="ApiKey",
    description="needed on /v1 routes when the service runs with PMC_API_KEY set",
)


async def app_settings(request: Request) -> Settings:
    """The settings the app was built with (``create_app(settings)``). ``async``: FastAPI
    runs a plain ``def`` dependency in the thread pool, a thread hop on every request."""
    settings: Settings = request.app.state.settings
    return settings


SettingsDep = Annotated[Settings, Depends(app_settings)]


async def require_api_key(
    request: Request, key: Annotated[str | None, Security(_api_key_header)]
) -> None:
    """401 unless ``X-API-Key`` equals ``PMC_API_KEY`` (when set). The
    :class:`~app.core.middleware.ApiKeyMiddleware` checks the same before the body is read;
    this dependency puts it in the OpenAPI spec. The settings come from the request, not
    from :data:`SettingsDep`: a sub-dependency is solved anew on every ``/v1`` request."""
    settings: Settings = request.app.state.settings
    error = key_error(settings.api_key, key)
    if error is not None:
        raise error
