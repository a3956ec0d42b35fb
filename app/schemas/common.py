"""What the request and response models share: the one base model of request bodies, units,
the trajectory, critical points, motor limits, the error body and the health answer.

Defaults come from the library: from :mod:`pmc_core.defaults` (light, stdlib only), or, for
the light functions the app imports anyway (:func:`pmc_core.schedule`,
:func:`pmc_core.adept_cycle`, :class:`pmc_core.PoseTrajectory`), from their signatures
(:func:`signature_defaults`), so the API and the library cannot disagree on them;
``tests/api/test_defaults_api.py`` checks it.
"""

from __future__ import annotations

import inspect
from typing import Annotated, Any, ClassVar

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    StringConstraints,
    Tag,
    ValidationInfo,
    WrapValidator,
    field_validator,
)
from pydantic_core import PydanticCustomError

from pmc_core.defaults import MIN_SAMPLES
from pmc_core.scheduling import Basis
from pmc_core.units import AngleUnit, LengthUnit

from ..core.arrays import keep_array
from ..store import NAME_PATTERN, REF_PATTERN

__all__ = [
    "EXAMPLE_TRAJECTORY",
    "AngleUnit",
    "Basis",
    "CriticalPoint",
    "BodyMeta",
    "ErrorBody",
    "Health",
    "LengthUnit",
    "Meta",
    "MotorLimits",
    "RobotMeta",
    "RobotName",
    "RobotRef",
    "RobotSpec",
    "ROBOT_DESCRIPTION",
    "ROBOT_NAME_PATTERN",
    "ROBOT_REF_PATTERN",
    "RequestModel",
    "Trajectory",
    "TrajectoryInput",
    "Units",
    "Vec4",
    "Vec6",
    "broadcast_limit",
    "signature_defaults",
]

Vec4 = Annotated[list[float], Field(min_length=4, max_length=4)]
Vec6 = Annotated[list[float], Field(min_length=6, max_length=6)]


def signature_defaults(func: Any) -> dict[str, Any]:
    """``{argument: default}`` of ``func``'s signature (arguments that have one)."""
    return {
        name: p.default
        for name, p in inspect.signature(func).parameters.items()
        if p.default is not inspect.Parameter.empty
    }


class RequestModel(BaseModel):
    """Base of every request body: unknown fields are errors, and types are strict."""

    # strict: the spec says number / boolean, so `false` is no 0.0 and `0` no False
    model_config = ConfigDict(extra="forbid", strict=True)


