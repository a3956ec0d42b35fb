"""Motions described by their points, not samples (docs/model.md section 8).

A cell describes a pick-and-place by its points: "25 mm up, 300 mm across, 25 mm down", an
Epson SPEL ``Jump``, a delta robot's gate motion. :func:`pick_place` builds that gate,
:func:`waypoints` a polyline of up to 64 poses; each corner is rounded by a symmetric
clothoid pair (curvature continuous, G2), the path is parameterised by its exact arc length,
and a timing law at rest at both ends runs along it. The result is a
:class:`~pmc_core.trajectory.PoseTrajectory` with **exact** pose derivatives (the chain rule
of the path's closed-form arc-length derivatives and the law), so its joint profiles, its
schedules and its setpoints carry no finite-difference error of its own samples.

The package: :mod:`.laws` (the timing laws), :mod:`.corners` (the clothoid pair),
:mod:`.path` (the blended polyline, ``phi`` along it), :mod:`.checks` (the arguments),
:mod:`.build` (the motions).
"""

from __future__ import annotations

from ..errors import UnreachablePathError
from .build import (
    GATE_END,
    GATE_LIFT,
    GATE_START,
    adept_gate,
    pick_place,
    pick_place_path,
    waypoints,
    waypoints_path,
)
from .laws import LAWS, path_timing, smoothstep
from .path import BlendedPath, MotionPath, PhiProfile, blended_path

__all__ = [
    "GATE_END",
    "GATE_LIFT",
    "GATE_START",
    "LAWS",
    "BlendedPath",
    "MotionPath",
    "PhiProfile",
    "UnreachablePathError",
    "adept_gate",
    "blended_path",
    "path_timing",
    "pick_place",
    "pick_place_path",
    "smoothstep",
    "waypoints",
    "waypoints_path",
]
