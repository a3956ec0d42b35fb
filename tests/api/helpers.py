"""Helpers shared by the API tests."""

from __future__ import annotations

import inspect
import re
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


_LEAK = re.compile(r"Traceback|File \"|/work/|site-packages|\.py\b|line \d+")


def check_error(r: Any, status: int, code: str, **detail: Any) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/json")
    data = r.json()
    assert set(data) == {"code", "message", "detail"}
    assert data["code"] == code, data
    assert isinstance(data["message"], str) and data["message"]
    for k, v in detail.items():
        assert data["detail"].get(k) == v, (k, data)
    assert not _LEAK.search(r.text), r.text
    return data


def without_request_id(body: dict[str, Any]) -> dict[str, Any]:
    """An error body without ``detail.request_id`` (each request has its own)."""
    detail = {k: v for k, v in body.get("detail", {}).items() if k != "request_id"}
    return {**body, "detail": detail}


#: What differs between two answers to the same request: the id and the timings.
UNSTABLE_META = ("request_id", "computed_ms", "method_ms")


def stable(answer: dict[str, Any]) -> dict[str, Any]:
    """An answer without what differs between two equal requests (``meta.request_id`` and
    the timings): equal requests give equal ``stable`` answers."""
    if "meta" not in answer:
        return answer
    meta = {k: v for k, v in answer["meta"].items() if k not in UNSTABLE_META}
    return {**answer, "meta": meta}
