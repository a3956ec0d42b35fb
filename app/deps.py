"""Dependencies as ``Annotated`` aliases: settings and the optional API key."""

from __future__ import annotations

import hmac
from typing import Annotated

from fastapi import Depends, Request, Security
from fastapi.security import APIKeyHeader
from pydantic import SecretStr
from starlette.types import ASGIApp, Receive, Scope, Send

from .config import Settings
from .errors import ApiError, error_response

__all__ = ["ApiKeyMiddleware", "SettingsDep", "key_error", "require_api_key"]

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


def key_error(expected: SecretStr | None, key: str | None) -> ApiError | None:
    """The 401 for header value ``key``, or None when it passes; constant-time comparison."""
    if expected is None:
        return None
    given = (key or "").encode("utf-8", "surrogateescape")
    if key and hmac.compare_digest(given, expected.get_secret_value().encode("utf-8")):
        return None
    return ApiError(
        401,
        "unauthorized",
        "missing X-API-Key header" if key is None else "invalid X-API-Key",
        {"header": "X-API-Key"},
        headers={"WWW-Authenticate": "ApiKey"},
    )


async def require_api_key(
    settings: SettingsDep, key: Annotated[str | None, Security(_api_key_header)]
) -> None:
    """401 unless ``X-API-Key`` equals ``PMC_API_KEY`` (when set). :class:`ApiKeyMiddleware`
    checks the same before the body is read; this dependency puts it in the OpenAPI spec."""
    error = key_error(settings.api_key, key)
    if error is not None:
        raise error


class ApiKeyMiddleware:
    """Reject ``/v1`` requests without the right key before their body is read, so that an
    unauthenticated client cannot make the service parse 16 MB of JSON."""

    def __init__(self, app: ASGIApp, api_key: SecretStr | None, prefix: str = "/v1") -> None:
        self.app = app
        self.api_key = api_key
        self.prefix = prefix

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        path = str(scope.get("path", ""))
        if (
            scope["type"] == "http"
            and self.api_key is not None
            and (path == self.prefix or path.startswith(self.prefix + "/"))
            and scope.get("method") != "OPTIONS"
        ):  # CORS preflights carry no key
            key = next(
                (v.decode("latin-1") for k, v in scope.get("headers", ()) if k == b"x-api-key"),
                None,
            )
            error = key_error(self.api_key, key)
            if error is not None:
                response = error_response(
                    error.status, error.code, error.message, error.detail, error.headers
                )
                await response(scope, receive, send)
                return
        await self.app(scope, receive, send)
