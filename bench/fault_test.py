"""Fault tests of the service (long versions; tests/reliability/test_faults.py runs short
ones). Loopback only; every server is started here and stopped at the end.

    python bench/fault_test.py                 # all three, long
    python bench/fault_test.py --only kill --load-seconds 30

1. ``kill``: ``uvicorn --workers 2`` under load; one worker gets SIGKILL. The supervisor
   must start a new one; the service must keep answering (errors only on the requests that
   were inside the killed worker), and the new worker must serve.
2. ``compute``: ``POST /v1/compare/toppra`` over its ``compute_limit`` answers 504 at the
   budget (the first request too, right after ``/readyz``: nothing is imported late), on an
   idle machine and with both cores loaded; the worker is idle afterwards (the solve
   stopped, it does not keep burning CPU), and ``/healthz`` and ``/v1/schedule`` answer at
   once.
3. ``disconnect``: clients that drop the connection mid-upload or mid-compute; the worker's
   RSS before and after (after a warm-up of the same traffic) and that it still answers.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import httpx
import orjson

sys.path.insert(0, str(Path(__file__).resolve().parent))
from load_test import (  # noqa: E402
    assert_loopback,
    children,
    reference_body,
    rss_mb,
    start_service,
)

from pmc_core import adept_cycle  # noqa: E402

JSON = {"content-type": "application/json"}


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process (s)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


# ----------------------------------------------------------------------------- 1. kill


async def _steady_load(
    url: str, body: bytes, stop: asyncio.Event, log: list[tuple[float, str]], concurrency: int = 4
) -> None:
    # no keep-alive: every request is a new connection, so both workers (and a new one)
    # get their share of the accepts
    limits = httpx.Limits(max_keepalive_connections=0)

    async def one() -> None:
        async with httpx.AsyncClient(base_url=url, timeout=30, limits=limits) as c:
            while not stop.is_set():
                sent = time.monotonic()  # logged with the send time: was it in flight?
                try:
                    r = await c.post("/v1/schedule?include=summary", content=body, headers=JSON)
                    log.append((sent, str(r.status_code)))
                except httpx.HTTPError as exc:
                    log.append((sent, type(exc).__name__))

    await asyncio.gather(*(one() for _ in range(concurrency)))


async def kill_worker_under_load(seconds: float = 20.0, workers: int = 2) -> dict[str, Any]:
    svc = start_service(workers)
    try:
        before = children(svc.process.pid)  # type: ignore[union-attr]
        workers_before = [p for p in before if rss_mb(p) > 50]  # the app processes
        body = reference_body()
        stop, log = asyncio.Event(), []
        task = asyncio.create_task(_steady_load(svc.url, body, stop, log))
        c0 = {p: cpu_seconds(p) for p in workers_before}
        await asyncio.sleep(seconds / 3)
        victim = max(workers_before, key=lambda p: cpu_seconds(p) - c0[p])  # the busiest
        t_kill = time.monotonic()
        os.kill(victim, signal.SIGKILL)
        new: list[int] = []
        replaced_after = None
        while time.monotonic() - t_kill < seconds:
            now = [p for p in children(svc.process.pid) if p not in before]  # type: ignore[union-attr]
            if now and replaced_after is None:
                new, replaced_after = now, time.monotonic() - t_kill
            await asyncio.sleep(0.1)
            if replaced_after is not None and time.monotonic() - t_kill > 2 * seconds / 3:
                break
        cpu_new_0 = cpu_seconds(new[0]) if new else 0.0
        await asyncio.sleep(3.0)  # the new worker takes its share of the load
        cpu_new_1 = cpu_seconds(new[0]) if new and Path(f"/proc/{new[0]}").exists() else 0.0
        stop.set()
        await task
        after_ok = []
        async with httpx.AsyncClient(base_url=svc.url, timeout=30) as c:
            for _ in range(40):
                r = await c.post("/v1/schedule?include=summary", content=body, headers=JSON)
                after_ok.append(r.status_code)
        fails = [(t - t_kill, s) for t, s in log if s != "200"]  # t: sent, from the kill
        return {
            "workers_before": workers_before,
            "killed": victim,
            "new_workers": new,
            "replaced_after_s": None if replaced_after is None else round(replaced_after, 2),
            "requests": len(log),
            "failed": len(fails),
            "failures": sorted({s for _, s in fails}),
            # when the failed requests were sent, relative to the kill (< 0: in flight then)
            "failures_sent_s": [
                round(min(t for t, _ in fails), 3),
                round(max(t for t, _ in fails), 3),
            ]
            if fails
            else None,
            "new_worker_cpu_s_under_load": round(cpu_new_1 - cpu_new_0, 2),
            "after_all_200": all(s == 200 for s in after_ok),
            "supervisor_alive": svc.process.poll() is None,  # type: ignore[union-attr]
        }
    finally:
        svc.stop()


# ----------------------------------------------------------------------------- 2. compute


def over_compute_limit(url: str, limit: float = 0.2) -> dict[str, Any]:
    """One comparison far over ``limit`` (N = 1001, 4000 gridpoints: ~3 s of work), timed
    from before the request is sent to its answer; then /healthz and a schedule."""
    tr = adept_cycle(samples=1001)
    body = orjson.dumps(
        {
            "trajectory": {"times": tr.times, "poses": tr.poses},
            "gridpoints": 4000,
            "compute_limit": limit,
        },
        option=orjson.OPT_SERIALIZE_NUMPY,
    )
    with httpx.Client(base_url=url, timeout=60) as c:
        t0 = time.perf_counter()
        r = c.post("/v1/compare/toppra", content=body, headers=JSON)
        seconds = time.perf_counter() - t0
        h0 = time.perf_counter()
        health = c.get("/healthz").status_code
        health_ms = (time.perf_counter() - h0) * 1e3
        s0 = time.perf_counter()
        sched = c.post("/v1/schedule?include=summary", content=reference_body(), headers=JSON)
        sched_ms = (time.perf_counter() - s0) * 1e3
    return {
        "status": r.status_code,
        "code": r.json().get("code"),
        "stage": r.json().get("detail", {}).get("stage"),
        "answer_s": round(seconds, 3),
        "limit_s": limit,
        "healthz": health,
        "healthz_ms": round(health_ms, 1),
        "schedule_after": sched.status_code,
        "schedule_after_ms": round(sched_ms, 1),
    }


@contextmanager
def cpu_load(processes: int = 2) -> Iterator[None]:
    """Both cores busy: ``processes`` Python processes spinning at the server's priority."""
    burners = [
        subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(processes)
    ]
    try:
        time.sleep(0.5)  # they run before the first request
        yield
    finally:
        for p in burners:
            p.kill()
            p.wait(5)


