"""What a closed-loop run records and returns: :class:`LoopRecord` and :class:`SimulationResult`.

The loop (:func:`~.loop.run_loop`) fills a :class:`LoopRecord` with the raw series; the
post-processing (:func:`simulation_result`, vectorised over the samples) cuts them where the
plant left the workspace and derives the tracking errors, the normalised error of eq. 9 and
the observer's error.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import PmcError
from ..kinematics import jacobian, validate_poses
from ..params import PMCParameters
from .desired import DesiredMotion
from .normalized import position_matrix, velocity_matrix

__all__ = [
    "CLOSED_LOOP_MESSAGES",
    "ClosedLoopStatus",
    "LoopRecord",
    "SimulationResult",
    "normalized_error",
    "simulation_result",
    "workspace_exit",
]

Array = NDArray[np.float64]


class ClosedLoopStatus(StrEnum):
    """How a closed-loop run ended (:attr:`SimulationResult.status`)."""

    OK = "ok"
    LEFT_WORKSPACE = "left_workspace"
    DIVERGED = "diverged"


#: What each :class:`ClosedLoopStatus` means (the result's ``message`` adds the particulars).
CLOSED_LOOP_MESSAGES: dict[ClosedLoopStatus, str] = {
    ClosedLoopStatus.OK: "the whole motion was tracked",
    ClosedLoopStatus.LEFT_WORKSPACE: "the plant left the workspace: the series stop there",
    ClosedLoopStatus.DIVERGED: "the plant's state stopped being finite: the series stop there",
}


@dataclass(frozen=True)
class LoopRecord:
    """Raw series of the loop, ``K`` rows each; rows from ``samples`` on are not valid.

    Attributes
    ----------
    poses, velocities : ndarray (K, 4)
        The plant's ``x`` and ``x_dot`` at the sample times.
    psi : ndarray (K, 4)
        Its true motor angles (rad).
    torques, demand : ndarray (K, 4)
        Applied (saturated) and demanded torques (N m).
    velocity_error_estimate : ndarray (K, 4) or None
        The LQR observer's ``e_v^`` (m/s); ``None`` for PID.
    samples : int
        Valid rows (``K`` unless the state diverged).
    status : ClosedLoopStatus
        ``ok`` or ``diverged`` (the workspace is checked afterwards).
    message : str
    """

    poses: Array
    velocities: Array
    psi: Array
    torques: Array
    demand: Array
    velocity_error_estimate: Array | None
    samples: int
    status: ClosedLoopStatus
    message: str


@dataclass(frozen=True)
class SimulationResult:
    """Outcome of :func:`~.closed_loop.simulate_closed_loop`; series at the sample times.

    Attributes
    ----------
    time : ndarray (K,)
        Sample times (s).
    desired_poses, actual_poses : ndarray (K, 4)
        ``[xc, yc, zc, phi]`` (m, rad).
    desired_psi, actual_psi : ndarray (K, 4)
        Motor angles (rad); ``actual_psi`` is the true (unquantised, noiseless) angle.
    torques : ndarray (K, 4)
        Applied (saturated) motor torques (N m), held until the next sample.
    position_error_mm, orientation_error_mrad : ndarray (K,)
        ``1000 |xyz - xyz_d|`` and ``1000 |phi - phi_d|``.
    normalized_error : ndarray (K, 8)
        ``sigma - sigma_d`` (m/s) of the true state, eq. 9 with the cycle frequency.
    max_torque, max_torque_demand : ndarray (4,)
        Peak ``|tau|`` per motor applied, and demanded before saturation (N m).
    saturation_fraction : float
        Fraction of samples with at least one motor at ``tau_max``.
    observer_error : ndarray (K, 4) or None
        ``sigma_v^ - sigma_v`` (m/s) of the LQR's observer; ``None`` for PID.
    status : ClosedLoopStatus
        ``ok``, ``left_workspace`` or ``diverged`` (the series stop there;
        :data:`CLOSED_LOOP_MESSAGES`).
    message : str
    info : dict
        Design details (gains, poles, rates, options).
    """

    controller: str
    frequency: float
    control_rate: float
    velocity_scheduling: bool
    time: Array
    desired_poses: Array
    actual_poses: Array
    desired_psi: Array
    actual_psi: Array
    torques: Array
    position_error_mm: Array
    orientation_error_mrad: Array
    normalized_error: Array
    max_torque: Array
    max_torque_demand: Array
    saturation_fraction: float
    observer_error: Array | None
    tau_max: float
    status: ClosedLoopStatus = ClosedLoopStatus.OK
    message: str = ""
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def max_position_error_mm(self) -> float:
        return float(self.position_error_mm.max())

    @property
    def rms_position_error_mm(self) -> float:
        return float(np.sqrt(np.mean(self.position_error_mm**2)))

    @property
    def max_orientation_error_mrad(self) -> float:
        return float(self.orientation_error_mrad.max())

    @property
    def rms_orientation_error_mrad(self) -> float:
        return float(np.sqrt(np.mean(self.orientation_error_mrad**2)))


def workspace_exit(
    record: LoopRecord, plant: PMCParameters, times: Array
) -> tuple[int, ClosedLoopStatus, str]:
    """Valid samples, status and message once the plant's poses are checked.

    The series stop at the first pose outside the workspace (status ``left_workspace``,
    at least one sample kept); otherwise the loop's own ending stands.
    """
    last, status, message = record.samples, record.status, record.message
    try:
        validate_poses(record.poses[:last], plant, field="actual_poses")
    except PmcError as exc:
        bad = getattr(exc, "index", None)
        if bad is not None and bad < last:
            last = max(int(bad), 1)
            status, message = ClosedLoopStatus.LEFT_WORKSPACE, f"at t = {times[bad]:.6g} s: {exc}"
    return last, status, message


def normalized_error(
    psi: Array,
    psi_dot: Array,
    psi_d: Array,
    psi_dot_d: Array,
    frequency: float,
    model: PMCParameters,
) -> Array:
    """``sigma - sigma_d = [J_p (psi - psi_d), J_v (psi_dot - psi_dot_d)]`` (eq. 9), (K, 8).

    ``J_p`` (eq. 7, at the cycle ``frequency``) and ``J_v`` (eq. 8b) are those of the
    controller's ``model``; the result is in m/s.
    """
    Jp, Jv = position_matrix(frequency, model), velocity_matrix(model)
    return np.hstack(((psi - psi_d) @ Jp.T, (psi_dot - psi_dot_d) @ Jv.T))


def simulation_result(
    record: LoopRecord,
    desired: DesiredMotion,
    *,
    controller: str,
    frequency: float,
    control_rate: float,
    velocity_scheduling: bool,
    plant: PMCParameters,
    model: PMCParameters,
    tau_max: float,
    info: dict[str, Any],
) -> SimulationResult:
    """Post-process the loop's record into a :class:`SimulationResult` (vectorised).

    Parameters
    ----------
    record : LoopRecord
        The loop's raw series.
    desired : DesiredMotion
        The desired motion on the same grid.
    controller, frequency, control_rate, velocity_scheduling, tau_max, info
        Copied to the result (``frequency`` also normalises the error, eq. 9).
    plant, model : PMCParameters
        The simulated robot (workspace, Jacobian) and the controller's (``J_p``, ``J_v``).
    """
    t = desired.time
    last, status, message = workspace_exit(record, plant, t)
    sl = slice(0, last)
    Xs, XDs, PSIs = record.poses[sl], record.velocities[sl], record.psi[sl]
    psid_true = np.einsum("nij,nj->ni", jacobian(Xs, plant, check=False), XDs)
    sigma_err = normalized_error(
        PSIs, psid_true, desired.psi[sl], desired.psi_dot[sl], frequency, model
    )
    obs_err = None
    if record.velocity_error_estimate is not None:
        obs_err = record.velocity_error_estimate[sl] - sigma_err[:, 4:]
    xd = desired.poses
    pos_err = 1000.0 * np.linalg.norm(Xs[:, :3] - xd[sl, :3], axis=1)
    ori_err = 1000.0 * np.abs(Xs[:, 3] - xd[sl, 3])
    torques = record.torques[sl]
    at_limit = (np.abs(torques) >= tau_max * (1 - 1e-12)).any(axis=1)
    if status == "ok" and at_limit.any():
        message = f"torque saturated at {tau_max:g} N m on {100 * at_limit.mean():.1f} % of samples"
    return SimulationResult(
        controller=controller,
        frequency=frequency,
        control_rate=control_rate,
        velocity_scheduling=bool(velocity_scheduling),
        time=t[sl],
        desired_poses=xd[sl],
        actual_poses=Xs,
        desired_psi=desired.psi[sl],
        actual_psi=PSIs,
        torques=torques,
        position_error_mm=pos_err,
        orientation_error_mrad=ori_err,
        normalized_error=sigma_err,
        max_torque=np.abs(torques).max(axis=0),
        max_torque_demand=np.abs(record.demand[sl]).max(axis=0),
        saturation_fraction=float(at_limit.mean()),
        observer_error=obs_err,
        tau_max=tau_max,
        status=status,
        message=message,
        info=info,
    )
