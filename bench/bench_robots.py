"""Benchmark: ``POST /v1/schedule`` with a stored robot profile's name against the same
robot as inline overrides, in the same run, through a real uvicorn (printed, not a test).

    .venv/bin/python bench/bench_robots.py [--requests 400] [--database sqlite|postgresql|both]

The reference Adept cycle (N = 1001), library defaults, full answer; one worker, sequential
keep-alive requests, the three kinds interleaved (inline, ``"cell-7"``, ``"cell-7@1"``) so
that drift of the machine hits all alike. Prints the p50 of each and the difference; target:
the name costs at most 0.3 ms more (the worker caches revisions; a request by name makes one
indexed lookup of the latest revision number, a pinned one none).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from contextlib import ExitStack
from pathlib import Path

import httpx
import numpy as np
import orjson

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests"))

from _postgres import postgres_server  # noqa: E402

from pmc_core import adept_cycle  # noqa: E402
from tests._server import start_uvicorn  # noqa: E402

TARGET_MS = 0.3
OVERRIDES = {"tau_max": 8.0, "payload": 0.35, "m_arm": 1.7, "b_motor": 3.1e-4}


def run(url: str, requests: int) -> dict[str, np.ndarray]:
    tr = adept_cycle(samples=1001)
    base = {"trajectory": {"times": tr.times.tolist(), "poses": tr.poses.tolist()}}
    bodies = {
        "inline": orjson.dumps({**base, "robot": OVERRIDES}),
        "name": orjson.dumps({**base, "robot": "cell-7"}),
        "name@rev": orjson.dumps({**base, "robot": "cell-7@1"}),
    }
    times: dict[str, list[float]] = {k: [] for k in bodies}
    headers = {"content-type": "application/json"}
    with httpx.Client(base_url=url, timeout=60) as c:
        r = c.put("/v1/robots/cell-7", json={"parameters": OVERRIDES})
        assert r.status_code == 201, r.text
        answers = {k: c.post("/v1/schedule", content=b, headers=headers) for k, b in bodies.items()}
        peaks = {k: a.json()["peaks"] for k, a in answers.items()}
        assert peaks["inline"] == peaks["name"] == peaks["name@rev"], "answers differ"
        for _ in range(30):  # warm-up
            for b in bodies.values():
                c.post("/v1/schedule", content=b, headers=headers)
        for _ in range(requests):
            for k, b in bodies.items():
                t0 = time.perf_counter()
                resp = c.post("/v1/schedule", content=b, headers=headers)
                times[k].append((time.perf_counter() - t0) * 1e3)
                assert resp.status_code == 200
    return {k: np.array(v) for k, v in times.items()}


def report(label: str, times: dict[str, np.ndarray]) -> bool:
    p50 = {k: float(np.median(v)) for k, v in times.items()}
    print(f"{label}: /v1/schedule N=1001, {len(times['inline'])} requests of each kind")
    for k, v in p50.items():
        print(f"  {k:9s} p50 {v:7.3f} ms   p90 {float(np.percentile(times[k], 90)):7.3f} ms")
    ok = True
    for k in ("name", "name@rev"):
        diff = p50[k] - p50["inline"]
        verdict = "ok" if diff <= TARGET_MS else "OVER"
        ok &= diff <= TARGET_MS
        print(f"  {k} - inline: {diff:+.3f} ms (target <= {TARGET_MS} ms) {verdict}")
    return ok


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=400)
    ap.add_argument("--database", choices=["sqlite", "postgresql", "both"], default="both")
    args = ap.parse_args()
    ok = True
    with ExitStack() as stack:
        tmp = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="pmc-bench-")))
        urls: dict[str, str] = {}
        if args.database in ("sqlite", "both"):
            urls["sqlite"] = f"sqlite:///{tmp / 'bench.sqlite3'}"
        if args.database in ("postgresql", "both"):
            try:
                urls["postgresql"] = stack.enter_context(postgres_server()).url()
            except RuntimeError as exc:
                print(f"postgresql: skipped ({exc})")
        for label, db in urls.items():
            srv = start_uvicorn(tmp / f"{label}.log", env={"PMC_DATABASE_URL": db})
            try:
                ok &= report(label, run(srv.url, args.requests))
            finally:
                srv.stop()
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
