"""Request and response models of the service, with units and bounds in ``Field(...)``.

Defaults are read from the library's own signatures (:func:`pmc_core.schedule`,
:func:`pmc_core.adept_cycle`, :class:`pmc_core.PoseTrajectory`), so the API and the library
cannot disagree on them; ``tests/api/test_defaults.py`` checks it.
"""

from __future__ import annotations

import inspect
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from pmc_core import PoseTrajectory, adept_cycle, schedule
from pmc_core.defaults import MIN_SAMPLES

__all__ = [
    "ADEPT_DEFAULTS",
    "SCHEDULE_DEFAULTS",
    "AdeptResponse",
    "CriticalPoint",
    "ErrorBody",
    "Health",
    "Joints",
    "Limits",
    "Peaks",
    "RobotParameters",
    "SCHEDULE_EXAMPLES",
    "ScheduleRequest",
    "ScheduleResponse",
    "ScheduleSummary",
    "Trajectory",
    "Units",
]


def _defaults(func: Any) -> dict[str, Any]:
    return {
        name: p.default
        for name, p in inspect.signature(func).parameters.items()
        if p.default is not inspect.Parameter.empty
    }


#: Library defaults the API takes over (``schedule`` and ``PoseTrajectory``).
SCHEDULE_DEFAULTS: dict[str, Any] = {**_defaults(PoseTrajectory.__init__), **_defaults(schedule)}
#: Defaults of :func:`pmc_core.adept_cycle`.
ADEPT_DEFAULTS: dict[str, Any] = _defaults(adept_cycle)

LengthUnit = Literal["m", "mm"]
AngleUnit = Literal["rad", "deg"]
Basis = Literal["torque", "acceleration"]
Vec4 = Annotated[list[float], Field(min_length=4, max_length=4)]
Vec6 = Annotated[list[float], Field(min_length=6, max_length=6)]


class _Model(BaseModel):
    # strict: the spec says number / boolean, so `false` is no 0.0 and `0` no False
    model_config = ConfigDict(extra="forbid", strict=True)


class Units(_Model):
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


class Trajectory(_Model):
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


class CriticalPoint(_Model):
    """One bump of the time-step scaling function C_t (eq. 1-2, paper Table 1)."""

    t: float = Field(..., ge=0.0, le=1.0, description="critical time t_i as a fraction of T")
    A: float = Field(..., gt=-1.0, description="amplitude A_i (> -1: C_t stays positive)")
    B: float = Field(..., gt=0.0, description="width B_i as a fraction of T")


class ScheduleRequest(_Model):
    """Body of ``POST /v1/schedule``: a trajectory and the scheduling options."""

    trajectory: Trajectory
    cycle_time: float | None = Field(
        SCHEDULE_DEFAULTS["cycle_time"],
        gt=0.0,
        description="cycle time T (s); default: last minus first time. A different T first "
        "re-times the trajectory uniformly",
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
    basis: Basis = Field(SCHEDULE_DEFAULTS["basis"], description="signal the automatic rule lowers")
    robot: dict[str, float] = Field(
        default_factory=dict,
        description="overrides of the default robot parameters, by the model card's names, "
        "SI units (see GET /v1/robots/default)",
        examples=[{"tau_max": 8.0}],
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


#: Bodies of ``POST /v1/schedule`` for the docs' "Try it out" (each one a 200; a test posts them).
SCHEDULE_EXAMPLES: dict[str, dict[str, Any]] = {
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


class ScheduleSummary(BaseModel):
    """What a PLC needs: ``include=summary``."""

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
    joints: Joints = Field(..., description="scheduled motor profiles")
    torque: list[Vec4] | None = Field(
        None, description="scheduled motor torques (N*m); only with basis 'torque'"
    )
    torque_original: list[Vec4] | None = Field(
        None, description="motor torques before scheduling (N*m); only with basis 'torque'"
    )
    rms: Rms


class AdeptResponse(BaseModel):
    """The reference Adept cycle, usable as is as a ``/v1/schedule`` body."""

    trajectory: Trajectory
    units: Units


class RobotParameter(BaseModel):
    value: float = Field(..., description="default value, in `unit`")
    unit: str = Field(..., description="SI unit", examples=["kg"])
    description: str = Field(..., description="what the parameter is (model card)")


class RobotParameters(BaseModel):
    name: str = Field(..., examples=["default"], description="name of the parameter set")
    parameters: dict[str, RobotParameter] = Field(
        ..., description="by the model card's names; overridable under `robot` in a body"
    )


class Health(BaseModel):
    status: str = Field(..., description="ok | ready | not_ready", examples=["ok"])
    checks: dict[str, str] = Field(
        default_factory=dict, description="readiness: warm-up result per basis ('ok' or why not)"
    )


class ErrorBody(BaseModel):
    """The one error body of the service."""

    code: str = Field(..., description="machine-readable error code", examples=["unreachable_pose"])
    message: str = Field(..., description="human-readable message")
    detail: dict[str, Any] = Field(
        default_factory=dict,
        description="field (request path, e.g. trajectory.poses), index (first offending "
        "sample), limb (1 or 2), reason, and other specifics",
    )
