"""The measured outcome of each re-timing of a path, and of the comparison."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["MethodResult", "ToppraComparison"]


@dataclass(frozen=True)
class MethodResult:
    """One re-timing of the path, measured.

    Attributes
    ----------
    status : str
        ``"ok"``, ``"infeasible"``, ``"duration_unreachable"`` or ``"failed"``.
    duration : float or None
        Duration of the re-timed motion (s).
    peak_torque_dense : ndarray (4,) or None
        Peak |motor torque| per motor on the final trajectory, densely, friction included (N m).
    peak_torque_grid : ndarray (4,) or None
        The same at the TOPP-RA gridpoints only (TOPP-RA entries).
    peak_speed, peak_jerk : ndarray (4,) or None
        Peak |motor speed| (rad/s) and |motor jerk| (rad/s^3) per motor (see module docstring
        for the jerk of a TOPP-RA output).
    compute_ms : float
    value : float or None
        ``min_peak_bound`` only: the bound (N m).
    optimal_duration : float or None
        Time-optimal duration under the limits (s), where it was computed.
    limit_exceedance : float or None
        ``max_m(peak_dense_m / limit_m) - 1``: > 0 when the dense torque exceeds the limit.
    dense_over_grid : float or None
        ``max(peak_dense) / max(peak_grid) - 1``: what the gridpoints miss.
    within_limits : bool or None
        Dense torque and speed within the requested limits.
    extra : dict
        TOPP-RA entries: ``segment_durations``, and per segment its ``grid`` (s) and ``sd``
        (path velocity at the gridpoints); C_t entries: ``critical_points``.
    """

    status: str
    message: str = ""
    duration: float | None = None
    peak_torque_dense: Array | None = None
    peak_torque_grid: Array | None = None
    peak_speed: Array | None = None
    peak_jerk: Array | None = None
    compute_ms: float = 0.0
    value: float | None = None
    optimal_duration: float | None = None
    limit_exceedance: float | None = None
    dense_over_grid: float | None = None
    within_limits: bool | None = None
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class ToppraComparison:
    """Outcome of :func:`compare_toppra`.

    Attributes
    ----------
    methods : dict of str to MethodResult
        ``ct_auto``, ``ct_given`` (when points were given), ``toppra_time_optimal``,
        ``toppra_fixed_duration``, ``min_peak_bound``.
    cycle_time : float
    torque_limit, velocity_limit : ndarray (4,)
    gridpoints : int
        Gridpoints actually used, summed over the segments.
    segments : list of (int, int)
        Sample ranges of the rest-to-rest segments.
    ct_auto_over_bound : float or None
        ``max(ct_auto peak_torque_dense) / min_peak_bound.value``.
    friction : str
        How viscous friction is treated.
    discretization : str
        ``"collocation"`` or ``"interpolation"``.
    compute_ms : float
    """

    methods: dict[str, MethodResult]
    cycle_time: float
    torque_limit: Array
    velocity_limit: Array
    gridpoints: int
    segments: list[tuple[int, int]]
    ct_auto_over_bound: float | None
    friction: str
    discretization: str
    compute_ms: float
