"""Schemathesis hooks of the fuzz run (``SCHEMATHESIS_HOOKS=tests/reliability/st_hooks.py``).

- check ``no_internal_leak``: no traceback, source location or filesystem path in any body;
- check ``no_server_error``: no 5xx but the documented 504 of ``compute_limit`` (the
  built-in ``not_a_server_error`` counts that 504 too, so the run uses this one instead);
- every response is logged (``METHOD path status seconds``) to ``$PMC_FUZZ_LOG`` when set,
  so the test counts cases and 5xx itself instead of trusting the summary line;
- ``map_body`` keeps generated lists short (:data:`MAX_ITEMS`): every validation rule of
  the service triggers with fewer samples, and cases stay cheap;
- with ``PMC_FUZZ_VALID=1`` (the positive run) ``map_body`` also puts a reachable Adept
  cycle (in the body's units) in ``trajectory`` and caps the compute knobs, so that every
  other fuzzed field (cycle time, critical points, robot, payload, wrench, gain, limits,
  controller options) reaches the library instead of stopping at the workspace check.
"""

from __future__ import annotations

import math
import os
import sys
import threading
from pathlib import Path
from typing import Any

import schemathesis

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))


def _describe_lambdas_safely() -> None:
    """Hypothesis names a filter's lambda by parsing its source (only for the strategy's
    repr). Deep in schemathesis' coverage phase CPython 3.11's AST constructor can run out
    of depth there and say so as "SystemError: AST constructor recursion depth mismatch"
    (python/cpython#106905), which crashed the fuzz run itself (it did, reproducibly at
    this seed, on the plot operations' parameters): such a lambda is described as unknown,
    as hypothesis does when it cannot find the source."""
    from hypothesis.internal import lambda_sources

    describe = lambda_sources.lambda_description

    def safely(f: Any) -> str:
        try:
            return describe(f)
        except SystemError:
            return "lambda: <unknown>"

    lambda_sources.lambda_description = safely


_describe_lambdas_safely()
from pmc_core import adept_cycle  # noqa: E402
from tests.reliability.leaks import leaks  # noqa: E402

_LOG = os.environ.get("PMC_FUZZ_LOG")
_VALID = os.environ.get("PMC_FUZZ_VALID") == "1"
_LOCK = threading.Lock()
#: Longest list a generated body keeps (poses, times, matrices).
MAX_ITEMS = 12
#: Samples of the substituted Adept cycle (T = 1 s).
VALID_SAMPLES = 21
_ADEPT = adept_cycle(samples=VALID_SAMPLES)
_LENGTH = {"m": 1.0, "mm": 1e3}
_ANGLE = {"rad": 1.0, "deg": 180.0 / math.pi}


@schemathesis.check
def no_internal_leak(ctx: Any, response: Any, case: Any) -> bool | None:
    """Fail on a traceback, a ``File "...", line N`` or a server path in an error body."""
    if _LOG:
        with _LOCK, open(_LOG, "a", encoding="utf-8") as f:
            f.write(f"{case.method} {case.path} {response.status_code} {response.elapsed:.4f}\n")
    if response.status_code >= 400:
        text = response.content.decode("utf-8", "replace") if response.content else ""
        found = leaks(text)
        if found:
            raise AssertionError(f"internal details in the error body: {found[:3]}")
    return None


@schemathesis.check
def no_server_error(ctx: Any, response: Any, case: Any) -> bool | None:
    """No 5xx, except the documented 504 of a spent compute budget (``compute_limit``)."""
    if response.status_code >= 500:
        code = None
        try:
            code = response.json().get("code")
        except Exception:  # not JSON: a failure either way
            pass
        if not (response.status_code == 504 and code == "compute_limit_exceeded"):
            raise AssertionError(f"server error {response.status_code} (code {code!r})")
    return None


def _shrink(value: Any) -> Any:
    if isinstance(value, list):
        return [_shrink(v) for v in value[:MAX_ITEMS]]
    if isinstance(value, dict):
        return {k: _shrink(v) for k, v in value.items()}
    return value


def _adept_in(units: Any) -> dict[str, Any]:
    u = units if isinstance(units, dict) else {}
    lf, af = _LENGTH.get(u.get("length", "m"), 1.0), _ANGLE.get(u.get("angle", "rad"), 1.0)
    poses = _ADEPT.poses * [lf, lf, lf, af]
    return {"times": _ADEPT.times.tolist(), "poses": poses.tolist()}


def _cap(body: dict[str, Any], key: str, hi: float, top: float = math.inf) -> None:
    """Lower ``body[key]`` to ``hi`` when it lies in ``(hi, top]`` (valid but costly); values
    above ``top`` are invalid and stay, so negative cases keep their meaning."""
    v = body.get(key)
    if isinstance(v, (int, float)) and not isinstance(v, bool) and hi < v <= top:
        body[key] = type(v)(hi)


#: Compute knobs lowered in every body (key, cheap value, largest valid value): the
#: compare, cycle-time and plot routes otherwise spend up to 60 s per case.
COST_CAPS = (
    ("compute_limit", 0.5, 60.0),
    ("gridpoints", 100, 20000),
    ("knots", 40, 400),
    ("max_iterations", 100, 3000),
)
#: Routes whose absent knobs get the cheap value too (their defaults: 10 s, 1000 points).
DEFAULTS_OF = {
    "/v1/compare/toppra": ("compute_limit", "gridpoints"),
    "/v1/compare/toppra/plot": ("compute_limit", "gridpoints"),
    "/v1/cycle-time/minimum": ("max_iterations", "knots"),
}


def _valid(body: dict[str, Any]) -> dict[str, Any]:
    if isinstance(body.get("trajectory"), dict):
        body["trajectory"] = _adept_in(body.get("units"))
    # /v1/simulate: at most ~400 controller samples x 2 plant substeps
    adept = body.get("adept")
    if isinstance(adept, dict):
        _cap(adept, "samples", VALID_SAMPLES)
        f = adept.get("frequency")
        if isinstance(f, (int, float)) and 0 < f < 1.0:
            adept["frequency"] = 1.0
    if "controller" in body or "control_rate" in body:
        _cap(body, "control_rate", 400.0)
        _cap(body, "plant_substeps", 2)
        _cap(body, "max_points", 50)
    return body


@schemathesis.hook
def map_body(ctx: Any, body: Any) -> Any:
    body = _shrink(body)
    if isinstance(body, dict):
        path = getattr(getattr(ctx, "operation", None), "path", "") or ""
        for key, hi, top in COST_CAPS:
            if key in DEFAULTS_OF.get(path, ()):
                body.setdefault(key, hi)  # an absent knob means the costly default
            _cap(body, key, hi, top)
        if _VALID:
            body = _valid(body)
    return body


@schemathesis.hook
def map_query(ctx: Any, query: Any) -> Any:
    """Figures of at most 400 x 300 pixels (the plot routes accept up to 4000 x 3000)."""
    if isinstance(query, dict):
        _cap(query, "width", 400, 4000)
        _cap(query, "height", 300, 3000)
    return query
