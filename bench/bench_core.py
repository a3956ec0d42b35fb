"""Core benchmark: IK, joint profiles and schedule() (no dynamics) on the Adept cycle.

Prints the median time per call and ns per sample at N = 1001, 1e4, 1e5, next to a numpy
baseline measured in the same run (one np.arctan over an (N, 4) array) and the ratio.
Run: .venv/bin/python bench/bench_core.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from pmc_core import PoseTrajectory, adept_cycle, inverse_kinematics, schedule


def median_time(fn, min_time=0.3, max_repeat=200):
    fn()
    times = []
    start = time.perf_counter()
    while len(times) < 5 or (time.perf_counter() - start < min_time and len(times) < max_repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    print(f"{'N':>7} {'what':<34} {'median':>11} {'ns/sample':>10} {'x arctan':>9}")
    for n in (1001, 10_000, 100_000):
        tr = adept_cycle(samples=n)
        x = tr.poses
        base = median_time(lambda: np.arctan(x))
        cases = {
            "numpy baseline: np.arctan (N,4)": lambda: np.arctan(x),
            "inverse_kinematics (checked)": lambda: inverse_kinematics(x),
            "joint profiles (fresh trajectory)": lambda: PoseTrajectory(tr.times, x).joints,
            "schedule auto, acceleration (fresh)": lambda: schedule(
                PoseTrajectory(tr.times, x, check_workspace=False),
                critical_points="auto",
                basis="acceleration",
            ),
            "schedule auto, acceleration (reused)": lambda: schedule(
                tr, critical_points="auto", basis="acceleration"
            ),
        }
        for name, fn in cases.items():
            t = median_time(fn)
            print(f"{n:>7} {name:<34} {t * 1e6:>9.1f}us {t / n * 1e9:>10.1f} {t / base:>9.1f}")
    print("target: schedule() without dynamics <= 300 us at N = 1001, linear in N")


if __name__ == "__main__":
    main()
