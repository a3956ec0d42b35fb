"""What a schedule is judged by: peaks, RMS and limit checks of the original and the scheduled
motion, the optimiser's report, and the status of a schedule with its messages table."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

from ..params import PMCParameters, check_limits

Array = NDArray[np.float64]

__all__ = [
    "ScheduleStatus",
    "SCHEDULE_MESSAGES",
    "PeakStats",
    "RmsStats",
    "LimitCheck",
    "Limits",
    "OptimizerInfo",
    "column_peaks",
    "peak_stats",
    "rms_stats",
    "limits_of",
]


class ScheduleStatus(StrEnum):
    """How a schedule was obtained (:attr:`ScheduleResult.status`)."""

    OK = "ok"
    OPTIMAL = "optimal"
    IMPROVED = "improved"
    NOT_IMPROVED = "not_improved"


#: What each :class:`ScheduleStatus` means (the result's ``message`` adds the particulars).
SCHEDULE_MESSAGES: dict[ScheduleStatus, str] = {
    ScheduleStatus.OK: "scheduled with eq. 2's critical points (automatic or given)",
    ScheduleStatus.OPTIMAL: "the optimiser converged to the C_t of the lowest peak",
    ScheduleStatus.IMPROVED: "the optimiser stopped early (e.g. its iteration budget "
    "max_iterations ran out) at a C_t better than the automatic one",
    ScheduleStatus.NOT_IMPROVED: "the optimiser found nothing better within its iteration "
    "budget: the automatic schedule",
}


@dataclass(frozen=True)
class PeakStats:
    """Peak ``|y|`` per motor (4,) of one signal before and after scheduling.

    ``reduction`` is the fraction by which the largest of the four peaks dropped.
    """

    original: Array
    scheduled: Array
    reduction: float


@dataclass(frozen=True)
class RmsStats:
    """RMS over the cycle per motor (4,) of one signal before and after scheduling."""

    original: Array
    scheduled: Array


@dataclass(frozen=True)
class LimitCheck:
    """Whether one motion keeps the motor limits, and by how much not.

    ``peak_speed`` (rad/s) and ``peak_torque`` (N m) are the largest over samples and motors;
    an exceedance is ``max(0, peak / limit - 1)``. The torque entries are ``None`` when no
    torques were evaluated (acceleration basis).
    """

    peak_speed: float
    speed_ok: bool
    speed_exceedance: float
    peak_torque: float | None
    torque_ok: bool | None
    torque_exceedance: float | None
    ok: bool


@dataclass(frozen=True)
class Limits:
    """The robot's limits and the check of the original and of the scheduled motion."""

    tau_max: float
    omega_max: float
    original: LimitCheck
    scheduled: LimitCheck


@dataclass(frozen=True)
class OptimizerInfo:
    """The optimiser's report of an ``optimal`` schedule (:mod:`pmc_core.scheduling.optimal`).

    ``coefficients``, ``knots`` (breakpoints, in t/T) and ``degree`` describe the spline form;
    ``critical_points`` the eq. 2 form; ``peak`` and ``jerk_ratio`` are measured on the
    candidate's grid when the optimiser returned one (``None`` otherwise). ``iterations``
    reaching ``max_iterations`` (``return_status`` ``Maximum_Iterations_Exceeded``) means the
    budget ran out. No wall-clock time: the report is the same on any machine and load.
    """

    form: str
    solver: str
    return_status: str
    iterations: int
    max_iterations: int
    max_jerk_ratio: float | None
    ct_bounds: tuple[float, float | None]
    model_peak: float
    auto_peak: float
    auto_jerk_ratio: float
    basis: str
    coefficients: list[float] | None = None
    knots: list[float] | None = None
    degree: int | None = None
    critical_points: list[list[float]] | None = None
    peak: float | None = None
    jerk_ratio: float | None = None


def column_peaks(*signals: Array) -> Array:
    """``max |y|`` per column of each signal (N, k), as rows (len(signals), k), in one pass.

    The magnitudes are written transposed into one (signals, k, N) buffer, so the reduction
    runs along contiguous rows: a max over axis 0 of an (N, 4) array walks a 4-wide inner loop
    and costs several times more. A maximum is exact: the peaks are those of ``abs().max``.
    """
    n, k = signals[0].shape
    buf = np.empty((len(signals), k, n))
    for i, y in enumerate(signals):
        np.abs(y.T, out=buf[i])
    return np.asarray(buf.max(axis=2))


def peak_stats(original: Array, scheduled: Array, peaks: Array | None = None) -> PeakStats:
    """:class:`PeakStats` of a signal (N, 4) before and after (``peaks``: their
    :func:`column_peaks` when the caller has them)."""
    po, ps = column_peaks(original, scheduled) if peaks is None else peaks
    top = float(po.max())
    return PeakStats(po, ps, (top - float(ps.max())) / top if top > 0 else 0.0)


def _rms(times: Array, y: Array) -> Array:
    """Trapezoidal RMS per column: one product with the interval widths (np.trapezoid's
    generic broadcasting cost more than the sum itself)."""
    T = float(times[-1] - times[0])
    y2 = y * y
    return np.sqrt(0.5 * ((times[1:] - times[:-1]) @ (y2[1:] + y2[:-1])) / T)


def rms_stats(times: Array, original: Array, new_times: Array, scheduled: Array) -> RmsStats:
    """:class:`RmsStats` of a signal, each on its own grid (trapezoidal rule)."""
    return RmsStats(_rms(times, original), _rms(new_times, scheduled))


def _check(P: PMCParameters, ps: Array, pt: Array | None) -> LimitCheck:
    """The check of one motion from its peak speeds and torques per motor (4,)."""
    # without torques (acceleration basis) a zero torque stands in: it keeps any limit, and
    # the torque entries of the check stay None
    v = check_limits(np.zeros(4) if pt is None else pt, ps, P.tau_max, P.omega_max)
    tq = torque_ok = excess = None
    if pt is not None:
        tq, torque_ok = float(pt.max()), v.torque_ok
        excess = max(0.0, v.torque_ratio - 1.0)
    return LimitCheck(
        peak_speed=float(ps.max()),
        speed_ok=v.speed_ok,
        speed_exceedance=max(0.0, v.speed_ratio - 1.0),
        peak_torque=tq,
        torque_ok=torque_ok,
        torque_exceedance=excess,
        ok=v.speed_ok and torque_ok is not False,
    )


def limits_of(
    P: PMCParameters,
    speeds: tuple[Array, Array],
    torques: tuple[Array, Array] | None,
    *,
    peaks: tuple[Array, Array | None, Array, Array | None] | None = None,
) -> Limits:
    """:class:`Limits` of the original and the scheduled motion (speeds, torques (N, 4)).

    ``peaks``: the per-motor peaks ``(speed, torque)`` of the original then of the scheduled
    motion (4,) when the caller has them (:func:`column_peaks`; torque ``None`` without
    torques); the arrays are then not read again.
    """
    if peaks is None:
        sig = [speeds[0], speeds[1]] + ([] if torques is None else [torques[0], torques[1]])
        pk = column_peaks(*sig)
        t0, t1 = (None, None) if torques is None else (pk[2], pk[3])
        peaks = (pk[0], t0, pk[1], t1)
    return Limits(
        tau_max=P.tau_max,
        omega_max=P.omega_max,
        original=_check(P, peaks[0], peaks[1]),
        scheduled=_check(P, peaks[2], peaks[3]),
    )
