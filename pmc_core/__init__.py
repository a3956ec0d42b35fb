"""pmc_core: kinematics, dynamics, velocity scheduling and control of the Peppermill Carrier.

A plain numerical library (numpy, scipy, casadi, toppra); the HTTP service lives in ``app``.
The model is described in ``docs/model.md``; equation numbers in docstrings are the paper's.

Layers, each importing only those before it (an import-linter contract holds the line):
``errors, params, defaults, units, differentiation`` -> ``kinematics`` -> ``trajectory`` ->
``motions`` -> ``dynamics`` -> ``scheduling`` -> ``topp`` -> ``control`` -> ``identification``
-> ``io`` -> ``plots`` -> ``cli``.
"""

import warnings
from typing import Any

from .dynamics import (
    OpenLoopResult,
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
    UnreachablePathError,
    UnreachablePoseError,
)
from .kinematics import (
    COS_BETA_MAX,
    FOREARM_SIN_MIN,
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


# Heavy optional parts (casadi/IPOPT, toppra with its matplotlib, scipy.signal,
# scipy.interpolate for the setpoints, scipy.special for the motions' clothoids) load on first
# use, so that importing the library for kinematics or scheduling stays light.
_LAZY: dict[str, str] = {
    "compare_toppra": "topp.compare",
    "ToppraComparison": "topp.result",
    "minimum_cycle_time": "topp.cycle_time",
    "CycleTimeEntry": "scheduling.minimum",
    "MinimumCycleTime": "scheduling.minimum",
    "optimal_schedule": "scheduling.optimal",
    "Setpoints": "scheduling.setpoints",
    "resample": "scheduling.setpoints",
    "AxisCheck": "scheduling.axis_limits",
    "AxisExceedance": "scheduling.axis_limits",
    "AxisLimits": "scheduling.axis_limits",
    "MOTOR_NAMES": "scheduling.axis_limits",
    "check_axis_limits": "scheduling.axis_limits",
    "BlendedPath": "motions",
    "MotionPath": "motions",
    "adept_gate": "motions",
    "pick_place": "motions",
    "waypoints": "motions",
    "control_sweep": "control",
    "design_lqr": "control",
    "simulate_closed_loop": "control",
    "identify": "identification",
    "Identification": "identification",
    "excitation_trajectory": "identification",
    "base_parameters": "identification",
}


def __getattr__(name: str) -> Any:
    """Resolve the lazily loaded names of :data:`_LAZY` on first access."""
    import importlib

    if name == "SimulationResult":  # the open-loop result's name before 0.2
        warnings.warn(
            "pmc_core.SimulationResult is the open-loop result, now OpenLoopResult "
            "(pmc_core.control.SimulationResult is the closed loop's)",
            DeprecationWarning,
            stacklevel=2,
        )
        return OpenLoopResult
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'pmc_core' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


__all__ = [
    "AxisCheck",
    "AxisExceedance",
    "AxisLimits",
    "BlendedPath",
    "COS_BETA_MAX",
    "DEFAULT_PARAMETERS",
    "FOREARM_SIN_MIN",
    "MOTOR_NAMES",
    "PARAMETER_UNITS",
    "TABLE1_POINTS",
    "CycleTimeEntry",
    "DimensionError",
    "Identification",
    "JointProfiles",
    "MinimumCycleTime",
    "MotionPath",
    "OpenLoopResult",
    "PMCParameters",
    "ParameterError",
    "PmcError",
    "PoseTrajectory",
    "ScheduleResult",
    "SchedulingError",
    "Setpoints",
    "ToppraComparison",
    "TrajectoryError",
    "UnreachablePathError",
    "UnreachablePoseError",
    "adept_cycle",
    "adept_gate",
    "auto_critical_points",
    "base_parameters",
    "bias_forces",
    "check_axis_limits",
    "compare_toppra",
    "control_sweep",
    "ct",
    "ct_integral",
    "design_lqr",
    "drive_matrix",
    "energy",
    "excitation_trajectory",
    "forward_dynamics",
    "forward_kinematics",
    "identify",
    "inverse_dynamics",
    "inverse_kinematics",
    "jacobian",
    "joint_coordinates",
    "joint_derivatives",
    "mass_matrix",
    "minimum_cycle_time",
    "motor_torques",
    "optimal_schedule",
    "path_coefficients",
    "pick_place",
    "pose_accelerations",
    "resample",
    "rk4_step",
    "schedule",
    "simulate",
    "simulate_closed_loop",
    "twist_shaping",
    "twist_shaping_rate",
    "validate_poses",
    "waypoints",
]
