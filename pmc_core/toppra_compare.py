"""TOPP-RA on the same path and dynamics as C_t, side by side, with the bound on peak torque.

The comparison re-times one pose path four ways and measures each on the same footing:

* ``ct_auto`` / ``ct_given``: :func:`pmc_core.scheduling.schedule` (paper eq. 1-2);
* ``toppra_time_optimal``: TOPP-RA (Pham & Pham, IEEE T-RO 2018) under the motor torque and
  speed limits;
* ``toppra_fixed_duration``: TOPP-RA with a desired duration (``toppra.algorithm.TOPPRAsd``)
  at the cycle time;
* ``min_peak_bound``: the smallest common motor torque limit whose time-optimal duration is
  the cycle time, i.e. the lowest peak torque any re-timing of this path can have at ``T``
  (up to the grid discretisation, which relaxes the constraint between gridpoints).

How the problem is given to TOPP-RA
-----------------------------------
*Segments.* The cycle is split at its rest points (motor speed zero: both ends and every
interior speed minimum below :data:`REST_RTOL` of the peak, e.g. the turnaround of the Adept
cycle) and every segment is solved rest to rest (``sd = 0`` at both ends).

*Path.* In each segment the pose path ``x(s)`` is a quintic interpolating B-spline through the
trajectory's pose samples, with ``s`` in ``[0, 1]`` the normalised motor-space arc length
``int |psi_dot| dt`` (a parameter whose derivative never vanishes inside a segment, unlike the
original time at a rest). :class:`PosePath` has toppra's ``__call__(s, order)`` interface.

*Dynamics.* ``tau = a(s) sdd + b(s) sd^2 + c(s)`` with ``a, b, c`` from
:func:`pmc_core.dynamics.path_coefficients` in one vectorised call over the gridpoints, handed
to toppra by :class:`TorqueConstraint` (toppra's canonical linear form, ``F v <= g``).
*Viscous friction* ``b_motor psi'(s) sd`` is linear in ``sd`` and has no place in that form:
it is added to ``c(s)`` with ``sd`` of the previous solve, iterated to a fixed point
(:data:`FRICTION_RTOL`; the first solve is without it) and it is included in full in every
dense torque. *Speed limits* ``|psi'(s)| sd <= omega`` become bounds on ``x = sd^2``
(:class:`SpeedConstraint`), ``psi'(s) = J(x(s)) x'(s)`` with the analytic Jacobian.

*Evaluation.* TOPP-RA's output has a constant ``sdd`` per grid interval (toppra's
``ParametrizeConstAccel``); every TOPP-RA entry is evaluated on it at
:data:`DENSE_PER_INTERVAL` instants per interval with the full inverse dynamics (friction
included): ``peak_torque_dense``, against ``peak_torque_grid`` at the gridpoints. C_t entries
are evaluated at every sample of the scheduled trajectory (a smooth re-timing). Motor jerk of a
TOPP-RA output is impulsive at the gridpoints (``sdd`` jumps); its ``peak_jerk`` is the
difference quotient of the motor acceleration between consecutive dense instants, so it grows
as the sampling is refined.

Failures are results: ``status`` is ``"ok"``, ``"infeasible"`` (a limit below the static
load), ``"duration_unreachable"`` (with ``optimal_duration``) or ``"failed"`` (with toppra's
return code). Only a spent compute budget raises (:class:`ComputeLimitError`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import toppra.algorithm as talgo
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import make_interp_spline
from scipy.optimize import brentq
from toppra.constraint import DiscretizationType, LinearConstraint
from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate
from toppra.exceptions import ToppraError
from toppra.interpolator import AbstractGeometricPath

from .dynamics import inverse_dynamics, path_coefficients
from .errors import ParameterError, PmcError
from .kinematics import jacobian, joint_derivatives
from .params import PMCParameters
from .scheduling import Basis, CriticalPoint, schedule
from .trajectory import PoseTrajectory

__all__ = [
    "DEFAULT_GRIDPOINTS",
    "DEFAULT_COMPUTE_LIMIT",
    "DENSE_PER_INTERVAL",
    "FRICTION_MAX_ITERATIONS",
    "FRICTION_RTOL",
    "REST_RTOL",
    "ComputeLimitError",
    "MethodResult",
    "PosePath",
    "SpeedConstraint",
    "ToppraComparison",
    "TorqueConstraint",
    "compare_toppra",
    "rest_segments",
]

Array = NDArray[np.float64]

#: Default number of TOPP-RA gridpoints over the whole cycle (shared among the segments in
#: proportion to their motor-space path length).
DEFAULT_GRIDPOINTS = 1000
#: Fewest grid intervals a segment gets.
MIN_SEGMENT_INTERVALS = 20
#: Largest accepted ``gridpoints``.
MAX_GRIDPOINTS = 20000
#: Default compute budget per comparison (s).
DEFAULT_COMPUTE_LIMIT = 10.0
#: Dense evaluation instants per grid interval.
DENSE_PER_INTERVAL = 8
#: The viscous-friction fixed point stops when ``sd`` changes less than this (relative) ...
FRICTION_RTOL = 1e-7
#: ... or after this many solves.
FRICTION_MAX_ITERATIONS = 12
#: A sample is at rest when its motor speed norm is below this fraction of the peak.
REST_RTOL = 1e-6
#: Samples closer than this fraction of the mean spacing in ``s`` are dropped from the spline.
KNOT_MIN_SPACING = 0.25
#: The bound's time-optimal duration matches the cycle time to this relative tolerance.
BOUND_DURATION_RTOL = 1e-7
#: ``TOPPRAsd`` duration tolerance, relative to the segment's desired duration.
FIXED_DURATION_RTOL = 1e-8

_FRICTION_NOTE = (
    "Viscous friction b_motor*psi_dot is linear in sd and cannot enter TOPP-RA's "
    "a*sdd + b*sd^2 + c form: it is added to c(s) as b_motor*psi'(s)*sd(s) with sd of the "
    "previous solve, iterated to a fixed point (the first solve without it); every dense "
    "torque includes it in full."
)


class ComputeLimitError(PmcError, TimeoutError):
    """The comparison did not finish within its compute budget."""

    code = "compute_limit_exceeded"

    def __init__(self, limit: float, stage: str):
        super().__init__(
            f"compute_limit: the TOPP-RA comparison exceeded its budget of {limit:g} s "
            f"(while computing {stage}); raise compute_limit or lower gridpoints",
            field="compute_limit",
        )
        self.limit = limit
        self.stage = stage

    def to_detail(self) -> dict[str, object]:
        d = super().to_detail()
        d.update(limit_s=self.limit, stage=self.stage)
        return d


class _Deadline:
    def __init__(self, limit: float):
        self.limit = limit
        self.end = time.perf_counter() + limit

    def check(self, stage: str) -> None:
        if time.perf_counter() > self.end:
            raise ComputeLimitError(self.limit, stage)


# --------------------------------------------------------------------------- path


class PosePath(AbstractGeometricPath):
    """A pose path ``x(s)``, ``s`` in ``[0, 1]``, with toppra's interface.

    Parameters
    ----------
    s : ndarray, shape (M,)
        Strictly increasing knots, ``s[0] = 0``, ``s[-1] = 1``.
    poses : ndarray, shape (M, 4)
        ``[xc, yc, zc, phi]`` (m, rad) at the knots.
    """

    def __init__(self, s: Array, poses: Array):
        self._spline = make_interp_spline(s, poses, k=5)
        self._derivs = [self._spline.derivative(k) for k in (1, 2, 3)]

    def __call__(self, path_positions: Any, order: int = 0) -> Array:
        """Pose (order 0) or its ``order``-th derivative along ``s``, shape (N, 4) or (4,)."""
        s = np.clip(np.asarray(path_positions, dtype=float), 0.0, 1.0)
        f = self._spline if order == 0 else self._derivs[order - 1]
        return np.asarray(f(s))

    @property
    def dof(self) -> int:
        return 4

    @property
    def path_interval(self) -> Array:
        return np.array([0.0, 1.0])


def rest_segments(trajectory: PoseTrajectory) -> list[tuple[int, int]]:
    """Sample-index ranges ``(i0, i1)`` between consecutive rest points (module docstring)."""
    speed = np.linalg.norm(trajectory.joints.psi_dot, axis=1)
    n = speed.shape[0]
    top = float(speed.max())
    rest = speed <= REST_RTOL * top
    cuts = [0]
    i = 1
    while i < n - 1:
        if rest[i]:
            j = i
            while j < n - 1 and rest[j]:
                j += 1
            k = i + int(np.argmin(speed[i:j]))
            if j < n - 1 and k - cuts[-1] >= 2:
                cuts.append(k)
            i = j
        else:
            i += 1
    cuts.append(n - 1)
    return [(a, b) for a, b in zip(cuts[:-1], cuts[1:], strict=True) if b - a >= 2]


def _segment_path(trajectory: PoseTrajectory, i0: int, i1: int) -> tuple[PosePath, float]:
    """Path of one segment and its motor-space length (rad)."""
    t = trajectory.times[i0 : i1 + 1]
    speed = np.linalg.norm(trajectory.joints.psi_dot[i0 : i1 + 1], axis=1)
    arc = np.concatenate(([0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t))))
    length = float(arc[-1])
    s = arc / length
    min_step = KNOT_MIN_SPACING / (len(s) - 1)
    keep = [0]
    for k in range(1, len(s) - 1):
        if s[k] - s[keep[-1]] >= min_step and 1.0 - s[k] >= min_step:
            keep.append(k)
    keep.append(len(s) - 1)
    idx = np.asarray(keep) + i0
    return PosePath(s[keep], trajectory.poses[idx]), length


# --------------------------------------------------------------------------- constraints


class TorqueConstraint(LinearConstraint):
    """Motor torque limits ``|a u + b x + c + c_extra| <= limit`` from precomputed arrays.

    Parameters
    ----------
    a, b, c : ndarray, shape (N+1, 4)
        Path coefficients at the gridpoints (N m per unit ``sdd`` / ``sd^2`` / 1).
    limit : ndarray, shape (4,)
        Torque limit per motor (N m); change it with :meth:`set_limit`.
    interpolation : bool
        toppra's interpolation discretisation (constraints at both ends of each interval)
        instead of collocation (at its start only).
    """

    def __init__(self, a: Array, b: Array, c: Array, limit: Array, *, interpolation: bool):
        super().__init__()
        self.a, self.b, self.c = a, b, c
        self.c_extra = np.zeros_like(c)
        self.dof = 4
        self.identical = True
        self._F = np.vstack((np.eye(4), -np.eye(4)))
        self.set_limit(limit)
        self.set_discretization_type(
            DiscretizationType.Interpolation if interpolation else DiscretizationType.Collocation
        )
        self._format_string = "    Motor torque limits from precomputed coefficients\n"

    def set_limit(self, limit: Array) -> None:
        self.limit = np.asarray(limit, dtype=float)
        self._g = np.concatenate((self.limit, self.limit))

    def compute_constraint_params(self, path: Any, gridpoints: Array) -> tuple[Any, ...]:
        if len(gridpoints) != self.a.shape[0]:
            raise ValueError(
                f"gridpoints: expected {self.a.shape[0]} points, found {len(gridpoints)}"
            )
        c = self.c + self.c_extra
        if self.discretization_type == DiscretizationType.Collocation:
            return self.a, self.b, c, self._F, self._g, None, None
        return canlinear_colloc_to_interpolate(
            self.a, self.b, c, self._F, self._g, None, None, gridpoints, identical=True
        )


class SpeedConstraint(LinearConstraint):
    """Motor speed limits ``|psi'(s)| sd <= omega`` as bounds on ``x = sd^2``.

    Parameters
    ----------
    dpsi_ds : ndarray, shape (N+1, 4)
        Motor angle derivatives along the path at the gridpoints (rad per unit ``s``).
    limit : ndarray, shape (4,)
        Speed limit per motor (rad/s).
    """

    def __init__(self, dpsi_ds: Array, limit: Array):
        super().__init__()
        self.dof = 4
        with np.errstate(divide="ignore"):
            ratio = np.asarray(limit)[None, :] / np.abs(dpsi_ds)
        x_max = np.minimum(np.min(ratio, axis=1) ** 2, 1e16)
        self.xbound = np.column_stack((np.zeros_like(x_max), x_max))
        self._format_string = "    Motor speed limits\n"

    def compute_constraint_params(self, path: Any, gridpoints: Array) -> tuple[Any, ...]:
        return None, None, None, None, None, None, self.xbound


# --------------------------------------------------------------------------- segments


@dataclass
class _Segment:
    """One rest-to-rest segment: path, grid, coefficients and constraints."""

    path: PosePath
    length: float
    grid: Array
    X: Array
    X1: Array
    X2: Array
    dpsi: Array
    torque: TorqueConstraint
    speed: SpeedConstraint

    def friction_from(self, sd: Array | None, b_motor: float) -> None:
        """Set the friction offset ``b psi'(s) sd(s)`` (zero for ``sd=None``)."""
        if sd is None:
            self.torque.c_extra = np.zeros_like(self.torque.c)
        else:
            self.torque.c_extra = b_motor * self.dpsi * sd[:, None]

    def instance(self, fixed: bool) -> Any:
        cls = talgo.TOPPRAsd if fixed else talgo.TOPPRA
        return cls(
            [self.torque, self.speed],
            self.path,
            gridpoints=self.grid,
            solver_wrapper="seidel",
            parametrizer="ParametrizeConstAccel",
        )


