"""Trajectories from files (CSV or JSON as the service takes it), motions from points
(``--pick-place``, ``--waypoints``) and critical points from text."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ..defaults import DEFAULT_LAW
from ..errors import PmcError
from ..io.csv import CsvError, csv_trajectory, read_csv
from ..params import PMCParameters
from ..scheduling.ct import TABLE1_POINTS
from ..trajectory import PoseTrajectory
from ..units import ANGLE_TO_RAD, LENGTH_TO_M, pose_scale
from .common import CliError

__all__ = ["MOTION_FLAGS", "load_trajectory", "motion_from_args", "parse_points"]

#: The option of ``pmc schedule`` behind each argument of a motion from points.
MOTION_FLAGS = {
    "start": "--pick-place START",
    "end": "--pick-place END",
    "path": "--pick-place",
    "lift": "--lift",
    "end_lift": "--end-lift",
    "blend": "--blend",
    "law": "--law",
    "samples": "--motion-samples",
    "cycle_time": "--cycle-time",
    "points": "--waypoints",
}


def _json_trajectory(
    text: str, source: str, units: dict[str, Any], params: PMCParameters | None
) -> tuple[PoseTrajectory, dict[str, Any]]:
    """A trajectory from a ``/v1/schedule``-style JSON body (its ``units`` win over flags)."""
    try:
        body = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CliError(f"{source} line {exc.lineno}: invalid JSON: {exc.msg}") from None
    if not isinstance(body, dict):
        raise CliError(f"{source}: expected a JSON object with 'trajectory'")
    tr = body.get("trajectory", body)
    if not isinstance(tr, dict) or "times" not in tr or "poses" not in tr:
        raise CliError(f"{source}: expected 'trajectory': {{'times': [...], 'poses': [...]}}")
    u = {**units, **(body.get("units") or {})}
    if u["length"] not in LENGTH_TO_M or u["angle"] not in ANGLE_TO_RAD:
        raise CliError(f"{source}: units: expected length m|mm and angle rad|deg, got {u}")
    try:
        times = np.asarray(tr["times"], dtype=float)
        poses = np.asarray(tr["poses"], dtype=float)
    except (TypeError, ValueError):
        raise CliError(f"{source}: trajectory.times and .poses must be numbers") from None
    if poses.ndim == 2 and poses.shape[1] == 4:
        poses = poses * pose_scale(u["length"], u["angle"])
    return PoseTrajectory(times, poses, params), body


def load_trajectory(
    path: str, units: dict[str, Any], params: PMCParameters | None = None
) -> tuple[PoseTrajectory, dict[str, Any]]:
    """A CSV or JSON file (by its suffix; ``-`` reads CSV from stdin)."""
    if path == "-":
        tr = csv_trajectory(
            sys.stdin.read(),
            length_unit=units["length"],
            angle_unit=units["angle"],
            params=params,
            source="stdin",
        )
        return tr, {}
    p = Path(path)
    if not p.is_file():
        raise CliError(f"{path}: no such file")
    if p.suffix.lower() == ".json":
        try:
            return _json_trajectory(p.read_text(encoding="utf-8-sig"), path, units, params)
        except PmcError as exc:
            raise CliError(f"{path}: {exc}") from None
    tr = read_csv(
        p,
        length_unit=units["length"],
        angle_unit=units["angle"],
        params=params,
    )
    return tr, {}


def parse_points(text: str) -> str | list[tuple[float, float, float]]:
    """``auto``, ``optimal``, ``table1``, a JSON file, or ``t,A,B;t,A,B`` (t and B as fractions
    of T)."""
    if text in ("auto", "optimal"):
        return text
    if text.lower() == "table1":
        return [tuple(p) for p in TABLE1_POINTS]  # type: ignore[misc]
    if text.endswith(".json"):
        try:
            raw = json.loads(Path(text).read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise CliError(f"--points {text}: {exc}") from None
        raw = raw.get("critical_points", raw) if isinstance(raw, dict) else raw
        try:
            return [
                (float(p["t"]), float(p["A"]), float(p["B"]))
                if isinstance(p, dict)
                else (float(p[0]), float(p[1]), float(p[2]))
                for p in raw
            ]
        except (KeyError, IndexError, TypeError, ValueError):
            raise CliError(f"--points {text}: expected a list of {{t, A, B}}") from None
    out = []
    for k, chunk in enumerate(c for c in text.split(";") if c.strip()):
        try:
            t, A, B = (float(v) for v in chunk.split(","))
        except ValueError:
            raise CliError(
                f"--points: point {k + 1} {chunk!r}: expected 't,A,B' "
                "(e.g. '0.15,0.5,0.15;0.85,0.5,0.15'), 'auto' or 'table1'"
            ) from None
        out.append((t, A, B))
    return out


def _pose_arg(text: str, flag: str, scale: Any) -> Any:
    """A pose ``x,y,z,phi`` of the command line, in SI."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 4:
        raise CliError(f"{flag} {text!r}: expected x,y,z,phi (4 numbers, comma-separated)")
    return np.asarray(values) * scale


