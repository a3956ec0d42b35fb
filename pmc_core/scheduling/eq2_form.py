"""The optimal C_t's eq. 2 form: the paper's bumps as the NLP's variables, solved by IPOPT.

``bumps`` critical points ``(t_i/T, A_i, B_i/T)``, normalised on the grid as
:func:`~pmc_core.scheduling.scale_steps` does; IPOPT through casadi on an active set of the
rows (:func:`~pmc_core.scheduling.minimax.solve_active`); start: the automatic points.
:func:`pmc_core.scheduling.optimal.optimal_schedule` loads this module for ``form="eq2"``
only, and with it casadi.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from .ct import CriticalPoint
from .minimax import Model, Problem, solve_active
from .splines import Solved
from .timemap import TimeMap

Array = NDArray[np.float64]

__all__ = ["EQ2_BOUNDS", "eq2_problem", "eq2_start", "solve_eq2"]

#: Bounds of the eq. 2 parameters in the optimiser: t/T, A, B/T. The lower bound of A is
#: divided by the number of bumps, so ``1 + sum A_i exp(..) >= 0.05``: C_t > 0 without a
#: constraint per sample (those are added only for explicit ``ct_bounds``).
EQ2_BOUNDS = ((0.0, 1.0), (-0.95, 20.0), (0.01, 2.0))


def eq2_start(points: list[tuple[float, float, float]], bumps: int | None) -> Array:
    """Warm start of the eq. 2 form: the automatic points (largest A first), padded with flat
    bumps spread over the cycle when more are asked for."""
    n = (len(points) or 4) if bumps is None else bumps
    pts = sorted(points, key=lambda p: -p[1])[:n]
    m = n - len(pts)
    pts += [((k + 0.5) / m, 0.0, 0.1) for k in range(m)]
    return np.array(sorted(pts), dtype=float).ravel()


def solve_eq2(
    t: Array,
    T: float,
    auto_points: list[CriticalPoint],
    bumps: int | None,
    lo: float,
    hi: float,
    ct_bounds: tuple[float | None, float | None],
    abcf: tuple[Array, ...],
    ref: float,
    J: Any,
    jerk0: float,
    cap: float | None,
    s1_min: float,
    max_iterations: int,
) -> Solved:
    """The eq. 2 form by IPOPT on an active set of the rows, from the automatic points."""
    problem = eq2_problem(t, T, auto_points, bumps, lo, hi, ct_bounds, TimeMap(t))
    model = Model(problem, abcf, ref, J, jerk0, cap, s1_min)
    xs, ret, iterations, _ = solve_active(model, problem.x0, max_iterations)
    model_peak = float(np.sqrt(max(xs[-1], 0.0))) * ref
    pts = xs[:-1].reshape(-1, 3)
    points = [(float(p[0]), float(p[1]), float(p[2])) for p in pts]
    tr = (t[:-1] - t[0]) / T
    bumps_sum = np.zeros_like(tr)  # summed in the order sum() did, bit for bit
    for ti, A, Bi in points:
        bumps_sum += A * np.exp(-3.0 * ((tr - ti) / Bi) ** 2)
    raw_np = 1.0 + bumps_sum
    factor = raw_np * (T / float(raw_np @ np.diff(t)))
    fields = {"critical_points": [list(p) for p in points]}
    return factor, points, ret, iterations, model_peak, "ipopt", fields


def eq2_problem(
    t: Array,
    T: float,
    auto_points: list[CriticalPoint],
    bumps: int | None,
    lo: float,
    hi: float,
    ct_bounds: tuple[float | None, float | None],
    tmap: TimeMap,
) -> Problem:
    """Eq. 2 with ``bumps`` critical points, normalised on the grid, warm-started by the
    automatic points; C_t bounds per sample only when ``ct_bounds`` are explicit."""
    n = t.shape[0]
    dt = np.diff(t)
    p0 = eq2_start(auto_points, bumps)
    nb = p0.size // 3
    x = ca.MX.sym("p", 3 * nb)
    tau = ca.DM((t[:-1] - t[0]) / T)
    raw: Any = 1.0
    for i in range(nb):
        ti, Ai, Bi = x[3 * i], x[3 * i + 1], x[3 * i + 2]
        raw = raw + Ai * ca.exp(-3.0 * ((tau - ti) / Bi) ** 2)
    fac = raw * (T / ca.dot(raw, ca.DM(dt)))
    h: Any = fac * ca.DM(dt)
    explicit = ct_bounds != (None, None)
    g = [fac] if explicit else []
    g_lb, g_ub = ([lo] * (n - 1), [hi] * (n - 1)) if explicit else ([], [])
    bounds = (EQ2_BOUNDS[0], (EQ2_BOUNDS[1][0] / nb, EQ2_BOUNDS[1][1]), EQ2_BOUNDS[2])
    bl = np.array([b_[0] for b_ in bounds] * nb)
    bu = np.array([b_[1] for b_ in bounds] * nb)
    maps = [sparse.csr_matrix(D) for D in tmap.D]
    return Problem("eq2", x, h, maps, g, g_lb, g_ub, np.clip(p0, bl, bu), bl, bu)
