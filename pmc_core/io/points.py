"""Waypoints as CSV: the header ``x,y,z,phi``, one point per line, read into a motion
(:func:`pmc_core.motions.waypoints`) whose errors about a point name its line.

::

    # pick, over the fixture, place (mm, degrees)
    x,y,z,phi
    150,362.1,-450,0
    ...

``x, y, z`` in metres or millimetres and ``phi`` in radians or degrees, as the caller says; blank
lines and lines starting with ``#`` are skipped, a UTF-8 byte-order mark is accepted.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import DEFAULT_LAW
from ..errors import ParameterError, PmcError
from ..motions import waypoints
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from ..units import AngleUnit, LengthUnit, pose_scale
from .csv import CsvError, row_values

__all__ = ["POINTS_CSV_HEADER", "parse_points_csv", "read_points_csv", "waypoints_csv"]

Array = NDArray[np.float64]

#: The columns of a waypoints file, in order.
POINTS_CSV_HEADER = ("x", "y", "z", "phi")


def parse_points_csv(
    text: str | Iterable[str],
    *,
    length_unit: LengthUnit = "m",
    angle_unit: AngleUnit = "rad",
    source: str = "csv",
) -> tuple[Array, NDArray[np.int_]]:
    """Points (P, 4) in metres and radians, and the file line of each (1-based).

    Raises
    ------
    CsvError
        A missing or wrong header, a row without four numbers, a NaN or inf; naming the line.
    """
    try:
        scale = pose_scale(length_unit, angle_unit)
    except ParameterError as exc:
        raise CsvError(exc.message, line=None, source=source, field=exc.field) from None
    names = ",".join(POINTS_CSV_HEADER)
    rows: list[list[float]] = []
    numbers: list[int] = []
    header = False
    for n, raw in enumerate(text.splitlines() if isinstance(text, str) else text, start=1):
        line = raw.strip().lstrip("\ufeff") if n == 1 else raw.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split(",")]
        if not header:
            if tuple(c.lower() for c in cells) != POINTS_CSV_HEADER:
                raise CsvError(
                    f"expected the header '{names}', found {line[:60]!r}", line=n, source=source
                )
            header = True
            continue
        if len(cells) != len(POINTS_CSV_HEADER):
            raise CsvError(
                f"expected 4 values ({names}), found {len(cells)}", line=n, source=source
            )
        rows.append(row_values(POINTS_CSV_HEADER, cells, n, source))
        numbers.append(n)
    if not header:
        raise CsvError(f"empty file: expected the header '{names}'", line=1, source=source)
    return np.asarray(rows, dtype=float).reshape(-1, 4) * scale, np.asarray(numbers, dtype=int)


def waypoints_csv(
    text: str | Iterable[str],
    *,
    blend: float | ArrayLike | None,
    cycle_time: float,
    law: str = DEFAULT_LAW,
    samples: int = 1001,
    length_unit: LengthUnit = "m",
    angle_unit: AngleUnit = "rad",
    params: PMCParameters | None = None,
    source: str = "csv",
) -> PoseTrajectory:
    """:func:`pmc_core.motions.waypoints` of the points of a CSV text.

    ``blend`` (m) and the other arguments as there; the units are the file's.

    Raises
    ------
    CsvError
        The file's errors, and the motion's errors about one point (``points[i]``: outside
        the workspace, at the position of the one before, a reversal) at that point's line.
    PmcError
        The motion's other errors (``blend``, ``law``, ``cycle_time``, ...), as they are.
    """
    points, lines = parse_points_csv(
        text, length_unit=length_unit, angle_unit=angle_unit, source=source
    )
    try:
        return waypoints(points, blend=blend, law=law, cycle_time=cycle_time, samples=samples,
                         params=params)  # fmt: skip
    except PmcError as exc:
        if exc.field == "points":
            i = exc.index
            line = int(lines[i]) if i is not None and 0 <= i < len(lines) else None
            raise CsvError(exc.message, line=line, source=source, field="points", index=i) from exc
        raise


def read_points_csv(
    path: str | Path, *, length_unit: LengthUnit = "m", angle_unit: AngleUnit = "rad"
) -> tuple[Array, NDArray[np.int_]]:
    """:func:`parse_points_csv` of a file (its name in the errors).

    Raises
    ------
    CsvError
        Bad data or not UTF-8, naming the file (and the line).
    OSError
        The file cannot be read.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CsvError(f"not UTF-8 text ({exc.reason})", line=None, source=str(p)) from None
    return parse_points_csv(text, length_unit=length_unit, angle_unit=angle_unit, source=str(p))
