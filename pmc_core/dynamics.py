"""The 11-body dynamics model of the PMC: inverse and forward dynamics (paper eq. 4-5).

Bodies (PMC_MODEL.md section 3): screws 1L, 1R, 2L, 2R; arms 1, 2; forearms 1, 2; nuts 1, 2;
the peppermill. Motor torques follow the natural orthogonal complement (NOC, eq. 4a-4c)

    tau = I(psi) psi_ddot + C(psi, psi_dot) psi_dot - gamma - eta - delta,
    I = sum_i T_i^T M_i T_i,   C = sum_i (T_i^T M_i T_i_dot + T_i^T W_i M_i T_i),

with ``T_i = dt_i / dpsi_dot`` the twist-shaping matrix of body ``i`` (twist
``t_i = [omega_i; v_i]`` at its centre of mass), ``delta = -b_motor psi_dot`` (viscous, plus an
optional smoothed Coulomb term) and ``eta`` from a wrench ``[n; f]`` on the peppermill at C.

Fast path. Every body rotates about a fixed-direction axis (drive axis X or Y, or Z for the
peppermill) and its inertia is given about that axis, so ``W_i M_i t_i = 0`` and each angular
momentum is a scalar ``I_i omega_i``. :func:`inverse_dynamics` therefore evaluates the NOC
sum ``tau = sum_i T_i^T (M_i t_i_dot - w_i)`` without forming any ``T_i``: it computes every
body's actual acceleration from the pose-space state ``(x, x_dot, x_ddot)`` in closed form
(elbow-angle derivatives from :func:`pmc_core.kinematics.limb_motion`), projects
``m_i a_i - f_i`` and ``I_i omega_dot_i - n_i`` on each body's velocity map (the
generalized force in the coordinates ``(xc, yc, h1, h2, g1, g2)``), and maps it to the motors
through the closure geometry and ``J_C^-T``. It is loop-free and costs about a hundred numpy
ufunc calls per batch, whatever N.

The explicit NOC quantities are there too: :func:`twist_shaping` (``T_i``, shape
(N, 11, 6, 4)), :func:`twist_shaping_rate` (``T_i_dot``, by a complex-step directional
derivative, exact to rounding), :func:`mass_matrix` (``sum T_i^T M_i T_i``) and
:func:`inertia_dyads`; the tests rebuild ``I`` and ``C`` from them and from an independent
Lagrangian formulation and check the fast path against both.

Sign conventions: arm 2 and forearm 2 rotate about +Y with rates ``theta2_dot = -g2_dot``
(``theta2 = 2 pi - g2`` is right-handed about +Y); arm 1 and forearm 1 about +X with
``g1_dot``; the forearm angle rate is ``rho_dot = (D x D_dot) / l^2`` in its limb's plane.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import DimensionError, ParameterError
from .kinematics import (
    COS_BETA_MAX,
    as_samples,
    drive_matrix,
    limb_motion,
    validate_poses,
)
from .params import DEFAULT_PARAMETERS, PMCParameters
from .trajectory import PoseTrajectory

__all__ = [
    "BODY_NAMES",
    "COULOMB_SPEED",
    "SimulationResult",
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

Array = NDArray[np.float64]
TWO_PI = 2.0 * np.pi

#: The 11 bodies in the order of the card (section 3) and of :func:`twist_shaping`.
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
#: Speed (rad/s) of the tanh smoothing of the optional Coulomb friction:
#: ``tau_c = coulomb * tanh(psi_dot / COULOMB_SPEED)``.
COULOMB_SPEED = 1.0e-2
#: Step of the complex-step derivative in :func:`twist_shaping_rate` (dimensionless).
_COMPLEX_STEP = 1.0e-20
_LIMB_SIGN = np.array([[1.0], [-1.0]])  # theta_i_dot = sign_i * g_i_dot (theta2 = 2 pi - g2)


def _params(params: PMCParameters | None) -> PMCParameters:
    return DEFAULT_PARAMETERS if params is None else params


# --------------------------------------------------------------------------- input handling


def _rows(values: ArrayLike, field: str, n: int, width: int = 4) -> Array:
    """``(n, width)`` from ``(n, width)``, ``(1, width)`` or ``(width,)`` (broadcast)."""
    arr, _ = as_samples(values, field, width)
    if arr.shape[0] == n:
        return arr
    if arr.shape[0] == 1:
        return np.broadcast_to(arr, (n, width))
    raise DimensionError(field, f"({n}, {width}) or ({width},)", arr.shape)


def _poses(poses: ArrayLike, P: PMCParameters, check: bool) -> tuple[Array, bool]:
    x, single = as_samples(poses, "poses")
    if check:
        validate_poses(x, P)
    return x, single


def _wrench_force(wrench: ArrayLike | None, n: int) -> Array | None:
    """Pose-space generalized force ``[f_x, f_y, f_z, n_z]`` of a wrench at C, (n, 4).

    The power of ``[n; f]`` on the peppermill (twist ``[phi_dot e_z; v_C]``) is
    ``n_z phi_dot + f . v_C``; ``n_x, n_y`` do no work (the constraint forces take them).
    """
    if wrench is None:
        return None
    w = _rows(wrench, "wrench", n, 6)
    if not np.isfinite(w).all():
        raise ParameterError("wrench: must be finite", field="wrench")
    return w[:, [3, 4, 5, 2]]


# --------------------------------------------------------------------------- fast path


def _torques(
    x: Array,
    xd: Array,
    xdd: Array,
    P: PMCParameters,
    grav: float | Array,
    fext: Array | None,
    friction: bool,
    coulomb: float,
) -> Array:
    """Motor torques (N, 4) by the projected-acceleration form of the NOC (module doc)."""
    k = P.q / TWO_PI
    r, ca, l2 = P.r, P.c_arm, P.l * P.l
    ma, mf, mn, mp = P.m_arm, P.m_forearm, P.m_nut, P.m_platform
    If = mf * l2 / 12.0
    A, B = TWO_PI / P.p, P.G
    X, Xd, Xdd = x.T, xd.T, xdd.T
    kk = np.array([[-k], [k]])
    # limb-stacked (2, N): limb 1 (w = yc, h = h1, axial u = xc), limb 2 (w = xc, h = h2, u = yc)
    h, hd, hdd = X[2] + kk * X[3], Xd[2] + kk * Xd[3], Xdd[2] + kk * Xdd[3]
    w, wd, wdd = X[1::-1], Xd[1::-1], Xdd[1::-1]
    L = limb_motion(w, h, wd, hd, wdd, hdd, None, None, P, angle=False)
    c, s = L.c, L.s
    gd, gdd = L.g_d, L.g_dd
    Dw, Dh = L.Dw, L.Dh
    # elbow acceleration E_dd = r gdd (-s, c) - r gd^2 (c, s); forearm c.o.m. at (E + P)/2
    rg2 = r * gd * gd
    fw = (0.5 * mf) * (wdd - r * gdd * s - rg2 * c)  # m_f a_w
    fh = (0.5 * mf) * (hdd + r * gdd * c - rg2 * s) + mf * grav  # m_f (a_h + g)
    tf = (If / (l2 * l2)) * (Dw * L.Dh_dd - Dh * L.Dw_dd)  # I_f rho_dd / l^2
    # generalized force on the elbow angle g: arm (about the drive axis) + forearm
    Qg = (
        (P.I_arm + ma * ca * ca) * gdd
        + (ma * ca) * grav * c
        + (0.5 * r) * (c * fh - s * fw)
        - (r * tf) * (Dw * c + Dh * s)
    )
    # on the nut coordinates (w, h) of the limb: forearm, nut, peppermill
    Qw = 0.5 * fw - Dh * tf
    Qh = 0.5 * fh + Dw * tf + mn * (hdd + grav)
    Fz = mp * (Xdd[2] + grav)
    Fphi = P.I_pm * Xdd[3]
    Fu = (ma + mf + 2.0 * mn + mp) * Xdd[:2]  # axial/translation
    if fext is not None:
        Fe = fext.T
        Fu = Fu - Fe[:2]
        Fz = Fz - Fe[2]
        Fphi = Fphi - Fe[3]
    # zc = (h1 + h2) / 2, phi = (h2 - h1) / (2 k): the forces on zc, phi seen on h1, h2
    Qh = Qh + 0.5 * Fz + (kk / (2.0 * k * k)) * Fphi
    # (xc, yc) forces: the axial force of one limb plus the in-plane w force of the other
    Fxy = Fu + Qw[::-1]
    # to d = [u1, g1, u2, theta2]: h_dot = (r Dn g_dot - Dw w_dot) / Dh on each limb
    Dn = Dh * c - Dw * s
    Fh_Dh = Qh / Dh
    Qu = Fxy - (Fh_Dh * Dw)[::-1]
    Qt = _LIMB_SIGN * (Qg + r * Dn * Fh_Dh)
    # tau = J_C^-T Q_d + J_screw psi_ddot + b psi_dot: per drive psi_L,R = +-A u + B theta
    udd, tdd = Xdd[:2], _LIMB_SIGN * gdd
    Dl = Qu / (2.0 * A) + (P.J_screw * A) * udd
    S = Qt / (2.0 * B) + (P.J_screw * B) * tdd
    if friction and (P.b_motor != 0.0 or coulomb != 0.0):
        ud, td = Xd[:2], _LIMB_SIGN * gd
        if P.b_motor != 0.0:
            Dl = Dl + (P.b_motor * A) * ud
            S = S + (P.b_motor * B) * td
        if coulomb != 0.0:
            tl = coulomb * np.tanh((A * ud + B * td) / COULOMB_SPEED)
            tr = coulomb * np.tanh((B * td - A * ud) / COULOMB_SPEED)
            Dl = Dl + 0.5 * (tl - tr)
            S = S + 0.5 * (tl + tr)
    out = np.empty((x.shape[0], 4))
    out[:, 0::2] = (S + Dl).T
    out[:, 1::2] = (S - Dl).T
    return out


# --------------------------------------------------------------------------- twist shaping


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

    ``I_i`` is the axial inertia times the dyad of the body's fixed rotation axis (the card
    gives only that moment; the others never enter, as ``omega_i`` stays on the axis).
    Screws carry no mass term (their centre of mass does not move).
    """
    P = _params(params)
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
    P = _params(params)
    x, _ = _poses(poses, P, check)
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
    P = _params(params)
    x, _ = _poses(poses, P, check)
    xd = _rows(velocities, "velocities", x.shape[0])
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
    P = _params(params)
    x, single = _poses(poses, P, check)
    out = _mass_d(x, P)
    return out[0] if single else out


