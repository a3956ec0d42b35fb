"""Glue between the HTTP models and :mod:`pmc_core`: unit conversion, library calls, encoding.

No numerics of its own: poses are scaled into SI/radians on the way in, angles back into the
request's unit on the way out, and everything else is the library's answer. The functions
here are synchronous; the routes run them in a worker thread so the event loop stays free.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import orjson
from starlette.background import BackgroundTask

from pmc_core import (
    ParameterError,
    PMCParameters,
    PoseTrajectory,
    ScheduleResult,
    adept_cycle,
    schedule,
)

from .core.errors import ApiError
from .schemas.common import Units
from .schemas.schedule import ScheduleRequest

__all__ = [
    "ANGLE_TO_RAD",
    "LENGTH_TO_M",
    "encode",
    "release_memory",
    "release_task",
    "run_adept",
    "run_schedule",
    "schedule_request",
    "warm_up",
]

#: Factor from a length unit to metres.
LENGTH_TO_M = {"m": 1.0, "mm": 1e-3}
#: Factor from an angle unit to radians.
ANGLE_TO_RAD = {"rad": 1.0, "deg": math.pi / 180.0}

_ORJSON_OPTS = orjson.OPT_SERIALIZE_NUMPY

#: After a request with at least this many samples, freed memory goes back to the OS.
TRIM_SAMPLES = 20_000


def _load_malloc_trim() -> Callable[[int], int] | None:
    try:  # glibc only; elsewhere a no-op
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        trim: Callable[[int], int] = libc.malloc_trim
    except (OSError, AttributeError):
        return None
    return trim


_malloc_trim = _load_malloc_trim()


def release_memory(samples: int) -> None:
    """Give the heap of a large request back to the OS (glibc keeps freed memory in
    per-thread arenas; the worker threads would otherwise hold ~100 MB after N = 1e5)."""
    if _malloc_trim is not None and samples >= TRIM_SAMPLES:
        _malloc_trim(0)


def release_task(samples: int) -> BackgroundTask | None:
    """:func:`release_memory` as a response's background task, only for large requests: a
    background task is one more thread-pool hop, ~0.1 ms on every small request otherwise."""
    if _malloc_trim is None or samples < TRIM_SAMPLES:
        return None
    return BackgroundTask(release_memory, samples)


def _default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):  # non-contiguous or non-float64 arrays
        return np.ascontiguousarray(obj, dtype=float)
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"cannot encode {type(obj).__name__}")


def encode(content: Any) -> bytes:
    """JSON bytes; numpy arrays are written by orjson directly (no ``tolist``)."""
    return orjson.dumps(content, default=_default, option=_ORJSON_OPTS)


def _pose_scale(units: Units) -> np.ndarray:
    lf, af = LENGTH_TO_M[units.length], ANGLE_TO_RAD[units.angle]
    return np.array([lf, lf, lf, af])


def _robot(req: ScheduleRequest) -> PMCParameters:
    overrides: dict[str, Any] = dict(req.robot)
    if req.payload is not None:
        overrides["payload"] = req.payload
    try:
        return PMCParameters.from_dict(overrides) if overrides else PMCParameters()
    except ParameterError as exc:
        name = exc.field or ""
        if name == "payload" and req.payload is not None:
            raise
        raise ApiError(422, exc.code, f"robot.{exc.message}", {"field": f"robot.{name}"}) from exc


def _check_size(n_times: int, n_poses: int, max_samples: int) -> None:
    n = max(n_times, n_poses)
    if n > max_samples:
        field = "trajectory.times" if n_times >= n_poses else "trajectory.poses"
        raise ApiError(
            413,
            "too_many_samples",
            f"{field}: {n} samples, more than this service's limit of {max_samples}",
            {"field": field, "samples": n, "max_samples": max_samples},
        )


def build_trajectory(req: ScheduleRequest, params: PMCParameters) -> PoseTrajectory:
    """The request's trajectory in SI units, validated by the library."""
    tr = req.trajectory
    poses = np.asarray(tr.poses, dtype=float).reshape(-1, 4)  # rows have 4 values (schema)
    if req.units.length != "m" or req.units.angle != "rad":
        poses = poses * _pose_scale(req.units)
    return PoseTrajectory(tr.times, poses, params, cos_beta_max=req.cos_beta_max)


def _peak_dict(stats: dict[str, Any], scale: float = 1.0) -> dict[str, Any]:
    return {
        "original": stats["original"] * scale,
        "scheduled": stats["scheduled"] * scale,
        "reduction": float(stats["reduction"]),
    }


