"""The answers of every route and of the library equal the recorded goldens.

The goldens were recorded before the layout refactor (:mod:`tests.golden.cases`); a move of
code must leave every number as it was, on any x86-64 machine. Each value is compared
relative to the largest magnitude of its whole answer field (all of ``torque``, not its row:
a row of round-off such as ``observer_error[0]`` ~ 1e-24 is no signal of its own).

Tolerances: the same code on another CPU takes other SIMD and BLAS kernels (numpy and
OpenBLAS dispatch at run time: AVX-512 on the machine that recorded these, AVX2 on others),
so the last bits differ. Closed-form answers (schedules with automatic or given points, the
reference cycle, the robot) moved by at most 6e-10 of their field between an AVX-512 and an
AVX2 machine (the motor jerk: the stencil's 1/dt^3 times round-off of psi ~ 250 rad):
:data:`RTOL`. Answers of an iterative solver (IPOPT's optimal C_t, TOPP-RA and the bound, the
cycle-time search, the closed loop's integrator) amplify that into another stopping point,
up to 2e-5 of a field: :data:`RTOL_ITERATIVE`. A change of the method moves them by far more.
"""

from __future__ import annotations

import gzip
import math
import re
import warnings
from collections.abc import Iterator
from typing import Any

import orjson
import pytest

from .cases import GOLDEN_PATH, library_answer, route_cases, schedule_cases, strip_timing

#: Closed-form answers: a change of the last bits of round-off, nothing more.
RTOL = 1e-8
#: Answers an iterative solver reaches (cases named by :data:`ITERATIVE`).
RTOL_ITERATIVE = 1e-4
#: Values that are themselves round-off (a ratio minus one, ~1e-16) compare absolutely.
ATOL = 1e-12
#: Cases whose answers come from an iterative solver or integrator.
ITERATIVE = re.compile(r"(optimal|^route/compare/|^route/cycle-time/|^route/simulate/)")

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


def _magnitude(value: Any) -> float:
    """The largest magnitude of the numbers in ``value`` (nested lists), 0 for none."""
    if isinstance(value, list):
        return max((_magnitude(v) for v in value), default=0.0)
    if isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value):
        return abs(value)
    return 0.0


def differences(
    a: Any, b: Any, path: str = "", scale: float | None = None, rtol: float = RTOL
) -> Iterator[str]:
    """Where ``a`` and ``b`` differ: keys, types, strings, or numbers beyond ``rtol`` of the
    largest magnitude of the field they belong to (``scale``, set by the outermost list)."""
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            yield f"{path}: keys {sorted(a.keys() ^ b.keys())} differ"
        for k in a.keys() & b.keys():
            yield from differences(a[k], b[k], f"{path}.{k}", None, rtol)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: length {len(a)} != {len(b)}"
            return
        s = max(_magnitude(a), _magnitude(b)) if scale is None else scale
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            yield from differences(x, y, f"{path}[{i}]", s, rtol)
    elif isinstance(a, bool | str | None) or isinstance(b, bool | str | None):
        if a != b:
            yield f"{path}: {a!r} != {b!r}"
    elif isinstance(a, int | float) and isinstance(b, int | float):
        tol = rtol * max(abs(a), abs(b), scale or 0.0) + ATOL
        if not (a == b or (math.isfinite(a) and math.isfinite(b) and abs(a - b) <= tol)):
            yield f"{path}: {a!r} != {b!r}"
    else:
        yield f"{path}: {type(a).__name__} != {type(b).__name__}"


def _check(name: str, got: Any, golden: dict[str, Any]) -> None:
    rtol = RTOL_ITERATIVE if ITERATIVE.search(name) else RTOL
    diffs = list(differences(strip_timing(got), golden[name], name, rtol=rtol))
    assert not diffs, "\n".join(diffs[:20])


def test_differences_sees_a_change() -> None:
    """The comparison itself fails on a change beyond RTOL, a key or a status."""
    assert not list(differences({"a": [1.0, 1e-17]}, {"a": [1.0, 2e-17]}))
    assert not list(differences({"a": [[1.0, 2.0], [1e-24, 1e-24]]}, {"a": [[1.0, 2.0], [0, 0]]}))
    assert list(differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 * (1 + 1e-7)]}))
    assert list(differences({"a": [[9.0], [1.0]]}, {"a": [[9.0], [1.0 + 1e-6]]}))
    assert list(differences({"a": 1.0}, {"a": 1.0 + 1e-3}, rtol=RTOL_ITERATIVE))
    assert ITERATIVE.search("library/4Hz-free-torque-optimal")
    assert ITERATIVE.search("route/compare/1Hz-free-auto")
    assert not ITERATIVE.search("route/schedule/1Hz-free-torque-auto")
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
