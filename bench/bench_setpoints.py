"""Setpoints benchmark: resample() of the N = 1001 schedule to fixed-period ticks, and the
size of the compact answers.

Prints the median time of ``resample`` to 1001 and 4001 ticks next to a baseline measured in
the same run (``motor_torques`` of a trajectory with as many samples as ticks: the 11-body
torques alone, limb motion included), the ratio, and the time per tick (linear in ticks
means a constant time per tick). Then the answer sizes of the 1 Hz Adept cycle at a 4 ms period with
``fields=["psi"]``, ``decimals=6``: the JSON page (orjson) and the cam-table CSV.
Run: .venv/bin/python bench/bench_setpoints.py
"""

from __future__ import annotations

import statistics
import time

import orjson

from pmc_core import adept_cycle, inverse_dynamics, resample, schedule
from pmc_core.io import setpoints_json, to_cam_csv

#: Target for 4001 ticks (ms).
TARGET_MS = 1.5
#: Target for each answer (bytes).
TARGET_BYTES = 20_000


def median_time(fn, min_time=0.5, max_repeat=300):
    fn()
    times = []
    start = time.perf_counter()
    while len(times) < 7 or (time.perf_counter() - start < min_time and len(times) < max_repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    result = schedule(adept_cycle(samples=1001), critical_points="auto")
    print(f"{'ticks':>6} {'what':<40} {'median':>10} {'us/tick':>8} {'x base':>7}")
    for ticks in (1001, 4001):
        dense = adept_cycle(samples=ticks)
        # motor_torques of the dense samples, uncached: the whole 11-body evaluation (limb
        # motion and NOC) as motor_torques did before trajectories cached their limb motion
        st = (dense.poses, dense.velocities, dense.accelerations)
        base = median_time(lambda s=st: inverse_dynamics(*s, check=False))
        t = median_time(lambda n=ticks: resample(result, samples=n))
        print(f"{ticks:>6} {'baseline: motor_torques (same samples)':<40} {base * 1e3:>8.3f}ms "
              f"{base / ticks * 1e6:>8.3f} {1.0:>7.2f}")  # fmt: skip
        print(f"{ticks:>6} {'resample(N=1001 schedule)':<40} {t * 1e3:>8.3f}ms "
              f"{t / ticks * 1e6:>8.3f} {t / base:>7.2f}")  # fmt: skip
    print(f"target: resample to 4001 ticks <= {TARGET_MS} ms, linear in ticks")

    sp = resample(schedule(adept_cycle(frequency=1.0), critical_points="auto"), period=0.004)
    page = setpoints_json(sp, fields=["psi"], decimals=6)
    js = len(orjson.dumps(page, option=orjson.OPT_SERIALIZE_NUMPY))
    cam = len(to_cam_csv(sp, fields=["psi"], decimals=6).encode())
    print(f"answer sizes, 1 Hz Adept cycle, period 4 ms ({len(sp)} ticks), fields psi, "
          "decimals 6:")  # fmt: skip
    print(f"  setpoints JSON (orjson) {js:>7} bytes")
    print(f"  cam table CSV           {cam:>7} bytes")
    print(f"target: <= {TARGET_BYTES} bytes each")


if __name__ == "__main__":
    main()
