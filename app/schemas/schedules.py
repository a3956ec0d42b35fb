"""Models of ``/v1/schedules``: a schedule computed once and stored, read by a PLC page by page.

The body of ``POST /v1/schedules`` is that of ``POST /v1/schedule`` with an optional ``label``;
the stored schedule is immutable (its id is the hash of what it was computed from), so its
answers carry no per-request field: ``meta`` without ``request_id`` and timings (those of the
request are in its headers).
"""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, Field

from .common import Meta, RobotMeta, Vec4
from .motion import EXAMPLE_PICK_PLACE
from .schedule import ScheduleRequest, ScheduleSummaryFields

__all__ = [
    "LABEL_MAX",
    "STORE_EXAMPLES",
    "ScheduleLinks",
    "ScheduleListItem",
    "ScheduleList",
    "ScheduleStoreRequest",
    "StoredMeta",
    "StoredSchedule",
    "StoredScheduleCreated",
    "StoredSetpointsPage",
]

#: Longest label.
LABEL_MAX = 64


class ScheduleStoreRequest(ScheduleRequest):
    """Body of ``POST /v1/schedules``: the body of ``POST /v1/schedule`` and a label."""

    label: str | None = Field(
        None,
        min_length=1,
        max_length=LABEL_MAX,
        description="a name for people (1-64 characters), e.g. the MES's order or product; "
        "not part of the id: the same request stored again keeps its first label",
        examples=["tray-B7 v2"],
    )


#: Bodies for the docs' "Try it out" (a test posts each).
STORE_EXAMPLES: dict[str, dict[str, Any]] = {
    "pick_place": {
        "summary": "The Adept cycle by its points, 4 ms setpoints by default, a label",
        "description": "stored once; GET .../setpoints then pages the cam table",
        "value": {
            **EXAMPLE_PICK_PLACE,
            "output": {"period": 0.004, "fields": ["psi", "psi_dot"], "decimals": 6},
            "label": "adept gate 1 Hz",
        },
    },
}


class ScheduleLinks(BaseModel):
    """Where the stored schedule and its setpoints are."""

    self: str = Field(..., description="GET /v1/schedules/{id}", examples=["/v1/schedules/3f2a"])
    setpoints: str = Field(..., description="GET /v1/schedules/{id}/setpoints (the pages)")


class StoredMeta(BaseModel):
    """Provenance of a stored schedule, as computed: versions, robot, effective options (no
    request id, no timing: the stored answers are the same bytes at any time)."""

    service_version: str
    library_version: str
    robot: RobotMeta
    options: dict[str, Any] = Field(default_factory=dict)


class StoredScheduleCreated(BaseModel):
    """The answer of ``POST /v1/schedules``: 201 when stored now, 200 when stored before."""

    id: str = Field(..., description="content-addressed id (32 hex digits)")
    created_at: datetime = Field(..., description="when it was stored (UTC)")
    label: str | None
    summary: ScheduleSummaryFields
    links: ScheduleLinks
    meta: Meta = Field(..., description="this request's meta (its id, its timing)")


class StoredSchedule(BaseModel):
    """``GET /v1/schedules/{id}``: the stored schedule without its motion."""

    id: str
    created_at: datetime
    label: str | None
    robot: RobotMeta = Field(..., description="the robot revision it was computed with")
    request: dict[str, Any] = Field(
        ..., description="the canonical request: every default filled in, lengths and angles "
        "of the input in SI (m, rad), the robot resolved; its hash is the id",
    )  # fmt: skip
    summary: ScheduleSummaryFields
    links: ScheduleLinks
    result_bytes: int = Field(..., description="size of the stored result (bytes)")
    meta: StoredMeta


class ScheduleListItem(BaseModel):
    """One stored schedule in the listing."""

    id: str
    created_at: datetime
    label: str | None
    robot: RobotMeta
    cycle_time: float
    status: str
    links: ScheduleLinks


class ScheduleList(BaseModel):
    """``GET /v1/schedules``: newest first."""

    schedules: list[ScheduleListItem]
    next: str | None = Field(
        ..., description="the next page (the same query, after the last one here); null at the end"
    )
    meta: Meta


class StoredSetpointsPage(BaseModel):
    """A page of a stored schedule's fixed-period setpoints (request units; times s, torque
    N*m): the same every time, from any replica."""

    id: str = Field(..., description="the schedule")
    offset: int = Field(..., description="index of the page's first tick")
    count: int = Field(..., description="ticks on this page")
    total: int = Field(..., description="ticks of the whole table")
    next_offset: int | None = Field(..., description="where the next page starts; null at the end")
    period: float = Field(..., description="tick spacing (s), not rounded")
    times: list[float] = Field(..., description="the page's ticks (s)")
    poses: list[Vec4] | None = None
    psi: list[Vec4] | None = None
    psi_dot: list[Vec4] | None = None
    psi_ddot: list[Vec4] | None = None
    torque: list[Vec4] | None = None
    meta: StoredMeta
