"""The service's pure ASGI middleware, each acting before any route or body parsing:

- :class:`BodyLimitMiddleware`: request bodies over the limit are a 413;
- :class:`ApiKeyMiddleware`: ``/v1`` requests without the right ``X-API-Key`` are a 401
  (:func:`key_error` is the one check, also behind the OpenAPI dependency of
  :mod:`app.core.deps`);

Request ids, the access log and the metrics are :class:`app.core.telemetry.TelemetryMiddleware`.
"""

from __future__ import annotations

import hmac

from pydantic import SecretStr
from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .errors import ApiError, error_response

__all__ = ["ApiKeyMiddleware", "BodyLimitMiddleware", "key_error"]


class BodyLimitMiddleware:
    """Reject bodies larger than ``max_bytes``: at once from ``Content-Length``, or while
    streaming (chunked uploads), without reading the rest."""

    def __init__(self, app: ASGIApp, max_bytes: int) -> None:
        self.app = app
        self.max_bytes = max_bytes

    def _message(self) -> str:
        return f"request body larger than this service's limit of {self.max_bytes} bytes"

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        for name, value in scope.get("headers", ()):
            if name == b"content-length":
                try:
                    length = int(value)
                except ValueError:
                    length = -1
                if length > self.max_bytes:
                    response = error_response(
                        413,
                        "payload_too_large",
                        self._message(),
                        {"max_bytes": self.max_bytes, "bytes": length},
                    )
                    await response(scope, receive, send)
                    return
                break
        received = 0

        async def limited_receive() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.max_bytes:
                    # FastAPI re-raises HTTPExceptions from body reading; the handler
                    # of app.core.errors turns it into the JSON 413 body
                    raise HTTPException(413, self._message())
            return message

        await self.app(scope, limited_receive, send)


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
