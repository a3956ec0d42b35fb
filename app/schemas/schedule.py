"""Models of ``POST /v1/schedule`` (and of its plot twin's body).

Defaults are read from the library's own signatures (:func:`pmc_core.schedule` and
:class:`pmc_core.PoseTrajectory`), so the API and the library cannot disagree on them.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field, ValidationInfo, field_validator

from pmc_core import PoseTrajectory, schedule
from pmc_core.defaults import MAX_ITERATIONS_LIMIT

from .common import (
    EXAMPLE_TRAJECTORY,
    ROBOT_DESCRIPTION,
    Basis,
    BodyMeta,
    CriticalPoint,
    Meta,
    RequestModel,
    RobotSpec,
    Trajectory,
    TrajectoryInput,
    Units,
    Vec4,
    Vec6,
    signature_defaults,
)
from .motion import EXAMPLE_PICK_PLACE, Motion, cycle_time_of_motion, exactly_one_input
from .setpoints import AxisLimits, AxisLimitsCheck, Output, SetpointsPage

__all__ = [
    "SCHEDULE_DEFAULTS",
    "SCHEDULE_EXAMPLES",
    "Joints",
    "LimitCheck",
    "Limits",
    "PeakStats",
    "Peaks",
    "Rms",
    "RmsStats",
    "ScheduleOptions",
    "ScheduleRequest",
    "ScheduleResponse",
    "ScheduleSetpoints",
    "ScheduleSummary",
    "ScheduleSummaryFields",
]

#: Library defaults the API takes over (``schedule`` and ``PoseTrajectory``).
SCHEDULE_DEFAULTS: dict[str, Any] = {
    **signature_defaults(PoseTrajectory.__init__),
    **signature_defaults(schedule),
}


class ScheduleOptions(RequestModel):
    """A trajectory and the scheduling options (``POST /v1/compare/toppra`` adds its own)."""

    motion: Motion | None = Field(
        None,
        description="a motion described by its points (a pick-and-place gate or waypoints) in "
        "the request's units, built by the service over cycle_time (pmc_core.motions); its "
        "fields are the library's arguments, with its defaults. Exactly one of motion and "
        "trajectory",
    )
    trajectory: TrajectoryInput | None = Field(
        None,
        validate_default=True,
        description="instead of motion: a sampled trajectory (times and poses, or motor angles)",
    )
    cycle_time: float | None = Field(
        SCHEDULE_DEFAULTS["cycle_time"],
        gt=0.0,
        validate_default=True,
        description="cycle time T (s); default: last minus first time. A different T first "
        "re-times the trajectory uniformly. Required with a motion",
        examples=[1.0],
    )
    critical_points: Literal["auto", "optimal"] | list[CriticalPoint] = Field(
        SCHEDULE_DEFAULTS["critical_points"],
        description="'auto' (peak/RMS rule on the basis signal), 'optimal' (the C_t that "
        "minimises the basis peak, pmc_core.optimal_schedule) or explicit points",
    )
    max_jerk_ratio: float | None = Field(
        SCHEDULE_DEFAULTS["max_jerk_ratio"],
        gt=0.0,
        description="'optimal' only: cap on the peak motor jerk relative to the unscheduled "
        "trajectory's",
    )
    max_iterations: int = Field(
        SCHEDULE_DEFAULTS["max_iterations"],
        ge=1,
        le=MAX_ITERATIONS_LIMIT,
        description="'optimal' only: iteration budget of the solve (Newton steps of its "
        "interior point), default "
        f"{SCHEDULE_DEFAULTS['max_iterations']}, 1-{MAX_ITERATIONS_LIMIT}; when it runs out "
        "the status is 'improved' or 'not_improved'. The solve never stops on the wall clock, "
        "so the same request gives the same numbers on an idle and on a loaded server",
    )
    basis: Basis = Field(SCHEDULE_DEFAULTS["basis"], description="signal the automatic rule lowers")
    robot: RobotSpec = Field(
        default_factory=dict,
        description=ROBOT_DESCRIPTION,
        examples=[{"tau_max": 8.0}, "cell-7", "cell-7@3"],
    )
    payload: float | None = Field(
        None, ge=0.0, description="payload at C (kg); overrides robot.payload (default 0)"
    )
    wrench: Vec6 | list[Vec6] | None = Field(
        SCHEDULE_DEFAULTS["wrench"],
        description="external wrench [n_x, n_y, n_z, f_x, f_y, f_z] (N*m, N) on the "
        "peppermill at C, world frame: one constant wrench or one per sample",
    )
    units: Units = Field(default_factory=Units)
    meta: BodyMeta = None
    gain: float | None = Field(
        SCHEDULE_DEFAULTS["gain"],
        ge=0.0,
        description="gain of the automatic rule; default: the library's gain for the basis "
        "(pmc_core.scheduling.AUTO_GAIN_TORQUE for torque, AUTO_GAIN for acceleration)",
    )
    cos_beta_max: float = Field(
        SCHEDULE_DEFAULTS["cos_beta_max"],
        gt=0.0,
        lt=1.0,
        description="singularity margin: poses with |cos beta_i| above it are rejected",
    )
    forearm_sin_min: float = Field(
        SCHEDULE_DEFAULTS["forearm_sin_min"],
        gt=0.0,
        lt=1.0,
        description="parallel-singularity margin: poses whose forearm is within it of "
        "horizontal (-D_h,i / l below it) are rejected (reason 'forearm_horizontal')",
    )

    @field_validator("trajectory")
    @classmethod
    def _one_input(cls, value: Any, info: ValidationInfo) -> Any:
        exactly_one_input(info, value, ("motion",))
        return value

    @field_validator("cycle_time")
    @classmethod
    def _cycle_time(cls, value: float | None, info: ValidationInfo) -> float | None:
        return cycle_time_of_motion(info, value)


class ScheduleRequest(ScheduleOptions):
    """Body of ``POST /v1/schedule``: a trajectory, the scheduling options and, for a PLC,
    the fixed-period setpoints (``output``) and the drives' per-axis limits."""

    output: Output | None = Field(
        None,
        description="fixed-period motor setpoints of the scheduled motion: the answer's "
        "'setpoints' (a page of them), or the cam table with Accept: text/csv",
    )
    axis_limits: AxisLimits | None = Field(
        None,
        description="per-motor velocity, acceleration, jerk and torque limits of the drives: "
        "the answer's 'axis_limits' checks the original and the scheduled motion against "
        "them ({} checks the defaults: velocity robot omega_max, torque robot tau_max)",
    )


