"""Request ids in the JSON log lines of a real ``python -m app`` process, and metrics summed
over the workers of a real 2-worker service."""

from __future__ import annotations

import json
import re
import sys
import threading
import time

import httpx
import pytest
from _server import start_server
from prometheus_client.parser import text_string_to_metric_families

pytestmark = pytest.mark.slow


def _json_lines(path):
    return [json.loads(line) for line in path.read_text().splitlines() if line.startswith("{")]


def test_json_log_lines_carry_the_request_id(tmp_path):
    log = tmp_path / "server.log"
    srv = start_server(
        [sys.executable, "-m", "app"],
        log,
        env={"PMC_LOG_FORMAT": "json", "PMC_ACCESS_LOG": "true"},
    )
    try:
        trace = "00-4bf92f3577b34da6a3ce929d0e0e4736-00f067aa0ba902b7-01"
        body = httpx.get(f"{srv.url}/v1/trajectories/adept", params={"samples": 51}).json()
        r = httpx.post(
            f"{srv.url}/v1/schedule?include=summary",
            json=body,
            headers={"X-Request-ID": "e2e-log-1", "traceparent": trace},
        )
        assert r.status_code == 200 and r.headers["x-request-id"] == "e2e-log-1"
        bad = httpx.post(f"{srv.url}/v1/schedule", json={"nope": 1})
        assert bad.status_code == 422
        bad_id = bad.headers["x-request-id"]
        assert bad.json()["detail"]["request_id"] == bad_id
    finally:
        srv.stop()
    text = log.read_text()
    lines = text.splitlines()
    # every line is one JSON object, uvicorn's own startup and shutdown lines included
    records = [json.loads(line) for line in lines if line.strip()]
    assert len(records) == len([line for line in lines if line.strip()])
    assert any(rec["logger"].startswith("uvicorn") for rec in records)
    for rec in records:
        assert {"time", "level", "logger", "message", "request_id"} <= set(rec), rec
    mine = [rec for rec in records if rec["request_id"] == "e2e-log-1"]
    assert len(mine) == 1, mine
    access = mine[0]
    assert access["logger"] == "pmc.access" and access["level"] == "INFO"
    assert (access["method"], access["route"], access["status"]) == ("POST", "/v1/schedule", 200)
    assert access["samples"] == 51 and access["duration_ms"] > 0
    assert access["client"].startswith("127.0.0.1:") and access["traceparent"] == trace
    assert [rec["status"] for rec in records if rec["request_id"] == bad_id] == [422]


def _requests_total(text: str, route: str) -> float:
    total = 0.0
    for family in text_string_to_metric_families(text):
        for s in family.samples:
            if s.name == "pmc_http_requests_total" and s.labels.get("route") == route:
                total += s.value
    return total


def test_metrics_sum_over_two_workers(tmp_path):
    srv = start_server([sys.executable, "-m", "app"], tmp_path / "server.log", workers=2,
                       env={"WORKERS": "2"})  # fmt: skip
    try:
        with httpx.Client(base_url=srv.url, timeout=30) as c:
            base = _requests_total(c.get("/metrics").text, "/v1/robots/{name}")
            assert base == 0
            for _ in range(200):
                r = c.get("/v1/robots/default", headers={"Connection": "close"})
                assert r.status_code == 200
            scrapes = []
            for _ in range(6):
                r = c.get("/metrics", headers={"Connection": "close"})
                scrapes.append(_requests_total(r.text, "/v1/robots/{name}"))
                for family in text_string_to_metric_families(r.text):
                    if family.name == "pmc_build_info":
                        assert family.samples and family.samples[0].value == 1
                time.sleep(0.05)
        assert scrapes == [200.0] * 6, scrapes
    finally:
        srv.stop()


_UNSTABLE = re.compile(rb'"(request_id|computed_ms)":("[^"]*"|[-+0-9.eE]+)')


def test_an_optimal_schedule_is_bit_identical_on_a_loaded_server(tmp_path):
    """The optimisers stop on an iteration budget, never on the clock: the same optimal
    request answered while both workers are busy with other requests gives the same bytes
    (but for meta.request_id and meta.computed_ms) as on the idle server."""
    srv = start_server([sys.executable, "-m", "app"], tmp_path / "server.log", workers=2,
                       env={"WORKERS": "2"})  # fmt: skip
    try:
        # N = 1001 with a jerk cap: about 1 s idle and several loaded, beyond the 2 s wall-clock
        # budget that used to stop this solve (so a loaded answer used to differ)
        cycle = httpx.get(f"{srv.url}/v1/trajectories/adept", params={"samples": 1001}).json()
        body = {**cycle, "critical_points": "optimal", "max_jerk_ratio": 2.0}
        idle = httpx.post(f"{srv.url}/v1/schedule", json=body, timeout=120)
        assert idle.status_code == 200, idle.text[:300]
        assert idle.json()["status"] == "optimal", idle.json()["message"]
        stop = threading.Event()
        busy = {"n": 0}

        def load() -> None:  # other clients keep both workers computing
            heavy = {**cycle, "critical_points": "optimal", "max_jerk_ratio": 3.0}
            with httpx.Client(base_url=srv.url, timeout=120) as c:
                while not stop.is_set():
                    c.post("/v1/compare/toppra", json={**cycle, "gridpoints": 800})
                    c.post("/v1/schedule", json=heavy)
                    busy["n"] += 1

        threads = [threading.Thread(target=load) for _ in range(4)]
        for t in threads:
            t.start()
        time.sleep(1.0)
        try:
            loaded = [
                httpx.post(f"{srv.url}/v1/schedule", json=body, timeout=300) for _ in range(2)
            ]
        finally:
            stop.set()
            for t in threads:
                t.join(300)
        assert busy["n"] >= 2  # the load was real
        for r in loaded:
            assert r.status_code == 200
            assert _UNSTABLE.sub(b"", r.content) == _UNSTABLE.sub(b"", idle.content)
            assert r.json()["meta"]["computed_ms"] > 0
    finally:
        srv.stop()
