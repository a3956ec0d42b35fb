"""The time-step scaling function C_t (paper eq. 1-2) and the scheduled time grid.

The scheduled trajectory keeps every pose sample and changes only the time steps,
``dt'_k = c * C(t_k) * dt_k`` with ``C(t) = 1 + sum_i A_i exp(-3 (t - t_i)^2 / B_i^2)`` and
``c`` chosen on the discrete grid so that the steps sum to the cycle time ``T``
(docs/model.md section 6).
"""

from __future__ import annotations

from collections.abc import Sequence
from math import erf, pi, sqrt
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import SchedulingError

Array = NDArray[np.float64]

__all__ = [
    "CriticalPoint",
    "CYCLE_TIME_RTOL",
    "TABLE1_POINTS",
    "check_points",
    "ct_integral",
    "ct",
    "grid_from_steps",
    "scale_steps",
]


CriticalPoint = tuple[float, float, float]  # (t_i / T, A_i, B_i / T)


#: The scheduled grid keeps the cycle time to this relative tolerance.
CYCLE_TIME_RTOL = 1e-12
#: Paper Table 1: the critical points of the test cycle at 1 Hz, ``(t/T, A, B/T)``.
TABLE1_POINTS: tuple[CriticalPoint, ...] = (
    (0.15, 0.5, 0.15),
    (0.31, 0.3, 0.12),
    (0.69, 0.3, 0.12),
    (0.85, 0.5, 0.15),
)


_SQRT3 = sqrt(3.0)


def check_points(points: Any, field: str = "critical_points") -> list[CriticalPoint]:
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
    if not points:
        return out
    # every bump's exponential in one (k, ...) pass, summed in the points' order
    ti = np.array([tr * cycle_time for tr, _, _ in points]).reshape((-1,) + (1,) * t.ndim)
    Bi = np.array([Br * cycle_time for _, _, Br in points]).reshape(ti.shape)
    e = t - ti
    e /= Bi
    np.square(e, out=e)
    e *= -3.0
    np.exp(e, out=e)
    for (_, A, _), ei in zip(points, e, strict=True):
        out += A * ei
    return out


def ct_integral(cycle_time: float, points: Sequence[CriticalPoint]) -> float:
    """``sum_i A_i int_0^T exp(-3 (t - t_i)^2 / B_i^2) dt`` in closed form with ``erf``.

    ``int_0^T exp(-3 (t - t_i)^2 / B^2) dt = B sqrt(pi/3) / 2 * (erf(sqrt3 (T - t_i)/B)
    + erf(sqrt3 t_i / B))``.
    """
    T = float(cycle_time)
    total = 0.0
    for tr, A, Br in check_points(points):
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
    pts = check_points(critical_points)
    tt = np.asarray(t, dtype=float)
    return (1.0 + _bumps(tt, cycle_time, pts)) * (
        cycle_time / (cycle_time + ct_integral(cycle_time, pts))
    )


def grid_from_steps(t0: float, steps: Array, cycle_time: float) -> Array:
    """The time grid ``t0 + cumsum(steps)`` (N,), its end pinned to ``t0 + cycle_time`` (the
    steps sum to it to rounding). The one construction of a scheduled grid."""
    out = np.empty(steps.shape[0] + 1)
    out[0] = t0
    np.cumsum(steps, out=out[1:])
    out[1:] += t0
    out[-1] = t0 + cycle_time
    return out


def scale_steps(
    times: Array, cycle_time: float, points: Sequence[CriticalPoint]
) -> tuple[Array, Array]:
    """Scheduled grid and per-step factor: ``dt'_k = c C(t_k) dt_k``, ``sum dt' = T``.

    ``times`` must already span ``cycle_time``; ``C`` is evaluated at the start of each step
    and ``c`` normalises on this discrete grid (docs/model.md section 6). Returns ``(times', ct)``
    with ``ct`` of shape (N-1,): ``dt'_k / dt_k``.
    """
    t0 = times[0]
    dt = times[1:] - times[:-1]  # np.diff, without its call overhead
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
    out = grid_from_steps(t0, factor * dt, cycle_time)
    steps = out[1:] - out[:-1]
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
