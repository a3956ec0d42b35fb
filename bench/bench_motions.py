"""Motions benchmark: the literal gate Adept cycle (pmc_core.motions) against the blended one.

(a) No acceleration step: the largest tick-to-tick change of the motor ``psi_ddot`` of the
    gate at two periods, the period halved (continuous: the change halves), on the motion's
    own exact joints and on the setpoints of its schedule.
(b) The paper's cycle read literally (25 mm straight up, 300 mm across with the 180° turn,
    25 mm straight down, and back: ``adept_gate``) against the blended ``adept_cycle``, both on
    the 4-5-6-7 law, at 1 and 3 Hz: the unscheduled peak torque, the auto and the optimal C_t
    reductions, and the minimum cycle time of each path under the default motor limits.
(c) The time to build a pick_place of N = 1001 samples against one ``schedule()`` of it (the
    same-run baseline): the ratio.

Run: .venv/bin/python bench/bench_motions.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from pmc_core import (
    adept_cycle,
    adept_gate,
    minimum_cycle_time,
    motor_torques,
    pick_place,
    resample,
    schedule,
)
from pmc_core.motions import GATE_END, GATE_LIFT, GATE_START


def median_time(fn, min_time=0.5, max_repeat=200):
    fn()
    times = []
    start = time.perf_counter()
    while len(times) < 7 or (time.perf_counter() - start < min_time and len(times) < max_repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def max_step(psi_ddot):
    return float(np.abs(np.diff(psi_ddot, axis=0)).max())


def steps() -> None:
    print("(a) largest tick-to-tick change of psi_ddot (rad/s^2), the gate at 1 Hz (septic)")
    print(f"{'signal':<44} {'period':>8} {'max step':>10} {'ratio':>6}")
    rows = []
    for n in (1001, 2001):
        g = adept_gate(samples=n)
        rows.append(("the motion's own joints (exact)", 1.0 / (n - 1), max_step(g.joints.psi_ddot)))
    r = schedule(adept_gate(samples=1001), critical_points="auto")
    for period in (0.002, 0.001):
        rows.append(
            ("resample(schedule(gate))", period, max_step(resample(r, period=period).psi_ddot))
        )
    for i, (what, period, step) in enumerate(rows):
        ratio = f"{rows[i - 1][2] / step:6.3f}" if i % 2 else ""
        print(f"{what:<44} {period * 1e3:>6.2f}ms {step:>10.1f} {ratio:>6}")
    print("continuous psi_ddot: the step halves with the period (ratio ~2; a G1 corner keeps it)")


def compare_paths() -> None:
    print("\n(b) the literal gate against the blended Adept cycle (4-5-6-7 law, default robot)")
    print(f"{'path':<8} {'f (Hz)':>6} {'peak tau (N m)':>14} {'auto C_t':>9} {'optimal C_t':>12}")
    for f in (1.0, 3.0):
        for name, tr in (("blended", adept_cycle(f)), ("gate", adept_gate(f))):
            peak = float(np.abs(motor_torques(tr)).max())
            auto = schedule(tr, critical_points="auto").peaks["torque"].reduction
            opt = schedule(tr, critical_points="optimal").peaks["torque"].reduction
            print(f"{name:<8} {f:>6g} {peak:>14.4f} {100 * auto:>8.1f}% {100 * opt:>11.1f}%")
    print("minimum cycle time (s, and cycles per second) under tau_max 10 N m, omega_max 628 rad/s")
    methods = ("unscheduled", "ct_auto", "ct_optimal", "toppra_time_optimal")
    print(f"{'path':<8} " + " ".join(f"{m:>22}" for m in methods))
    for name, tr in (("blended", adept_cycle()), ("gate", adept_gate())):
        mct = minimum_cycle_time(tr)
        cells = []
        for m in methods:
            e = mct.methods[m]
            cells.append(
                f"{e.cycle_time:.4f} s {1.0 / e.cycle_time:5.2f}/s" if e.cycle_time else e.status
            )
        print(f"{name:<8} " + " ".join(f"{c:>22}" for c in cells))


def build_time() -> None:
    print("\n(c) building a pick_place of N = 1001 against one schedule() of it")
    motion = pick_place(GATE_START, GATE_END, lift=GATE_LIFT, round_trip=True, cycle_time=1.0)
    base = median_time(lambda: schedule(motion, critical_points="auto"))
    t = median_time(
        lambda: pick_place(GATE_START, GATE_END, lift=GATE_LIFT, round_trip=True, cycle_time=1.0)
    )
    print(f"{'baseline: schedule(motion), torque basis':<44} {base * 1e3:>8.3f} ms {1.0:>6.2f}")
    print(f"{'pick_place(..., samples=1001)':<44} {t * 1e3:>8.3f} ms {t / base:>6.2f}")


def main() -> None:
    steps()
    compare_paths()
    build_time()


if __name__ == "__main__":
    main()
