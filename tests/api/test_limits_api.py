"""The service's limits: request bodies over ``max_body_bytes`` and requests over
``max_samples`` samples are a 413 on every route, before any computation."""

from __future__ import annotations

import importlib.util
from typing import Any

import pytest

from .helpers import adept_body, check_error, post_json, without_request_id


@pytest.fixture(scope="module")
def small() -> dict[str, Any]:
    return adept_body(samples=51)


def test_body_over_byte_limit_by_content_length(make_client, small):
    c = make_client(max_body_bytes=4096)
    data = check_error(post_json(c, "/v1/schedule", small), 413, "payload_too_large")
    assert data["detail"]["max_bytes"] == 4096


def test_body_over_byte_limit_streamed(make_client, small):
    """A chunked body (no Content-Length) is cut off while it streams."""
    import orjson

    c = make_client(max_body_bytes=4096)
    raw = orjson.dumps(small)

    def chunks():
        for i in range(0, len(raw), 1000):
            yield raw[i : i + 1000]

    r = c.post("/v1/schedule", content=chunks(), headers={"content-type": "application/json"})
    check_error(r, 413, "payload_too_large")


def test_too_many_samples(make_client):
    c = make_client(max_samples=100)
    data = check_error(
        post_json(c, "/v1/schedule", adept_body(samples=101)),
        413,
        "too_many_samples",
        field="trajectory.times",
        max_samples=100,
    )
    assert data["detail"]["samples"] == 101
    assert post_json(c, "/v1/schedule", adept_body(samples=100)).status_code == 200


def test_default_limits_allow_100k_samples_and_16_mb():
    from app.core.settings import Settings

    s = Settings()
    assert s.max_samples == 100_000 and s.max_body_bytes == 16 * 1024 * 1024


_PLOTS = pytest.mark.skipif(
    importlib.util.find_spec("matplotlib") is None, reason="plots need matplotlib"
)

#: Every route that takes samples: (method, url, body of n samples, the field named).
SAMPLE_ROUTES = [
    pytest.param(
        "POST", "/v1/schedule", lambda n: adept_body(samples=n), "trajectory.times",
        id="schedule",
    ),
    pytest.param(
        "POST", "/v1/compare/toppra", lambda n: adept_body(samples=n, gridpoints=40),
        "trajectory.times", id="compare",
    ),
    pytest.param(
        "POST", "/v1/cycle-time/minimum", lambda n: adept_body(samples=n, knots=4),
        "trajectory.times", id="cycle-time",
    ),
    pytest.param(
        "POST", "/v1/simulate",
        lambda n: {**adept_body(samples=n), "control_rate": 100.0},
        "trajectory.times", id="simulate-trajectory",
    ),
    pytest.param(
        "POST", "/v1/simulate",
        lambda n: {"adept": {"samples": n}, "control_rate": 100.0},
        "adept.samples", id="simulate-adept",
    ),
    pytest.param(
        "GET", "/v1/trajectories/adept?samples={n}", None, "samples", id="adept",
    ),
    pytest.param(
        "POST", "/v1/schedule/plot", lambda n: adept_body(samples=n), "trajectory.times",
        id="schedule-plot", marks=_PLOTS,
    ),
    pytest.param(
        "POST", "/v1/compare/toppra/plot", lambda n: adept_body(samples=n, gridpoints=40),
        "trajectory.times", id="compare-plot", marks=_PLOTS,
    ),
]  # fmt: skip


@pytest.mark.parametrize(("method", "url", "body", "field"), SAMPLE_ROUTES)
def test_every_route_that_takes_samples_answers_413_over_the_limit(
    make_client, method, url, body, field
):
    """One limit, one answer: 413 ``too_many_samples`` naming the field, the count and the
    limit (``GET /v1/trajectories/adept`` answered 422, and ``/v1/simulate`` named neither
    the count nor the limit)."""
    c = make_client(max_samples=20)
    n = 21
    if body is None:
        r = c.request(method, url.format(n=n))
    else:
        r = post_json(c, url, body(n))
    data = check_error(r, 413, "too_many_samples", field=field, samples=n, max_samples=20)
    assert data["message"] == f"{field}: {n} samples, more than this service's limit of 20"


def test_the_sample_limit_names_the_longer_of_times_and_poses(make_client):
    c = make_client(max_samples=20)
    body = adept_body(samples=21)
    body["trajectory"]["times"] = body["trajectory"]["times"][:20]
    data = check_error(post_json(c, "/v1/schedule", body), 413, "too_many_samples")
    assert without_request_id(data)["detail"] == {
        "field": "trajectory.poses",
        "samples": 21,
        "max_samples": 20,
    }


def test_at_the_limit_every_sample_route_answers(make_client):
    c = make_client(max_samples=21)
    assert c.get("/v1/trajectories/adept?samples=21").status_code == 200
    body = {"adept": {"frequency": 4.0, "samples": 21}, "control_rate": 1000.0}
    r = c.post("/v1/simulate", json=body, params={"include": "summary"})
    assert r.status_code == 200, r.text
