"""``GET /v1/trajectories/adept``: the library's reference cycle in the requested units."""

from __future__ import annotations

import time

from pmc_core import adept_cycle
from pmc_core.io.json import trajectory_json

from ..schemas.common import Units
from .common import build_meta, check_samples, default_robot, encode

__all__ = ["run_adept"]


def run_adept(frequency: float, samples: int, units: Units, *, max_samples: int) -> bytes:
    """The Adept cycle of :func:`pmc_core.adept_cycle`, poses in ``units``, encoded with
    ``meta`` (a schedule body takes the answer as it is: bodies do not read ``meta``)."""
    started = time.perf_counter()
    check_samples({"samples": samples}, max_samples)
    tr = adept_cycle(frequency=frequency, samples=samples)
    answer = trajectory_json(tr, length_unit=units.length, angle_unit=units.angle)
    options = {"frequency": frequency, "samples": samples, "units": units.model_dump()}
    answer["meta"] = build_meta(default_robot(), options, started=started)
    return encode(answer)
