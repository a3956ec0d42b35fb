"""Security: the API key as specified, the body limit, no internals in error bodies, the
image's user. (Dependency audit: see the README's Reliability section.)"""

from __future__ import annotations

import re
import socket
from pathlib import Path

import httpx
import pytest
from fastapi import FastAPI

from .conftest import API_KEY, REPO
from .helpers import adept_body
from .leaks import leaks

GETS = ["/v1/trajectories/adept", "/v1/robots/default"]
POSTS = ["/v1/schedule", "/v1/simulate", "/v1/compare/toppra", "/v1/cycle-time/minimum"]
OPEN = ["/healthz", "/readyz", "/metrics", "/openapi.json", "/docs"]


def v1_operations(app: FastAPI) -> list[tuple[str, str]]:
    doc = app.openapi()
    return [(m.upper(), p) for p, ops in doc["paths"].items() for m in ops if p.startswith("/v1/")]


def test_every_v1_operation_needs_the_key(make_client):
    c = make_client(api_key=API_KEY)
    ops = v1_operations(c.app)
    assert len(ops) >= 5
    for method, path in ops:
        for headers in (
            {},
            {"X-API-Key": "wrong"},
            {"X-API-Key": ""},
            {"X-API-Key": API_KEY + "x"},
            {"x-api-key": API_KEY[:-1]},
        ):
            r = c.request(method, path, headers=headers, json={})
            assert r.status_code == 401, (method, path, headers, r.text)
            body = r.json()
            assert body["code"] == "unauthorized" and set(body) == {"code", "message", "detail"}
            assert API_KEY not in r.text
        r = c.request(method, path, headers={"X-API-Key": API_KEY}, json={})
        assert r.status_code != 401, (method, path)


def test_the_right_key_works_and_health_stays_open(make_client):
    c = make_client(api_key=API_KEY)
    for path in GETS:
        assert c.get(path, headers={"X-API-Key": API_KEY}).status_code == 200
    r = c.post("/v1/schedule", json=adept_body(samples=101), headers={"X-API-Key": API_KEY})
    assert r.status_code == 200
    for path in OPEN:
        assert c.get(path).status_code == 200, path


def test_without_a_key_configured_v1_is_open(make_client):
    c = make_client()
    for path in GETS:
        assert c.get(path).status_code == 200


def test_key_comparison_is_constant_time():
    """The check uses ``hmac.compare_digest`` (static: timing is not testable here)."""
    src = (REPO / "app" / "core" / "middleware.py").read_text()
    assert "hmac.compare_digest" in src
    assert not re.search(r"==\s*expected|expected\s*==|key\s*==", src)


def test_unauthenticated_large_body_is_not_read(served):
    """401 comes before the body is read: a client without the key cannot make the server
    buffer 16 MB (the answer arrives while most of the body is still unsent)."""
    srv = served(PMC_API_KEY=API_KEY)
    port = int(srv.url.rsplit(":", 1)[1])
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(
            b"POST /v1/schedule HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Content-Length: 10000000\r\n\r\n" + b"[" * 1000
        )
        answer = s.recv(4096)
    assert answer.startswith(b"HTTP/1.1 401"), answer[:200]


def test_body_over_the_limit_is_413(make_client):
    c = make_client(max_body_bytes=4096)
    big = adept_body(samples=1001)
    r = c.post("/v1/schedule", json=big)
    assert r.status_code == 413 and r.json()["code"] == "payload_too_large"
    assert r.json()["detail"]["max_bytes"] == 4096


def test_chunked_body_over_the_limit_is_413(served):
    """No Content-Length: the limit still holds while streaming (real server, chunked)."""
    srv = served(PMC_MAX_BODY_BYTES="4096")

    def chunks():
        yield b'{"trajectory": {"times": ['
        for _ in range(2000):
            yield b"0.0, "
        yield b"0]}}"

    r = httpx.post(
        f"{srv.url}/v1/schedule",
        content=chunks(),
        timeout=30,
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 413, r.text
    assert not leaks(r.text)


def test_too_many_samples_is_413(make_client):
    c = make_client(max_samples=100)
    r = c.post("/v1/schedule", json=adept_body(samples=101))
    assert r.status_code == 413 and r.json()["detail"]["max_samples"] == 100


def test_an_unexpected_error_leaks_nothing(make_client):
    """A bug (any exception) answers the generic 500 body: no message, path or traceback."""
    c = make_client()

    @c.app.get("/v1/boom")
    async def boom() -> None:
        raise RuntimeError(f"secret detail at {Path(__file__)}")

    r = c.get("/v1/boom")
    assert r.status_code == 500
    assert r.json() == {
        "code": "internal_error",
        "message": "internal server error; the error was logged",
        # only the request's id, by which the logged traceback is found
        "detail": {"request_id": r.headers["x-request-id"]},
    }
    assert "secret" not in r.text and not leaks(r.text)


@pytest.mark.parametrize(
    ("method", "path", "kw"),
    [
        ("GET", "/nope", {}),
        ("DELETE", "/v1/schedule", {}),
        ("POST", "/v1/schedule", {"content": b"{"}),
        ("POST", "/v1/schedule", {"content": b"\x00\xff"}),
        (
            "POST",
            "/v1/schedule",
            {"json": {"trajectory": {"times": [0, 1, 2, 3, 4], "poses": [[9, 9, 9, 9]] * 5}}},
        ),
        ("POST", "/v1/schedule", {"json": {"robot": {"no_such_parameter": 1}}}),
        ("POST", "/v1/schedule", {"json": adept_body(samples=11, robot={"l": -1.0})}),
        ("POST", "/v1/simulate", {"json": {"adept": {"samples": 11}, "Q": [[1]]}}),
        ("GET", "/v1/trajectories/adept?samples=1e999", {}),
        ("GET", "/static/docs/../../../etc/passwd", {}),
    ],
)
def test_error_bodies_leak_no_internals(make_client, method, path, kw):
    r = make_client().request(method, path, **kw)
    assert 400 <= r.status_code < 500, (r.status_code, r.text[:300])
    assert not leaks(r.text), leaks(r.text)
    assert set(r.json()) == {"code", "message", "detail"}


def test_dockerfile_runs_as_non_root():
    text = (REPO / "Dockerfile").read_text()
    instructions = [
        ln.strip() for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")
    ]
    users = [ln.split(None, 1)[1].strip() for ln in instructions if ln.upper().startswith("USER ")]
    assert users, "no USER instruction: the container would run as root"
    final = users[-1].split(":")[0]
    assert final not in ("root", "0"), final
    # the user exists in the image with a non-zero uid, and CMD comes after USER
    created = re.search(r"useradd[^\n]*--uid\s+(\d+)[^\n]*\s" + re.escape(final) + r"\b", text)
    assert created and int(created.group(1)) != 0
    last_user = max(i for i, ln in enumerate(instructions) if ln.upper().startswith("USER "))
    last_cmd = max(i for i, ln in enumerate(instructions) if ln.upper().startswith("CMD"))
    assert last_user < last_cmd
