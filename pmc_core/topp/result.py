"""The measured outcome of each re-timing of a path, and of the comparison."""

from __future__ import annotations

from dataclasses import InitVar, dataclass, field
from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["COMPARE_MESSAGES", "CompareStatus", "MethodResult", "Profile", "ToppraComparison"]


class CompareStatus(StrEnum):
    """How one re-timing of the comparison came out (:attr:`MethodResult.status`)."""

    OK = "ok"
    INFEASIBLE = "infeasible"
    DURATION_UNREACHABLE = "duration_unreachable"
    FAILED = "failed"


#: What each :class:`CompareStatus` means (the method's ``message`` adds the particulars).
COMPARE_MESSAGES: dict[CompareStatus, str] = {
    CompareStatus.OK: "re-timed and measured",
    CompareStatus.INFEASIBLE: "a static load (gravity, wrench) exceeds the torque limit",
    CompareStatus.DURATION_UNREACHABLE: "the cycle time is shorter than the fastest re-timing",
    CompareStatus.FAILED: "the solver gave no usable re-timing (see the message)",
}


@dataclass(frozen=True)
class Profile:
    """Motor torques against time of one re-timed motion, as measured.

    ``times`` (K,) from the start of the motion (s) and ``torque`` (K, 4) (N m), with the
    request's robot, wrench and friction: the samples of a C_t schedule, or the dense
    instants of a TOPP-RA output (:data:`~pmc_core.topp.evaluate.DENSE_PER_INTERVAL` per grid
    interval and the end).
    """

    times: Array
    torque: Array


@dataclass(frozen=True)
class MethodResult:
    """One re-timing of the path, measured.

    Attributes
    ----------
    status : CompareStatus
        ``ok``, ``infeasible``, ``duration_unreachable`` or ``failed`` (:data:`COMPARE_MESSAGES`).
    duration : float or None
        Duration of the re-timed motion (s).
    peak_torque_dense : ndarray (4,) or None
        Peak |motor torque| per motor on the final trajectory, densely, friction included (N m).
    peak_torque_grid : ndarray (4,) or None
        The same at the TOPP-RA gridpoints only (TOPP-RA entries).
    peak_speed, peak_jerk : ndarray (4,) or None
        Peak |motor speed| (rad/s) and |motor jerk| (rad/s^3) per motor (see module docstring
        for the jerk of a TOPP-RA output).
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
    critical_points : list of (t/T, A, B/T) or None
        C_t entries: the critical points of the schedule.
    segment_durations : list of float or None
        TOPP-RA entries: the duration of each rest-to-rest segment (s).
    grid, sd : list of ndarray or None
        TOPP-RA entries: per segment, the gridpoints in ``s`` and the path velocity there.
    profile : Profile or None
        The motor torques against time that the peaks were measured on.

    No wall-clock time: a method's numbers are the same on any machine and load; its compute
    time is in :attr:`ToppraComparison.method_ms`. (``compute_ms`` is still accepted by the
    constructor, for callers not yet updated, and discarded.)
    """

    status: CompareStatus
    message: str = ""
    duration: float | None = None
    peak_torque_dense: Array | None = None
    peak_torque_grid: Array | None = None
    peak_speed: Array | None = None
    peak_jerk: Array | None = None
    compute_ms: InitVar[float | None] = None
    value: float | None = None
    optimal_duration: float | None = None
    limit_exceedance: float | None = None
    dense_over_grid: float | None = None
    within_limits: bool | None = None
    critical_points: list[list[float]] | None = None
    segment_durations: list[float] | None = None
    grid: list[Array] | None = None
    sd: list[Array] | None = None
    profile: Profile | None = None

    def __post_init__(self, compute_ms: float | None) -> None:
        del compute_ms  # timings live in ToppraComparison.method_ms, not in the numbers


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
        Wall-clock time of the whole comparison (ms).
    method_ms : dict of str to float
        Wall-clock time of each method (ms), keyed like ``methods``. The only timings of a
        comparison, kept apart from its numbers (which stop on counts, never on the clock).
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
    method_ms: dict[str, float] = field(default_factory=dict)
