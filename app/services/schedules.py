"""``/v1/schedules``: a schedule computed once, stored (:class:`~app.store.ScheduleStore`) under
a content-addressed id, read back by id, listed and deleted. Its setpoint pages are
:mod:`.schedule_pages`. Blocking (numerics, the database): the routes call these in the
thread pool.

The id is the first 128 bits (32 hex digits) of the SHA-256 of the canonical request
(:func:`canonical_request`: every default filled in, the input's lengths and angles in SI,
the robot resolved to its name, revision and parameters' sha256) and the library version, so
the same request for the same robot revision and library gives the same id; a second store
answers the first one (200) without computing anything.
"""

from __future__ import annotations

import hashlib
import time
from datetime import UTC, datetime
from typing import Any
from urllib.parse import urlencode

import numpy as np
import orjson

from pmc_core import __version__ as LIBRARY_VERSION
from pmc_core.units import ANGLE_TO_RAD, LENGTH_TO_M, pose_scale

from ..schemas.schedules import ScheduleStoreRequest
from ..store import RobotStore, ScheduleStore, StoredSchedule, UnknownSchedule
from .common import RequestRobot, build_meta, encode, resolve_robot
from .schedule import schedule_options, schedule_request, schedule_summary

__all__ = [
    "canonical_request",
    "delete_schedule",
    "get_schedule",
    "links",
    "list_schedules",
    "schedule_id",
    "store_schedule",
    "stored_meta",
]

#: ``meta`` keys that belong to one request, not to the stored schedule.
PER_REQUEST_META = ("request_id", "computed_ms", "method_ms")


def _si(values: Any, scale: Any) -> list[Any]:
    return (np.asarray(values, dtype=float) * scale).tolist()


def canonical_request(req: ScheduleStoreRequest, robot: RequestRobot) -> dict[str, Any]:
    """What a stored schedule is computed from, every default filled in: the body's options,
    the trajectory (times s, poses m and rad, or motor angles rad) or the motion (points and
    lengths m and rad), the axis limits in rad and N*m, ``units`` (the answers' units) and the
    robot as resolved (``name``, ``revision``, ``sha256`` of the full parameter set, a top-level
    payload included). No label (not part of the id) and no ``meta``."""
    body = req.model_dump(
        mode="json", exclude={"label", "meta", "robot", "payload", "trajectory", "motion"}
    )
    units = req.units
    scale = pose_scale(units.length, units.angle)
    length, angle = LENGTH_TO_M[units.length], ANGLE_TO_RAD[units.angle]
    if req.trajectory is not None:
        tr = req.trajectory
        body["trajectory"] = {"times": np.asarray(tr.times, dtype=float).tolist()}
        if tr.motors is not None:
            body["trajectory"]["motors"] = _si(tr.motors, angle)
        else:
            body["trajectory"]["poses"] = _si(tr.poses, scale)
    if req.motion is not None:
        m = req.motion.model_dump(mode="json")
        for name in ("start", "end", "points"):
            if m.get(name) is not None:
                m[name] = _si(m[name], scale)
        for name in ("lift", "end_lift", "blend"):
            if m.get(name) is not None:
                m[name] = _si(m[name], length)
        body["motion"] = m
    limits = body.get("axis_limits")
    if limits is not None:
        for name, factor in (("velocity", angle), ("acceleration", angle), ("jerk", angle)):
            if limits.get(name) is not None:
                limits[name] = _si(limits[name], factor)
    body["robot"] = {"name": robot.name, "revision": robot.revision, "sha256": robot.sha256}
    return body


def schedule_id(canonical: dict[str, Any]) -> str:
    """The id of a canonical request: 32 hex digits of the SHA-256 of its sorted compact
    JSON with the library version (floats in their shortest round-trip form)."""
    doc = {"library_version": LIBRARY_VERSION, "request": canonical}
    return hashlib.sha256(orjson.dumps(doc, option=orjson.OPT_SORT_KEYS)).hexdigest()[:32]


def links(schedule_id: str) -> dict[str, str]:
    return {
        "self": f"/v1/schedules/{schedule_id}",
        "setpoints": f"/v1/schedules/{schedule_id}/setpoints",
    }


