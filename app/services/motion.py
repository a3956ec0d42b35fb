"""A request's ``motion``: the library builds it (:mod:`pmc_core.motions`) from the points in
the request's units, and its errors name the request's fields (``motion.start``, ...).

No numerics of its own: lengths and angles are scaled into SI/radians on the way in
(:mod:`pmc_core.units`), everything else is the library's.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pmc_core import PmcError, PMCParameters, PoseTrajectory
from pmc_core.units import LENGTH_TO_M, pose_scale

from ..core.errors import relocate
from ..schemas.common import Units
from ..schemas.motion import PickPlaceMotion, WaypointsMotion

__all__ = ["MOTION_FIELD_PATHS", "build_motion", "motion_samples"]

#: Where the library's argument names sit in a request with a ``motion``.
MOTION_FIELD_PATHS = {
    **{
        name: f"motion.{name}"
        for name in ("start", "end", "lift", "end_lift", "blend", "law", "samples", "points")
    },
    "path": "motion",  # a sample of the built path that leaves the workspace (its index)
    "round_trip": "motion.round_trip",
}

#: The nominal cycle time a motion is built at where the operation has none (the minimum
#: cycle time: every method there re-times the path, so only the law's shape matters).
NOMINAL_CYCLE_TIME = 1.0


def motion_samples(motion: PickPlaceMotion | WaypointsMotion) -> dict[str, int]:
    """The motion's sample count for the service's sample limit, by request field."""
    return {"motion.samples": motion.samples}


def build_motion(
    motion: PickPlaceMotion | WaypointsMotion,
    units: Units,
    params: PMCParameters,
    cycle_time: float | None,
    *,
    cos_beta_max: float,
    forearm_sin_min: float,
) -> PoseTrajectory:
    """The motion's trajectory in SI units, with exact pose derivatives, by
    :func:`pmc_core.motions.pick_place` or :func:`pmc_core.motions.waypoints`; ``cycle_time``
    ``None`` builds it at :data:`NOMINAL_CYCLE_TIME`. Library errors name ``motion.<field>``
    (a point of the waypoints with its index)."""
    from pmc_core.motions import pick_place, waypoints  # scipy.special loads on first use

    scale = pose_scale(units.length, units.angle)
    length = LENGTH_TO_M[units.length]
    common: dict[str, Any] = {
        "law": motion.law,
        "cycle_time": NOMINAL_CYCLE_TIME if cycle_time is None else cycle_time,
        "samples": motion.samples,
        "params": params,
        "cos_beta_max": cos_beta_max,
        "forearm_sin_min": forearm_sin_min,
    }
    try:
        if isinstance(motion, PickPlaceMotion):
            return pick_place(
                np.asarray(motion.start, dtype=float) * scale,
                np.asarray(motion.end, dtype=float) * scale,
                lift=motion.lift * length,
                end_lift=None if motion.end_lift is None else motion.end_lift * length,
                blend=None if motion.blend is None else motion.blend * length,
                round_trip=motion.round_trip,
                **common,
            )
        blend = np.asarray(motion.blend, dtype=float) * length
        return waypoints(
            np.asarray(motion.points, dtype=float) * scale,
            blend=float(blend) if blend.ndim == 0 else blend,
            **common,
        )
    except PmcError as exc:
        raise relocate(exc, MOTION_FIELD_PATHS) from None
