"""The explicit NOC quantities of the 11 bodies (paper eq. 4b-4c): twist-shaping matrices,
their rates, the inertia dyads, the generalized inertia and the energy.

:func:`twist_shaping` (``T_i``, shape (N, 11, 6, 4)), :func:`twist_shaping_rate`
(``T_i_dot``, by a complex-step directional derivative, exact to rounding),
:func:`mass_matrix` (``sum T_i^T M_i T_i``) and :func:`inertia_dyads`; the tests rebuild
``I`` and ``C`` from them and from an independent Lagrangian formulation and check the fast
path (:mod:`pmc_core.dynamics.noc`) against both.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..kinematics import TWO_PI, drive_matrix, limb_motion
from ..params import PMCParameters, or_default
from .inputs import broadcast_rows, checked_poses, pose_state

Array = NDArray[np.float64]

__all__ = [
    "BODY_NAMES",
    "inertia_dyads",
    "twist_shaping",
    "twist_shaping_rate",
    "mass_matrix",
    "energy",
]


#: The 11 bodies in the order of docs/model.md section 3 and of :func:`twist_shaping`.
BODY_NAMES: tuple[str, ...] = (
    "screw_1L",
    "screw_1R",
    "screw_2L",
    "screw_2R",
    "arm_1",
    "arm_2",
    "forearm_1",
    "forearm_2",
    "nut_1",
    "nut_2",
    "peppermill",
)


#: Step of the complex-step derivative in :func:`twist_shaping_rate` (dimensionless).
_COMPLEX_STEP = 1.0e-20


def _twist_rows(x: Array, P: PMCParameters) -> tuple[list[tuple[int, int, float]], Array]:
    """Non-zero rows of the twist-shaping matrices w.r.t. ``d_dot``, ``d = [u1, g1, u2, th2]``.

    Returns ``(index, R)``: ``index[k] = (body, component, inertia)`` and ``R[k]`` of shape
    (N, 4) is row ``component`` of ``dt_body / dd_dot``; ``inertia`` is the diagonal entry of
    the body's ``M_i`` that multiplies it (axial inertia for an angular rate, mass for a
    velocity component). Complex-safe (no abs, hypot or clip), so a complex step through it
    gives ``T_dot`` exactly.
    """
    r, l2, ca = P.r, P.l * P.l, P.c_arm
    kq = P.q / TWO_PI
    n = x.shape[0]
    X = x.T
    h = X[2] + np.array([[-kq], [kq]]) * X[3]
    w = X[1::-1]
    kk = np.sqrt(w * w + h * h)
    g = np.arctan(h / w) + np.arccos((r * r - l2 + kk * kk) / (2.0 * r * kk))
    c, s = np.cos(g), np.sin(g)
    Dw, Dh = w - r * c, h - r * s
    Dn = Dh * c - Dw * s
    eye = np.eye(4)
    e = [np.broadcast_to(eye[j], (n, 4)) for j in range(4)]
    # limb-stacked rate rows, each (2, N, 4)
    ud = np.stack((e[0], e[2]))
    wd = np.stack((e[2], e[0]))
    gd = np.stack((e[1], -e[3]))
    c3, s3, Dw3, Dh3 = c[..., None], s[..., None], Dw[..., None], Dh[..., None]
    hd = (r * Dn[..., None] * gd - Dw3 * wd) / Dh3
    arm_w, arm_h = -ca * s3 * gd, ca * c3 * gd
    fa_w, fa_h = 0.5 * (wd - r * s3 * gd), 0.5 * (hd + r * c3 * gd)
    rho = (Dw3 * (hd - r * c3 * gd) - Dh3 * (wd + r * s3 * gd)) / l2
    If = P.m_forearm * l2 / 12.0
    JC = drive_matrix(P)
    index: list[tuple[int, int, float]] = []
    rows: list[Array] = []

    def put(body: int, comp: int, inertia: float, row: Array) -> None:
        index.append((body, comp, inertia))
        rows.append(row)

    for j in range(4):  # screws: omega about the drive axis (X for drive 1, Y for drive 2)
        put(j, 0 if j < 2 else 1, P.J_screw, np.broadcast_to(JC[j], (n, 4)))
    for i in range(2):
        sign = 1.0 if i == 0 else -1.0
        ax, pw = (0, 1) if i == 0 else (1, 0)  # spatial index of the axis and of w
        put(4 + i, ax, P.I_arm, sign * gd[i])
        put(4 + i, 3 + ax, P.m_arm, ud[i])
        put(4 + i, 3 + pw, P.m_arm, arm_w[i])
        put(4 + i, 5, P.m_arm, arm_h[i])
        put(6 + i, ax, If, sign * rho[i])
        put(6 + i, 3 + ax, P.m_forearm, ud[i])
        put(6 + i, 3 + pw, P.m_forearm, fa_w[i])
        put(6 + i, 5, P.m_forearm, fa_h[i])
        put(8 + i, 3, P.m_nut, e[0])
        put(8 + i, 4, P.m_nut, e[2])
        put(8 + i, 5, P.m_nut, hd[i])
    put(10, 2, P.I_pm, (hd[1] - hd[0]) / (2.0 * kq))
    put(10, 3, P.m_platform, e[0])
    put(10, 4, P.m_platform, e[2])
    put(10, 5, P.m_platform, 0.5 * (hd[0] + hd[1]))
    return index, np.stack(rows)


def inertia_dyads(params: PMCParameters | None = None) -> Array:
    """The 6x6 inertia dyads ``M_i = diag(I_i, m_i 1)`` of the 11 bodies, shape (11, 6, 6).

    ``I_i`` is the axial inertia times the dyad of the body's fixed rotation axis (the model
    gives only that moment; the others never enter, as ``omega_i`` stays on the axis).
    Screws carry no mass term (their centre of mass does not move).
    """
    P = or_default(params)
    M = np.zeros((11, 6, 6))
    for j in range(4):
        ax = 0 if j < 2 else 1
        M[j, ax, ax] = P.J_screw
    If = P.m_forearm * P.l**2 / 12.0
    for i, ax in ((0, 0), (1, 1)):
        M[4 + i, ax, ax] = P.I_arm
        M[6 + i, ax, ax] = If
        M[4 + i, 3:, 3:] = P.m_arm * np.eye(3)
        M[6 + i, 3:, 3:] = P.m_forearm * np.eye(3)
        M[8 + i, 3:, 3:] = P.m_nut * np.eye(3)
    M[10, 2, 2] = P.I_pm
    M[10, 3:, 3:] = P.m_platform * np.eye(3)
    return M


def _twists_psi(x: Array, P: PMCParameters) -> Array:
    index, R = _twist_rows(x, P)
    Td = np.zeros((x.shape[0], 11, 6, 4), dtype=R.dtype)
    for (body, comp, _), row in zip(index, R, strict=True):
        Td[:, body, comp] = row
    return Td @ np.linalg.inv(drive_matrix(P))


def twist_shaping(
    poses: ArrayLike, params: PMCParameters | None = None, *, check: bool = True
) -> Array:
    """Twist-shaping matrices ``T_i = dt_i / dpsi_dot`` of the 11 bodies (eq. 4c).

    Parameters
    ----------
    poses : array_like, shape (N, 4) or (4,)
        ``[xc, yc, zc, phi]`` (m, rad).

    Returns
    -------
    ndarray, shape (N, 11, 6, 4)
        ``t_i = T_i psi_dot`` with ``t_i = [omega_i; v_i]`` (rad/s; m/s of the c.o.m.), world
        frame, bodies in the order of :data:`BODY_NAMES`.
    """
    P = or_default(params)
    x, _ = checked_poses(poses, P, check)
    return _twists_psi(x, P)


def twist_shaping_rate(
    poses: ArrayLike,
    velocities: ArrayLike,
    params: PMCParameters | None = None,
    *,
    check: bool = True,
) -> Array:
    """Time derivatives ``T_i_dot`` of :func:`twist_shaping` along ``x_dot``, (N, 11, 6, 4).

    Computed as the complex-step directional derivative ``Im T(x + i h x_dot) / h``
    (``h = 1e-20``): no subtractive cancellation, exact to rounding.
    """
    P = or_default(params)
    x, _ = checked_poses(poses, P, check)
    xd = broadcast_rows(velocities, "velocities", x.shape[0])
    return _twists_psi(x + 1j * _COMPLEX_STEP * xd, P).imag / _COMPLEX_STEP


def _mass_d(x: Array, P: PMCParameters) -> Array:
    """``I`` in motor space from the twist rows: ``J_C^-T (sum m_k r_k r_k^T) J_C^-1``."""
    index, R = _twist_rows(x, P)
    wts = np.array([m for _, _, m in index])
    Md = np.einsum("kni,k,knj->nij", R, wts, R, optimize=True)
    Ci = np.linalg.inv(drive_matrix(P))
    return Ci.T @ Md @ Ci


def mass_matrix(
    poses: ArrayLike, params: PMCParameters | None = None, *, check: bool = True
) -> Array:
    """Generalized inertia ``I(psi) = sum_i T_i^T M_i T_i`` in motor space (eq. 4b).

    Parameters
    ----------
    poses : array_like, shape (N, 4) or (4,)

    Returns
    -------
    ndarray, shape (N, 4, 4) or (4, 4)
        Symmetric positive definite (kg m^2, motor side) over the workspace.
    """
    P = or_default(params)
    x, single = checked_poses(poses, P, check)
    out = _mass_d(x, P)
    return out[0] if single else out


def energy(
    poses: ArrayLike,
    velocities: ArrayLike,
    params: PMCParameters | None = None,
    *,
    check: bool = True,
) -> tuple[Array, Array]:
    """Kinetic and potential energy of the 11 bodies (J), each of shape (N,).

    ``T = sum 1/2 m_i |v_i|^2 + 1/2 I_i omega_i^2``; ``V = g sum m_i z_i`` (zero at z = 0).
    """
    P = or_default(params)
    x, xd, _, _ = pose_state(poses, velocities, None, P, check)
    index, R = _twist_rows(x, P)
    wts = np.array([m for _, _, m in index])
    k = P.q / TWO_PI
    kk = np.array([[-k], [k]])
    X, Xd = x.T, xd.T
    h, hd = X[2] + kk * X[3], Xd[2] + kk * Xd[3]
    z = np.zeros_like(X[:2])
    L = limb_motion(X[1::-1], h, Xd[1::-1], hd, z, z, None, None, P, angle=False)
    dd = np.column_stack((xd[:, 0], L.g_d[0], xd[:, 1], -L.g_d[1]))
    v = np.einsum("kni,ni->kn", R, dd)
    kinetic = 0.5 * np.einsum("k,kn->n", wts, v * v)
    sg = L.s
    zsum = (P.m_arm * P.c_arm * sg + P.m_forearm * 0.5 * (P.r * sg + h) + P.m_nut * h).sum(axis=0)
    potential = P.g * (zsum + P.m_platform * x[:, 2])
    return kinetic, potential
