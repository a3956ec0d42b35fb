"""Robot profiles through real uvicorn servers, on a SQLite file and on PostgreSQL: 20
concurrent PUTs over HTTP to two worker processes, the profiles surviving a restart, and two
servers sharing one PostgreSQL database (what replicas behind a load balancer do)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from threading import Barrier

import httpx
from _server import start_uvicorn

from pmc_core import adept_cycle

PUTS = 20


def _stored(answer: dict) -> dict:
    """A profile answer without its ``meta`` (which names each request)."""
    return {k: v for k, v in answer.items() if k != "meta"}


def _body(robot: object) -> dict[str, object]:
    tr = adept_cycle(samples=101)
    return {"trajectory": {"times": tr.times.tolist(), "poses": tr.poses.tolist()}, "robot": robot}


def _put_concurrently(url: str, name: str, n: int) -> list[int]:
    barrier = Barrier(n)

    def put(i: int) -> int:
        barrier.wait()
        r = httpx.put(
            f"{url}/v1/robots/{name}", json={"parameters": {"tau_max": 5.0 + i}}, timeout=60
        )
        assert r.status_code == 201, r.text
        return int(r.json()["revision"])

    with ThreadPoolExecutor(n) as pool:
        return list(pool.map(put, range(n)))


def test_concurrent_puts_then_restart(database_url: str, tmp_path: Path) -> None:
    env = {"PMC_DATABASE_URL": database_url}
    srv = start_uvicorn(tmp_path / "first.log", workers=2, env=env)
    try:
        revisions = _put_concurrently(srv.url, "cell-7", PUTS)
        assert sorted(revisions) == list(range(1, PUTS + 1)), revisions
        before = [httpx.get(f"{srv.url}/v1/robots/cell-7/revisions/{r}").json()
                  for r in range(1, PUTS + 1)]  # fmt: skip
        assert sorted(b["parameters"]["tau_max"] for b in before) == [5.0 + i for i in range(PUTS)]
    finally:
        srv.stop()
    srv = start_uvicorn(tmp_path / "second.log", env=env)
    try:
        after = [httpx.get(f"{srv.url}/v1/robots/cell-7/revisions/{r}").json()
                 for r in range(1, PUTS + 1)]  # fmt: skip
        assert [_stored(a) for a in after] == [_stored(b) for b in before]
        latest = httpx.get(f"{srv.url}/v1/robots/cell-7")
        assert latest.headers["etag"] == f'"cell-7@{PUTS}"'
        r = httpx.post(f"{srv.url}/v1/schedule?include=summary", json=_body("cell-7"), timeout=60)
        assert r.status_code == 200 and r.json()["meta"]["robot"]["revision"] == PUTS
        nxt = httpx.put(f"{srv.url}/v1/robots/cell-7", json={"parameters": {}})
        assert nxt.json()["revision"] == PUTS + 1
    finally:
        srv.stop()


def test_sqlite_default_file_under_the_data_dir_survives_a_restart(tmp_path: Path) -> None:
    """The default store: no URL, a file in PMC_DATA_DIR (created on start)."""
    env = {"PMC_DATA_DIR": str(tmp_path / "data"), "PMC_DATABASE_URL": ""}
    srv = start_uvicorn(tmp_path / "first.log", env=env)
    try:
        put = httpx.put(f"{srv.url}/v1/robots/cell-7", json={"parameters": {"tau_max": 8.0}})
        assert put.status_code == 201
    finally:
        srv.stop()
    assert (tmp_path / "data" / "pmc.sqlite3").is_file()
    srv = start_uvicorn(tmp_path / "second.log", env=env)
    try:
        assert _stored(httpx.get(f"{srv.url}/v1/robots/cell-7").json()) == _stored(put.json())
    finally:
        srv.stop()


def test_two_servers_share_one_postgresql(postgres, tmp_path: Path) -> None:
    env = {"PMC_DATABASE_URL": postgres.new_database()}
    a = start_uvicorn(tmp_path / "a.log", env=env)
    try:
        b = start_uvicorn(tmp_path / "b.log", env=env)
        try:
            put = httpx.put(f"{a.url}/v1/robots/cell-7", json={"parameters": {"tau_max": 8.0}})
            assert put.status_code == 201
            assert _stored(httpx.get(f"{b.url}/v1/robots/cell-7").json()) == _stored(put.json())
            on_b = httpx.post(f"{b.url}/v1/schedule?include=summary", json=_body("cell-7"),
                              timeout=60).json()  # fmt: skip
            on_a = httpx.post(f"{a.url}/v1/schedule?include=summary",
                              json=_body({"tau_max": 8.0}), timeout=60).json()  # fmt: skip
            assert on_b["peaks"] == on_a["peaks"] and on_b["limits"] == on_a["limits"]
            assert on_b["meta"]["robot"] == {
                "name": "cell-7", "revision": 1, "sha256": put.json()["sha256"]
            }  # fmt: skip
            # a new revision on B is the latest on A at once (A cached revision 1 only)
            httpx.put(f"{b.url}/v1/robots/cell-7", json={"parameters": {"tau_max": 9.0}})
            again = httpx.post(f"{a.url}/v1/schedule?include=summary", json=_body("cell-7"),
                               timeout=60).json()  # fmt: skip
            assert again["meta"]["robot"]["revision"] == 2
            assert again["limits"]["tau_max"] == 9.0
            stale = httpx.put(f"{a.url}/v1/robots/cell-7", json={"parameters": {}},
                              headers={"If-Match": put.headers["etag"]})  # fmt: skip
            assert stale.status_code == 412
            assert httpx.delete(f"{b.url}/v1/robots/cell-7").status_code == 204
            assert httpx.get(f"{a.url}/v1/robots/cell-7").status_code == 404
        finally:
            b.stop()
    finally:
        a.stop()