@dataclass
class _Solution:
    sd: Array
    u: Array
    duration: float


def _duration(grid: Array, sd: Array) -> float:
    return float(np.sum(2.0 * np.diff(grid) / (sd[1:] + sd[:-1])))


def _solve(seg: _Segment, desired: float | None = None) -> _Solution | str:
    """One TOPP-RA solve, rest to rest; a failure comes back as toppra's return code."""
    try:
        inst = seg.instance(desired is not None)
        if desired is not None:
            inst.set_desired_duration(desired)
            _, sd, _ = inst.compute_parameterization(0.0, 0.0, atol=FIXED_DURATION_RTOL * desired)
        else:
            _, sd, _ = inst.compute_parameterization(0.0, 0.0)
    except (ToppraError, ValueError, ArithmeticError, AssertionError) as exc:
        return f"toppra raised {type(exc).__name__}: {exc}"
    code = inst.problem_data.return_code
    if code != talgo.ParameterizationReturnCode.Ok or sd is None or np.isnan(sd).any():
        return str(code.value)
    sd = np.maximum(np.asarray(sd, dtype=float), 0.0)
    if not (sd[1:-1] > 0).all():
        return "Error: the solution stops inside the segment"
    # the output parametrisation: constant sdd per interval, consistent with sd at both ends
    u = 0.5 * np.diff(sd * sd) / np.diff(seg.grid)
    return _Solution(sd, u, _duration(seg.grid, sd))


