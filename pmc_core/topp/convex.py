"""The lowest peak torque at a cycle time as one convex program (Verscheure et al., 2009).

With ``x = sd^2`` and ``u = sdd`` on the gridpoints, the motor torques along a path are affine
in ``(u, x)`` (``tau = a u + b x + c``, :func:`pmc_core.dynamics.path_coefficients`), and
``x_{k+1} - x_k = 2 u_k ds_k`` (constant ``sdd`` per interval, TOPP-RA's output form)
eliminates ``u``. With ``y_k <= sqrt(x_k)`` the duration ``sum_k 2 ds_k / (y_k + y_{k+1})`` is
bounded by ``T`` through two families of second-order cones:

* ``y_k^2 <= x_k``: ``||(2 sqrt(r) y_k, x_k - r)|| <= x_k + r`` (``r > 0`` only scales it);
* ``d_k (y_k + y_{k+1}) >= 2 ds_k``: ``||(2 sqrt(2 ds_k), d_k - e_k)|| <= d_k + e_k`` with
  ``e_k = y_k + y_{k+1}``, ``d_k = S_k - S_{k-1}`` and ``S`` the cumulative time over all
  segments (one bound ``S_end <= T`` instead of a dense sum keeps the KKT system banded).

The program minimises ``t`` subject to ``|tau_ik| <= t`` at the constraint points of toppra's
scheme (collocation: at ``s_k`` with ``(u_k, x_k)``; interpolation: also at ``s_{k+1}`` with
``(u_k, x_{k+1})``), ``x_k <= x_max,k`` (the speed limits) and ``x = 0`` at both ends of every
segment (rest to rest). Clarabel (an interior-point conic solver) solves it.

*Which optimum.* Many profiles share the lowest peak, and an interior-point method returns the
centre of that set. A term ``- eps sum_k w_k y_k`` (weights ``ds``) picks the fastest of them,
the pointwise-largest ``x`` at limit ``t``: TOPP-RA's time-optimal profile at the bound, whose
duration is ``T``. ``t`` stays exact: lowering it is infeasible, and raising it by ``dt`` gains
only about ``eps y / (2 t) dt`` (:data:`SPEED_WEIGHT`).

*Viscous friction* ``b_motor psi'(s) sd`` enters the torque rows exactly as
``b_motor psi'(s_k) y_k`` (``friction="exact"``). This is the true problem where the cone
``y_k <= sqrt(x_k)`` is active at the optimum, which the speed term above favours; the solve
checks it (:data:`RELAXATION_RTOL`) and otherwise falls back to ``friction="fixed_point"``:
the friction is frozen at the previous solve's ``sd`` (the first without it) and the program
re-solved until the bound moves less than :data:`~pmc_core.topp.solve.FRICTION_RTOL`, as in
the TOPP-RA solves.

References
----------
D. Verscheure, B. Demeulenaere, J. Swevers, J. De Schutter, M. Diehl, "Time-optimal path
tracking for robots: a convex optimization approach", IEEE TAC 54(10), 2009.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import clarabel
import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from .solve import FRICTION_MAX_ITERATIONS, FRICTION_RTOL, Deadline, Segment, Solution

Array = NDArray[np.float64]
#: Row / column indices of the sparse constraint matrix.
Index = NDArray[np.intp]

__all__ = [
    "CONVEX_TOL",
    "RELAXATION_RTOL",
    "SPEED_WEIGHT",
    "X_MAX_FREE",
    "ConvexBound",
    "fastest_duration",
    "solve_convex_bound",
]


#: ``eps`` of the speed term, relative to ``t_ref / y_ref`` (module docstring).
SPEED_WEIGHT = 1e-4
#: A speed bound ``x_max`` at or above this is no constraint (``SpeedConstraint`` caps at 1e16).
X_MAX_FREE = 1e15
#: Clarabel's duality-gap and feasibility tolerances (absolute and relative).
CONVEX_TOL = 1e-9
#: The exact friction form holds when ``sqrt(x_k) - y_k`` stays below this fraction of max ``y``.
RELAXATION_RTOL = 1e-6

Friction = Literal["exact", "fixed_point"]


@dataclass(frozen=True)
class ConvexBound:
    """The solved program: the bound (N m), ``sd`` per segment, the solves and friction form."""

    value: float
    solutions: list[Solution]
    solves: int
    friction: Friction


def fastest_duration(segs: list[Segment]) -> float:
    """Duration with unlimited torque: ``x = x_max`` inside every segment, rest at its ends."""
    total = 0.0
    for seg in segs:
        sd = np.sqrt(seg.speed.xbound[:, 1])
        sd[0] = sd[-1] = 0.0
        total += float(np.sum(2.0 * np.diff(seg.grid) / (sd[1:] + sd[:-1])))
    return total


@dataclass
class _Coo:
    """Sparse rows collected as coordinates, and their right-hand sides."""

    rows: list[Index] = field(default_factory=list)
    cols: list[Index] = field(default_factory=list)
    vals: list[Array] = field(default_factory=list)
    b: list[Array] = field(default_factory=list)
    n: int = 0

    def add(self, row: Index, col: Index, val: Array | float) -> None:
        """Entries at (``row`` + the first new row, ``col``); ``col < 0`` marks a fixed zero."""
        row, col = np.broadcast_arrays(np.asarray(row), np.asarray(col))
        keep = col >= 0
        self.rows.append((self.n + row)[keep])
        self.cols.append(col[keep])
        self.vals.append(np.broadcast_to(np.asarray(val, dtype=float), keep.shape)[keep])

    def close(self, b: Array) -> None:
        """End a block of ``len(b)`` rows with right-hand side ``b``."""
        self.b.append(np.asarray(b, dtype=float).ravel())
        self.n += self.b[-1].size


class _Program:
    """``min q'z s.t. A z + s = b, s in K``: columns per segment ``x`` and ``y`` at the
    interior gridpoints and ``S`` per interval, then ``t``; the torque constants (``c`` and a
    frozen friction) enter ``b`` only (:meth:`rhs`)."""

    def __init__(self, segs: list[Segment], T: float, interpolation: bool, b_motor: float):
        self.n = [len(s.grid) - 1 for s in segs]
        starts = np.concatenate(([0], np.cumsum([3 * n - 2 for n in self.n])))
        self.x0 = [int(c) for c in starts[:-1]]
        self.t_col = int(starts[-1])
        y_ref = len(segs) / T  # s runs over [0, 1] in about T / len(segs)
        coo = _Coo()
        self.c_index = [self._torque(coo, s, j, interpolation, b_motor) for j, s in enumerate(segs)]
        self.n_torque = coo.n
        for j, seg in enumerate(segs):  # speed: x_k <= x_max,k
            xmax = seg.speed.xbound[1:-1, 1]
            k = np.flatnonzero(xmax < X_MAX_FREE)
            coo.add(np.arange(k.size), self.x0[j] + k, 1.0)
            coo.close(xmax[k])
        coo.add(np.zeros(1, int), np.array([self.t_col - 1]), 1.0)  # S_end <= T
        coo.close(np.array([T]))
        self.n_nonneg = coo.n
        for j in range(len(segs)):  # y^2 <= x: (x + r, x - r, 2 sqrt(r) y), r = y_ref^2
            m = self.n[j] - 1
            base, x, y = 3 * np.arange(m), self.x0[j] + np.arange(m), self.x0[j] + m + np.arange(m)
            coo.add(np.concatenate((base, base + 1, base + 2)), np.concatenate((x, x, y)),
                    np.repeat([-1.0, -1.0, -2.0 * y_ref], m))  # fmt: skip
            coo.close(np.tile([y_ref**2, -(y_ref**2), 0.0], m))
        for j, seg in enumerate(segs):  # d (y_k + y_k+1) >= 2 ds: (d + e, d - e, 2 sqrt(2 ds))
            self._duration(coo, seg, j)
        self.n_soc = (coo.n - self.n_nonneg) // 3
        rows, cols = np.concatenate(coo.rows), np.concatenate(coo.cols)
        self.A = sp.csc_matrix((np.concatenate(coo.vals), (rows, cols)), (coo.n, self.t_col + 1))
        self.b_rest = np.concatenate(coo.b[len(segs) :])
        t_ref = max(float(np.abs(s.torque.c).max() + np.abs(s.torque.b).max() * y_ref**2)
                    for s in segs)  # fmt: skip
        self.q = np.zeros(self.t_col + 1)
        self.q[self.t_col] = 1.0
        for j, seg in enumerate(segs):
            w = 0.5 * (seg.grid[2:] - seg.grid[:-2])
            y0 = self.x0[j] + self.n[j] - 1
            self.q[y0 : y0 + w.size] = -SPEED_WEIGHT * t_ref / y_ref * w / len(segs)

    def _torque(
        self, coo: _Coo, seg: Segment, j: int, interpolation: bool, b_motor: float
    ) -> Index:
        """Rows ``sign tau_ik - t <= -sign c_ik`` of segment ``j``; the gridpoint of each."""
        n, x0 = self.n[j], self.x0[j]
        a, b, half = seg.torque.a, seg.torque.b, 0.5 / np.diff(seg.grid)[:, None]
        k = np.arange(n)
        # (coefficient (m, 4), gridpoint index, first column of that variable)
        terms = [(b[:-1] - a[:-1] * half, k, x0), (a[:-1] * half, k + 1, x0)]
        at = k
        if interpolation:  # also at s_{k+1}, with (u_k, x_{k+1})
            more = [(-a[1:] * half, k, x0), (b[1:] + a[1:] * half, k + 1, x0)]
            terms = [
                (np.concatenate((c0, c1)), np.concatenate((i0, i1)), x0)
                for (c0, i0, _), (c1, i1, _) in zip(terms, more, strict=True)
            ]
            at = np.concatenate((k, k + 1))
        if b_motor:  # friction b psi' y at the row's own gridpoint
            terms.append((b_motor * seg.dpsi[at], at, x0 + n - 1))
        m = at.size
        for half_row, sign in ((0, 1.0), (4 * m, -1.0)):
            row = half_row + np.arange(4 * m).reshape(m, 4)
            for coef, idx, first in terms:
                col = np.where((idx >= 1) & (idx <= n - 1), first + idx - 1, -1)
                coo.add(row, col[:, None], sign * coef)
            coo.add(row, np.array(self.t_col), -1.0)
        coo.close(np.zeros(8 * m))  # the constants go in through rhs()
        return at

    def _duration(self, coo: _Coo, seg: Segment, j: int) -> None:
        n, x0 = self.n[j], self.x0[j]
        k = np.arange(n)
        base = 3 * k
        S = x0 + 2 * (n - 1) + k
        before = np.concatenate(([x0 - 1 if j > 0 else -1], S[:-1]))  # S at the interval start
        for r, sy in ((base, -1.0), (base + 1, 1.0)):
            coo.add(r, S, -1.0)
            coo.add(r, before, 1.0)
            coo.add(r, np.where(k >= 1, x0 + n - 2 + k, -1), sy)  # y_k
            coo.add(r, np.where(k <= n - 2, x0 + n - 1 + k, -1), sy)  # y_{k+1}
        coo.close(
            np.column_stack((np.zeros(n), np.zeros(n), 2.0 * np.sqrt(2.0 * np.diff(seg.grid))))
        )

    def rhs(self, c_total: list[Array]) -> Array:
        """``b`` for the torque constants ``c`` (+ a frozen friction) of each segment."""
        parts = [
            np.concatenate((-c[at], c[at])).ravel()
            for c, at in zip(c_total, self.c_index, strict=True)
        ]
        return np.concatenate(parts + [self.b_rest])

    def profiles(self, z: Array) -> tuple[list[Array], float]:
        """``sd = sqrt(x)`` at every gridpoint of each segment from a solution ``z``, and the
        largest gap ``sqrt(x) - y`` relative to max ``y``."""
        out, gap = [], 0.0
        for n, x0 in zip(self.n, self.x0, strict=True):
            sd = np.zeros(n + 1)
            sd[1:-1] = np.sqrt(np.maximum(z[x0 : x0 + n - 1], 0.0))
            y = z[x0 + n - 1 : x0 + 2 * (n - 1)]
            gap = max(gap, float(np.max(sd[1:-1] - y) / max(float(np.max(y)), 1e-300)))
            out.append(sd)
        return out, gap


def _settings() -> clarabel.DefaultSettings:
    """Clarabel's settings for the program: tight tolerances, and two of its safeguards off
    that this program does not need and that cost a third of the solve at 1000 gridpoints
    (bench/bench_perf.py):

    * equilibration (Ruiz scaling of ``A``): the rows are scaled by construction (``r`` of
      the speed cones, ``t`` and ``y`` in their reference units, module docstring);
    * iterative refinement of every KKT solve: the regularised LDL factor alone gives the
      bound to 1e-6 of the bisection at 200-4000 gridpoints, far inside the 0.2 % asked,
      and the profile to the tests' tolerances.
    """
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.tol_gap_abs = s.tol_gap_rel = s.tol_feas = CONVEX_TOL
    s.equilibrate_enable = False
    s.iterative_refinement_enable = False
    s.presolve_enable = False
    return s


def _solutions(segs: list[Segment], sds: list[Array]) -> list[Solution]:
    out = []
    for seg, sd in zip(segs, sds, strict=True):
        ds = np.diff(seg.grid)
        out.append(
            Solution(sd, 0.5 * np.diff(sd * sd) / ds, float(np.sum(2 * ds / (sd[1:] + sd[:-1]))))
        )
    return out


def solve_convex_bound(
    segs: list[Segment],
    b_motor: float,
    T: float,
    deadline: Deadline,
    *,
    interpolation: bool,
    friction: Friction = "exact",
) -> ConvexBound | str:
    """The lowest common peak torque of ``segs`` in total duration ``T`` (module docstring).

    Parameters
    ----------
    segs : list of Segment
        Rest-to-rest segments with their coefficients and speed limits; ``T`` is shared.
    b_motor : float
        Viscous friction (N m s/rad).
    T : float
        Cycle time (s), at least :func:`fastest_duration`.
    deadline : Deadline
        Checked before every solve.
    interpolation : bool
        toppra's interpolation scheme for the torque rows instead of collocation.
    friction : {"exact", "fixed_point"}
        Friction in the torque rows (falls back to the fixed point where the relaxation is
        not exact, :data:`RELAXATION_RTOL`), or frozen and iterated.

    Returns
    -------
    ConvexBound, or Clarabel's status as a message when it did not solve the program.
    """
    exact = friction == "exact"
    prog = _Program(segs, T, interpolation, b_motor if exact else 0.0)
    nz = prog.A.shape[1]
    cones = [clarabel.NonnegativeConeT(prog.n_nonneg)] + [clarabel.SecondOrderConeT(3)] * prog.n_soc
    solver, value, prev = None, np.nan, np.nan
    sds: list[Array] | None = None
    for solves in range(1, FRICTION_MAX_ITERATIONS + 1):
        deadline.check("min_peak_bound")
        frozen = [
            s.torque.c if exact or sds is None else s.torque.c + b_motor * s.dpsi * sd[:, None]
            for s, sd in zip(segs, sds or [np.zeros(0)] * len(segs), strict=True)
        ]
        b = prog.rhs(frozen)
        if solver is None:
            solver = clarabel.DefaultSolver(sp.csc_matrix((nz, nz)), prog.q, prog.A, b, cones,
                                            _settings())  # fmt: skip
        else:
            solver.update(b=b)
        # each interior-point iteration asks the deadline (a solve at 4000 gridpoints takes
        # ~0.3 s): a spent budget stops it there, then raises below
        solver.set_termination_callback(lambda _info: deadline.remaining() < 0.0)
        sol = solver.solve()
        deadline.check("min_peak_bound")
        if str(sol.status) not in ("Solved", "AlmostSolved"):
            return f"Clarabel: {sol.status} after {sol.iterations} iterations"
        z = np.asarray(sol.x)
        value = float(z[prog.t_col])
        sds, gap = prog.profiles(z)
        if exact:
            if gap <= RELAXATION_RTOL:
                return ConvexBound(value, _solutions(segs, sds), solves, "exact")
            fixed = solve_convex_bound(segs, b_motor, T, deadline, interpolation=interpolation,
                                       friction="fixed_point")  # fmt: skip
            if isinstance(fixed, str):
                return fixed
            return ConvexBound(fixed.value, fixed.solutions, solves + fixed.solves, "fixed_point")
        if abs(value - prev) <= FRICTION_RTOL * value:
            break
        prev = value
    assert sds is not None
    return ConvexBound(value, _solutions(segs, sds), solves, "fixed_point")
