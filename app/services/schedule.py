"""``POST /v1/schedule`` (and the schedule figure): request -> :func:`pmc_core.schedule` ->
answer. Angles go back into the request's unit on the way out."""

from __future__ import annotations

from typing import Any

from pmc_core import ScheduleResult, schedule
from pmc_core.io.json import schedule_json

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
from .setpoints import (
    Media,
    axis_limits_answer,
    cam_table,
    check_request,
    resample_request,
    setpoints_page,
)

__all__ = ["encode_schedule", "run_schedule", "schedule_request"]


def schedule_request(req: ScheduleRequest, *, max_samples: int) -> ScheduleResult:
    """Validate and schedule with the library's defaults for everything not given.

    Shared by ``/v1/schedule`` and ``/v1/schedule/plot``, so the figure of a body is the
    figure of the very schedule the JSON endpoint answers for it.
    """
    check_samples(trajectory_samples(req.trajectory), max_samples)
    params = request_robot(req.robot, req.payload)
    trajectory = build_trajectory(
        req.trajectory, req.units, params, req.cos_beta_max, req.forearm_sin_min
    )
    return schedule(
        trajectory,
        critical_points=library_points(req.critical_points),
        basis=req.basis,
        cycle_time=req.cycle_time,
        wrench=optional_array(req.wrench),
        gain=req.gain,
        max_jerk_ratio=req.max_jerk_ratio,
        max_iterations=req.max_iterations,
    )


def run_schedule(
    req: ScheduleRequest, *, max_samples: int, include: str = "full", media: Media = "json"
) -> bytes:
    """The schedule of :func:`schedule_request`, encoded as the answer of ``include``
    (``full``, ``summary`` or ``setpoints``) in ``media``: JSON, or the cam table.

    With ``output`` the schedule is resampled at fixed ticks (``setpoints``, the cam table,
    and where ``axis_limits`` is checked); ``axis_limits`` adds the per-axis check.
    """
    check_request(req, include=include, media=media)
    result = schedule_request(req, max_samples=max_samples)
    sp = None
    if req.output is not None:
        sp = resample_request(result, req, max_samples=max_samples)
        if media == "csv":
            return cam_table(sp, req)
    answer = encode_schedule(result, req, summary=include != "full")
    if sp is not None and include != "summary":
        answer["setpoints"] = setpoints_page(sp, req)
    if req.axis_limits is not None:
        pair = None
        if sp is not None:
            pair = (resample_request(result, req, max_samples=max_samples, original=True), sp)
        answer["axis_limits"] = axis_limits_answer(result, req, pair)
    return encode(answer)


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
