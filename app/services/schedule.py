"""``POST /v1/schedule`` (and the schedule figure): request -> :func:`pmc_core.schedule` ->
answer. Angles go back into the request's unit on the way out."""

from __future__ import annotations

import time
from typing import Any

from pmc_core import ScheduleResult, schedule
from pmc_core.defaults import AUTO_GAIN, AUTO_GAIN_TORQUE
from pmc_core.io.json import schedule_json

from ..schemas.schedule import ScheduleRequest
from ..store import RobotStore
from .common import (
    RequestRobot,
    build_meta,
    build_trajectory,
    check_samples,
    encode,
    library_points,
    optional_array,
    request_options,
    resolve_robot,
    trajectory_samples,
)

__all__ = ["encode_schedule", "run_schedule", "schedule_options", "schedule_request"]


def schedule_request(
    req: ScheduleRequest, *, max_samples: int, store: RobotStore
) -> tuple[ScheduleResult, RequestRobot]:
    """Validate and schedule with the library's defaults for everything not given; the
    result and the robot it was computed for (a stored profile when ``robot`` is a name).

    Shared by ``/v1/schedule`` and ``/v1/schedule/plot``, so the figure of a body is the
    figure of the very schedule the JSON endpoint answers for it.
    """
    check_samples(trajectory_samples(req.trajectory), max_samples)
    robot = resolve_robot(req.robot, req.payload, store)
    params = robot.params
    trajectory = build_trajectory(req.trajectory, req.units, params, req.cos_beta_max)
    result = schedule(
        trajectory,
        critical_points=library_points(req.critical_points),
        basis=req.basis,
        cycle_time=req.cycle_time,
        wrench=optional_array(req.wrench),
        gain=req.gain,
        max_jerk_ratio=req.max_jerk_ratio,
        max_iterations=req.max_iterations,
    )
    return result, robot


def run_schedule(
    req: ScheduleRequest, *, max_samples: int, store: RobotStore, summary: bool = False
) -> bytes:
    """The schedule of :func:`schedule_request`, encoded as the JSON answer with ``meta``."""
    started = time.perf_counter()
    result, robot = schedule_request(req, max_samples=max_samples, store=store)
    answer = encode_schedule(result, req, summary=summary)
    answer["meta"] = build_meta(robot, schedule_options(req, result), started=started)
    return encode(answer)


def schedule_options(req: ScheduleRequest, result: ScheduleResult) -> dict[str, Any]:
    """``meta.options`` of a schedule: the body's options with what their defaults stood for
    (the automatic rule's gain for the basis, the cycle time, the critical-point method)."""
    points = req.critical_points
    gain = req.gain if req.gain is not None else (
        AUTO_GAIN_TORQUE if req.basis == "torque" else AUTO_GAIN
    )  # fmt: skip
    return request_options(
        req,
        gain=gain if points == "auto" else req.gain,
        cycle_time=float(result.times[-1] - result.times[0]),
        critical_point_method=points if isinstance(points, str) else "explicit",
    )


def encode_schedule(
    result: ScheduleResult, req: ScheduleRequest, *, summary: bool
) -> dict[str, Any]:
    """The response of ``POST /v1/schedule``: the library's encoding in the request's units,
    with the request's own poses echoed back."""
    return schedule_json(
        result,
        summary=summary,
        length_unit=req.units.length,
        angle_unit=req.units.angle,
        poses=req.trajectory.poses,
    )
