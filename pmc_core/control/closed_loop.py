"""Closed-loop simulation: sampled PID or LQR + observer on the 11-body plant.

:func:`simulate_closed_loop` checks its options and runs, in order:

1. the desired motion on the controller's sample grid, the motor profiles and the
   feed-forward torque ``tau_d`` (:func:`~.desired.desired_motion`), once, vectorised;
2. the controller's design: LQR (eq. 13-17) + minimum-order observer (eq. 19-23)
   (:func:`~.controllers.lqr_controller`) or PID (:func:`~.controllers.pid_controller`);
3. the loop (:func:`~.loop.run_loop`): per sample the encoder's reading (noise,
   quantisation; :class:`~.loop.Encoder`), the controller's ``step`` (saturated torque, held
   over the sample) and the RK4 steps of the plant;
4. the post-processing into a :class:`~.result.SimulationResult`
   (:func:`~.result.simulation_result`), vectorised.

Controller: sampled at ``control_rate`` (default :data:`DEFAULT_CONTROL_RATE`), torque held
between samples (zero-order hold) and saturated at ``tau_max``. Measurement: only the motor
angles ``psi``, optionally quantised to ``encoder_counts`` per revolution and disturbed by
seeded Gaussian noise (rad).

Mismatch: ``model_params`` is the controller's robot (``M*``, ``tau_d``, PID inertias);
``unknown_payload`` adds a payload to the plant only.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import (
    DEFAULT_CONTROL_RATE,
    DEFAULT_CONTROLLER,
    OBSERVER_POLE_FACTOR,
    PID_BANDWIDTH_HZ,
    PLANT_SUBSTEPS,
)
from ..errors import ParameterError
from ..kinematics import validate_poses
from ..params import PMCParameters
from ..scheduling import schedule
from ..trajectory import PoseTrajectory, adept_cycle, adept_pose
from .controllers import SampledController, lqr_controller, pid_controller
from .desired import desired_motion
from .loop import Encoder, run_loop
from .lqr import design_pose
from .normalized import check_frequency
from .result import CLOSED_LOOP_MESSAGES, ClosedLoopStatus, SimulationResult, simulation_result

__all__ = [
    "CLOSED_LOOP_MESSAGES",
    "ClosedLoopStatus",
    "CONTROLLERS",
    "adept_design_pose",
    "SimulationResult",
    "simulate_closed_loop",
    "simulate_adept",
]

Array = NDArray[np.float64]
Controller = Literal["pid", "lqr"]

#: Controllers :func:`simulate_closed_loop` knows.
CONTROLLERS = ("pid", "lqr")


def adept_design_pose() -> Array:
    """Mid pose of the default Adept cycle, ``adept_pose(0.5)`` (lifted), shape (4,)."""
    return np.asarray(adept_pose(np.array(0.5)), dtype=float)


def _positive(value: float, name: str) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"{name}: must be finite and > 0, got {value}", field=name)
    return v


def _robots(
    trajectory: PoseTrajectory,
    params: PMCParameters | None,
    model_params: PMCParameters | None,
    unknown_payload: float,
) -> tuple[PMCParameters, PMCParameters, float]:
    """The simulated robot (with the unknown payload), the controller's, and that payload."""
    plant = trajectory.params if params is None else params
    extra_payload = float(unknown_payload)
    if not (math.isfinite(extra_payload) and extra_payload >= 0):
        raise ParameterError(
            f"unknown_payload: must be >= 0 kg, got {unknown_payload}", field="unknown_payload"
        )
    model = plant if model_params is None else model_params
    if extra_payload > 0:
        plant = plant.replace(payload=plant.payload + extra_payload)
    return plant, model, extra_payload


def _sampling_options(
    control_rate: float,
    plant_substeps: int,
    tau_max: float | None,
    noise_std: float,
    encoder_counts: int | None,
    plant: PMCParameters,
) -> tuple[float, float]:
    """Checked sampling, saturation and measurement options: ``(rate, tau_max)``."""
    rate = _positive(control_rate, "control_rate")
    if int(plant_substeps) != plant_substeps or plant_substeps < 1:
        raise ParameterError(
            f"plant_substeps: must be an integer >= 1, got {plant_substeps}", field="plant_substeps"
        )
    tmax = plant.tau_max if tau_max is None else _positive(tau_max, "tau_max")
    if not (math.isfinite(noise_std) and noise_std >= 0):
        raise ParameterError(f"noise_std: must be >= 0 rad, got {noise_std}", field="noise_std")
    if encoder_counts is not None and (int(encoder_counts) != encoder_counts or encoder_counts < 1):
        raise ParameterError(
            f"encoder_counts: must be an integer >= 1, got {encoder_counts}", field="encoder_counts"
        )
    return rate, tmax


