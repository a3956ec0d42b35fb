"""Database faults under a real two-worker server (tests/reliability/test_db_faults.py runs the
same code). Loopback and a Unix socket only; every server is started here and stopped at the
end. Needs Debian's ``postgresql`` binaries (``make test`` installs them).

    python bench/db_fault_test.py                  # restart + outage on PostgreSQL, SQLite
    python bench/db_fault_test.py --only restart --requests 200

1. ``restart``: requests by robot name (``GET /v1/robots/{name}`` and ``POST /v1/schedule``
   with ``"robot": name``), one at a time on new connections (both workers serve), with
   ``pg_ctl restart -m fast`` between two of them: every pooled connection dies. Counted:
   the requests that did not answer 200 (the target: none).
2. ``outage``: PostgreSQL stopped; requests by name answer 503 ``database_unavailable`` with
   ``Retry-After`` (never 500), ``/readyz`` 503; started again, the next request succeeds.
3. ``sqlite``: two workers on one SQLite file, writers and readers at once: no answer says
   the database is locked (WAL, busy timeout).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parent))
from load_test import REPO, start_service  # noqa: E402

sys.path.insert(0, str(REPO / "tests"))
from _postgres import PostgresServer, postgres_server  # noqa: E402

from pmc_core import adept_cycle  # noqa: E402

ROBOT = "cell-7"
#: New connection per request: the supervisor spreads them over both workers.
NO_KEEPALIVE = httpx.Limits(max_keepalive_connections=0)


def _schedule_body(samples: int = 51) -> dict[str, Any]:
    tr = adept_cycle(samples=samples)
    return {
        "trajectory": {"times": tr.times.tolist(), "poses": tr.poses.tolist()},
        "robot": ROBOT,
    }


def _by_name(c: httpx.Client, i: int, body: dict[str, Any]) -> httpx.Response:
    """Request ``i``: the profile, or a schedule naming it, alternately."""
    if i % 2:
        return c.post("/v1/schedule?include=summary", json=body)
    return c.get(f"/v1/robots/{ROBOT}")


def _outcome(r: httpx.Response) -> str:
    return str(r.status_code) if r.status_code != 503 else f"503 {r.json().get('code')}"


def restart_fault(pg: PostgresServer, requests: int = 100, workers: int = 2) -> dict[str, Any]:
    """``requests`` by name, PostgreSQL restarted after half of them (section 1)."""
    svc = start_service(workers, env={"PMC_DATABASE_URL": pg.new_database()})
    try:
        body = _schedule_body()
        with httpx.Client(base_url=svc.url, timeout=30, limits=NO_KEEPALIVE) as c:
            assert c.put(f"/v1/robots/{ROBOT}", json={"parameters": {}}).status_code == 201
            for i in range(20):  # every worker has pooled connections now
                _by_name(c, i, body)
            outcomes: list[str] = []
            for i in range(requests):
                if i == requests // 2:
                    t0 = time.perf_counter()
                    pg.restart()
                    restart_s = time.perf_counter() - t0
                outcomes.append(_outcome(_by_name(c, i, body)))
        failed = [o for o in outcomes if o != "200"]
        return {
            "requests": requests,
            "failed": len(failed),
            "failures": dict(Counter(failed)),
            "restart_s": round(restart_s, 2),
            "workers": workers,
        }
    finally:
        svc.stop()


def outage_fault(pg: PostgresServer, workers: int = 2, down_requests: int = 10) -> dict[str, Any]:
    """PostgreSQL stopped, then started (section 2)."""
    svc = start_service(workers, env={"PMC_DATABASE_URL": pg.new_database()})
    try:
        body = _schedule_body()
        with httpx.Client(base_url=svc.url, timeout=30, limits=NO_KEEPALIVE) as c:
            assert c.put(f"/v1/robots/{ROBOT}", json={"parameters": {}}).status_code == 201
            for i in range(10):
                _by_name(c, i, body)
            pg.stop()
            down, retry_after, ready_down = [], [], []
            for i in range(down_requests):
                r = _by_name(c, i, body)
                down.append(_outcome(r))
                retry_after.append(r.headers.get("retry-after"))
                ready_down.append(c.get("/readyz").status_code)
            inline = c.post(
                "/v1/schedule?include=summary", json={**body, "robot": {}}
            ).status_code  # no database needed
            pg.start()
            back = [_outcome(_by_name(c, i, body)) for i in range(10)]
            ready_back = c.get("/readyz").status_code
        return {
            "while_down": dict(Counter(down)),
            "retry_after": sorted({str(v) for v in retry_after}),
            "readyz_while_down": sorted(set(ready_down)),
            "inline_robot_while_down": inline,
            "first_after_back": back[0],
            "after_back": dict(Counter(back)),
            "readyz_after_back": ready_back,
        }
    finally:
        svc.stop()


def sqlite_fault(tmp: Path, seconds: float = 8.0, threads: int = 6) -> dict[str, Any]:
    """Two workers on one SQLite file, writers and readers at once (section 3)."""
    url = f"sqlite:///{tmp / 'store.sqlite3'}"
    svc = start_service(2, env={"PMC_DATABASE_URL": url})
    try:
        body = _schedule_body()
        with httpx.Client(base_url=svc.url, timeout=60) as c:
            assert c.put(f"/v1/robots/{ROBOT}", json={"parameters": {}}).status_code == 201

        def client(k: int) -> Counter[str]:
            seen: Counter[str] = Counter()
            end = time.monotonic() + seconds
            with httpx.Client(base_url=svc.url, timeout=60, limits=NO_KEEPALIVE) as c:
                i = 0
                while time.monotonic() < end:
                    if k % 2:  # a writer: a new revision each time
                        r = c.put(f"/v1/robots/{ROBOT}", json={"parameters": {"tau_max": 9.0}})
                    else:
                        r = _by_name(c, i, body)
                    text = r.text.lower()
                    seen["locked" if "locked" in text else str(r.status_code)] += 1
                    i += 1
            return seen

        with ThreadPoolExecutor(threads) as pool:
            total: Counter[str] = sum(pool.map(client, range(threads)), Counter())
        with httpx.Client(base_url=svc.url, timeout=60) as c:
            latest = c.get(f"/v1/robots/{ROBOT}").json()["revision"]
        return {"answers": dict(total), "latest_revision": latest}
    finally:
        svc.stop()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--only", choices=["restart", "outage", "sqlite"])
    ap.add_argument("--requests", type=int, default=100)
    args = ap.parse_args(argv)
    out: dict[str, Any] = {}
    if args.only in (None, "restart", "outage"):
        with postgres_server() as pg:
            if args.only in (None, "restart"):
                out["restart"] = restart_fault(pg, args.requests)
                print("restart:", json.dumps(out["restart"]), flush=True)
            if args.only in (None, "outage"):
                out["outage"] = outage_fault(pg)
                print("outage:", json.dumps(out["outage"]), flush=True)
    if args.only in (None, "sqlite"):
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            out["sqlite"] = sqlite_fault(Path(tmp))
            print("sqlite:", json.dumps(out["sqlite"]), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
