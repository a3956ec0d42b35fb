"""The 11-body dynamics model of the PMC: inverse and forward dynamics (paper eq. 4-5).

Bodies (docs/model.md section 3): screws 1L, 1R, 2L, 2R; arms 1, 2; forearms 1, 2; nuts 1, 2;
the peppermill. Motor torques follow the natural orthogonal complement (NOC, eq. 4a-4c)

    tau = I(psi) psi_ddot + C(psi, psi_dot) psi_dot - gamma - eta - delta,
    I = sum_i T_i^T M_i T_i,   C = sum_i (T_i^T M_i T_i_dot + T_i^T W_i M_i T_i),

with ``T_i = dt_i / dpsi_dot`` the twist-shaping matrix of body ``i`` (twist
``t_i = [omega_i; v_i]`` at its centre of mass), ``delta = -b_motor psi_dot`` (viscous, plus an
optional smoothed Coulomb term) and ``eta`` from a wrench ``[n; f]`` on the peppermill at C.

Modules: :mod:`~pmc_core.dynamics.noc` (the loop-free fast path every torque goes through),
:mod:`~pmc_core.dynamics.model` (the explicit ``T_i``, ``I`` and the energy, against which the
tests check the fast path), :mod:`~pmc_core.dynamics.inverse` (torques from motions and back),
:mod:`~pmc_core.dynamics.path` (``a(s), b(s), c(s)`` along a path) and
:mod:`~pmc_core.dynamics.integrate` (open-loop simulation).
"""

from .integrate import OpenLoopResult, rk4_step, simulate
from .inverse import (
    bias_forces,
    forward_dynamics,
    inverse_dynamics,
    motor_torques,
    pose_accelerations,
)
from .model import BODY_NAMES, energy, inertia_dyads, mass_matrix, twist_shaping, twist_shaping_rate
from .noc import COULOMB_SPEED
from .path import path_coefficients

__all__ = [
    "BODY_NAMES",
    "COULOMB_SPEED",
    "OpenLoopResult",
    "bias_forces",
    "energy",
    "forward_dynamics",
    "inertia_dyads",
    "inverse_dynamics",
    "mass_matrix",
    "motor_torques",
    "path_coefficients",
    "pose_accelerations",
    "rk4_step",
    "simulate",
    "twist_shaping",
    "twist_shaping_rate",
]