def _limits_dict(limits: dict[str, Any], angle: float) -> dict[str, Any]:
    out: dict[str, Any] = {"tau_max": limits["tau_max"], "omega_max": limits["omega_max"] / angle}
    for name in ("original", "scheduled"):
        entry = dict(limits[name])
        entry["peak_speed"] = entry["peak_speed"] / angle
        out[name] = entry
    return out


def result_body(result: ScheduleResult, req: ScheduleRequest, *, summary: bool) -> dict[str, Any]:
    """The response of ``POST /v1/schedule`` from the library's result."""
    a = 1.0 / ANGLE_TO_RAD[req.units.angle]  # rad -> answer unit
    peaks: dict[str, Any] = {"acceleration": _peak_dict(result.peaks["acceleration"], a)}
    if "torque" in result.peaks:
        peaks["torque"] = _peak_dict(result.peaks["torque"])
    body: dict[str, Any] = {
        "cycle_time": result.cycle_time,
        "basis": result.basis,
        "critical_points": [{"t": t, "A": A, "B": B} for t, A, B in result.critical_points],
        "peaks": peaks,
        "limits": _limits_dict(result.limits or {}, 1.0 / a),
        "status": result.status,
        "message": result.message,
        "units": req.units.model_dump(),
    }
    if "optimizer" in result.extra:
        body["optimizer"] = result.extra["optimizer"]
    if summary:
        return body
    J = result.scheduled
    scale = (lambda x: x) if a == 1.0 else (lambda x: x * a)
    rms: dict[str, Any] = {
        "acceleration": {k: v * a for k, v in result.rms["acceleration"].items()}
    }
    if "torque" in result.rms:
        rms["torque"] = result.rms["torque"]
    body.update(
        times=result.times,
        ct=result.ct,
        trajectory={"times": result.times, "poses": req.trajectory.poses},
        joints={"psi": scale(J.psi), "psi_dot": scale(J.psi_dot), "psi_ddot": scale(J.psi_ddot)},
        torque=result.torque_scheduled,
        torque_original=result.torque_original,
        rms=rms,
    )
    return body


def schedule_request(req: ScheduleRequest, *, max_samples: int) -> ScheduleResult:
    """Validate and schedule with the library's defaults for everything not given.

    Shared by ``/v1/schedule`` and ``/v1/schedule/plot``, so the figure of a body is the
    figure of the very schedule the JSON endpoint answers for it.
    """
    _check_size(len(req.trajectory.times), len(req.trajectory.poses), max_samples)
    params = _robot(req)
    trajectory = build_trajectory(req, params)
    points: Any = req.critical_points
    if not isinstance(points, str):
        points = [(p.t, p.A, p.B) for p in points]
    kwargs: dict[str, Any] = {"gain": req.gain}
    if req.max_jerk_ratio is not None:
        kwargs["max_jerk_ratio"] = req.max_jerk_ratio
    if req.wrench is not None:
        kwargs["wrench"] = np.asarray(req.wrench, dtype=float)
    return schedule(
        trajectory, critical_points=points, basis=req.basis, cycle_time=req.cycle_time, **kwargs
    )


def run_schedule(req: ScheduleRequest, *, max_samples: int, summary: bool = False) -> bytes:
    """The schedule of :func:`schedule_request`, encoded as the JSON answer."""
    result = schedule_request(req, max_samples=max_samples)
    return encode(result_body(result, req, summary=summary))


def run_adept(frequency: float, samples: int, units: Units, *, max_samples: int) -> bytes:
    """``GET /v1/trajectories/adept``: the library's reference cycle in the requested units."""
    if samples > max_samples:
        raise ApiError(
            422,
            "too_many_samples",
            f"samples: {samples} is more than this service's limit of {max_samples}",
            {"field": "samples", "samples": samples, "max_samples": max_samples},
        )
    tr = adept_cycle(frequency=frequency, samples=samples)
    poses = tr.poses
    if units.length != "m" or units.angle != "rad":
        poses = poses / _pose_scale(units)
    return encode({"trajectory": {"times": tr.times, "poses": poses}, "units": units.model_dump()})


def warm_up() -> dict[str, str]:
    """Run the default path once on a small cycle (imports, caches); names what failed."""
    checks: dict[str, str] = {}
    tr = adept_cycle(samples=101)
    for basis in ("acceleration", "torque"):
        try:
            schedule(tr, basis=basis)
            checks[basis] = "ok"
        except Exception as exc:  # reported by /readyz, not raised
            checks[basis] = f"failed: {type(exc).__name__}"
    return checks