def _static_check(segs: list[_Segment], limit: Array) -> str | None:
    """Message when some static load (gravity, wrench) exceeds the torque limit, else None."""
    for k, seg in enumerate(segs):
        over = np.abs(seg.torque.c) - limit[None, :]
        if (over > 0).any():
            i, m = np.unravel_index(int(np.argmax(over)), over.shape)
            return (
                f"torque_limit: the static load on motor {m + 1} is "
                f"{abs(seg.torque.c[i, m]):.6g} N m in segment {k} (s = {seg.grid[i]:.4g}), "
                f"above its limit {limit[m]:.6g} N m: no re-timing can hold the path"
            )
    return None


def _solve_all(
    segs: list[_Segment],
    b_motor: float,
    deadline: _Deadline,
    stage: str,
    desired: Sequence[float] | None = None,
    start: Sequence[Array | None] | None = None,
    fixed_friction: bool = False,
) -> list[_Solution] | str:
    """Every segment, with the friction fixed point; the first failure as a message.

    The friction offset starts from ``start`` (``sd`` per segment, ``None``: without friction)
    and is iterated until ``sd`` changes by less than :data:`FRICTION_RTOL` of its peak
    (at most :data:`FRICTION_MAX_ITERATIONS` solves); ``fixed_friction`` solves once with it.
    """
    out: list[_Solution] = []
    for k, seg in enumerate(segs):
        sd_prev = None if start is None else start[k]
        sol: _Solution | str = "Error: no solve"
        for _ in range(1 if fixed_friction else FRICTION_MAX_ITERATIONS):
            deadline.check(stage)
            seg.friction_from(sd_prev, b_motor)
            sol = _solve(seg, None if desired is None else desired[k])
            if isinstance(sol, str):
                return f"segment {k}: {sol}"
            if sd_prev is not None and float(np.abs(sol.sd - sd_prev).max()) <= (
                FRICTION_RTOL * float(sol.sd.max())
            ):
                break
            sd_prev = sol.sd
        assert not isinstance(sol, str)
        out.append(sol)
    return out


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class MethodResult:
    """One re-timing of the path, measured.

    Attributes
    ----------
    status : str
        ``"ok"``, ``"infeasible"``, ``"duration_unreachable"`` or ``"failed"``.
    duration : float or None
        Duration of the re-timed motion (s).
    peak_torque_dense : ndarray (4,) or None
        Peak |motor torque| per motor on the final trajectory, densely, friction included (N m).
    peak_torque_grid : ndarray (4,) or None
        The same at the TOPP-RA gridpoints only (TOPP-RA entries).
    peak_speed, peak_jerk : ndarray (4,) or None
        Peak |motor speed| (rad/s) and |motor jerk| (rad/s^3) per motor (see module docstring
        for the jerk of a TOPP-RA output).
    compute_ms : float
    value : float or None
        ``min_peak_bound`` only: the bound (N m).
    optimal_duration : float or None
        Time-optimal duration under the limits (s), where it was computed.
    limit_exceedance : float or None
        ``max_m(peak_dense_m / limit_m) - 1``: > 0 when the dense torque exceeds the limit.
    dense_over_grid : float or None
        ``max(peak_dense) / max(peak_grid) - 1``: what the gridpoints miss.
    within_limits : bool or None
        Dense torque and speed within the requested limits.
    extra : dict
        TOPP-RA entries: ``segment_durations``, and per segment its ``grid`` (s) and ``sd``
        (path velocity at the gridpoints); C_t entries: ``critical_points``.
    """

    status: str
    message: str = ""
    duration: float | None = None
    peak_torque_dense: Array | None = None
    peak_torque_grid: Array | None = None
    peak_speed: Array | None = None
    peak_jerk: Array | None = None
    compute_ms: float = 0.0
    value: float | None = None
    optimal_duration: float | None = None
    limit_exceedance: float | None = None
    dense_over_grid: float | None = None
    within_limits: bool | None = None
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class ToppraComparison:
    """Outcome of :func:`compare_toppra`.

    Attributes
    ----------
    methods : dict of str to MethodResult
        ``ct_auto``, ``ct_given`` (when points were given), ``toppra_time_optimal``,
        ``toppra_fixed_duration``, ``min_peak_bound``.
    cycle_time : float
    torque_limit, velocity_limit : ndarray (4,)
    gridpoints : int
        Gridpoints actually used, summed over the segments.
    segments : list of (int, int)
        Sample ranges of the rest-to-rest segments.
    ct_auto_over_bound : float or None
        ``max(ct_auto peak_torque_dense) / min_peak_bound.value``.
    friction : str
        How viscous friction is treated.
    discretization : str
        ``"collocation"`` or ``"interpolation"``.
    compute_ms : float
    """

    methods: dict[str, MethodResult]
    cycle_time: float
    torque_limit: Array
    velocity_limit: Array
    gridpoints: int
    segments: list[tuple[int, int]]
    ct_auto_over_bound: float | None
    friction: str
    discretization: str
    compute_ms: float


