"""``GET /v1/trajectories/adept``: the library's reference cycle in the requested units."""

from __future__ import annotations

from pmc_core import adept_cycle
from pmc_core.units import pose_scale

from ..schemas.common import Units
from .common import check_samples, encode

__all__ = ["run_adept"]


def run_adept(frequency: float, samples: int, units: Units, *, max_samples: int) -> bytes:
    """The Adept cycle of :func:`pmc_core.adept_cycle`, poses in ``units``, encoded."""
    check_samples({"samples": samples}, max_samples)
    tr = adept_cycle(frequency=frequency, samples=samples)
    poses = tr.poses
    if units.length != "m" or units.angle != "rad":
        poses = poses / pose_scale(units.length, units.angle)
    return encode({"trajectory": {"times": tr.times, "poses": poses}, "units": units.model_dump()})
