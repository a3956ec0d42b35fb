"""/healthz, /readyz and /metrics (Prometheus text)."""

from __future__ import annotations

import re
import warnings

from app.core.settings import Settings
from app.main import create_app

from .helpers import adept_body, post_json

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient


def test_healthz(client):
    r = client.get("/healthz")
    assert r.status_code == 200 and r.json()["status"] == "ok"


def test_readyz_after_warm_up_only():
    app = create_app(Settings())
    cold = TestClient(app)  # no lifespan: nothing warmed up yet
    r = cold.get("/readyz")
    assert r.status_code == 503 and r.json()["status"] == "not_ready"
    with TestClient(app) as warm:
        r = warm.get("/readyz")
        assert r.status_code == 200, r.text
        assert r.json() == {
            "status": "ready",
            "checks": {"acceleration": "ok", "torque": "ok", "database": "ok"},
        }


_SAMPLE = re.compile(r"^([a-z_]+)(\{[^}]*\})? ([-+0-9.eInf]+)$")


def _parse(text):
    out = {}
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        m = _SAMPLE.match(line)
        assert m, f"not Prometheus text: {line!r}"
        out[m.group(1) + (m.group(2) or "")] = float(m.group(3))
    return out


def test_metrics_counts_and_histograms_per_route(client):
    for _ in range(3):
        post_json(client, "/v1/schedule?include=summary", adept_body(samples=51))
    post_json(client, "/v1/schedule", {"nope": 1})
    client.get("/no/such/route")
    r = client.get("/metrics")
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("text/plain")
    m = _parse(r.text)
    assert m['pmc_http_requests_total{method="POST",route="/v1/schedule",status="200"}'] == 3
    assert m['pmc_http_requests_total{method="POST",route="/v1/schedule",status="422"}'] == 1
    assert m['pmc_http_requests_total{method="GET",route="unmatched",status="404"}'] == 1
    lab = 'method="POST",route="/v1/schedule"'
    assert m[f"pmc_http_request_duration_seconds_count{{{lab}}}"] == 4
    assert m[f'pmc_http_request_duration_seconds_bucket{{{lab},le="+Inf"}}'] == 4
    buckets = [
        v for k, v in m.items() if k.startswith(f"pmc_http_request_duration_seconds_bucket{{{lab}")
    ]
    assert buckets == sorted(buckets)  # cumulative
    assert m[f"pmc_http_request_duration_seconds_sum{{{lab}}}"] > 0
    assert "# TYPE pmc_http_request_duration_seconds histogram" in r.text
    assert m["pmc_http_requests_in_progress"] == 1  # this very request


def test_metrics_are_per_app(make_client):
    a, b = make_client(), make_client()
    a.get("/healthz")
    assert 'route="/healthz"' in a.get("/metrics").text
    assert 'route="/healthz"' not in b.get("/metrics").text
