"""Encodings of fixed-period setpoints: a page of ticks as JSON (:func:`setpoints_json`), the
cam table as CSV (:func:`to_cam_csv`), and the per-axis limit check (:func:`axis_limits_json`).

Times are seconds and torques N·m always; poses are in ``length_unit`` / ``angle_unit`` and
motor angles, rates and accelerations in ``angle_unit`` (per s, per s²). Motor columns are in
the order of ``psi``: ``1L, 1R, 2L, 2R`` (``psi1 .. psi4``).
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..units import pose_scale

if TYPE_CHECKING:  # pragma: no cover (pmc_core.scheduling.setpoints loads scipy.interpolate)
    from ..scheduling.axis_limits import AxisCheck, AxisLimits
    from ..scheduling.setpoints import Setpoints

Array = NDArray[np.float64]

__all__ = [
    "SETPOINT_FIELDS",
    "DEFAULT_SETPOINT_FIELDS",
    "setpoints_json",
    "cam_columns",
    "cam_head",
    "cam_rows",
    "to_cam_csv",
    "write_cam_csv",
    "axis_limits_json",
]

#: The fields a page or a cam table may carry, in the order of the columns.
SETPOINT_FIELDS: tuple[str, ...] = ("poses", "psi", "psi_dot", "psi_ddot", "torque")
#: The fields given when none are asked for.
DEFAULT_SETPOINT_FIELDS: tuple[str, ...] = ("psi", "psi_dot", "torque")
#: Decimals accepted by ``decimals`` (float64 carries about 17 significant digits).
MAX_DECIMALS = 17
_POSE_COLUMNS = ("x", "y", "z", "phi")


def _fields(fields: Sequence[str]) -> tuple[str, ...]:
    if isinstance(fields, str):
        fields = (fields,)
    out: list[str] = []
    for f in fields:
        if f not in SETPOINT_FIELDS:
            raise ParameterError(
                f"fields: {f!r} is not one of {', '.join(SETPOINT_FIELDS)}", field="fields"
            )
        if f not in out:
            out.append(f)
    if not out:
        raise ParameterError("fields: give at least one field", field="fields")
    return tuple(out)


def _count(name: str, value: object, low: int, allow_none: bool = False) -> int | None:
    if value is None and allow_none:
        return None
    ok = isinstance(value, numbers.Integral) and not isinstance(value, bool | np.bool_)
    if not ok or int(value) < low:  # type: ignore[call-overload]
        raise ParameterError(f"{name}: must be an integer >= {low}, got {value!r}", field=name)
    return int(value)  # type: ignore[call-overload]


def _scales(length_unit: str, angle_unit: str) -> dict[str, Array | float]:
    """Factor from SI to the requested units per field."""
    pose = 1.0 / pose_scale(length_unit, angle_unit)
    a = float(pose[3])
    return {"poses": pose, "psi": a, "psi_dot": a, "psi_ddot": a, "torque": 1.0}


def _units(length_unit: str, angle_unit: str) -> dict[str, str]:
    return {
        "t": "s",
        "poses": f"x, y, z {length_unit}; phi {angle_unit}",
        "psi": angle_unit,
        "psi_dot": f"{angle_unit}/s",
        "psi_ddot": f"{angle_unit}/s^2",
        "torque": "N*m",
    }


def _page(
    setpoints: Setpoints,
    fields: Sequence[str],
    decimals: int | None,
    offset: int,
    limit: int | None,
    length_unit: str,
    angle_unit: str,
) -> tuple[tuple[str, ...], Array, dict[str, Array]]:
    """The checked fields, the page's times and its arrays in the requested units."""
    names = _fields(fields)
    d = _count("decimals", decimals, 0, allow_none=True)
    if d is not None and d > MAX_DECIMALS:
        raise ParameterError(f"decimals: must be <= {MAX_DECIMALS}, got {d}", field="decimals")
    start = _count("offset", offset, 0)
    n = _count("limit", limit, 1, allow_none=True)
    scale = _scales(length_unit, angle_unit)
    assert start is not None
    sl = slice(start, None if n is None else start + n)
    times = setpoints.times[sl]
    arrays = {f: getattr(setpoints, f)[sl] * scale[f] for f in names}
    if d is not None:
        times = np.round(times, d)
        arrays = {f: np.round(v, d) for f, v in arrays.items()}
    return names, times, arrays


def setpoints_json(
    setpoints: Setpoints,
    *,
    fields: Sequence[str] = DEFAULT_SETPOINT_FIELDS,
    decimals: int | None = None,
    offset: int = 0,
    limit: int | None = None,
    length_unit: str = "m",
    angle_unit: str = "rad",
) -> dict[str, Any]:
    """A page of setpoints: ``{"period", "total", "offset", "times", ...fields}``.

    Parameters
    ----------
    setpoints : Setpoints
    fields : sequence of str
        A subset of :data:`SETPOINT_FIELDS` (``poses``, ``psi``, ``psi_dot``, ``psi_ddot``,
        ``torque``); each is an (M, 4) array of the page.
    decimals : int, optional
        Round the times and every field to this many decimals (``period`` is not rounded).
    offset, limit : int
        The page: ticks ``offset .. offset + limit - 1`` (``limit`` None: to the end; an
        offset at or past ``total`` gives an empty page). Stateless: the same setpoints
        with another offset give the next page, identical to slicing the whole.
    length_unit, angle_unit : str
        Units of the poses and of the motor angles (rates per second).

    Returns
    -------
    dict
        ``period`` (s), ``total`` (ticks of the whole), ``offset``, ``times`` (s) and the
        fields, as numpy arrays (the service encodes them with orjson, the CLI with
        :func:`pmc_core.io.json.plain`).

    Raises
    ------
    ParameterError
        Naming ``fields``, ``decimals``, ``offset``, ``limit`` or a unit.
    """
    names, times, arrays = _page(
        setpoints, fields, decimals, offset, limit, length_unit, angle_unit
    )
    out: dict[str, Any] = {
        "period": float(setpoints.period),
        "total": len(setpoints),
        "offset": int(offset),
        "times": times,
    }
    out.update(arrays)
    return out


