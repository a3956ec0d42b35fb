"""What a PLC executes, for ``POST /v1/schedule``: fixed-period setpoints of the schedule
(:func:`pmc_core.resample`, the body's ``output``), the per-axis limit check
(:func:`pmc_core.check_axis_limits`, ``axis_limits``), the cam table (``Accept: text/csv``)
and the choice between JSON and CSV (:func:`choose_media`).

No numerics of its own: the limits are scaled into radians on the way in; the setpoints,
the check and their encodings (:mod:`pmc_core.io.setpoints`) are the library's. The library
names its arguments (``period``, ``velocity``, ...); the errors here name the request's
fields (``output.period``, ``axis_limits.velocity``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, Literal, TypeVar

import numpy as np

from pmc_core import ParameterError, PMCParameters, ScheduleResult
from pmc_core.io.setpoints import axis_limits_json, setpoints_json, to_cam_csv
from pmc_core.units import ANGLE_TO_RAD

from ..core.errors import ApiError
from ..schemas.schedule import ScheduleRequest
from ..schemas.setpoints import AxisLimits, Output
from .common import optional_array

if TYPE_CHECKING:  # pmc_core.scheduling.setpoints loads scipy.interpolate on first use
    from pmc_core import Setpoints

__all__ = [
    "CSV_MEDIA",
    "Media",
    "axis_limits_answer",
    "cam_table",
    "check_request",
    "choose_media",
    "effective_axis_limits",
    "resample_request",
    "setpoints_page",
]

Media = Literal["json", "csv"]
#: The media type of the cam table.
CSV_MEDIA = "text/csv; charset=utf-8"
_OUTPUT_ARGS = frozenset({"period", "samples", "fields", "decimals", "offset", "limit"})
_AXIS_ARGS = frozenset({"velocity", "acceleration", "jerk", "torque"})
_T = TypeVar("_T")


@contextmanager
def _request_fields(prefix: str, names: frozenset[str]) -> Iterator[None]:
    """Re-raise the library's :class:`ParameterError` on one of ``names`` naming the request
    field ``<prefix>.<name>`` (the library says ``period``; the body has ``output.period``)."""
    try:
        yield
    except ParameterError as exc:
        if exc.field not in names:
            raise
        raise ParameterError(f"{prefix}.{exc.message}", field=f"{prefix}.{exc.field}") from exc


def _q(part: str) -> tuple[str, float]:
    media, *opts = (x.strip() for x in part.split(";"))
    q = 1.0
    for o in opts:
        if o.startswith("q="):
            try:
                q = float(o[2:])
            except ValueError:
                q = 0.0
    return media.lower(), q if math.isfinite(q) else 0.0


def choose_media(accept: str | None, *, has_output: bool) -> Media:
    """JSON or the cam table, by ``Accept``: the one of ``application/json`` and
    ``text/csv`` with the higher q (an exact type before a wildcard, then the first
    listed); JSON without a header, and when neither is acceptable (as before the cam table
    existed). CSV is only answerable with an ``output``: when it is the only acceptable
    type without one, 406 naming ``output``."""
    if not accept:
        return "json"
    best: dict[str, tuple[float, int, int]] = {}
    for pos, part in enumerate(accept.split(",")):
        media, q = _q(part)
        for kind, exact, family in (("json", "application/json", "application/*"),
                                    ("csv", "text/csv", "text/*")):  # fmt: skip
            spec = 2 if media == exact else 1 if media == family else 0 if media == "*/*" else -1
            if spec < 0:
                continue
            rank = (q, spec, -pos)
            if kind not in best or rank[1:] > best[kind][1:]:  # the most specific range rules
                best[kind] = rank
    json_q = best.get("json", (0.0, -1, 0))
    csv_q = best.get("csv", (0.0, -1, 0))
    if csv_q[0] <= 0 or json_q >= csv_q:
        return "json"
    if has_output:
        return "csv"
    if json_q[0] > 0:
        return "json"  # the cam table is not available without output: the other one is
    raise ApiError(
        406,
        "not_acceptable",
        f"Accept {accept[:80]!r}: the cam table (text/csv) needs the body's 'output' (a period "
        "or a number of ticks); without it this route answers application/json",
        {"field": "output", "available": ["application/json"]},
    )


def check_request(req: ScheduleRequest, *, include: str, media: Media) -> None:
    """What needs ``output`` has one, before anything is computed: ``include=setpoints``
    (422 naming ``output``); the cam table carries no axis-limit check (422 naming
    ``axis_limits``: ask for JSON to get it)."""
    if include == "setpoints" and req.output is None:
        raise ApiError(
            422,
            "invalid_request",
            "output: include=setpoints needs the body's output ({'period': s} or {'samples': M})",
            {"field": "output", "type": "missing", "include": include},
        )
    if media == "csv" and req.axis_limits is not None:
        raise ApiError(
            422,
            "invalid_request",
            "axis_limits: the cam table (Accept: text/csv) has no room for the axis-limit "
            "check; ask for application/json (include=setpoints) to get it",
            {"field": "axis_limits", "type": "not_in_csv"},
        )


def _tick_count(result: ScheduleResult, out: Output) -> tuple[str, float]:
    """The request field deciding the number of ticks, and that number (before rounding)."""
    if out.samples is not None:
        return "output.samples", float(out.samples)
    assert out.period is not None
    duration = float(result.times[-1] - result.times[0])
    return "output.period", duration / out.period + 1.0


def resample_request(
    result: ScheduleResult, req: ScheduleRequest, *, max_samples: int, original: bool = False
) -> Setpoints:
    """:func:`pmc_core.resample` of the schedule (``original``: of the unscheduled motion,
    at the same ticks) with the body's ``output`` and wrench. More ticks than the service's
    sample limit is the 413 of every other sample count (``too_many_samples``)."""
    from pmc_core import resample  # scipy.interpolate loads on the first setpoints

    out = req.output
    assert out is not None
    field, ticks = _tick_count(result, out)
    if ticks > max_samples:
        raise ApiError(
            413,
            "too_many_samples",
            f"{field}: {ticks:.0f} ticks, more than this service's limit of {max_samples}",
            {"field": field, "samples": int(min(ticks, 2.0**62)), "max_samples": max_samples},
        )
    motion: Any = result
    if original:
        motion = result.trajectory.with_times(result.original_times, check=False)
    with _request_fields("output", _OUTPUT_ARGS):
        return resample(
            motion, period=out.period, samples=out.samples, wrench=optional_array(req.wrench)
        )


def _page_options(out: Output, req: ScheduleRequest) -> dict[str, Any]:
    return {
        "fields": out.fields,
        "decimals": out.decimals,
        "offset": out.offset,
        "limit": out.limit,
        "length_unit": req.units.length,
        "angle_unit": req.units.angle,
    }


def _encoded(encode: Callable[..., _T], sp: Setpoints, req: ScheduleRequest) -> _T:
    assert req.output is not None
    with _request_fields("output", _OUTPUT_ARGS):
        return encode(sp, **_page_options(req.output, req))


def setpoints_page(sp: Setpoints, req: ScheduleRequest) -> dict[str, Any]:
    """The answer's ``setpoints``: the page of ``output`` in the request's units."""
    return _encoded(setpoints_json, sp, req)


def cam_table(sp: Setpoints, req: ScheduleRequest) -> bytes:
    """The cam table of ``output`` (``#`` unit lines, header ``t,psi1..``), UTF-8."""
    return _encoded(to_cam_csv, sp, req).encode("utf-8")


def _limits_rad(spec: AxisLimits, angle_unit: str) -> dict[str, Any]:
    """The body's limits as the library takes them: rad/s, rad/s², rad/s³ and N·m."""
    a = ANGLE_TO_RAD[angle_unit]
    out: dict[str, Any] = {}
    for name in sorted(_AXIS_ARGS):
        value = getattr(spec, name)
        if value is not None:
            arr = np.asarray(value, dtype=float)
            out[name] = arr if name == "torque" or a == 1.0 else arr * a
    return out


def effective_axis_limits(
    spec: AxisLimits, params: PMCParameters, angle_unit: str
) -> dict[str, Any]:
    """The body's ``axis_limits`` as checked, for ``meta.options``: four limits per quantity
    (the schema broadcasts one), velocity and torque defaulting to the robot's ``omega_max``
    (in the request's angle unit per s) and ``tau_max``; acceleration and jerk ``None`` (not
    checked) unless given."""
    given = spec.model_dump(mode="json")
    if given["velocity"] is None:
        given["velocity"] = [float(params.omega_max) / ANGLE_TO_RAD[angle_unit]] * 4
    if given["torque"] is None:
        given["torque"] = [float(params.tau_max)] * 4
    return dict(sorted(given.items()))


def axis_limits_answer(
    result: ScheduleResult,
    req: ScheduleRequest,
    setpoints: tuple[Setpoints, Setpoints] | None,
) -> dict[str, Any]:
    """The answer's ``axis_limits``: ``original`` and ``scheduled``, on the (original,
    scheduled) setpoints when given, else on the schedule's samples."""
    from pmc_core import check_axis_limits

    assert req.axis_limits is not None
    limits = _limits_rad(req.axis_limits, req.units.angle)
    wrench = optional_array(req.wrench)
    with _request_fields("axis_limits", _AXIS_ARGS):
        if setpoints is not None:
            original = check_axis_limits(setpoints[0], **limits)
            scheduled = check_axis_limits(setpoints[1], **limits)
        else:
            original = check_axis_limits(result, which="original", wrench=wrench, **limits)
            scheduled = check_axis_limits(result, which="scheduled", wrench=wrench, **limits)
    unit = req.units.angle
    return {
        "original": axis_limits_json(original, angle_unit=unit),
        "scheduled": axis_limits_json(scheduled, angle_unit=unit),
    }
