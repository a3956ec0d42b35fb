"""``POST /v1/schedule`` (and the schedule figure): request -> :func:`pmc_core.schedule` ->
answer. Angles go back into the request's unit on the way out."""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

from pmc_core import ScheduleResult, schedule
from pmc_core.defaults import AUTO_GAIN, AUTO_GAIN_TORQUE
from pmc_core.io.json import schedule_json

from ..schemas.schedule import ScheduleRequest
from ..store import RobotStore
from .common import (
    RequestRobot,
    build_meta,
    encode,
    input_samples,
    library_points,
    meta_comment_lines,
    optional_array,
    point_method,
    request_options,
    request_trajectory,
)
from .setpoints import (
    Media,
    axis_limits_answer,
    cam_table,
    check_request,
    effective_axis_limits,
    resample_request,
    setpoints_page,
)

if TYPE_CHECKING:  # pmc_core.scheduling.setpoints loads scipy.interpolate on first use
    from pmc_core import Setpoints

__all__ = [
    "INLINE_SAMPLES",
    "schedule_axis_limits",
    "schedule_summary",
    "encode_schedule",
    "runs_inline",
    "run_schedule",
    "schedule_options",
    "schedule_request",
]

#: A schedule of at most this many samples is computed on the event loop, not in the thread
#: pool: at N = 1001 it takes ~2 ms, and the hop to a worker thread and back adds 0.1-0.3 ms
#: (two thread wake-ups, the GIL handed over twice), 10-20 % of the request.
INLINE_SAMPLES = 2000


def runs_inline(req: ScheduleRequest) -> bool:
    """Whether :func:`run_schedule` of ``req`` is short enough to run on the event loop:
    at most :data:`INLINE_SAMPLES` samples, the automatic or explicit critical points (not
    the optimiser, up to seconds), no stored profile (a database query, which may wait),
    and setpoints only when they are at most :data:`INLINE_SAMPLES` ticks (their count is
    the body's choice: :func:`_output_ticks`)."""
    return (
        input_samples(req) <= INLINE_SAMPLES
        and req.critical_points != "optimal"
        and not isinstance(req.robot, str)
        and (req.output is None or _output_ticks(req) <= INLINE_SAMPLES)
    )


def _output_ticks(req: ScheduleRequest) -> float:
    """How many ticks ``req.output`` asks for, from the body alone (``samples``, or the
    cycle time, the body's or its trajectory's, over ``period``; a motion always has its
    ``cycle_time``); infinite when that cannot be told (a bad number: the thread pool then,
    as before)."""
    out = req.output
    if out is None:
        return 0.0
    if out.samples is not None:
        return float(out.samples)
    if out.period is None or not out.period > 0:
        return math.inf
    try:
        if req.cycle_time is not None:
            duration = req.cycle_time
        elif req.trajectory is not None:
            duration = req.trajectory.times[-1] - req.trajectory.times[0]
        else:
            return math.inf
        ticks = float(duration) / out.period + 1.0
    except (TypeError, ValueError, IndexError, OverflowError, ZeroDivisionError):
        return math.inf
    return ticks if math.isfinite(ticks) else math.inf


def schedule_request(
    req: ScheduleRequest,
    *,
    max_samples: int,
    store: RobotStore,
    robot: RequestRobot | None = None,
) -> tuple[ScheduleResult, RequestRobot]:
    """Validate and schedule with the library's defaults for everything not given; the
    result and the robot it was computed for (a stored profile when ``robot`` is a name).

    Shared by ``/v1/schedule`` and ``/v1/schedule/plot``, so the figure of a body is the
    figure of the very schedule the JSON endpoint answers for it.
    """
    trajectory, robot = request_trajectory(req, max_samples=max_samples, store=store, robot=robot)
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
    req: ScheduleRequest,
    *,
    max_samples: int,
    store: RobotStore,
    include: str = "full",
    media: Media = "json",
) -> bytes:
    """The schedule of :func:`schedule_request`, encoded as the answer of ``include``
    (``full``, ``summary`` or ``setpoints``) in ``media``: JSON with ``meta``, or the cam
    table with the same ``meta`` as ``#`` lines above it.

    With ``output`` the schedule is resampled at fixed ticks (``setpoints``, the cam table,
    and where ``axis_limits`` is checked); ``axis_limits`` adds the per-axis check.
    """
    started = time.perf_counter()
    check_request(req, include=include, media=media)
    result, robot = schedule_request(req, max_samples=max_samples, store=store)
    sp = None
    if req.output is not None:
        sp = resample_request(result, req, max_samples=max_samples)
        if media == "csv":
            table = cam_table(sp, req)
            meta = build_meta(robot, schedule_options(req, result), started=started)
            return meta_comment_lines(meta) + table
    answer = encode_schedule(result, req, summary=include != "full")
    if sp is not None and include != "summary":
        answer["setpoints"] = setpoints_page(sp, req)
    if req.axis_limits is not None:
        answer["axis_limits"] = schedule_axis_limits(result, req, sp, max_samples=max_samples)
    answer["meta"] = build_meta(robot, schedule_options(req, result), started=started)
    if include == "full":
        _share_twins(answer)
    return encode(answer)


