"""Request ids: echoed when valid, replaced when not, made when absent; in every answer's
headers, in every error body and on every log record of the request."""

from __future__ import annotations

import logging
import re

import pytest

from .helpers import adept_body, post_json

_HEX32 = re.compile(r"[0-9a-f]{32}")
_JSON = {"content-type": "application/json"}


def test_a_valid_request_id_is_echoed(client):
    rid = "mes-7:order.42_A-1"
    r = client.get("/v1/robots/default", headers={"X-Request-ID": rid})
    assert r.status_code == 200 and r.headers["x-request-id"] == rid


def test_a_request_id_is_made_when_absent_and_differs_per_request(client):
    a = client.get("/healthz").headers["x-request-id"]
    b = client.get("/healthz").headers["x-request-id"]
    assert _HEX32.fullmatch(a) and _HEX32.fullmatch(b) and a != b


@pytest.mark.parametrize(
    "bad", ["", "x" * 129, "has space", "semi;colon", "ünïcode", "new\tline", "a/b"]
)
def test_an_invalid_request_id_is_replaced(client, bad):
    r = client.get("/healthz", headers={"X-Request-ID": bad.encode("utf-8")})
    assert r.status_code == 200
    assert _HEX32.fullmatch(r.headers["x-request-id"]), r.headers["x-request-id"]


def test_128_characters_are_still_valid(client):
    rid = "A" * 128
    assert client.get("/healthz", headers={"X-Request-ID": rid}).headers["x-request-id"] == rid


@pytest.mark.parametrize(
    ("method", "url", "kwargs", "status"),
    [
        ("POST", "/v1/schedule", {"json": {"nope": 1}}, 422),
        ("GET", "/no/such/route", {}, 404),
        ("GET", "/v1/schedule", {}, 405),
        (
            "POST",
            "/v1/schedule",
            {"content": b"{", "headers": {"content-type": "application/json"}},
            422,
        ),
    ],
)
def test_every_error_body_carries_the_request_id(client, method, url, kwargs, status):
    headers = {"X-Request-ID": "err-check-1", **kwargs.pop("headers", {})}
    r = client.request(method, url, headers=headers, **kwargs)
    assert r.status_code == status
    assert r.headers["x-request-id"] == "err-check-1"
    assert r.json()["detail"]["request_id"] == "err-check-1"


def test_401_and_413_before_the_body_carry_it_too(make_client):
    c = make_client(api_key="k", max_body_bytes=2048)
    r = c.post("/v1/schedule", json={}, headers={"X-Request-ID": "no-key"})
    assert r.status_code == 401 and r.json()["detail"]["request_id"] == "no-key"
    assert r.headers["x-request-id"] == "no-key"
    r = c.post(
        "/v1/schedule",
        json=adept_body(101),
        headers={"X-Request-ID": "too-big", "X-API-Key": "k"},
    )
    assert r.status_code == 413 and r.json()["detail"]["request_id"] == "too-big"


def test_log_records_of_a_request_carry_its_id_and_traceparent(client, caplog):
    trace = "00-4bf92f3577b34da6a3ce929d0e0e4736-00f067aa0ba902b7-01"
    with caplog.at_level(logging.INFO, logger="pmc.access"):
        r = post_json(
            client,
            "/v1/schedule?include=summary",
            adept_body(51),
            headers={"X-Request-ID": "log-check", "traceparent": trace},
        )
    assert r.status_code == 200
    lines = [rec for rec in caplog.records if rec.name == "pmc.access"]
    assert len(lines) == 1
    rec = lines[0]
    assert rec.request_id == "log-check" and rec.traceparent == trace
    assert (rec.method, rec.route, rec.status, rec.samples) == ("POST", "/v1/schedule", 200, 51)
    assert rec.duration_ms > 0 and rec.client
    assert "traceparent" not in r.headers  # accepted and logged, not answered


def test_an_invalid_traceparent_is_ignored(client, caplog):
    with caplog.at_level(logging.INFO, logger="pmc.access"):
        client.get("/healthz", headers={"traceparent": "not-a-trace"})
    rec = [r for r in caplog.records if r.name == "pmc.access"][-1]
    assert not hasattr(rec, "traceparent")
