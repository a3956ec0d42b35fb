"""Request and response models of ``POST /v1/cycle-time/minimum`` (units and bounds in Field)."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from .libdefaults import signature_defaults
from .schemas import SCHEDULE_DEFAULTS, Trajectory, Units, Vec6

__all__ = ["CycleTimeMethod", "MinimumCycleTimeRequest", "MinimumCycleTimeResponse"]

#: Defaults of :func:`pmc_core.topp.cycle_time.minimum_cycle_time` (the API takes them over).
#: Read from the source: importing pmc_core.topp.cycle_time loads casadi.
CYCLE_TIME_DEFAULTS: dict[str, Any] = signature_defaults(
    "pmc_core.topp.cycle_time", "minimum_cycle_time"
)
#: Largest compute budget of the optimal solve a request may ask for (s).
MAX_TIME_LIMIT = 30.0


def _broadcast(value: object) -> object:
    """One number stands for the same limit on the four motors."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [value] * 4
    return value


#: Four positive limits; one number is accepted for all four. The length bound sits on the
#: list (on the union, an explicit null raised TypeError inside pydantic: a 500).
MotorLimits = Annotated[
    Annotated[list[Annotated[float, Field(gt=0.0)]], Field(min_length=4, max_length=4)] | None,
    BeforeValidator(_broadcast),
]


class MinimumCycleTimeRequest(BaseModel):
    """Body of ``POST /v1/cycle-time/minimum``: a path, the robot and the motor limits."""

    model_config = ConfigDict(extra="forbid", strict=True)  # as the spec: no bool as 0

    trajectory: Trajectory = Field(
        ..., description="the pose path; its timing is the shape the unscheduled method scales"
    )
    robot: dict[str, float] = Field(
        default_factory=dict,
        description="overrides of the default robot parameters, by the model card's names, "
        "SI units (see GET /v1/robots/default)",
    )
    payload: float | None = Field(None, ge=0.0, description="payload at C (kg)")
    wrench: Vec6 | None = Field(
        None, description="constant external wrench [n_x, n_y, n_z, f_x, f_y, f_z] (N*m, N)"
    )
    units: Units = Field(default_factory=Units)
    cos_beta_max: float = Field(
        SCHEDULE_DEFAULTS["cos_beta_max"], gt=0.0, lt=1.0, description="singularity margin"
    )
    torque_limit: MotorLimits = Field(
        None, description="motor torque limit (N*m), one for all or one per motor; default "
        "robot.tau_max (10 N*m)",
    )  # fmt: skip
    velocity_limit: MotorLimits = Field(
        None, description="motor speed limit in rad/s (SI, whatever units.angle), one for all "
        "or one per motor; default robot.omega_max (628 rad/s)",
    )  # fmt: skip
    max_jerk_ratio: float | None = Field(
        CYCLE_TIME_DEFAULTS["max_jerk_ratio"], gt=0.0,
        description="ct_optimal only: peak motor jerk at most this times the unscheduled "
        "trajectory's at the same cycle time",
    )  # fmt: skip
    knots: int = Field(
        CYCLE_TIME_DEFAULTS["knots"], ge=4, le=400,
        description="spline coefficients of the optimal C_t",
    )  # fmt: skip
    time_limit: float = Field(
        CYCLE_TIME_DEFAULTS["time_limit"], gt=0.0, le=MAX_TIME_LIMIT,
        description="compute budget of the optimal solve (s)",
    )  # fmt: skip
    toppra: bool = Field(
        CYCLE_TIME_DEFAULTS["toppra"], description="include TOPP-RA's time-optimal duration"
    )


class CycleTimeMethod(BaseModel):
    """The minimum cycle time of one method."""

    status: str = Field(..., description="ok, infeasible, not_converged or failed")
    message: str
    cycle_time: float | None = Field(None, description="shortest cycle time found (s)")
    frequency: float | None = Field(None, description="1 / cycle_time (Hz)")
    peak_torque: list[float] | None = Field(None, description="per motor at that time (N*m)")
    peak_speed: list[float] | None = Field(
        None, description="per motor at that time (units.angle per s)"
    )
    binding: str | None = Field(None, description="the limit reached: torque, speed or both")
    within_limits: bool | None = None
    compute_ms: float


class MinimumCycleTimeResponse(BaseModel):
    """Answer of ``POST /v1/cycle-time/minimum``."""

    methods: dict[str, CycleTimeMethod] = Field(
        ..., description="unscheduled, ct_auto, ct_optimal, toppra_time_optimal"
    )
    torque_limit: list[float] = Field(..., description="N*m, per motor")
    velocity_limit: list[float] = Field(..., description="rad/s, per motor")
    compute_ms: float
    units: Units
