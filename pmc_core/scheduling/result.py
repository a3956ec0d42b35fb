"""The outcome of a schedule: the re-timed profiles and what they are judged by (peaks, RMS,
limit checks), built the same way by every scheduler (:func:`assemble_result`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..dynamics import inverse_dynamics
from ..errors import SchedulingError
from ..kinematics import LimbMotion
from ..params import PMCParameters
from ..trajectory import JointProfiles, PoseTrajectory
from .ct import CriticalPoint
from .measures import (
    Limits,
    OptimizerInfo,
    PeakStats,
    RmsStats,
    ScheduleStatus,
    column_peaks,
    limits_of,
    peak_stats,
    rms_stats,
)

Array = NDArray[np.float64]

__all__ = ["Basis", "BASES", "retime_poses", "retime_profiles", "retime_motion", "RetimedMotion"]
__all__ += ["ScheduleResult", "assemble_result"]


Basis = Literal["torque", "acceleration"]
#: The signals a schedule can lower.
BASES: tuple[str, ...] = ("torque", "acceleration")


def _time_map(base: PoseTrajectory, new_times: Array) -> tuple[Array, Array, Array]:
    """``1/s1``, ``s2/s1``, ``s3/s1`` as columns (N, 1) of the map ``t -> t'`` (checked)."""
    s1, s2, s3 = base.derivative(new_times)
    if not (s1 > 0.0).all():
        k = int(np.argmin(s1 > 0.0))
        raise SchedulingError(
            f"critical_points: the time map is not resolved by the grid at sample {k} "
            "(dt'/dt <= 0 there: C_t changes faster than the sample spacing); widen B_i or "
            "use more samples",
            field="critical_points",
            index=k,
        )
    return (1.0 / s1)[:, None], (s2 / s1)[:, None], (s3 / s1)[:, None]


def retime_poses(base: PoseTrajectory, new_times: Array) -> tuple[Array, Array]:
    """Pose velocities and accelerations (N, 4) of the re-timed motion ``x(t(t'))``.

    ``v' = v/s1``, ``a' = a/s1^2 - v s2/s1^3`` (see :func:`retime_profiles`).
    """
    i1, q2, _ = _time_map(base, new_times)
    return _retimed_poses(base, i1, q2)


def _retimed_poses(base: PoseTrajectory, i1: Array, q2: Array) -> tuple[Array, Array]:
    return base.velocities * i1, (base.accelerations - base.velocities * q2) * (i1 * i1)


def _retimed_limbs(L: LimbMotion, i1: Array, q2: Array) -> LimbMotion:
    """The limb motion of ``x(t(t'))`` from that of ``x(t)``, by the chain rule in time.

    The geometry is the same (same poses); every first rate is divided by ``s1``, every second
    one becomes ``(r'' - r' s2/s1) / s1^2``, as the pose rates do (:func:`retime_profiles`),
    since ``g_dd`` is linear in ``x_ddot`` and quadratic in ``x_dot``. The jerk is not needed
    by the dynamics and is left out. ``i1, q2`` are rows (N,).
    """
    i2 = i1 * i1
    rate = np.stack((L.g_d, L.Dw_d, L.Dh_d))  # (3, 2, N): one pass for all first rates
    acc = np.stack((L.g_dd, L.Dw_dd, L.Dh_dd))
    acc -= rate * q2
    acc *= i2
    rate *= i1
    return LimbMotion(
        L.g, L.c, L.s, rate[0], acc[0], None, L.Dw, L.Dh, rate[1], rate[2], acc[1], acc[2]
    )


@dataclass(frozen=True)
class RetimedMotion:
    """A motion re-timed by the chain rule (:func:`retime_motion`): its motor profiles, and
    for the dynamics its pose rates and limb motion (``None`` unless asked for)."""

    joints: JointProfiles
    velocities: Array | None
    accelerations: Array | None
    limbs: LimbMotion | None


