"""Models of ``GET /v1/robots/default``: the default parameter set with units."""

from __future__ import annotations

from pydantic import BaseModel, Field

__all__ = ["RobotParameter", "RobotParameters"]


class RobotParameter(BaseModel):
    value: float = Field(..., description="default value, in `unit`")
    unit: str = Field(..., description="SI unit", examples=["kg"])
    description: str = Field(..., description="what the parameter is (model card)")


class RobotParameters(BaseModel):
    name: str = Field(..., examples=["default"], description="name of the parameter set")
    parameters: dict[str, RobotParameter] = Field(
        ..., description="by the model card's names; overridable under `robot` in a body"
    )
