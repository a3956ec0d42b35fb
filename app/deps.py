"""Dependencies as ``Annotated`` aliases: settings and the optional API key."""

from __future__ import annotations

import hmac
from typing import Annotated

from fastapi import Depends, Request, Security
from fastapi.security import APIKeyHeader

from .config import Settings
from .errors import ApiError

__all__ = ["SettingsDep", "require_api_key"]

_api_key_header = APIKeyHeader(
    name="X-API-Key", auto_error=False, scheme_name="ApiKey",
    description="needed on /v1 routes when the service runs with PMC_API_KEY set",
)


def app_settings(request: Request) -> Settings:
    """The settings the app was built with (``create_app(settings)``)."""
    settings: Settings = request.app.state.settings
    return settings


SettingsDep = Annotated[Settings, Depends(app_settings)]


async def require_api_key(
    settings: SettingsDep, key: Annotated[str | None, Security(_api_key_header)]
) -> None:
    """401 unless ``X-API-Key`` equals ``PMC_API_KEY`` (when set); constant-time comparison."""
    expected = settings.api_key
    if expected is None:
        return
    given = (key or "").encode("utf-8")
    if not (key and hmac.compare_digest(given, expected.get_secret_value().encode("utf-8"))):
        raise ApiError(
            401, "unauthorized",
            "missing X-API-Key header" if key is None else "invalid X-API-Key",
            {"header": "X-API-Key"}, headers={"WWW-Authenticate": "ApiKey"},
        )
