"""Models of ``GET /v1/trajectories/adept``: the reference Adept test cycle."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel

from pmc_core import adept_cycle

from .common import Meta, Trajectory, Units, signature_defaults

__all__ = ["ADEPT_DEFAULTS", "AdeptResponse"]

#: Defaults of :func:`pmc_core.adept_cycle`.
ADEPT_DEFAULTS: dict[str, Any] = signature_defaults(adept_cycle)


class AdeptResponse(BaseModel):
    """The reference Adept cycle, usable as is as a ``/v1/schedule`` body."""

    trajectory: Trajectory
    units: Units
    meta: Meta
