"""Exact time derivatives of each limb's elbow angle from the closure constraint, and the
motor profiles they give by the chain rule, vectorised over samples (both limbs stacked).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from ..errors import DimensionError
from ..params import PMCParameters, or_default
from .geometry import TWO_PI, Array, as_samples, drive_matrix, elbow_trig, limb_geometry
from .workspace import validate_poses

__all__ = ["LimbMotion", "limb_motion", "limb_states", "motor_profiles", "joint_derivatives"]


@dataclass(frozen=True)
class LimbMotion:
    """Elbow angle ``g`` of one limb and its time derivatives, plus the closure geometry.

    Arrays of shape (N,); ``c, s = cos g, sin g``; ``D = P - E`` is the forearm vector (in the
    limb's plane). ``g`` is ``None`` when :func:`limb_motion` was asked for no angle.
    """

    g: Array | None
    c: Array
    s: Array
    g_d: Array
    g_dd: Array
    g_ddd: Array | None
    Dw: Array
    Dh: Array
    Dw_d: Array
    Dh_d: Array
    Dw_dd: Array
    Dh_dd: Array


def limb_motion(
    w: Array,
    h: Array,
    w_d: Array,
    h_d: Array,
    w_dd: Array,
    h_dd: Array,
    w_ddd: Array | None,
    h_ddd: Array | None,
    P: PMCParameters,
    *,
    angle: bool = True,
) -> LimbMotion:
    """Exact derivatives of the elbow angle from the closure ``|P - E|^2 = l^2``.

    ``angle=False`` skips ``g`` itself (the dynamics need only its cosine, sine and rates).

    With ``e = (cos g, sin g)``, ``n = (-sin g, cos g)``, ``D = P - E``:
    ``g' = D.P' / (r D.n)``,
    ``g'' = (D.P'' + r g'^2 D.e + |D'|^2) / (r D.n)``,
    ``g''' = (D.P''' + 3 r g' g'' D.e + r g'^3 D.n + 3 D'.D'') / (r D.n)``.
    """
    g, c, s = elbow_trig(w, h, P, angle)
    L = closure_rates(w, h, w_d, h_d, w_dd, h_dd, c, s, P, g=g)
    if w_ddd is not None and h_ddd is not None:
        L = replace(L, g_ddd=elbow_jerk(L, w_ddd, h_ddd, P))
    return L


def closure_rates(
    w: Array,
    h: Array,
    w_d: Array,
    h_d: Array,
    w_dd: Array,
    h_dd: Array,
    c: Array,
    s: Array,
    P: PMCParameters,
    *,
    g: Array | None = None,
) -> LimbMotion:
    """:func:`limb_motion` to the second rates, from the elbow's ``cos g, sin g`` (``c, s``,
    as :func:`elbow_trig` of these ``w, h`` gives them: the workspace check has them); ``g``
    is passed through, the jerk left out (:func:`elbow_jerk`)."""
    r = P.r
    Dw, Dh = w - r * c, h - r * s
    Dn = -Dw * s + Dh * c
    De = Dw * c + Dh * s
    rDn = r * Dn
    g_d = (Dw * w_d + Dh * h_d) / rDn
    Dw_d, Dh_d = w_d + r * g_d * s, h_d - r * g_d * c
    g_dd = (Dw * w_dd + Dh * h_dd + r * g_d**2 * De + Dw_d**2 + Dh_d**2) / rDn
    # E'' = r g'' n - r g'^2 e
    Dw_dd = w_dd + r * g_dd * s + r * g_d**2 * c
    Dh_dd = h_dd - r * g_dd * c + r * g_d**2 * s
    return LimbMotion(g, c, s, g_d, g_dd, None, Dw, Dh, Dw_d, Dh_d, Dw_dd, Dh_dd)


def elbow_jerk(L: LimbMotion, w_ddd: Array, h_ddd: Array, P: PMCParameters) -> Array:
    """The elbow's jerk ``g'''`` of :func:`limb_motion` from the rest of its motion ``L``."""
    r = P.r
    c, s, Dw, Dh, g_d, g_dd = L.c, L.s, L.Dw, L.Dh, L.g_d, L.g_dd
    Dn = -Dw * s + Dh * c
    De = Dw * c + Dh * s
    rDn = r * Dn
    return (
        Dw * w_ddd
        + Dh * h_ddd
        + 3 * r * g_d * g_dd * De
        + r * g_d**3 * Dn
        + 3 * (L.Dw_d * L.Dw_dd + L.Dh_d * L.Dh_dd)
    ) / rDn


def limb_states(
    x: Array, xd: Array, xdd: Array, xddd: Array | None, P: PMCParameters, *, angle: bool = True
) -> LimbMotion:
    """Both limbs at once from pose-space states (N, 4): :class:`LimbMotion` of arrays (2, N),
    row 0 = limb 1 (w = yc, h = h1), row 1 = limb 2 (w = xc, h = h2).

    One call on stacked rows halves the number of numpy calls of two separate limbs. The
    kinematics (:func:`motor_profiles`) and the dynamics
    (:func:`pmc_core.dynamics.inverse_dynamics`, ``limbs=``) of one state share it.
    """
    w, h = limb_coordinates(x, P)
    wd, hd = limb_coordinates(xd, P)
    wdd, hdd = limb_coordinates(xdd, P)
    wddd = hddd = None
    if xddd is not None:
        wddd, hddd = limb_coordinates(xddd, P)
    return limb_motion(w, h, wd, hd, wdd, hdd, wddd, hddd, P, angle=angle)


def limb_coordinates(a: Array, P: PMCParameters) -> tuple[Array, Array]:
    """The nut coordinates ``(w, h)`` (2, N) of pose-space rows ``a`` (N, 4) (or their rates),
    as :func:`limb_states` stacks the limbs: ``w = (yc, xc)``, ``h = zc -+ q phi / 2 pi``."""
    A = a.T
    return A[1::-1], A[2] + np.array([[-P.q / TWO_PI], [P.q / TWO_PI]]) * A[3]


def limb_states_from(
    x: Array, xd: Array, xdd: Array, c: Array, s: Array, P: PMCParameters
) -> LimbMotion:
    """:func:`limb_states` without the angle and the jerk, from the elbows' ``cos g, sin g``
    (2, N) of these poses (:func:`pmc_core.kinematics.workspace.checked_elbows`): the same
    values, without evaluating the elbow geometry again."""
    w, h = limb_coordinates(x, P)
    wd, hd = limb_coordinates(xd, P)
    wdd, hdd = limb_coordinates(xdd, P)
    return closure_rates(w, h, wd, hd, wdd, hdd, c, s, P)


def with_angle_and_jerk(x: Array, xddd: Array, L: LimbMotion, P: PMCParameters) -> LimbMotion:
    """``L`` (of the poses ``x``, without angle or jerk) with the elbow angle ``g`` and its
    jerk (from the pose jerks ``xddd``), as :func:`limb_states` with both gives them."""
    w, h = limb_coordinates(x, P)
    g, _, _ = limb_geometry(w, h, P)
    w_ddd, h_ddd = limb_coordinates(xddd, P)
    return replace(L, g=g, g_ddd=elbow_jerk(L, w_ddd, h_ddd, P))


def motor_profiles(
    x: Array, xd: Array, xdd: Array, xddd: Array | None, L: LimbMotion, P: PMCParameters
) -> tuple[Array, Array, Array, Array | None]:
    """Motor angles and their time derivatives (N, 4) from pose-space states and their
    :func:`limb_states` ``L`` (with the angle; with the jerk when ``xddd`` is given)."""
    assert L.g is not None
    JC = drive_matrix(P).T
    d = np.column_stack((x[:, 0], L.g[0], x[:, 1], TWO_PI - L.g[1]))
    dd = np.column_stack((xd[:, 0], L.g_d[0], xd[:, 1], -L.g_d[1]))
    ddd = np.column_stack((xdd[:, 0], L.g_dd[0], xdd[:, 1], -L.g_dd[1]))
    psi, psi_d, psi_dd = d @ JC, dd @ JC, ddd @ JC
    psi_ddd = None
    if xddd is not None:
        assert L.g_ddd is not None
        psi_ddd = np.column_stack((xddd[:, 0], L.g_ddd[0], xddd[:, 1], -L.g_ddd[1])) @ JC
    return psi, psi_d, psi_dd, psi_ddd


def joint_derivatives(
    poses: ArrayLike,
    velocities: ArrayLike,
    accelerations: ArrayLike,
    jerks: ArrayLike | None = None,
    params: PMCParameters | None = None,
    *,
    check: bool = True,
) -> tuple[Array, Array, Array, Array | None]:
    """Motor angles and their exact time derivatives from pose-space states (chain rule).

    Parameters
    ----------
    poses, velocities, accelerations : array_like, shape (N, 4)
        ``x``, ``x_dot``, ``x_ddot`` (SI).
    jerks : array_like, shape (N, 4), optional
        ``x_dddot``; when given, the motor jerk is returned too.

    Returns
    -------
    psi, psi_dot, psi_ddot, psi_dddot : ndarray, shape (N, 4)
        ``psi_dddot`` is ``None`` without ``jerks``.
    """
    P = or_default(params)
    x = validate_poses(poses, P) if check else as_samples(poses, "poses")[0]
    n = x.shape[0]
    arrs = []
    for name, v in (("velocities", velocities), ("accelerations", accelerations)):
        a, _ = as_samples(v, name)
        if a.shape[0] != n:
            raise DimensionError(name, f"({n}, 4)", a.shape)
        arrs.append(a)
    xd, xdd = arrs
    xddd = None
    if jerks is not None:
        xddd, _ = as_samples(jerks, "jerks")
        if xddd.shape[0] != n:
            raise DimensionError("jerks", f"({n}, 4)", xddd.shape)
    return motor_profiles(x, xd, xdd, xddd, limb_states(x, xd, xdd, xddd, P), P)