def retime_motion(base: PoseTrajectory, new_times: Array, *, poses: bool = True) -> RetimedMotion:
    """Joint profiles, pose rates and limb motion on a re-timed grid, by the chain rule in time.

    The scheduled motion is ``x(t(t'))`` with the same samples; with ``s_n = d^n t'/dt^n``
    (differentiated on the original grid) ``d/dt' = (1/s_1) d/dt``, so
    ``v' = v/s1``, ``a' = a/s1^2 - v s2/s1^3``,
    ``j' = j/s1^3 - 3 a s2/s1^4 - v s3/s1^4 + 3 v s2^2/s1^5``.
    The pose rates and the limb motion (for the torques) only when ``poses``.
    """
    i1, q2, q3 = _time_map(base, new_times)
    i2 = i1 * i1
    J = base.joints
    v, a, j = J.psi_dot, J.psi_ddot, J.psi_dddot
    pd = v * i1
    pdd = (a - v * q2) * i2
    pddd = (j - 3.0 * a * q2 - v * (q3 - 3.0 * q2 * q2)) * (i2 * i1)
    xv = xa = limbs = None
    if poses:
        xv, xa = _retimed_poses(base, i1, q2)
        limbs = _retimed_limbs(base.limbs, i1[:, 0], q2[:, 0])
    return RetimedMotion(JointProfiles(J.psi, pd, pdd, pddd), xv, xa, limbs)


def retime_profiles(
    base: PoseTrajectory, new_times: Array, *, poses: bool = True
) -> tuple[JointProfiles, Array | None, Array | None]:
    """Joint profiles and pose derivatives on a re-timed grid, by the chain rule in time
    (:func:`retime_motion`). Returns ``(joints, pose velocities, pose accelerations)``; the
    pose terms are ``None`` unless ``poses``.
    """
    m = retime_motion(base, new_times, poses=poses)
    return m.joints, m.velocities, m.accelerations


@dataclass(frozen=True)
class ScheduleResult:
    """Outcome of :func:`schedule`.

    Attributes
    ----------
    times : ndarray (N,)
        Scheduled time grid (s); ``times[-1] - times[0] == cycle_time``.
    ct : ndarray (N-1,)
        Per-step factor ``dt'_k / dt_k`` (the normalised ``C_t`` on the grid).
    critical_points : list of (t_i/T, A_i, B_i/T)
    original, scheduled : JointProfiles
        Motor profiles before (uniformly re-timed to ``cycle_time``) and after scheduling.
    peaks : dict of basis to PeakStats
        ``"acceleration"`` (max |psi_ddot|), and ``"torque"`` when dynamics were evaluated.
    rms : dict of basis to RmsStats
        RMS per motor of the same quantities.
    trajectory : PoseTrajectory
        The scheduled motion: the same poses on :attr:`times`.
    torque_original, torque_scheduled : ndarray (N, 4) or None
        Motor torques (N m) when dynamics were evaluated.
    limits : Limits
        Whether each motion keeps the torque and speed limits, and by how much not.
    status : ScheduleStatus
        ``ok`` for eq. 2's points; ``optimal``, ``improved`` or ``not_improved`` for
        ``critical_points="optimal"`` (:data:`SCHEDULE_MESSAGES`); ``message`` says more.
    optimizer : OptimizerInfo or None
        The optimiser's report (``critical_points="optimal"`` only).
    """

    times: Array
    ct: Array
    critical_points: list[CriticalPoint]
    cycle_time: float
    basis: str
    original: JointProfiles
    scheduled: JointProfiles
    peaks: dict[str, PeakStats]
    rms: dict[str, RmsStats]
    trajectory: PoseTrajectory
    limits: Limits
    torque_original: Array | None = None
    torque_scheduled: Array | None = None
    status: ScheduleStatus = ScheduleStatus.OK
    message: str = ""
    optimizer: OptimizerInfo | None = None

    @property
    def original_times(self) -> Array:
        """The unscheduled grid (N,), rebuilt from ``dt'_k = ct_k dt_k`` (s)."""
        t = self.times
        out = np.empty_like(t)
        out[0] = t[0]
        np.cumsum(np.diff(t) / self.ct, out=out[1:])
        out[1:] += t[0]
        return out

    @cached_property
    def pose_rates(self) -> tuple[Array, Array]:
        """Pose velocities and accelerations (N, 4) of the scheduled motion at :attr:`times`,
        by the chain rule in time (:func:`retime_poses`).

        Computed once: a schedule on the torque basis has them from its assembly (the
        scheduled torques need them); otherwise on first use, from :attr:`original_times`.
        """
        base = self.trajectory.with_times(self.original_times, check=False)
        return retime_poses(base, self.times)

    @property
    def cycle_time_error(self) -> float:
        """Relative error of the scheduled cycle time."""
        return abs(float(self.times[-1] - self.times[0]) - self.cycle_time) / self.cycle_time