def _limits(value: Any, default: float, name: str) -> Array:
    if value is None:
        return np.full(4, float(default))
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(4, float(arr))
    if arr.shape != (4,):
        raise ParameterError(
            f"{name}: expected a number or 4 values, got shape {arr.shape}", field=name
        )
    if not (np.isfinite(arr).all() and (arr > 0).all()):
        raise ParameterError(
            f"{name}: every value must be finite and > 0, got {arr.tolist()}", field=name
        )
    return arr


def _evaluate_toppra(
    segs: list[_Segment],
    sols: list[_Solution],
    P: PMCParameters,
    wrench: Any,
    torque_limit: Array,
    speed_limit: Array,
) -> dict[str, Any]:
    """Dense and grid measures of a TOPP-RA solution (all segments in sequence)."""
    n = DENSE_PER_INTERVAL
    frac = np.arange(n) / n
    dense_tau, grid_tau, speeds, jerks = [], [], [], []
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
        X, X1, X2 = seg.path(s_t), seg.path(s_t, 1), seg.path(s_t, 2)
        v = X1 * sd_t[:, None]
        acc = X2 * (sd_t**2)[:, None] + X1 * u_t[:, None]
        dense_tau.append(inverse_dynamics(X, v, acc, P, wrench, check=False))
        _, pd, pdd, _ = joint_derivatives(X, v, acc, None, P, check=False)
        speeds.append(np.abs(pd).max(axis=0))
        t_abs = np.append(np.cumsum(np.concatenate(([0.0], dt)))[i] + tau_t, dt.sum())
        jerks.append(np.abs(np.diff(pdd, axis=0) / np.diff(t_abs)[:, None]).max(axis=0))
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
    return {
        "duration": float(sum(s.duration for s in sols)),
        "peak_torque_dense": dense,
        "peak_torque_grid": gridp,
        "peak_speed": speed,
        "peak_jerk": np.max(jerks, axis=0),
        "limit_exceedance": float(np.max(dense / torque_limit) - 1.0),
        "dense_over_grid": float(dense.max() / gridp.max() - 1.0),
        "within_limits": bool((dense <= torque_limit).all() and (speed <= speed_limit).all()),
    }