# --------------------------------------------------------------------------- public API


def _state(
    poses: ArrayLike,
    velocities: ArrayLike,
    accelerations: ArrayLike | None,
    P: PMCParameters,
    check: bool,
) -> tuple[Array, Array, Array, bool]:
    x, single = _poses(poses, P, check)
    n = x.shape[0]
    xd = _rows(velocities, "velocities", n)
    xdd = np.zeros((n, 4)) if accelerations is None else _rows(accelerations, "accelerations", n)
    if check and not (np.isfinite(xd).all() and np.isfinite(xdd).all()):
        raise ParameterError("velocities/accelerations: must be finite", field="velocities")
    single = (
        single
        and np.ndim(velocities) == 1
        and (accelerations is None or np.ndim(accelerations) == 1)
    )
    return x, xd, xdd, single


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
        ``coulomb * tanh(psi_dot / COULOMB_SPEED)``; default 0 (card: off).

    Returns
    -------
    ndarray, shape (N, 4) (or (4,) for single-row inputs)
        ``[tau_1L, tau_1R, tau_2L, tau_2R]`` (N m).

    References
    ----------
    Paper eq. 4a-4c, 5 (NOC). The projected-acceleration evaluation is in the module doc.
    """
    P = _params(params)
    x, xd, xdd, single = _state(poses, velocities, accelerations, P, check)
    if not np.isfinite(coulomb) or coulomb < 0:
        raise ParameterError(f"coulomb: must be >= 0, got {coulomb}", field="coulomb")
    fext = _wrench_force(wrench, x.shape[0])
    tau = _torques(x, xd, xdd, P, P.g if gravity else 0.0, fext, friction, float(coulomb))
    return tau[0] if single else tau


def motor_torques(
    trajectory: PoseTrajectory,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    coulomb: float = 0.0,
) -> Array:
    """Motor torques (N, 4) along a :class:`PoseTrajectory` (its pose derivatives)."""
    P = trajectory.params if params is None else params
    return inverse_dynamics(
        trajectory.poses,
        trajectory.velocities,
        trajectory.accelerations,
        P,
        wrench,
        check=False,
        coulomb=coulomb,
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
    t = (P.G * _LIMB_SIGN * L.g_dd).T  # psi_L, psi_R = +-A u_ddot + G theta_ddot, u_ddot = 0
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
    P = _params(params)
    x, xd, _, single = _state(poses, velocities, None, P, check)
    fext = _wrench_force(wrench, x.shape[0])
    tau0 = _torques(
        x, xd, np.zeros_like(x), P, P.g if gravity else 0.0, fext, friction, float(coulomb)
    )
    out = tau0 - np.einsum("nij,nj->ni", _mass_d(x, P), _psi_ddot_bias(x, xd, P))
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
    P = _params(params)
    x, xd, _, single = _state(poses, velocities, None, P, check)
    tau = _rows(torques, "torques", x.shape[0])
    fext = _wrench_force(wrench, x.shape[0])
    tau0 = _torques(x, xd, np.zeros_like(x), P, P.g, fext, True, float(coulomb))
    out = _solve(_mass_d(x, P), tau - tau0) + _psi_ddot_bias(x, xd, P)
    return out[0] if single else out


def _pose_acc(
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
    out = _torques(X, V, Acc, P, grav, fe, friction, coulomb)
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
    P = _params(params)
    x, xd, _, single = _state(poses, velocities, None, P, check)
    tau = _rows(torques, "torques", x.shape[0])
    out = _pose_acc(x, xd, tau, P, _wrench_force(wrench, x.shape[0]), float(coulomb), friction)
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
    P = _params(params)
    x, xd, _, _ = _state(poses, velocities, None, P, check)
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


def path_coefficients(
    poses: ArrayLike,
    dposes_ds: ArrayLike,
    d2poses_ds2: ArrayLike,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    check: bool = True,
) -> tuple[Array, Array, Array]:
    """Coefficients of ``tau = a(s) s_ddot + b(s) s_dot^2 + c(s)`` along a path ``x(s)``.

    Without viscous (and Coulomb) friction, which is not of this form (TOPP-RA's
    second-order constraint). ``a = tau(x, 0, x')``, ``b = tau(x, x', x'')`` without gravity and
    load, ``c = tau(x, 0, 0)`` with gravity and ``wrench``; one batch of 3N samples.

    Returns
    -------
    a, b, c : ndarray, each (N, 4)
    """
    P = _params(params)
    x, _ = _poses(poses, P, check)
    n = x.shape[0]
    xs = _rows(dposes_ds, "dposes_ds", n)
    xss = _rows(d2poses_ds2, "d2poses_ds2", n)
    zero = np.zeros((n, 4))
    X = np.concatenate((x, x, x))
    grav = np.concatenate((np.zeros(2 * n), np.full(n, P.g)))
    fe = _wrench_force(wrench, n)
    fext = None if fe is None else np.concatenate((zero, zero, fe))
    tau = _torques(
        X,
        np.concatenate((zero, xs, zero)),
        np.concatenate((xs, xss, zero)),
        P,
        grav,
        fext,
        False,
        0.0,
    )
    return tau[:n], tau[n : 2 * n], tau[2 * n :]


# --------------------------------------------------------------------------- simulation


@dataclass(frozen=True)
class SimulationResult:
    """Outcome of :func:`simulate`.

    Attributes
    ----------
    t : ndarray (M,)
    poses, velocities : ndarray (M, 4)
        ``x`` and ``x_dot`` at ``t``.
    status : int
        As :func:`scipy.integrate.solve_ivp`: 0 reached the end, 1 a terminal event (the pose
        left the workspace margin), -1 integration failed.
    message : str
    """

    t: Array
    poses: Array
    velocities: Array
    status: int
    message: str

    @property
    def success(self) -> bool:
        return self.status >= 0


def _workspace_margin(x: Array, P: PMCParameters, cos_beta_max: float) -> float:
    k = P.q / TWO_PI
    h = np.array([x[2] - k * x[3], x[2] + k * x[3]])
    w = np.array([x[1], x[0]])
    kk = np.sqrt(w * w + h * h)
    cb = (P.r**2 - P.l**2 + kk * kk) / (2.0 * P.r * kk)
    return float(min(cos_beta_max - np.abs(cb).max(), x[0], x[1]))


def simulate(
    t_span: tuple[float, float],
    x0: ArrayLike,
    xdot0: ArrayLike,
    torque_fn: Callable[[float, Array, Array], ArrayLike],
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    method: str = "RK45",
    rtol: float = 1e-9,
    atol: float = 1e-11,
    t_eval: ArrayLike | None = None,
    coulomb: float = 0.0,
    cos_beta_max: float = COS_BETA_MAX,
) -> SimulationResult:
    """Integrate the forward dynamics from a pose-space state (:func:`scipy.integrate.solve_ivp`).

    Parameters
    ----------
    t_span : (t0, t1)
    x0, xdot0 : array_like, shape (4,)
        Initial pose and pose velocity.
    torque_fn : callable ``(t, x, x_dot) -> (4,)``
        Motor torques (N m).
    wrench : array_like, shape (6,), optional
        Constant wrench on the peppermill at C.

    Returns
    -------
    SimulationResult
        ``status = 1`` when the pose leaves the workspace (``|cos beta_i| > cos_beta_max`` or
        the quadrant); the samples up to that time are returned.
    """
    P = _params(params)
    x0a = validate_poses(x0, P, cos_beta_max=cos_beta_max, field="x0")[0]
    xd0 = _rows(xdot0, "xdot0", 1)[0]
    fext = _wrench_force(wrench, 1)

    def rhs(t: float, y: Array) -> Array:
        x, xd = y[None, :4], y[None, 4:]
        tau = np.asarray(torque_fn(t, y[:4], y[4:]), dtype=float).reshape(1, 4)
        return np.concatenate((y[4:], _pose_acc(x, xd, tau, P, fext, coulomb)[0]))

    def leave(t: float, y: Array) -> float:
        return _workspace_margin(y[:4], P, cos_beta_max)

    leave.terminal = True  # type: ignore[attr-defined]
    from scipy.integrate import solve_ivp  # only the simulator needs scipy's integrators

    sol = solve_ivp(
        rhs,
        t_span,
        np.concatenate((x0a, xd0)),
        method=method,
        rtol=rtol,
        atol=atol,
        t_eval=t_eval,
        events=leave,
    )
    msg = sol.message
    if sol.status == 1:
        msg = f"the pose left the workspace margin at t = {sol.t_events[0][0]:.6g} s"
    return SimulationResult(
        t=sol.t,
        poses=sol.y[:4].T.copy(),
        velocities=sol.y[4:].T.copy(),
        status=int(sol.status),
        message=str(msg),
    )


def rk4_step(
    x: ArrayLike,
    xdot: ArrayLike,
    tau: ArrayLike,
    dt: float,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    coulomb: float = 0.0,
) -> tuple[Array, Array]:
    """One classical Runge-Kutta step of the forward dynamics, torque held over the step.

    Parameters
    ----------
    x, xdot : array_like, shape (4,) or (B, 4)
        Pose-space state; a leading batch axis is integrated in one vectorised step.
    tau : array_like, shape (4,) or (B, 4)
        Motor torques (N m), constant over ``[t, t + dt]``.
    dt : float
        Step (s).

    Returns
    -------
    x_new, xdot_new : ndarray, same shape as ``x``
    """
    P = _params(params)
    xa, single = as_samples(x, "x")
    n = xa.shape[0]
    v = _rows(xdot, "xdot", n)
    u = _rows(tau, "tau", n)
    fext = _wrench_force(wrench, n)

    def acc(p: Array, q: Array) -> Array:
        return _pose_acc(p, q, u, P, fext, coulomb)

    a1 = acc(xa, v)
    x2, v2 = xa + 0.5 * dt * v, v + 0.5 * dt * a1
    a2 = acc(x2, v2)
    x3, v3 = xa + 0.5 * dt * v2, v + 0.5 * dt * a2
    a3 = acc(x3, v3)
    x4, v4 = xa + dt * v3, v + dt * a3
    a4 = acc(x4, v4)
    xn = xa + (dt / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4)
    vn = v + (dt / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return (xn[0], vn[0]) if single else (xn, vn)
