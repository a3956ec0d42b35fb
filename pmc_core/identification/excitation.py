"""The excitation motion for identification (docs/model.md section 3.5): a finite Fourier
series in pose space, at rest at both ends, optimised for the condition number of the base
regressor inside the workspace margins and the motor limits.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from ..dynamics.inverse import inverse_dynamics
from ..errors import ParameterError
from ..kinematics import TWO_PI, joint_derivatives, limb_motion, validate_poses
from ..params import PMCParameters, limit_vector, or_default
from ..trajectory import PoseTrajectory
from .regressor import base_vector, regressor

Array = NDArray[np.float64]

__all__ = [
    "EXCITATION_CENTER",
    "EXCITATION_COS_BETA_MAX",
    "EXCITATION_FOREARM_SIN_MIN",
    "EXCITATION_HARMONICS",
    "EXCITATION_LIMIT_FRACTION",
    "EXCITATION_XY_MIN",
    "FUNDAMENTAL_HZ",
    "excitation_trajectory",
    "workspace_margins",
]

#: Pose the motion starts and ends at, at rest, and oscillates about: ``[xc, yc, zc, phi]``.
EXCITATION_CENTER = (0.25, 0.25, -0.45, 0.0)
#: Fundamental frequency of the series (Hz), rounded so that a whole number of periods fills
#: the duration; harmonics 1 .. :data:`EXCITATION_HARMONICS`.
FUNDAMENTAL_HZ = 0.5
EXCITATION_HARMONICS = 4
#: Serial-singularity margin of the motion (``|cos beta_i|``; the workspace check's is 0.98).
EXCITATION_COS_BETA_MAX = 0.85
#: Parallel-singularity margin: the nut below its elbow with ``-D_h,i / l`` at least this
#: (the workspace check's is 0.1).
EXCITATION_FOREARM_SIN_MIN = 0.5
#: Smallest ``xc`` and ``yc`` of the motion (m), away from the quadrant's edges.
EXCITATION_XY_MIN = 0.1
#: Peak motor speed and torque of the motion, as a fraction of the limits.
EXCITATION_LIMIT_FRACTION = 0.8
#: Optimisation grid: samples per period of the fundamental, and the iteration budget.
_GRID = 64
_MAXITER = 30
#: Forward-difference step of the gradient (coefficients are O(1)), and the objective value
#: below which a start is inside the margins.
_FD_STEP = 1e-6
_FEASIBLE = 50.0
#: Scale of each pose coordinate's coefficients (m, m, m, rad): the start of the search.
_AMPLITUDE = np.array([0.04, 0.04, 0.03, 1.2])


def workspace_margins(poses: Array, params: PMCParameters) -> tuple[Array, Array]:
    """``|cos beta_i|`` and ``-D_h,i / l`` of each limb (docs/model.md section 2.4), (2, N)."""
    k = params.q / TWO_PI
    X = poses.T
    h = X[2] + np.array([[-k], [k]]) * X[3]
    w = X[1::-1]
    z = np.zeros_like(w)
    kk = np.sqrt(w * w + h * h)
    cb = (params.r**2 - params.l**2 + kk * kk) / (2.0 * params.r * kk)
    with np.errstate(invalid="ignore", divide="ignore"):
        L = limb_motion(w, h, z, z, z, z, None, None, params, angle=False)
    # out of reach (|cos beta| > 1): the forearm margin is NaN; report it as violated
    return np.abs(cb), np.nan_to_num(-L.Dh / params.l, nan=-1.0)


def _basis(K: int) -> tuple[Array, Array]:
    """Null spaces of the rest conditions at t = 0: ``sum k a_k = 0``, ``sum k^2 b_k = 0``."""
    k = np.arange(1, K + 1, dtype=float)
    return scipy.linalg.null_space(k[None, :]), scipy.linalg.null_space((k * k)[None, :])


def _series(z: Array, t: Array, omega: float, center: Array, K: int) -> tuple[Array, Array, Array]:
    """Poses, velocities, accelerations (B, M, 4) of the series for free coefficients (B, nz).

    ``x_j = c_j + sum_k a_jk sin(k w t) + b_jk (cos(k w t) - 1)``: ``x(0) = c``, and the
    null-space coordinates keep ``x_dot(0) = x_ddot(0) = 0`` (and at every whole period).
    """
    Na, Nb = _basis(K)
    Z = z.reshape(-1, 4, 2, K - 1)
    a = Z[:, :, 0] @ Na.T * _AMPLITUDE[:, None]  # (B, 4, K)
    b = Z[:, :, 1] @ Nb.T * _AMPLITUDE[:, None]
    kw = np.arange(1, K + 1, dtype=float) * omega
    ph = np.outer(t, kw)  # (M, K)
    s, c = np.sin(ph), np.cos(ph)
    at, bt = a.transpose(0, 2, 1), b.transpose(0, 2, 1)
    x = center + s @ at + (c - 1.0) @ bt
    xd = (c * kw) @ at - (s * kw) @ bt
    xdd = -(s * kw**2) @ at - (c * kw**2) @ bt
    return x, xd, xdd


def _objectives(
    z: Array,
    t: Array,
    omega: float,
    center: Array,
    K: int,
    P: PMCParameters,
    scale: Array,
    limits: tuple[Array, Array],
) -> Array:
    """``log cond`` of the scaled regressor plus penalties on the margins and limits, (B,).

    One batch for all B coefficient vectors (the finite-difference gradient is one call).
    """
    x, xd, xdd = _series(z, t, omega, center, K)
    B, M = x.shape[:2]
    xf, xdf, xddf = (v.reshape(-1, 4) for v in (x, xd, xdd))
    cb, fs = workspace_margins(xf, P)
    pen = np.maximum(cb - EXCITATION_COS_BETA_MAX, 0.0) ** 2
    pen += np.maximum(EXCITATION_FOREARM_SIN_MIN - fs, 0.0) ** 2
    pen = pen.sum(axis=0) + (np.maximum(EXCITATION_XY_MIN - xf[:, :2], 0.0) ** 2).sum(axis=1)
    pen = pen.reshape(B, M).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        _, psi_d, _, _ = joint_derivatives(xf, xdf, xddf, None, P, check=False)
        Y = regressor(xf, xdf, xddf, P, check=False) * scale
    finite = np.isfinite(Y).all(axis=(1, 2)).reshape(B, M).all(axis=1)
    Y = np.where(np.isfinite(Y), Y, 0.0)
    tau = Y.sum(axis=2)
    frac = EXCITATION_LIMIT_FRACTION
    psi_d = np.nan_to_num(np.abs(psi_d), posinf=1e12)
    over = np.maximum(np.minimum(psi_d, 1e12) / (frac * limits[1]) - 1.0, 0.0) ** 2
    over += np.maximum(np.abs(tau) / (frac * limits[0]) - 1.0, 0.0) ** 2
    s = np.linalg.svd(Y.reshape(B, M * 4, -1), compute_uv=False)
    cond = s[:, 0] / np.maximum(s[:, -1], 1e-12 * s[:, 0])
    value = np.log(cond) + 1e4 * pen + 1e2 * over.reshape(B, -1).sum(axis=1) / M
    return np.where(finite, value, 1e6)


def _within(x: Array, xd: Array, xdd: Array, P: PMCParameters, limits: tuple[Array, Array]) -> bool:
    cb, fs = workspace_margins(x, P)
    if (
        cb.max() > EXCITATION_COS_BETA_MAX
        or fs.min() < EXCITATION_FOREARM_SIN_MIN
        or x[:, :2].min() < EXCITATION_XY_MIN
    ):
        return False
    _, psi_d, _, _ = joint_derivatives(x, xd, xdd, None, P, check=False)
    tau = inverse_dynamics(x, xd, xdd, P, check=False)
    frac = EXCITATION_LIMIT_FRACTION
    return bool(
        (np.abs(psi_d).max(axis=0) <= frac * limits[1]).all()
        and (np.abs(tau).max(axis=0) <= frac * limits[0]).all()
    )


def excitation_trajectory(
    duration: float = 10.0,
    *,
    period: float = 0.001,
    params: PMCParameters | None = None,
    seed: int = 0,
) -> PoseTrajectory:
    """A motion that excites every base parameter, to be run on the robot and logged.

    A finite Fourier series in pose space (fundamental :data:`FUNDAMENTAL_HZ`, rounded to a
    whole number of periods in ``duration``, harmonics 1 .. :data:`EXCITATION_HARMONICS`)
    about :data:`EXCITATION_CENTER`, at rest there at both ends (zero velocity and
    acceleration), its coefficients optimised from a seeded start (scipy.optimize, L-BFGS-B)
    for the condition number of the base regressor (columns scaled by the prior's base
    parameters), inside the margins :data:`EXCITATION_COS_BETA_MAX` and
    :data:`EXCITATION_FOREARM_SIN_MIN` (nut below the elbow) and at most
    :data:`EXCITATION_LIMIT_FRACTION` of the motor speed and torque limits. Deterministic for
    a given seed.

    Parameters
    ----------
    duration : float
        Length of the motion (s), >= one period of the fundamental's 1 / FUNDAMENTAL_HZ.
    period : float
        Sampling period of the returned trajectory (s), the period to log at.
    params : PMCParameters, optional
        The robot the limits and the scaling are taken from (a prior).
    seed : int
        Start of the search.

    Returns
    -------
    PoseTrajectory
        Uniform samples ``0, period, ..., duration`` (``duration`` rounded to the period).
    """
    P = or_default(params)
    for name, v in (("duration", duration), ("period", period)):
        if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
            raise ParameterError(f"{name}: must be a finite number > 0, got {v!r}", field=name)
    if duration * FUNDAMENTAL_HZ < 0.5:
        raise ParameterError(
            f"duration: must be at least {0.5 / FUNDAMENTAL_HZ:g} s, got {duration!r}",
            field="duration",
        )
    steps = int(round(duration / period))
    if steps < 4:
        raise ParameterError(f"period: {period!r} s gives fewer than 5 samples", field="period")
    periods = max(1, round(duration * FUNDAMENTAL_HZ))
    omega = TWO_PI * periods / duration
    K = EXCITATION_HARMONICS
    center = np.asarray(EXCITATION_CENTER, dtype=float)
    limits = (limit_vector(None, P.tau_max, "tau_max"), limit_vector(None, P.omega_max, "w"))
    prior = base_vector(P)
    scale = np.where(prior > 0, prior, 1.0)
    t_opt = np.linspace(0.0, TWO_PI / omega, _GRID, endpoint=False)
    rng = np.random.default_rng(seed)
    z0 = rng.normal(scale=0.5, size=8 * (K - 1))
    args = (t_opt, omega, center, K, P, scale, limits)
    # a start inside the margins: shrink the seeded coefficients until they hold
    while _objectives(z0, *args)[0] >= _FEASIBLE:
        z0 = 0.7 * z0
    eye = _FD_STEP * np.eye(z0.shape[0])

    def fun(z: Array) -> tuple[float, Array]:
        f = _objectives(np.vstack((z, z + eye)), *args)
        return float(f[0]), (f[1:] - f[0]) / _FD_STEP

    import scipy.optimize  # heavy: loaded by the first excitation motion

    sol = scipy.optimize.minimize(
        fun, z0, jac=True, method="L-BFGS-B", options={"maxiter": _MAXITER}
    )
    z = sol.x if sol.fun < fun(z0)[0] else z0
    t = np.linspace(0.0, steps * period, steps + 1)
    x, xd, xdd = (v[0] for v in _series(z, t, omega, center, K))
    while not _within(x, xd, xdd, P, limits):  # the fine grid may see a peak the coarse missed
        z = 0.97 * z
        x, xd, xdd = (v[0] for v in _series(z, t, omega, center, K))
    validate_poses(x, P)
    return PoseTrajectory(t, x, P, check_workspace=False)
