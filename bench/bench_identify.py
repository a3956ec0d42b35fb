"""Identification benchmark (issue 15): ``identify`` on a 10 s log at 1 kHz (10 000 samples).

Prints, measured in the same run (median of repeats):
- the baseline: one ``motor_torques`` call on the same 10 001 samples (derivatives cached);
- ``identify`` on the log (validation, filter, differentiation, FK, regressor, two weighted
  least-squares passes), target <= 1 s, and its ratio to the baseline;
- ``excitation_trajectory(10 s)`` once (the optimisation), for information.
Run: .venv/bin/python bench/bench_identify.py
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from pmc_core import PMCParameters, excitation_trajectory, identify, motor_torques


def median_time(fn: Callable[[], object], repeat: int = 7) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    t0 = time.perf_counter()
    tr = excitation_trajectory(10.0, period=0.001)
    t_exc = time.perf_counter() - t0
    truth = PMCParameters(m_pm=2.0, J_screw=2.5e-4, payload=0.3)
    tau = motor_torques(tr, params=truth)
    tau = tau + 0.01 * np.abs(tau).max() * np.random.default_rng(0).normal(size=tau.shape)
    psi = tr.joints.psi
    base = median_time(lambda: motor_torques(tr, params=truth), repeat=21)
    t_id = median_time(lambda: identify(tr.times, psi, tau))
    print(f"{'what':<58} {'time':>10}        {'ratio':>8} {'target':>12}")
    print(f"{'baseline: motor_torques, N = ' + str(len(tr)):<58} {base * 1e3:10.3f} ms")
    flag = "ok" if t_id <= 1.0 else "MISSED"
    ratio = t_id / base
    print(
        f"{'identify, 10 s log at 1 kHz (N = ' + str(len(tr)) + ')':<58} {t_id * 1e3:10.3f} ms "
        f"{ratio:8.1f} {'<= 1000 ms':>12} {flag}"
    )
    print(f"{'excitation_trajectory(10 s), once':<58} {t_exc * 1e3:10.3f} ms")


if __name__ == "__main__":
    main()
