"""/healthz, /readyz and /metrics (Prometheus text)."""

from __future__ import annotations

import warnings

from prometheus_client.parser import text_string_to_metric_families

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
            "checks": {"acceleration": "ok", "torque": "ok", "toppra": "ok", "database": "ok"},
        }


_ORDER = ["method", "route", "status", "le"]


def _parse(text):
    """``{'name{labels}': value}`` by prometheus_client's own parser (labels in the order
    method, route, status, le), so that the exposition is checked as Prometheus reads it."""
    out = {}
    for family in text_string_to_metric_families(text):
        for sample in family.samples:
            keys = sorted(sample.labels, key=lambda k: (_ORDER.index(k) if k in _ORDER else 9, k))
            labels = ",".join(f'{k}="{sample.labels[k]}"' for k in keys)
            out[sample.name + (f"{{{labels}}}" if labels else "")] = sample.value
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
    from app import __version__
    from pmc_core import __version__ as core_version

    build = f'pmc_build_info{{library_version="{core_version}",service_version="{__version__}"}}'
    assert m[build] == 1
    # samples per request: the three 51-sample schedules (the bad body has none)
    assert m['pmc_http_request_samples_count{route="/v1/schedule"}'] == 3
    assert m['pmc_http_request_samples_sum{route="/v1/schedule"}'] == 3 * 51


def test_metrics_are_per_app(make_client):
    a, b = make_client(), make_client()
    a.get("/healthz")
    assert 'route="/healthz"' in a.get("/metrics").text
    assert 'route="/healthz"' not in b.get("/metrics").text
