"""The spline form's design matrix, the path coefficients of a re-timing and the solvers'
status vocabulary: what the optimal C_t and the minimum cycle time share, without casadi.

Take the path parameter ``s`` to be the *original* time ``t``. A re-timing ``t'(t)`` with
``s1 = dt'/dt``, ``s2 = d^2t'/dt^2`` at each sample has ``s_dot = 1/s1`` and
``s_ddot = -s2/s1^3``, so the scheduled torque at sample ``k`` is

    tau_k = a_k (-s2_k / s1_k^3) + b_k / s1_k^2 + c_k + f_k / s1_k,

with ``a, b, c`` from **one** call of :func:`pmc_core.dynamics.path_coefficients` on the
original samples and ``f = b_motor psi_dot`` the viscous term (eq. 4, ``delta``):
:func:`retiming_coefficients`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse
from scipy.interpolate import BSpline
from scipy.linalg import LinAlgError, solveh_banded

from ..dynamics import path_coefficients
from ..params import PMCParameters
from ..trajectory import PoseTrajectory
from .ct import CriticalPoint
from .result import Basis

Array = NDArray[np.float64]

__all__ = [
    "IPOPT_BUDGET",
    "IPOPT_SUCCESS",
    "SPLINE_DEGREE",
    "Solved",
    "ipopt_outcome",
    "retiming_coefficients",
    "spline_basis",
    "spline_fit",
]

#: A form's solve: ``(factor per step, critical points, status, iterations, model peak,
#: solver, the form's fields of OptimizerInfo)``.
Solved = tuple[Array, list[CriticalPoint], str, int, float, str, dict[str, Any]]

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


def spline_fit(design: Array, values: Array) -> Array:
    """Least-squares coefficients of a spline ``design @ w ~ values``: the banded normal
    equations (the design has :data:`SPLINE_DEGREE` + 1 basis functions per row), numpy's
    least-norm fit when they are singular (more coefficients than the rows resolve).

    ``design.T @ design`` as a dense product let OpenBLAS start threads, which then spin on
    the other core through the solve that follows (a loaded 2-core machine: +60 % wall)."""
    Bs = sparse.csr_matrix(design)
    gram = (Bs.T @ Bs).toarray()
    band = np.zeros((SPLINE_DEGREE + 1, gram.shape[0]))
    for d in range(SPLINE_DEGREE + 1):  # upper form: band[deg - d, j] = gram[j - d, j]
        band[SPLINE_DEGREE - d, d:] = np.diagonal(gram, d)
    try:
        return np.asarray(solveh_banded(band, Bs.T @ values, check_finite=False))
    except LinAlgError:
        return np.asarray(np.linalg.lstsq(design, values, rcond=None)[0])
