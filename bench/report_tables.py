"""Measured tables for the issues' closing notes (core, dynamics, toppra, optimal, control).

Run: .venv/bin/python bench/report_tables.py [section ...]   sections: schedule toppra optimal
cycle control (default: all). Prints plain-text tables; nothing is asserted here (the tests
do that); every number is computed in this run.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from pmc_core import TABLE1_POINTS, PoseTrajectory, adept_cycle, motor_torques, schedule

FREQS = (1.0, 2.0, 3.0, 4.0)


def section_schedule() -> None:
    print("== velocity scheduling on the Adept cycle (reduction of the largest motor peak) ==")
    print(
        f"{'f Hz':>5} {'basis':<13} {'points':<7} {'torque red.':>11} {'accel red.':>10} "
        f"{'tau peak N*m':>17} {'cycle time err':>14}"
    )
    for f in FREQS:
        tr = adept_cycle(frequency=f)
        for basis in ("torque", "acceleration"):
            for name, pts in (("auto", "auto"), ("table1", TABLE1_POINTS)):
                r = schedule(tr, critical_points=pts, basis=basis)
                # torque peaks re-evaluated independently on the scheduled grid's own derivatives
                tau0 = np.abs(motor_torques(tr)).max()
                tau1 = np.abs(motor_torques(PoseTrajectory(r.times, tr.poses))).max()
                acc = r.peaks["acceleration"].reduction
                print(
                    f"{f:>5.0f} {basis:<13} {name:<7} {1 - tau1 / tau0:>10.1%} {acc:>10.1%} "
                    f"{tau0:>8.4f}->{tau1:<8.4f} {r.cycle_time_error:>14.1e}"
                )


def section_toppra() -> None:
    from pmc_core import compare_toppra

    print("== TOPP-RA comparison (default grid), peaks = max over motors ==")
    print(
        f"{'f':>3} {'method':<22} {'status':<8} {'duration s':>10} {'dense N*m':>9} "
        f"{'grid N*m':>9} {'speed':>7} {'jerk':>9} {'ms':>6}"
    )
    for f in FREQS:
        c = compare_toppra(adept_cycle(frequency=f))
        for name, m in c.methods.items():

            def mx(a):
                return f"{float(np.max(a)):.4g}" if a is not None else "-"

            dense = mx(m.peak_torque_dense) if m.value is None else f"{m.value:.4g}*"
            print(
                f"{f:>3.0f} {name:<22} {m.status:<8} {m.duration or float('nan'):>10.6f} "
                f"{dense:>9} {mx(m.peak_torque_grid):>9} {mx(m.peak_speed):>7} "
                f"{mx(m.peak_jerk):>9} {c.method_ms.get(name, float('nan')):>6.0f}"
            )
        print(f"    ct_auto / bound = {c.ct_auto_over_bound:.3f}   (* = the bound's value)")


def section_optimal() -> None:
    from pmc_core import compare_toppra, optimal_schedule

    print("== optimal C_t: peak / min_peak_bound (compute s) ==")
    caps = (1.5, 2.0, 4.0, None)
    print(f"{'f':>3} {'bound':>8} {'auto':>6} " + " ".join(f"{'cap ' + str(c):>16}" for c in caps))
    for f in FREQS:
        tr = adept_cycle(frequency=f)
        bound = compare_toppra(tr).methods["min_peak_bound"].value
        auto = np.abs(schedule(tr).torque_scheduled).max() / bound
        cells = []
        for cap in caps:
            t0 = time.perf_counter()
            r = optimal_schedule(tr, max_jerk_ratio=cap)
            dt = time.perf_counter() - t0
            peak = np.abs(motor_torques(PoseTrajectory(r.times, tr.poses))).max()
            cells.append(f"{peak / bound:>6.3f} ({dt:4.2f}s) {r.status[:3]}")
        print(f"{f:>3.0f} {bound:>8.4f} {auto:>6.3f} " + " ".join(f"{c:>16}" for c in cells))


def section_cycle() -> None:
    from pmc_core import minimum_cycle_time

    print("== minimum cycle time, default motors ==")
    m = minimum_cycle_time(adept_cycle())
    for name, e in m.methods.items():
        ct = f"{e.cycle_time:.5f}" if e.cycle_time else "-"
        print(
            f"  {name:<22} {e.status:<14} T = {ct:>8} s  binding {e.binding}  "
            f"({m.method_ms.get(name, float('nan')):.0f} ms) {e.message[:60]}"
        )


def section_control() -> None:
    from pmc_core.control.sweep import control_sweep, format_table

    t0 = time.perf_counter()
    sw = control_sweep()
    print("== controller sweep ==")
    print(format_table(sw))
    print(f"  sweep wall time {time.perf_counter() - t0:.1f} s")


SECTIONS = {
    "schedule": section_schedule,
    "toppra": section_toppra,
    "optimal": section_optimal,
    "cycle": section_cycle,
    "control": section_control,
}

if __name__ == "__main__":
    for name in sys.argv[1:] or list(SECTIONS):
        SECTIONS[name]()
        print()
