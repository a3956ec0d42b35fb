"""Per-C-drive LQR in normalised variables (paper eq. 10-17, docs/model.md section 7).

Model of each C-drive (eq. 10): ``M* psi_ddot + D* psi_dot = tau`` on its two motors, with
``M*`` that drive's 2x2 block of the 11-body motor-space inertia ``I(psi)`` at one design pose
(the cycle's mid pose, see :func:`design_pose`) and ``D* = b_motor * 1``. In the normalised
state ``sigma = blockdiag(J_p, J_v) [psi; psi_dot]`` (eq. 9) the model is
``sigma_dot = A sigma + B tau`` (eq. 12) with, in the order ``[sigma_p (4); sigma_v (4)]``,

``A = [[0, 2 pi f 1], [0, -J_v M^-1 D J_v^-1]]``, ``B = [[0], [J_v M^-1]]``,

``M = blockdiag(M*_1, M*_2)``. The error ``e = sigma - sigma_d`` obeys ``e_dot = A e + B v``,
``v = tau - tau_d`` (eq. 13); the gain ``K = R^-1 (B^T P + N^T)`` (eq. 15) minimises eq. 14,
``P`` solving the CARE of eq. 16 (``scipy.linalg.solve_continuous_are``). Each drive gets its
own LQR: the CARE is solved per drive on its 4 states and 2 inputs, and ``K`` (4 x 8) is
block-structured. ``Q``, ``R`` and ``N`` therefore must not couple the two drives.

Control law (eq. 17): ``tau = K (sigma_d - sigma) + tau_d`` with ``tau_d`` the inverse
dynamics of the desired motion (docs/model.md section 3).

Default weights (in the homogeneous m/s units of ``sigma``): ``Q = diag(Q_P 1_4, Q_V 1_4)``,
``R = R_TAU 1_4``, ``N = 0`` (:data:`DEFAULT_Q_P`, :data:`DEFAULT_Q_V`, :data:`DEFAULT_R`).
Because ``sigma_p`` scales with ``f``, the same weights give a stiffer loop in motor units at
higher cycle frequency; that is the paper's normalisation at work.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from ..dynamics import mass_matrix
from ..errors import DimensionError, ParameterError
from ..params import DEFAULT_PARAMETERS, PMCParameters
from .normalized import check_frequency, position_matrix, velocity_matrix

__all__ = [
    "DEFAULT_Q_P",
    "DEFAULT_Q_V",
    "DEFAULT_R",
    "DRIVE_INDICES",
    "design_pose",
    "drive_inertia",
    "state_space",
    "default_weights",
    "care_residual",
    "solve_lqr",
    "LQRDesign",
    "design_lqr",
]

Array = NDArray[np.float64]

#: State weight on each ``sigma_p`` component ((m/s)^-2).
DEFAULT_Q_P = 1.0e6
#: State weight on each ``sigma_v`` component ((m/s)^-2).
DEFAULT_Q_V = 1.0e2
#: Control weight on each motor torque ((N m)^-2).
DEFAULT_R = 1.0
#: Motor indices of C-drive 1 and 2 in ``psi`` (``sigma_p`` and ``sigma_v`` follow the same order).
DRIVE_INDICES: tuple[tuple[int, int], tuple[int, int]] = ((0, 1), (2, 3))


def design_pose(trajectory_poses: ArrayLike) -> Array:
    """Default design pose of a general trajectory: its middle sample ``poses[N // 2]``.

    For the Adept cycle docs/model.md prescribes the mid pose of the path, ``adept_pose(0.5)``
    (``s = 0.5``, lifted), which the sweep and the service pass explicitly; the middle *time*
    sample of the Adept cycle is the far end B of the go leg.
    """
    x = np.asarray(trajectory_poses, dtype=float)
    if x.ndim != 2 or x.shape[1] != 4:
        raise DimensionError("poses", "(N, 4)", x.shape)
    return x[x.shape[0] // 2].copy()


def drive_inertia(pose: ArrayLike, params: PMCParameters | None = None) -> Array:
    """``M*`` of each C-drive: its 2x2 block of ``I(psi)`` at ``pose`` (eq. 10), shape (2, 2, 2)."""
    x = np.asarray(pose, dtype=float).reshape(1, 4)
    I = np.asarray(mass_matrix(x, params)).reshape(4, 4)
    return np.stack([I[np.ix_(ix, ix)] for ix in DRIVE_INDICES])


def state_space(
    M_star: ArrayLike, frequency: float, params: PMCParameters | None = None
) -> tuple[Array, Array]:
    """``A`` (8, 8) and ``B`` (8, 4) of eq. 12 for the two decoupled drive models.

    Parameters
    ----------
    M_star : array_like, shape (2, 2, 2)
        Inertia block of each drive (kg m^2), from :func:`drive_inertia`.
    frequency : float
        Cycle frequency ``f`` (Hz).
    """
    P = DEFAULT_PARAMETERS if params is None else params
    Ms = np.asarray(M_star, dtype=float)
    if Ms.shape != (2, 2, 2):
        raise DimensionError("M_star", "(2, 2, 2)", Ms.shape)
    M = scipy.linalg.block_diag(Ms[0], Ms[1])
    Minv = np.linalg.inv(M)
    D = P.b_motor * np.eye(4)
    Jp, Jv = position_matrix(frequency, P), velocity_matrix(P)
    S = scipy.linalg.block_diag(Jp, Jv)
    A_psi = np.zeros((8, 8))
    A_psi[:4, 4:] = np.eye(4)
    A_psi[4:, 4:] = -Minv @ D
    B_psi = np.vstack((np.zeros((4, 4)), Minv))
    A = S @ A_psi @ np.linalg.inv(S)
    B = S @ B_psi
    return A, B


def default_weights() -> tuple[Array, Array, Array]:
    """``Q`` (8, 8), ``R`` (4, 4), ``N`` (8, 4) defaults of the module docstring."""
    Q = np.diag([DEFAULT_Q_P] * 4 + [DEFAULT_Q_V] * 4)
    return Q, DEFAULT_R * np.eye(4), np.zeros((8, 4))


def _drive_states(i: int) -> list[int]:
    a, b = DRIVE_INDICES[i]
    return [a, b, 4 + a, 4 + b]


def _check_weights(
    Q: ArrayLike | None, R: ArrayLike | None, N: ArrayLike | None
) -> tuple[Array, Array, Array]:
    Q0, R0, N0 = default_weights()
    out = []
    for name, val, ref in (("Q", Q, Q0), ("R", R, R0), ("N", N, N0)):
        m = ref if val is None else np.asarray(val, dtype=float)
        if m.shape != ref.shape:
            raise DimensionError(name, str(ref.shape), m.shape)
        if not np.isfinite(m).all():
            raise ParameterError(f"{name}: entries must be finite", field=name)
        out.append(m)
    Qm, Rm, Nm = out
    if not np.allclose(Qm, Qm.T, rtol=0.0, atol=1e-12 * max(1.0, np.abs(Qm).max())):
        raise ParameterError("Q: must be symmetric", field="Q")
    if not np.allclose(Rm, Rm.T, rtol=0.0, atol=1e-12 * max(1.0, np.abs(Rm).max())):
        raise ParameterError("R: must be symmetric", field="R")
    if np.linalg.eigvalsh(Rm).min() <= 0.0:
        raise ParameterError("R: must be positive definite", field="R")
    s1, s2 = _drive_states(0), _drive_states(1)
    u1, u2 = list(DRIVE_INDICES[0]), list(DRIVE_INDICES[1])
    for name, m, rows, cols in (
        ("Q", Qm, (s1, s2), (s2, s1)),
        ("R", Rm, (u1, u2), (u2, u1)),
        ("N", Nm, (s1, s2), (u2, u1)),
    ):
        for r_, c_ in zip(rows, cols, strict=True):
            if np.any(m[np.ix_(r_, c_)] != 0.0):
                raise ParameterError(
                    f"{name}: entries coupling C-drive 1 and C-drive 2 must be zero "
                    "(one LQR per drive, docs/model.md section 7)",
                    field=name,
                )
    # the cost must be positive semidefinite: [[Q, N], [N^T, R]] >= 0
    big = np.block([[Qm, Nm], [Nm.T, Rm]])
    if np.linalg.eigvalsh(0.5 * (big + big.T)).min() < -1e-9 * max(1.0, np.abs(big).max()):
        raise ParameterError("Q, R, N: [[Q, N], [N^T, R]] must be positive semidefinite", field="Q")
    return Qm, Rm, Nm


def care_residual(A: Array, B: Array, Q: Array, R: Array, N: Array, P: Array) -> float:
    """Relative Frobenius residual of eq. 16, ``||res|| / (||A^T P|| + ||P A|| + ||Q|| + ||G||)``.

    ``G = (P B + N) R^-1 (B^T P + N^T)``; the denominator is the size of the terms that cancel.
    """
    PBN = P @ B + N
    G = PBN @ np.linalg.solve(R, PBN.T)
    res = A.T @ P + P @ A - G + Q
    scale = np.linalg.norm(A.T @ P) + np.linalg.norm(P @ A) + np.linalg.norm(Q) + np.linalg.norm(G)
    return float(np.linalg.norm(res) / scale)


def solve_lqr(
    A: ArrayLike, B: ArrayLike, Q: ArrayLike, R: ArrayLike, N: ArrayLike | None = None
) -> tuple[Array, Array]:
    """``(K, P)`` of eq. 15-16 for one system (``scipy.linalg.solve_continuous_are``)."""
    A_, B_, Q_, R_ = (np.asarray(a, dtype=float) for a in (A, B, Q, R))
    N_ = np.zeros((A_.shape[0], B_.shape[1])) if N is None else np.asarray(N, dtype=float)
    try:
        P = scipy.linalg.solve_continuous_are(A_, B_, Q_, R_, s=N_)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ParameterError(
            f"Q, R, N: the CARE has no stabilising solution ({exc})", field="Q"
        ) from exc
    K = np.linalg.solve(R_, B_.T @ P + N_.T)
    return K, P


@dataclass(frozen=True)
class LQRDesign:
    """An LQR design of both C-drives (eq. 12-16).

    Attributes
    ----------
    frequency : float
        ``f`` used in the normalisation (Hz).
    pose : ndarray (4,)
        Design pose at which ``M*`` was taken.
    M_star : ndarray (2, 2, 2)
        Inertia block of each drive (kg m^2).
    A, B : ndarray (8, 8), (8, 4)
        Eq. 12, states ``[sigma_p; sigma_v]``.
    Q, R, N : ndarray (8, 8), (4, 4), (8, 4)
    P : ndarray (8, 8)
        CARE solution (block-structured, one block per drive).
    K : ndarray (4, 8)
        Gain of eq. 15; ``tau = K (sigma_d - sigma) + tau_d`` (eq. 17).
    closed_loop_poles : ndarray (8,) complex
        Eigenvalues of ``A - B K`` (1/s).
    residual : float
        :func:`care_residual` of ``P`` on the full 8-state system.
    """

    frequency: float
    pose: Array
    M_star: Array
    A: Array
    B: Array
    Q: Array
    R: Array
    N: Array
    P: Array
    K: Array
    closed_loop_poles: NDArray[np.complex128]
    residual: float

    def drive_poles(self, drive: int) -> NDArray[np.complex128]:
        """Closed-loop poles of one drive's 4-state loop (drive 0 or 1)."""
        s = _drive_states(drive)
        Acl = (self.A - self.B @ self.K)[np.ix_(s, s)]
        return np.asarray(np.linalg.eigvals(Acl), dtype=complex)


def design_lqr(
    frequency: float,
    params: PMCParameters | None = None,
    *,
    pose: ArrayLike,
    Q: ArrayLike | None = None,
    R: ArrayLike | None = None,
    N: ArrayLike | None = None,
) -> LQRDesign:
    """Design the two per-drive LQRs (eq. 10-16) at ``pose`` for cycle frequency ``f``.

    Parameters
    ----------
    frequency : float
        Cycle frequency ``f`` (Hz) of the normalisation (eq. 6-8).
    params : PMCParameters, optional
        The controller's model of the robot.
    pose : array_like, shape (4,)
        Design pose for ``M*`` (see :func:`design_pose`).
    Q, R, N : array_like, optional
        Weights (8, 8), (4, 4) and cross term (8, 4) of eq. 14-16 on ``[sigma_p; sigma_v]``;
        defaults :func:`default_weights`. They must not couple the two drives.

    Raises
    ------
    ParameterError
        Bad weights, or no stabilising CARE solution.
    """
    P_ = DEFAULT_PARAMETERS if params is None else params
    f = check_frequency(frequency)
    x = np.asarray(pose, dtype=float)
    if x.shape != (4,):
        raise DimensionError("pose", "(4,)", x.shape)
    Qm, Rm, Nm = _check_weights(Q, R, N)
    M_star = drive_inertia(x, P_)
    A, B = state_space(M_star, f, P_)
    K = np.zeros((4, 8))
    Pm = np.zeros((8, 8))
    for d in (0, 1):
        s, u = _drive_states(d), list(DRIVE_INDICES[d])
        Kd, Pd = solve_lqr(
            A[np.ix_(s, s)], B[np.ix_(s, u)], Qm[np.ix_(s, s)], Rm[np.ix_(u, u)], Nm[np.ix_(s, u)]
        )
        K[np.ix_(u, s)] = Kd
        Pm[np.ix_(s, s)] = Pd
    poles = np.asarray(np.linalg.eigvals(A - B @ K), dtype=complex)
    res = care_residual(A, B, Qm, Rm, Nm, Pm)
    return LQRDesign(f, x.copy(), M_star, A, B, Qm, Rm, Nm, Pm, K, poles, res)