def broadcast_limit(value: object) -> object:
    """One number stands for the same limit on the four motors."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [value] * 4
    return value


_Limit = Annotated[float, Field(gt=0.0)]
#: Four positive limits; one number is accepted for all four. The length bound sits on the
#: list itself: on the union it made pydantic raise TypeError (a 500) for an explicit null.
#: No scalar member: scalars are broadcast first, and a union tag would leak into the field.
MotorLimits = Annotated[
    Annotated[list[_Limit], Field(min_length=4, max_length=4)] | None,
    BeforeValidator(broadcast_limit),
]


#: A stored robot profile's name: 1-64 characters of letters, digits, '.', '_', '-'.
ROBOT_NAME_PATTERN = NAME_PATTERN
#: A profile name, optionally pinned to a revision: ``cell-7`` or ``cell-7@3``.
ROBOT_REF_PATTERN = REF_PATTERN

RobotName = Annotated[
    str, StringConstraints(pattern=ROBOT_NAME_PATTERN, min_length=1, max_length=64)
]
RobotRef = Annotated[str, StringConstraints(pattern=ROBOT_REF_PATTERN, max_length=74)]


def _robot_kind(value: object) -> str:
    # tags with brackets: validation_detail drops them from the error's field ("robot")
    return "name[str]" if isinstance(value, str) else "overrides[dict]"


#: ``robot`` of a body: overrides of the defaults by the names of docs/model.md section 4, or
#: the name of a stored profile (``"cell-7"``: its latest revision; ``"cell-7@3"``: revision 3).
RobotSpec = Annotated[
    Annotated[dict[str, float], Tag("overrides[dict]")] | Annotated[RobotRef, Tag("name[str]")],
    Discriminator(_robot_kind),
]

#: The description of every body's ``robot`` field.
ROBOT_DESCRIPTION = (
    "the robot: overrides of the default parameters by the names of docs/model.md section 4, "
    "SI units (see GET /v1/robots/default), or the name of a stored profile "
    "(PUT /v1/robots/{name}): "
    "'cell-7' for its latest revision, 'cell-7@3' for revision 3"
)


class Units(RequestModel):
    """Units of poses (input and output) and of motor angles and their rates (output)."""

    length: LengthUnit = Field("m", description="unit of xc, yc, zc")
    angle: AngleUnit = Field(
        "rad",
        description="unit of phi and of every motor angle in the answer (psi, its rates, "
        "acceleration peaks, speed limits: rad, rad/s, rad/s^2 or deg, deg/s, deg/s^2)",
    )


#: A valid small trajectory (the Adept cycle, N = 11) for the docs' "Try it out".
EXAMPLE_TRAJECTORY: dict[str, Any] = {
    "times": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0],
    "poses": [
        [0.15, 0.362132, -0.45, 0.0],
        [0.157073, 0.355059, -0.439393, -0.104753],
        [0.211474, 0.300658, -0.425024, -0.910408],
        [0.300658, 0.211474, -0.425024, -2.231184],
        [0.355059, 0.157073, -0.439393, -3.036839],
        [0.362132, 0.15, -0.45, -3.141593],
        [0.355059, 0.157073, -0.439393, -3.036839],
        [0.300658, 0.211474, -0.425024, -2.231184],
        [0.211474, 0.300658, -0.425024, -0.910408],
        [0.157073, 0.355059, -0.439393, -0.104753],
        [0.15, 0.362132, -0.45, 0.0],
    ],
}


class Trajectory(RequestModel):
    """A sampled pose trajectory of the peppermill."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [EXAMPLE_TRAJECTORY]})

    # minItems is declared for clients and fuzzers; the check itself is the library's, whose
    # message names the field and the count ("times: at least 5 samples are needed, got 4")
    times: list[float] = Field(
        ...,
        description="strictly increasing sample times (s), N >= 5",
        json_schema_extra={"minItems": MIN_SAMPLES},
    )
    poses: list[Vec4] = Field(
        ...,
        description="N poses [xc, yc, zc, phi] in the request's units (default m, rad); "
        "workspace xc > 0, yc > 0, zc < 0",
        json_schema_extra={"minItems": MIN_SAMPLES},
    )


class TrajectoryInput(RequestModel):
    """A sampled trajectory of a request: poses, or the motor angles a PLC logs."""

    # (not in the docstring, which is the spec's description) From a JSON body, times, poses
    # and motors are float64 arrays of shape (N,) and (N, 4) when the parser could make them
    # exactly (app.core.arrays), else the lists the annotations say; the services take either.

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [EXAMPLE_TRAJECTORY]})

    #: the fields the JSON route parses straight into arrays, with their row lengths
    parsed_arrays: ClassVar[dict[str, int | None]] = {"times": None, "poses": 4, "motors": 4}

    times: Annotated[list[float], WrapValidator(keep_array(None))] = Field(
        ...,
        description="strictly increasing sample times (s), N >= 5",
        json_schema_extra={"minItems": MIN_SAMPLES},
    )
    poses: Annotated[list[Vec4] | None, WrapValidator(keep_array(4))] = Field(
        None,
        description="N poses [xc, yc, zc, phi] in the request's units (default m, rad); "
        "workspace xc > 0, yc > 0, zc < 0. Exactly one of poses and motors",
        json_schema_extra={"minItems": MIN_SAMPLES},
    )
    motors: Annotated[list[Vec4] | None, WrapValidator(keep_array(4))] = Field(
        None,
        validate_default=True,
        description="instead of poses: N motor angles [psi_1L, psi_1R, psi_2L, psi_2R] in the "
        "request's angle unit (a motor-axis log); the poses are their closed-form forward "
        "kinematics, validated as pose input is",
        json_schema_extra={"minItems": MIN_SAMPLES},
    )

    @field_validator("motors")
    @classmethod
    def _poses_or_motors(cls, value: list[Any] | None, info: ValidationInfo) -> list[Any] | None:
        if "poses" not in info.data:  # poses itself is invalid: its own error is the one
            return value
        if value is not None and info.data["poses"] is not None:
            raise PydanticCustomError(
                "poses_or_motors", "give trajectory.poses or trajectory.motors, not both"
            )
        if value is None and info.data["poses"] is None:
            raise PydanticCustomError(
                "missing", "give trajectory.poses (or trajectory.motors, motor angles)"
            )
        return value


