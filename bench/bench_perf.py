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
* the optimal C_t at 1-4 Hz, free and at ``max_jerk_ratio`` 2, against the automatic
  schedule (peak / bound in the note; bench/bench_optimal.py has the same table against
  another tree);
* ``POST /v1/schedule`` through a real server (:mod:`bench_service`'s raw-socket client,
  one worker), full answer and ``include=summary``: p50 against the library call alone
  (``schedule(PoseTrajectory(...))`` of the same samples, in this process); the target is
  on the difference (<= 1.0 ms full, <= 0.4 ms summary);
* two workers under Debian's wrk (4 connections, 2 threads, on the same 2 cores), full
  answer: CPU-milliseconds per request (2 cores / rate) against the library call, the rate
  and wrk's p99 in the note (target >= 800 req/s, p99 <= 15 ms);
* then pyinstrument's top entries for ``schedule()``.

More rows go into :data:`ROWS` as functions returning :class:`Row`.
Run: ``.venv/bin/python bench/bench_perf.py [--no-profile] [--schedule-only] [--http-only]``
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

BENCH = Path(__file__).resolve().parent
sys.path[:0] = [str(BENCH.parent), str(BENCH)]  # this tree's pmc_core and app; bench_service

from pmc_core import PoseTrajectory, adept_cycle, motor_torques, schedule  # noqa: E402
from pmc_core.dynamics import inverse_dynamics  # noqa: E402
from pmc_core.params import limit_vector  # noqa: E402
from pmc_core.topp.bound import min_peak_bound  # noqa: E402
from pmc_core.topp.solve import Deadline, build_segments  # noqa: E402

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


def optimal_rows() -> list[Row]:
    """Optimal C_t at 1-4 Hz, free and at jerk ratio 2: time against the automatic schedule
    of the same trajectory, peak / ``min_peak_bound`` (default grid) in the note."""
    from pmc_core.scheduling.optimal import optimal_schedule
    from pmc_core.topp import compare_toppra

    rows = []
    for f in (1.0, 2.0, 3.0, 4.0):
        tr = adept_cycle(f)
        bound = compare_toppra(tr).methods["min_peak_bound"].value
        t_auto, _ = best(lambda tr=tr: schedule(tr), 5)
        for cap, target in ((None, "<= 1.01, <= 100x"), (2.0, "<= 1.04, <= 100x")):
            t, res = best(lambda tr=tr, cap=cap: optimal_schedule(tr, max_jerk_ratio=cap), 3)
            pk = float(np.abs(motor_torques(PoseTrajectory(res.times, tr.poses))).max())
            rows.append(
                Row(f"optimal C_t {f:g} Hz, {'free' if cap is None else 'jerk 2'}", 1e3 * t,
                    "auto schedule", 1e3 * t_auto, target,
                    f"peak/bound {pk / bound:.4f} ({res.status}, {res.optimizer.iterations} it)")
            )  # fmt: skip
    return rows


def _library_p50(repeat: int = 200) -> float:
    """p50 (s) of the library call a request makes: a new trajectory of the samples."""
    tr = adept_cycle(1.0, N_SAMPLES)
    times, poses = tr.times.copy(), tr.poses.copy()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        schedule(PoseTrajectory(times, poses))
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def http_rows(requests: int = 1000) -> list[Row]:
    """p50 of ``POST /v1/schedule`` (one worker, raw-socket client) minus the library call,
    measured alternately so that both see the same load on the machine."""
    import bench_service as bs

    body = bs.body_of(N_SAMPLES)
    proc, port = bs.start(workers=1)
    try:
        rows = []
        for query, target in ((b"", "diff <= 1.0 ms"), (b"?include=summary", "diff <= 0.4 ms")):
            lat, lib = [], []
            for _ in range(5):  # interleaved: the same background load on both
                lat.append(bs.latencies(port, b"/v1/schedule" + query, body, requests // 5))
                lib.append(_library_p50(requests // 25))
            p50 = 1e3 * float(np.median(np.concatenate(lat)))
            base = 1e3 * float(np.median(lib))
            p99 = 1e3 * float(np.percentile(np.concatenate(lat), 99))
            what = "full" if not query else "include=summary"
            note = f"diff {p50 - base:.2f} ms, p99 {p99:.2f} ms"
            rows.append(
                Row(f"POST /v1/schedule {what}, p50, 1 worker", p50, "library call", base,
                    target, note)
            )  # fmt: skip
        return rows
    finally:
        bs.stop(proc)


_WRK_LATENCY = re.compile(r"^\s*(50|99)%\s+([\d.]+)(us|ms|s)\s*$", re.M)


def wrk_rows(seconds: float = 8.0) -> list[Row]:
    """Two workers, Debian's wrk with 4 connections (2 threads) posting the body."""
    import bench_service as bs

    wrk = shutil.which("wrk") or "/usr/bin/wrk"
    if not os.path.exists(wrk):
        return [Row("wrk: not installed", float("nan"), "-", float("nan"), "-")]
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "body.json")
        with open(data, "wb") as f:
            f.write(bs.body_of(N_SAMPLES))
        script = os.path.join(tmp, "post.lua")
        with open(script, "w") as f:
            f.write(
                'wrk.method = "POST"\nwrk.headers["Content-Type"] = "application/json"\n'
                f'local f = io.open("{data}", "rb")\nwrk.body = f:read("*a")\nf:close()\n'
            )
        proc, port = bs.start(workers=2)
        try:
            url = f"http://127.0.0.1:{port}/v1/schedule"
            cmd = [wrk, "-t2", "-c4", "-d2s", "-s", script, url]
            subprocess.run(cmd, capture_output=True, check=True)  # warm-up
            cmd[3] = f"-d{seconds:g}s"
            out = subprocess.run([*cmd, "--latency"], capture_output=True, text=True, check=True)
        finally:
            bs.stop(proc)
    rate = float(re.search(r"Requests/sec:\s+([\d.]+)", out.stdout).group(1))  # type: ignore[union-attr]
    scale = {"us": 1e-3, "ms": 1.0, "s": 1e3}
    lat = {q: float(v) * scale[u] for q, v, u in _WRK_LATENCY.findall(out.stdout)}
    base = 1e3 * _library_p50()
    errors = re.search(r"Non-2xx or 3xx responses: (\d+)", out.stdout)
    p50, p99 = lat.get("50", float("nan")), lat.get("99", float("nan"))
    note = f"{rate:.0f} req/s, p50 {p50:.1f} ms, p99 {p99:.1f} ms"
    if errors:
        note += f", {errors.group(1)} non-2xx"
    return [Row("2 workers, wrk -c4, full: CPU ms/request", 2e3 / rate, "library call", base,
                ">= 800 req/s, p99 <= 15 ms", note)]  # fmt: skip


#: The rows of the table, in order (others add theirs here).
ROWS: list[Callable[[], list[Row]]] = [schedule_rows, bound_rows, optimal_rows, http_rows, wrk_rows]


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
    if "--http-only" in sys.argv:
        rows = [http_rows, wrk_rows]
    for make in rows:
        for r in make():
            print(
                f"{r.what:<40} {r.value_ms:9.3f} {r.baseline:<15} {r.baseline_ms:9.3f} "
                f"{r.value_ms / r.baseline_ms:6.2f}x  {r.target} {r.note}"
            )
    if "--no-profile" not in sys.argv and "--http-only" not in sys.argv:
        print("\npyinstrument, 300 x schedule(new PoseTrajectory), N=1001, torque, auto:")
        print(profile_schedule())


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
