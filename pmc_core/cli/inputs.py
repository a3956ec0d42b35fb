"""Trajectories from files (CSV or JSON as the service takes it) and critical points from text."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import PmcError
from ..io.csv import csv_trajectory, read_csv
from ..params import PMCParameters
from ..scheduling.ct import TABLE1_POINTS
from ..trajectory import PoseTrajectory
from ..units import ANGLE_TO_RAD, LENGTH_TO_M, pose_scale
from .common import CliError

__all__ = ["load_trajectory", "parse_points"]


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
