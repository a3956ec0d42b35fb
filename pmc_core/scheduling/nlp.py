"""casadi expressions shared by the optimal C_t's eq. 2 form and the minimum cycle time
(with the casadi-free helpers of :mod:`.splines`, re-exported).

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
from numpy.typing import NDArray
from scipy import sparse

from .splines import (
    IPOPT_BUDGET,
    IPOPT_SUCCESS,
    SPLINE_DEGREE,
    ipopt_outcome,
    retiming_coefficients,
    spline_basis,
)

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


def casadi_sparse(m: sparse.spmatrix) -> ca.DM:
    c = sparse.csc_matrix(m)
    c.sort_indices()
    sp = ca.Sparsity(c.shape[0], c.shape[1], c.indptr.tolist(), c.indices.tolist())
    return ca.DM(sp, c.data)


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
