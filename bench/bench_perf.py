"""Benchmark of the perf issues (17, then 25), printed; not a timed test.

A table of rows, each measured against its baseline in the same run (the machine is shared,
so the ratio is the number to read):

* ``schedule()`` of a new ``PoseTrajectory`` (N = 1001, torque basis, auto points) against
  ``motor_torques`` of a new ``PoseTrajectory`` of the same samples (target <= 1.25x): both
  build the trajectory as a request does, so the ratio is what scheduling adds to the
  torques; the same for a reused trajectory (its derivatives, limbs and joints cached);
* ``motor_torques(PoseTrajectory(times, poses))`` against one ``inverse_kinematics(poses)``
  (target <= 3x): validation, grid derivatives, limb motion and the NOC against the
  validation and the closed-form IK;
* ``min_peak_bound`` at 200/1000/4000 gridpoints: the convex program against the bisection
  over TOPP-RA (time and relative difference; target <= 100 ms at 1000, within 0.2 %);
* the optimal C_t at 1-4 Hz, free and at ``max_jerk_ratio`` 2, against the automatic
  schedule (peak / bound in the note; bench/bench_optimal.py has the same table against
  another tree);
* ``POST /v1/schedule`` through a real server (:mod:`bench_service`'s raw-socket client,
  one worker), full answer (target <= 1.5x), ``include=summary`` (<= 1.2x) and
  ``include=setpoints`` (4 ms ticks, ``psi``, 6 decimals; <= 1.2x): p50 against the library
  work alone in this process (``schedule(PoseTrajectory(...))`` of the same samples, plus
  ``resample`` and ``setpoints_json`` for the setpoints);
* two workers under Debian's wrk (4 connections, 2 threads, on the same 2 cores),
  ``include=summary``: CPU-milliseconds per request (2 cores / rate) against the library
  call, and the efficiency rate x library time / 2 cores (target >= 80 %, i.e. <= 1.25x);
  the full answer's rate and p99 in the note;
* then pyinstrument's top entries for ``schedule()`` and ``motor_torques()`` of a new
  trajectory (``--profile``, or any full run without ``--no-profile``).

``--base DIR`` measures the library rows (the first two) and the service rows (its server
started in that tree) of another checkout too, e.g.
``git worktree add --detach /tmp/base main``: this script runs in a subprocess with that
tree's ``pmc_core`` first on the path, in rounds alternating with this tree's (the same
load on both), and the table gets its rows as ``[base]`` beside this tree's (with its
profile under ``--profile``).

More rows go into :data:`ROWS` as functions returning :class:`Row`.
Run: ``.venv/bin/python bench/bench_perf.py [--schedule-only] [--http-only] [--profile |
--no-profile] [--base DIR] [--rounds R]``
"""

from __future__ import annotations

import argparse
import json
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
#: The tree whose pmc_core is measured: this one, or ``--tree DIR`` (the subprocess of --base).
TREE = Path(sys.argv[sys.argv.index("--tree") + 1]) if "--tree" in sys.argv else BENCH.parent
sys.path[:0] = [str(TREE), str(BENCH)]  # that tree's pmc_core and app; bench_service

from pmc_core import PoseTrajectory, adept_cycle, motor_torques, schedule  # noqa: E402
from pmc_core.kinematics import inverse_kinematics  # noqa: E402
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


def interleaved(fns: dict[str, Callable[[], object]], repeat: int, min_time: float) -> dict:
    """Smallest wall time (s) of each function, called in turn ``repeat`` times (at least
    ``min_time`` s): a row and its baseline see the same load on the shared machine."""
    out = {k: float("inf") for k in fns}
    start, n = time.perf_counter(), 0
    for fn in fns.values():
        fn()  # warm
    while n < repeat or time.perf_counter() - start < min_time:
        for k, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            out[k] = min(out[k], time.perf_counter() - t0)
        n += 1
    return out


