"""Models of ``/v1/robots``: the built-in default set with units, and the stored profiles."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, Field

from .common import Meta, RequestModel

__all__ = [
    "RobotList",
    "RobotParameter",
    "RobotParameters",
    "RobotProfile",
    "RobotProfileBody",
    "RobotSummary",
]

#: An example profile body for the docs' "Try it out".
EXAMPLE_PROFILE: dict[str, Any] = {
    "parameters": {"payload": 0.35, "tau_max": 8.0, "b_motor": 3.1e-4},
    "description": "cell 7: gripper G2, payload tooling 0.35 kg",
}


class RobotParameter(BaseModel):
    value: float = Field(..., description="default value, in `unit`")
    unit: str = Field(..., description="SI unit", examples=["kg"])
    description: str = Field(..., description="what the parameter is (docs/model.md section 4)")


class RobotParameters(BaseModel):
    """The built-in profile ``default``: the library's parameters with units."""

    name: str = Field(..., examples=["default"], description="name of the parameter set")
    parameters: dict[str, RobotParameter] = Field(
        ...,
        description="by the names of docs/model.md section 4; overridable under `robot` in a body",
    )
    meta: Meta


class RobotProfileBody(RequestModel):
    """Body of ``PUT /v1/robots/{name}``: the robot as overrides of the defaults."""

    model_config = {"json_schema_extra": {"examples": [EXAMPLE_PROFILE]}}

    parameters: dict[str, float] = Field(
        default_factory=dict,
        description="overrides of the default parameters by the names of docs/model.md "
        "section 4, SI units "
        "(GET /v1/robots/default); validated like a body's `robot`",
    )
    description: str = Field("", max_length=2000, description="free text: tooling, wear, ...")


class RobotSummary(BaseModel):
    """One revision of a stored profile, without its parameters."""

    name: str = Field(..., examples=["cell-7"])
    revision: int = Field(..., ge=1, description="1, 2, ... one per PUT; never reused")
    sha256: str = Field(
        ..., description="SHA-256 (hex) of the canonical full parameter set (meta.robot.sha256)"
    )
    description: str
    created_at: datetime = Field(..., description="when this revision was stored (UTC)")


class RobotProfile(RobotSummary):
    """One immutable revision of a stored profile; its ``ETag`` is ``"<name>@<revision>"``."""

    parameters: dict[str, float] = Field(
        ..., description="the full parameter set (defaults and overrides), SI units"
    )
    meta: Meta


class RobotList(BaseModel):
    """The stored profiles (``default`` is built in and not listed)."""

    robots: list[RobotSummary] = Field(..., description="latest revision of each name, by name")
    meta: Meta
