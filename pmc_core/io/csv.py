"""Pose trajectories as CSV: the header ``t,x,y,z,phi``, one sample per line (and motor-axis
logs, ``t,psi1,psi2,psi3,psi4``, read through the forward kinematics).

The format a PLC log or a spreadsheet export produces::

    t,x,y,z,phi
    0.0,0.15,0.362132,-0.45,0.0
    0.001,...

``t`` is in seconds; ``x, y, z`` (the point C) in metres or millimetres and ``phi`` in radians
or degrees, as the caller says (``length_unit``, ``angle_unit``): a CSV file carries no units
of its own. Blank lines and lines starting with ``#`` are skipped; a UTF-8 byte-order mark is
accepted. Every error names the line of the file (1-based, the header is line 1) where it
was found, including the library's own checks (a pose out of the workspace, a time that does
not increase), whose sample index is translated back to its line.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from ..errors import ParameterError, PmcError, TrajectoryError
from ..identification.estimate import check_log
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from ..units import ANGLE_TO_RAD, AngleUnit, LengthUnit, pose_scale

__all__ = [
    "CSV_HEADER",
    "MOTOR_CSV_HEADER",
    "CsvError",
    "row_values",
    "LOG_CSV_HEADER",
    "parse_log_csv",
    "read_log_csv",
    "parse_csv",
    "csv_trajectory",
    "rows_trajectory",
    "read_csv",
    "parse_motor_csv",
    "motor_csv_trajectory",
    "read_motor_csv",
    "to_csv",
    "write_csv",
]

Array = NDArray[np.float64]

#: The columns, in order.
CSV_HEADER = ("t", "x", "y", "z", "phi")
#: The columns of a motor-axis log: the motor angles in the order 1L, 1R, 2L, 2R.
MOTOR_CSV_HEADER = ("t", "psi1", "psi2", "psi3", "psi4")


class CsvError(TrajectoryError):
    """A CSV trajectory cannot be read; ``.line`` is the 1-based line of the file.

    The message starts with ``<source> line <n>:`` so that it can be shown as is.
    """

    code = "invalid_csv"

    def __init__(
        self,
        message: str,
        *,
        line: int | None,
        source: str = "csv",
        field: str | None = "csv",
        index: int | None = None,
    ):
        where = f"{source} line {line}" if line is not None else source
        super().__init__(f"{where}: {message}", field=field, index=index)
        self.line = line
        self.source = source

    def to_detail(self) -> dict[str, object]:
        d = super().to_detail()
        if self.line is not None:
            d["line"] = self.line
        return d


def row_values(names: Iterable[str], cells: list[str], line: int, source: str) -> list[float]:
    """The finite numbers of one CSV line's ``cells`` (as many as ``names``, the columns'
    names, checked by the caller); a :class:`CsvError` naming the column and ``line``."""
    values: list[float] = []
    for name, cell in zip(names, cells, strict=True):
        try:
            v = float(cell)
        except ValueError:
            raise CsvError(
                f"column {name}: {cell[:30]!r} is not a number", line=line, source=source
            ) from None
        if not math.isfinite(v):
            raise CsvError(f"column {name}: {cell!r} is not finite", line=line, source=source)
        values.append(v)
    return values


def _unit_scale(length_unit: str, angle_unit: str) -> Array:
    """:func:`pmc_core.units.pose_scale`, its error as a :class:`CsvError`."""
    try:
        return pose_scale(length_unit, angle_unit)
    except ParameterError as exc:
        raise CsvError(exc.message, line=None, field=exc.field) from None


def parse_csv(
    text: str | Iterable[str],
    *,
    length_unit: LengthUnit = "m",
    angle_unit: AngleUnit = "rad",
    source: str = "csv",
) -> tuple[Array, Array, NDArray[np.int_]]:
    """Parse CSV text into SI arrays, checking the header, every field and the time order.

    Parameters
    ----------
    text : str or iterable of str
        The whole file, or its lines.
    length_unit : {"m", "mm"}
        Unit of the ``x, y, z`` columns.
    angle_unit : {"rad", "deg"}
        Unit of the ``phi`` column.
    source : str
        Name used in error messages (the file name).

    Returns
    -------
    times : ndarray (N,)
        Seconds.
    poses : ndarray (N, 4)
        ``[xc, yc, zc, phi]`` in metres and radians.
    lines : ndarray of int (N,)
        The file line of each sample (for error messages).

    Raises
    ------
    CsvError
        Missing or wrong header, a row without five numbers, a NaN or inf, a time that does
        not increase; the message names the line.
    """
    scale = _unit_scale(length_unit, angle_unit)
    times, values, numbers = _parse_rows(text, CSV_HEADER, source)
    return times, np.ascontiguousarray(values * scale), numbers


def _parse_rows(
    text: str | Iterable[str], header: tuple[str, ...], source: str
) -> tuple[Array, Array, NDArray[np.int_]]:
    """Times (N,), the other columns (N, len(header) - 1) as written, and each row's line."""
    names_txt = ",".join(header)
    lines_in = text.splitlines() if isinstance(text, str) else text
    header_seen = False
    rows: list[list[float]] = []
    numbers: list[int] = []
    for n, raw in enumerate(lines_in, start=1):
        line = raw.strip()
        if n == 1:
            line = line.lstrip("\ufeff")
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split(",")]
        if not header_seen:
            names = tuple(c.lower() for c in cells)
            if names != header:
                raise CsvError(
                    f"expected the header '{names_txt}', found {line[:60]!r}",
                    line=n,
                    source=source,
                )
            header_seen = True
            continue
        if len(cells) != len(header):
            raise CsvError(
                f"expected {len(header)} values ({names_txt}), found {len(cells)}",
                line=n,
                source=source,
            )
        values = row_values(header, cells, n, source)
        if rows and not values[0] > rows[-1][0]:
            raise CsvError(
                f"column t: times must be strictly increasing "
                f"({rows[-1][0]:.9g} s on line {numbers[-1]}, then {values[0]:.9g} s)",
                line=n,
                source=source,
            )
        rows.append(values)
        numbers.append(n)
    if not header_seen:
        raise CsvError(f"empty file: expected the header '{names_txt}'", line=1, source=source)
    data = np.asarray(rows, dtype=float).reshape(-1, len(header))
    return data[:, 0].copy(), data[:, 1:], np.asarray(numbers, dtype=int)