def simulate_closed_loop(
    trajectory: PoseTrajectory,
    *,
    controller: Controller = DEFAULT_CONTROLLER,
    params: PMCParameters | None = None,
    model_params: PMCParameters | None = None,
    unknown_payload: float = 0.0,
    velocity_scheduling: bool = False,
    frequency: float | None = None,
    pose: ArrayLike | None = None,
    Q: ArrayLike | None = None,
    R: ArrayLike | None = None,
    N: ArrayLike | None = None,
    observer_poles: ArrayLike | None = None,
    observer_factor: float = OBSERVER_POLE_FACTOR,
    observer_initial_error: ArrayLike | None = None,
    pid_bandwidth: float = PID_BANDWIDTH_HZ,
    control_rate: float = DEFAULT_CONTROL_RATE,
    plant_substeps: int = PLANT_SUBSTEPS,
    tau_max: float | None = None,
    encoder_counts: int | None = None,
    noise_std: float = 0.0,
    seed: int = 0,
    wrench: ArrayLike | None = None,
) -> SimulationResult:
    """Simulate one pass of ``trajectory`` under sampled feedback (module docstring).

    Parameters
    ----------
    trajectory : PoseTrajectory
        Desired motion; the plant starts at its first pose and velocity.
    controller : {"lqr", "pid"}
    params : PMCParameters, optional
        The plant (default: the trajectory's).
    model_params : PMCParameters, optional
        The controller's model (default: ``params`` without ``unknown_payload``).
    unknown_payload : float
        Extra payload (kg) on the plant that the controller does not know.
    velocity_scheduling : bool
        Track the ``C_t``-scheduled trajectory (``schedule(trajectory, "auto", "torque")``,
        on the controller's model) instead.
    frequency : float, optional
        Cycle frequency ``f`` (Hz) of the normalisation; default ``1 / duration``.
    pose : array_like (4,), optional
        Design pose for ``M*`` and the PID inertias; default :func:`~.lqr.design_pose`
        (middle sample). Pass :func:`adept_design_pose` for the Adept cycle.
    Q, R, N : array_like, optional
        LQR weights (:func:`~.lqr.design_lqr`).
    observer_poles : array_like (4,), optional
        Default ``-observer_factor |lambda_dominant|`` (:func:`~.observer.default_observer_poles`).
    observer_initial_error : array_like (4,), optional
        Initial error of the velocity estimate (m/s); default zero.
    pid_bandwidth : float
        PID design bandwidth (Hz).
    control_rate : float
        Controller sampling rate (Hz).
    plant_substeps : int
        RK4 steps of the plant per controller sample.
    tau_max : float, optional
        Torque saturation (N m); default ``params.tau_max``.
    encoder_counts : int, optional
        Encoder counts per motor revolution (quantisation); default none.
    noise_std : float
        Standard deviation of Gaussian angle noise (rad), drawn from ``numpy.random
        .default_rng(seed)``.
    wrench : array_like (6,), optional
        Constant external wrench ``[n; f]`` at C (plant and model).

    Returns
    -------
    SimulationResult
        ``status`` other than ``"ok"`` when the plant leaves the workspace or diverges.
    """
    if controller not in CONTROLLERS:
        raise ParameterError(
            f"controller: expected one of {CONTROLLERS}, got {controller!r}", field="controller"
        )
    if not isinstance(trajectory, PoseTrajectory):
        raise ParameterError("trajectory: expected a PoseTrajectory", field="trajectory")
    plant, model, extra_payload = _robots(trajectory, params, model_params, unknown_payload)
    rate, tmax = _sampling_options(
        control_rate, plant_substeps, tau_max, noise_std, encoder_counts, plant
    )
    f = (1.0 / trajectory.duration) if frequency is None else check_frequency(frequency)
    x_design = design_pose(trajectory.poses) if pose is None else np.asarray(pose, float)
    validate_poses(x_design[None, :] if x_design.shape == (4,) else x_design, model, field="pose")
    w = None if wrench is None else np.asarray(wrench, dtype=float).reshape(6)

    info: dict[str, Any] = {
        "design_pose": x_design.tolist(),
        "plant_substeps": int(plant_substeps),
        "encoder_counts": encoder_counts,
        "noise_std": float(noise_std),
        "seed": int(seed),
        "unknown_payload": extra_payload,
    }
    if velocity_scheduling:
        sched = schedule(trajectory, critical_points="auto", basis="torque", params=model, wrench=w)
        trajectory = sched.trajectory
        info["critical_points"] = [list(p) for p in sched.critical_points]

    desired = desired_motion(trajectory, rate, model, w)
    encoder = Encoder.seeded(desired.time.size, noise_std, encoder_counts, seed)
    ctrl: SampledController
    if controller == "lqr":
        ctrl = lqr_controller(
            desired, f, model, pose=x_design, Q=Q, R=R, N=N,
            observer_poles=observer_poles, observer_factor=observer_factor,
            observer_initial_error=observer_initial_error, tau_max=tmax,
        )  # fmt: skip
    else:
        ctrl = pid_controller(
            desired, model, plant, w, pose=x_design, bandwidth_hz=pid_bandwidth, tau_max=tmax
        )
    info.update(ctrl.info)
    record = run_loop(desired, ctrl, encoder, plant, w, int(plant_substeps))  # 2.0 is 2
    return simulation_result(
        record, desired, controller=controller, frequency=f, control_rate=rate,
        velocity_scheduling=velocity_scheduling, plant=plant, model=model, tau_max=tmax,
        info=info,
    )  # fmt: skip


def simulate_adept(
    frequency: float = 1.0,
    controller: Controller = DEFAULT_CONTROLLER,
    *,
    velocity_scheduling: bool = False,
    samples: int = 1001,
    params: PMCParameters | None = None,
    **options: Any,
) -> SimulationResult:
    """:func:`simulate_closed_loop` on the default Adept cycle at ``frequency`` (Hz).

    The design pose is :func:`adept_design_pose` and ``f`` the cycle frequency; ``options``
    are passed on.
    """
    f = check_frequency(frequency)
    traj = adept_cycle(f, samples, params=params)
    options.setdefault("pose", adept_design_pose())
    return simulate_closed_loop(
        traj,
        controller=controller,
        params=params,
        frequency=f,
        velocity_scheduling=velocity_scheduling,
        **options,
    )
