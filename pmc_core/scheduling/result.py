"""The outcome of a schedule: the re-timed profiles and what they are judged by (peaks, RMS,
limit checks), built the same way by every scheduler (:func:`assemble_result`).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import cached_property
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..dynamics import inverse_dynamics
from ..errors import ParameterError
from ..kinematics import LimbMotion
from ..params import PMCParameters
from ..trajectory import JointProfiles, PoseTrajectory
from .archive import pack_arrays, unpack_arrays
from .chainrule import RetimedMotion, retime_motion, retime_poses, retime_profiles
from .ct import CriticalPoint
from .measures import (
    LimitCheck,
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
__all__ += ["ScheduleResult", "assemble_result"]  # the re-timing lives in .chainrule


Basis = Literal["torque", "acceleration"]
#: The signals a schedule can lower.
BASES: tuple[str, ...] = ("torque", "acceleration")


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

    def to_bytes(self) -> bytes:
        """The whole result as bytes (:mod:`pmc_core.scheduling.archive`): every array as its
        float64 bytes, every scalar in the JSON header, so that :meth:`from_bytes` restores
        it exactly, equal in every array bit for bit (its trajectory with the robot and, for
        a closed-form motion, its exact derivatives; its cached pose rates). An array two
        fields share is stored once. About ``430 N`` bytes (N samples)."""
        xv, xa = self.pose_rates
        arrays: dict[str, Array] = {}
        names: dict[int, str] = {}

        def put(name: str, value: Array | None) -> str | None:
            if value is None:
                return None
            if id(value) not in names:  # the scheduled psi is the original's, ...
                names[id(value)] = name
                arrays[name] = value
            return names[id(value)]

        refs = {"times": put("times", self.times), "ct": put("ct", self.ct)}
        for which in ("original", "scheduled"):
            for k, v in getattr(self, which).as_dict().items():
                refs[f"{which}.{k}"] = put(f"{which}.{k}", v)
        traj = self.trajectory
        refs["trajectory.times"] = put("trajectory.times", traj.times)
        refs["trajectory.poses"] = put("trajectory.poses", traj.poses)
        refs["torque_original"] = put("torque_original", self.torque_original)
        refs["torque_scheduled"] = put("torque_scheduled", self.torque_scheduled)
        refs["pose_rates.velocities"] = put("pose_rates.velocities", xv)
        refs["pose_rates.accelerations"] = put("pose_rates.accelerations", xa)
        source = traj.exact_source
        if source is not None:
            refs["exact.times"] = put("exact.times", source[0])
            for k, v in zip(("velocities", "accelerations", "jerks"), source[1], strict=True):
                refs[f"exact.{k}"] = put(f"exact.{k}", v)
        for kind, stats in (("peaks", self.peaks), ("rms", self.rms)):
            for basis, st in stats.items():
                refs[f"{kind}.{basis}.original"] = put(f"{kind}.{basis}.original", st.original)
                refs[f"{kind}.{basis}.scheduled"] = put(f"{kind}.{basis}.scheduled", st.scheduled)
        meta = {
            "format": "ScheduleResult",
            "refs": refs,
            "critical_points": [list(p) for p in self.critical_points],
            "cycle_time": self.cycle_time,
            "basis": self.basis,
            "reductions": {b: st.reduction for b, st in self.peaks.items()},
            "limits": asdict(self.limits),
            "params": traj.params.to_dict(),
            "status": str(self.status),
            "message": self.message,
            "optimizer": None if self.optimizer is None else asdict(self.optimizer),
        }
        return pack_arrays(meta, arrays)

    @classmethod
    def from_bytes(cls, data: bytes) -> ScheduleResult:
        """The result :meth:`to_bytes` wrote, restored exactly; its arrays are read-only.

        Raises
        ------
        ParameterError
            ``data`` is no archive of a :class:`ScheduleResult` (field ``data``).
        """
        meta, arrays = unpack_arrays(data)
        if meta.get("format") != "ScheduleResult":
            raise ParameterError("data: not the archive of a ScheduleResult", field="data")
        refs = meta["refs"]

        def get(name: str) -> Array | None:
            ref = refs.get(name)
            return None if ref is None else arrays[ref]

        def need(name: str) -> Array:
            ref = refs.get(name)
            if ref is None:
                raise ParameterError(f"data: no {name} in the archive", field="data")
            return arrays[ref]

        def profiles(which: str) -> JointProfiles:
            fields = ("psi", "psi_dot", "psi_ddot", "psi_dddot")
            return JointProfiles(*(need(f"{which}.{k}") for k in fields))

        params = PMCParameters.from_dict(meta["params"])
        times = need("trajectory.times")
        exact = get("exact.times")
        derivs = None
        if exact is not None:
            v, a, j = (need(f"exact.{k}") for k in ("velocities", "accelerations", "jerks"))
            derivs = (v, a, j)
        base = PoseTrajectory(
            times if exact is None else exact, need("trajectory.poses"), params,
            check_workspace=False, derivatives=derivs,
        )  # fmt: skip
        trajectory = base.with_times(times, check=False)  # as the scheduler made it
        limits = meta["limits"]
        result = cls(
            times=need("times"),
            ct=need("ct"),
            critical_points=[tuple(p) for p in meta["critical_points"]],
            cycle_time=float(meta["cycle_time"]),
            basis=meta["basis"],
            original=profiles("original"),
            scheduled=profiles("scheduled"),
            peaks={
                b: PeakStats(need(f"peaks.{b}.original"), need(f"peaks.{b}.scheduled"), r)
                for b, r in meta["reductions"].items()
            },
            rms={
                b: RmsStats(need(f"rms.{b}.original"), need(f"rms.{b}.scheduled"))
                for b in meta["reductions"]
            },
            trajectory=trajectory,
            limits=Limits(
                limits["tau_max"],
                limits["omega_max"],
                LimitCheck(**limits["original"]),
                LimitCheck(**limits["scheduled"]),
            ),  # fmt: skip
            torque_original=get("torque_original"),
            torque_scheduled=get("torque_scheduled"),
            status=ScheduleStatus(meta["status"]),
            message=meta["message"],
            optimizer=_optimizer(meta["optimizer"]),
        )
        result.__dict__["pose_rates"] = (
            need("pose_rates.velocities"),
            need("pose_rates.accelerations"),
        )
        return result


def _optimizer(info: dict[str, Any] | None) -> OptimizerInfo | None:
    if info is None:
        return None
    info = dict(info)
    lo, hi = info["ct_bounds"]
    info["ct_bounds"] = (lo, hi)
    return OptimizerInfo(**info)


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