def cam_columns(fields: Sequence[str] = DEFAULT_SETPOINT_FIELDS) -> list[str]:
    """Column names of a cam table: ``t``, then ``psi1 .. psi4`` etc. per field
    (``x, y, z, phi`` for the poses)."""
    cols = ["t"]
    for f in _fields(fields):
        cols += list(_POSE_COLUMNS) if f == "poses" else [f"{f}{i}" for i in range(1, 5)]
    return cols


def to_cam_csv(
    setpoints: Setpoints,
    *,
    fields: Sequence[str] = DEFAULT_SETPOINT_FIELDS,
    decimals: int | None = None,
    offset: int = 0,
    limit: int | None = None,
    length_unit: str = "m",
    angle_unit: str = "rad",
) -> str:
    """The cam table as CSV text: ``#`` comment lines with the units, the header
    ``t,psi1,psi2,psi3,psi4,psi_dot1,...`` (:func:`cam_columns`), one tick a line.

    Arguments as :func:`setpoints_json`; the numbers are the same as its page's (``decimals``
    fixed-point, else the shortest text that reads back exactly). The lines are
    :func:`cam_head` and the page's :func:`cam_rows`.
    """
    rows = cam_rows(setpoints, fields=fields, decimals=decimals, offset=offset, limit=limit,
                    length_unit=length_unit, angle_unit=angle_unit)  # fmt: skip
    head = cam_head(setpoints, fields=fields, offset=offset, count=len(rows),
                    length_unit=length_unit, angle_unit=angle_unit)  # fmt: skip
    return "\n".join([*head, *rows]) + "\n"


def cam_head(
    setpoints: Setpoints,
    *,
    fields: Sequence[str] = DEFAULT_SETPOINT_FIELDS,
    offset: int = 0,
    count: int,
    length_unit: str = "m",
    angle_unit: str = "rad",
) -> list[str]:
    """The lines of a cam table above its rows, for ``count`` ticks from ``offset``: the
    ``#`` comment lines (tick count, period, the page's ticks, motor order, units,
    interpolation) and the header of :func:`cam_columns`."""
    names = _fields(fields)
    units = _units(length_unit, angle_unit)
    return [
        f"# pmc cam table: {len(setpoints)} ticks, period {setpoints.period!r} s, "
        f"ticks {int(offset)}..{int(offset) + int(count) - 1}",
        "# motor columns 1..4 are motors 1L, 1R, 2L, 2R",
        "# units: t s; " + "; ".join(f"{f} {units[f]}" for f in names),
        "# " + setpoints.interpolation,
        ",".join(cam_columns(names)),
    ]


def cam_rows(
    setpoints: Setpoints,
    *,
    fields: Sequence[str] = DEFAULT_SETPOINT_FIELDS,
    decimals: int | None = None,
    offset: int = 0,
    limit: int | None = None,
    length_unit: str = "m",
    angle_unit: str = "rad",
) -> list[str]:
    """The rows of a cam table (no line ends), one a tick of the page (arguments as
    :func:`setpoints_json`): a page's rows are the whole table's rows of its ticks."""
    names, times, arrays = _page(
        setpoints, fields, decimals, offset, limit, length_unit, angle_unit
    )
    table = np.column_stack([times, *(arrays[f] for f in names)])
    fmt = (lambda v: f"{v:.{decimals}f}") if decimals is not None else (lambda v: repr(float(v)))
    return [",".join(fmt(v) for v in row) for row in table.tolist()]


def write_cam_csv(path: str | Path, setpoints: Setpoints, **options: Any) -> None:
    """Write :func:`to_cam_csv` of ``setpoints`` (same options) to ``path``."""
    Path(path).write_text(to_cam_csv(setpoints, **options), encoding="utf-8")


def _axis_check(c: AxisCheck, scale: float) -> dict[str, Any]:
    first = c.first_exceedance
    return {
        "peak": (c.peak * scale).tolist(),
        "limit": None if c.limit is None else (c.limit * scale).tolist(),
        "ok": bool(c.ok),
        "first_exceedance": None if first is None else {"time": first.time, "motor": first.motor},
    }


def axis_limits_json(limits: AxisLimits, *, angle_unit: str = "rad") -> dict[str, Any]:
    """``{"velocity", "acceleration", "jerk", "torque"}``, each ``{"peak": [4], "limit": [4]
    or None, "ok", "first_exceedance": {"time", "motor"} or None}``; velocity, acceleration
    and jerk in ``angle_unit`` per s, s², s³, torque in N·m; motors named 1L, 1R, 2L, 2R."""
    a = 1.0 / float(pose_scale("m", angle_unit)[3])
    return {
        "velocity": _axis_check(limits.velocity, a),
        "acceleration": _axis_check(limits.acceleration, a),
        "jerk": _axis_check(limits.jerk, a),
        "torque": _axis_check(limits.torque, 1.0),
    }
