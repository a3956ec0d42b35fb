"""``POST /v1/schedule`` (and the schedule figure): request -> :func:`pmc_core.schedule` ->
answer. Angles go back into the request's unit on the way out."""

from __future__ import annotations

from typing import Any

from pmc_core import ScheduleResult, schedule
from pmc_core.units import ANGLE_TO_RAD

from ..schemas.schedule import ScheduleRequest
from .common import (
    build_trajectory,
    check_samples,
    encode,
    library_points,
    optional_array,
    request_robot,
    trajectory_samples,
)

__all__ = ["encode_schedule", "run_schedule", "schedule_request"]


def schedule_request(req: ScheduleRequest, *, max_samples: int) -> ScheduleResult:
    """Validate and schedule with the library's defaults for everything not given.

    Shared by ``/v1/schedule`` and ``/v1/schedule/plot``, so the figure of a body is the
    figure of the very schedule the JSON endpoint answers for it.
    """
    check_samples(trajectory_samples(req.trajectory), max_samples)
    params = request_robot(req.robot, req.payload)
    trajectory = build_trajectory(req.trajectory, req.units, params, req.cos_beta_max)
    return schedule(
        trajectory,
        critical_points=library_points(req.critical_points),
        basis=req.basis,
        cycle_time=req.cycle_time,
        wrench=optional_array(req.wrench),
        gain=req.gain,
        max_jerk_ratio=req.max_jerk_ratio,
    )


def run_schedule(req: ScheduleRequest, *, max_samples: int, summary: bool = False) -> bytes:
    """The schedule of :func:`schedule_request`, encoded as the JSON answer."""
    result = schedule_request(req, max_samples=max_samples)
    return encode(encode_schedule(result, req, summary=summary))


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


def encode_schedule(
    result: ScheduleResult, req: ScheduleRequest, *, summary: bool
) -> dict[str, Any]:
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
