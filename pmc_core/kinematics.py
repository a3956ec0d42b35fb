"""Inverse and forward kinematics of the PMC, Jacobians and workspace checks (eq. 3).

Conventions (docs/model.md section 1-2): a pose is ``x = [xc, yc, zc, phi]`` (m, m, m, rad);
the motor angles are ``psi = [psi_1L, psi_1R, psi_2L, psi_2R]`` (rad); the C-drive outputs are
``d = [u1, theta1, u2, theta2]`` and ``psi = J_C d``.

Each limb ``i`` is a planar two-link chain in the plane normal to its drive axis: the elbow
``E = r (cos g, sin g)`` and the nut ``P = (w, h)`` with ``w = yc, h = h1`` for limb 1 and
``w = xc, h = h2`` for limb 2, ``|P - E| = l``. Time derivatives of the elbow angle ``g``
follow exactly from differentiating that closure constraint (see :func:`limb_motion`), which
gives motor velocities, accelerations and jerks by the chain rule, vectorised over samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from .errors import DimensionError, ParameterError, UnreachablePoseError
from .params import PMCParameters, or_default

__all__ = [
    "COS_BETA_MAX",
    "FOREARM_SIN_MIN",
    "TWO_PI",
    "as_samples",
    "drive_matrix",
    "joint_coordinates",
    "inverse_kinematics",
    "forward_kinematics",
    "jacobian",
    "validate_poses",
    "forearm_inclination",
    "joint_derivatives",
    "LimbMotion",
    "limb_motion",
    "limb_states",
    "motor_profiles",
]

#: One turn (rad).
TWO_PI = 2.0 * np.pi

Array = NDArray[np.float64]


def as_samples(values: ArrayLike, field: str, width: int = 4) -> tuple[Array, bool]:
    """``(N, width)`` float array from ``(N, width)`` or ``(width,)``; flag for a single row."""
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1 and arr.shape[0] == width:
        return arr[None, :], True
    if arr.ndim != 2 or arr.shape[1] != width:
        raise DimensionError(field, f"(N, {width}) or ({width},)", arr.shape)
    return arr, False


def drive_matrix(params: PMCParameters | None = None) -> Array:
    """The C-drive Jacobian ``J_C`` of eq. 3b, ``psi = J_C d``.

    ``G`` in both blocks (docs/model.md section 2).
    """
    P = or_default(params)
    a, b = TWO_PI / P.p, P.G
    return np.array([[a, b, 0, 0], [-a, b, 0, 0], [0, 0, a, b], [0, 0, -a, b]], dtype=float)


def _nut_heights(x: Array, q: float) -> tuple[Array, Array]:
    s = q * x[:, 3] / TWO_PI
    return x[:, 2] - s, x[:, 2] + s


def _limb_geometry(w: Array, h: Array, P: PMCParameters) -> tuple[Array, Array, Array]:
    """Elbow angle ``g = alpha + beta``, ``cos beta`` and ``k`` for nut coordinates (w, h)."""
    k = np.sqrt(w * w + h * h)
    alpha = np.arctan(h / w)
    cos_beta = (P.r**2 - P.l**2 + k**2) / (2.0 * P.r * k)
    beta = np.arccos(np.clip(cos_beta, -1.0, 1.0))
    return alpha + beta, cos_beta, k


def _elbow_trig(
    w: Array, h: Array, P: PMCParameters, angle: bool = True
) -> tuple[Array | None, Array, Array]:
    """``g``, ``cos g``, ``sin g`` without evaluating cos/sin (slow ufuncs).

    ``cos alpha = w/k``, ``sin alpha = h/k`` (w > 0) and ``sin beta = sqrt(1 - cos^2 beta)``
    (beta in [0, pi]) give ``cos(alpha + beta)`` and ``sin(alpha + beta)`` by the sum rules.
    Without ``angle`` the angle itself (arctan, arccos) is skipped: ``g`` is ``None``.
    """
    if angle:
        g, cb, k = _limb_geometry(w, h, P)
    else:
        g, k = None, np.sqrt(w * w + h * h)
        cb = (P.r**2 - P.l**2 + k * k) / (2.0 * P.r * k)
    cb = np.clip(cb, -1.0, 1.0)
    sb = np.sqrt(1.0 - cb * cb)
    ca, sa = w / k, h / k
    return g, ca * cb - sa * sb, sa * cb + ca * sb


def _check_margins(cos_beta_max: float, forearm_sin_min: float) -> None:
    # the comparisons also reject NaN, which would disable the checks
    if not 0.0 < cos_beta_max <= 1.0:
        raise ParameterError(
            f"cos_beta_max: must be in (0, 1], got {cos_beta_max}", field="cos_beta_max"
        )
    if not 0.0 < forearm_sin_min < 1.0:
        raise ParameterError(
            f"forearm_sin_min: must be in (0, 1), got {forearm_sin_min}", field="forearm_sin_min"
        )


def forearm_inclination(poses: ArrayLike, params: PMCParameters | None = None) -> Array:
    """Sine of each forearm's inclination below the horizontal, ``-D_h,i / l``, shape (N, 2).

    Column ``i - 1`` is limb ``i``, with the elbow of the IK branch (docs/model.md section
    2.4): negative for a nut above its elbow (the other assembly mode), near 0 at the parallel
    singularity. Poses are not validated (NaN where a limb cannot reach).
    """
    P = or_default(params)
    x, single = as_samples(poses, "poses")
    h1, h2 = _nut_heights(x, P.q)
    w = np.stack((x[:, 1], x[:, 0]))
    h = np.stack((h1, h2))
    with np.errstate(invalid="ignore"):
        _, _, sg = _elbow_trig(w, h, P, angle=False)
    out = (-(h - P.r * sg) / P.l).T
    return out[0] if single else out


def _forearm_findings(
    limb: int, w: Array, h: Array, ok: NDArray[np.bool_], P: PMCParameters, forearm_sin_min: float
) -> list[tuple[int, int, str, str]]:
    """The assembly-mode and parallel-singularity checks of one limb (docs/model.md 2.4).

    ``-D_h / l`` is the sine of the forearm's inclination below the horizontal, with the elbow
    of the IK branch; ``ok`` masks the samples the reach and serial checks already passed.
    """
    _, _, sg = _elbow_trig(w, h, P, angle=False)
    incl = -(h - P.r * sg) / P.l
    found = []
    above = (incl < 0.0) & ok
    if above.any():
        i = int(np.argmax(above))
        found.append(
            (
                i,
                limb,
                "assembly_mode",
                f"nut {limb} is above its elbow (D_h{limb} = {-incl[i] * P.l:.6g} m > 0): the "
                "other assembly mode, not reachable without crossing the parallel singularity",
            )
        )
    flat = (incl < forearm_sin_min) & ~above & ok
    if flat.any():
        i = int(np.argmax(flat))
        found.append(
            (
                i,
                limb,
                "forearm_horizontal",
                f"-D_h{limb} / l = {incl[i]:.6g} < {forearm_sin_min:g} (forearm too close to "
                "horizontal, the parallel singularity)",
            )
        )
    return found


def validate_poses(
    poses: ArrayLike,
    params: PMCParameters | None = None,
    *,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
    field: str = "poses",
) -> Array:
    """Check that every pose is finite, in the quadrant, reachable in the built assembly mode
    and away from both singularities (docs/model.md section 2.4).

    Parameters
    ----------
    poses : array_like, shape (N, 4) or (4,)
        ``[xc, yc, zc, phi]`` in m and rad.
    cos_beta_max : float
        Serial-singularity margin: ``|cos beta_i|`` must not exceed it, in (0, 1].
    forearm_sin_min : float
        Parallel-singularity margin: the forearm's inclination below the horizontal,
        ``-D_h,i / l``, must be at least this, in (0, 1). A nut above its elbow
        (``D_h,i > 0``) is the other assembly mode and is rejected as such.
    field : str
        Name of the argument in the error.

    Returns
    -------
    ndarray, shape (N, 4)

    Raises
    ------
    UnreachablePoseError
        For the first offending sample, with its index, the limb and the reason:
        ``not_finite``, ``outside_quadrant``, ``unreachable``, ``singular``,
        ``assembly_mode`` or ``forearm_horizontal``.
    ParameterError
        For a margin out of its range (``field`` names it).
    """
    P = or_default(params)
    _check_margins(cos_beta_max, forearm_sin_min)
    x, _ = as_samples(poses, field)
    finite = np.isfinite(x).all(axis=1)
    if not finite.all():
        i = int(np.argmin(finite))
        raise UnreachablePoseError(
            i, None, "not_finite", f"pose {x[i].tolist()} is NaN or inf", field
        )
    for col, name in ((0, "xc"), (1, "yc")):
        bad = x[:, col] <= 0.0
        if bad.any():
            i = int(np.argmax(bad))
            raise UnreachablePoseError(
                i,
                2 if col == 0 else 1,
                "outside_quadrant",
                f"{name} = {x[i, col]:.6g} m must be > 0 (workspace xc > 0, yc > 0)",
                field,
            )
    h1, h2 = _nut_heights(x, P.q)
    lo, hi = abs(P.r - P.l), P.r + P.l
    bad_index: list[tuple[int, int, str, str]] = []
    for limb, w, h in ((1, x[:, 1], h1), (2, x[:, 0], h2)):
        k = np.hypot(w, h)
        out = (k <= lo) | (k >= hi)
        if out.any():
            i = int(np.argmax(out))
            bad_index.append(
                (
                    i,
                    limb,
                    "unreachable",
                    f"nut distance k{limb} = {k[i]:.6g} m outside ({lo:.6g}, {hi:.6g})",
                )
            )
        cos_beta = (P.r**2 - P.l**2 + k**2) / (2.0 * P.r * k)
        sing = (np.abs(cos_beta) > cos_beta_max) & ~out
        if sing.any():
            i = int(np.argmax(sing))
            bad_index.append(
                (
                    i,
                    limb,
                    "singular",
                    f"|cos beta{limb}| = {abs(cos_beta[i]):.6g} > {cos_beta_max:g} "
                    "(too close to a singularity)",
                )
            )
        bad_index += _forearm_findings(limb, w, h, ~out & ~sing, P, forearm_sin_min)
    if bad_index:
        i, limb, reason, msg = min(bad_index)
        raise UnreachablePoseError(i, limb, reason, msg, field)
    return x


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
    h1, h2 = _nut_heights(x, P.q)
    g1, _, _ = _limb_geometry(x[:, 1], h1, P)
    g2, _, _ = _limb_geometry(x[:, 0], h2, P)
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
    r = P.r
    g, c, s = _elbow_trig(w, h, P, angle)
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
    g_ddd = None
    if w_ddd is not None and h_ddd is not None:
        g_ddd = (
            Dw * w_ddd
            + Dh * h_ddd
            + 3 * r * g_d * g_dd * De
            + r * g_d**3 * Dn
            + 3 * (Dw_d * Dw_dd + Dh_d * Dh_dd)
        ) / rDn
    return LimbMotion(g, c, s, g_d, g_dd, g_ddd, Dw, Dh, Dw_d, Dh_d, Dw_dd, Dh_dd)


def limb_states(
    x: Array, xd: Array, xdd: Array, xddd: Array | None, P: PMCParameters, *, angle: bool = True
) -> LimbMotion:
    """Both limbs at once from pose-space states (N, 4): :class:`LimbMotion` of arrays (2, N),
    row 0 = limb 1 (w = yc, h = h1), row 1 = limb 2 (w = xc, h = h2).

    One call on stacked rows halves the number of numpy calls of two separate limbs. The
    kinematics (:func:`motor_profiles`) and the dynamics
    (:func:`pmc_core.dynamics.inverse_dynamics`, ``limbs=``) of one state share it.
    """
    kk = np.array([[-P.q / TWO_PI], [P.q / TWO_PI]])

    def wh(a: Array) -> tuple[Array, Array]:
        A = a.T
        return A[1::-1], A[2] + kk * A[3]

    w, h = wh(x)
    wd, hd = wh(xd)
    wdd, hdd = wh(xdd)
    wddd = hddd = None
    if xddd is not None:
        wddd, hddd = wh(xddd)
    return limb_motion(w, h, wd, hd, wdd, hdd, wddd, hddd, P, angle=angle)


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
    h1, h2 = _nut_heights(x, P.q)
    Jd = np.zeros((n, 4, 4))
    Jd[:, 0, 0] = 1.0
    Jd[:, 2, 1] = 1.0
    for row, w, h, sign, wcol, ksign in (
        (1, x[:, 1], h1, 1.0, 1, -1.0),
        (3, x[:, 0], h2, -1.0, 0, 1.0),
    ):
        _, c, s = _elbow_trig(w, h, P)
        Dw, Dh = w - P.r * c, h - P.r * s
        rDn = P.r * (-Dw * s + Dh * c)
        gw, gh = Dw / rDn, Dh / rDn
        Jd[:, row, wcol] = sign * gw
        Jd[:, row, 2] = sign * gh
        Jd[:, row, 3] = sign * gh * ksign * k
    J = np.einsum("ij,njk->nik", drive_matrix(P), Jd)
    return J[0] if single else J
