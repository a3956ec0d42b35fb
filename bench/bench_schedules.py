"""Stored schedules over HTTP: store once, then read the cam table a page at a time.

    .venv/bin/python bench/bench_schedules.py [--requests 300]

One real uvicorn worker on loopback, sequential keep-alive requests. The schedule: the
paper's Adept cycle as a motion (``pick_place``, N = 1001, 1 s) with the optimal C_t and the
4 ms setpoints of the motor angles, 6 decimals. Printed, in one run:

1. ``POST /v1/schedules`` (computes and stores; the optimal C_t's solve is most of it), and
   the same POST again (found by its id: nothing computed);
2. the p50 / p99 of ``GET /v1/schedules/{id}/setpoints?max_bytes=20000`` over its pages, as
   the cam table (``Accept: text/csv``) and as JSON: target <= 5 % of the POST and <= 2 ms;
3. the baseline: the stateless ``POST /v1/schedule?include=setpoints`` of the same body with
   the automatic C_t, asking for the same page (``output.offset``/``limit``): a stored page
   must be no slower;
4. the stored size of the schedule (its result, bytes).

The page rows are measured twice: with httpx (a Python client; ~1 ms of each request is its
own) and with :mod:`bench_service`'s raw-socket client (what a PLC's few lines of HTTP do),
each beside ``GET /healthz`` through the same client, the floor of any request.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import httpx
import numpy as np
import orjson

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO), str(REPO / "bench")]

from bench_service import Conn  # noqa: E402

from app.schemas.motion import EXAMPLE_PICK_PLACE  # noqa: E402
from tests._server import start_uvicorn  # noqa: E402

OUTPUT = {"period": 0.004, "fields": ["psi"], "decimals": 6}
BODY = {**EXAMPLE_PICK_PLACE, "critical_points": "optimal", "output": OUTPUT}
JSON = {"content-type": "application/json"}
MAX_BYTES = 20000


def _timed(c: httpx.Client, method: str, url: str, n: int, **kw: object) -> np.ndarray:
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        r = c.request(method, url, **kw)  # type: ignore[arg-type]
        out.append(time.perf_counter() - t0)
        assert r.status_code in (200, 201), r.text[:300]
    return np.asarray(out) * 1e3


def _raw(port: int, url: str, n: int) -> dict[str, np.ndarray]:
    """p50 series (ms) of the page (CSV, JSON) and /healthz by the raw-socket client,
    interleaved so that all three see the same load."""
    conn = Conn(port)
    asks = {"csv": (url.encode(), b"Accept: text/csv\r\n"), "json": (url.encode(), b""),
            "healthz": (b"/healthz", b"")}  # fmt: skip
    out: dict[str, list[float]] = {k: [] for k in asks}
    try:
        for _ in range(n):
            for name, (path, headers) in asks.items():
                t0 = time.perf_counter()
                status, _ = conn.request(b"GET", path, headers=headers)
                out[name].append(time.perf_counter() - t0)
                assert status == 200, status
    finally:
        conn.close()
    return {k: np.asarray(v) * 1e3 for k, v in out.items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=300, help="timed requests per row")
    args = ap.parse_args()
    data = Path(tempfile.mkdtemp(prefix="pmc-bench-schedules-"))
    srv = start_uvicorn(data / "server.log", env={"PMC_DATA_DIR": str(data)})
    try:
        with httpx.Client(base_url=srv.url, timeout=120) as c:
            t0 = time.perf_counter()
            created = c.post("/v1/schedules", content=orjson.dumps(BODY), headers=JSON)
            post_ms = (time.perf_counter() - t0) * 1e3
            assert created.status_code == 201, created.text
            sid = created.json()["id"]
            again = _timed(c, "POST", "/v1/schedules", 20, content=orjson.dumps(BODY),
                           headers=JSON)  # fmt: skip
            url = f"/v1/schedules/{sid}/setpoints?max_bytes={MAX_BYTES}"
            first = c.get(url, headers={"accept": "text/csv"})
            count = int(next(x for x in first.text.splitlines()
                             if x.startswith("# page.count:")).split(": ")[1])  # fmt: skip
            csv_ms = _timed(c, "GET", url, args.requests, headers={"accept": "text/csv"})
            json_ms = _timed(c, "GET", url, args.requests)
            auto = {**BODY, "critical_points": "auto", "output": {**OUTPUT, "limit": count}}
            stateless = _timed(c, "POST", "/v1/schedule?include=setpoints", args.requests,
                               content=orjson.dumps(auto), headers=JSON)  # fmt: skip
            stored = c.get(f"/v1/schedules/{sid}").json()
            health = _timed(c, "GET", "/healthz", args.requests)
        raw = _raw(int(srv.url.rsplit(":", 1)[1]), url, args.requests)
    finally:
        srv.stop()
    p50 = {k: statistics.median(v) for k, v in
           (("csv", csv_ms), ("json", json_ms), ("stateless", stateless))}  # fmt: skip
    print(f"POST /v1/schedules (optimal C_t, N = 1001): {post_ms:.1f} ms; the same again "
          f"(stored before, 200): p50 {statistics.median(again):.2f} ms")  # fmt: skip
    print(f"a page at 4 ms, max_bytes {MAX_BYTES}: {count} ticks of 251, "
          f"{len(first.content)} bytes")  # fmt: skip
    print(f"{'GET page':<36}{'p50 ms':>9}{'p99 ms':>9}{'/ POST':>9}{'/ stateless':>13}")
    for name, series in (("cam table (text/csv)", csv_ms), ("JSON", json_ms)):
        key = "csv" if name.startswith("cam") else "json"
        print(
            f"{name:<36}{p50[key]:>9.3f}{np.percentile(series, 99):>9.3f}"
            f"{p50[key] / post_ms:>9.4f}{p50[key] / p50['stateless']:>13.3f}"
        )
    print(f"{'stateless POST /v1/schedule (auto)':<36}{p50['stateless']:>9.3f}"
          f"{np.percentile(stateless, 99):>9.3f}")  # fmt: skip
    print(f"{'GET /healthz (the floor)':<36}{statistics.median(health):>9.3f}"
          f"{np.percentile(health, 99):>9.3f}")  # fmt: skip
    print("raw-socket client:")
    for name in ("csv", "json", "healthz"):
        print(f"  {name:<34}{statistics.median(raw[name]):>9.3f}"
              f"{np.percentile(raw[name], 99):>9.3f}"
              f"{statistics.median(raw[name]) / post_ms:>9.4f}")  # fmt: skip
    raw_worst = max(statistics.median(raw["csv"]), statistics.median(raw["json"]))
    print(
        f"raw-socket page p50 <= 2 ms: {'met' if raw_worst <= 2.0 else 'missed'} "
        f"({raw_worst:.3f} ms; /healthz {statistics.median(raw['healthz']):.3f} ms)"
    )
    worst = max(p50["csv"], p50["json"])
    print(f"targets: page <= 5 % of the POST: {'met' if worst <= 0.05 * post_ms else 'missed'} "
          f"({100 * worst / post_ms:.2f} %); httpx <= 2 ms: {'met' if worst <= 2.0 else 'missed'}; "
          f"no slower than the stateless page: "
          f"{'met' if worst <= p50['stateless'] else 'missed'}")  # fmt: skip
    print(f"stored result: {stored['result_bytes']} bytes "
          f"({stored['result_bytes'] / 1001:.0f} per sample)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
