"""Helpers shared by the API tests."""

from __future__ import annotations

import inspect
from typing import Any

import orjson

from pmc_core import adept_cycle


def adept_body(samples: int = 1001, **extra: Any) -> dict[str, Any]:
    """A /v1/schedule body with the library's Adept cycle (plain lists, as JSON has them)."""
    tr = adept_cycle(samples=samples)
    body: dict[str, Any] = {"trajectory": {"times": tr.times.tolist(), "poses": tr.poses.tolist()}}
    body.update(extra)
    return body


def post_json(client: Any, url: str, content: Any, **kw: Any) -> Any:
    """POST a body serialised by orjson (which also writes numpy arrays)."""
    data = (
        content
        if isinstance(content, bytes)
        else orjson.dumps(content, option=orjson.OPT_SERIALIZE_NUMPY)
    )
    return client.post(
        url,
        content=data,
        headers={"content-type": "application/json", **kw.pop("headers", {})},
        **kw,
    )


def library_defaults(func: Any) -> dict[str, Any]:
    """``{argument: default}`` of a library function, by :func:`inspect.signature`."""
    return {
        n: p.default
        for n, p in inspect.signature(func).parameters.items()
        if p.default is not inspect.Parameter.empty
    }
