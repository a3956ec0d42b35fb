"""Velocity scheduling by a time-step scaling function C_t (paper eq. 1-2, card section 6).

The scheduled trajectory keeps every pose sample and changes only the time steps,
``dt'_k = c * C(t_k) * dt_k`` with ``C(t) = 1 + sum_i A_i exp(-3 (t - t_i)^2 / B_i^2)`` and
``c`` chosen on the discrete grid so that the steps sum to the cycle time ``T`` (card decision).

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

from collections.abc import Sequence
from dataclasses import dataclass, field
from math import erf, pi, sqrt
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import SchedulingError
from .params import PMCParameters
from .trajectory import JointProfiles, PoseTrajectory

__all__ = [
    "AUTO_GAIN",
    "AUTO_GAIN_TORQUE",
    "MERGE_GAP",
    "CYCLE_TIME_RTOL",
    "CriticalPoint",
    "TABLE1_POINTS",
    "ScheduleResult",
    "ct",
    "ct_integral",
    "auto_critical_points",
    "scale_steps",
    "schedule",
]

Array = NDArray[np.float64]
CriticalPoint = tuple[float, float, float]  # (t_i / T, A_i, B_i / T)

#: Gain on ``peak/rms - 1`` of the automatic rule.
AUTO_GAIN = 1.0
#: The gain :func:`schedule` uses with ``basis="torque"`` (unless ``gain`` is given). The torque
#: envelope carries a static (gravity) part that no retiming lowers, so the same peak/RMS
#: ratio asks for less slowing: with 1.0 the sped-up rest of the Adept cycle rose above the
#: slowed peaks (-15 % at 1 Hz); a scan over 1-4 Hz gives 10-13 % at 1 Hz for 0.3-0.45 and
#: 0.35 sits mid-plateau (12 % at 1 Hz, 12-14 % at 2-4 Hz).
AUTO_GAIN_TORQUE = 0.35
#: Regions above RMS closer than this fraction of the narrower one are merged.
MERGE_GAP = 0.5
#: The scheduled grid keeps the cycle time to this relative tolerance.
CYCLE_TIME_RTOL = 1e-12
#: Paper Table 1: the critical points of the test cycle at 1 Hz, ``(t/T, A, B/T)``.
TABLE1_POINTS: tuple[CriticalPoint, ...] = (
    (0.15, 0.5, 0.15),
    (0.31, 0.3, 0.12),
    (0.69, 0.3, 0.12),
    (0.85, 0.5, 0.15),
)

Basis = Literal["torque", "acceleration"]
#: Time steps (s) inside which float64 holds the grid derivatives (they divide by step^4).
_STEP_RANGE = (1e-60, 1e60)
_SQRT3 = sqrt(3.0)


def _check_points(points: Any, field: str = "critical_points") -> list[CriticalPoint]:
    try:
        pts = [tuple(float(v) for v in p) for p in points]
    except (TypeError, ValueError) as exc:
        raise SchedulingError(
            f"{field}: expected a list of (t/T, A, B/T) triples or 'auto'", field=field
        ) from exc
    for i, p in enumerate(pts):
        if len(p) != 3:
            raise SchedulingError(
                f"{field}[{i}]: expected (t/T, A, B/T), got {len(p)} values", field=field, index=i
            )
        t, A, B = p
        if not all(np.isfinite(p)):
            raise SchedulingError(f"{field}[{i}]: values must be finite", field=field, index=i)
        if not 0.0 <= t <= 1.0:
            raise SchedulingError(f"{field}[{i}].t: t/T = {t} outside [0, 1]", field=field, index=i)
        if A <= -1.0:
            raise SchedulingError(
                f"{field}[{i}].A: A = {A} must be > -1 (C_t must stay positive)",
                field=field,
                index=i,
            )
        if B <= 0.0:
            raise SchedulingError(f"{field}[{i}].B: B/T = {B} must be > 0", field=field, index=i)
    return [(p[0], p[1], p[2]) for p in pts]


def _bumps(t: Array, cycle_time: float, points: Sequence[CriticalPoint]) -> Array:
    """``sum_i A_i exp(-3 (t - t_i)^2 / B_i^2)`` with t_i, B_i scaled by T (eq. 1)."""
    out = np.zeros_like(t)
    for tr, A, Br in points:
        ti, Bi = tr * cycle_time, Br * cycle_time
        out += A * np.exp(-3.0 * ((t - ti) / Bi) ** 2)
    return out


def ct_integral(cycle_time: float, points: Sequence[CriticalPoint]) -> float:
    """``sum_i A_i int_0^T exp(-3 (t - t_i)^2 / B_i^2) dt`` in closed form with ``erf``.

    ``int_0^T exp(-3 (t - t_i)^2 / B^2) dt = B sqrt(pi/3) / 2 * (erf(sqrt3 (T - t_i)/B)
    + erf(sqrt3 t_i / B))``.
    """
    T = float(cycle_time)
    total = 0.0
    for tr, A, Br in _check_points(points):
        ti, B = tr * T, Br * T
        total += A * B * sqrt(pi / 3.0) / 2.0 * (erf(_SQRT3 * (T - ti) / B) + erf(_SQRT3 * ti / B))
    return total


def ct(t: ArrayLike, cycle_time: float, critical_points: Sequence[CriticalPoint]) -> Array:
    """The normalised time-step scaling function of eq. 2.

    Parameters
    ----------
    t : array_like
        Times from the start of the cycle (s), in ``[0, T]``.
    cycle_time : float
        ``T`` (s).
    critical_points : sequence of (t_i/T, A_i, B_i/T)

    Returns
    -------
    ndarray
        ``C_t(t) = (1 + sum A_i exp(-3 (t - t_i)^2 / B_i^2)) * T / (T + sum A_i int_0^T ...)``;
        its integral over ``[0, T]`` is ``T``.
    """
    if not (np.isfinite(cycle_time) and cycle_time > 0):
        raise SchedulingError(f"cycle_time: must be > 0, got {cycle_time}", field="cycle_time")
    pts = _check_points(critical_points)
    tt = np.asarray(t, dtype=float)
    return (1.0 + _bumps(tt, cycle_time, pts)) * (
        cycle_time / (cycle_time + ct_integral(cycle_time, pts))
    )


def scale_steps(
    times: Array, cycle_time: float, points: Sequence[CriticalPoint]
) -> tuple[Array, Array]:
    """Scheduled grid and per-step factor: ``dt'_k = c C(t_k) dt_k``, ``sum dt' = T``.

    ``times`` must already span ``cycle_time``; ``C`` is evaluated at the start of each step
    and ``c`` normalises on this discrete grid (card section 6). Returns ``(times', ct)``
    with ``ct`` of shape (N-1,): ``dt'_k / dt_k``.
    """
    t0 = times[0]
    dt = np.diff(times)
    raw = 1.0 + _bumps(times[:-1] - t0, cycle_time, points)
    if not (raw > 0).all():
        k = int(np.argmin(raw > 0))
        raise SchedulingError(
            f"critical_points: C_t <= 0 at step {k}; the sum of negative A_i is too large",
            field="critical_points",
            index=k,
        )
    c = 1.0 / float(np.dot(raw, dt / cycle_time))  # scale-free: no overflow at T ~ 1e308
    factor = c * raw
    new_dt = factor * dt
    out = np.empty_like(times)
    out[0] = t0
    np.cumsum(new_dt, out=out[1:])
    out[1:] += t0
    out[-1] = t0 + cycle_time  # the cumulative sum equals it to rounding; pin the end exactly
    steps = np.diff(out)
    if not (c > 0.0 and (steps > 0.0).all()):
        # A bump so tall (or narrow) that the normalisation squeezes the other steps below the
        # float resolution of t: the grid collapses. The critical points did it, not the times.
        k = int(np.argmin(steps > 0.0)) if c > 0.0 else 0
        raise SchedulingError(
            f"critical_points: the scheduled time steps collapse at step {k} "
            f"(C_t ranges over {float(raw.min()):.3g} .. {float(raw.max()):.3g} before "
            "normalisation); lower A_i or widen B_i",
            field="critical_points",
            index=k,
        )
    return out, factor


def _regions(times: Array, e: Array, level: float) -> list[tuple[int, int]]:
    """Maximal index ranges ``[s, f)`` where ``e > level``, close ones merged (rule step 2)."""
    above = e > level
    edges = np.flatnonzero(np.diff(above.astype(np.int8)))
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
    e = np.abs(signal).max(axis=1)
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


def _peaks(original: Array, scheduled: Array) -> dict[str, Any]:
    po, ps = np.abs(original).max(axis=0), np.abs(scheduled).max(axis=0)
    top = float(po.max())
    return {
        "original": po,
        "scheduled": ps,
        "reduction": (top - float(ps.max())) / top if top > 0 else 0.0,
    }


def _rms(times: Array, y: Array) -> Array:
    T = float(times[-1] - times[0])
    return np.sqrt(np.trapezoid(y * y, times, axis=0) / T)


def retime_profiles(
    base: PoseTrajectory, new_times: Array, *, poses: bool = True
) -> tuple[JointProfiles, Array | None, Array | None]:
    """Joint profiles and pose derivatives on a re-timed grid, by the chain rule in time.

    The scheduled motion is ``x(t(t'))`` with the same samples; with ``s_n = d^n t'/dt^n``
    (differentiated on the original grid) ``d/dt' = (1/s_1) d/dt``, so
    ``v' = v/s1``, ``a' = a/s1^2 - v s2/s1^3``,
    ``j' = j/s1^3 - 3 a s2/s1^4 - v s3/s1^4 + 3 v s2^2/s1^5``.
    Returns ``(joints, pose velocities, pose accelerations)``; the pose terms are ``None``
    unless ``poses``.
    """
    s1, s2, s3 = base.derivative(new_times)
    if not (s1 > 0.0).all():
        k = int(np.argmin(s1 > 0.0))
        raise SchedulingError(
            f"critical_points: the time map is not resolved by the grid at sample {k} "
            "(dt'/dt <= 0 there: C_t changes faster than the sample spacing); widen B_i or "
            "use more samples",
            field="critical_points",
            index=k,
        )
    i1 = (1.0 / s1)[:, None]
    q2 = (s2 / s1)[:, None]
    q3 = (s3 / s1)[:, None]
    i2 = i1 * i1
    J = base.joints
    v, a, j = J.psi_dot, J.psi_ddot, J.psi_dddot
    pd = v * i1
    pdd = (a - v * q2) * i2
    pddd = (j - 3.0 * a * q2 - v * (q3 - 3.0 * q2 * q2)) * (i2 * i1)
    xv = xa = None
    if poses:
        xv = base.velocities * i1
        xa = (base.accelerations - base.velocities * q2) * i2
    return JointProfiles(J.psi, pd, pdd, pddd), xv, xa


@dataclass(frozen=True)
class ScheduleResult:
    """Outcome of :func:`schedule`.

    Attributes
    ----------
    times : ndarray (N,)
        Scheduled time grid (s); ``times[-1] - times[0] == cycle_time``.
    ct : ndarray (N-1,)
        Per-step factor ``dt'_k / dt_k`` (the normalised ``C_t`` on the grid).
    critical_points : list of (t_i/T, A_i, B_i/T)
    original, scheduled : JointProfiles
        Motor profiles before (uniformly re-timed to ``cycle_time``) and after scheduling.
    peaks : dict
        ``peaks[basis] = {"original": (4,), "scheduled": (4,), "reduction": float}`` for
        ``"acceleration"`` (max |psi_ddot|), and ``"torque"`` when dynamics were evaluated;
        ``reduction`` is the fraction by which the largest of the four peaks dropped.
    rms : dict
        RMS per motor of the same quantities: ``rms[k] = {"original": (4,), "scheduled": (4,)}``.
    torque_original, torque_scheduled : ndarray (N, 4) or None
        Motor torques (N m) when dynamics were evaluated.
    limits : dict or None
        Whether each trajectory keeps the torque and speed limits, and by how much not.
    """

    times: Array
    ct: Array
    critical_points: list[CriticalPoint]
    cycle_time: float
    basis: str
    original: JointProfiles
    scheduled: JointProfiles
    peaks: dict[str, dict[str, Any]]
    rms: dict[str, dict[str, Array]]
    trajectory: PoseTrajectory
    torque_original: Array | None = None
    torque_scheduled: Array | None = None
    limits: dict[str, Any] | None = None
    status: str = "ok"
    message: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def cycle_time_error(self) -> float:
        """Relative error of the scheduled cycle time."""
        return abs(float(self.times[-1] - self.times[0]) - self.cycle_time) / self.cycle_time


def _limits(
    params: PMCParameters, torques: dict[str, Array] | None, speeds: dict[str, Array]
) -> dict[str, Any]:
    out: dict[str, Any] = {"tau_max": params.tau_max, "omega_max": params.omega_max}
    for name in ("original", "scheduled"):
        entry: dict[str, Any] = {}
        w = float(np.abs(speeds[name]).max())
        entry["peak_speed"] = w
        entry["speed_ok"] = w <= params.omega_max
        entry["speed_exceedance"] = max(0.0, w / params.omega_max - 1.0)
        if torques is not None:
            tq = float(np.abs(torques[name]).max())
            entry["peak_torque"] = tq
            entry["torque_ok"] = tq <= params.tau_max
            entry["torque_exceedance"] = max(0.0, tq / params.tau_max - 1.0)
        entry["ok"] = entry["speed_ok"] and entry.get("torque_ok", True)
        out[name] = entry
    return out


def _check_finite(
    peaks: dict[str, dict[str, Any]],
    rms: dict[str, dict[str, Array]],
    limits: dict[str, Any],
    wrench: ArrayLike | None,
    *,
    times_field: str,
    extreme: bool = False,
) -> None:
    """Raise when float64 overflowed, naming the input that did it; the result would carry NaN.

    The peaks, RMS and peak speeds are maxima and means over every sample, so a NaN or inf
    anywhere shows in them (no extra pass over the (N, 4) arrays). The original motion
    overflowing is the time scale's fault (a 1e-300 s cycle: ``times_field``), its torques the
    wrench's or the robot's; the scheduled ones alone overflowing are the critical points',
    unless the steps are ``extreme`` (outside ``_STEP_RANGE``: the time scale again).
    """

    def finite(name: str, which: str) -> bool:
        values = [peaks[name][which], rms[name][which]]
        if name == "acceleration":
            values.append(limits[which]["peak_speed"])
        return all(bool(np.isfinite(v).all()) for v in values)

    if not finite("acceleration", "original") or (
        extreme and not all(finite(name, "scheduled") for name in peaks)
    ):
        raise SchedulingError(
            f"{times_field}: the motor profiles overflow float64 at this time scale",
            field=times_field,
        )
    if "torque" in peaks and not finite("torque", "original"):
        field = "wrench" if wrench is not None else "robot"
        raise SchedulingError(f"{field}: the motor torques overflow float64", field=field)
    if not all(finite(name, "scheduled") for name in peaks):
        raise SchedulingError(
            "critical_points: the scheduled motor profiles overflow float64 "
            "(C_t varies too much); lower A_i or widen B_i",
            field="critical_points",
        )


def schedule(
    trajectory: PoseTrajectory,
    critical_points: str | Sequence[CriticalPoint] = "auto",
    basis: Basis = "torque",
    params: PMCParameters | None = None,
    cycle_time: float | None = None,
    *,
    wrench: ArrayLike | None = None,
    gain: float | None = None,
    max_jerk_ratio: float | None = None,
) -> ScheduleResult:
    """Schedule the velocity along a trajectory with ``C_t`` (eq. 1-2).

    Parameters
    ----------
    trajectory : PoseTrajectory
        The path and its original timing.
    critical_points : "auto", "optimal" or sequence of (t_i/T, A_i, B_i/T)
        ``"auto"`` applies the rule of the module docstring on ``basis``; ``"optimal"``
        minimises the peak of ``basis`` (:func:`pmc_core.optimal.optimal_schedule`, default
        options).
    basis : {"torque", "acceleration"}
        Signal the automatic rule looks at. Torques use the 11-body dynamics.
    params : PMCParameters, optional
        Robot; defaults to the trajectory's.
    cycle_time : float, optional
        ``T`` (s); default ``trajectory.duration``. When it differs, the trajectory is first
        re-timed uniformly to ``T`` (that is the "original" of the result).
    wrench : array_like (6,) or (N, 6), optional
        External wrench ``[n; f]`` on the peppermill at C, for the torques.
    gain : float, optional
        Gain of the automatic rule; default :data:`AUTO_GAIN_TORQUE` on torques,
        :data:`AUTO_GAIN` on accelerations.
    max_jerk_ratio : float, optional
        ``"optimal"`` only: cap on the peak motor jerk relative to the unscheduled one.

    Returns
    -------
    ScheduleResult
        Every pose kept; the cycle time kept to :data:`CYCLE_TIME_RTOL`.
    """
    if basis not in ("torque", "acceleration"):
        raise SchedulingError(
            f"basis: expected 'torque' or 'acceleration', got {basis!r}", field="basis"
        )
    if isinstance(critical_points, str) and critical_points == "optimal":
        from .optimal import optimal_schedule

        return optimal_schedule(
            trajectory, basis, params, cycle_time, wrench=wrench, gain=gain,
            max_jerk_ratio=max_jerk_ratio,
        )  # fmt: skip
    if max_jerk_ratio is not None:
        raise SchedulingError(
            "max_jerk_ratio: applies only to critical_points='optimal'", field="max_jerk_ratio"
        )
    P = trajectory.params if params is None else params
    T = trajectory.duration if cycle_time is None else float(cycle_time)
    if not (np.isfinite(T) and T > 0):
        raise SchedulingError(f"cycle_time: must be > 0, got {cycle_time}", field="cycle_time")
    base = trajectory
    if P is not trajectory.params or abs(T - trajectory.duration) > 1e-15 * T:
        t = trajectory.times
        base = PoseTrajectory.__new__(PoseTrajectory)
        base.params = P
        base.poses = trajectory.poses
        base.times = t[0] + (t - t[0]) * (T / trajectory.duration)
    use_torque = basis == "torque"
    tau0 = None
    if use_torque:
        from .dynamics import inverse_dynamics

        tau0 = inverse_dynamics(
            base.poses, base.velocities, base.accelerations, P, wrench, check=False
        )
    if isinstance(critical_points, str):
        if critical_points != "auto":
            raise SchedulingError(
                f"critical_points: expected 'auto' or a list of (t/T, A, B/T), "
                f"got {critical_points!r}",
                field="critical_points",
            )
        signal = tau0 if tau0 is not None else base.joints.psi_ddot
        if gain is None:
            gain = AUTO_GAIN_TORQUE if use_torque else AUTO_GAIN
        points = auto_critical_points(base.times, signal, gain=gain)
    else:
        points = _check_points(critical_points)
    times_field = "times" if cycle_time is None else "cycle_time"
    # Grid derivatives divide by step^4: beyond these steps float64 breaks them, and a failure
    # of the scheduled grid is the time scale's fault, not the critical points'.
    step = T / (len(base.times) - 1)
    extreme = not _STEP_RANGE[0] < step < _STEP_RANGE[1]
    try:
        new_times, factor = scale_steps(base.times, T, points)
        scheduled, xv, xa = retime_profiles(base, new_times, poses=use_torque)
    except SchedulingError as exc:
        if extreme and exc.field == "critical_points":
            raise SchedulingError(
                f"{times_field}: time steps of {step:.3g} s are beyond float64's range for "
                "the grid derivatives",
                field=times_field,
            ) from exc
        raise
    result = assemble_result(
        base,
        new_times,
        factor,
        points,
        T,
        basis,
        P,
        wrench,
        tau0,
        scheduled,
        xv,
        xa,
        trajectory=base._retimed(new_times),  # scale_steps checked it strictly increasing
    )
    _check_finite(
        result.peaks, result.rms, result.limits or {}, wrench,
        times_field=times_field, extreme=extreme,
    )  # fmt: skip
    return result


def assemble_result(
    base: PoseTrajectory,
    new_times: Array,
    factor: Array,
    points: list[CriticalPoint],
    T: float,
    basis: str,
    P: PMCParameters,
    wrench: ArrayLike | None,
    tau0: Array | None,
    scheduled: JointProfiles,
    xv: Array | None,
    xa: Array | None,
    *,
    trajectory: PoseTrajectory,
    status: str = "ok",
    message: str = "",
    extra: dict[str, Any] | None = None,
) -> ScheduleResult:
    """The :class:`ScheduleResult` of a re-timing: peaks, RMS, torques and limits.

    ``scheduled, xv, xa`` are :func:`retime_profiles` of ``base`` on ``new_times``; ``tau0``
    the original torques (torque basis only). Shared by :func:`schedule` and the optimiser,
    so every scheduler reports the same quantities the same way.
    """
    original = base.joints
    peaks = {"acceleration": _peaks(original.psi_ddot, scheduled.psi_ddot)}
    rms = {
        "acceleration": {
            "original": _rms(base.times, original.psi_ddot),
            "scheduled": _rms(new_times, scheduled.psi_ddot),
        }
    }
    tau1 = None
    torques = None
    if basis == "torque":
        from .dynamics import inverse_dynamics

        assert tau0 is not None and xv is not None and xa is not None
        tau1 = inverse_dynamics(base.poses, xv, xa, P, wrench, check=False)
        peaks["torque"] = _peaks(tau0, tau1)
        rms["torque"] = {"original": _rms(base.times, tau0), "scheduled": _rms(new_times, tau1)}
        torques = {"original": tau0, "scheduled": tau1}
    limits = _limits(P, torques, {"original": original.psi_dot, "scheduled": scheduled.psi_dot})
    return ScheduleResult(
        times=new_times,
        ct=factor,
        critical_points=points,
        cycle_time=T,
        basis=basis,
        original=original,
        scheduled=scheduled,
        peaks=peaks,
        rms=rms,
        trajectory=trajectory,
        torque_original=tau0,
        torque_scheduled=tau1,
        limits=limits,
        status=status,
        message=message,
        extra={} if extra is None else extra,
    )
