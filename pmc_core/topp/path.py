"""The pose path TOPP-RA re-times: rest-to-rest segments, each a quintic spline in the
normalised motor-space arc length.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import make_interp_spline
from toppra.interpolator import AbstractGeometricPath

from ..trajectory import PoseTrajectory

Array = NDArray[np.float64]

__all__ = ["REST_RTOL", "KNOT_MIN_SPACING", "PosePath", "rest_segments", "segment_path"]


#: A sample is at rest when its motor speed norm is below this fraction of the peak.
REST_RTOL = 1e-6
#: Samples closer than this fraction of the mean spacing in ``s`` are dropped from the spline.
KNOT_MIN_SPACING = 0.25


class PosePath(AbstractGeometricPath):
    """A pose path ``x(s)``, ``s`` in ``[0, 1]``, with toppra's interface.

    Parameters
    ----------
    s : ndarray, shape (M,)
        Strictly increasing knots, ``s[0] = 0``, ``s[-1] = 1``.
    poses : ndarray, shape (M, 4)
        ``[xc, yc, zc, phi]`` (m, rad) at the knots.
    """

    def __init__(self, s: Array, poses: Array):
        self._spline = make_interp_spline(s, poses, k=5)
        self._derivs = [self._spline.derivative(k) for k in (1, 2, 3)]

    def __call__(self, path_positions: Any, order: int = 0) -> Array:
        """Pose (order 0) or its ``order``-th derivative along ``s``, shape (N, 4) or (4,)."""
        s = np.clip(np.asarray(path_positions, dtype=float), 0.0, 1.0)
        f = self._spline if order == 0 else self._derivs[order - 1]
        return np.asarray(f(s))

    @property
    def dof(self) -> int:
        return 4

    @property
    def path_interval(self) -> Array:
        return np.array([0.0, 1.0])


def rest_segments(trajectory: PoseTrajectory) -> list[tuple[int, int]]:
    """Sample-index ranges ``(i0, i1)`` between consecutive rest points (module docstring)."""
    speed = np.linalg.norm(trajectory.joints.psi_dot, axis=1)
    n = speed.shape[0]
    top = float(speed.max())
    rest = speed <= REST_RTOL * top
    cuts = [0]
    i = 1
    while i < n - 1:
        if rest[i]:
            j = i
            while j < n - 1 and rest[j]:
                j += 1
            k = i + int(np.argmin(speed[i:j]))
            if j < n - 1 and k - cuts[-1] >= 2:
                cuts.append(k)
            i = j
        else:
            i += 1
    cuts.append(n - 1)
    return [(a, b) for a, b in zip(cuts[:-1], cuts[1:], strict=True) if b - a >= 2]


def segment_path(trajectory: PoseTrajectory, i0: int, i1: int) -> tuple[PosePath, float]:
    """Path of one segment and its motor-space length (rad)."""
    t = trajectory.times[i0 : i1 + 1]
    speed = np.linalg.norm(trajectory.joints.psi_dot[i0 : i1 + 1], axis=1)
    arc = np.concatenate(([0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t))))
    length = float(arc[-1])
    s = arc / length
    min_step = KNOT_MIN_SPACING / (len(s) - 1)
    keep = [0]
    for k in range(1, len(s) - 1):
        if s[k] - s[keep[-1]] >= min_step and 1.0 - s[k] >= min_step:
            keep.append(k)
    keep.append(len(s) - 1)
    idx = np.asarray(keep) + i0
    return PosePath(s[keep], trajectory.poses[idx]), length