def csv_trajectory(
    text: str | Iterable[str],
    *,
    length_unit: LengthUnit = "m",
    angle_unit: AngleUnit = "rad",
    params: PMCParameters | None = None,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
    source: str = "csv",
) -> PoseTrajectory:
    """A validated :class:`PoseTrajectory` from CSV text.

    The library's checks (at least 5 samples, every pose reachable and away from a
    singularity) run on the parsed samples; their errors are re-raised as :class:`CsvError`
    naming the line of the offending sample.

    Raises
    ------
    CsvError
        Bad data, with the line number.
    """
    times, poses, lines = parse_csv(
        text, length_unit=length_unit, angle_unit=angle_unit, source=source
    )
    return rows_trajectory(
        times,
        poses,
        lines,
        params=params,
        cos_beta_max=cos_beta_max,
        forearm_sin_min=forearm_sin_min,
        source=source,
    )


def rows_trajectory(
    times: Array,
    poses: Array,
    lines: NDArray[np.int_],
    *,
    params: PMCParameters | None = None,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
    source: str = "csv",
) -> PoseTrajectory:
    """:class:`PoseTrajectory` of parsed rows (SI units), the library's errors re-raised as
    :class:`CsvError` with the line of the offending sample (``lines`` from
    :func:`parse_csv`)."""
    return _at_lines(
        lambda: PoseTrajectory(
            times, poses, params, cos_beta_max=cos_beta_max, forearm_sin_min=forearm_sin_min
        ),
        lines,
        source,
    )


