"""Benchmark of the TOPP-RA comparison (issue 5), printed; not a timed test.

1. The whole comparison on the reference cycle (1 Hz) at the default grid (target <= 2 s).
2. TOPP-RA time-optimal alone on one rest-to-rest segment at 1000 gridpoints (target
   <= 60 ms): dynamics as coefficients from one vectorised batch (this project) against the
   peer measured in the same run, toppra's own ``SecondOrderConstraint`` fed a per-gridpoint
   inverse-dynamics callback. Same path, grid, speed constraint, solver and scheme.

Run: ``.venv/bin/python bench/bench_toppra.py``
"""

from __future__ import annotations

import time

import numpy as np
import toppra.algorithm as talgo
from toppra.constraint import DiscretizationType, SecondOrderConstraint

from pmc_core import adept_cycle
from pmc_core.dynamics import inverse_dynamics, path_coefficients
from pmc_core.kinematics import jacobian
from pmc_core.topp import (
    DEFAULT_GRIDPOINTS,
    SpeedConstraint,
    TorqueConstraint,
    compare_toppra,
    segment_path,
)

REPEAT = 5


def best(fn, repeat=REPEAT):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> None:
    tr = adept_cycle(1.0)
    compare_toppra(tr, gridpoints=100)  # warm imports and caches
    t_all, r = best(lambda: compare_toppra(tr), repeat=3)
    print(
        f"whole comparison, 1 Hz, gridpoints={DEFAULT_GRIDPOINTS}: {t_all * 1e3:.0f} ms "
        f"(target <= 2000 ms)"
    )
    for k, ms in r.method_ms.items():  # of the last run
        print(f"  {k:22s} {ms:7.1f} ms")

    path, _ = segment_path(tr, 0, 500)
    grid = np.linspace(0.0, 1.0, 1000)
    lim = np.full(4, 10.0)
    wlim = np.full(4, 628.0)

    def speed() -> SpeedConstraint:
        X, X1 = path(grid), path(grid, 1)
        return SpeedConstraint(np.einsum("nij,nj->ni", jacobian(X, check=False), X1), wlim)

    def ours() -> float:
        X, X1, X2 = path(grid), path(grid, 1), path(grid, 2)
        a, b, c = path_coefficients(X, X1, X2, check=False)
        tq = TorqueConstraint(a, b, c, lim, interpolation=False)
        inst = talgo.TOPPRA([tq, speed()], path, gridpoints=grid, solver_wrapper="seidel")
        _, sd, _ = inst.compute_parameterization(0.0, 0.0)
        return float(np.sum(2 * np.diff(grid) / (sd[1:] + sd[:-1])))

    def inv_dyn(q, qd, qdd):
        return inverse_dynamics(q[None], qd[None], qdd[None], check=False, friction=False)[0]

    def peer() -> float:
        tq = SecondOrderConstraint.joint_torque_constraint(
            inv_dyn,
            np.column_stack((-lim, lim)),
            np.zeros(4),
            discretization_scheme=DiscretizationType.Collocation,
        )
        inst = talgo.TOPPRA([tq, speed()], path, gridpoints=grid, solver_wrapper="seidel")
        _, sd, _ = inst.compute_parameterization(0.0, 0.0)
        return float(np.sum(2 * np.diff(grid) / (sd[1:] + sd[:-1])))

    ours(), peer()
    t_ours, d_ours = best(ours)
    t_peer, d_peer = best(peer)
    print("TOPP-RA time-optimal, one segment, 1000 gridpoints (coefficients + solve):")
    print(
        f"  batch coefficients (this project) : {t_ours * 1e3:6.1f} ms  duration "
        f"{d_ours:.6f} s (target <= 60 ms)"
    )
    print(f"  per-gridpoint callbacks (toppra)  : {t_peer * 1e3:6.1f} ms  duration {d_peer:.6f} s")
    print(
        f"  ratio peer / ours                 : {t_peer / t_ours:6.2f}x "
        f"(durations agree to {abs(d_ours - d_peer) / d_peer:.1e})"
    )


if __name__ == "__main__":
    main()
