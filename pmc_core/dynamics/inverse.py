"""Inverse and forward dynamics of the 11-body model (paper eq. 4a): motor torques from a
motion, motor or pose accelerations from torques, and the bias forces.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError
from ..kinematics import TWO_PI, LimbMotion, limb_motion
from ..params import PMCParameters, or_default
from ..trajectory import PoseTrajectory
from .inputs import broadcast_rows, pose_state, wrench_force
from .model import mass_matrix
from .noc import LIMB_SIGN, noc_torques

Array = NDArray[np.float64]

__all__ = [
    "inverse_dynamics",
    "motor_torques",
    "bias_forces",
    "forward_dynamics",
    "solve_pose_accelerations",
    "pose_accelerations",
]


def inverse_dynamics(
    poses: ArrayLike,
    velocities: ArrayLike,
    accelerations: ArrayLike,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    check: bool = True,
    gravity: bool = True,
    friction: bool = True,
    coulomb: float = 0.0,
    limbs: LimbMotion | None = None,
) -> Array:
    """Motor torques of the 11-body model, ``tau = I psi_ddot + C psi_dot - gamma - eta - delta``.

    Parameters
    ----------
    poses, velocities, accelerations : array_like, shape (N, 4) or (4,)
        ``x, x_dot, x_ddot`` of the peppermill, ``[xc, yc, zc, phi]`` and derivatives (SI);
        a single row broadcasts against N.
    params : PMCParameters, optional
    wrench : array_like, shape (6,) or (N, 6), optional
        ``[n_x, n_y, n_z, f_x, f_y, f_z]`` applied on the peppermill at C, world frame (N m, N).
    check : bool
        Validate the workspace and the shapes first.
    gravity, friction : bool
        Include ``gamma`` / ``delta``.
    coulomb : float
        Coulomb friction torque magnitude per motor (N m), smoothed as
        ``coulomb * tanh(psi_dot / COULOMB_SPEED)``; default 0 (docs/model.md: off).
    limbs : LimbMotion, optional
        :func:`pmc_core.kinematics.limb_states` of these (N, 4) states, when the caller has
        it (the joint profiles of the same state need it too): the elbow geometry and rates
        are then not computed again.

    Returns
    -------
    ndarray, shape (N, 4) (or (4,) for single-row inputs)
        ``[tau_1L, tau_1R, tau_2L, tau_2R]`` (N m).

    References
    ----------
    Paper eq. 4a-4c and eq. 5 (NOC). The projected-acceleration evaluation is in
    :mod:`pmc_core.dynamics.noc`.
    """
    P = or_default(params)
    x, xd, xdd, single = pose_state(poses, velocities, accelerations, P, check)
    if not np.isfinite(coulomb) or coulomb < 0:
        raise ParameterError(f"coulomb: must be >= 0, got {coulomb}", field="coulomb")
    fext = wrench_force(wrench, x.shape[0])
    tau = noc_torques(
        x, xd, xdd, P, P.g if gravity else 0.0, fext, friction, float(coulomb), limbs=limbs
    )
    return tau[0] if single else tau


def motor_torques(
    trajectory: PoseTrajectory,
    *,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    coulomb: float = 0.0,
) -> Array:
    """Motor torques (N, 4) along a :class:`PoseTrajectory` (its pose derivatives).

    On the trajectory's own robot the limb motion is the one of its joint profiles
    (:attr:`PoseTrajectory.limbs`, computed once for both).
    """
    P = trajectory.params if params is None else params
    return inverse_dynamics(
        trajectory.poses,
        trajectory.velocities,
        trajectory.accelerations,
        P,
        wrench,
        check=False,
        coulomb=coulomb,
        limbs=trajectory.limbs if P is trajectory.params else None,
    )


def _psi_ddot_bias(x: Array, xd: Array, P: PMCParameters) -> Array:
    """``J_dot x_dot``: motor accelerations at ``x_ddot = 0`` (N, 4)."""
    k = P.q / TWO_PI
    X, Xd = x.T, xd.T
    kk = np.array([[-k], [k]])
    zero = np.zeros_like(X[:2])
    L = limb_motion(
        X[1::-1],
        X[2] + kk * X[3],
        Xd[1::-1],
        Xd[2] + kk * Xd[3],
        zero,
        zero,
        None,
        None,
        P,
        angle=False,
    )
    t = (P.G * LIMB_SIGN * L.g_dd).T  # psi_L, psi_R = +-A u_ddot + G theta_ddot, u_ddot = 0
    return np.column_stack((t[:, 0], t[:, 0], t[:, 1], t[:, 1]))


def bias_forces(
    poses: ArrayLike,
    velocities: ArrayLike,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    check: bool = True,
    gravity: bool = True,
    friction: bool = True,
    coulomb: float = 0.0,
) -> Array:
    """``C psi_dot - gamma - eta - delta`` (N, 4), so ``tau = I psi_ddot + bias`` (eq. 4a)."""
    P = or_default(params)
    x, xd, _, single = pose_state(poses, velocities, None, P, check)
    fext = wrench_force(wrench, x.shape[0])
    tau0 = noc_torques(
        x, xd, np.zeros_like(x), P, P.g if gravity else 0.0, fext, friction, float(coulomb)
    )
    out = tau0 - np.einsum("nij,nj->ni", mass_matrix(x, P, check=False), _psi_ddot_bias(x, xd, P))
    return out[0] if single else out


def _solve(M: Array, b: Array) -> Array:
    return np.asarray(np.linalg.solve(M, b[..., None])[..., 0], dtype=np.float64)


def forward_dynamics(
    poses: ArrayLike,
    velocities: ArrayLike,
    torques: ArrayLike,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    check: bool = False,
    coulomb: float = 0.0,
) -> Array:
    """Motor accelerations ``psi_ddot = I^-1 (tau - C psi_dot + gamma + eta + delta)``, (N, 4).

    Parameters
    ----------
    poses, velocities : array_like, shape (N, 4) or (4,)
        Pose-space state ``x, x_dot``.
    torques : array_like, shape (N, 4) or (4,)
        Motor torques (N m).
    """
    P = or_default(params)
    x, xd, _, single = pose_state(poses, velocities, None, P, check)
    tau = broadcast_rows(torques, "torques", x.shape[0])
    fext = wrench_force(wrench, x.shape[0])
    tau0 = noc_torques(x, xd, np.zeros_like(x), P, P.g, fext, True, float(coulomb))
    out = _solve(mass_matrix(x, P, check=False), tau - tau0) + _psi_ddot_bias(x, xd, P)
    return out[0] if single else out


def solve_pose_accelerations(
    x: Array,
    xd: Array,
    tau: Array,
    P: PMCParameters,
    fext: Array | None,
    coulomb: float = 0.0,
    friction: bool = True,
) -> Array:
    """Solve ``A(x) x_ddot = tau - tau(x, x_dot, 0)`` with ``A = I J`` (the x_ddot -> tau map).

    ``tau`` is affine in ``x_ddot``, and at ``x_dot = 0`` without gravity its linear part alone:
    one fast-path batch of 5N rows gives ``tau(x, x_dot, 0)`` and the four columns of ``A``.
    """
    n = x.shape[0]
    X = np.concatenate([x] * 5)
    V = np.zeros((5 * n, 4))
    V[:n] = xd
    Acc = np.zeros((5 * n, 4))
    for j in range(4):
        Acc[(j + 1) * n : (j + 2) * n, j] = 1.0
    grav = np.zeros(5 * n)
    grav[:n] = P.g
    fe = None
    if fext is not None:
        fe = np.zeros((5 * n, 4))
        fe[:n] = fext
    out = noc_torques(X, V, Acc, P, grav, fe, friction, coulomb)
    A = out[n:].reshape(4, n, 4).transpose(1, 2, 0)  # A[n, motor, pose coordinate]
    return _solve(A, tau - out[:n])


def pose_accelerations(
    poses: ArrayLike,
    velocities: ArrayLike,
    torques: ArrayLike,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    check: bool = False,
    coulomb: float = 0.0,
    friction: bool = True,
) -> Array:
    """Pose accelerations ``x_ddot`` (N, 4) under motor torques.

    Solves ``(I J) x_ddot = tau - tau(x, x_dot, 0)``, since ``psi_ddot = J x_ddot + J_dot x_dot``.
    """
    P = or_default(params)
    x, xd, _, single = pose_state(poses, velocities, None, P, check)
    tau = broadcast_rows(torques, "torques", x.shape[0])
    out = solve_pose_accelerations(
        x, xd, tau, P, wrench_force(wrench, x.shape[0]), float(coulomb), friction
    )
    return out[0] if single else out
