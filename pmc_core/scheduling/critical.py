"""The automatic critical points of C_t (eq. 1-2).

Automatic critical points (``critical_points="auto"``), the rule in full:

1. The basis signal ``y`` (N, 4) is the motor torque (``basis="torque"``) or the motor
   acceleration (``basis="acceleration"``) of the unscheduled trajectory; its envelope is
   ``e(t) = max_m |y_m(t)|`` (the quantity whose peak we lower) and its level is the RMS of
   ``e`` over the cycle, ``rms = sqrt(int e^2 dt / T)``.
2. Every maximal interval where ``e > rms`` is one scheduled region (the paper: "the width
   of the peak evaluated at the RMS value"). Its critical time ``t_i`` is the time of the
   largest ``e`` in it.
   Two regions separated by a gap shorter than :data:`MERGE_GAP` times the narrower one are
   one region (a peak whose envelope dips briefly under the RMS as the leading motor changes).
3. ``A_i = gain * (peak_i / rms - 1)`` (the paper: "the ratio of the i-th peak to the RMS",
   ``gain`` = :data:`AUTO_GAIN`) and ``B_i = width_i``, the width of the region at the RMS
   level. Then the bump ``exp(-3 (t - t_i)^2 / B_i^2)`` is at half height (``x = 0.48 B``)
   at the ends of the region: the slowed region (``2 B_i``, down to 5 % of ``A_i``) spans
   twice the peak's width at RMS. Narrower bumps were tried and are worse: the time map's
   curvature adds ``-v s2/s1^3`` to the acceleration and eats the gain (15 % vs <0 % on the
   Adept cycle with ``B_i = width_i / 2``).

Why this rule: a peak ``rho`` times the RMS is lowered most by slowing down around it in
proportion to how far it stands above the rest; the RMS level separates "peak" from "rest"
without a tuning constant, and a region per crossing of it finds critical points on any
trajectory, not only the Adept cycle.
"""

from __future__ import annotations

from math import sqrt

import numpy as np
from numpy.typing import NDArray

from ..defaults import AUTO_GAIN
from .ct import CriticalPoint

Array = NDArray[np.float64]

__all__ = ["MERGE_GAP", "auto_critical_points"]


#: Regions above RMS closer than this fraction of the narrower one are merged.
MERGE_GAP = 0.5


def _regions(times: Array, e: Array, level: float) -> list[tuple[int, int]]:
    """Maximal index ranges ``[s, f)`` where ``e > level``, close ones merged (rule step 2)."""
    above = e > level
    edges = np.flatnonzero(above[1:] != above[:-1])  # np.diff's indices, without its overhead
    starts = [int(i) + 1 for i in edges if not above[i]]
    ends = [int(i) + 1 for i in edges if above[i]]
    if above[0]:
        starts.insert(0, 0)
    if above[-1]:
        ends.append(len(e))
    merged: list[list[int]] = []
    for s, f in zip(starts, ends, strict=True):
        if merged:
            ps, pf = merged[-1]
            gap = times[s] - times[pf - 1]
            narrower = min(times[pf - 1] - times[ps], times[f - 1] - times[s])
            if gap < MERGE_GAP * narrower:
                merged[-1][1] = f
                continue
        merged.append([s, f])
    return [(s, f) for s, f in merged]


def auto_critical_points(
    times: Array, signal: Array, *, gain: float = AUTO_GAIN
) -> list[CriticalPoint]:
    """Critical points from a basis signal by the peak/RMS rule of the module docstring.

    Parameters
    ----------
    times : ndarray, shape (N,)
    signal : ndarray, shape (N, k)
        Motor torques or accelerations.

    Returns
    -------
    list of (t_i/T, A_i, B_i/T)
        Empty when the envelope never rises above its RMS (nothing to schedule).
    """
    T = float(times[-1] - times[0])
    mag = np.empty(signal.shape[::-1])
    np.abs(signal.T, out=mag)  # (k, N): the envelope is a max of contiguous rows (exact)
    e = mag.max(axis=0)
    rms = sqrt(float(np.trapezoid(e * e, times)) / T)
    if not rms > 0.0 or not (e > rms).any():
        return []
    points: list[CriticalPoint] = []
    for s, f in _regions(times, e, rms):
        k = s + int(np.argmax(e[s:f]))
        width = float(times[f - 1] - times[s])
        A = gain * (float(e[k]) / rms - 1.0)
        if A <= 0.0 or width <= 0.0:
            continue
        points.append((float(times[k] - times[0]) / T, A, width / T))
    return points
