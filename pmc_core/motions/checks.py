"""The checks of a motion's arguments, at the edge: each error names its argument (and the
point), with the value it got (docs/model.md section 8.6)."""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import TypeGuard

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import MAX_WAYPOINTS, MIN_SAMPLES
from ..errors import DimensionError, ParameterError, TrajectoryError
from .laws import LAWS

__all__ = ["MIN_LEG", "check_pose", "check_points", "check_length", "check_blends"]
__all__ += ["check_law", "check_timing", "is_real"]

Array = NDArray[np.float64]

#: Consecutive points closer than this (m) are the same point.
MIN_LEG = 1e-9


def is_real(value: object) -> TypeGuard[float]:
    """A real number, not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def check_pose(value: ArrayLike, field: str) -> Array:
    """One pose ``[xc, yc, zc, phi]`` (m, rad), shape (4,), finite."""
    try:
        x = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TrajectoryError(
            f"{field}: expected a pose [xc, yc, zc, phi] of 4 numbers, got {value!r}", field=field
        ) from None
    if x.shape != (4,):
        raise DimensionError(field, "(4,)", x.shape)
    if not np.isfinite(x).all():
        raise TrajectoryError(f"{field}: NaN or inf in {x.tolist()}", field=field)
    return x


def check_points(value: ArrayLike) -> Array:
    """2 to :data:`MAX_WAYPOINTS` poses (P, 4), finite, no two consecutive positions closer
    than :data:`MIN_LEG` (the second of such a pair is named)."""
    try:
        x = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TrajectoryError(
            "points: expected poses [xc, yc, zc, phi], shape (P, 4)", field="points"
        ) from None
    if x.ndim != 2 or x.shape[1] != 4:
        raise DimensionError("points", "(P, 4)", x.shape)
    if not 2 <= x.shape[0] <= MAX_WAYPOINTS:
        raise TrajectoryError(
            f"points: expected 2 to {MAX_WAYPOINTS} points, got {x.shape[0]}", field="points"
        )
    finite = np.isfinite(x).all(axis=1)
    if not finite.all():
        i = int(np.argmin(finite))
        raise TrajectoryError(f"points[{i}]: NaN or inf", field="points", index=i)
    gap = np.linalg.norm(np.diff(x[:, :3], axis=0), axis=1)
    if (gap < MIN_LEG).any():
        i = int(np.argmax(gap < MIN_LEG)) + 1
        turn = x[i, 3] != x[i - 1, 3]
        why = (
            "turns phi without moving, which no path by arc length can carry; give the turn "
            "to a segment that moves"
            if turn
            else "the same point twice"
        )
        raise TrajectoryError(
            f"points[{i}]: at the position of points[{i - 1}] ({gap[i - 1]:.3g} m apart): {why}",
            field="points",
            index=i,
        )
    return x


def check_length(value: object, field: str) -> float:
    """A finite length >= 0 (m)."""
    if not (is_real(value) and np.isfinite(value) and value >= 0.0):
        raise TrajectoryError(
            f"{field}: must be a finite length >= 0 (m), got {value!r}", field=field
        )
    return float(value)


def check_blends(value: object, count: int) -> tuple[Array | None, bool]:
    """``blend``: ``None`` (the largest that fits), one number or ``count`` numbers, each
    finite and > 0 (m). Returns ``(blends or None, whether one per point was given)``."""
    if value is None:
        return None, False
    if is_real(value):
        values = np.full(count, float(value))
        per_point = False
    elif isinstance(value, Sequence | np.ndarray) and not isinstance(value, str):
        values = np.array(value, dtype=float) if len(value) else np.zeros(0)
        if values.shape != (count,):
            raise TrajectoryError(
                f"blend: expected one number or {count} (one per interior point), got {len(value)}",
                field="blend",
            )
        per_point = True
    else:
        raise TrajectoryError(f"blend: expected a number (m), got {value!r}", field="blend")
    bad = ~(np.isfinite(values) & (values > 0.0))
    if bad.any():
        j = int(np.argmax(bad))
        name = f"blend[{j}]" if per_point else "blend"
        raise TrajectoryError(
            f"{name}: must be finite and > 0 (m), got {values[j]!r}",
            field="blend",
            index=j if per_point else None,
        )
    return values, per_point


def check_law(law: object) -> str:
    """``law``: a key of :data:`~pmc_core.motions.laws.LAWS`."""
    if not isinstance(law, str) or law not in LAWS:
        raise ParameterError(
            f"law: expected one of {', '.join(map(repr, LAWS))}, got {law!r}", field="law"
        )
    return law


def check_timing(law: object, cycle_time: object, samples: object) -> tuple[str, float, int]:
    """``law`` (:func:`check_law`), ``cycle_time`` (s, finite, > 0), ``samples`` (an integer
    >= :data:`~pmc_core.defaults.MIN_SAMPLES`)."""
    law = check_law(law)
    if not (is_real(cycle_time) and np.isfinite(cycle_time) and cycle_time > 0):
        raise TrajectoryError(
            f"cycle_time: must be finite and > 0 (s), got {cycle_time!r}", field="cycle_time"
        )
    if not (is_real(samples) and float(samples).is_integer() and samples >= MIN_SAMPLES):
        raise TrajectoryError(
            f"samples: must be an integer >= {MIN_SAMPLES}, got {samples!r}", field="samples"
        )
    return law, float(cycle_time), int(samples)
