"""Open-loop integration of the forward dynamics: :func:`simulate` (scipy's ``solve_ivp``,
stopping where the pose leaves the workspace margin) and a vectorised :func:`rk4_step`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from ..kinematics import TWO_PI, as_samples, forearm_inclination, validate_poses
from ..params import PMCParameters, or_default
from .inputs import broadcast_rows, wrench_force
from .inverse import solve_pose_accelerations

Array = NDArray[np.float64]

__all__ = ["OPEN_LOOP_MESSAGES", "OpenLoopResult", "OpenLoopStatus", "simulate", "rk4_step"]


class OpenLoopStatus(StrEnum):
    """How an open-loop integration ended (:attr:`OpenLoopResult.status`)."""

    OK = "ok"
    LEFT_WORKSPACE = "left_workspace"
    FAILED = "failed"


#: What each :class:`OpenLoopStatus` means (the result's ``message`` adds the particulars).
OPEN_LOOP_MESSAGES: dict[OpenLoopStatus, str] = {
    OpenLoopStatus.OK: "integrated to the end of the time span",
    OpenLoopStatus.LEFT_WORKSPACE: "stopped where the pose left the workspace margin",
    OpenLoopStatus.FAILED: "the integrator failed (scipy.integrate.solve_ivp's message)",
}
#: solve_ivp's integer status -> ours (0 end reached, 1 terminal event, -1 failure)
_FROM_SOLVE_IVP = {0: OpenLoopStatus.OK, 1: OpenLoopStatus.LEFT_WORKSPACE}


@dataclass(frozen=True)
class OpenLoopResult:
    """Outcome of :func:`simulate`.

    Attributes
    ----------
    t : ndarray (M,)
    poses, velocities : ndarray (M, 4)
        ``x`` and ``x_dot`` at ``t``.
    status : OpenLoopStatus
        ``ok`` (the end of the span), ``left_workspace`` (the samples stop there) or
        ``failed`` (:data:`OPEN_LOOP_MESSAGES`).
    message : str
    """

    t: Array
    poses: Array
    velocities: Array
    status: OpenLoopStatus
    message: str

    @property
    def success(self) -> bool:
        """Whether the samples are a valid motion (up to where it stopped)."""
        return self.status != OpenLoopStatus.FAILED


def _workspace_margin(
    x: Array, P: PMCParameters, cos_beta_max: float, forearm_sin_min: float
) -> float:
    k = P.q / TWO_PI
    h = np.array([x[2] - k * x[3], x[2] + k * x[3]])
    w = np.array([x[1], x[0]])
    kk = np.sqrt(w * w + h * h)
    cb = (P.r**2 - P.l**2 + kk * kk) / (2.0 * P.r * kk)
    incl = forearm_inclination(x, P)
    return float(min(cos_beta_max - np.abs(cb).max(), incl.min() - forearm_sin_min, x[0], x[1]))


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
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> OpenLoopResult:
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
    OpenLoopResult
        ``status = "left_workspace"`` when the pose leaves the workspace
        (``|cos beta_i| > cos_beta_max``, ``-D_h,i / l < forearm_sin_min`` or the quadrant);
        the samples up to that time are returned.
    """
    P = or_default(params)
    x0a = validate_poses(
        x0, P, cos_beta_max=cos_beta_max, forearm_sin_min=forearm_sin_min, field="x0"
    )[0]
    xd0 = broadcast_rows(xdot0, "xdot0", 1)[0]
    fext = wrench_force(wrench, 1)

    def rhs(t: float, y: Array) -> Array:
        x, xd = y[None, :4], y[None, 4:]
        tau = np.asarray(torque_fn(t, y[:4], y[4:]), dtype=float).reshape(1, 4)
        return np.concatenate((y[4:], solve_pose_accelerations(x, xd, tau, P, fext, coulomb)[0]))

    def leave(t: float, y: Array) -> float:
        return _workspace_margin(y[:4], P, cos_beta_max, forearm_sin_min)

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
    return OpenLoopResult(
        t=sol.t,
        poses=sol.y[:4].T.copy(),
        velocities=sol.y[4:].T.copy(),
        status=_FROM_SOLVE_IVP.get(int(sol.status), OpenLoopStatus.FAILED),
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
    P = or_default(params)
    xa, single = as_samples(x, "x")
    n = xa.shape[0]
    v = broadcast_rows(xdot, "xdot", n)
    u = broadcast_rows(tau, "tau", n)
    fext = wrench_force(wrench, n)

    def acc(p: Array, q: Array) -> Array:
        return solve_pose_accelerations(p, q, u, P, fext, coulomb)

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
