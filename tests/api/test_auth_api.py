"""Optional API key: with PMC_API_KEY set every /v1 route needs X-API-Key; health stays open."""

from __future__ import annotations

import hmac

import pytest

from app.core import middleware

from .helpers import adept_body, post_json

V1 = [
    ("GET", "/v1/robots/default"),
    ("GET", "/v1/trajectories/adept?samples=11"),
    ("POST", "/v1/schedule"),
]


def _call(c, method, url, **kw):
    if method == "POST":
        return post_json(c, url, adept_body(samples=51), **kw)
    return c.get(url, **kw)


@pytest.mark.parametrize(("method", "url"), V1)
def test_v1_needs_the_key(make_client, method, url):
    c = make_client(api_key="s3cret-key")
    r = _call(c, method, url)
    assert r.status_code == 401
    assert r.json()["code"] == "unauthorized" and "missing" in r.json()["message"]
    assert r.headers["www-authenticate"] == "ApiKey"
    r = _call(c, method, url, headers={"X-API-Key": "s3cret-kez"})
    assert r.status_code == 401 and "invalid" in r.json()["message"]
    assert _call(c, method, url, headers={"X-API-Key": "s3cret-key"}).status_code == 200


@pytest.mark.parametrize(
    "url", ["/healthz", "/readyz", "/metrics", "/docs", "/redoc", "/openapi.json"]
)
def test_health_and_docs_stay_open(make_client, url):
    assert make_client(api_key="s3cret-key").get(url).status_code == 200


def test_no_key_configured_means_open(client):
    assert client.get("/v1/robots/default").status_code == 200
    assert client.get("/v1/robots/default", headers={"X-API-Key": "anything"}).status_code == 200


def test_empty_key_means_no_key(make_client):
    assert make_client(api_key="").get("/v1/robots/default").status_code == 200


def test_comparison_is_constant_time(make_client, monkeypatch):
    calls = []
    real = hmac.compare_digest

    def spy(a, b):
        calls.append((a, b))
        return real(a, b)

    monkeypatch.setattr(middleware.hmac, "compare_digest", spy)
    c = make_client(api_key="s3cret-key")
    assert c.get("/v1/robots/default", headers={"X-API-Key": "nope"}).status_code == 401
    assert calls == [(b"nope", b"s3cret-key")]


def test_non_ascii_key_is_401_not_500(make_client):
    c = make_client(api_key="s3cret-key", raise_server_exceptions=False)
    r = c.get("/v1/robots/default", headers={"X-API-Key": "k\u00e9y".encode("latin-1")})
    assert r.status_code == 401


def test_key_is_in_the_spec_and_not_in_settings_repr(make_client):
    c = make_client(api_key="s3cret-key")
    spec = c.get("/openapi.json").json()
    assert spec["components"]["securitySchemes"]["ApiKey"] == {
        "type": "apiKey",
        "in": "header",
        "name": "X-API-Key",
        "description": spec["components"]["securitySchemes"]["ApiKey"]["description"],
    }
    assert "s3cret" not in repr(c.app.state.settings)


def test_key_is_checked_before_the_body_is_read(make_client):
    """No key and a huge body: 401 at once, the body is never consumed."""
    c = make_client(api_key="s3cret-key", max_body_bytes=4096)
    consumed = []

    def body():
        for i in range(100):
            consumed.append(i)
            yield b"x" * 1000

    r = c.post("/v1/schedule", content=body(), headers={"content-type": "application/json"})
    assert r.status_code == 401 and r.json()["code"] == "unauthorized"
    assert len(consumed) <= 1
    # with the key, the same body is measured: 413
    r = c.post(
        "/v1/schedule",
        content=body(),
        headers={"content-type": "application/json", "X-API-Key": "s3cret-key"},
    )
    assert r.status_code == 413


def test_cors_preflight_needs_no_key(make_client):
    c = make_client(api_key="s3cret-key", cors_origins="http://hmi.local")
    r = c.options(
        "/v1/schedule",
        headers={
            "Origin": "http://hmi.local",
            "Access-Control-Request-Method": "POST",
            "Access-Control-Request-Headers": "X-API-Key",
        },
    )
    assert r.status_code == 200
    r = c.get("/v1/robots/default", headers={"Origin": "http://hmi.local"})
    assert r.status_code == 401
    assert r.headers["access-control-allow-origin"] == "http://hmi.local"
