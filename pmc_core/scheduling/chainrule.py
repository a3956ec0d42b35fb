"""Re-timing a motion by the chain rule in time: the pose rates, limb motion and motor profiles
of ``x(t(t'))`` from those of ``x(t)``, with ``s_n = d^n t'/dt^n`` of the time map."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import SchedulingError
from ..kinematics import LimbMotion
from ..trajectory import JointProfiles, PoseTrajectory

__all__ = ["RetimedMotion", "retime_motion", "retime_poses", "retime_profiles"]

Array = NDArray[np.float64]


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
    v = base.velocities
    xa = v * q2  # (a - v q2) / s1^2, in place: the same operations, one (N, 4) temporary less
    np.subtract(base.accelerations, xa, out=xa)
    xa *= i1 * i1
    return v * i1, xa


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
    # pdd = (a - v q2) i2 and pddd = (j - 3 a q2 - v (q3 - 3 q2^2)) i2 i1, in place: the
    # same operations, two (N, 4) buffers instead of seven temporaries
    pdd = v * q2
    np.subtract(a, pdd, out=pdd)
    pdd *= i2
    pddd = 3.0 * a
    pddd *= q2
    np.subtract(j, pddd, out=pddd)
    pddd -= v * (q3 - 3.0 * q2 * q2)
    pddd *= i2 * i1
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
