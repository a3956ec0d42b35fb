"""Request and response models of ``POST /v1/compare/toppra`` (units and bounds in Field)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field

from pmc_core.defaults import (
    DEFAULT_COMPUTE_LIMIT,
    DEFAULT_DISCRETIZATION,
    DEFAULT_GRIDPOINTS,
    MAX_GRIDPOINTS,
    MIN_SEGMENT_INTERVALS,
)

from .common import EXAMPLE_TRAJECTORY, Meta, MotorLimits, Units
from .schedule import ScheduleOptions

__all__ = [
    "COMPARE_EXAMPLES",
    "MAX_COMPUTE_LIMIT",
    "CompareMethod",
    "CompareToppraRequest",
    "CompareToppraResponse",
]

#: Largest compute budget a request may ask for (s).
MAX_COMPUTE_LIMIT = 60.0


#: Bodies of ``POST /v1/compare/toppra`` (and its plot) for the docs' "Try it out".
COMPARE_EXAMPLES: dict[str, dict[str, Any]] = {
    "adept": {
        "summary": "Adept cycle, library defaults",
        "value": {"trajectory": EXAMPLE_TRAJECTORY},
    },
    "limits": {
        "summary": "Per-motor torque limits, 400 gridpoints",
        "value": {
            "trajectory": EXAMPLE_TRAJECTORY,
            "torque_limit": [8.0, 8.0, 9.0, 9.0],
            "gridpoints": 400,
        },
    },
}


class CompareToppraRequest(ScheduleOptions):
    """Body of ``POST /v1/compare/toppra``: the ``/v1/schedule`` body (without its PLC
    setpoint options ``output`` and ``axis_limits``) plus TOPP-RA options."""

    torque_limit: MotorLimits = Field(
        None,
        description="motor torque limit (N*m), one for all or one per motor; default "
        "robot.tau_max (card section 4: 10 N*m)",
    )
    velocity_limit: MotorLimits = Field(
        None,
        description="motor speed limit in rad/s (SI, like robot.omega_max, whatever "
        "units.angle), one for all or one per motor; default robot.omega_max (628 rad/s)",
    )
    gridpoints: int = Field(
        DEFAULT_GRIDPOINTS,
        ge=2 * MIN_SEGMENT_INTERVALS,
        le=MAX_GRIDPOINTS,
        description="TOPP-RA gridpoints over the whole cycle, shared among the rest-to-rest "
        "segments in proportion to their motor-space path length",
    )
    discretization: Literal["collocation", "interpolation"] = Field(
        DEFAULT_DISCRETIZATION,
        description="toppra's scheme: constraints at the start of each grid "
        "interval (a relaxation: the bound is a lower bound) or at both ends",
    )
    compute_limit: float = Field(
        DEFAULT_COMPUTE_LIMIT,
        gt=0.0,
        le=MAX_COMPUTE_LIMIT,
        description="wall-clock budget (s) of the request, from its arrival to its answer, "
        "whatever the server's load; exceeding it answers 504 (within milliseconds). It never "
        "changes an answered comparison: every method stops on an iteration count "
        "(max_iterations for 'optimal')",
    )


class CompareMethod(BaseModel):
    """One re-timing of the path, measured with the full dynamics (friction included)."""

    status: Literal["ok", "infeasible", "duration_unreachable", "failed"]
    message: str
    duration: float | None = Field(None, description="duration of the re-timed motion (s)")
    peak_torque_dense: list[float] | None = Field(
        None,
        description="peak |motor torque| per motor (N*m), densely on the final "
        "trajectory (TOPP-RA: 8 instants per grid interval; C_t: every sample)",
    )
    peak_torque_grid: list[float] | None = Field(
        None, description="the same at the TOPP-RA gridpoints only (N*m)"
    )
    peak_speed: list[float] | None = Field(
        None, description="peak |motor speed| per motor (units.angle per s)"
    )
    peak_jerk: list[float] | None = Field(
        None,
        description="peak |motor jerk| per motor (units.angle per s^3); for TOPP-RA "
        "(piecewise-constant sdd) a difference quotient at the dense sampling",
    )
    value: float | None = Field(None, description="min_peak_bound: the bound (N*m)")
    optimal_duration: float | None = Field(
        None, description="time-optimal duration under the limits (s), where computed"
    )
    limit_exceedance: float | None = Field(
        None, description="max over motors of dense peak / limit - 1 (> 0: limit exceeded)"
    )
    dense_over_grid: float | None = Field(
        None, description="max dense peak / max grid peak - 1: what the gridpoints miss"
    )
    within_limits: bool | None = None
    critical_points: list[list[float]] | None = Field(
        None, description="C_t entries: the points used, (t/T, A, B/T)"
    )
    segment_durations: list[float] | None = Field(
        None, description="TOPP-RA entries: duration of each rest-to-rest segment (s)"
    )


class CompareToppraResponse(BaseModel):
    """C_t and TOPP-RA on the same path and dynamics, and the bound on peak torque."""

    cycle_time: float
    torque_limit: list[float]
    velocity_limit: list[float] = Field(..., description="rad/s")
    gridpoints: int = Field(..., description="gridpoints used, summed over the segments")
    segments: list[list[int]] = Field(
        ..., description="sample ranges [first, last] of the rest-to-rest segments"
    )
    ct_auto_over_bound: float | None = Field(
        None, description="ct_auto dense peak torque / min_peak_bound"
    )
    friction: str = Field(..., description="how viscous friction is treated")
    discretization: str
    methods: dict[str, CompareMethod] = Field(
        ...,
        description="ct_auto, ct_given (when points are given), toppra_time_optimal, "
        "toppra_fixed_duration, min_peak_bound",
    )
    units: Units
    meta: Meta
