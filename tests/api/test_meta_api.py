"""``meta`` on every JSON answer of every ``/v1`` operation (walked from the spec), equal for
equal requests but for the request id and the timings."""

from __future__ import annotations

import pytest

from app import __version__
from pmc_core import __version__ as core_version

from .helpers import UNSTABLE_META, stable

#: The example of the robot routes' read paths is the built-in robot ``default``, which has no
#: revisions (404); PUT and DELETE show a cell's name (201, then 204).
READ_ONLY_ANSWERS = {("PUT", 409), ("DELETE", 409), ("GET", 404)}
META_KEYS = {"request_id", "service_version", "library_version", "robot", "options", "computed_ms"}


def _calls(spec):
    """(method, url, json body) of every /v1 operation, with the first example it shows."""
    for path, item in spec["paths"].items():
        if not path.startswith("/v1/"):
            continue
        for method, op in item.items():
            url = path
            for param in op.get("parameters", []):
                if param["in"] == "path":
                    value = next(iter(param["examples"].values()))["value"]
                    url = url.replace("{" + param["name"] + "}", str(value))
            media = op.get("requestBody", {}).get("content", {}).get("application/json")
            body = next(iter(media["examples"].values()))["value"] if media else None
            yield method.upper(), url, body, op


def test_every_json_answer_of_every_operation_carries_meta(client):
    spec = client.get("/openapi.json").json()
    seen = 0
    for method, url, body, op in _calls(spec):
        r = client.request(method, url, json=body, headers={"X-Request-ID": f"meta-{seen}"})
        if not r.headers.get("content-type", "").startswith("application/json"):
            assert "image/" in r.headers.get("content-type", "") or r.status_code == 204, url
            continue
        data = r.json()
        if r.status_code >= 400:
            # only the read-only built-in robot's documented answers may be errors, and the
            # 404 of a stored schedule the example id names (none is stored under it)
            if url.startswith("/v1/schedules/") and r.status_code == 404:
                assert data["detail"]["request_id"] == f"meta-{seen}", url
                continue
            assert (method, r.status_code) in READ_ONLY_ANSWERS and "default" in url, (
                method,
                url,
                r.status_code,
                r.text[:300],
            )
            assert data["detail"]["request_id"] == f"meta-{seen}", url
            continue
        meta = data["meta"]
        assert META_KEYS <= set(meta), (url, meta)
        assert meta["request_id"] == f"meta-{seen}"
        assert (meta["service_version"], meta["library_version"]) == (__version__, core_version)
        assert meta["computed_ms"] >= 0
        # the schema says so too: every model the answer may be has a required meta
        schema = op["responses"][str(r.status_code)]["content"]["application/json"]["schema"]
        for ref in [s["$ref"] for s in schema.get("anyOf", [schema])]:
            model = spec["components"]["schemas"][ref.split("/")[-1]]
            assert "meta" in model["required"], (url, ref)
        seen += 1
    assert seen >= 8


@pytest.mark.parametrize(
    ("url", "body"),
    [
        ("/v1/schedule?include=summary", {"critical_points": "auto"}),
        ("/v1/schedule?include=summary", {"basis": "acceleration", "gain": 0.5}),
        ("/v1/compare/toppra", {"gridpoints": 200}),
    ],
)
def test_equal_requests_give_equal_meta_but_for_id_and_timings(client, url, body):
    spec = client.get("/openapi.json").json()
    example = spec["components"]["schemas"]["Trajectory"]["examples"][0]
    full = {"trajectory": example, **body}
    a, b = client.post(url, json=full).json(), client.post(url, json=full).json()
    assert a["meta"]["request_id"] != b["meta"]["request_id"]
    assert stable(a) == stable(b)
    assert set(UNSTABLE_META) >= {k for k in a["meta"] if a["meta"][k] != b["meta"][k]}


def test_options_are_the_effective_ones(client):
    spec = client.get("/openapi.json").json()
    example = spec["components"]["schemas"]["Trajectory"]["examples"][0]
    meta = client.post(
        "/v1/schedule?include=summary", json={"trajectory": example, "basis": "acceleration"}
    ).json()["meta"]
    opts = meta["options"]
    # the defaults the body left out, as the library applied them
    assert opts["basis"] == "acceleration" and opts["critical_point_method"] == "auto"
    assert opts["gain"] == 1.0  # AUTO_GAIN: the acceleration basis's default
    assert opts["cycle_time"] == pytest.approx(1.0)
    assert opts["cos_beta_max"] == 0.98 and "max_iterations" in opts
    assert "trajectory" not in opts and "robot" not in opts
    assert meta["robot"]["name"] is None and len(meta["robot"]["sha256"]) == 64


def test_the_comparison_times_its_methods_in_meta_only(client):
    spec = client.get("/openapi.json").json()
    example = spec["components"]["schemas"]["Trajectory"]["examples"][0]
    r = client.post("/v1/compare/toppra", json={"trajectory": example, "gridpoints": 200})
    data = r.json()
    assert set(data["meta"]["method_ms"]) == set(data["methods"])
    for method in data["methods"].values():
        assert not any("ms" in key or "time_s" in key for key in method), method


def test_an_adept_answer_with_its_meta_is_a_schedule_body(client):
    cycle = client.get("/v1/trajectories/adept", params={"samples": 51}).json()
    assert "meta" in cycle
    assert client.post("/v1/schedule?include=summary", json=cycle).status_code == 200
