"""Bodies shared by the reliability tests and the bench scripts."""

from __future__ import annotations

from typing import Any

from pmc_core import adept_cycle


def adept_body(samples: int = 1001, **extra: Any) -> dict[str, Any]:
    """A ``/v1/schedule`` body with the library's Adept cycle (plain lists, as JSON has them)."""
    tr = adept_cycle(samples=samples)
    body: dict[str, Any] = {"trajectory": {"times": tr.times.tolist(), "poses": tr.poses.tolist()}}
    body.update(extra)
    return body
