"""The fast path of the natural orthogonal complement (paper eq. 4a-4c and eq. 5).

Every body rotates about a fixed-direction axis (drive axis X or Y, or Z for the peppermill)
and its inertia is given about that axis, so ``W_i M_i t_i = 0`` and each angular momentum is
a scalar ``I_i omega_i``. :func:`noc_torques` therefore evaluates the NOC sum
``tau = sum_i T_i^T (M_i t_i_dot - w_i)`` without forming any ``T_i``: it computes every
body's actual acceleration from the pose-space state ``(x, x_dot, x_ddot)`` in closed form
(elbow-angle derivatives from :func:`pmc_core.kinematics.limb_motion`), projects
``m_i a_i - f_i`` and ``I_i omega_dot_i - n_i`` on each body's velocity map (the generalized
force in the coordinates ``(xc, yc, h1, h2, g1, g2)``), and maps it to the motors through the
closure geometry and ``J_C^-T``. It is loop-free and costs about a hundred numpy ufunc calls
per batch, whatever N.

Sign conventions: arm 2 and forearm 2 rotate about +Y with rates ``theta2_dot = -g2_dot``
(``theta2 = 2 pi - g2`` is right-handed about +Y); arm 1 and forearm 1 about +X with
``g1_dot``; the forearm angle rate is ``rho_dot = (D x D_dot) / l^2`` in its limb's plane.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..kinematics import TWO_PI, LimbMotion, limb_motion
from ..params import PMCParameters

Array = NDArray[np.float64]

__all__ = ["COULOMB_SPEED", "LIMB_SIGN", "LUMPED_NAMES", "lumped_parameters", "noc_torques"]


#: Speed (rad/s) of the tanh smoothing of the optional Coulomb friction:
#: ``tau_c = coulomb * tanh(psi_dot / COULOMB_SPEED)``.
COULOMB_SPEED = 1.0e-2
LIMB_SIGN = np.array([[1.0], [-1.0]])  # theta_i_dot = sign_i * g_i_dot (theta2 = 2 pi - g2)

#: The constants the torque is linear in (docs/model.md section 3.5), the order of
#: :func:`lumped_parameters`: ``c_arm`` enters only through the arm's first moment
#: ``mc_arm = m_arm c_arm`` and its inertia about the drive axis ``I_arm_axis = I_arm +
#: m_arm c_arm^2``; ``m_pm`` and ``payload`` only through ``m_platform``.
LUMPED_NAMES: tuple[str, ...] = (
    "J_screw",
    "m_arm",
    "mc_arm",
    "I_arm_axis",
    "m_forearm",
    "m_nut",
    "m_platform",
    "I_pm",
    "b_motor",
)


def lumped_parameters(P: PMCParameters) -> Array:
    """The values (9,) of :data:`LUMPED_NAMES` for a parameter set."""
    ma, ca = P.m_arm, P.c_arm
    return np.array(
        [
            P.J_screw,
            ma,
            ma * ca,
            P.I_arm + ma * ca * ca,
            P.m_forearm,
            P.m_nut,
            P.m_platform,
            P.I_pm,
            P.b_motor,
        ]
    )


def noc_torques(
    x: Array,
    xd: Array,
    xdd: Array,
    P: PMCParameters,
    grav: float | Array,
    fext: Array | None,
    friction: bool,
    coulomb: float,
    lumped: Array | None = None,
    limbs: LimbMotion | None = None,
) -> Array:
    """Motor torques (N, 4) by the projected-acceleration form of the NOC (module doc).

    The inertial and friction constants are read from ``lumped`` (the (9,) values of
    :data:`LUMPED_NAMES`, default those of ``P``): the torque is linear in them, which the
    regressor of :mod:`pmc_core.identification` uses; ``P`` then gives only the geometry.
    ``limbs`` is the :func:`pmc_core.kinematics.limb_states` of this very state when the
    caller has it already (the joint profiles need the same): it is not computed again.
    """
    k = P.q / TWO_PI
    r, l2 = P.r, P.l * P.l
    J, ma, mca, Iax, mf, mn, mp, Ipm, b = (
        lumped_parameters(P) if lumped is None else np.asarray(lumped, dtype=float)
    )
    If = mf * l2 / 12.0
    A, B = TWO_PI / P.p, P.G
    X, Xd, Xdd = x.T, xd.T, xdd.T
    kk = np.array([[-k], [k]])
    # limb-stacked (2, N): limb 1 (w = yc, h = h1, axial u = xc), limb 2 (w = xc, h = h2, u = yc)
    hdd, wdd = Xdd[2] + kk * Xdd[3], Xdd[1::-1]
    if limbs is None:
        h, hd = X[2] + kk * X[3], Xd[2] + kk * Xd[3]
        L = limb_motion(X[1::-1], h, Xd[1::-1], hd, wdd, hdd, None, None, P, angle=False)
    else:
        L = limbs
    c, s = L.c, L.s
    gd, gdd = L.g_d, L.g_dd
    Dw, Dh = L.Dw, L.Dh
    # elbow acceleration E_dd = r gdd (-s, c) - r gd^2 (c, s); forearm c.o.m. at (E + P)/2
    rg2 = r * gd * gd
    fw = (0.5 * mf) * (wdd - r * gdd * s - rg2 * c)  # m_f a_w
    fh = (0.5 * mf) * (hdd + r * gdd * c - rg2 * s) + mf * grav  # m_f (a_h + g)
    tf = (If / (l2 * l2)) * (Dw * L.Dh_dd - Dh * L.Dw_dd)  # I_f rho_dd / l^2
    # generalized force on the elbow angle g: arm (about the drive axis) + forearm
    Qg = Iax * gdd + mca * grav * c + (0.5 * r) * (c * fh - s * fw) - (r * tf) * (Dw * c + Dh * s)
    # on the nut coordinates (w, h) of the limb: forearm, nut, peppermill
    Qw = 0.5 * fw - Dh * tf
    Qh = 0.5 * fh + Dw * tf + mn * (hdd + grav)
    Fz = mp * (Xdd[2] + grav)
    Fphi = Ipm * Xdd[3]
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
    Qt = LIMB_SIGN * (Qg + r * Dn * Fh_Dh)
    # tau = J_C^-T Q_d + J_screw psi_ddot + b psi_dot: per drive psi_L,R = +-A u + B theta
    udd, tdd = Xdd[:2], LIMB_SIGN * gdd
    Dl = Qu / (2.0 * A) + (J * A) * udd
    S = Qt / (2.0 * B) + (J * B) * tdd
    if friction and (b != 0.0 or coulomb != 0.0):
        ud, td = Xd[:2], LIMB_SIGN * gd
        if b != 0.0:
            Dl = Dl + (b * A) * ud
            S = S + (b * B) * td
        if coulomb != 0.0:
            tl = coulomb * np.tanh((A * ud + B * td) / COULOMB_SPEED)
            tr = coulomb * np.tanh((B * td - A * ud) / COULOMB_SPEED)
            Dl = Dl + 0.5 * (tl - tr)
            S = S + 0.5 * (tl + tr)
    out = np.empty((x.shape[0], 4))
    out[:, 0::2] = (S + Dl).T
    out[:, 1::2] = (S - Dl).T
    return out