def compute_limit_fault(repeat: int = 5, load: bool = False, limit: float = 0.2) -> dict[str, Any]:
    """``repeat`` requests over the compute limit on a fresh server, the first one right after
    ``/readyz`` answers 200 (nothing may be left cold for it), with both cores loaded by
    :func:`cpu_load` when ``load``; then whether the worker idles (the solve stopped)."""
    svc = start_service(1)
    try:
        pid = svc.process.pid  # type: ignore[union-attr]
        with cpu_load() if load else nullcontext():
            runs = [over_compute_limit(svc.url, limit) for _ in range(repeat)]
        c0 = cpu_seconds(pid)
        time.sleep(2.0)
        idle_cpu = cpu_seconds(pid) - c0
        later = [r["answer_s"] for r in runs[1:]]
        return {
            "loaded": load,
            "limit_s": limit,
            "first_answer_s": runs[0]["answer_s"],
            "later_answer_s": [min(later), max(later)] if later else None,
            "runs": runs,
            "idle_cpu_s_in_2s_after": round(idle_cpu, 3),
            "rss_mb": round(rss_mb(pid), 1),
            "alive": svc.process.poll() is None,  # type: ignore[union-attr]
        }
    finally:
        svc.stop()


# ----------------------------------------------------------------------------- 3. disconnect