def library_times(repeat: int = 100, min_time: float = 1.0) -> dict[str, float]:
    """Best times (s) of the library calls of the first two rows, N = 1001."""
    tr = adept_cycle(1.0, N_SAMPLES)
    times, poses = tr.times.copy(), tr.poses.copy()
    return interleaved(
        {
            "schedule_new": lambda: schedule(
                PoseTrajectory(times, poses), critical_points="auto", basis="torque"
            ),
            "schedule_reused": lambda: schedule(tr, critical_points="auto", basis="torque"),
            "torques_new": lambda: motor_torques(PoseTrajectory(times, poses)),
            "ik": lambda: inverse_kinematics(poses),
        },
        repeat,
        min_time,
    )


def _library_rows(t: dict[str, float], tag: str = "") -> list[Row]:
    ms = {k: 1e3 * v for k, v in t.items()}
    return [
        Row(f"{tag}schedule(new PoseTrajectory), N=1001", ms["schedule_new"],
            "motor_torques(new)", ms["torques_new"], "<= 1.25x"),
        Row(f"{tag}schedule(reused trajectory), N=1001", ms["schedule_reused"],
            "motor_torques(new)", ms["torques_new"], "-"),
        Row(f"{tag}motor_torques(new PoseTrajectory)", ms["torques_new"],
            "inverse_kinematics", ms["ik"], "<= 3x"),
    ]  # fmt: skip


def _base_times(base: Path) -> dict[str, float]:
    """:func:`library_times` of the tree ``base``, in a subprocess of this script."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--tree", str(base), "--times-json"]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=base)
    return json.loads(out.stdout.strip().splitlines()[-1])


def schedule_rows(base: Path | None = None, rounds: int = 3) -> list[Row]:
    """The library rows; with ``base``, that tree's too, measured in alternating rounds and
    the best of each call over the rounds kept."""
    mine: dict[str, float] = {}
    theirs: dict[str, float] = {}
    for _ in range(rounds if base is not None else 1):
        if base is not None:
            for k, v in _base_times(base).items():
                theirs[k] = min(theirs.get(k, float("inf")), v)
        for k, v in library_times().items():
            mine[k] = min(mine.get(k, float("inf")), v)
    rows = _library_rows(theirs, "[base] ") if base is not None else []
    return rows + _library_rows(mine)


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


#: ``output`` of the setpoints row: 4 ms ticks, motor angles only, 6 decimals.
SETPOINTS_OUTPUT = {"period": 0.004, "fields": ["psi"], "decimals": 6}


def _library_call(what: str = "schedule") -> Callable[[], object]:
    """The library work a request does in process: ``schedule(PoseTrajectory(...))`` of the
    samples, and for ``setpoints`` also ``resample`` at the 4 ms ticks and ``setpoints_json``
    of the page (psi, 6 decimals)."""
    from pmc_core import resample
    from pmc_core.io.setpoints import setpoints_json

    tr = adept_cycle(1.0, N_SAMPLES)
    times, poses = tr.times.copy(), tr.poses.copy()
    if what == "schedule":
        return lambda: schedule(PoseTrajectory(times, poses))
    out = SETPOINTS_OUTPUT

    def setpoints() -> object:
        sp = resample(schedule(PoseTrajectory(times, poses)), period=out["period"])
        return setpoints_json(sp, fields=out["fields"], decimals=out["decimals"])

    return setpoints


def _library_p50(repeat: int = 200, what: str = "schedule") -> float:
    """p50 (s) of the library call a request makes (:func:`_library_call`)."""
    fn = _library_call(what)
    fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def _servers(base: Path | None) -> list[tuple[str, Path]]:
    """The trees whose service is measured: this one, and ``--base``'s (tagged)."""
    return [("", TREE)] + ([(" [base]", base)] if base is not None else [])


#: The HTTP rows: query, body's ``output``, library call, target (ratio to the library).
HTTP_CASES = (
    ("full", b"", None, "schedule", 1.5),
    ("include=summary", b"?include=summary", None, "schedule", 1.2),
    ("setpoints 4ms psi", b"?include=setpoints", SETPOINTS_OUTPUT, "setpoints", 1.2),
)


