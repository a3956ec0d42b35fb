"""Request ids in the JSON log lines of a real ``python -m app`` process, and metrics summed
over the workers of a real 2-worker service."""

from __future__ import annotations

import json
import sys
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
            base = _requests_total(c.get("/metrics").text, "/v1/robots/default")
            assert base == 0
            for _ in range(200):
                r = c.get("/v1/robots/default", headers={"Connection": "close"})
                assert r.status_code == 200
            scrapes = []
            for _ in range(6):
                r = c.get("/metrics", headers={"Connection": "close"})
                scrapes.append(_requests_total(r.text, "/v1/robots/default"))
                for family in text_string_to_metric_families(r.text):
                    if family.name == "pmc_build_info":
                        assert family.samples and family.samples[0].value == 1
                time.sleep(0.05)
        assert scrapes == [200.0] * 6, scrapes
    finally:
        srv.stop()