def _at_lines(
    build: Callable[[], PoseTrajectory], lines: NDArray[np.int_], source: str
) -> PoseTrajectory:
    """``build()``, its library error re-raised as :class:`CsvError` at the sample's line."""
    try:
        return build()
    except PmcError as exc:
        idx = exc.index
        if idx is not None and 0 <= idx < len(lines):
            line: int | None = int(lines[idx])
        else:  # not about one sample (too few samples): point at the last line read
            line = int(lines[-1]) if len(lines) else None
        raise CsvError(exc.message, line=line, source=source, field=exc.field, index=idx) from exc


def _read_text(path: Path) -> str:
    """A CSV file's text (a BOM dropped); not UTF-8 is a :class:`CsvError` naming the file."""
    try:
        return path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CsvError(f"not UTF-8 text ({exc.reason})", line=None, source=str(path)) from None


def read_csv(
    path: str | Path,
    *,
    length_unit: LengthUnit = "m",
    angle_unit: AngleUnit = "rad",
    params: PMCParameters | None = None,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> PoseTrajectory:
    """Read and validate a CSV trajectory file (see :func:`csv_trajectory`).

    Raises
    ------
    CsvError
        Bad data; the message starts with ``<path> line <n>:``.
    OSError
        The file cannot be read.
    """
    p = Path(path)
    text = _read_text(p)
    return csv_trajectory(
        text,
        length_unit=length_unit,
        angle_unit=angle_unit,
        params=params,
        cos_beta_max=cos_beta_max,
        forearm_sin_min=forearm_sin_min,
        source=str(p),
    )


def parse_motor_csv(
    text: str | Iterable[str], *, angle_unit: AngleUnit = "rad", source: str = "csv"
) -> tuple[Array, Array, NDArray[np.int_]]:
    """Parse a motor-axis CSV (header ``t,psi1,psi2,psi3,psi4``, motors 1L, 1R, 2L, 2R).

    As :func:`parse_csv`: ``#`` comments and blank lines skipped, every error names the line.
    Returns ``times`` (N,) s, ``psi`` (N, 4) rad (from ``angle_unit``) and each row's line.
    """
    factor = float(_unit_scale("m", angle_unit)[3])
    times, psi, numbers = _parse_rows(text, MOTOR_CSV_HEADER, source)
    return times, np.ascontiguousarray(psi * factor), numbers


def motor_csv_trajectory(
    text: str | Iterable[str],
    *,
    angle_unit: AngleUnit = "rad",
    params: PMCParameters | None = None,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
    source: str = "csv",
) -> PoseTrajectory:
    """A validated :class:`PoseTrajectory` from a motor-axis CSV, by the closed-form FK
    (:meth:`PoseTrajectory.from_motors`); the library's errors re-raised as
    :class:`CsvError` naming the line of the offending sample."""
    times, psi, lines = parse_motor_csv(text, angle_unit=angle_unit, source=source)
    return _at_lines(
        lambda: PoseTrajectory.from_motors(
            times,
            psi,
            params,
            cos_beta_max=cos_beta_max,
            forearm_sin_min=forearm_sin_min,
            field="motors",
        ),
        lines,
        source,
    )


def read_motor_csv(
    path: str | Path,
    *,
    angle_unit: AngleUnit = "rad",
    params: PMCParameters | None = None,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> PoseTrajectory:
    """Read and validate a motor-axis CSV file (see :func:`motor_csv_trajectory`)."""
    p = Path(path)
    text = _read_text(p)
    return motor_csv_trajectory(
        text,
        angle_unit=angle_unit,
        params=params,
        cos_beta_max=cos_beta_max,
        forearm_sin_min=forearm_sin_min,
        source=str(p),
    )


def to_csv(
    times: Array,
    poses: Array,
    *,
    length_unit: LengthUnit = "m",
    angle_unit: AngleUnit = "rad",
) -> str:
    """CSV text of a trajectory given in SI units (``repr`` precision: it reads back exactly
    in the units it was written in)."""
    scale = _unit_scale(length_unit, angle_unit)
    t = np.asarray(times, dtype=float)
    x = np.asarray(poses, dtype=float)
    if scale.tolist() != [1.0, 1.0, 1.0, 1.0]:
        x = x / scale
    out = [",".join(CSV_HEADER)]
    out.extend(",".join(repr(float(v)) for v in (ti, *xi)) for ti, xi in zip(t, x, strict=True))
    return "\n".join(out) + "\n"


def write_csv(
    path: str | Path,
    trajectory: PoseTrajectory,
    *,
    length_unit: LengthUnit = "m",
    angle_unit: AngleUnit = "rad",
) -> None:
    """Write ``trajectory`` as CSV with the header ``t,x,y,z,phi`` in the given units."""
    Path(path).write_text(
        to_csv(trajectory.times, trajectory.poses, length_unit=length_unit, angle_unit=angle_unit),
        encoding="utf-8",
    )


#: The columns of a motor log (:func:`parse_log_csv`), in order.
LOG_CSV_HEADER = ("t", "psi1", "psi2", "psi3", "psi4", "tau1", "tau2", "tau3", "tau4")


def parse_log_csv(
    text: str | Iterable[str], *, angle_unit: AngleUnit = "rad", source: str = "csv"
) -> tuple[Array, Array, Array]:
    """A motor log: header ``t,psi1,psi2,psi3,psi4,tau1,tau2,tau3,tau4``, one sample a line.

    ``t`` in s, the motor angles in ``angle_unit`` (rad or deg), the motor torques in N m
    (motor order ``1L, 1R, 2L, 2R``). Blank and ``#`` lines are skipped. The log's own checks
    (:func:`pmc_core.identification.check_log`: finite values, a fixed period, enough
    samples) run here, so every error names the line of the file.

    Returns
    -------
    times (N,), psi (N, 4) in rad, torque (N, 4)

    Raises
    ------
    CsvError
        The message starts with ``<source> line <n>:``.
    """
    if angle_unit not in ANGLE_TO_RAD:
        raise CsvError(f"angle_unit: expected rad or deg, got {angle_unit!r}", line=None)
    lines_in = text.splitlines() if isinstance(text, str) else text
    width = len(LOG_CSV_HEADER)
    header_seen = False
    rows: list[list[float]] = []
    numbers: list[int] = []
    for n, raw in enumerate(lines_in, start=1):
        line = raw.strip().lstrip("\ufeff") if n == 1 else raw.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split(",")]
        if not header_seen:
            if tuple(c.lower() for c in cells) != LOG_CSV_HEADER:
                raise CsvError(
                    f"expected the header {','.join(LOG_CSV_HEADER)!r}, found {line[:60]!r}",
                    line=n,
                    source=source,
                )
            header_seen = True
            continue
        if len(cells) != width:
            raise CsvError(
                f"expected {width} values ({','.join(LOG_CSV_HEADER)}), found {len(cells)}",
                line=n,
                source=source,
            )
        values = row_values(LOG_CSV_HEADER, cells, n, source)
        rows.append(values)
        numbers.append(n)
    if not header_seen:
        raise CsvError(
            f"empty file: expected the header {','.join(LOG_CSV_HEADER)!r}", line=1, source=source
        )
    data = np.array(rows, dtype=float).reshape(-1, width)
    lines = np.array(numbers, dtype=int)
    try:
        t, psi, tau, _ = check_log(data[:, 0], data[:, 1:5] * ANGLE_TO_RAD[angle_unit], data[:, 5:])
    except PmcError as exc:
        idx = exc.index
        line_no = (
            int(lines[idx])
            if idx is not None and 0 <= idx < len(lines)
            else (int(lines[-1]) if len(lines) else None)
        )
        raise CsvError(
            exc.message, line=line_no, source=source, field=exc.field, index=idx
        ) from exc
    return t, psi, tau


def read_log_csv(path: str | Path, *, angle_unit: AngleUnit = "rad") -> tuple[Array, Array, Array]:
    """:func:`parse_log_csv` of a file (errors start with ``<path> line <n>:``)."""
    p = Path(path)
    text = _read_text(p)
    return parse_log_csv(text, angle_unit=angle_unit, source=str(p))