#: :data:`EXAMPLE_TRAJECTORY` as a motor-axis log: its motor angles (rad, 6 decimals).
EXAMPLE_MOTORS: dict[str, Any] = {
    "times": EXAMPLE_TRAJECTORY["times"],
    "motors": [
        [23.130502, -23.993388, 247.917938, 134.150814],
        [25.461068, -23.884871, 245.594822, 134.049748],
        [36.300303, -30.136213, 234.680304, 140.225808],
        [50.302602, -44.151894, 220.636482, 154.199966],
        [56.438963, -55.106111, 214.382609, 165.036671],
        [56.31186, -57.455264, 214.505242, 167.381352],
        [56.438963, -55.106111, 214.382609, 165.036671],
        [50.302602, -44.151894, 220.636482, 154.199966],
        [36.300303, -30.136213, 234.680304, 140.225808],
        [25.461068, -23.884871, 245.594822, 134.049748],
        [23.130502, -23.993388, 247.917938, 134.150814],
    ],
}

#: Bodies of ``POST /v1/schedule`` for the docs' "Try it out" (each one a 200; a test posts them).
SCHEDULE_EXAMPLES: dict[str, dict[str, Any]] = {
    "pick_place": {
        "summary": "A pick-and-place by its points: the paper's Adept cycle",
        "description": "25 mm up, 300 mm across with a 180 degree turn, 25 mm down and back, "
        "built by the service (a motion, not samples: a few hundred bytes), mm and degrees",
        "value": EXAMPLE_PICK_PLACE,
    },
    "adept": {
        "summary": "Adept cycle, library defaults",
        "description": "N = 11 samples of the reference cycle; automatic critical points on "
        "the motor torques",
        "value": {"trajectory": EXAMPLE_TRAJECTORY},
    },
    "options": {
        "summary": "Explicit critical points, payload, tighter torque limit",
        "description": "Table 1's points (t and B as fractions of T), 0.5 kg payload, "
        "tau_max 8 N*m, the cycle stretched to 1.2 s",
        "value": {
            "trajectory": EXAMPLE_TRAJECTORY,
            "cycle_time": 1.2,
            "critical_points": [
                {"t": 0.15, "A": 0.5, "B": 0.15},
                {"t": 0.31, "A": 0.3, "B": 0.12},
                {"t": 0.69, "A": 0.3, "B": 0.12},
                {"t": 0.85, "A": 0.5, "B": 0.15},
            ],
            "basis": "torque",
            "robot": {"tau_max": 8.0},
            "payload": 0.5,
            "units": {"length": "m", "angle": "rad"},
        },
    },
    "plc": {
        "summary": "PLC setpoints: 4 ms ticks of the motor angles, axis limits",
        "description": "include=setpoints for no dense arrays, Accept: text/csv for the cam "
        "table; the first 50 ticks of 251, 6 decimals, acceleration limit 2000 rad/s^2 per "
        "motor",
        "value": {
            "trajectory": EXAMPLE_TRAJECTORY,
            "output": {"period": 0.004, "fields": ["psi", "psi_dot"], "decimals": 6, "limit": 50},
            "axis_limits": {"acceleration": 2000.0, "torque": [8.0, 8.0, 9.0, 9.0]},
        },
    },
    "motors": {
        "summary": "A motor-axis log instead of poses",
        "description": "the same cycle as motor angles psi_1L, psi_1R, psi_2L, psi_2R (rad): "
        "the poses are their forward kinematics",
        "value": {"trajectory": EXAMPLE_MOTORS},
    },
}