def stored_meta(meta: dict[str, Any]) -> dict[str, Any]:
    """``meta`` without what belongs to one request (the stored answers are immutable)."""
    return {k: v for k, v in meta.items() if k not in PER_REQUEST_META}


def _created_answer(s: StoredSchedule, robot: RequestRobot, started: float) -> bytes:
    return encode(
        {
            "id": s.id,
            "created_at": s.created_at.isoformat().replace("+00:00", "Z"),
            "label": s.label,
            "summary": s.summary,
            "links": links(s.id),
            "meta": build_meta(robot, s.meta["options"], started=started),
        }
    )


def store_schedule(
    req: ScheduleStoreRequest,
    *,
    max_samples: int,
    store: RobotStore,
    schedules: ScheduleStore,
) -> tuple[bytes, bool, str]:
    """Compute and store the schedule of ``req`` unless it is stored already; the answer,
    whether it was stored now, and its id. A body the schedule rejects is rejected here with
    the same status and code, and nothing is stored."""
    started = time.perf_counter()
    robot = resolve_robot(req.robot, req.payload, store)
    canonical = canonical_request(req, robot)
    sid = schedule_id(canonical)
    try:
        return _created_answer(schedules.get(sid), robot, started), False, sid
    except UnknownSchedule:  # not stored yet: compute it
        pass
    result, robot = schedule_request(req, max_samples=max_samples, store=store, robot=robot)
    summary = schedule_summary(result, req, max_samples=max_samples)
    meta = stored_meta(build_meta(robot, schedule_options(req, result), started=started))
    record = StoredSchedule(
        id=sid,
        created_at=datetime.now(UTC),
        label=req.label,
        robot_name=robot.name,
        robot_revision=robot.revision,
        robot_sha256=robot.sha256,
        library_version=LIBRARY_VERSION,
        request=canonical,
        summary=orjson.loads(encode(summary)),
        meta=orjson.loads(encode(meta)),
        result_bytes=0,
    )
    stored, created = schedules.put(record, result.to_bytes())
    return _created_answer(stored, robot, started), created, sid


def _robot(s: StoredSchedule) -> dict[str, Any]:
    return {"name": s.robot_name, "revision": s.robot_revision, "sha256": s.robot_sha256}


def get_schedule(schedules: ScheduleStore, schedule_id: str) -> bytes:
    """``GET /v1/schedules/{id}``: the stored schedule (immutable: the same bytes every
    time)."""
    s = schedules.get(schedule_id)
    return encode(
        {
            "id": s.id,
            "created_at": s.created_at.isoformat().replace("+00:00", "Z"),
            "label": s.label,
            "robot": _robot(s),
            "request": s.request,
            "summary": s.summary,
            "links": links(s.id),
            "result_bytes": s.result_bytes,
            "meta": s.meta,
        }
    )


def list_schedules(
    schedules: ScheduleStore,
    *,
    robot: str | None,
    label: str | None,
    limit: int,
    after: str | None,
) -> bytes:
    """``GET /v1/schedules``: newest first, ``limit`` at most, after ``after``."""
    items, last = schedules.list(robot=robot, label=label, limit=limit, after=after)
    params = {k: v for k, v in (("robot", robot), ("label", label), ("limit", limit)) if v}
    nxt = None if last is None else "/v1/schedules?" + urlencode({**params, "after": last})
    return encode(
        {
            "schedules": [
                {
                    "id": s.id,
                    "created_at": s.created_at.isoformat().replace("+00:00", "Z"),
                    "label": s.label,
                    "robot": _robot(s),
                    "cycle_time": s.summary["cycle_time"],
                    "status": s.summary["status"],
                    "links": links(s.id),
                }
                for s in items
            ],
            "next": nxt,
            "meta": build_meta(None),
        }
    )


def delete_schedule(schedules: ScheduleStore, schedule_id: str) -> None:
    """``DELETE /v1/schedules/{id}``: gone (404 ``unknown_schedule`` from now on)."""
    schedules.delete(schedule_id)