def _ct_entry(
    trajectory: PoseTrajectory,
    points: str | Sequence[CriticalPoint],
    P: PMCParameters,
    T: float,
    torque_limit: Array,
    speed_limit: Array,
    kw: dict[str, Any],
) -> MethodResult:
    t0 = time.perf_counter()
    extra = {} if kw["gain"] is None else {"gain": kw["gain"]}
    if isinstance(points, str) and points == "optimal":
        extra["max_jerk_ratio"] = kw.get("max_jerk_ratio")
    res = schedule(trajectory, points, kw["basis"], P, T, wrench=kw["wrench"], **extra)
    tau = res.torque_scheduled
    if tau is None:  # the acceleration basis computes no torques
        tr = res.trajectory
        tau = inverse_dynamics(
            tr.poses, tr.velocities, tr.accelerations, P, kw["wrench"], check=False
        )
    dense = np.abs(tau).max(axis=0)
    speed = np.abs(res.scheduled.psi_dot).max(axis=0)
    return MethodResult(
        status="ok",
        message=(
            f"optimal C_t ({res.status}: {res.message}), "
            if points == "optimal"
            else f"C_t with {len(res.critical_points)} critical points, "
        )
        + "evaluated at "
        "every sample of the scheduled trajectory",
        duration=float(res.times[-1] - res.times[0]),
        peak_torque_dense=dense,
        peak_speed=speed,
        peak_jerk=np.abs(res.scheduled.psi_dddot).max(axis=0),
        compute_ms=1e3 * (time.perf_counter() - t0),
        limit_exceedance=float(np.max(dense / torque_limit) - 1.0),
        within_limits=bool((dense <= torque_limit).all() and (speed <= speed_limit).all()),
        extra={"critical_points": [list(p) for p in res.critical_points]},
    )


