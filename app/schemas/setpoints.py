"""Models of the fixed-period setpoints of ``POST /v1/schedule``: the body's ``output`` (which
ticks, which fields, which page) and ``axis_limits`` (per-motor drive limits), and the
answer's ``setpoints`` page and ``axis_limits`` check.

Field names, defaults and bounds are the library's (:mod:`pmc_core.io.setpoints`,
:func:`pmc_core.resample`, :func:`pmc_core.check_axis_limits`);
``tests/api/test_setpoints_api.py`` checks that they agree.
"""

from __future__ import annotations

from typing import Literal, cast

from pydantic import BaseModel, Field, ValidationInfo, field_validator
from pydantic_core import PydanticCustomError

from pmc_core.io.setpoints import DEFAULT_SETPOINT_FIELDS, MAX_DECIMALS

from .common import MotorLimits, RequestModel, Vec4

__all__ = [
    "AxisCheck",
    "AxisExceedance",
    "AxisLimits",
    "AxisLimitsCheck",
    "AxisLimitsReport",
    "MAX_PAGE",
    "Output",
    "SetpointField",
    "SetpointsPage",
]

#: Largest ``offset`` and ``limit``: a PLC's DINT (the answer echoes ``offset``; beyond 64
#: bits it could not even be encoded).
MAX_PAGE = 2**31 - 1

#: A field of a setpoint page or a cam table (:data:`pmc_core.io.setpoints.SETPOINT_FIELDS`).
SetpointField = Literal["poses", "psi", "psi_dot", "psi_ddot", "torque"]


class Output(RequestModel):
    """Fixed-period motor setpoints of the scheduled motion (a PLC cam table): the ticks
    ``t_0 + j * period``, both ends included, and which page of them to answer."""

    period: float | None = Field(
        None,
        gt=0.0,
        allow_inf_nan=False,
        description="tick spacing (s); it must divide the cycle time (relative 1e-9), else "
        "422 naming output.period and the two nearest periods that do. Exactly one of "
        "period and samples",
        examples=[0.004],
    )
    samples: int | None = Field(
        None,
        ge=2,
        validate_default=True,
        description="number of ticks M >= 2 instead of a period: period = T / (M - 1)",
    )
    fields: list[SetpointField] = Field(
        default_factory=lambda: cast(list[SetpointField], list(DEFAULT_SETPOINT_FIELDS)),
        min_length=1,
        description="what each tick carries, (M, 4) each: poses [xc, yc, zc, phi], psi "
        "(motor angles 1L, 1R, 2L, 2R), psi_dot, psi_ddot (their rates), torque (N*m, the "
        "11-body model with the request's payload and wrench)",
    )
    decimals: int | None = Field(
        None,
        ge=0,
        le=MAX_DECIMALS,
        description="round the times and every number of the fields to this many decimals "
        "(period is not rounded); default: full precision",
    )
    offset: int = Field(
        0, ge=0, le=MAX_PAGE, description="first tick of the page (0-based); past the end: "
        "an empty page",
    )  # fmt: skip
    limit: int | None = Field(
        None,
        ge=1,
        le=MAX_PAGE,
        description="ticks in the page; default: to the end. Pages are stateless: the same "
        "request with another offset recomputes and answers the next page, identical to the "
        "same slice of the whole",
    )

    @field_validator("samples")
    @classmethod
    def _period_or_samples(cls, value: int | None, info: ValidationInfo) -> int | None:
        period = info.data.get("period")
        if value is not None and period is not None:
            raise PydanticCustomError(
                "period_or_samples", "give output.period or output.samples, not both"
            )
        if value is None and period is None and "period" in info.data:
            raise PydanticCustomError("missing", "give output.period (s) or output.samples (ticks)")
        return value


class AxisLimits(RequestModel):
    """Per-motor drive limits, each one number for all four motors or four (1L, 1R, 2L, 2R):
    velocity, acceleration and jerk in the request's angle unit per s, s^2 and s^3 (motor
    units), torque in N*m."""

    velocity: MotorLimits = Field(
        None, description="|psi_dot| limit (angle unit/s); default robot omega_max"
    )
    acceleration: MotorLimits = Field(
        None, description="|psi_ddot| limit (angle unit/s^2); default: not checked"
    )
    jerk: MotorLimits = Field(
        None, description="|psi_dddot| limit (angle unit/s^3); default: not checked"
    )
    torque: MotorLimits = Field(None, description="|torque| limit (N*m); default robot tau_max")


class SetpointsPage(BaseModel):
    """A page of fixed-period setpoints in the request's units (times s, torque N*m)."""

    period: float = Field(..., description="tick spacing (s), not rounded")
    total: int = Field(..., description="ticks of the whole motion")
    offset: int = Field(..., description="index of the page's first tick")
    times: list[float] = Field(..., description="the page's ticks (s)")
    poses: list[Vec4] | None = Field(
        None, description="interpolated poses [xc, yc, zc, phi] (request units)"
    )
    psi: list[Vec4] | None = Field(
        None, description="motor angles [1L, 1R, 2L, 2R] (angle unit): the exact IK of poses"
    )
    psi_dot: list[Vec4] | None = Field(None, description="motor speeds (angle unit/s)")
    psi_ddot: list[Vec4] | None = Field(None, description="motor accelerations (angle unit/s^2)")
    torque: list[Vec4] | None = Field(None, description="motor torques (N*m)")


class AxisExceedance(BaseModel):
    """The first tick (or sample) over a limit."""

    time: float = Field(..., description="its time (s)")
    motor: Literal["1L", "1R", "2L", "2R"] = Field(
        ..., description="the motor (the first in this order when several exceed at once)"
    )


class AxisCheck(BaseModel):
    """One quantity on the four motors."""

    peak: Vec4 = Field(..., description="max |value| per motor")
    limit: Vec4 | None = Field(..., description="the limit per motor; null: not checked")
    ok: bool = Field(..., description="every motor within its limit")
    first_exceedance: AxisExceedance | None = Field(..., description="null when ok")


class AxisLimitsReport(BaseModel):
    """The per-axis check of one motion (units as the request's ``axis_limits``)."""

    velocity: AxisCheck
    acceleration: AxisCheck
    jerk: AxisCheck
    torque: AxisCheck


class AxisLimitsCheck(BaseModel):
    """``axis_limits`` of the answer: on the setpoints of ``output`` when it is given (the
    original motion resampled at the same ticks), else on the samples."""

    original: AxisLimitsReport = Field(..., description="the unscheduled motion")
    scheduled: AxisLimitsReport = Field(..., description="the scheduled motion")
