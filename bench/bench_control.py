"""Control benchmark: the sampled closed loop on the 11-body plant (issue 6).

Prints, measured in the same run:
- one 4 Hz Adept cycle (0.25 s, 501 samples) at 2 kHz, LQR + observer and PID (target <= 1 s);
- the 12-run sweep (PID, LQR, LQR + velocity scheduling at 1, 2, 3, 4 Hz; target <= 30 s);
- the baseline: the plant's RK4 steps alone (same number of steps, constant torque), and the
  ratio closed loop / plant (what the controller, measurement and setup add).
Run: .venv/bin/python bench/bench_control.py (measures the pmc_core of this checkout, not the
one the virtualenv has installed in editable mode).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pmc_core import rk4_step  # noqa: E402
from pmc_core.control import control_sweep, simulate_adept  # noqa: E402
from pmc_core.control.closed_loop import adept_design_pose  # noqa: E402


def median_time(fn, repeat=3):
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def plant_only(steps: int, dt: float = 5e-4) -> None:
    x, v, tau = adept_design_pose(), np.zeros(4), np.array([0.1, 0.1, 0.1, 0.1])
    for _ in range(steps):
        x, v = rk4_step(x, v, tau, dt)


def main() -> None:
    steps = 500  # 0.25 s at 2 kHz
    base = median_time(lambda: plant_only(steps))
    print(f"{'what':<52} {'median':>9} {'x plant':>8} {'target':>8}")
    print(f"{'baseline: plant rk4_step alone, 500 steps':<52} {base:9.3f}s {1.0:8.2f}")
    for ctrl in ("lqr", "pid"):
        t = median_time(lambda c=ctrl: simulate_adept(4.0, c))
        ok = "ok" if t <= 1.0 else "MISSED"
        print(
            f"{'one 4 Hz cycle at 2 kHz, ' + ctrl:<52} {t:9.3f}s {t / base:8.2f} {'<= 1 s':>8} {ok}"
        )
    t = median_time(lambda: simulate_adept(4.0, "lqr", velocity_scheduling=True))
    print(f"{'one 4 Hz cycle at 2 kHz, lqr + scheduling':<52} {t:9.3f}s {t / base:8.2f}")
    sweep_steps = 3 * sum(int(2000 / f) for f in (1, 2, 3, 4))
    t0 = time.perf_counter()
    control_sweep()
    ts = time.perf_counter() - t0
    bs = base * sweep_steps / steps
    ok = "ok" if ts <= 30.0 else "MISSED"
    print(
        f"{f'12-run sweep ({sweep_steps} steps), once':<52} {ts:9.3f}s {ts / bs:8.2f} "
        f"{'<= 30 s':>8} {ok}"
    )
    print(f"{'  plant rk4 alone for the same steps (scaled)':<52} {bs:9.3f}s")


if __name__ == "__main__":
    main()
