"""casadi expressions shared by the optimal C_t and the minimum cycle time.

Take the path parameter ``s`` to be the *original* time ``t``. A re-timing ``t'(t)`` with
``s1 = dt'/dt``, ``s2 = d^2t'/dt^2`` at each sample has ``s_dot = 1/s1`` and
``s_ddot = -s2/s1^3``, so the scheduled torque at sample ``k`` is

    tau_k = a_k (-s2_k / s1_k^3) + b_k / s1_k^2 + c_k + f_k / s1_k,

with ``a, b, c`` from **one** call of :func:`pmc_core.dynamics.path_coefficients` on the
original samples and ``f = b_motor psi_dot`` the viscous term (eq. 4, ``delta``); the motor
jerk follows the chain rule of :func:`pmc_core.scheduling.result.retime_profiles`.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse
from scipy.interpolate import BSpline

from ..dynamics import path_coefficients
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .result import Basis

Array = NDArray[np.float64]

__all__ = [
    "SPLINE_DEGREE",
    "IPOPT_SUCCESS",
    "IPOPT_BUDGET",
    "ipopt_outcome",
    "casadi_sparse",
    "spline_basis",
    "retiming_coefficients",
    "motor_torque_expr",
    "motor_jerk_expr",
]


#: Degree of the spline form (cubic: C_t is C^2, the motor jerk stays continuous).
SPLINE_DEGREE = 3
IPOPT_SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
#: IPOPT's return status when its iteration budget (``max_iter``) ran out.
IPOPT_BUDGET = "Maximum_Iterations_Exceeded"


def ipopt_outcome(ret: str, iterations: int, max_iterations: int, solver: str = "IPOPT") -> str:
    """``"<solver> <status> after <n> iterations"`` (IPOPT's status strings, which the
    interior point of :mod:`pmc_core.scheduling.ipm` shares), naming the budget when it ran
    out."""
    msg = f"{solver} {ret} after {iterations} iterations"
    if ret == IPOPT_BUDGET:
        msg += f" (the iteration budget max_iterations={max_iterations} ran out)"
    return msg


def casadi_sparse(m: sparse.spmatrix) -> ca.DM:
    c = sparse.csc_matrix(m)
    c.sort_indices()
    sp = ca.Sparsity(c.shape[0], c.shape[1], c.indptr.tolist(), c.indices.tolist())
    return ca.DM(sp, c.data)


def spline_basis(t: Array, T: float, knots: int, breaks: Array | None = None) -> Array:
    """Clamped B-spline design matrix (len(t), knots) of degree :data:`SPLINE_DEGREE`, on the
    breakpoints ``breaks`` (``knots - SPLINE_DEGREE + 1`` increasing values from 0 to ``T``;
    default uniform)."""
    d = SPLINE_DEGREE
    inner = np.linspace(0.0, T, knots - d + 1) if breaks is None else np.asarray(breaks)
    kv = np.r_[np.zeros(d), inner, np.full(d, T)]
    return BSpline.design_matrix(np.clip(t, 0.0, T), kv, d).toarray()


def retiming_coefficients(
    base: PoseTrajectory, P: PMCParameters, wrench: ArrayLike | None, basis: Basis
) -> tuple[Array, Array, Array, Array]:
    """``(a, b, c, f)`` (N, 4) with ``y = a (-s2/s1^3) + b/s1^2 + c + f/s1`` (module doc)."""
    J = base.joints
    if basis == "acceleration":  # psi_ddot' = v (-s2/s1^3) + psi_ddot / s1^2
        z = np.zeros_like(J.psi_dot)
        return J.psi_dot, J.psi_ddot, z, z
    a, b, c = path_coefficients(
        base.poses, base.velocities, base.accelerations, P, wrench, check=False
    )
    return a, b, c, P.b_motor * J.psi_dot


def motor_torque_expr(
    abcf: tuple[Array, ...], s1: Any, s2: Any, scale: Any, rows: NDArray[np.intp] | None = None
) -> Any:
    """Casadi ``tau / scale`` (n, 4) on the re-timed grid: with ``d/dt' = (1/s1) d/dt``,
    ``tau = a (-s2 / s1^3) + b / s1^2 + c + f / s1`` (``a..f`` the path coefficients on the
    original grid, ``f`` the viscous term); only at the samples ``rows`` when given (then
    ``s1, s2`` are those rows')."""
    a, b, c, f = abcf if rows is None else (v[rows] for v in abcf)
    i1 = 1.0 / s1
    I1 = ca.repmat(i1, 1, 4)
    return (
        ca.DM(a) * ca.repmat(-s2 * i1**3, 1, 4) + ca.DM(b) * I1**2 + ca.DM(c) + ca.DM(f) * I1
    ) / scale


def motor_jerk_expr(
    J: Any, jerk0: float, s1: Any, s2: Any, s3: Any, rows: NDArray[np.intp] | None = None
) -> Any:
    """Casadi motor jerk / ``jerk0`` (n, 4) on the re-timed grid (the chain rule of
    :func:`pmc_core.scheduling.retime_profiles`); only at the samples ``rows`` when given."""
    sel = slice(None) if rows is None else rows
    i1 = 1.0 / s1
    q2 = ca.repmat(s2 * i1, 1, 4)
    q3 = ca.repmat(s3 * i1, 1, 4)
    return (
        ca.DM(J.psi_dddot[sel] / jerk0)
        - 3.0 * ca.DM(J.psi_ddot[sel] / jerk0) * q2
        - ca.DM(J.psi_dot[sel] / jerk0) * (q3 - 3.0 * q2**2)
    ) * ca.repmat(i1, 1, 4) ** 3