def _share_twins(answer: dict[str, Any]) -> None:
    """Write the arrays a full answer has twice only once: ``trajectory.times`` is ``times``,
    and ``joints_original.psi`` has the bits of ``joints.psi`` (the same poses, only their
    times differ); each pair becomes the one :class:`orjson.Fragment` of its encoding, so
    the bytes are those of encoding both (~0.25 ms of the ~2.3 ms the 790 kB take)."""
    times, path = answer.get("times"), answer.get("trajectory")
    if isinstance(path, dict) and path.get("times") is times and isinstance(times, np.ndarray):
        answer["times"] = path["times"] = orjson.Fragment(encode(times))
    joints, original = answer.get("joints"), answer.get("joints_original")
    if isinstance(joints, dict) and isinstance(original, dict):
        a, b = joints.get("psi"), original.get("psi")
        if (
            isinstance(a, np.ndarray) and isinstance(b, np.ndarray)
            and a.dtype == b.dtype == np.float64 and a.shape == b.shape
            and (a is b or np.array_equal(a.view(np.int64), b.view(np.int64)))
        ):  # bitwise: -0.0 and 0.0 are written differently  # fmt: skip
            joints["psi"] = original["psi"] = orjson.Fragment(encode(a))


def schedule_axis_limits(
    result: ScheduleResult, req: ScheduleRequest, sp: Setpoints | None, *, max_samples: int
) -> dict[str, Any]:
    """The answer's ``axis_limits``: on the setpoints ``sp`` (and the unscheduled motion at
    the same ticks) when the body has ``output``, else on the samples."""
    pair = None
    if sp is not None:
        pair = (resample_request(result, req, max_samples=max_samples, original=True), sp)
    return axis_limits_answer(result, req, pair)


def schedule_summary(
    result: ScheduleResult, req: ScheduleRequest, *, max_samples: int
) -> dict[str, Any]:
    """The summary of ``include=summary`` without ``meta`` (a stored schedule's)."""
    answer = encode_schedule(result, req, summary=True)
    if req.axis_limits is not None:
        sp = None
        if req.output is not None:
            sp = resample_request(result, req, max_samples=max_samples)
        answer["axis_limits"] = schedule_axis_limits(result, req, sp, max_samples=max_samples)
    return answer


def schedule_options(req: ScheduleRequest, result: ScheduleResult) -> dict[str, Any]:
    """``meta.options`` of a schedule: the body's options with what their defaults stood for
    (the automatic rule's gain for the basis, the cycle time, the critical-point method, the
    axis limits that default to the robot's ``omega_max`` and ``tau_max``). ``output`` is
    the body's as given (its defaults filled in)."""
    points = req.critical_points
    gain = req.gain if req.gain is not None else (
        AUTO_GAIN_TORQUE if req.basis == "torque" else AUTO_GAIN
    )  # fmt: skip
    resolved: dict[str, Any] = {}
    if req.axis_limits is not None:
        resolved["axis_limits"] = effective_axis_limits(
            req.axis_limits, result.trajectory.params, req.units.angle
        )
    return request_options(
        req,
        gain=gain if points == "auto" else req.gain,
        cycle_time=float(result.times[-1] - result.times[0]),
        critical_point_method=point_method(points),
        **resolved,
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
        poses=None if req.trajectory is None else req.trajectory.poses,
    )
