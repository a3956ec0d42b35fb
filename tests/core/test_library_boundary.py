import subprocess
import sys


def test_pmc_core_imports_no_web_framework():
    """STYLE.md rule 1: the library stays plain (checked in a fresh interpreter)."""
    code = (
        "import sys, pmc_core, pmc_core.scheduling, pmc_core.trajectory, pmc_core.kinematics\n"
        "import importlib, pkgutil\n"
        "for m in pkgutil.walk_packages(pmc_core.__path__, 'pmc_core.'):\n"
        "    if m.name != 'pmc_core.__main__': importlib.import_module(m.name)\n"
        "bad = [m for m in ('fastapi', 'pydantic', 'starlette', 'uvicorn') if m in sys.modules]\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


#: ``pmc_core.__all__`` before the layout refactor: the contract of the earlier issues.
EARLIER_API = (
    "COS_BETA_MAX CycleTimeEntry DEFAULT_PARAMETERS DimensionError JointProfiles "
    "MinimumCycleTime PARAMETER_UNITS PMCParameters ParameterError PmcError PoseTrajectory "
    "ScheduleResult SchedulingError SimulationResult TABLE1_POINTS ToppraComparison "
    "TrajectoryError UnreachablePoseError adept_cycle auto_critical_points bias_forces "
    "compare_toppra control_sweep ct ct_integral design_lqr drive_matrix energy "
    "forward_dynamics forward_kinematics inverse_dynamics inverse_kinematics jacobian "
    "joint_coordinates joint_derivatives mass_matrix minimum_cycle_time motor_torques "
    "optimal_schedule path_coefficients pose_accelerations rk4_step schedule simulate "
    "simulate_closed_loop twist_shaping twist_shaping_rate validate_poses"
).split()


def test_every_earlier_name_is_still_importable_from_pmc_core():
    import warnings

    import pmc_core

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        missing = [n for n in EARLIER_API if getattr(pmc_core, n, None) is None]
    assert not missing
    assert set(EARLIER_API) - {"SimulationResult"} <= set(pmc_core.__all__)


def test_the_open_loop_result_keeps_its_old_name_with_a_warning():
    import pytest

    import pmc_core

    with pytest.warns(DeprecationWarning, match="OpenLoopResult"):
        assert pmc_core.SimulationResult is pmc_core.OpenLoopResult
