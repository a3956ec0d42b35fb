"""Dynamics benchmark (issue 3): motor torques and torque-based scheduling.

Prints, measured in the same run (median of repeats):
- the numpy floor: ``inverse_kinematics(..., check=False)`` alone on the same poses;
- ``motor_torques`` on the reference cycle at N = 1001 (target <= 1 ms) and N = 1e5
  (target <= 1 us per sample), pose derivatives already computed (cached on the trajectory);
- the whole ``schedule(basis="torque")`` at N = 1001 (target <= 3 ms), with the trajectory
  built fresh each call (adept_cycle: validation, derivatives, IK profiles, torques, auto C_t,
  torques again) and with a reused trajectory (its derivatives cached);
- the single-state calls a controller makes: ``rk4_step``, ``pose_accelerations``,
  ``mass_matrix``.
Run: .venv/bin/python bench/bench_dynamics.py
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from pmc_core import (
    adept_cycle,
    inverse_kinematics,
    mass_matrix,
    motor_torques,
    pose_accelerations,
    rk4_step,
    schedule,
)


def median_time(fn: Callable[[], object], repeat: int = 21, number: int = 1) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def row(
    what: str,
    t: float,
    floor: float | None,
    target: str = "",
    ok: bool | None = None,
    unit: str = "ms",
    scale: float = 1e3,
) -> None:
    ratio = f"{t / floor:8.1f}" if floor else f"{'':>8}"
    flag = "" if ok is None else ("ok" if ok else "MISSED")
    print(f"{what:<58} {t * scale:10.3f} {unit:<6} {ratio} {target:>12} {flag}")


def main() -> None:
    tr = adept_cycle(1.0)
    _ = tr.accelerations  # derivatives cached: motor_torques measures the dynamics alone
    big = adept_cycle(1.0, samples=100_001)
    _ = big.accelerations
    print(f"{'what':<58} {'median':>10} {'':<6} {'x floor':>8} {'target':>12}")
    floor = median_time(lambda: inverse_kinematics(tr.poses, check=False))
    row("floor: inverse_kinematics(check=False), N=1001", floor, floor)
    t = median_time(lambda: motor_torques(tr))
    row("motor_torques, reference cycle, N=1001", t, floor, "<= 1 ms", t <= 1e-3)
    floor_big = median_time(lambda: inverse_kinematics(big.poses, check=False), repeat=7)
    row(
        "floor: inverse_kinematics(check=False), N=1e5",
        floor_big / 1e5,
        floor_big / 1e5,
        unit="us/smp",
        scale=1e6,
    )
    t = median_time(lambda: motor_torques(big), repeat=7)
    row(
        "motor_torques, N=1e5, per sample",
        t / 1e5,
        floor_big / 1e5,
        "<= 1 us",
        t / 1e5 <= 1e-6,
        unit="us/smp",
        scale=1e6,
    )
    t = median_time(lambda: schedule(adept_cycle(1.0), basis="torque"))
    row("schedule(basis='torque'), N=1001, trajectory built fresh", t, floor, "<= 3 ms", t <= 3e-3)
    t = median_time(lambda: schedule(tr, basis="torque"))
    row("schedule(basis='torque'), N=1001, trajectory reused", t, floor, "<= 3 ms", t <= 3e-3)
    t = median_time(lambda: adept_cycle(1.0).accelerations)
    row("  of which: adept_cycle(1.0) + pose derivatives", t, floor)
    x, v = tr.poses[250], tr.velocities[250]
    tau = np.array([0.1, -0.1, 0.2, 0.05])
    t = median_time(lambda: rk4_step(x, v, tau, 5e-4), number=20)
    row("rk4_step, one state", t, floor)
    t = median_time(lambda: pose_accelerations(x, v, tau), number=20)
    row("pose_accelerations, one state", t, floor)
    t = median_time(lambda: mass_matrix(x, check=False), number=20)
    row("mass_matrix, one state", t, floor)
    t = median_time(lambda: mass_matrix(tr.poses, check=False))
    row("mass_matrix, N=1001", t, floor)


if __name__ == "__main__":
    main()