def _blend_arg(text: str | None, length: float, several: bool) -> Any:
    """``--blend``: a number, or (``several``) a comma list, in SI; ``None`` if not given."""
    if text is None:
        return None
    try:
        values = [float(v) * length for v in text.split(",")]
    except ValueError:
        values = []
    if not values or (len(values) > 1 and not several):
        what = "a number or a comma list" if several else "a number"
        raise CliError(f"--blend {text!r}: expected {what} (--length-unit)")
    return values if several and len(values) > 1 else values[0]


def _check_motion_flags(args: argparse.Namespace, pick: bool) -> None:
    """The flags of the other source, and a missing --cycle-time or --lift."""
    if args.input is not None or getattr(args, "motors", False):
        raise CliError("give a trajectory file or --pick-place/--waypoints, not both")
    if args.cycle_time is None:
        flag = "--pick-place" if pick else "--waypoints"
        raise CliError(f"--cycle-time: required with {flag} (the motion's T, s)")
    if pick and args.lift is None:
        raise CliError("--lift: required with --pick-place (the straight lift, --length-unit)")
    for name, flag in (("lift", "--lift"), ("end_lift", "--end-lift")):
        if not pick and getattr(args, name) is not None:
            raise CliError(f"{flag}: applies to --pick-place, not --waypoints")
    if not pick and args.round_trip:
        raise CliError("--round-trip: applies to --pick-place, not --waypoints")


def motion_from_args(args: argparse.Namespace, params: PMCParameters | None) -> PoseTrajectory:
    """The motion of ``--pick-place START END`` or ``--waypoints FILE`` (docs/model.md 8).

    Lengths (poses, ``--lift``, ``--end-lift``, ``--blend``) in ``--length-unit``, ``phi`` in
    ``--angle-unit``; the library's errors become one line naming the option (a waypoint's,
    its file and line).
    """
    from ..io.points import waypoints_csv  # loads scipy.special (the clothoids)
    from ..motions import pick_place

    pick = args.pick_place is not None
    _check_motion_flags(args, pick)
    scale = pose_scale(args.length_unit, args.angle_unit)
    length = float(scale[0])
    kw: dict[str, Any] = {
        "law": args.law or DEFAULT_LAW,
        "cycle_time": args.cycle_time,
        "samples": 1001 if args.motion_samples is None else args.motion_samples,
        "params": params,
    }
    try:
        if pick:
            start = _pose_arg(args.pick_place[0], "--pick-place START", scale)
            end = _pose_arg(args.pick_place[1], "--pick-place END", scale)
            end_lift = None if args.end_lift is None else args.end_lift * length
            return pick_place(
                start, end, lift=args.lift * length, end_lift=end_lift,
                blend=_blend_arg(args.blend, length, False), round_trip=args.round_trip, **kw,
            )  # fmt: skip
        path = Path(args.waypoints)
        if not path.is_file():
            raise CliError(f"{args.waypoints}: no such file")
        text = path.read_text(encoding="utf-8-sig")
        return waypoints_csv(
            text, blend=_blend_arg(args.blend, length, True), length_unit=args.length_unit,
            angle_unit=args.angle_unit, source=args.waypoints, **kw,
        )  # fmt: skip
    except CsvError:
        raise
    except PmcError as exc:
        flag = MOTION_FLAGS.get(exc.field or "", "--pick-place" if pick else "--waypoints")
        raise CliError(f"{flag}: {exc}") from None
