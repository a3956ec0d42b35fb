"""The minimax NLP of the optimal C_t and its active-set IPOPT solve.

A :class:`Problem` is one form of C_t (its variables, the time map's derivatives as casadi
expressions of them, its own constraints); a :class:`Model` adds the signal to minimise
(torque or acceleration coefficients), its scale, the jerk cap and the floor of ``s1``.
:func:`solve_active` minimises the peak over the samples by IPOPT on a growing set of
rows (:func:`active_rows`), stopping on an iteration budget, never on the clock.
:mod:`pmc_core.scheduling.optimal` builds the problems and turns a solution into a
schedule.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from .nlp import casadi_sparse, motor_jerk_expr, motor_torque_expr

Array = NDArray[np.float64]
Masks = tuple[NDArray[np.bool_], NDArray[np.bool_]]

__all__ = [
    "ACTIVE_FRACTION",
    "ACTIVE_PAD",
    "ACTIVE_ROUNDS",
    "ACTIVE_STRIDE",
    "Masks",
    "Model",
    "Problem",
    "active_rows",
    "padded",
    "solve_active",
    "solve_rows",
]

#: Active set of the solve (:func:`solve_active`): the first solve has the rows of every
#: this-many-th sample, ...
ACTIVE_STRIDE = 5
#: ... then a sample's torque (jerk) rows enter when the solution's peak over its motors
#: reaches this fraction of the model's peak (of the jerk cap), ...
ACTIVE_FRACTION = 0.99995
#: ... with this many neighbours each side; at most this many solves in all.
ACTIVE_PAD = 2
ACTIVE_ROUNDS = 4


@dataclass(frozen=True)
class Problem:
    """The decision variables of one form of C, the time map's derivatives ``s`` as casadi
    expressions of them, the form's own constraints, bounds and warm start."""

    form: str
    x: Any
    lin: Any  # the scheduled steps are linear in it: s_n = maps[n] @ lin
    maps: list[sparse.csr_matrix]
    g: list[Any]
    lbg: list[float]
    ubg: list[float]
    x0: Array
    lbx: Array
    ubx: Array
    design: Array | None = None  # the spline's design matrix (N-1, knots)
    breaks: Array | None = None  # the spline's breakpoints, in t/T


@dataclass(frozen=True)
class Model:
    """The minimax of one problem: its torque (or acceleration) coefficients, scale, jerk
    cap and the floor of the time map's derivative ``s1``."""

    problem: Problem
    abcf: tuple[Array, ...]
    ref: float
    J: Any
    jerk0: float
    cap: float | None
    s1_min: float
    full: Any = None  # the casadi Function behind evaluate(), built on first use

    def s(self, rows: NDArray[np.intp] | None) -> list[Any]:
        """``[s1, s2, s3]`` at ``rows`` (every sample for ``None``) as casadi expressions."""
        sel = slice(None) if rows is None else rows
        return [ca.mtimes(casadi_sparse(M[sel]), self.problem.lin) for M in self.problem.maps]

    def rows_g(
        self, rows: NDArray[np.intp] | None, jerk: bool = True
    ) -> tuple[Any, Any | None, Any]:
        """``(y, jerk or None, s1)`` at ``rows``: the scaled signal (n, 4), the jerk ratio
        (n, 4; only with a cap and ``jerk``) and ``s1`` (n,)."""
        s1, s2, s3 = self.s(rows)
        y = motor_torque_expr(self.abcf, s1, s2, self.ref, rows)
        jexpr = None
        if self.cap is not None and jerk:
            jexpr = motor_jerk_expr(self.J, self.jerk0, s1, s2, s3, rows)
        return y, jexpr, s1

    def evaluate(self, x: Array) -> tuple[Array, Array | None, Array]:
        """``(y, jerk or None, s1)`` of :meth:`rows_g` at every sample, as numbers at ``x``."""
        if self.full is None:
            y, jerk, s1 = self.rows_g(None)
            outs = [y, s1] + ([] if jerk is None else [jerk])
            object.__setattr__(self, "full", ca.Function("full", [self.problem.x], outs))
        out = [np.asarray(v) for v in self.full(x)]
        return out[0], (out[2] if len(out) > 2 else None), out[1].ravel()


def active_rows(model: Model, x: Array, z: float) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """The rows the solution ``x`` (peak ``sqrt(z)``) brings within :data:`ACTIVE_FRACTION`
    of the model's limits, with :data:`ACTIVE_PAD` neighbouring samples each side:
    ``(torque rows, jerk rows)`` as masks (N, 4) over the samples and motors (the ``s1``
    floor, one row per sample, goes with a sample's torque rows; a sample near it gets all
    four)."""
    y, jerk, s1 = model.evaluate(x)
    hit_y = np.abs(y) >= ACTIVE_FRACTION * np.sqrt(max(z, 0.0))
    hit_y |= (s1 <= 2.0 * model.s1_min)[:, None]
    hit_j = np.zeros_like(hit_y)
    if jerk is not None:
        assert model.cap is not None
        hit_j = np.abs(jerk) >= ACTIVE_FRACTION * model.cap
    return padded(hit_y), padded(hit_j)


