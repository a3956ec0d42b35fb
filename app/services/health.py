"""Warm-up at startup and the readiness it gives ``/readyz``."""

from __future__ import annotations

from typing import Any

from pmc_core import adept_cycle, schedule

__all__ = ["WARM_UP_GRIDPOINTS", "readiness", "warm_up"]


#: A small comparison for the warm-up: every import and first-call cost of TOPP-RA, its
#: constraints, the conic bound (Clarabel) and the dense evaluation, in ~0.1 s.
WARM_UP_GRIDPOINTS = 40


def warm_up() -> dict[str, str]:
    """Run the default path once on a small cycle (imports, caches) on both bases, and a
    small TOPP-RA comparison, so that no request pays for a cold import: a comparison's
    ``compute_limit`` holds from the first request on. Names what failed."""
    checks: dict[str, str] = {}
    tr = adept_cycle(samples=101)
    for basis in ("acceleration", "torque"):
        try:
            schedule(tr, basis=basis)
            checks[basis] = "ok"
        except Exception as exc:  # reported by /readyz, not raised
            checks[basis] = f"failed: {type(exc).__name__}"
    try:
        from pmc_core.topp import compare_toppra  # toppra, clarabel and their imports

        compare_toppra(tr, gridpoints=WARM_UP_GRIDPOINTS)
        checks["toppra"] = "ok"
    except Exception as exc:  # reported by /readyz, not raised
        checks["toppra"] = f"failed: {type(exc).__name__}"
    return checks


def readiness(checks: dict[str, str]) -> tuple[dict[str, Any], int]:
    """The ``/readyz`` body and status: 200 once every warm-up check passed, else 503."""
    ready = bool(checks) and all(v == "ok" for v in checks.values())
    return {"status": "ready" if ready else "not_ready", "checks": checks}, 200 if ready else 503