def _toppra_entry(
    segs: list[_Segment],
    sols: list[_Solution] | str,
    P: PMCParameters,
    wrench: Any,
    torque_limit: Array,
    speed_limit: Array,
    t0: float,
    message: str,
    **kw: Any,
) -> MethodResult:
    if isinstance(sols, str):
        return MethodResult(
            status="failed", message=sols, compute_ms=1e3 * (time.perf_counter() - t0), **kw
        )
    ev = _evaluate_toppra(segs, sols, P, wrench, torque_limit, speed_limit)
    ev.update(kw)
    ev["extra"] = {
        **ev.get("extra", {}),
        "segment_durations": [s.duration for s in sols],
        "grid": [seg.grid for seg in segs],
        "sd": [s.sd for s in sols],
    }
    return MethodResult(
        status="ok", message=message, compute_ms=1e3 * (time.perf_counter() - t0), **ev
    )


def compare_toppra(
    trajectory: PoseTrajectory,
    *,
    critical_points: str | Sequence[CriticalPoint] = "auto",
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    cycle_time: float | None = None,
    torque_limit: ArrayLike | float | None = None,
    velocity_limit: ArrayLike | float | None = None,
    gridpoints: int = DEFAULT_GRIDPOINTS,
    compute_limit: float = DEFAULT_COMPUTE_LIMIT,
    discretization: str = "collocation",
    basis: Basis = "torque",
    gain: float | None = None,
    max_jerk_ratio: float | None = None,
) -> ToppraComparison:
    """Re-time one path by C_t and by TOPP-RA and bound the peak torque (module docstring).

    Parameters
    ----------
    trajectory : PoseTrajectory
        The path (its poses) and its original timing; it must start and end at rest.
    critical_points : "auto", "optimal" or sequence of (t_i/T, A_i, B_i/T)
        For ``ct_given``, or ``"optimal"`` for ``ct_optimal`` (:mod:`pmc_core.optimal`, with
        ``max_jerk_ratio``); ``ct_auto`` is always computed.
    params : PMCParameters, optional
        Robot; defaults to the trajectory's.
    wrench : array_like (6,), optional
        Constant external wrench ``[n; f]`` on the peppermill at C (N m, N).
    cycle_time : float, optional
        ``T`` (s); default ``trajectory.duration``.
    torque_limit, velocity_limit : float or array_like (4,), optional
        Motor limits (N m, rad/s); defaults ``params.tau_max``, ``params.omega_max``.
    gridpoints : int
        TOPP-RA gridpoints over the cycle (default :data:`DEFAULT_GRIDPOINTS`), shared among
        the segments in proportion to their motor-space path length.
    compute_limit : float
        Budget (s); exceeding it raises :class:`ComputeLimitError`.
    discretization : {"collocation", "interpolation"}
        toppra's scheme: constraints at the start of each grid interval (collocation, the
        default: a relaxation, so the bound is a lower bound of the grid's) or at both ends
        (interpolation: far smaller dense excess, about the same cost).
    basis, gain : as :func:`pmc_core.scheduling.schedule`, for the C_t entries (``gain=None``:
        schedule's default).

    Returns
    -------
    ToppraComparison

    Raises
    ------
    ParameterError
        On invalid limits, grid, budget or a time-varying wrench.
    ComputeLimitError
        When the budget is spent.
    """
    t_start = time.perf_counter()
    if not isinstance(trajectory, PoseTrajectory):
        raise ParameterError("trajectory: expected a PoseTrajectory", field="trajectory")
    P = trajectory.params if params is None else params
    T = trajectory.duration if cycle_time is None else float(cycle_time)
    if not (np.isfinite(T) and T > 0):
        raise ParameterError(f"cycle_time: must be > 0, got {cycle_time}", field="cycle_time")
    if (
        isinstance(gridpoints, bool)
        or int(gridpoints) != gridpoints
        or not (2 * MIN_SEGMENT_INTERVALS <= gridpoints <= MAX_GRIDPOINTS)
    ):
        raise ParameterError(
            f"gridpoints: expected an integer in [{2 * MIN_SEGMENT_INTERVALS}, "
            f"{MAX_GRIDPOINTS}], got {gridpoints}",
            field="gridpoints",
        )
    if not (np.isfinite(compute_limit) and compute_limit > 0):
        raise ParameterError(
            f"compute_limit: must be > 0 s, got {compute_limit}", field="compute_limit"
        )
    if wrench is not None and np.asarray(wrench, dtype=float).shape != (6,):
        raise ParameterError(
            "wrench: the TOPP-RA comparison takes a constant wrench of shape (6,) (a re-timed "
            f"path has no fixed time to attach a time-varying one to), got shape "
            f"{np.asarray(wrench).shape}",
            field="wrench",
        )
    if discretization not in ("collocation", "interpolation"):
        raise ParameterError(
            f"discretization: expected 'collocation' or 'interpolation', got {discretization!r}",
            field="discretization",
        )
    interpolation = discretization == "interpolation"
    tau_lim = _limits(torque_limit, P.tau_max, "torque_limit")
    w_lim = _limits(velocity_limit, P.omega_max, "velocity_limit")
    deadline = _Deadline(float(compute_limit))

    methods: dict[str, MethodResult] = {}
    ct_kw = {"basis": basis, "gain": gain, "wrench": wrench, "max_jerk_ratio": max_jerk_ratio}
    methods["ct_auto"] = _ct_entry(trajectory, "auto", P, T, tau_lim, w_lim, ct_kw)
    if not isinstance(critical_points, str):
        methods["ct_given"] = _ct_entry(trajectory, critical_points, P, T, tau_lim, w_lim, ct_kw)
    elif critical_points == "optimal":
        methods["ct_optimal"] = _ct_entry(trajectory, "optimal", P, T, tau_lim, w_lim, ct_kw)
    elif critical_points != "auto":
        raise ParameterError(
            f"critical_points: expected 'auto' or a list of (t/T, A, B/T), got {critical_points!r}",
            field="critical_points",
        )
    deadline.check("C_t schedules")

    # ---- segments, paths, coefficients (one vectorised batch per segment)
    ranges = rest_segments(trajectory)
    paths = [_segment_path(trajectory, i0, i1) for i0, i1 in ranges]
    total = sum(length for _, length in paths)
    segs: list[_Segment] = []
    for path, length in paths:
        m = max(MIN_SEGMENT_INTERVALS, int(round((gridpoints - 1) * length / total)))
        grid = np.linspace(0.0, 1.0, m + 1)
        X, X1, X2 = path(grid), path(grid, 1), path(grid, 2)
        a, b, c = path_coefficients(X, X1, X2, P, wrench, check=False)
        dpsi = np.einsum("nij,nj->ni", jacobian(X, P, check=False), X1)
        segs.append(
            _Segment(
                path,
                length,
                grid,
                X,
                X1,
                X2,
                dpsi,
                TorqueConstraint(a, b, c, tau_lim, interpolation=interpolation),
                SpeedConstraint(dpsi, w_lim),
            )
        )
    n_grid = sum(len(s.grid) for s in segs)
    deadline.check("path coefficients")

    # ---- TOPP-RA time-optimal
    t0 = time.perf_counter()
    static = _static_check(segs, tau_lim)
    opt: list[_Solution] | str | None = None
    if static is not None:
        methods["toppra_time_optimal"] = MethodResult(status="infeasible", message=static)
        methods["toppra_fixed_duration"] = MethodResult(status="infeasible", message=static)
    else:
        opt = _solve_all(segs, P.b_motor, deadline, "toppra_time_optimal")
        methods["toppra_time_optimal"] = _toppra_entry(
            segs,
            opt,
            P,
            wrench,
            tau_lim,
            w_lim,
            t0,
            "time-optimal under the torque and speed limits",
            optimal_duration=None if isinstance(opt, str) else float(sum(s.duration for s in opt)),
        )

    # ---- TOPP-RA at the cycle time (TOPPRAsd)
    t0 = time.perf_counter()
    if opt is not None and isinstance(opt, str):
        methods["toppra_fixed_duration"] = MethodResult(
            status="failed", message=f"time-optimal solve failed: {opt}"
        )
    elif opt is not None:
        d_opt = float(sum(s.duration for s in opt))
        if d_opt > T:
            methods["toppra_fixed_duration"] = MethodResult(
                status="duration_unreachable",
                optimal_duration=d_opt,
                message=f"cycle_time {T:.6g} s is shorter than the time-optimal duration "
                f"{d_opt:.6g} s under these limits",
                compute_ms=1e3 * (time.perf_counter() - t0),
            )
        else:
            # share T in proportion to the time-optimal segment durations
            desired = [T * s.duration / d_opt for s in opt]
            start = [s.sd * (s.duration / d) for s, d in zip(opt, desired, strict=True)]
            fixed = _solve_all(
                segs, P.b_motor, deadline, "toppra_fixed_duration", desired=desired, start=start
            )
            methods["toppra_fixed_duration"] = _toppra_entry(
                segs,
                fixed,
                P,
                wrench,
                tau_lim,
                w_lim,
                t0,
                "TOPPRAsd at the cycle time, shared among segments in proportion to their "
                "time-optimal durations",
                optimal_duration=d_opt,
            )

    # ---- the bound
    t0 = time.perf_counter()
    methods["min_peak_bound"] = _bound(segs, P, wrench, T, w_lim, deadline, t0)
    for seg in segs:
        seg.torque.set_limit(tau_lim)

    bound = methods["min_peak_bound"]
    ct_peak = methods["ct_auto"].peak_torque_dense
    ratio = (
        float(ct_peak.max()) / bound.value
        if bound.status == "ok" and bound.value and ct_peak is not None
        else None
    )
    return ToppraComparison(
        methods=methods,
        cycle_time=T,
        torque_limit=tau_lim,
        velocity_limit=w_lim,
        gridpoints=n_grid,
        segments=ranges,
        ct_auto_over_bound=ratio,
        friction=_FRICTION_NOTE,
        discretization=discretization,
        compute_ms=1e3 * (time.perf_counter() - t_start),
    )


