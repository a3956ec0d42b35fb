"""Benchmark of issue 17 (perf), printed; not a timed test.

A table of rows, each measured against its baseline in the same run (the machine is shared,
so the ratio is the number to read):

* ``schedule()`` of a new ``PoseTrajectory`` (N = 1001, torque basis, auto points) against one
  ``motor_torques`` call on the same samples (target <= 2.5x, i.e. <= 0.5 ms). The baseline
  is the full 11-body evaluation (``inverse_dynamics`` of the samples' pose states: limb
  motion and NOC), as ``motor_torques`` was before a trajectory cached its limb motion;
  ``motor_torques`` of a trajectory whose joints are already computed now skips the limbs;
* ``min_peak_bound`` at 200/1000/4000 gridpoints: the convex program against the bisection
  over TOPP-RA (time and relative difference; target <= 100 ms at 1000, within 0.2 %);
* then pyinstrument's top entries for ``schedule()``.

More rows (HTTP, optimal C_t) go into :data:`ROWS` as functions returning :class:`Row`.
Run: ``.venv/bin/python bench/bench_perf.py [--no-profile] [--schedule-only]``
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pmc_core import PoseTrajectory, adept_cycle, schedule
from pmc_core.dynamics import inverse_dynamics
from pmc_core.params import limit_vector
from pmc_core.topp.bound import min_peak_bound
from pmc_core.topp.solve import Deadline, build_segments

N_SAMPLES = 1001
GRIDPOINTS = (200, 1000, 4000)


@dataclass
class Row:
    what: str
    value_ms: float
    baseline: str
    baseline_ms: float
    target: str
    note: str = ""


def best(fn: Callable[[], object], repeat: int, min_time: float = 0.0) -> tuple[float, object]:
    """Smallest wall time of ``repeat`` calls (at least ``min_time`` s of calls), last result."""
    times, out, start = [], None, time.perf_counter()
    while len(times) < repeat or time.perf_counter() - start < min_time:
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def schedule_rows() -> list[Row]:
    tr = adept_cycle(1.0, N_SAMPLES)
    times, poses = tr.times.copy(), tr.poses.copy()

    def new() -> object:
        return schedule(PoseTrajectory(times, poses), critical_points="auto", basis="torque")

    def reused() -> object:
        return schedule(tr, critical_points="auto", basis="torque")

    x, v, a = tr.poses, tr.velocities, tr.accelerations
    base, _ = best(lambda: inverse_dynamics(x, v, a, tr.params, check=False), 50, 0.3)
    t_new, _ = best(new, 50, 0.5)
    t_re, _ = best(reused, 50, 0.3)
    return [
        Row("schedule(new PoseTrajectory), N=1001", 1e3 * t_new, "motor_torques", 1e3 * base,
            "<= 2.5x (0.5 ms)"),
        Row("schedule(reused trajectory), N=1001", 1e3 * t_re, "motor_torques", 1e3 * base,
            "-"),
    ]  # fmt: skip


def bound_rows() -> list[Row]:
    tr = adept_cycle(1.0)
    P = tr.params
    tau = limit_vector(None, P.tau_max, "torque_limit")
    w = limit_vector(None, P.omega_max, "velocity_limit")
    rows = []
    for g in GRIDPOINTS:
        _, segs = build_segments(tr, P, None, tau, w, gridpoints=g, interpolation=False)
        out = {}
        for method in ("convex", "bisection"):
            out[method] = best(
                lambda m=method: min_peak_bound(
                    segs, P, None, 1.0, w, Deadline(600.0), time.perf_counter(), method=m
                ),
                3 if g <= 1000 else 1,
            )
        (tc, rc), (tb, rb) = out["convex"], out["bisection"]
        rel = (rc.value - rb.value) / rb.value  # type: ignore[attr-defined]
        rows.append(
            Row(
                f"min_peak_bound convex, {g} gridpoints",
                1e3 * tc,
                "bisection",
                1e3 * tb,
                "<= 100 ms, within 0.2 %" if g == 1000 else "within 0.2 %",
                f"rel. difference {rel:+.1e}",
            )  # fmt: skip
        )
    return rows


#: The rows of the table, in order (others add theirs here).
ROWS: list[Callable[[], list[Row]]] = [schedule_rows, bound_rows]


def profile_schedule(top: int = 10) -> str:
    from pyinstrument import Profiler

    tr = adept_cycle(1.0, N_SAMPLES)
    times, poses = tr.times.copy(), tr.poses.copy()
    prof = Profiler(interval=5e-5)
    prof.start()
    for _ in range(300):
        schedule(PoseTrajectory(times, poses), critical_points="auto", basis="torque")
    prof.stop()
    lines = prof.output_text(unicode=False, color=False).splitlines()
    body = [ln for ln in lines if ln.strip().startswith(("|", "`")) or ln[:1].isdigit()]
    return "\n".join(body[: top + 12])


def main() -> None:
    schedule(adept_cycle(1.0, N_SAMPLES))  # warm imports
    print(f"{'what':<40} {'ms':>9} {'baseline':<15} {'ms':>9} {'ratio':>7}  target / note")
    rows = [schedule_rows] if "--schedule-only" in sys.argv else ROWS
    for make in rows:
        for r in make():
            print(
                f"{r.what:<40} {r.value_ms:9.3f} {r.baseline:<15} {r.baseline_ms:9.3f} "
                f"{r.value_ms / r.baseline_ms:6.2f}x  {r.target} {r.note}"
            )
    if "--no-profile" not in sys.argv:
        print("\npyinstrument, 300 x schedule(new PoseTrajectory), N=1001, torque, auto:")
        print(profile_schedule())


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
