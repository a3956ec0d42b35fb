"""Stored schedules through real uvicorn servers: two replicas on one PostgreSQL (POST on one,
the pages from the other, byte-identical), a restart that keeps them, and ``pmc schedules``
fetching a cam table page by page from a real server as a PLC with a 20 kB buffer would."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import httpx
import orjson
from _server import REPO, start_uvicorn

from app.schemas.motion import EXAMPLE_PICK_PLACE

BODY = {**EXAMPLE_PICK_PLACE, "output": {"period": 0.004, "fields": ["psi", "psi_dot"],
                                         "decimals": 6}}  # fmt: skip
JSON = {"content-type": "application/json"}
CSV = {"accept": "text/csv"}


def _all_pages(c: httpx.Client, sid: str, headers: dict[str, str], **query: object) -> list[bytes]:
    out, offset = [], 0
    while offset is not None:
        r = c.get(f"/v1/schedules/{sid}/setpoints", params={**query, "offset": offset},
                  headers=headers)  # fmt: skip
        assert r.status_code == 200, r.text
        out.append(r.content)
        link = r.headers.get("link")
        offset = None if link is None else int(link.split("offset=")[1].split(">")[0])
    return out


def test_two_replicas_on_one_postgres_answer_the_same_bytes(postgres, tmp_path: Path) -> None:
    env = {"PMC_DATABASE_URL": postgres.new_database()}
    a = start_uvicorn(tmp_path / "a.log", env=env)
    b = start_uvicorn(tmp_path / "b.log", env=env)
    try:
        with httpx.Client(base_url=a.url, timeout=120) as ca, \
             httpx.Client(base_url=b.url, timeout=120) as cb:  # fmt: skip
            created = ca.post("/v1/schedules", content=orjson.dumps(BODY), headers=JSON)
            assert created.status_code == 201, created.text
            sid = created.json()["id"]
            again = cb.post("/v1/schedules", content=orjson.dumps(BODY), headers=JSON)
            assert again.status_code == 200 and again.json()["id"] == sid  # stored on A, found
            for headers in (CSV, {}):
                for max_bytes in (4000, 20000):
                    pa = _all_pages(ca, sid, headers, max_bytes=max_bytes)
                    pb = _all_pages(cb, sid, headers, max_bytes=max_bytes)
                    assert pa == pb and len(pa) >= 1, (headers, max_bytes)
                    assert all(len(p) <= max_bytes for p in pa)
            assert ca.get(f"/v1/schedules/{sid}").content == cb.get(f"/v1/schedules/{sid}").content
            assert cb.delete(f"/v1/schedules/{sid}").status_code == 204
            gone = ca.get(f"/v1/schedules/{sid}/setpoints", params={"max_bytes": 4000})
            assert gone.status_code == 404 and gone.json()["code"] == "unknown_schedule"
    finally:
        a.stop()
        b.stop()


def test_a_restart_keeps_them_and_pmc_schedules_pages_writes_the_whole_table(
    tmp_path: Path,
) -> None:
    env = {"PMC_DATA_DIR": str(tmp_path / "data"), "PMC_DATABASE_URL": ""}
    body = tmp_path / "body.json"
    body.write_bytes(orjson.dumps(BODY))
    srv = start_uvicorn(tmp_path / "first.log", env=env)
    try:
        cli = [sys.executable, "-m", "pmc_core.cli", "schedules"]
        post = subprocess.run([*cli, "post", str(body), "--url", srv.url, "--label", "gate"],
                              capture_output=True, text=True, cwd=REPO, timeout=120)  # fmt: skip
        assert post.returncode == 0, post.stderr
        sid = post.stdout.strip()
        assert len(sid) == 32
        with httpx.Client(base_url=srv.url, timeout=120) as c:
            whole = c.post("/v1/schedule", content=orjson.dumps(BODY), headers={**JSON, **CSV})
    finally:
        srv.stop()
    srv = start_uvicorn(tmp_path / "second.log", env=env)  # the same file, a new process
    try:
        cam = tmp_path / "cam.csv"
        pages = subprocess.run(
            [*cli, "pages", sid, "--url", srv.url, "--period", "0.004", "--max-bytes", "20000",
             "--csv", str(cam)],
            capture_output=True, text=True, cwd=REPO, timeout=120,
        )  # fmt: skip
        assert pages.returncode == 0, pages.stderr
        assert "pages" in pages.stderr
        per_request = (b"# meta.request_id", b"# meta.computed_ms")
        expected = [x for x in whole.content.splitlines() if not x.startswith(per_request)]
        assert cam.read_bytes().splitlines() == expected  # the one-shot table, line for line
        bad = subprocess.run([*cli, "pages", "f" * 32, "--url", srv.url, "--csv", str(cam)],
                             capture_output=True, text=True, cwd=REPO, timeout=120)  # fmt: skip
        assert bad.returncode == 2 and "unknown_schedule" in bad.stderr, bad.stderr
    finally:
        srv.stop()
