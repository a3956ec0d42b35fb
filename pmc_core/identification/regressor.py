"""The base parameters of the 11-body model and its regressor ``tau = Y theta``
(docs/model.md section 3.5).

The torque of :func:`pmc_core.inverse_dynamics` is linear in the nine lumped constants of
:data:`pmc_core.dynamics.noc.LUMPED_NAMES`; two of their columns are exact combinations of
the others, which leaves seven **base parameters** (:data:`BASE_NAMES`):

- ``m_drive = m_arm + 2 (2 pi / p)^2 J_screw``: the mass a C-drive's translation ``u_i``
  moves, with its two screws' inertia reflected through the pitch;
- ``I_drive = I_arm + m_arm c_arm^2 + 2 G^2 J_screw``: the inertia its rotation ``theta_i``
  moves about the drive axis, with the screws reflected through the gear;
- ``mc_arm = m_arm c_arm``: the arm's first moment (its weight's lever);
- ``m_forearm``;
- ``m_C = m_pm + payload + 2 m_nut``: the mass moving with C (the nuts translate with it);
- ``I_C = I_pm + 2 (q / 2 pi)^2 m_nut``: the inertia of the turn ``phi`` (the nuts' opposite
  vertical motion ``+-q phi / 2 pi`` looks like a rotation);
- ``b_motor``.

The columns of ``Y`` are the model's own torques with one lumped constant 1 and the others 0
(gravity included; the model is exactly linear in them), so ``Y theta`` equals
:func:`pmc_core.inverse_dynamics` to rounding.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..dynamics.inputs import pose_state
from ..dynamics.noc import LUMPED_NAMES, lumped_parameters, noc_torques
from ..kinematics import TWO_PI, forward_kinematics, jacobian, joint_derivatives
from ..params import PMCParameters, or_default

Array = NDArray[np.float64]

__all__ = [
    "BASE_NAMES",
    "BASE_UNITS",
    "base_matrix",
    "base_parameters",
    "base_vector",
    "motor_regressor",
    "motor_to_pose",
    "parameters_from_base",
    "regressor",
    "split_arm",
]

#: The base parameters, in the column order of :func:`regressor`.
BASE_NAMES: tuple[str, ...] = (
    "m_drive",
    "I_drive",
    "mc_arm",
    "m_forearm",
    "m_C",
    "I_C",
    "b_motor",
)

#: SI unit of each base parameter.
BASE_UNITS: dict[str, str] = {
    "m_drive": "kg",
    "I_drive": "kg*m^2",
    "mc_arm": "kg*m",
    "m_forearm": "kg",
    "m_C": "kg",
    "I_C": "kg*m^2",
    "b_motor": "N*m*s/rad",
}

# The lumped constant whose column is each base parameter's (the others fold into them).
_BASE_COLUMN = ("m_arm", "I_arm_axis", "mc_arm", "m_forearm", "m_platform", "I_pm", "b_motor")
_UNIT = np.eye(len(LUMPED_NAMES))


def base_matrix(params: PMCParameters | None = None) -> Array:
    """``K`` (7, 9) with ``theta_base = K theta_lumped`` (docs/model.md section 3.5).

    Depends only on the geometry: ``2 (2 pi / p)^2`` and ``2 G^2`` fold ``J_screw`` into
    ``m_drive`` and ``I_drive``; ``2`` and ``2 (q / 2 pi)^2`` fold ``m_nut`` into ``m_C`` and
    ``I_C``.
    """
    P = or_default(params)
    K = np.zeros((len(BASE_NAMES), len(LUMPED_NAMES)))
    for i, name in enumerate(_BASE_COLUMN):
        K[i, LUMPED_NAMES.index(name)] = 1.0
    J, nut = LUMPED_NAMES.index("J_screw"), LUMPED_NAMES.index("m_nut")
    K[0, J] = 2.0 * (TWO_PI / P.p) ** 2
    K[1, J] = 2.0 * P.G**2
    K[4, nut] = 2.0
    K[5, nut] = 2.0 * (P.q / TWO_PI) ** 2
    return K


def base_vector(params: PMCParameters | None = None) -> Array:
    """The base parameters (7,) of a parameter set, in the order of :data:`BASE_NAMES`."""
    P = or_default(params)
    return base_matrix(P) @ lumped_parameters(P)


def base_parameters(params: PMCParameters | None = None) -> dict[str, float]:
    """The base parameters of a parameter set, by name (SI, :data:`BASE_UNITS`)."""
    return dict(zip(BASE_NAMES, (float(v) for v in base_vector(params)), strict=True))


def regressor(
    poses: ArrayLike,
    velocities: ArrayLike,
    accelerations: ArrayLike,
    params: PMCParameters | None = None,
    *,
    check: bool = True,
) -> Array:
    """The base regressor ``Y`` (N, 4, 7) in pose coordinates: ``tau = Y theta_base``.

    Parameters
    ----------
    poses, velocities, accelerations : array_like, shape (N, 4)
        ``x, x_dot, x_ddot`` of the peppermill (SI).
    params : PMCParameters, optional
        Only the geometry (``p, q, G, r, l``) and ``g`` are used.
    check : bool
        Validate the workspace and the shapes first.

    Returns
    -------
    ndarray, shape (N, 4, 7)
        ``Y[n, motor, j]``: torque (N m) of motor ``motor`` per unit of base parameter ``j``
        (:data:`BASE_NAMES`); gravity and viscous friction included, no external wrench.
    """
    P = or_default(params)
    x, xd, xdd, _ = pose_state(poses, velocities, accelerations, P, check)
    cols = [
        noc_torques(x, xd, xdd, P, P.g, None, True, 0.0, _UNIT[LUMPED_NAMES.index(name)])
        for name in _BASE_COLUMN
    ]
    return np.stack(cols, axis=-1)


def motor_to_pose(
    psi: ArrayLike,
    psi_dot: ArrayLike,
    psi_ddot: ArrayLike,
    params: PMCParameters | None = None,
) -> tuple[Array, Array, Array]:
    """Pose-space state ``(x, x_dot, x_ddot)`` of motor angles, rates and accelerations (N, 4).

    ``x`` by the closed-form forward kinematics, ``x_dot = J^-1 psi_dot`` and
    ``x_ddot = J^-1 (psi_ddot - J_dot x_dot)`` (``J_dot x_dot``: the motor accelerations at
    ``x_ddot = 0``, exact by the closure of docs/model.md section 2.3).
    """
    P = or_default(params)
    x = np.atleast_2d(forward_kinematics(psi, P))
    J = jacobian(x, P, check=False).reshape(-1, 4, 4)
    pd = np.atleast_2d(np.asarray(psi_dot, dtype=float))
    pdd = np.atleast_2d(np.asarray(psi_ddot, dtype=float))
    xd: Array = np.linalg.solve(J, pd[..., None])[..., 0]
    _, _, bias, _ = joint_derivatives(x, xd, np.zeros_like(x), None, P, check=False)
    xdd: Array = np.asarray(np.linalg.solve(J, (pdd - bias)[..., None])[..., 0], dtype=float)
    return x, xd, xdd


def motor_regressor(
    psi: ArrayLike,
    psi_dot: ArrayLike,
    psi_ddot: ArrayLike,
    params: PMCParameters | None = None,
) -> Array:
    """The base regressor ``Y(psi, psi_dot, psi_ddot)`` (N, 4, 7) from motor-space states.

    :func:`motor_to_pose`, then :func:`regressor` (no workspace check: a logged motion is what
    the robot did).
    """
    x, xd, xdd = motor_to_pose(psi, psi_dot, psi_ddot, params)
    return regressor(x, xd, xdd, params, check=False)


def split_arm(
    m_drive: float, I_drive: float, mc_arm: float, I_arm: float, P: PMCParameters
) -> tuple[float, float, float] | None:
    """``(m_arm, c_arm, J_screw)`` from the drive's base parameters with ``I_arm`` kept.

    ``J_screw = (m_drive - m_arm) / (2 A^2)`` (``A = 2 pi / p``) and ``m_arm c_arm^2 =
    mc_arm^2 / m_arm`` turn ``I_drive`` into ``kappa m^2 + rho m - mc_arm^2 = 0`` with
    ``kappa = (G / A)^2``, ``rho = I_drive - I_arm - kappa m_drive``: one positive root.
    ``None`` when the split is not physical (a value <= 0).
    """
    A2 = (TWO_PI / P.p) ** 2
    kappa = P.G**2 / A2
    rho = I_drive - I_arm - kappa * m_drive
    disc = math.sqrt(rho * rho + 4.0 * kappa * mc_arm * mc_arm)
    m = 2.0 * mc_arm * mc_arm / (rho + disc) if rho > 0 else (disc - rho) / (2.0 * kappa)
    if not (mc_arm > 0 and m > 0 and m < m_drive):
        return None
    return m, mc_arm / m, (m_drive - m) / (2.0 * A2)


def parameters_from_base(
    base: Mapping[str, float], prior: PMCParameters | None = None
) -> tuple[PMCParameters, tuple[str, ...]]:
    """A full parameter set whose base parameters are ``base`` (docs/model.md section 3.5).

    What no motion tells apart keeps the prior's value: ``I_arm`` (then ``m_arm``, ``c_arm``
    and ``J_screw`` follow from ``m_drive``, ``I_drive``, ``mc_arm`` by :func:`split_arm`),
    ``m_nut`` and ``payload`` (then ``m_pm = m_C - payload - 2 m_nut`` and ``I_pm = I_C -
    2 (q / 2 pi)^2 m_nut``). Base parameters absent from ``base`` keep the prior's.

    Returns
    -------
    params : PMCParameters
    not_physical : tuple of str
        Base parameters whose value (or whose split) gives a parameter out of its range; their
        members keep the prior's values, so ``params`` does not reproduce them.
    """
    P = or_default(prior)
    new: dict[str, float] = {}
    bad: list[str] = []
    arm = [n for n in ("m_drive", "I_drive", "mc_arm") if n in base]
    if arm:
        b0 = base_parameters(P) | dict(base)
        split = split_arm(b0["m_drive"], b0["I_drive"], b0["mc_arm"], P.I_arm, P)
        if split is None:
            bad.extend(arm)
        else:
            new.update(m_arm=split[0], c_arm=split[1], J_screw=split[2])
    # base name -> (the member it sets, minus what the kept members carry, may it be zero)
    singles = {
        "m_forearm": ("m_forearm", 0.0, False),
        "m_C": ("m_pm", P.payload + 2.0 * P.m_nut, False),
        "I_C": ("I_pm", 2.0 * (P.q / TWO_PI) ** 2 * P.m_nut, False),
        "b_motor": ("b_motor", 0.0, True),
    }
    for name, (member, kept, zero_ok) in singles.items():
        if name in base:
            v = float(base[name]) - kept
            if v > 0 or (zero_ok and v == 0):
                new[member] = v
            else:
                bad.append(name)
    return P.replace(**new), tuple(bad)
