"""Load test of POST /v1/schedule with the reference cycle: loopback only, stops by itself.

    python bench/load_test.py                    # 60 s clean + 60 s with 10 % malformed
    python bench/load_test.py --duration 10 --phases clean
    python bench/load_test.py --url http://127.0.0.1:8000   # an already running service

Without ``--url`` it starts ``uvicorn --workers 2`` on a free 127.0.0.1 port and stops it at
the end. An asyncio loop of ``--concurrency`` httpx clients posts the Adept cycle (N = 1001,
the full answer) for ``--duration`` seconds; the second phase replaces a seeded 10 % of the
requests by malformed ones (invalid JSON, non-UTF-8, wrong shapes, unreachable poses, NaN,
wrong types, unknown fields, a 10**30 query value, a wrong content type). Printed: req/s,
p50/p90/p99/max latency, errors, the status counts; the valid requests of the mixed phase are
reported on their own, so "unaffected" can be read off against the clean phase.
"""

from __future__ import annotations

import argparse
import asyncio
import ipaddress
import json
import os
import random
import signal
import subprocess
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import httpx
import numpy as np
import orjson

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pmc_core import adept_cycle  # noqa: E402
from tests._server import start_uvicorn  # noqa: E402

# ----------------------------------------------------------------------------- the server


def assert_loopback(url: str) -> None:
    """Refuse anything but 127.0.0.0/8 or ::1: this script must never load another host."""
    host = urlsplit(url).hostname or ""
    if host == "localhost":
        return
    if not ipaddress.ip_address(host).is_loopback:
        raise SystemExit(f"refusing to send load to {host}: loopback addresses only")


@dataclass
class Service:
    process: subprocess.Popen[bytes] | None
    url: str
    log: Path | None = None

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)


def start_service(
    workers: int = 2,
    env: dict[str, str] | None = None,
    log: Path | None = None,
    timeout: float = 90.0,
) -> Service:
    """``uvicorn --factory app.main:create_app --workers N`` on 127.0.0.1, ready (the
    start-and-wait code of the tests, :func:`tests._server.start_uvicorn`)."""
    log = log or Path(f"/tmp/pmc-load-{os.getpid()}-{time.monotonic_ns()}.log")
    srv = start_uvicorn(log, workers=workers, env=env, timeout=timeout)
    return Service(srv.process, srv.url, srv.log)


def children(pid: int) -> list[int]:
    """Child processes of ``pid`` (the uvicorn workers of a supervisor)."""
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(d.name))
    return sorted(out)


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


# ----------------------------------------------------------------------------- requests

JSON = {"content-type": "application/json"}


def reference_body() -> bytes:
    tr = adept_cycle()  # N = 1001, 1 Hz: the reference cycle
    return orjson.dumps(
        {"trajectory": {"times": tr.times, "poses": tr.poses}}, option=orjson.OPT_SERIALIZE_NUMPY
    )


def malformed_requests() -> list[tuple[str, str, bytes, dict[str, str]]]:
    """(name, path, body, headers) of bad requests; every one must get a 4xx."""
    tr = adept_cycle(samples=21)
    good = {"times": tr.times.tolist(), "poses": tr.poses.tolist()}
    far = {"times": good["times"], "poses": [[2.0, 2.0, 2.0, 0.0]] * 21}
    back = {"times": good["times"][::-1], "poses": good["poses"]}
    d = orjson.dumps
    return [
        ("invalid_json", "/v1/schedule", b'{"trajectory": {"times": [0, 1', JSON),
        ("not_utf8", "/v1/schedule", b"\xff\xfe{\x00", JSON),
        (
            "nan_pose",
            "/v1/schedule",
            d(good).replace(b"[0.15,", b"[NaN,", 1).join([b'{"trajectory": ', b"}"]),
            JSON,
        ),
        (
            "short_rows",
            "/v1/schedule",
            d({"trajectory": {"times": good["times"], "poses": [[0.1, 0.2]] * 21}}),
            JSON,
        ),
        ("unreachable", "/v1/schedule", d({"trajectory": far}), JSON),
        ("times_backwards", "/v1/schedule", d({"trajectory": back}), JSON),
        ("bool_as_number", "/v1/schedule", d({"trajectory": good, "payload": False}), JSON),
        ("unknown_field", "/v1/schedule", d({"trajectory": good, "colour": "red"}), JSON),
        ("unknown_robot", "/v1/schedule", d({"trajectory": good, "robot": {"zz": 1}}), JSON),
        ("missing", "/v1/schedule", b"{}", JSON),
        ("text_plain", "/v1/schedule", d({"trajectory": good}), {"content-type": "text/plain"}),
        ("huge_query", "/v1/trajectories/adept?samples=1000000000000000000000000000000", b"", {}),
    ]