def _bound(
    segs: list[_Segment],
    P: PMCParameters,
    wrench: Any,
    T: float,
    w_lim: Array,
    deadline: _Deadline,
    t0: float,
) -> MethodResult:
    """Smallest common torque limit whose time-optimal duration (segments summed) is ``T``.

    Root of ``log(D(limit) / T)`` by Brent's method (bisection-safeguarded), ``D`` the sum of
    the segments' TOPP-RA time-optimal durations, monotone in the limit. The friction offset
    is frozen during one root search and updated from its solution until the bound moves
    less than :data:`FRICTION_RTOL` (the outer fixed point).
    """
    static = max(float(np.abs(s.torque.c).max()) for s in segs)
    start: list[Array | None] = [None] * len(segs)
    last: list[list[_Solution]] = []

    def duration(limit: float) -> float:
        for s in segs:
            s.torque.set_limit(np.full(4, limit))
        sols = _solve_all(
            segs, P.b_motor, deadline, "min_peak_bound", start=start, fixed_friction=True
        )
        if isinstance(sols, str):
            return np.inf
        last[:] = [sols]
        return float(sum(s.duration for s in sols))

    def f(limit: float) -> float:
        return float(np.log(min(duration(limit), 1e300) / T))

    d_min = duration(1e6 * max(static, 1.0))  # the speed limits alone
    if d_min > T:
        return MethodResult(
            status="duration_unreachable",
            optimal_duration=d_min,
            message=f"cycle_time {T:.6g} s is shorter than {d_min:.6g} s, the fastest "
            "re-timing under the speed limits with unlimited torque",
            compute_ms=1e3 * (time.perf_counter() - t0),
        )
    floor = static * (1.0 + 1e-9) + 1e-12
    lo, hi = floor, 2.0 * static + 1.0
    while f(hi) > 0:
        lo, hi = hi, 2.0 * hi
    value = prev = np.nan
    sols: list[_Solution] = []
    for _ in range(FRICTION_MAX_ITERATIONS):
        try:
            value = brentq(f, lo, hi, xtol=1e-12, rtol=BOUND_DURATION_RTOL)
        except ValueError as exc:  # lost bracket (solver noise at a feasibility edge)
            return MethodResult(
                status="failed",
                compute_ms=1e3 * (time.perf_counter() - t0),
                message=f"bound search lost its bracket [{lo:.6g}, {hi:.6g}] N m: {exc}",
            )
        duration(value)
        sols = last[0]
        if abs(value - prev) <= FRICTION_RTOL * value:
            break
        prev = value
        start[:] = [s.sd for s in sols]
        step = 4.0 * max(abs(value - lo), abs(hi - value)) if np.isnan(prev) else 0.0
        width = max(1e-6 * value, 4.0 * abs(value - prev), min(step, 0.02 * value))
        lo, hi = max(floor, value - width), value + width
        while f(lo) <= 0 and lo > floor:
            lo = max(floor, value - 4.0 * (value - lo))
        while f(hi) > 0:
            hi = value + 4.0 * (hi - value)
    lim = np.full(4, value)
    return _toppra_entry(
        segs,
        sols,
        P,
        wrench,
        lim,
        w_lim,
        t0,
        "smallest common torque limit whose TOPP-RA time-optimal duration is the cycle time "
        "(speed limits kept)",
        value=float(value),
        optimal_duration=float(T),
    )
