"""Benchmark of the HTTP service through a real uvicorn on loopback (printed, not a test).

    .venv/bin/python bench/bench_service.py [--seconds 5] [--requests 1000]

Measures, with the library's defaults (basis "torque", full answer) on the reference Adept
cycle (N = 1001):

1. one worker, sequential keep-alive requests: p50 / p99 latency (targets 5 ms / 15 ms),
   the same for ``include=summary``, and the library call alone for comparison;
2. two workers (``WORKERS=2``), several concurrent keep-alive clients: requests per second
   (target >= 300);
3. the resident memory of the one-worker process when idle, after the load (target
   <= 200 MB) and its peak after the large request;
4. N = 100 000 samples: latency of one request (target <= 1 s).

The client is a minimal raw-socket HTTP/1.1 client, so that little of the machine's CPU goes
to the load generator (the server and the client share the same cores).
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import orjson

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pmc_core import PoseTrajectory, adept_cycle, schedule  # noqa: E402
from tests._server import start_server  # noqa: E402


def start(workers: int, cwd: Path = REPO) -> tuple[subprocess.Popen[bytes], int]:
    """``python -m app`` (what ``make run`` runs) with ``WORKERS``, ready, in ``cwd`` (this
    tree, or another checkout to compare with); the tests' start-and-wait code
    (:func:`tests._server.start_server`)."""
    log = Path(tempfile.gettempdir()) / f"pmc-bench-{os.getpid()}-{workers}.log"
    srv = start_server(
        [sys.executable, "-m", "app"],
        log,
        cwd=cwd,
        workers=workers,
        env={"WORKERS": str(workers), "PMC_LOG_LEVEL": "warning"},
    )
    return srv.process, int(srv.url.rsplit(":", 1)[1])


def stop(proc: subprocess.Popen[bytes]) -> None:
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(20)
    except subprocess.TimeoutExpired:
        proc.kill()


class Conn:
    """One keep-alive HTTP/1.1 connection."""

    def __init__(self, port: int) -> None:
        self.sock = socket.create_connection(("127.0.0.1", port))
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = b""

    def request(
        self, method: bytes, path: bytes, body: bytes = b"", headers: bytes = b""
    ) -> tuple[int, bytes]:
        """One request (``headers``: more header lines, each ending in CRLF)."""
        head = (
            method
            + b" "
            + path
            + b" HTTP/1.1\r\nHost: bench\r\n"
            + headers
            + b"Content-Type: application/json\r\nContent-Length: "
            + str(len(body)).encode()
            + b"\r\n\r\n"
        )
        self.sock.sendall(head + body)
        while b"\r\n\r\n" not in self.buf:
            chunk = self.sock.recv(1 << 20)
            if not chunk:
                raise OSError("connection closed")
            self.buf += chunk
        header, self.buf = self.buf.split(b"\r\n\r\n", 1)
        status = int(header.split(b" ", 2)[1])
        length = 0
        for line in header.split(b"\r\n")[1:]:
            k, _, v = line.partition(b":")
            if k.strip().lower() == b"content-length":
                length = int(v)
        parts = [self.buf]
        have = len(self.buf)
        while have < length:
            chunk = self.sock.recv(max(1 << 20, length - have))
            if not chunk:
                raise OSError("connection closed")
            parts.append(chunk)
            have += len(chunk)
        data = b"".join(parts)
        body_out, self.buf = data[:length], data[length:]
        return status, body_out

    def close(self) -> None:
        self.sock.close()


def body_of(samples: int) -> bytes:
    tr = adept_cycle(samples=samples)
    return orjson.dumps(
        {"trajectory": {"times": tr.times, "poses": tr.poses}}, option=orjson.OPT_SERIALIZE_NUMPY
    )


def latencies(port: int, path: bytes, body: bytes, n: int) -> np.ndarray:
    c = Conn(port)
    for _ in range(20):  # warm-up
        c.request(b"POST", path, body)
    out = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter()
        status, _ = c.request(b"POST", path, body)
        out[i] = time.perf_counter() - t0
        assert status == 200, status
    c.close()
    return out


def _client(port: int, path: bytes, body: bytes, seconds: float, q: mp.Queue) -> None:
    c = Conn(port)
    c.request(b"POST", path, body)
    n = 0
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        status, _ = c.request(b"POST", path, body)
        assert status == 200
        n += 1
    c.close()
    q.put(n)


def throughput(
    port: int, body: bytes, clients: int, seconds: float, path: bytes = b"/v1/schedule"
) -> float:
    q: mp.Queue = mp.Queue()
    procs = [
        mp.Process(target=_client, args=(port, path, body, seconds, q)) for _ in range(clients)
    ]
    t0 = time.perf_counter()
    for p in procs:
        p.start()
    total = sum(q.get() for _ in procs)
    for p in procs:
        p.join()
    return total / (time.perf_counter() - t0 - 0.0)


def rss_mb(pid: int) -> tuple[float, float]:
    fields = {}
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        k, _, v = line.partition(":")
        fields[k] = v.strip()
    return int(fields["VmRSS"].split()[0]) / 1024, int(fields["VmHWM"].split()[0]) / 1024


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=1000)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--clients", type=int, default=4)
    args = ap.parse_args()

    body = body_of(1001)
    big = body_of(100_000)
    tr = adept_cycle()
    lib = []
    for _ in range(50):
        t0 = time.perf_counter()
        schedule(PoseTrajectory(tr.times, tr.poses))  # fresh: no cached derivatives
        lib.append(time.perf_counter() - t0)
    print(
        f"service benchmark, {os.cpu_count()} CPUs; N = 1001 Adept cycle, library defaults "
        f"(basis torque); body {len(body) / 1e3:.0f} kB"
    )
    print(f"  library schedule() alone       p50 {1e3 * np.median(lib):7.2f} ms")

    proc, port = start(workers=1)
    try:
        idle, _ = rss_mb(proc.pid)
        print(f"  1 worker RSS idle (ready)      {idle:7.1f} MB")
        lat = latencies(port, b"/v1/schedule", body, args.requests)
        summ = latencies(port, b"/v1/schedule?include=summary", body, args.requests)
        p50, p99 = np.percentile(lat, [50, 99]) * 1e3
        s50, s99 = np.percentile(summ, [50, 99]) * 1e3
        print(
            f"  1 worker, full answer          p50 {p50:7.2f} ms   p99 {p99:7.2f} ms   "
            f"(targets 5 / 15 ms)"
        )
        print(f"  1 worker, include=summary      p50 {s50:7.2f} ms   p99 {s99:7.2f} ms")
        rss, _ = rss_mb(proc.pid)
        print(f"  1 worker RSS after the load    {rss:7.1f} MB   (target <= 200 MB)")
        c = Conn(port)
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            status, out = c.request(b"POST", b"/v1/schedule", big)
            times.append(time.perf_counter() - t0)
            assert status == 200, out[:200]
        c.close()
        rss2, peak = rss_mb(proc.pid)
        print(
            f"  N = 100000, full answer        {1e3 * min(times):7.0f} ms best, "
            f"{1e3 * max(times):.0f} ms worst of 3   (target <= 1000 ms); body "
            f"{len(big) / 1e6:.1f} MB in, {len(out) / 1e6:.1f} MB out"
        )
        print(f"  1 worker RSS after N = 1e5     {rss2:7.1f} MB   (peak {peak:.1f} MB)")
    finally:
        stop(proc)

    proc, port = start(workers=2)
    try:
        rate = throughput(port, body, args.clients, args.seconds)
        print(
            f"  2 workers, {args.clients} clients, full      {rate:7.0f} req/s   "
            f"(target >= 300; clients share the {os.cpu_count()} CPUs)"
        )
        rate = throughput(port, body, args.clients, args.seconds, b"/v1/schedule?include=summary")
        print(f"  2 workers, {args.clients} clients, summary   {rate:7.0f} req/s")
    finally:
        stop(proc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