@dataclass
class Stats:
    latencies: list[float] = field(default_factory=list)
    statuses: Counter[str] = field(default_factory=Counter)
    errors: Counter[str] = field(default_factory=Counter)

    def summary(self, seconds: float) -> dict[str, Any]:
        lat = np.array(self.latencies) * 1e3
        n = int(lat.size)
        pct = (lambda q: round(float(np.percentile(lat, q)), 2)) if n else (lambda q: None)
        return {
            "requests": n,
            "req_per_s": round(n / seconds, 1) if seconds else None,
            "p50_ms": pct(50),
            "p90_ms": pct(90),
            "p99_ms": pct(99),
            "max_ms": round(float(lat.max()), 2) if n else None,
            "statuses": dict(sorted(self.statuses.items())),
            "errors": dict(self.errors),
        }


async def _client(
    url: str,
    deadline: float,
    body: bytes,
    bad: list[Any],
    share: float,
    rng: random.Random,
    valid: Stats,
    malformed: Stats,
    timeout: float,
) -> None:
    async with httpx.AsyncClient(base_url=url, timeout=timeout) as client:
        while time.perf_counter() < deadline:
            is_bad = share > 0 and rng.random() < share
            if is_bad:
                name, path, content, headers = rng.choice(bad)
                method = "GET" if path.startswith("/v1/trajectories") else "POST"
            else:
                name, path, content, headers, method = "valid", "/v1/schedule", body, JSON, "POST"
            stats = malformed if is_bad else valid
            t0 = time.perf_counter()
            try:
                r = await client.request(method, path, content=content or None, headers=headers)
                await r.aread()
                dt = time.perf_counter() - t0
                stats.latencies.append(dt)
                stats.statuses[str(r.status_code)] += 1
                ok = (r.status_code == 200) if not is_bad else (400 <= r.status_code < 500)
                if not ok:
                    stats.errors[f"{name}:{r.status_code}"] += 1
            except httpx.HTTPError as exc:
                stats.errors[f"{name}:{type(exc).__name__}"] += 1


async def load(
    url: str, seconds: float, concurrency: int, share: float, seed: int, timeout: float = 30.0
) -> dict[str, Any]:
    assert_loopback(url)
    body, bad = reference_body(), malformed_requests()
    valid, malformed = Stats(), Stats()
    deadline = time.perf_counter() + seconds
    t0 = time.perf_counter()
    await asyncio.gather(
        *(
            _client(
                url, deadline, body, bad, share, random.Random(seed + i), valid, malformed, timeout
            )
            for i in range(concurrency)
        )
    )
    wall = time.perf_counter() - t0
    out = {
        "seconds": round(wall, 1),
        "concurrency": concurrency,
        "malformed_share": share,
        "valid": valid.summary(wall),
    }
    if share > 0:
        out["malformed"] = malformed.summary(wall)
        total = len(valid.latencies) + len(malformed.latencies)
        out["total_req_per_s"] = round(total / wall, 1)
    fives = sum(n for st in (valid, malformed) for s, n in st.statuses.items() if s.startswith("5"))
    out["5xx"] = fives
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--url", help="a running service on loopback (default: start one)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--duration", type=float, default=60.0, help="seconds per phase")
    ap.add_argument("--concurrency", type=int, default=8)
    ap.add_argument("--malformed", type=float, default=0.10)
    ap.add_argument("--phases", default="clean,mixed")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", type=Path, help="also write the results here")
    args = ap.parse_args(argv)
    svc = Service(None, args.url) if args.url else start_service(args.workers)
    assert_loopback(svc.url)
    results: dict[str, Any] = {"url": svc.url, "workers": args.workers if not args.url else None}
    try:
        pids = children(svc.process.pid) if svc.process else []
        for phase in args.phases.split(","):
            share = 0.0 if phase == "clean" else args.malformed
            asyncio.run(load(svc.url, 2.0, args.concurrency, share, args.seed))  # warm-up
            res = asyncio.run(load(svc.url, args.duration, args.concurrency, share, args.seed))
            results[phase] = res
            print(f"{phase}: {json.dumps(res)}", flush=True)
        if pids:
            results["worker_rss_mb"] = {
                p: round(rss_mb(p), 1) for p in pids if Path(f"/proc/{p}").exists()
            }
    finally:
        svc.stop()
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    failed = any(results[p]["5xx"] or results[p]["valid"]["errors"] for p in args.phases.split(","))
    print(json.dumps(results, indent=2))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