class PeakStats(BaseModel):
    original: Vec4 = Field(..., description="peak |value| per motor before scheduling")
    scheduled: Vec4 = Field(..., description="peak |value| per motor after scheduling")
    reduction: float = Field(..., description="fraction by which the largest peak dropped")


class Peaks(BaseModel):
    acceleration: PeakStats = Field(..., description="motor accelerations (angle unit/s^2)")
    torque: PeakStats | None = Field(
        None, description="motor torques (N*m); only with basis 'torque'"
    )


class RmsStats(BaseModel):
    original: Vec4 = Field(..., description="RMS value per motor before scheduling")
    scheduled: Vec4 = Field(..., description="RMS value per motor after scheduling")


class Rms(BaseModel):
    acceleration: RmsStats = Field(..., description="motor accelerations (angle unit/s^2)")
    torque: RmsStats | None = Field(
        None, description="motor torques (N*m); only with basis 'torque'"
    )


class LimitCheck(BaseModel):
    ok: bool = Field(..., description="every limit kept")
    peak_speed: float = Field(..., description="largest motor speed (angle unit/s)")
    speed_ok: bool = Field(..., description="peak_speed <= omega_max")
    speed_exceedance: float = Field(..., description="peak_speed / omega_max - 1, at least 0")
    peak_torque: float | None = Field(None, description="largest motor torque (N*m)")
    torque_ok: bool | None = Field(None, description="peak_torque <= tau_max")
    torque_exceedance: float | None = Field(None, description="peak / tau_max - 1, >= 0")


class Limits(BaseModel):
    tau_max: float = Field(..., description="motor torque limit (N*m)")
    omega_max: float = Field(..., description="motor speed limit (angle unit/s)")
    original: LimitCheck
    scheduled: LimitCheck


class ScheduleSummaryFields(BaseModel):
    """A schedule's summary: what a PLC needs to judge it (a stored schedule's ``summary``)."""

    cycle_time: float = Field(..., description="T (s), kept by the scheduled grid")
    basis: Basis = Field(..., description="signal the critical points were chosen on")
    critical_points: list[CriticalPoint] = Field(
        ..., description="the points applied (t and B as fractions of T); empty for 'optimal'"
    )
    peaks: Peaks
    limits: Limits
    status: str = Field(..., description="the library's status of the schedule")
    message: str = Field(..., description="human-readable status")
    units: Units
    optimizer: dict[str, Any] | None = Field(
        None, description="'optimal' only: the optimiser's report (pmc_core.optimal_schedule)"
    )
    axis_limits: AxisLimitsCheck | None = Field(
        None, description="only when the body gives axis_limits: the per-axis check"
    )


class ScheduleSummary(ScheduleSummaryFields):
    """What a PLC needs: ``include=summary``."""

    meta: Meta


class ScheduleSetpoints(ScheduleSummary):
    """What a PLC executes: ``include=setpoints`` (needs ``output``), the summary and a page
    of fixed-period setpoints, no dense arrays; ``meta`` as on every answer."""

    setpoints: SetpointsPage


class Joints(BaseModel):
    psi: list[Vec4] = Field(..., description="motor angles [1L, 1R, 2L, 2R] (angle unit)")
    psi_dot: list[Vec4] = Field(..., description="motor speeds (angle unit/s)")
    psi_ddot: list[Vec4] = Field(..., description="motor accelerations (angle unit/s^2)")


class ScheduleResponse(ScheduleSummary):
    """The full answer (``include=full``, the default)."""

    times: list[float] = Field(..., description="scheduled time grid (s), N samples")
    ct: list[float] = Field(..., description="per-step factor dt'_k / dt_k, N - 1 values")
    trajectory: Trajectory = Field(
        ..., description="the scheduled trajectory: the same poses (request units) on `times`"
    )
    joints: Joints = Field(..., description="scheduled motor profiles, on times")
    times_original: list[float] = Field(
        ..., description="the unscheduled grid (s): the same poses before scheduling, N samples"
    )
    joints_original: Joints = Field(
        ..., description="motor profiles before scheduling, on times_original"
    )
    torque: list[Vec4] | None = Field(
        None, description="scheduled motor torques (N*m); only with basis 'torque'"
    )
    torque_original: list[Vec4] | None = Field(
        None, description="motor torques before scheduling (N*m); only with basis 'torque'"
    )
    rms: Rms
    setpoints: SetpointsPage | None = Field(
        None, description="only when the body gives output: the page of setpoints"
    )
