"""Offline /docs and /redoc: assets served by the service itself, no external host."""

from __future__ import annotations

import re

import pytest

_URL_ATTR = re.compile(r"""(?:src|href|url)\s*[:=(]\s*['"]?([^'")\s>]+)""", re.I)
_ANY_HOST = re.compile(r"(?:https?:)?//[a-z0-9.-]+", re.I)


def _referenced(html: str) -> list[str]:
    return _URL_ATTR.findall(html) + re.findall(r"""['"](/static/[^'"]+)['"]""", html)


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_docs_pages_reference_no_external_host(client, page):
    r = client.get(page)
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("text/html")
    html = r.text
    assert not _ANY_HOST.search(html), _ANY_HOST.findall(html)
    assert "cdn" not in html.lower() and "googleapis" not in html
    refs = _referenced(html)
    assert any(ref.endswith(".js") for ref in refs), refs
    for ref in refs:
        if ref.startswith("/static/"):
            asset = client.get(ref)
            assert asset.status_code == 200, ref
            assert len(asset.content) > 1000, ref


def test_assets_have_proper_types(client):
    js = client.get("/static/docs/swagger-ui-bundle.js")
    assert js.status_code == 200 and "javascript" in js.headers["content-type"]
    css = client.get("/static/docs/swagger-ui.css")
    assert css.status_code == 200 and css.headers["content-type"].startswith("text/css")
    assert client.get("/static/docs/redoc.standalone.js").status_code == 200


def test_swagger_ui_does_not_call_the_online_validator(client):
    assert '"validatorUrl": null' in client.get("/docs").text


def test_docs_respect_root_path(make_client):
    from fastapi.testclient import TestClient

    c = make_client()
    proxied = TestClient(c.app, root_path="/pmc")
    html = proxied.get("/docs").text
    assert "/pmc/static/docs/swagger-ui-bundle.js" in html and "/pmc/openapi.json" in html


def test_oauth_redirect_page(client):
    assert client.get("/docs/oauth2-redirect").status_code == 200


def test_the_docs_example_trajectory_schedules(client):
    """ "Try it out" in /docs starts from the schema's example: it must be a valid request."""
    spec = client.get("/openapi.json").json()
    example = spec["components"]["schemas"]["Trajectory"]["examples"][0]
    r = client.post("/v1/schedule", json={"trajectory": example})
    assert r.status_code == 200, r.text


def test_every_schedule_body_example_of_the_docs_schedules(client):
    """The request-body examples of POST /v1/schedule ("Try it out" starts from the first) are
    valid requests; the trajectory's N >= 5 is declared as minItems, its check and message
    stay the library's."""
    spec = client.get("/openapi.json").json()
    media = spec["paths"]["/v1/schedule"]["post"]["requestBody"]["content"]["application/json"]
    examples = media["examples"]
    assert list(examples)[:2] == ["pick_place", "adept"]  # a motion by its points first
    for name, ex in examples.items():
        r = client.post("/v1/schedule", json=ex["value"])
        assert r.status_code == 200, (name, r.text)
        assert r.json()["cycle_time"] == ex["value"].get("cycle_time", 1.0)
    props = spec["components"]["schemas"]["Trajectory"]["properties"]
    assert props["times"]["minItems"] == props["poses"]["minItems"] == 5
    short = {
        "times": [0.0, 0.1, 0.2, 0.3],
        "poses": examples["adept"]["value"]["trajectory"]["poses"][:4],
    }
    r = client.post("/v1/schedule", json={"trajectory": short})
    assert r.status_code == 422
    assert r.json()["message"] == "times: at least 5 samples are needed, got 4"
    assert r.json()["detail"]["field"] == "trajectory.times"


def test_every_body_example_of_every_operation_answers(client):
    """Every JSON operation shows examples in /docs ("Try it out" starts from the first;
    without one Swagger UI fills the schema's placeholders, which /v1/simulate and
    /v1/cycle-time/minimum answered with 422), and each is a valid request."""
    spec = client.get("/openapi.json").json()
    posted = 0
    for path, item in spec["paths"].items():
        for method, op in item.items():
            media = op.get("requestBody", {}).get("content", {}).get("application/json")
            if media is None:
                continue
            assert media.get("examples"), f"{method} {path}: no example body"
            # a name nobody stored; identify reads the profile, so it takes the path's own
            # example, the built-in `default` ("Try it out" sends it too)
            url = path.replace(
                "{name}", "default" if path.endswith("/identify") else "try-it-example"
            )
            # the read-only built-in robot's PUT documents its 409 as its only answer
            ok = {int(s) for s in op["responses"] if s.startswith("2")} or {409}
            for name, ex in media["examples"].items():
                r = client.request(method, url, json=ex["value"])
                assert r.status_code in ok, (path, name, r.status_code, r.text)
                posted += 1
    assert posted >= 12