def assemble_result(
    base: PoseTrajectory,
    new_times: Array,
    factor: Array,
    points: list[CriticalPoint],
    T: float,
    basis: str,
    P: PMCParameters,
    wrench: ArrayLike | None,
    tau0: Array | None,
    scheduled: JointProfiles,
    xv: Array | None,
    xa: Array | None,
    *,
    trajectory: PoseTrajectory,
    status: ScheduleStatus = ScheduleStatus.OK,
    message: str = "",
    optimizer: OptimizerInfo | None = None,
    limbs: LimbMotion | None = None,
) -> ScheduleResult:
    """The :class:`ScheduleResult` of a re-timing: peaks, RMS, torques and limits.

    ``scheduled, xv, xa`` (and ``limbs``, optional) are :func:`retime_motion` of ``base`` on
    ``new_times``; ``tau0`` the original torques (torque basis only). Shared by
    :func:`schedule` and the optimiser,
    so every scheduler reports the same quantities the same way.
    """
    original = base.joints
    use_torque = basis == "torque"
    tau1 = None
    if use_torque:
        assert tau0 is not None and xv is not None and xa is not None
        tau1 = inverse_dynamics(base.poses, xv, xa, P, wrench, check=False, limbs=limbs)
    # every per-motor peak (accelerations, speeds, torques; before and after) in one pass
    signals = [original.psi_ddot, scheduled.psi_ddot, original.psi_dot, scheduled.psi_dot]
    if use_torque:
        assert tau0 is not None and tau1 is not None
        signals += [tau0, tau1]
    pk = column_peaks(*signals)
    peaks = {"acceleration": peak_stats(original.psi_ddot, scheduled.psi_ddot, pk[0:2])}
    rms = {"acceleration": rms_stats(base.times, original.psi_ddot, new_times, scheduled.psi_ddot)}
    torques = None
    if use_torque:
        assert tau0 is not None and tau1 is not None
        peaks["torque"] = peak_stats(tau0, tau1, pk[4:6])
        rms["torque"] = rms_stats(base.times, tau0, new_times, tau1)
        torques = (tau0, tau1)
    t0, t1 = (pk[4], pk[5]) if use_torque else (None, None)
    limits = limits_of(
        P, (original.psi_dot, scheduled.psi_dot), torques, peaks=(pk[2], t0, pk[3], t1)
    )
    result = ScheduleResult(
        times=new_times,
        ct=factor,
        critical_points=points,
        cycle_time=T,
        basis=basis,
        original=original,
        scheduled=scheduled,
        peaks=peaks,
        rms=rms,
        trajectory=trajectory,
        torque_original=tau0,
        torque_scheduled=tau1,
        limits=limits,
        status=status,
        message=message,
        optimizer=optimizer,
    )
    if xv is not None and xa is not None:
        # the scheduled pose rates, as pose_rates would recompute them: kept for resample()
        result.__dict__["pose_rates"] = (xv, xa)
    return result
