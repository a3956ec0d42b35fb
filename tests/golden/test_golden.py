"""The answers of every route and of the library equal the recorded goldens (1e-12 relative).

The goldens were recorded before the layout refactor (:mod:`tests.golden.cases`); a move of
code must leave every number as it was. Each array is compared relative to its own largest
magnitude (a rounding-level 1e-17 next to 1.0 is not a change).
"""

from __future__ import annotations

import gzip
import math
import warnings
from collections.abc import Iterator
from typing import Any

import orjson
import pytest

from .cases import GOLDEN_PATH, library_answer, route_cases, schedule_cases, strip_timing

RTOL = 1e-12

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient


@pytest.fixture(scope="module")
def golden() -> dict[str, Any]:
    return orjson.loads(gzip.decompress(GOLDEN_PATH.read_bytes()))


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    from app.core.settings import Settings
    from app.main import create_app

    with TestClient(create_app(Settings())) as c:
        yield c


def _scale(values: list[Any]) -> float:
    nums = [abs(v) for v in values if isinstance(v, int | float) and not isinstance(v, bool)]
    return max(nums, default=0.0)


def differences(a: Any, b: Any, path: str = "", scale: float = 0.0) -> Iterator[str]:
    """Where ``a`` and ``b`` differ: keys, types, strings, or numbers beyond RTOL."""
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            yield f"{path}: keys {sorted(a.keys() ^ b.keys())} differ"
        for k in a.keys() & b.keys():
            yield from differences(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: length {len(a)} != {len(b)}"
            return
        s = max(_scale(a), _scale(b))
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            yield from differences(x, y, f"{path}[{i}]", s)
    elif isinstance(a, bool | str | None) or isinstance(b, bool | str | None):
        if a != b:
            yield f"{path}: {a!r} != {b!r}"
    elif isinstance(a, int | float) and isinstance(b, int | float):
        tol = RTOL * max(abs(a), abs(b), scale)
        if not (a == b or (math.isfinite(a) and math.isfinite(b) and abs(a - b) <= tol)):
            yield f"{path}: {a!r} != {b!r}"
    else:
        yield f"{path}: {type(a).__name__} != {type(b).__name__}"


def _check(name: str, got: Any, golden: dict[str, Any]) -> None:
    diffs = list(differences(strip_timing(got), golden[name], name))
    assert not diffs, "\n".join(diffs[:20])


def test_differences_sees_a_change() -> None:
    """The comparison itself fails on a change beyond RTOL, a key or a status."""
    assert not list(differences({"a": [1.0, 1e-17]}, {"a": [1.0, 2e-17]}))
    assert list(differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 * (1 + 1e-11)]}))
    assert list(differences({"a": 1.0}, {"b": 1.0}))
    assert list(differences({"s": "ok"}, {"s": "optimal"}))


@pytest.mark.parametrize(
    "name, method, url, body", list(route_cases()), ids=[c[0] for c in route_cases()]
)
def test_route(
    name: str, method: str, url: str, body: Any, client: TestClient, golden: dict[str, Any]
) -> None:
    resp = client.request(method, url, json=body)
    assert resp.status_code == 200, resp.text[:500]
    _check(f"route/{name}", resp.json(), golden)


@pytest.mark.parametrize(
    "name, frequency, wrench, basis, points",
    list(schedule_cases()),
    ids=[c[0] for c in schedule_cases()],
)
def test_library(
    name: str, frequency: float, wrench: Any, basis: str, points: str, golden: dict[str, Any]
) -> None:
    _check(f"library/{name}", library_answer(frequency, wrench, basis, points), golden)
