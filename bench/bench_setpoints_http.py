"""Setpoints over HTTP: the answer a PLC fetches, its size and its latency on a real uvicorn.

    .venv/bin/python bench/bench_setpoints_http.py [--requests 30]

The request: the 1 Hz Adept cycle (N = 1001, library defaults: basis "torque", automatic
critical points) with ``output = {"period": 0.004, "fields": ["psi"], "decimals": 6}``
(251 ticks) and ``?include=setpoints``. Printed:

1. the answer sizes in bytes, JSON and the cam table (``Accept: text/csv``), against the
   target of 20 kB each (a CODESYS HTTP client buffers 20 kB by default);
2. the HTTP p50 / p99 of that request (JSON and CSV), one uvicorn worker, sequential
   keep-alive requests, next to the baseline measured in the same run: the library calls
   alone (``schedule``, ``resample``, ``setpoints_json`` + orjson / ``to_cam_csv``), so that
   the ratio is what the service adds (parsing 1001 poses, validation, HTTP).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import httpx
import numpy as np
import orjson

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pmc_core import PoseTrajectory, adept_cycle, resample, schedule  # noqa: E402
from pmc_core.io import setpoints_json, to_cam_csv  # noqa: E402
from tests._server import start_server  # noqa: E402

#: Target for each answer (bytes).
TARGET_BYTES = 20_000
OUTPUT = {"period": 0.004, "fields": ["psi"], "decimals": 6}
PATH = "/v1/schedule?include=setpoints"


def _times(fn: Callable[[], object], n: int) -> np.ndarray:
    fn()  # warm: first-use imports (scipy.interpolate), caches
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return np.asarray(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=30, help="timed requests per row")
    args = ap.parse_args()

    cycle = adept_cycle(frequency=1.0, samples=1001)
    body = {
        "trajectory": {"times": cycle.times.tolist(), "poses": cycle.poses.tolist()},
        "output": OUTPUT,
    }
    data = orjson.dumps(body)

    def library(csv: bool) -> Callable[[], object]:
        def run() -> object:
            tr = PoseTrajectory(np.asarray(body["trajectory"]["times"]),
                                np.asarray(body["trajectory"]["poses"]))  # fmt: skip
            sp = resample(schedule(tr), period=0.004)
            if csv:
                return to_cam_csv(sp, fields=["psi"], decimals=6).encode()
            return orjson.dumps(
                setpoints_json(sp, fields=["psi"], decimals=6), option=orjson.OPT_SERIALIZE_NUMPY
            )

        return run

    log = Path(tempfile.gettempdir()) / f"pmc-bench-setpoints-{os.getpid()}.log"
    srv = start_server(
        [sys.executable, "-m", "app"], log, env={"PMC_LOG_LEVEL": "warning", "WORKERS": "1"}
    )
    rows = []
    try:
        with httpx.Client(base_url=srv.url, timeout=60) as c:
            heads = {
                "json": {"content-type": "application/json", "accept": "application/json"},
                "csv": {"content-type": "application/json", "accept": "text/csv"},
            }
            sizes = {}
            for kind, h in heads.items():
                r = c.post(PATH, content=data, headers=h)
                assert r.status_code == 200, r.text[:300]
                sizes[kind] = len(r.content)
            print("answer sizes, 1 Hz Adept cycle (N = 1001), period 4 ms (251 ticks), "
                  "fields=['psi'], decimals 6, include=setpoints:")  # fmt: skip
            for kind, n in sizes.items():
                ok = "ok" if n <= TARGET_BYTES else "OVER"
                print(f"  {kind:4s} {n:7d} bytes   target <= {TARGET_BYTES}  {ok}")
            for kind, h in heads.items():
                lib = _times(library(kind == "csv"), args.requests)
                http = _times(lambda h=h: c.post(PATH, content=data, headers=h), args.requests)
                rows.append((kind, lib, http))
    finally:
        srv.stop()
    print(f"latency, 1 uvicorn worker, sequential keep-alive, {args.requests} requests:")
    for kind, lib, http in rows:
        p50, p99 = np.percentile(http, [50, 99]) * 1e3
        l50 = statistics.median(lib) * 1e3
        print(f"  {kind:4s} HTTP p50 {p50:7.2f} ms  p99 {p99:7.2f} ms   library alone "
              f"p50 {l50:7.2f} ms   HTTP / library {p50 / l50:5.2f}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
