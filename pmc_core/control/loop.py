"""The sampled loop: measure, control, hold the torque, integrate the 11-body plant.

Plant: the full 11-body forward dynamics of :mod:`pmc_core.dynamics`, integrated in pose
coordinates ``(x, x_dot)`` with its fixed-step RK4 (``substeps`` steps per controller sample).
The controller's torque is held between samples (zero-order hold); it saturates it at
``tau_max`` itself (:mod:`.controllers`). Measurement (:class:`Encoder`): only the motor
angles ``psi`` (inverse kinematics of the plant pose), optionally disturbed by seeded Gaussian
noise (rad) and quantised to ``counts`` per revolution.

Everything sample-sized is precomputed (:mod:`.desired`, the controller's design, the
noise); the loop does only small fixed-size work per sample.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .. import dynamics
from ..errors import PmcError
from ..kinematics import inverse_kinematics
from ..params import PMCParameters
from .controllers import SampledController
from .desired import DesiredMotion
from .result import ClosedLoopStatus, LoopRecord

__all__ = ["Encoder", "run_loop"]

Array = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Encoder:
    """The measured motor angles: true ``psi``, plus noise, quantised.

    Attributes
    ----------
    noise : ndarray (K, 4) or None
        Angle noise per sample (rad); ``None`` for none.
    quantum : float or None
        Angle of one encoder count (rad); ``None`` for no quantisation.
    """

    noise: Array | None
    quantum: float | None

    @classmethod
    def seeded(cls, samples: int, noise_std: float, counts: int | None, seed: int) -> Encoder:
        """Gaussian noise of ``noise_std`` (rad) from ``numpy.random.default_rng(seed)``,
        ``counts`` per revolution (``None``: not quantised), for ``samples`` samples."""
        rng = np.random.default_rng(seed)
        noise = rng.normal(0.0, noise_std, size=(samples, 4)) if noise_std > 0 else None
        quantum = None if counts is None else 2.0 * np.pi / float(counts)
        return cls(noise, quantum)

    def read(self, k: int, psi: Array) -> Array:
        """Measured angles (4,) at sample ``k`` from the true ``psi`` (4,)."""
        psi_m = psi if self.noise is None else psi + self.noise[k]
        if self.quantum is not None:
            psi_m = np.round(psi_m / self.quantum) * self.quantum
        return psi_m


def run_loop(
    desired: DesiredMotion,
    controller: SampledController,
    encoder: Encoder,
    plant: PMCParameters,
    wrench: Array | None,
    substeps: int,
) -> LoopRecord:
    """Run the sampled closed loop once over ``desired``'s grid.

    The plant starts at the first desired pose and velocity. Per sample ``k``: the true motor
    angles of the plant pose, the encoder's reading, ``controller.step``, and (but after the
    last sample) ``substeps`` RK4 steps of the plant with that torque held.

    Parameters
    ----------
    desired : DesiredMotion
        Sample grid and start state.
    controller : SampledController
        Designed controller (records its own demanded torques).
    encoder : Encoder
        Measurement model.
    plant : PMCParameters
        The simulated robot.
    wrench : ndarray (6,) or None
        Constant external wrench at C.
    substeps : int
        RK4 steps per sample.

    Returns
    -------
    LoopRecord
        ``diverged`` (and the series cut) when the state stops being finite or a step
        raises; the workspace is checked afterwards (:func:`~.result.workspace_exit`).
    """
    t, dt = desired.time, desired.dt
    K1 = t.size
    x = desired.poses[0].copy()
    xdot = desired.velocities[0].copy()
    X = np.empty((K1, 4))
    XD = np.empty((K1, 4))
    PSI = np.empty((K1, 4))
    TAU = np.empty((K1, 4))
    h = dt / substeps
    rk4 = dynamics.rk4_step
    step, read = controller.step, encoder.read
    status, message = ClosedLoopStatus.OK, ""
    last = K1
    try:
        for k in range(K1):
            psi = inverse_kinematics(x, plant, check=False)
            X[k] = x
            XD[k] = xdot
            PSI[k] = psi
            tau = step(k, read(k, psi))
            TAU[k] = tau
            if k + 1 < K1:
                for _ in range(substeps):
                    x, xdot = rk4(x, xdot, tau, h, plant, wrench)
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
    estimate = controller.velocity_error_estimate
    return LoopRecord(X, XD, PSI, TAU, controller.demand, estimate, last, status, message)
