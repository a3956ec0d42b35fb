"""Dense evaluation of a TOPP-RA output: torque, speed and jerk between the gridpoints."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..deadline import check_deadline
from ..dynamics.inverse import inverse_dynamics
from ..kinematics import joint_derivatives
from ..params import PMCParameters, check_limits
from .result import CompareStatus, MethodResult, Profile
from .solve import Segment, Solution

Array = NDArray[np.float64]

__all__ = ["DENSE_CHUNK", "DENSE_PER_INTERVAL", "evaluate_toppra", "toppra_entry"]


#: Dense evaluation instants per grid interval.
DENSE_PER_INTERVAL = 8
#: Instants evaluated at once between two checks of the deadline (~10 ms of work).
DENSE_CHUNK = 2048


def evaluate_toppra(
    segs: list[Segment],
    sols: list[Solution],
    P: PMCParameters,
    wrench: Any,
    torque_limit: Array,
    speed_limit: Array,
) -> dict[str, Any]:
    """Dense and grid measures of a TOPP-RA solution (all segments in sequence), with the
    dense torque profile they were measured on (:class:`Profile`)."""
    n = DENSE_PER_INTERVAL
    frac = np.arange(n) / n
    dense_tau, grid_tau, speeds, jerks, times = [], [], [], [], []
    t_off = 0.0
    for seg, sol in zip(segs, sols, strict=True):
        grid, sd, u = seg.grid, sol.sd, sol.u
        ds = np.diff(grid)
        dt = 2.0 * ds / (sd[1:] + sd[:-1])
        # instants t_i + frac * dt_i of every interval (constant sdd u_i), plus the end
        tau_t = (frac[None, :] * dt[:, None]).ravel()
        i = np.repeat(np.arange(len(ds)), n)
        sd_t = sd[i] + u[i] * tau_t
        s_t = grid[i] + sd[i] * tau_t + 0.5 * u[i] * tau_t**2
        s_t = np.append(s_t, 1.0)
        sd_t = np.append(sd_t, sd[-1])
        u_t = np.append(u[i], u[-1])
        tau, pd, pdd = _dense_motion(seg, s_t, sd_t, u_t, P, wrench)
        dense_tau.append(tau)
        speeds.append(np.abs(pd).max(axis=0))
        t_abs = np.append(np.cumsum(np.concatenate(([0.0], dt)))[i] + tau_t, dt.sum())
        jerks.append(np.abs(np.diff(pdd, axis=0) / np.diff(t_abs)[:, None]).max(axis=0))
        times.append(t_off + t_abs)
        t_off += float(dt.sum())
        # at the gridpoints where a constraint holds (s_N has no interval of its own)
        tq = seg.torque
        grid_tau.append(
            tq.a[:-1] * u[:, None]
            + tq.b[:-1] * (sd[:-1] ** 2)[:, None]
            + tq.c[:-1]
            + P.b_motor * seg.dpsi[:-1] * sd[:-1, None]
        )
    dense = np.max([np.abs(x).max(axis=0) for x in dense_tau], axis=0)
    gridp = np.max([np.abs(x).max(axis=0) for x in grid_tau], axis=0)
    speed = np.max(speeds, axis=0)
    verdict = check_limits(dense, speed, torque_limit, speed_limit)
    return {
        "duration": float(sum(s.duration for s in sols)),
        "peak_torque_dense": dense,
        "peak_torque_grid": gridp,
        "peak_speed": speed,
        "peak_jerk": np.max(jerks, axis=0),
        "limit_exceedance": verdict.torque_exceedance,
        "dense_over_grid": float(dense.max() / gridp.max() - 1.0),
        "within_limits": verdict.within,
        "profile": Profile(np.concatenate(times), np.concatenate(dense_tau)),
    }


def _dense_motion(
    seg: Segment, s_t: Array, sd_t: Array, u_t: Array, P: PMCParameters, wrench: Any
) -> tuple[Array, Array, Array]:
    """Motor torques, speeds and accelerations (M, 4) at path positions ``s_t`` with path
    speed ``sd_t`` and acceleration ``u_t``, in chunks of :data:`DENSE_CHUNK` instants
    between which the :func:`~pmc_core.deadline.current_deadline` is checked (every value
    is per instant: the chunks change no number)."""
    out: list[tuple[Array, Array, Array]] = []
    for lo in range(0, len(s_t), DENSE_CHUNK):
        check_deadline("the dense evaluation of a TOPP-RA profile")
        sl = slice(lo, lo + DENSE_CHUNK)
        s, sd, u = s_t[sl], sd_t[sl], u_t[sl]
        X, X1, X2 = seg.path(s), seg.path(s, 1), seg.path(s, 2)
        v = X1 * sd[:, None]
        acc = X2 * (sd**2)[:, None] + X1 * u[:, None]
        tau = inverse_dynamics(X, v, acc, P, wrench, check=False)
        _, pd, pdd, _ = joint_derivatives(X, v, acc, None, P, check=False)
        out.append((tau, pd, pdd))
    tau, pd, pdd = (np.concatenate(parts) for parts in zip(*out, strict=True))
    return tau, pd, pdd


def toppra_entry(
    segs: list[Segment],
    sols: list[Solution] | str,
    P: PMCParameters,
    wrench: Any,
    torque_limit: Array,
    speed_limit: Array,
    t0: float | None,
    message: str,
    **kw: Any,
) -> MethodResult:
    """The :class:`MethodResult` of TOPP-RA solutions (a message: the solve failed).

    ``t0`` is unused (the caller times the method, :attr:`ToppraComparison.method_ms`); it
    stays in the signature for callers that still pass a start time.
    """
    if isinstance(sols, str):
        return MethodResult(
            status=CompareStatus.FAILED,
            message=sols,
            **kw,
        )
    ev = evaluate_toppra(segs, sols, P, wrench, torque_limit, speed_limit)
    ev.update(kw)
    return MethodResult(
        status=CompareStatus.OK,
        message=message,
        segment_durations=[s.duration for s in sols],
        grid=[seg.grid for seg in segs],
        sd=[s.sd for s in sols],
        **ev,
    )
