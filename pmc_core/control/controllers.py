"""The sampled controllers of the closed loop: one class per controller, one ``step`` each.

A controller is designed once, before the loop, from the desired motion on its sample grid
(:class:`~.desired.DesiredMotion`) and the controller's model; the loop then calls
``step(k, psi_m)`` once per sample with the measured motor angles and applies the returned,
saturated torque until the next sample (zero-order hold). Each controller records its
demanded (unsaturated) torque per sample in ``demand`` (and the LQR its velocity-error
estimate in ``velocity_error_estimate``); ``info`` holds its design details.

LQR (:class:`LQRObserverController`, eq. 17): ``tau = tau_d - K e^``, ``e^ = [e_p; e_v^]``
with the measured normalised position error ``e_p = J_p psi_m - sigma_p,d`` (eq. 9) and the
velocity error ``e_v^`` from the minimum-order observer (eq. 20-23) run on the error system of
eq. 13 (measured ``e_p``, input ``v = tau - tau_d``, the applied, saturated torque). Its
matrices are those of eq. 21; running it on the error rather than on ``sigma`` itself keeps
the model's gravity and coupling, which ``tau_d`` compensates, out of the estimate.
``sigma_v^ = sigma_v,d + e_v^``.

PID (:class:`PIDController`, :mod:`pmc_core.control.pid`): no model; its integrator starts at
the torque that holds the plant at rest at the start pose (its own steady state before the
cycle starts).
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import dynamics
from ..params import PMCParameters
from .desired import DesiredMotion
from .lqr import LQRDesign, design_lqr
from .normalized import position_matrix
from .observer import (
    DiscreteObserver,
    MinimumOrderObserver,
    default_observer_poles,
    design_observer,
)
from .pid import PIDGains, tune_pid

__all__ = [
    "LQRObserverController",
    "PIDController",
    "SampledController",
    "holding_torque",
    "lqr_controller",
    "pid_controller",
]

Array = NDArray[np.float64]


class SampledController(Protocol):
    """What the loop needs of a controller (:func:`~.loop.run_loop`)."""

    #: Demanded torque before saturation per sample (N m), shape (K, 4).
    demand: Array
    #: The observer's velocity-error estimate ``e_v^`` per sample (m/s), (K, 4), or None.
    velocity_error_estimate: Array | None
    #: Design details (gains, poles) for :attr:`~.result.SimulationResult.info`.
    info: dict[str, Any]

    def step(self, k: int, psi_m: Array) -> Array:
        """Torque (4,) to hold over sample ``k`` given the measured motor angles ``psi_m``."""
        ...


class LQRObserverController:
    """LQR on the normalised error (eq. 17) with the sampled minimum-order observer.

    Parameters
    ----------
    design : LQRDesign
        Gain ``K = [K_p, K_v]`` (4 x 8, eq. 15) of the model at the design pose.
    observer : MinimumOrderObserver
        Its gain ``L`` (eq. 20a) and poles.
    discrete : DiscreteObserver
        ``observer`` discretised at the controller's step (ZOH torque, FOH ``e_p``).
    desired : DesiredMotion
        ``psi_d`` and ``tau_d`` on the sample grid.
    Jp : ndarray (4, 4)
        ``J_p`` of eq. 7 at the normalisation frequency.
    tau_max : float
        Saturation (N m).
    initial_error : ndarray (4,)
        Initial error of the velocity estimate ``e_v^[0] - e_v[0]`` (m/s).
    """

    __slots__ = (
        "Jp", "sigma_p_d", "tau_d", "Kp", "Kv", "L", "Ad", "G0", "G1", "Gt", "tau_max",
        "initial_error", "demand", "velocity_error_estimate", "info",
        "_estimate", "_kappa", "_ep_prev", "_v_prev",
    )  # fmt: skip

    def __init__(
        self,
        design: LQRDesign,
        observer: MinimumOrderObserver,
        discrete: DiscreteObserver,
        desired: DesiredMotion,
        Jp: Array,
        tau_max: float,
        initial_error: Array,
    ) -> None:
        self.Jp = Jp
        self.sigma_p_d = desired.psi @ Jp.T  # eq. 9
        self.tau_d = desired.torque
        self.Kp, self.Kv = design.K[:, :4].copy(), design.K[:, 4:].copy()
        self.L = observer.L
        self.Ad, self.G0, self.G1, self.Gt = discrete.Ad, discrete.G0, discrete.G1, discrete.Gt
        self.tau_max = tau_max
        self.initial_error = initial_error
        samples = desired.time.size
        self.demand = np.empty((samples, 4))
        self._estimate = np.empty((samples, 4))
        self.velocity_error_estimate: Array | None = self._estimate
        self.info: dict[str, Any] = dict(
            K=design.K.tolist(),
            closed_loop_poles=[complex(p) for p in design.closed_loop_poles],
            observer_poles=[complex(p) for p in observer.poles],
            care_residual=design.residual,
        )
        self._kappa = np.zeros(4)
        self._ep_prev = np.zeros(4)
        self._v_prev = np.zeros(4)

    def step(self, k: int, psi_m: Array) -> Array:
        """Observer update (eq. 20-23 on the error system, eq. 13) and control law (eq. 17).

        ``e_p = J_p psi_m - sigma_p,d``; ``kappa`` starts at ``e_v^[0] - L e_p[0]`` (eq. 20a)
        and then follows the discretised eq. 20b with the previous applied ``v = tau - tau_d``;
        ``e_v^ = kappa + L e_p`` (eq. 22); ``tau = clip(tau_d - K_p e_p - K_v e_v^)``.
        """
        ep = self.Jp @ psi_m - self.sigma_p_d[k]
        if k == 0:
            kappa = self.initial_error - self.L @ ep
        else:
            ep_prev = self._ep_prev
            kappa = (
                self.Ad @ self._kappa
                + self.G0 @ ep_prev
                + self.G1 @ (ep - ep_prev)
                + self.Gt @ self._v_prev
            )
        ev = kappa + self.L @ ep
        self._estimate[k] = ev
        dem = self.tau_d[k] - self.Kp @ ep - self.Kv @ ev
        tau = np.clip(dem, -self.tau_max, self.tau_max)
        self._kappa = kappa
        self._v_prev = tau - self.tau_d[k]
        self._ep_prev = ep
        self.demand[k] = dem
        return tau


class PIDController:
    """Independent PID per motor on ``psi`` (:mod:`pmc_core.control.pid`), no model.

    Parameters
    ----------
    gains : PIDGains
        ``kp``, ``ki``, ``kd`` and the derivative filter's time constant.
    desired : DesiredMotion
        ``psi_d`` and ``psi_dot_d`` on the sample grid, and the step ``dt``.
    tau_max : float
        Saturation (N m).
    integrator : ndarray (4,)
        Initial integrator state (rad s): ``ki * integrator`` is the torque at the start.
    """

    __slots__ = (
        "kp", "ki", "kd", "tf", "dt", "psi_d", "psi_dot_d", "tau_max",
        "demand", "velocity_error_estimate", "info", "_integ", "_wf", "_psi_m_prev",
    )  # fmt: skip

    def __init__(
        self, gains: PIDGains, desired: DesiredMotion, tau_max: float, integrator: Array
    ) -> None:
        self.kp, self.ki, self.kd, self.tf = gains.kp, gains.ki, gains.kd, gains.filter_time
        self.dt = desired.dt
        self.psi_d, self.psi_dot_d = desired.psi, desired.psi_dot
        self.tau_max = tau_max
        self.demand = np.empty((desired.time.size, 4))
        self.velocity_error_estimate: Array | None = None
        self.info: dict[str, Any] = dict(
            kp=gains.kp.tolist(),
            ki=gains.ki.tolist(),
            kd=gains.kd.tolist(),
            bandwidth_hz=gains.bandwidth_hz,
        )
        self._integ = integrator
        self._wf = desired.psi_dot[0].copy()
        self._psi_m_prev = np.zeros(4)

    def step(self, k: int, psi_m: Array) -> Array:
        """Filtered backward-difference derivative, PID law, conditional integration.

        ``w`` low-passes ``(psi_m[k] - psi_m[k-1]) / dt`` (time constant ``tf``),
        ``tau = clip(kp e + ki int(e) + kd (psi_dot_d - w))`` with ``e = psi_d - psi_m``.
        """
        if k > 0:
            self._wf = (self.tf * self._wf + (psi_m - self._psi_m_prev)) / (self.tf + self.dt)
        self._psi_m_prev = psi_m
        e = self.psi_d[k] - psi_m
        dem = self.kp * e + self.ki * self._integ + self.kd * (self.psi_dot_d[k] - self._wf)
        tau = np.clip(dem, -self.tau_max, self.tau_max)
        # conditional integration: freeze where saturated and e pushes further out
        self._integ = self._integ + self.dt * e * ~((tau != dem) & (e * dem > 0))
        self.demand[k] = dem
        return tau


def lqr_controller(
    desired: DesiredMotion,
    frequency: float,
    model: PMCParameters,
    *,
    pose: Array,
    Q: ArrayLike | None,
    R: ArrayLike | None,
    N: ArrayLike | None,
    observer_poles: ArrayLike | None,
    observer_factor: float,
    observer_initial_error: ArrayLike | None,
    tau_max: float,
) -> LQRObserverController:
    """Design the LQR (eq. 13-17) and its observer (eq. 19-23) for the sampled loop.

    Parameters
    ----------
    desired : DesiredMotion
        The motion on the controller's grid (its ``dt`` discretises the observer).
    frequency : float
        Normalisation frequency ``f`` (Hz) of ``J_p`` (eq. 7).
    model : PMCParameters
        The controller's robot (``M*`` at ``pose``).
    pose : ndarray (4,)
        Design pose.
    Q, R, N : array_like or None
        LQR weights (:func:`~.lqr.design_lqr`).
    observer_poles : array_like (4,) or None
        Default :func:`~.observer.default_observer_poles` with ``observer_factor``.
    observer_initial_error : array_like (4,) or None
        Initial error of the velocity estimate (m/s); default zero.
    tau_max : float
        Saturation (N m).
    """
    design = design_lqr(frequency, model, pose=pose, Q=Q, R=R, N=N)
    poles = (
        default_observer_poles(design, observer_factor)
        if observer_poles is None
        else np.asarray(observer_poles)
    )
    obs = design_observer(design.A, design.B, poles)
    discrete = obs.discretize(desired.dt)
    Jp = position_matrix(frequency, model)
    ev0 = (
        np.zeros(4)
        if observer_initial_error is None
        else np.asarray(observer_initial_error, float).reshape(4)
    )
    return LQRObserverController(design, obs, discrete, desired, Jp, tau_max, ev0)


def holding_torque(pose: Array, params: PMCParameters, wrench: Array | None) -> Array:
    """Torque (4,) that holds ``params``'s robot at rest at ``pose`` (N m)."""
    rest = np.zeros((1, 4))
    tau = dynamics.inverse_dynamics(pose[None], rest, rest, params, wrench, check=False)
    return np.asarray(tau).reshape(4)


def pid_controller(
    desired: DesiredMotion,
    model: PMCParameters,
    plant: PMCParameters,
    wrench: Array | None,
    *,
    pose: Array,
    bandwidth_hz: float,
    tau_max: float,
) -> PIDController:
    """Tune the PID at ``pose`` on ``model``; start its integrator at the plant's hold torque.

    Parameters
    ----------
    desired : DesiredMotion
        The motion on the controller's grid; the plant starts at rest-holding torque at
        ``desired.poses[0]``.
    model : PMCParameters
        The controller's robot (inertias of :func:`~.pid.tune_pid`).
    plant : PMCParameters
        The simulated robot, whose holding torque initialises the integrator.
    wrench : ndarray (6,) or None
        Constant external wrench at C.
    pose : ndarray (4,)
        Design pose of the tuning.
    bandwidth_hz : float
        Design bandwidth (Hz).
    tau_max : float
        Saturation (N m).
    """
    gains = tune_pid(pose, model, bandwidth_hz=bandwidth_hz)
    hold = holding_torque(desired.poses[0], plant, wrench)
    return PIDController(gains, desired, tau_max, hold / gains.ki)