def http_rows(requests: int = 1000, base: Path | None = None) -> list[Row]:
    """p50 of ``POST /v1/schedule`` (one worker, raw-socket client) against the library
    call (:func:`_library_call`), measured alternately so that both see the same load on
    the machine; with ``base`` that tree's server too, in the same alternation."""
    import bench_service as bs

    body = bs.body_of(N_SAMPLES)
    doc = json.loads(body)
    servers = [(tag, *bs.start(workers=1, cwd=tree)) for tag, tree in _servers(base)]
    try:
        rows = []
        for what, query, output, lib_what, target in HTTP_CASES:
            data = body if output is None else json.dumps({**doc, "output": output}).encode()
            lat: dict[str, list[np.ndarray]] = {tag: [] for tag, _, _ in servers}
            lib = []
            for _ in range(5):  # interleaved: the same background load on all
                for tag, _, port in servers:
                    lat[tag].append(
                        bs.latencies(port, b"/v1/schedule" + query, data, requests // 5)
                    )
                lib.append(_library_p50(requests // 25, lib_what))
            ref = 1e3 * float(np.median(lib))
            for tag, _, _ in servers:
                all_lat = np.concatenate(lat[tag])
                p50 = 1e3 * float(np.median(all_lat))
                p99 = 1e3 * float(np.percentile(all_lat, 99))
                note = f"diff {p50 - ref:.2f} ms, p99 {p99:.2f} ms"
                baseline = "library call" if lib_what == "schedule" else "sched+resample+json"
                rows.append(
                    Row(f"POST {what}, p50, 1 worker{tag}", p50, baseline, ref,
                        f"<= {target:g}x", note)
                )  # fmt: skip
        return rows
    finally:
        for _, proc, _ in servers:
            bs.stop(proc)


_WRK_LATENCY = re.compile(r"^\s*(50|99)%\s+([\d.]+)(us|ms|s)\s*$", re.M)


def _wrk(wrk: str, script: str, url: str, seconds: float) -> tuple[float, float, str]:
    """wrk -t2 -c4 for ``seconds`` (after 2 s of warm-up): rate, p99 (ms), non-2xx."""
    cmd = [wrk, "-t2", "-c4", "-d2s", "-s", script, url]
    subprocess.run(cmd, capture_output=True, check=True)  # warm-up
    cmd[3] = f"-d{seconds:g}s"
    out = subprocess.run([*cmd, "--latency"], capture_output=True, text=True, check=True)
    rate = float(re.search(r"Requests/sec:\s+([\d.]+)", out.stdout).group(1))  # type: ignore[union-attr]
    scale = {"us": 1e-3, "ms": 1.0, "s": 1e3}
    lat = {q: float(v) * scale[u] for q, v, u in _WRK_LATENCY.findall(out.stdout)}
    errors = re.search(r"Non-2xx or 3xx responses: (\d+)", out.stdout)
    return rate, lat.get("99", float("nan")), f", {errors.group(1)} non-2xx" if errors else ""


def wrk_rows(seconds: float = 8.0, base: Path | None = None, rounds: int = 2) -> list[Row]:
    """Two workers, Debian's wrk with 4 connections (2 threads) posting the body, on the
    same 2 cores: ``include=summary``'s CPU-milliseconds per request (2 cores / rate)
    against the library call, and the efficiency rate x library time / 2 cores (the share
    of the cores that goes to the library's work; target >= 80 %); the full answer's rate
    and p99 in the note. Rates are the mean of ``rounds`` runs of ``seconds / rounds``, p99s
    the worst; with ``base`` the trees alternate, a fresh server each run."""
    import bench_service as bs

    wrk = shutil.which("wrk") or "/usr/bin/wrk"
    if not os.path.exists(wrk):
        return [Row("wrk: not installed", float("nan"), "-", float("nan"), "-")]
    rows = []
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
        runs: dict[str, list[tuple[float, float, str, float, float, str, float]]] = {}
        for _ in range(rounds):  # alternating: the same background load on each tree
            for tag, tree in _servers(base):
                proc, port = bs.start(workers=2, cwd=tree)
                try:
                    url = f"http://127.0.0.1:{port}/v1/schedule"
                    summary = _wrk(wrk, script, url + "?include=summary", seconds / rounds)
                    lib = 1e3 * _library_p50()
                    full = _wrk(wrk, script, url, seconds / rounds)
                finally:
                    bs.stop(proc)
                runs.setdefault(tag, []).append((*summary, *full, lib))
    for tag, got in runs.items():
        rate = float(np.mean([r[0] for r in got]))
        p99 = max(r[1] for r in got)
        full_rate = float(np.mean([r[3] for r in got]))
        full_p99 = max(r[4] for r in got)
        errors = "".join(r[2] + r[5] for r in got)
        lib = float(np.median([r[6] for r in got]))
        eff = rate * lib / 2e3
        note = (
            f"efficiency {100 * eff:.0f} % (>= 80 %): {rate:.0f} req/s, p99 {p99:.1f} ms"
            f"{errors}; full: {full_rate:.0f} req/s, p99 {full_p99:.1f} ms"
        )
        rows.append(
            Row(f"2 workers, wrk -c4, summary, CPU ms{tag}", 2e3 / rate, "library call",
                lib, "<= 1.25x", note)
        )  # fmt: skip
    return rows


#: The rows of the table, in order (others add theirs here).
ROWS: list[Callable[[], list[Row]]] = [schedule_rows, bound_rows, optimal_rows, http_rows, wrk_rows]


def profile_calls(top: int = 10, repeat: int = 300) -> str:
    """pyinstrument's top entries of ``schedule()`` and ``motor_torques()`` of a new
    trajectory (N = 1001), ``repeat`` calls each."""
    from pyinstrument import Profiler

    tr = adept_cycle(1.0, N_SAMPLES)
    times, poses = tr.times.copy(), tr.poses.copy()
    calls = {
        "schedule(new PoseTrajectory), torque, auto": lambda: schedule(
            PoseTrajectory(times, poses), critical_points="auto", basis="torque"
        ),
        "motor_torques(new PoseTrajectory)": lambda: motor_torques(PoseTrajectory(times, poses)),
    }
    text = []
    for name, fn in calls.items():
        fn()
        prof = Profiler(interval=5e-5)
        prof.start()
        for _ in range(repeat):
            fn()
        prof.stop()
        lines = prof.output_text(unicode=False, color=False).splitlines()
        body = [ln for ln in lines if ln.strip().startswith(("|", "`")) or ln[:1].isdigit()]
        text.append(f"pyinstrument, {repeat} x {name}, N={N_SAMPLES} ({TREE}):")
        text.append("\n".join(body[: top + 12]))
    return "\n".join(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--schedule-only", action="store_true", help="only the library rows")
    ap.add_argument("--http-only", action="store_true", help="only the service rows")
    ap.add_argument("--profile", action="store_true", help="print the profiles")
    ap.add_argument("--no-profile", action="store_true", help="no profiles")
    ap.add_argument("--base", type=Path, help="another checkout, measured in the same run")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds with --base")
    ap.add_argument("--tree", type=Path, help=argparse.SUPPRESS)  # read at import
    ap.add_argument("--times-json", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--profile-only", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    schedule(adept_cycle(1.0, N_SAMPLES))  # warm imports
    if args.times_json:  # the subprocess of --base
        print(json.dumps(library_times()))
        return
    if args.profile_only:
        print(profile_calls())
        return
    print(f"{'what':<44} {'ms':>9} {'baseline':<19} {'ms':>9} {'ratio':>7}  target / note")
    rows: list[Callable[[], list[Row]]] = [
        lambda: schedule_rows(args.base, args.rounds),
        *ROWS[1:-2],
        lambda: http_rows(base=args.base),
        lambda: wrk_rows(base=args.base),
    ]
    if args.schedule_only:
        rows = rows[:1]
    if args.http_only:
        rows = rows[-2:]
    for make in rows:
        for r in make():
            print(
                f"{r.what:<44} {r.value_ms:9.3f} {r.baseline:<19} {r.baseline_ms:9.3f} "
                f"{r.value_ms / r.baseline_ms:6.2f}x  {r.target} {r.note}"
            )
    full = not (args.schedule_only or args.http_only)
    if (args.profile or full) and not args.no_profile and not args.http_only:
        if args.base is not None:
            cmd = [sys.executable, str(Path(__file__).resolve()), "--tree", str(args.base)]
            out = subprocess.run(
                [*cmd, "--profile-only"], capture_output=True, text=True, check=True,
                cwd=args.base,
            )  # fmt: skip
            print("\n[base] " + out.stdout)
        print("\n" + profile_calls())


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
