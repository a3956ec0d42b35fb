"""Closed-loop simulation: sampled PID or LQR + observer on the 11-body plant.

Plant: the full 11-body forward dynamics of :mod:`pmc_core.dynamics`, integrated in pose
coordinates ``(x, x_dot)`` with its fixed-step RK4 (``plant_substeps`` steps per controller
sample). Controller: sampled at ``control_rate`` (default :data:`DEFAULT_CONTROL_RATE`), torque
held between samples (zero-order hold) and saturated at ``tau_max``. Measurement: only the
motor angles ``psi`` (inverse kinematics of the plant pose), optionally quantised to
``encoder_counts`` per revolution and disturbed by seeded Gaussian noise (rad).

The desired motion, its motor profiles and the feed-forward torque ``tau_d`` are computed
once, before the loop, on the controller's sample grid (:mod:`.desired`). The loop does only
small fixed-size work.

LQR (eq. 17): ``tau = tau_d - K e^``, ``e^ = [e_p; e_v^]`` with the measured normalised
position error ``e_p = J_p psi_m - sigma_p,d`` and the velocity error ``e_v^`` from the
minimum-order observer (eq. 20-23) run on the error system of eq. 13 (measured ``e_p``, input
``v = tau - tau_d``, the applied, saturated torque). Its matrices are those of eq. 21; running
it on the error rather than on ``sigma`` itself keeps the model's gravity and coupling, which
``tau_d`` compensates, out of the estimate. ``sigma_v^ = sigma_v,d + e_v^``.

PID (:mod:`pmc_core.control.pid`): no model; its integrator starts at the torque that holds the
plant at rest at the start pose (its own steady state before the cycle starts).

Mismatch: ``model_params`` is the controller's robot (``M*``, ``tau_d``, PID inertias);
``unknown_payload`` adds a payload to the plant only.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import dynamics
from ..defaults import DEFAULT_CONTROL_RATE, OBSERVER_POLE_FACTOR, PID_BANDWIDTH_HZ
from ..errors import ParameterError, PmcError
from ..kinematics import inverse_kinematics, validate_poses
from ..params import PMCParameters
from ..scheduling import schedule
from ..trajectory import PoseTrajectory, adept_cycle, adept_pose
from .controllers import SampledController, lqr_controller, pid_controller
from .desired import desired_motion
from .lqr import design_pose
from .normalized import check_frequency
from .result import (
    CLOSED_LOOP_MESSAGES,
    ClosedLoopStatus,
    LoopRecord,
    SimulationResult,
    simulation_result,
)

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


def simulate_closed_loop(
    trajectory: PoseTrajectory,
    *,
    controller: Controller = "lqr",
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
    plant_substeps: int = 1,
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
    plant = trajectory.params if params is None else params
    extra_payload = float(unknown_payload)
    if not (math.isfinite(extra_payload) and extra_payload >= 0):
        raise ParameterError(
            f"unknown_payload: must be >= 0 kg, got {unknown_payload}", field="unknown_payload"
        )
    model = plant if model_params is None else model_params
    if extra_payload > 0:
        plant = plant.replace(payload=plant.payload + extra_payload)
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

    # -- desired motion at the controller's sample times (vectorised, once) ----------------
    desired = desired_motion(trajectory, rate, model, w)
    dt, t, xd, vd = desired.dt, desired.time, desired.poses, desired.velocities
    K1 = t.size

    # -- measurement model ----------------------------------------------------------------
    rng = np.random.default_rng(seed)
    noise = rng.normal(0.0, noise_std, size=(K1, 4)) if noise_std > 0 else None
    quantum = None if encoder_counts is None else 2.0 * np.pi / float(encoder_counts)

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

    # -- the loop -------------------------------------------------------------------------
    x = xd[0].copy()
    xdot = vd[0].copy()
    X = np.empty((K1, 4))
    XD = np.empty((K1, 4))
    PSI = np.empty((K1, 4))
    TAU = np.empty((K1, 4))
    h = dt / plant_substeps
    rk4 = dynamics.rk4_step
    step = ctrl.step
    status, message = ClosedLoopStatus.OK, ""
    last = K1
    try:
        for k in range(K1):
            psi = inverse_kinematics(x, plant, check=False)
            X[k] = x
            XD[k] = xdot
            PSI[k] = psi
            psi_m = psi if noise is None else psi + noise[k]
            if quantum is not None:
                psi_m = np.round(psi_m / quantum) * quantum
            tau = step(k, psi_m)
            TAU[k] = tau
            if k + 1 < K1:
                for _ in range(plant_substeps):
                    x, xdot = rk4(x, xdot, tau, h, plant, w)
                x = np.asarray(x, float).reshape(4)
                xdot = np.asarray(xdot, float).reshape(4)
                if not (np.isfinite(x).all() and np.isfinite(xdot).all()):
                    last, status = k + 1, ClosedLoopStatus.DIVERGED
                    message = f"plant state not finite at t = {t[k + 1]:.6g} s"
                    break
    except (PmcError, np.linalg.LinAlgError, FloatingPointError) as exc:
        last, status, message = (
            k + 1,
            ClosedLoopStatus.DIVERGED,
            f"at t = {t[min(k, K1 - 1)]:.6g} s: {exc}",
        )

    # -- post-processing (vectorised) -----------------------------------------------------
    estimate = ctrl.velocity_error_estimate
    record = LoopRecord(X, XD, PSI, TAU, ctrl.demand, estimate, last, status, message)
    return simulation_result(
        record, desired, controller=controller, frequency=f, control_rate=rate,
        velocity_scheduling=velocity_scheduling, plant=plant, model=model, tau_max=tmax,
        info=info,
    )  # fmt: skip


def simulate_adept(
    frequency: float = 1.0,
    controller: Controller = "lqr",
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
