"""pmc_core: kinematics, dynamics, velocity scheduling and control of the Peppermill Carrier.

A plain numerical library (numpy, scipy, casadi, toppra); the HTTP service lives in ``app``.
The model is PMC_MODEL.md; equation numbers in docstrings are the paper's.
"""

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


# Heavy optional parts (casadi/IPOPT, toppra with its matplotlib, scipy.signal) load on first
# use, so that importing the library for kinematics or scheduling stays light.
_LAZY: dict[str, str] = {
    "compare_toppra": "toppra_compare",
    "ToppraComparison": "toppra_compare",
    "control_sweep": "control",
    "design_lqr": "control",
    "simulate_closed_loop": "control",
    "optimal_schedule": "optimal",
    "minimum_cycle_time": "cycle_time",
    "CycleTimeEntry": "cycle_time",
    "MinimumCycleTime": "cycle_time",
}


def __getattr__(name: str) -> object:
    """Resolve the lazily loaded names of :data:`_LAZY` on first access."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'pmc_core' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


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
