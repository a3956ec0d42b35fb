"""Request and response models of ``POST /v1/cycle-time/minimum`` (units and bounds in Field).

Defaults are those of :func:`pmc_core.topp.cycle_time.minimum_cycle_time`, named in
:mod:`pmc_core.defaults` (importing the function itself loads casadi).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, Field, ValidationInfo, field_validator

from pmc_core.defaults import (
    COS_BETA_MAX,
    CYCLE_TIME_MAX_ITERATIONS,
    DEFAULT_KNOTS,
    FOREARM_SIN_MIN,
    MAX_ITERATIONS_LIMIT,
)

from .common import (
    EXAMPLE_TRAJECTORY,
    ROBOT_DESCRIPTION,
    BodyMeta,
    Meta,
    MotorLimits,
    RequestModel,
    RobotSpec,
    TrajectoryInput,
    Units,
    Vec6,
)
from .motion import Motion, exactly_one_input

__all__ = [
    "CYCLE_TIME_EXAMPLES",
    "CycleTimeMethod",
    "MinimumCycleTimeRequest",
    "MinimumCycleTimeResponse",
]


#: Bodies of ``POST /v1/cycle-time/minimum`` for the docs' "Try it out" (each a 200).
CYCLE_TIME_EXAMPLES: dict[str, dict[str, Any]] = {
    "adept": {
        "summary": "Adept cycle path, the robot's limits",
        "value": {"trajectory": EXAMPLE_TRAJECTORY},
    },
    "limits": {
        "summary": "Tighter torque limit, 0.5 kg payload, no TOPP-RA",
        "value": {
            "trajectory": EXAMPLE_TRAJECTORY,
            "torque_limit": 6.0,
            "payload": 0.5,
            "toppra": False,
        },
    },
}


class MinimumCycleTimeRequest(RequestModel):
    """Body of ``POST /v1/cycle-time/minimum``: a path, the robot and the motor limits."""

    motion: Motion | None = Field(
        None,
        description="a motion described by its points (no cycle_time: the answer is the "
        "shortest cycle time of that path and law under the motor limits). Exactly one of "
        "motion and trajectory",
    )
    trajectory: TrajectoryInput | None = Field(
        None,
        validate_default=True,
        description="instead of motion: the sampled pose path; its timing is the shape the "
        "unscheduled method scales",
    )
    robot: RobotSpec = Field(default_factory=dict, description=ROBOT_DESCRIPTION)
    payload: float | None = Field(None, ge=0.0, description="payload at C (kg)")
    wrench: Vec6 | None = Field(
        None, description="constant external wrench [n_x, n_y, n_z, f_x, f_y, f_z] (N*m, N)"
    )
    units: Units = Field(default_factory=Units)
    meta: BodyMeta = None
    cos_beta_max: float = Field(COS_BETA_MAX, gt=0.0, lt=1.0, description="singularity margin")
    forearm_sin_min: float = Field(
        FOREARM_SIN_MIN,
        gt=0.0,
        lt=1.0,
        description="parallel-singularity margin: forearms within it of horizontal are rejected",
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
        None, gt=0.0,
        description="ct_optimal only: peak motor jerk at most this times the unscheduled "
        "trajectory's at the same cycle time",
    )  # fmt: skip
    knots: int = Field(
        DEFAULT_KNOTS, ge=4, le=400,
        description="spline coefficients of the optimal C_t",
    )  # fmt: skip
    max_iterations: int = Field(
        CYCLE_TIME_MAX_ITERATIONS, ge=1, le=MAX_ITERATIONS_LIMIT,
        description="iteration budget of the optimal C_t solve (IPOPT's max_iter), "
        f"default {CYCLE_TIME_MAX_ITERATIONS}, 1-{MAX_ITERATIONS_LIMIT}; when it runs out "
        "ct_optimal is not_converged. The solve never stops on the wall clock, so the same "
        "request gives the same numbers on an idle and on a loaded server",
    )  # fmt: skip
    toppra: bool = Field(True, description="include TOPP-RA's time-optimal duration")

    @field_validator("trajectory")
    @classmethod
    def _one_input(cls, value: Any, info: ValidationInfo) -> Any:
        exactly_one_input(info, value, ("motion",))
        return value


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


class MinimumCycleTimeResponse(BaseModel):
    """Answer of ``POST /v1/cycle-time/minimum``."""

    methods: dict[str, CycleTimeMethod] = Field(
        ..., description="unscheduled, ct_auto, ct_optimal, toppra_time_optimal"
    )
    torque_limit: list[float] = Field(..., description="N*m, per motor")
    velocity_limit: list[float] = Field(..., description="rad/s, per motor")
    units: Units
    meta: Meta
