"""Request and response models of ``POST /v1/simulate`` (closed-loop control, issue 6).

Defaults are those of :func:`pmc_core.control.simulate_closed_loop` (named in
:mod:`pmc_core.defaults`: importing the function itself loads scipy.signal) and of
:func:`pmc_core.adept_cycle`, so the two cannot disagree. Answers are in SI units (m, rad,
N m, m/s for the normalised states); ``units`` applies to the request's ``trajectory`` only.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, Field, ValidationInfo, field_validator
from pydantic_core import PydanticCustomError

from pmc_core.defaults import (
    DEFAULT_CONTROL_RATE,
    DEFAULT_CONTROLLER,
    MIN_SAMPLES,
    OBSERVER_POLE_FACTOR,
    PID_BANDWIDTH_HZ,
    PLANT_SUBSTEPS,
)

from .common import (
    ROBOT_DESCRIPTION,
    BodyMeta,
    Meta,
    RequestModel,
    RobotSpec,
    TrajectoryInput,
    Units,
    Vec4,
)
from .motion import Motion, cycle_time_of_motion, exactly_one_input
from .trajectories import ADEPT_DEFAULTS

__all__ = [
    "SIMULATE_EXAMPLES",
    "AdeptSpec",
    "MismatchSpec",
    "NoiseSpec",
    "SimulateRequest",
    "SimulateResponse",
    "SimulateSeries",
    "SimulateSummary",
]


def _rectangular(rows: list[list[float]]) -> list[list[float]]:
    if rows and any(len(r) != len(rows[0]) for r in rows):
        raise ValueError("every row of a matrix must have the same length")
    return rows


#: A matrix as a list of rows; ragged rows are a 422 here (numpy raised ValueError: a 500).
Matrix = Annotated[list[list[float]], AfterValidator(_rectangular)]
Vec8 = Annotated[list[float], Field(min_length=8, max_length=8)]


class AdeptSpec(RequestModel):
    """The reference Adept test cycle (card section 5) as the desired motion."""

    frequency: float = Field(
        ADEPT_DEFAULTS["frequency"],
        gt=0.0,
        le=20.0,
        description="cycle frequency f (Hz), T = 1/f; also the f of the normalised states",
    )
    samples: int = Field(
        ADEPT_DEFAULTS["samples"],
        ge=MIN_SAMPLES,
        le=100_000,
        description="samples of the generated cycle (interpolated at the controller rate)",
    )


class NoiseSpec(RequestModel):
    """Measurement model of the motor angles."""

    std: float = Field(
        0.0,
        ge=0.0,
        description="standard deviation of Gaussian angle noise (rad)",
    )
    encoder_counts: int | None = Field(
        None,
        ge=1,
        description="encoder counts per motor revolution (quantisation); none by default",
    )
    seed: int = Field(0, ge=0, description="seed of the noise")


class MismatchSpec(RequestModel):
    """What the controller does not know about the plant."""

    payload: float = Field(
        0.0,
        ge=0.0,
        le=100.0,
        description="payload at C (kg) carried by the plant and unknown "
        "to the controller (its M*, tau_d and PID inertias)",
    )


#: Bodies of ``POST /v1/simulate`` for the docs' "Try it out" (each a 200; tests post them
#: through the browser and a generated client).
SIMULATE_EXAMPLES: dict[str, dict[str, Any]] = {
    "lqr": {
        "summary": "LQR on the Adept cycle at 1 Hz",
        "description": "the normalised-variable LQR with observer and feed-forward, 101 samples",
        "value": {"adept": {"frequency": 1.0, "samples": 101}, "controller": "lqr"},
    },
    "pid": {
        "summary": "PID with velocity scheduling and an unknown payload",
        "value": {
            "adept": {"frequency": 1.0, "samples": 101},
            "controller": "pid",
            "velocity_scheduling": True,
            "mismatch": {"payload": 0.5},
        },
    },
}


class SimulateRequest(RequestModel):
    """Body of ``POST /v1/simulate``: the desired motion (``trajectory`` or ``adept``) and
    the controller. LQR defaults: Q = diag(1e6 x4, 1e2 x4) on [sigma_p; sigma_v] ((m/s)^-2),
    R = 1 x4 ((N m)^-2), N = 0; observer poles 3x the dominant closed-loop pole magnitudes."""

    motion: Motion | None = Field(
        None,
        description="the desired motion described by its points (pick_place or waypoints), "
        "built by the service over cycle_time; exactly one of motion, adept and trajectory",
    )
    adept: AdeptSpec | None = Field(None, description="the Adept cycle at a frequency")
    trajectory: TrajectoryInput | None = Field(
        None, validate_default=True, description="the desired pose trajectory, sampled"
    )
    cycle_time: float | None = Field(
        None,
        gt=0.0,
        validate_default=True,
        description="cycle time T (s) of a motion, required with it (and only with it)",
    )
    units: Units = Field(
        default_factory=Units, description="units of trajectory.poses and of a motion's points"
    )
    meta: BodyMeta = None
    controller: Literal["pid", "lqr"] = Field(
        DEFAULT_CONTROLLER,
        description="LQR + observer + feed-forward (eq. 17), or the PID baseline",
    )
    velocity_scheduling: bool = Field(
        False,
        description="track the C_t-scheduled trajectory (automatic critical points on the torque)",
    )
    frequency: float | None = Field(
        None,
        gt=0.0,
        description="f of the normalised states (Hz); default "
        "adept.frequency, or 1 / duration of the trajectory",
    )
    pose: Vec4 | None = Field(
        None,
        description="design pose of M* (m, "
        "rad); default adept_pose(0.5) for adept, else the middle sample",
    )
    Q: Matrix | None = Field(
        None,
        description="8x8 LQR state weight on [sigma_p; sigma_v]; must not couple the two C-drives",
    )
    R: Matrix | None = Field(None, description="4x4 LQR torque weight")
    N: Matrix | None = Field(None, description="8x4 LQR cross term")
    observer_poles: Vec4 | None = Field(
        None,
        description="observer poles (1/s, real, < 0), two per C-drive",
    )
    observer_factor: float = Field(
        OBSERVER_POLE_FACTOR,
        gt=0.0,
        description="default observer poles: this multiple of the "
        "dominant closed-loop pole magnitudes",
    )
    observer_initial_error: Vec4 | None = Field(
        None,
        description="initial error of the sigma_v estimate (m/s)",
    )
    pid_bandwidth: float = Field(
        PID_BANDWIDTH_HZ,
        gt=0.0,
        description="PID design bandwidth (Hz), triple pole",
    )
    control_rate: float = Field(
        DEFAULT_CONTROL_RATE,
        gt=0.0,
        le=100_000.0,
        description="controller sampling rate (Hz), zero-order hold",
    )
    plant_substeps: int = Field(
        PLANT_SUBSTEPS,
        ge=1,
        le=20,
        description="plant RK4 steps per controller sample",
    )
    tau_max: float | None = Field(
        None,
        gt=0.0,
        description="torque saturation (N m); default robot.tau_max",
    )
    noise: NoiseSpec = Field(default_factory=NoiseSpec)
    mismatch: MismatchSpec = Field(default_factory=MismatchSpec)
    robot: RobotSpec = Field(default_factory=dict, description=f"the plant. {ROBOT_DESCRIPTION}")
    max_points: int = Field(
        500,
        ge=2,
        le=100_000,
        description="most samples of each decimated time series in the answer",
    )

    @field_validator("trajectory")
    @classmethod
    def _one_input(cls, value: Any, info: ValidationInfo) -> Any:
        exactly_one_input(info, value, ("motion", "adept"))
        return value

    @field_validator("cycle_time")
    @classmethod
    def _cycle_time(cls, value: float | None, info: ValidationInfo) -> float | None:
        if value is not None and "motion" in info.data and info.data["motion"] is None:
            raise PydanticCustomError(
                "cycle_time_without_motion",
                "only with a motion (a trajectory has its own times, adept its frequency)",
            )
        return cycle_time_of_motion(info, value)


class SimulateSummary(BaseModel):
    """Scalars of the run (SI units)."""

    controller: str
    velocity_scheduling: bool
    frequency: float = Field(..., description="f of the normalised states (Hz)")
    control_rate: float = Field(..., description="Hz")
    duration: float = Field(..., description="simulated time (s)")
    samples: int = Field(..., description="controller samples")
    max_torque: Vec4 = Field(..., description="peak |applied torque| per motor (N m)")
    max_torque_demand: Vec4 = Field(..., description="peak |torque| before saturation (N m)")
    tau_max: float = Field(..., description="saturation (N m)")
    saturation_fraction: float = Field(..., description="fraction of samples at tau_max")
    max_position_error_mm: float
    rms_position_error_mm: float
    max_orientation_error_mrad: float
    rms_orientation_error_mrad: float
    max_normalized_error: float = Field(..., description="max |sigma - sigma_d| (m/s)")
    max_observer_error: float | None = Field(
        ..., description="max |sigma_v~ - sigma_v| (m/s); null for PID"
    )
    status: str = Field(..., description="'ok', 'left_workspace' or 'diverged'")
    message: str


class SimulateSeries(BaseModel):
    """Decimated time series (SI units)."""

    time: list[float] = Field(..., description="s")
    desired_poses: list[Vec4]
    actual_poses: list[Vec4]
    desired_psi: list[Vec4] = Field(..., description="rad")
    actual_psi: list[Vec4] = Field(..., description="rad")
    torques: list[Vec4] = Field(..., description="applied motor torques (N m)")
    position_error_mm: list[float]
    orientation_error_mrad: list[float]
    normalized_error: list[Vec8] = Field(..., description="sigma - sigma_d (m/s)")
    observer_error: list[Vec4] | None = Field(..., description="m/s; null for PID")


class SimulateResponse(BaseModel):
    """Answer of ``POST /v1/simulate``; ``series`` is absent with ``include=summary``."""

    summary: SimulateSummary
    series: SimulateSeries | None = None
    meta: Meta
