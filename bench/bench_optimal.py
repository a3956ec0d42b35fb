"""Benchmark of the optimal C_t (issue 7), printed, not a timed test.

1. Compute time at 1 Hz of the optimal schedule (spline and eq. 2 forms, with and without a
   jerk cap), against the automatic schedule measured in the same run (the ratio).
2. The trade-off: peak torque / TOPP-RA's ``min_peak_bound`` for jerk caps 1.5, 2, 4 and none
   at 1, 2, 3 and 4 Hz (each peak re-evaluated on the trajectory rebuilt from the grid).
3. The minimum cycle time of every method for the default motors.

4. Peak / bound and solve time per frequency (1-4 Hz), free and at ``max_jerk_ratio`` 2,
   against the automatic schedule (``schedule(tr)``) timed in the same process (issue 17's
   targets: peak / bound <= 1.01 free, <= 1.04 at jerk ratio 2, solve <= 100 x auto), for
   this tree and, with ``--base DIR`` (e.g. ``git archive <commit> | tar -x -C DIR``), for
   that tree in the same run: the same bounds, same machine load.

The tree measured is the one this file is in (``sys.path``, as bench/bench_perf.py does), or
``PMC_BENCH_TREE`` (how ``--base`` runs the other tree).

5. ``--knots``: peak / bound against the spline's coefficient count (60-200) at 1 and 3 Hz, free
   and at ``max_jerk_ratio`` 2: what limits the peak (the spline family, or the jerk cap).

Run: ``.venv/bin/python bench/bench_optimal.py [--base DIR] [--table-only]`` (section 4 only),
``--knots`` (section 5 only).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

TREE = os.environ.get("PMC_BENCH_TREE", str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, TREE)  # the script's directory (bench/) is first otherwise, not the tree

from pmc_core import PoseTrajectory, adept_cycle, schedule  # noqa: E402
from pmc_core.dynamics import motor_torques  # noqa: E402
from pmc_core.scheduling.optimal import optimal_schedule  # noqa: E402
from pmc_core.topp import compare_toppra  # noqa: E402
from pmc_core.topp.cycle_time import minimum_cycle_time  # noqa: E402

CAPS = (1.5, 2.0, 4.0, None)
FREQUENCIES = (1.0, 2.0, 3.0, 4.0)


def timed(fn, repeats: int) -> tuple[float, object]:
    out, times = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def timed_cpu(fn, repeats: int) -> tuple[float, float, object]:
    """Median wall and process-CPU seconds of ``repeats`` calls, and the last result. On a
    shared machine a long call is preempted more than a short one: the CPU ratio is the
    load-robust figure, the wall ratio the one a caller waits for."""
    out, walls, cpus = None, [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return statistics.median(walls), statistics.median(cpus), out


def peak(res, poses) -> float:
    return float(np.abs(motor_torques(PoseTrajectory(res.times, poses))).max())


def main() -> None:
    tr = adept_cycle(1.0)
    t_auto, _ = timed(lambda: schedule(tr), 7)
    print(f"compute time at 1 Hz (median), auto schedule = {1e3 * t_auto:.1f} ms")
    print(f"{'method':<28}{'ms':>9}{'x auto':>9}{'status':>14}{'iter':>6}")
    for form, cap in (("spline", None), ("spline", 2.0), ("eq2", None), ("eq2", 2.0)):
        t, res = timed(lambda: optimal_schedule(tr, form=form, max_jerk_ratio=cap), 3)
        info = res.optimizer
        print(f"{form + ' cap ' + str(cap):<28}{1e3 * t:>9.1f}{t / t_auto:>9.0f}"
              f"{res.status:>14}{info.iterations:>6}")  # fmt: skip

    print("\npeak torque / min_peak_bound (spline form), compute s in brackets")
    head = "".join(f"{'cap ' + str(c):>18}" for c in CAPS)
    print(f"{'Hz':<4}{'bound N m':>10}{'unsched':>9}{'auto':>9}{head}")
    for f in FREQUENCIES:
        tr = adept_cycle(f)
        bound = compare_toppra(tr).methods["min_peak_bound"].value
        row = f"{f:<4g}{bound:>10.4f}"
        row += f"{np.abs(motor_torques(tr)).max() / bound:>9.3f}"
        row += f"{peak(schedule(tr), tr.poses) / bound:>9.3f}"
        for cap in CAPS:
            s, res = timed(lambda: optimal_schedule(tr, max_jerk_ratio=cap), 1)
            flag = "" if res.status == "optimal" else "*"
            row += f"{peak(res, tr.poses) / bound:>9.3f}{flag:1}({s:4.2f})  "
        print(row)
    print("* = not 'optimal' (improved within the iteration budget, or auto kept)")

    print("\nminimum cycle time, default motors (10 N m, 628 rad/s)")
    for cap in (None, 2.0):
        t0 = time.perf_counter()
        mct = minimum_cycle_time(adept_cycle(1.0), max_jerk_ratio=cap, toppra=cap is None)
        print(f"  ct_optimal jerk cap {cap}: total {time.perf_counter() - t0:.2f} s")
        for name, e in mct.methods.items():
            print(f"    {name:<22}{e.status:<14}T = {e.cycle_time:.5f} s  "
                  f"({e.frequency:.3f} Hz)  binding {e.binding}  within {e.within_limits}  "
                  f"{mct.method_ms[name]:7.0f} ms")  # fmt: skip


def ratio_table(bounds: dict[str, float], repeats: int = 3) -> dict[str, list[object]]:
    """``{"f-cap": [peak / bound, median s, iterations, status, auto median s, median CPU s,
    auto median CPU s]}``; only APIs every tree has. The automatic schedule is timed next to
    each optimal one (median of ``3 * repeats``), so the ratio sees the same machine load."""
    out: dict[str, list[object]] = {}
    for f in FREQUENCIES:
        tr = adept_cycle(f)
        for cap in (None, 2.0):
            optimal_schedule(tr, max_jerk_ratio=cap)  # first call: imports, caches
            t_auto, c_auto, _ = timed_cpu(lambda: schedule(tr), 3 * repeats)
            t, c, res = timed_cpu(lambda: optimal_schedule(tr, max_jerk_ratio=cap), repeats)
            out[f"{f:g}-{cap}"] = [peak(res, tr.poses) / bounds[f"{f:g}"], t,
                                   res.optimizer.iterations, str(res.status), t_auto, c,
                                   c_auto]  # fmt: skip
    return out


def print_ratio_tables(base: str | None) -> None:
    bounds = {f"{f:g}": compare_toppra(adept_cycle(f)).methods["min_peak_bound"].value
              for f in FREQUENCIES}  # fmt: skip
    tables = {"this tree": ratio_table(bounds)}
    if base:
        env = dict(os.environ, PMC_BENCH_TREE=os.path.abspath(base),
                   PYTHONPATH=os.path.abspath(base))  # fmt: skip
        done = subprocess.run(
            [sys.executable, os.path.abspath(__file__), "--json", json.dumps(bounds)],
            env=env, cwd=os.path.abspath(base), capture_output=True, text=True, check=True,
        )  # fmt: skip
        tables = {f"base {base}": json.loads(done.stdout.splitlines()[-1]), **tables}
    print(
        "\noptimal C_t: peak / min_peak_bound (re-evaluated on the rebuilt trajectory) and "
        "solve time / automatic schedule's, medians of 3 and 9 in the same process, wall\n"
        "and process CPU (targets: free <= 1.01, jerk ratio 2 <= 1.04, <= 100 x auto)"
    )
    print(f"{'tree':<20}{'Hz':>3} {'cap':<7}{'peak/bound':>11}{'solve ms':>10}{'auto ms':>9}"
          f"{'x auto':>8}{'cpu x':>7}{'iter':>6}  status")  # fmt: skip
    for name, tab in tables.items():
        for cap in (None, 2.0):
            for f in FREQUENCIES:
                r, t, it, status, t_auto, *cpu = tab[f"{f:g}-{cap}"]
                cpu_x = f"{cpu[0] / cpu[1]:>7.0f}" if cpu else f"{'-':>7}"
                print(f"{name[-20:]:<20}{f:>3g} {'free' if cap is None else 'jerk 2':<7}"
                      f"{r:>11.4f}{1e3 * t:>10.1f}{1e3 * t_auto:>9.2f}{t / t_auto:>8.0f}"
                      f"{cpu_x}{it:>6}  {status}")  # fmt: skip


def print_knots_sweep() -> None:
    print("\noptimal C_t: peak / min_peak_bound against the spline's coefficients (knots)")
    print(f"{'Hz':<4}{'cap':<8}" + "".join(f"{k:>9}" for k in KNOT_SWEEP))
    for f in (1.0, 3.0):
        tr = adept_cycle(f)
        bound = compare_toppra(tr).methods["min_peak_bound"].value
        for cap in (None, 2.0):
            row = [peak(optimal_schedule(tr, knots=k, max_jerk_ratio=cap), tr.poses) / bound
                   for k in KNOT_SWEEP]  # fmt: skip
            print(
                f"{f:<4g}{'free' if cap is None else 'jerk 2':<8}"
                + "".join(f"{r:>9.4f}" for r in row)
            )


KNOT_SWEEP = (60, 100, 140, 200)

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", help="another tree to measure in the same run (before/after)")
    ap.add_argument("--table-only", action="store_true", help="section 4 only")
    ap.add_argument("--knots", action="store_true", help="section 5 only")
    ap.add_argument("--json", metavar="BOUNDS_JSON", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.json:
        print(json.dumps(ratio_table(json.loads(args.json))))
    elif args.knots:
        print_knots_sweep()
    else:
        if not args.table_only:
            main()
        print_ratio_tables(args.base)
