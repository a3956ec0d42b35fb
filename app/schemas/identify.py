"""Models of ``POST /v1/robots/{name}/identify`` (a motor log in, the identified robot out)
and of ``GET /v1/trajectories/excitation`` (the motion to log)."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, Field

from pmc_core.identification.estimate import DEFAULT_CUTOFF_HZ, MIN_LOG_SAMPLES
from pmc_core.io.csv import parse_log_csv

from .common import AngleUnit, Meta, RequestModel, Trajectory, Units, Vec4
from .identify_example import EXAMPLE_LOG_CSV

__all__ = [
    "EXAMPLE_LOG",
    "IDENTIFY_EXAMPLES",
    "BaseEstimate",
    "ExcitationResponse",
    "IdentifyRequest",
    "IdentifyResponse",
    "LogUnits",
    "MotorLog",
    "StoredRevision",
]


def _example_log() -> dict[str, Any]:
    times, psi, torque = parse_log_csv(EXAMPLE_LOG_CSV, source="example")
    return {"times": times.tolist(), "motors": psi.tolist(), "torques": torque.tolist()}


#: The example log (a 2 s excitation motion at 5 ms with the default robot's torques).
EXAMPLE_LOG: dict[str, Any] = _example_log()


class LogUnits(RequestModel):
    """Unit of the log's motor angles (torques are always N*m, times s)."""

    angle: AngleUnit = Field("rad", description="unit of the motor angles psi1..psi4")


class MotorLog(RequestModel):
    """A motion logged at a fixed period: motor angles and measured motor torques."""

    # minItems for clients; the check and its message (field, count) are the library's
    times: list[float] = Field(
        ...,
        description=f"sample times (s) at a fixed period, N >= {MIN_LOG_SAMPLES}",
        json_schema_extra={"minItems": MIN_LOG_SAMPLES},
    )
    motors: list[Vec4] = Field(
        ...,
        description="N motor angles [psi1, psi2, psi3, psi4] (order 1L, 1R, 2L, 2R) in "
        "units.angle (default rad)",
        json_schema_extra={"minItems": MIN_LOG_SAMPLES},
    )
    torques: list[Vec4] = Field(
        ...,
        description="N measured motor torques [tau1, tau2, tau3, tau4] (N*m)",
        json_schema_extra={"minItems": MIN_LOG_SAMPLES},
    )


class IdentifyRequest(RequestModel):
    """Body of ``POST /v1/robots/{name}/identify``: the log, and whether to store the result."""

    log: MotorLog
    cutoff_hz: float | None = Field(
        None,
        description=f"low-pass cutoff (Hz) of the angles and torques; default {DEFAULT_CUTOFF_HZ:g}"
        " Hz or a fifth of the sampling rate when lower; below half the sampling rate",
    )
    store: bool = Field(
        False,
        description="store the identified parameters as the profile's next revision (201, "
        "ETag and Location of the new revision); 'default' is read-only (409)",
    )
    units: LogUnits = Field(default_factory=LogUnits)


#: Bodies for the docs' "Try it out" (a test posts each; with `default` as the name: 200).
IDENTIFY_EXAMPLES: dict[str, dict[str, Any]] = {
    "excitation": {
        "summary": "2 s excitation log, default robot, not stored",
        "description": "401 samples at 5 ms of the excitation motion with the default "
        "robot's torques; the default prior; nothing stored",
        "value": {"log": EXAMPLE_LOG, "store": False},
    },
}


class BaseEstimate(BaseModel):
    value: float = Field(..., description="estimate, in `unit`")
    std_error: float | None = Field(..., description="standard error, in `unit`")
    unit: str = Field(..., examples=["kg"])


class StoredRevision(BaseModel):
    """The revision ``store: true`` created."""

    name: str = Field(..., examples=["cell-7"])
    revision: int = Field(..., ge=1)
    sha256: str = Field(..., description="SHA-256 (hex) of the stored full parameter set")
    description: str
    created_at: datetime


class IdentifyResponse(BaseModel):
    """The identified base parameters and robot (``pmc identify``'s ``identification``)."""

    status: str = Field(..., description="ok | not_physical", examples=["ok"])
    message: str
    base: dict[str, BaseEstimate] = Field(
        ..., description="the base parameters the log determines (docs/model.md section 3.5)"
    )
    condition_number: float | None = Field(
        ..., description="of the scaled weighted regressor; null when infinite"
    )
    residual_rms: Vec4 = Field(..., description="filtered measured minus fitted torque (N*m)")
    weights: Vec4 = Field(..., description="least-squares weight per motor (1/(N*m))")
    unidentifiable: dict[str, str] = Field(
        ..., description="what the log cannot tell apart, and why (the prior's value is kept)"
    )
    parameters: dict[str, float] = Field(
        ..., description="the full identified parameter set (SI), ready for a profile"
    )
    cutoff_hz: float
    period: float = Field(..., description="the log's sampling period (s)")
    samples: int = Field(..., description="samples in the fit")
    stored: StoredRevision | None = Field(
        ..., description="the revision stored with store: true, else null"
    )
    meta: Meta = Field(..., description="meta.robot: the prior (the profile's latest revision)")


class ExcitationResponse(BaseModel):
    """The excitation motion, usable as is as a ``POST /v1/schedule`` body."""

    trajectory: Trajectory
    units: Units
    meta: Meta
