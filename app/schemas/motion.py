"""``motion``: a motion described by its points, built by the service
(:func:`pmc_core.motions.pick_place`, :func:`pmc_core.motions.waypoints`), the input kind
beside ``trajectory`` of every computing operation.

A pick-and-place in a request of a few hundred bytes instead of every sampled pose (the 1 Hz
Adept cycle at N = 1001 is a 45 kB body): the points in the request's ``units``, the timing
law and the sample count, with the library's defaults. The fields are the library
functions' keyword arguments (``kind`` selects which); an unknown one is a 422 naming it.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag, ValidationInfo
from pydantic_core import PydanticCustomError

from pmc_core.defaults import DEFAULT_LAW, MAX_WAYPOINTS, MIN_SAMPLES

from .common import RequestModel, Vec4

__all__ = [
    "DEFAULT_MOTION_SAMPLES",
    "EXAMPLE_PICK_PLACE",
    "MAX_MOTION_SAMPLES",
    "Motion",
    "MotionLaw",
    "PickPlaceMotion",
    "WaypointsMotion",
    "cycle_time_of_motion",
    "exactly_one_input",
]

#: Samples of a built motion by default (the library's ``samples`` default).
DEFAULT_MOTION_SAMPLES = 1001
#: Most samples the schema lets a motion ask for (the service's own limit, PMC_MAX_SAMPLES,
#: applies below it).
MAX_MOTION_SAMPLES = 10_000_000

MotionLaw = Literal["quintic", "septic"]

_LAW = (
    "timing law along the path's arc length, at rest at both ends: 'quintic' (zero velocity "
    "and acceleration there, C2) or 'septic' (zero jerk too, C3)"
)
_SAMPLES = "samples uniform in time, both ends included"
_POSE = "[x, y, z, phi] in the request's units (length, angle)"


class PickPlaceMotion(RequestModel):
    """A pick-and-place gate: straight up from ``start`` by ``lift``, straight across,
    straight down by ``end_lift`` onto ``end``; both corners rounded curvature-continuously
    (a clothoid pair) within ``blend`` of the corner. ``phi`` turns only above the straight
    vertical legs."""

    kind: Literal["pick_place"] = Field(..., description="'pick_place'")
    start: Vec4 = Field(..., description=f"the pick pose {_POSE}")
    end: Vec4 = Field(..., description=f"the place pose {_POSE}")
    lift: float = Field(..., ge=0.0, description="height of the straight lift (length unit)")
    end_lift: float | None = Field(
        None,
        ge=0.0,
        description="height of the straight descent onto end (length unit); default the one "
        "that makes the traverse level (start z + lift - end z, which must be >= 0)",
    )
    blend: float | None = Field(
        None,
        gt=0.0,
        description="distance from each corner along both legs where its rounding starts "
        "(length unit); default the largest that fits, half the shorter leg there",
    )
    round_trip: bool = Field(
        False, description="out to end, at rest there at T/2, and back along the same path"
    )
    law: MotionLaw = Field(DEFAULT_LAW, description=_LAW)
    samples: int = Field(
        DEFAULT_MOTION_SAMPLES, ge=MIN_SAMPLES, le=MAX_MOTION_SAMPLES, description=_SAMPLES
    )


class WaypointsMotion(RequestModel):
    """2 to 64 poses joined by straight segments, each interior corner rounded
    curvature-continuously within ``blend`` of it; at rest at the first and last point only,
    one timing law over the whole path."""

    kind: Literal["waypoints"] = Field(..., description="'waypoints'")
    points: list[Vec4] = Field(
        ...,
        min_length=2,
        max_length=MAX_WAYPOINTS,
        description=f"the poses {_POSE}, 2 to {MAX_WAYPOINTS}; consecutive ones at distinct "
        "positions",
    )
    blend: float | list[Annotated[float, Field(gt=0.0)]] = Field(
        ...,
        description="distance from each interior corner where its rounding starts (length "
        "unit): one number for all, or one per interior point",
    )
    law: MotionLaw = Field(DEFAULT_LAW, description=_LAW)
    samples: int = Field(
        DEFAULT_MOTION_SAMPLES, ge=MIN_SAMPLES, le=MAX_MOTION_SAMPLES, description=_SAMPLES
    )


def _motion_kind(value: object) -> str | None:
    kind = value.get("kind") if isinstance(value, dict) else getattr(value, "kind", None)
    # tags with brackets: validation_detail drops them from the error's field ("motion.lift")
    return f"kind[{kind}]" if kind in ("pick_place", "waypoints") else None


#: The ``motion`` of a body: ``kind`` selects the library function.
Motion = Annotated[
    Annotated[PickPlaceMotion, Tag("kind[pick_place]")]
    | Annotated[WaypointsMotion, Tag("kind[waypoints]")],
    Discriminator(
        _motion_kind,
        custom_error_type="invalid_motion_kind",
        custom_error_message="kind: expected 'pick_place' or 'waypoints'",
    ),
]

#: The paper's literal Adept cycle as a motion: 25 mm up, 300 mm across with a 180° turn,
#: 25 mm down, and the same path back (docs/model.md sections 5 and 8), in mm and degrees.
EXAMPLE_PICK_PLACE: dict[str, Any] = {
    "motion": {
        "kind": "pick_place",
        "start": [150.0, 362.132034, -450.0, 0.0],
        "end": [362.132034, 150.0, -450.0, -180.0],
        "lift": 25.0,
        "round_trip": True,
        "law": "septic",
    },
    "cycle_time": 1.0,
    "units": {"length": "mm", "angle": "deg"},
}


def exactly_one_input(
    info: ValidationInfo, value: object, others: tuple[str, ...], name: str = "trajectory"
) -> None:
    """The check of a body's input kinds, on its field ``name`` (declared after ``others``,
    validated with its default): exactly one of ``others`` and ``name`` is given; none is a
    ``missing`` error, two an ``input_kind`` one, both naming ``name``. An input that is
    itself invalid is absent from ``info.data``: its own error is the one then."""
    if any(other not in info.data for other in others):
        return
    given = [other for other in others if info.data[other] is not None]
    if value is not None:
        given.append(name)
    kinds = " or ".join(f"'{n}'" for n in (name, *others))
    if not given:
        raise PydanticCustomError("missing", "give {kinds}", {"kinds": kinds})
    if len(given) > 1:
        raise PydanticCustomError(
            "input_kind",
            "give one of {kinds}, not {given}",
            {"kinds": kinds, "given": " and ".join(f"'{n}'" for n in given)},
        )


def cycle_time_of_motion(info: ValidationInfo, value: float | None) -> float | None:
    """The check of a body's ``cycle_time`` (declared after ``motion``): required with one."""
    if value is None and info.data.get("motion") is not None:
        raise PydanticCustomError(
            "missing", "required with a motion (the time of the whole cycle, s)"
        )
    return value
