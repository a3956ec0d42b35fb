"""``GET /v1/trajectories/adept``: the library's reference cycle in the requested units."""

from __future__ import annotations

from pmc_core import adept_cycle
from pmc_core.io.json import trajectory_json

from ..schemas.common import Units
from .common import check_samples, encode

__all__ = ["run_adept"]


def run_adept(frequency: float, samples: int, units: Units, *, max_samples: int) -> bytes:
    """The Adept cycle of :func:`pmc_core.adept_cycle`, poses in ``units``, encoded."""
    check_samples({"samples": samples}, max_samples)
    tr = adept_cycle(frequency=frequency, samples=samples)
    return encode(trajectory_json(tr, length_unit=units.length, angle_unit=units.angle))
