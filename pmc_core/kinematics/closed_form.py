"""Inverse and forward kinematics in closed form (eq. 3, docs/model.md sections 2 and 2.5)
and the analytic motor-rate Jacobian.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from ..errors import UnreachablePoseError
from ..params import PMCParameters, or_default
from .geometry import (
    TWO_PI,
    Array,
    as_samples,
    drive_matrix,
    elbow_trig,
    limb_geometry,
    nut_heights,
)
from .workspace import validate_poses

__all__ = ["joint_coordinates", "inverse_kinematics", "forward_kinematics", "jacobian"]


def joint_coordinates(
    poses: ArrayLike,
    params: PMCParameters | None = None,
    *,
    check: bool = True,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> Array:
    """C-drive outputs ``d = [u1, theta1, u2, theta2]`` of eq. 3b for poses (N, 4) -> (N, 4)."""
    P = or_default(params)
    if check:
        x = validate_poses(poses, P, cos_beta_max=cos_beta_max, forearm_sin_min=forearm_sin_min)
        single = np.ndim(poses) == 1
    else:
        x, single = as_samples(poses, "poses")
    h1, h2 = nut_heights(x, P.q)
    g1, _, _ = limb_geometry(x[:, 1], h1, P)
    g2, _, _ = limb_geometry(x[:, 0], h2, P)
    d = np.column_stack((x[:, 0], g1, x[:, 1], TWO_PI - g2))
    return d[0] if single else d


def inverse_kinematics(
    poses: ArrayLike,
    params: PMCParameters | None = None,
    *,
    check: bool = True,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> Array:
    """Motor angles ``psi = J_C d`` of eq. 3 (rad).

    Parameters
    ----------
    poses : array_like, shape (N, 4) or (4,)
        ``[xc, yc, zc, phi]`` in m, m, m, rad.
    params : PMCParameters, optional
        Defaults to the default parameter set (docs/model.md section 4).
    check : bool
        Validate the workspace first (raise :class:`UnreachablePoseError`).
    cos_beta_max, forearm_sin_min : float
        Serial and parallel singularity margins of the check (:func:`validate_poses`).

    Returns
    -------
    ndarray, shape (N, 4) or (4,)
        ``[psi_1L, psi_1R, psi_2L, psi_2R]``.
    """
    d = joint_coordinates(
        poses, params, check=check, cos_beta_max=cos_beta_max, forearm_sin_min=forearm_sin_min
    )
    return d @ drive_matrix(params).T


def forward_kinematics(
    psi: ArrayLike, params: PMCParameters | None = None, *, field: str = "psi"
) -> Array:
    """Closed-form forward kinematics (docs/model.md section 2.5): psi (N, 4) -> poses (N, 4).

    ``d = J_C^-1 psi`` gives ``xc, yc, theta1, theta2``, hence each elbow ``E_i``; each nut
    height follows from ``|P_i - E_i| = l`` on the root below the elbow (the built assembly
    mode), ``h_i = r sin g_i - sqrt(l^2 - (w_i - r cos g_i)^2)``. On the poses
    :func:`validate_poses` accepts, this is the exact inverse of :func:`inverse_kinematics`.

    Raises
    ------
    UnreachablePoseError
        Naming ``field``, the first offending sample and the limb: ``not_finite``; or
        ``unreachable`` when a forearm cannot reach its screw (``|w_i - r cos g_i| > l``) or
        the elbow lies on the other branch of the IK (``D.n >= 0``: ``beta_i < 0``, a motor
        set the robot, built on the ``+beta_i`` branch, cannot take without crossing the
        serial singularity).
    """
    P = or_default(params)
    m, single = as_samples(psi, field)
    finite = np.isfinite(m).all(axis=1)
    if not finite.all():
        i = int(np.argmin(finite))
        raise UnreachablePoseError(i, None, "not_finite", "motor angles are NaN or inf", field)
    d = m @ np.linalg.inv(drive_matrix(P)).T
    xc, yc = d[:, 0], d[:, 2]
    g1, g2 = d[:, 1], TWO_PI - d[:, 3]
    hs = []
    for limb, w, g in ((1, yc, g1), (2, xc, g2)):
        c, s = np.cos(g), np.sin(g)
        Dw = w - P.r * c
        rad = P.l**2 - Dw**2
        if not np.all(rad >= 0.0):
            i = int(np.argmax(~(rad >= 0.0)))
            raise UnreachablePoseError(
                i, limb, "unreachable", "forearm cannot reach the nut", field
            )
        Dh = -np.sqrt(rad)  # the nut below its elbow
        other = -Dw * s + Dh * c >= 0.0  # D.n = -k sin(beta) < 0 on the IK's branch
        if other.any():
            i = int(np.argmax(other))
            raise UnreachablePoseError(
                i,
                limb,
                "unreachable",
                f"elbow {limb} is on the other branch of the IK (beta{limb} <= 0)",
                field,
            )
        hs.append(P.r * s + Dh)
    h1, h2 = hs
    x = np.column_stack((xc, yc, 0.5 * (h1 + h2), np.pi * (h2 - h1) / P.q))
    return x[0] if single else x


def jacobian(poses: ArrayLike, params: PMCParameters | None = None, *, check: bool = True) -> Array:
    """Analytic motor-rate Jacobian ``J(x) = dpsi/dx``, shape (N, 4, 4) (or (4, 4)).

    Row ``i`` is motor ``i``; column ``j`` is pose coordinate ``j`` (xc, yc, zc, phi).
    From the closure constraint: ``dg/dw = D_w / (r D.n)``, ``dg/dh = D_h / (r D.n)``.
    """
    P = or_default(params)
    x = validate_poses(poses, P) if check else as_samples(poses, "poses")[0]
    single = np.ndim(poses) == 1
    n = x.shape[0]
    k = P.q / TWO_PI
    h1, h2 = nut_heights(x, P.q)
    Jd = np.zeros((n, 4, 4))
    Jd[:, 0, 0] = 1.0
    Jd[:, 2, 1] = 1.0
    for row, w, h, sign, wcol, ksign in (
        (1, x[:, 1], h1, 1.0, 1, -1.0),
        (3, x[:, 0], h2, -1.0, 0, 1.0),
    ):
        _, c, s = elbow_trig(w, h, P)
        Dw, Dh = w - P.r * c, h - P.r * s
        rDn = P.r * (-Dw * s + Dh * c)
        gw, gh = Dw / rDn, Dh / rDn
        Jd[:, row, wcol] = sign * gw
        Jd[:, row, 2] = sign * gh
        Jd[:, row, 3] = sign * gh * ksign * k
    J = np.einsum("ij,njk->nik", drive_matrix(P), Jd)
    return J[0] if single else J