class CriticalPoint(RequestModel):
    """One bump of the time-step scaling function C_t (eq. 1-2, paper Table 1)."""

    t: float = Field(..., ge=0.0, le=1.0, description="critical time t_i as a fraction of T")
    A: float = Field(..., gt=-1.0, description="amplitude A_i (> -1: C_t stays positive)")
    B: float = Field(..., gt=0.0, description="width B_i as a fraction of T")


class Health(BaseModel):
    status: str = Field(..., description="ok | ready | not_ready", examples=["ok"])
    checks: dict[str, str] = Field(
        default_factory=dict,
        description="readiness: warm-up result per basis and the database ('ok' or why not)",
    )


class RobotMeta(BaseModel):
    """The robot an answer was computed for."""

    name: str | None = Field(
        ..., description="profile name; null for inline overrides or none", examples=["cell-7"]
    )
    revision: int | None = Field(
        ..., description="profile revision; null for inline overrides, none or 'default'"
    )
    sha256: str = Field(
        ...,
        description="SHA-256 (hex) of the full parameter set used: orjson of the sorted "
        "{name: value} dict (payload override included), as GET /v1/robots/{name} reports it",
    )


class Meta(BaseModel):
    """Provenance of an answer: what request, software, robot and options produced it. The
    same request gives the same ``meta`` but for ``request_id`` and the timings
    (``computed_ms``, ``method_ms``)."""

    request_id: str | None = Field(
        ..., description="the request's X-Request-ID (the client's, or made by the service)"
    )
    service_version: str = Field(..., description="version of the service (app)")
    library_version: str = Field(..., description="version of the library (pmc_core)")
    robot: RobotMeta | None = Field(
        ..., description="the robot the answer was computed for; null where none is used"
    )
    options: dict[str, Any] = Field(
        default_factory=dict,
        description="every effective option after defaults (basis, gain, critical-point "
        "method, margins, solver budgets, ...): what the library was called with",
    )
    computed_ms: float = Field(..., description="wall time of the computation (ms)")
    method_ms: dict[str, float] | None = Field(
        None, description="comparison and minimum cycle time: wall time per method (ms)"
    )


#: The ``meta`` field of a request body: the answers of GET /v1/trajectories/* are bodies
#: of the computing operations as they are, and they carry a ``meta`` of their own.
BodyMeta = Annotated[
    dict[str, Any] | None,
    Field(
        description="not read: lets an answer that carries meta (GET /v1/trajectories/adept) "
        "be posted as it is",
    ),
]


class ErrorBody(BaseModel):
    """The one error body of the service."""

    code: str = Field(..., description="machine-readable error code", examples=["unreachable_pose"])
    message: str = Field(..., description="human-readable message")
    detail: dict[str, Any] = Field(
        default_factory=dict,
        description="field (request path, e.g. trajectory.poses), index (first offending "
        "sample), limb (1 or 2), reason (of unreachable_pose: unreachable, singular, "
        "assembly_mode, forearm_horizontal, outside_quadrant, not_finite), and other "
        "specifics",
    )
