"""pmc_core: kinematics, dynamics, velocity scheduling and control of the Peppermill Carrier.

A plain numerical library (numpy, scipy, casadi, toppra); the HTTP service lives in ``app``.
The model is PMC_MODEL.md; equation numbers in docstrings are the paper's.
"""

from .control import control_sweep, design_lqr, simulate_closed_loop
from .cycle_time import CycleTimeEntry, MinimumCycleTime, minimum_cycle_time
from .dynamics import (
    SimulationResult,
    bias_forces,
    energy,
    forward_dynamics,
    inverse_dynamics,
    mass_matrix,
    motor_torques,
    path_coefficients,
    pose_accelerations,
    rk4_step,
    simulate,
    twist_shaping,
    twist_shaping_rate,
)
from .errors import (
    DimensionError,
    ParameterError,
    PmcError,
    SchedulingError,
    TrajectoryError,
    UnreachablePoseError,
)
from .kinematics import (
    COS_BETA_MAX,
    drive_matrix,
    forward_kinematics,
    inverse_kinematics,
    jacobian,
    joint_coordinates,
    joint_derivatives,
    validate_poses,
)
from .optimal import optimal_schedule
from .params import DEFAULT_PARAMETERS, PARAMETER_UNITS, PMCParameters
from .scheduling import (
    TABLE1_POINTS,
    ScheduleResult,
    auto_critical_points,
    ct,
    ct_integral,
    schedule,
)
from .trajectory import JointProfiles, PoseTrajectory, adept_cycle

__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    """``compare_toppra`` and ``ToppraComparison`` load toppra (and its matplotlib) on first use."""
    if name in ("compare_toppra", "ToppraComparison"):
        from . import toppra_compare

        return getattr(toppra_compare, name)
    raise AttributeError(f"module 'pmc_core' has no attribute {name!r}")


__all__ = [
    "COS_BETA_MAX",
    "DEFAULT_PARAMETERS",
    "PARAMETER_UNITS",
    "TABLE1_POINTS",
    "DimensionError",
    "JointProfiles",
    "PMCParameters",
    "ParameterError",
    "PmcError",
    "PoseTrajectory",
    "ScheduleResult",
    "SimulationResult",
    "SchedulingError",
    "TrajectoryError",
    "UnreachablePoseError",
    "adept_cycle",
    "bias_forces",
    "auto_critical_points",
    "ct",
    "ct_integral",
    "drive_matrix",
    "energy",
    "forward_dynamics",
    "forward_kinematics",
    "inverse_dynamics",
    "inverse_kinematics",
    "jacobian",
    "joint_coordinates",
    "joint_derivatives",
    "mass_matrix",
    "motor_torques",
    "path_coefficients",
    "pose_accelerations",
    "rk4_step",
    "schedule",
    "simulate",
    "twist_shaping",
    "twist_shaping_rate",
    "validate_poses",
    "control_sweep",
    "design_lqr",
    "simulate_closed_loop",
    "ToppraComparison",
    "compare_toppra",
    "optimal_schedule",
    "minimum_cycle_time",
    "CycleTimeEntry",
    "MinimumCycleTime",
]
