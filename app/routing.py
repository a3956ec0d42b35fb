"""A route class whose JSON bodies are parsed by orjson (3x faster than ``json`` on large
pose arrays). Bodies orjson rejects are re-read by :mod:`json`, which also accepts the
``NaN`` / ``Infinity`` tokens Python clients write, so that such samples reach the library's
check and get its error naming the sample index instead of a bare decode error."""

from __future__ import annotations

import json
from collections.abc import Callable, Coroutine
from typing import Any

import orjson
from fastapi import Request, Response
from fastapi.routing import APIRoute

__all__ = ["FastJSONRoute"]


class _FastJSONRequest(Request):
    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            body = await self.body()
            try:
                self._json = orjson.loads(body)
            except orjson.JSONDecodeError as strict:  # a json.JSONDecodeError: 422
                try:
                    self._json = json.loads(body)  # NaN, Infinity; raises JSONDecodeError
                except json.JSONDecodeError:
                    raise
                except (ValueError, RecursionError):  # not UTF-8, too deep, int too long
                    raise strict from None  # orjson's message says why
        return self._json


class FastJSONRoute(APIRoute):
    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def fast_json_handler(request: Request) -> Response:
            return await handler(_FastJSONRequest(request.scope, request.receive))

        return fast_json_handler