def padded(hit: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """``hit`` (N, 4) widened by :data:`ACTIVE_PAD` samples each side, per motor."""
    out = hit.copy()
    for k in range(1, ACTIVE_PAD + 1):
        out[k:] |= hit[:-k]
        out[:-k] |= hit[k:]
    return out


def solve_active(
    model: Model,
    x0: Array,
    max_iterations: int,
    tol: float = 1e-8,
    masks: Masks | None = None,
    rounds: int = 0,
) -> tuple[Array, str, int, Masks]:
    """IPOPT on ``min Z`` s.t. ``y^2 <= Z``, the jerk cap and ``s1 >= s1_min`` at every
    sample: ``(x, status, iterations, rows)``, ``x`` ending with ``Z``; stops on
    ``max_iterations`` (summed over the rounds), never on the clock; ``tol`` IPOPT's.

    Active set: IPOPT's cost per iteration grows with the rows (its KKT system), and the
    smooth C_t families cannot put a peak between samples that are close enough. The first
    solve takes the rows of every :data:`ACTIVE_STRIDE`-th sample; then, for at most
    :data:`ACTIVE_ROUNDS` rounds, the rows (per sample and motor) the solution violates or
    nearly reaches (:func:`active_rows`) are added and the problem re-solved from that
    solution. Which rows enter depends only on the iterates: the result is deterministic.
    ``masks`` (torque rows, jerk rows) replace the first solve's rows, ``rounds`` (> 0) the
    number of solves; the rows of the last solve and those its solution reaches come back.
    """
    n = model.problem.maps[0].shape[0]
    if masks is None:
        mask_y = np.zeros((n, 4), dtype=bool)
        mask_y[np.r_[np.arange(0, n, ACTIVE_STRIDE), n - 1]] = True
        mask_j = mask_y.copy() if model.cap is not None else np.zeros_like(mask_y)
    else:
        mask_y, mask_j = masks
    x, used, ret = x0, 0, "unknown"
    xs = np.r_[x0, np.nan]
    for _ in range(rounds or ACTIVE_ROUNDS):
        xs, ret, it = solve_rows(model, x, max_iterations - used, mask_y, mask_j, tol)
        used += it
        x = xs[:-1]
        hit_y, hit_j = active_rows(model, x, float(xs[-1]))
        done = not ((hit_y & ~mask_y).any() or (hit_j & ~mask_j).any())
        mask_y, mask_j = mask_y | hit_y, mask_j | hit_j
        if done or used >= max_iterations:
            break
    return xs, ret, used, (mask_y, mask_j)


def solve_rows(
    model: Model,
    x0: Array,
    max_iterations: int,
    mask_y: NDArray[np.bool_],
    mask_j: NDArray[np.bool_],
    tol: float,
) -> tuple[Array, str, int]:
    """One IPOPT solve with the torque rows ``mask_y`` (N, 4), the ``s1`` rows of the samples
    they touch and the jerk rows ``mask_j`` (:func:`solve_active`)."""
    problem = model.problem
    rows_y = np.flatnonzero(mask_y.any(axis=1))
    y, _, s1 = model.rows_g(rows_y, jerk=False)
    pick = np.flatnonzero(mask_y[rows_y].T.ravel())  # ca.vec stacks the motors' columns
    yv = ca.vec(y)[pick.tolist()]
    Z = ca.MX.sym("Z")
    g = [yv**2 - Z, s1]
    lbg: list[Any] = [np.full(pick.size, -np.inf), np.full(rows_y.size, model.s1_min)]
    ubg: list[Any] = [np.zeros(pick.size), np.full(rows_y.size, np.inf)]
    rows_j = np.flatnonzero(mask_j.any(axis=1))
    if model.cap is not None and rows_j.size:
        _, jerk, _ = model.rows_g(rows_j)
        assert jerk is not None
        pj = np.flatnonzero(mask_j[rows_j].T.ravel())
        g.append(ca.vec(jerk)[pj.tolist()] ** 2)
        lbg.append(np.full(pj.size, -np.inf))
        ubg.append(np.full(pj.size, model.cap**2))
    g += problem.g
    lbg.append(np.array(problem.lbg))
    ubg.append(np.array(problem.ubg))
    nlp = {"x": ca.vertcat(problem.x, Z), "f": Z, "g": ca.vertcat(*g)}
    opts = {
        "print_time": False,
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "ipopt.tol": tol,
        "ipopt.acceptable_tol": 100.0 * tol,
        "ipopt.max_iter": max_iterations,
        # fewer iterations than the monotone default on the Adept cycle (26 vs 33 free,
        # 26 vs 42 at jerk ratio 2), the same optimum
        "ipopt.mu_strategy": "adaptive",
        # the bounds of C_t (simple bounds of the spline form) hold exactly, not to 1e-8
        "ipopt.bound_relax_factor": 0.0,
    }
    solver = ca.nlpsol("optimal_ct", "ipopt", nlp, opts)  # type: ignore[arg-type]
    # a feasible start for Z: the start's own peak (the cap may make it infeasible)
    fz = ca.Function("fz", [problem.x], [ca.mmax(yv**2)])
    z0 = float(fz(x0)) * 1.01
    sol = solver(
        x0=np.r_[x0, z0],
        lbx=np.r_[problem.lbx, 0.0],
        ubx=np.r_[problem.ubx, np.inf],
        lbg=np.concatenate(lbg),
        ubg=np.concatenate(ubg),
    )
    stats = solver.stats()
    ret = str(stats.get("return_status", "unknown"))
    return np.asarray(sol["x"]).ravel(), ret, int(stats.get("iter_count", -1))
