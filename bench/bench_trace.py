"""What request ids, ``meta``, JSON logging and metrics cost per request (printed, not a test).

    .venv/bin/python bench/bench_trace.py [--requests 1500]

Two real ``python -m app`` servers (one worker each) run side by side: one as the Docker image
runs it (``PMC_LOG_FORMAT=json``, access log on, metrics on) and one with all of it switched
off (``PMC_TELEMETRY=false``, no access log). The same N = 1001 schedule (full answer) is sent
to both, alternating, on keep-alive raw-socket connections; the p50 difference is the cost of
ids, the access log line and the metrics (target <= 0.1 ms). ``meta`` is part of every answer
in both servers; its own cost is timed in-process (building and encoding it) and added.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import orjson

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "bench"))

from bench_service import Conn  # noqa: E402

from pmc_core import adept_cycle  # noqa: E402
from tests._server import start_server  # noqa: E402


def _start(env: dict[str, str], tag: str):
    log = Path(tempfile.gettempdir()) / f"pmc-bench-trace-{os.getpid()}-{tag}.log"
    return start_server([sys.executable, "-m", "app"], log, env=env), log


def _meta_cost(repeat: int = 20000) -> float:
    """µs to build and encode the ``meta`` of one schedule answer."""
    from app.services.common import answer_meta

    t0 = time.perf_counter()
    for _ in range(repeat):
        orjson.dumps(answer_meta(None, options={"basis": "torque", "gain": 1.0}))
    return (time.perf_counter() - t0) / repeat * 1e6


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--requests", type=int, default=1500)
    args = ap.parse_args()
    cycle = adept_cycle(samples=1001)
    body = orjson.dumps(
        {"trajectory": {"times": cycle.times, "poses": cycle.poses}},
        option=orjson.OPT_SERIALIZE_NUMPY,
    )
    on, on_log = _start(
        {"PMC_LOG_FORMAT": "json", "PMC_ACCESS_LOG": "true", "PMC_TELEMETRY": "true"}, "on"
    )
    off, _ = _start({"PMC_TELEMETRY": "false", "PMC_ACCESS_LOG": "false"}, "off")
    try:
        conns = {
            "on": Conn(int(on.url.rsplit(":", 1)[1])),
            "off": Conn(int(off.url.rsplit(":", 1)[1])),
        }
        times: dict[str, list[float]] = {"on": [], "off": []}
        for i in range(args.requests + 100):
            for name in ("on", "off") if i % 2 else ("off", "on"):
                t0 = time.perf_counter()
                status, _ = conns[name].request(b"POST", b"/v1/schedule", body)
                dt = time.perf_counter() - t0
                assert status == 200, status
                if i >= 100:  # warm-up
                    times[name].append(dt)
        p50 = {k: float(np.median(v)) * 1e3 for k, v in times.items()}
        p99 = {k: float(np.percentile(v, 99)) * 1e3 for k, v in times.items()}
        meta_us = _meta_cost()
        lines = sum(1 for _ in on_log.open())
    finally:
        on.stop()
        off.stop()
    cost = p50["on"] - p50["off"] + meta_us / 1e3
    print(f"N = 1001 schedule, full answer, {args.requests} requests each, alternating")
    print(f"  telemetry on  (json log, ids, metrics): p50 {p50['on']:.3f} ms  p99 {p99['on']:.3f} ms")
    print(f"  telemetry off                          : p50 {p50['off']:.3f} ms  p99 {p99['off']:.3f} ms")
    print(f"  meta (build + encode, in-process)      : {meta_us:.1f} us")
    print(f"  cost per request: {cost:.3f} ms (p50 difference + meta); target <= 0.1 ms "
          f"{'ok' if cost <= 0.1 else 'MISSED'}; ratio on/off {p50['on'] / p50['off']:.3f}")
    print(f"  log lines written by the telemetry-on server: {lines}")


if __name__ == "__main__":
    main()