async def _drop(host: str, port: int, body: bytes, mode: str) -> None:
    reader, writer = await asyncio.open_connection(host, port)
    head = (
        f"POST /v1/schedule HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\n"
        f"Content-Length: {len(body)}\r\n\r\n"
    ).encode()
    if mode == "upload":  # half the body, then gone
        writer.write(head + body[: len(body) // 2])
    else:  # the whole request, gone before the answer (mid-compute)
        writer.write(head + body)
    await writer.drain()
    if mode == "compute":
        await asyncio.sleep(0.002)
    writer.transport.abort()  # RST, no FIN: the rudest disconnect


async def disconnect_clients(url: str, n: int, concurrency: int = 25) -> None:
    assert_loopback(url)
    parts = urlsplit(url)
    host, port = parts.hostname or "127.0.0.1", int(parts.port or 80)
    body = reference_body()
    sem = asyncio.Semaphore(concurrency)

    async def one(i: int) -> None:
        async with sem:
            try:
                await _drop(host, port, body, "upload" if i % 2 else "compute")
            except OSError:
                pass

    await asyncio.gather(*(one(i) for i in range(n)))


def _statuses(url: str) -> dict[str, int]:
    """Finished /v1/schedule requests by status, from /metrics (499: the client had gone
    before the computation, which was skipped)."""
    out: dict[str, int] = {}
    for line in httpx.get(f"{url}/metrics", timeout=30).text.splitlines():
        if line.startswith("pmc_http_requests_total") and '"/v1/schedule"' in line:
            status = line.split('status="', 1)[1].split('"', 1)[0]
            out[status] = out.get(status, 0) + int(float(line.rsplit(" ", 1)[1]))
    return out


def _finished(url: str) -> int:
    """Requests to /v1/schedule the worker has finished (any status), from /metrics; -1 while
    the worker is too busy with the burst to answer the scrape."""
    try:
        text = httpx.get(f"{url}/metrics", timeout=10).text
    except httpx.HTTPError:
        return -1
    return sum(
        int(float(line.rsplit(" ", 1)[1]))  # prometheus_client writes counts as 50.0
        for line in text.splitlines()
        if line.startswith("pmc_http_requests_total") and '"/v1/schedule"' in line
    )


def _burst(url: str, n: int) -> float:
    """``n`` disconnecting clients; returns once the worker has finished all ``n``."""
    done0 = _finished(url)
    t0 = time.perf_counter()
    asyncio.run(disconnect_clients(url, n))
    deadline = time.monotonic() + 120
    while _finished(url) < done0 + n and time.monotonic() < deadline:
        time.sleep(0.2)
    seconds = time.perf_counter() - t0
    time.sleep(1.0)
    return seconds


def disconnect_fault(n: int = 1000, bursts: int = 2) -> dict[str, Any]:
    """RSS after a warm-up burst of ``n`` and after each of ``bursts`` more bursts of ``n``.

    Half the clients leave mid-upload (the worker answers 400 to nobody), half right after
    sending (the worker computes the answer for nobody: there is no cancellation of a
    computation in the thread pool), so a burst briefly holds up to ``n/2`` requests. The
    first burst raises the allocator's high-water mark once (thread-pool arenas, buffers);
    a leak shows as RSS growing burst after burst.
    """
    svc = start_service(1)
    try:
        pid = svc.process.pid  # type: ignore[union-attr]
        body = reference_body()
        with httpx.Client(base_url=svc.url, timeout=30) as c:
            for _ in range(50):
                c.post("/v1/schedule", content=body, headers=JSON)
        rss_idle = rss_mb(pid)
        _burst(svc.url, n)  # warm-up: same traffic
        rss0 = rss_mb(pid)
        after, seconds = [], []
        for _ in range(bursts):
            seconds.append(round(_burst(svc.url, n), 1))
            after.append(round(rss_mb(pid), 1))
        with httpx.Client(base_url=svc.url, timeout=30) as c:
            ok = c.post("/v1/schedule", content=body, headers=JSON).status_code
            health = c.get("/healthz").status_code
        return {
            "statuses": _statuses(svc.url),
            "clients_per_burst": n,
            "bursts_measured": bursts,
            "burst_seconds": seconds,
            "rss_idle_mb": round(rss_idle, 1),
            "rss_after_warmup_mb": round(rss0, 1),
            "rss_after_bursts_mb": after,
            "rss_drift_mb": round(after[-1] - rss0, 1),
            "rss_growth_over_idle_mb": round(after[-1] - rss_idle, 1),
            "schedule_after": ok,
            "healthz_after": health,
            "alive": svc.process.poll() is None,
        }  # type: ignore[union-attr]
    finally:
        svc.stop()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--only", choices=["kill", "compute", "disconnect"])
    ap.add_argument("--load-seconds", type=float, default=30.0)
    ap.add_argument("--clients", type=int, default=1000)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    out: dict[str, Any] = {}
    if args.only in (None, "kill"):
        out["kill"] = asyncio.run(kill_worker_under_load(args.load_seconds))
        print("kill:", json.dumps(out["kill"]), flush=True)
    if args.only in (None, "compute"):
        for load in (False, True):
            key = "compute_loaded" if load else "compute"
            out[key] = compute_limit_fault(load=load)
            print(f"{key}:", json.dumps(out[key]), flush=True)
    if args.only in (None, "disconnect"):
        out["disconnect"] = disconnect_fault(args.clients)
        print("disconnect:", json.dumps(out["disconnect"]), flush=True)
    if args.json:
        args.json.write_text(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
