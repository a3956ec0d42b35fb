"""The workspace check (docs/model.md section 2.4): reach, the quadrant, the serial and the
parallel singularity margins and the built assembly mode, with the first offending sample.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from ..errors import ParameterError, UnreachablePoseError
from ..params import PMCParameters, or_default
from .geometry import TWO_PI, Array, as_samples, elbow_trig, nut_heights

__all__ = ["check_margins", "checked_elbows", "forearm_inclination", "validate_poses"]


def check_margins(cos_beta_max: float, forearm_sin_min: float) -> None:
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
    h1, h2 = nut_heights(x, P.q)
    w = np.stack((x[:, 1], x[:, 0]))
    h = np.stack((h1, h2))
    with np.errstate(invalid="ignore"):
        _, _, sg = elbow_trig(w, h, P, angle=False)
    out = (-(h - P.r * sg) / P.l).T
    return out[0] if single else out


def _forearm_findings(
    limb: int, w: Array, h: Array, ok: NDArray[np.bool_], P: PMCParameters, forearm_sin_min: float
) -> tuple[list[tuple[int, int, str, str]], Array, Array]:
    """The assembly-mode and parallel-singularity checks of one limb (docs/model.md 2.4), and
    the elbow's ``cos g, sin g`` they use.

    ``-D_h / l`` is the sine of the forearm's inclination below the horizontal, with the elbow
    of the IK branch; ``ok`` masks the samples the reach and serial checks already passed.
    """
    _, cg, sg = elbow_trig(w, h, P, angle=False)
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
    return found, cg, sg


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
    x, _, _ = checked_elbows(
        poses, params, cos_beta_max=cos_beta_max, forearm_sin_min=forearm_sin_min, field=field
    )
    return x


def checked_elbows(
    poses: ArrayLike,
    params: PMCParameters | None = None,
    *,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
    field: str = "poses",
) -> tuple[Array, Array, Array]:
    """:func:`validate_poses`, and the elbows' ``cos g, sin g`` (2, N) its checks computed,
    limb 1 then limb 2: those of :func:`pmc_core.kinematics.limb_states` of these poses (the
    nut coordinates of :func:`pmc_core.kinematics.motion.limb_coordinates`), which a
    trajectory reuses for its limb motion."""
    P = or_default(params)
    check_margins(cos_beta_max, forearm_sin_min)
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
    # the nut heights as limb_coordinates stacks them: z -+ (q / 2 pi) phi
    h1, h2 = x[:, 2] + np.array([[-P.q / TWO_PI], [P.q / TWO_PI]]) * x[:, 3]
    lo, hi = abs(P.r - P.l), P.r + P.l
    bad_index: list[tuple[int, int, str, str]] = []
    trig = np.empty((2, 2, x.shape[0]))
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
        found, trig[0, limb - 1], trig[1, limb - 1] = _forearm_findings(
            limb, w, h, ~out & ~sing, P, forearm_sin_min
        )
        bad_index += found
    if bad_index:
        i, limb, reason, msg = min(bad_index)
        raise UnreachablePoseError(i, limb, reason, msg, field)
    return x, trig[0], trig[1]
