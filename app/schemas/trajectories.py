"""Models of ``GET /v1/trajectories/adept``: the reference Adept test cycle."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel

from pmc_core import adept_cycle
from pmc_core.identification.excitation import excitation_trajectory

from .common import Meta, Trajectory, Units, signature_defaults

__all__ = ["ADEPT_DEFAULTS", "EXCITATION_DEFAULTS", "AdeptResponse"]

#: Defaults of :func:`pmc_core.adept_cycle`.
ADEPT_DEFAULTS: dict[str, Any] = signature_defaults(adept_cycle)
#: Defaults of :func:`pmc_core.excitation_trajectory` (duration, period).
EXCITATION_DEFAULTS: dict[str, Any] = signature_defaults(excitation_trajectory)


class AdeptResponse(BaseModel):
    """The reference Adept cycle, usable as is as a ``/v1/schedule`` body."""

    trajectory: Trajectory
    units: Units
    meta: Meta
