"""``/v1/robots``: the built-in default, stored profiles (SQLite file in ``tmp_path``), robot
names in every operation and ``meta.robot`` in every answer."""

from __future__ import annotations

import hashlib
import json
from typing import Any

import pytest

from app.store import parameters_sha256
from pmc_core import PARAMETER_UNITS, PMCParameters

from .helpers import adept_body, check_error, post_json, stable

SMALL = 101


@pytest.fixture
def store_client(make_client, tmp_path):
    """A client whose store is an empty SQLite file of its own."""
    return make_client(data_dir=tmp_path)


def _put(client, name: str, parameters: dict[str, float], **kw: Any) -> Any:
    headers = kw.pop("headers", {})
    return client.put(f"/v1/robots/{name}", json={"parameters": parameters, **kw}, headers=headers)


def test_robots_default_has_every_parameter_with_unit(client):
    data = client.get("/v1/robots/default").json()
    assert data["name"] == "default"
    assert data["parameters"] == PMCParameters.describe()
    assert {k: v["unit"] for k, v in data["parameters"].items()} == PARAMETER_UNITS
    assert {k: v["value"] for k, v in data["parameters"].items()} == PMCParameters().to_dict()


def test_canonical_sha256_is_sorted_compact_json_of_the_full_set():
    """Independent of orjson: the standard library's compact sorted JSON of the same floats."""
    for params in (PMCParameters(), PMCParameters(tau_max=8.0, payload=0.35, m_arm=1.25)):
        text = json.dumps(params.to_dict(), sort_keys=True, separators=(",", ":"))
        assert parameters_sha256(params) == hashlib.sha256(text.encode()).hexdigest()


def test_put_stores_revisions_with_etag_and_full_set(store_client):
    c = store_client
    r = _put(c, "cell-7", {"tau_max": 8.0, "payload": 0.35}, description="gripper G2")
    assert r.status_code == 201, r.text
    assert r.headers["etag"] == '"cell-7@1"'
    assert r.headers["location"] == "/v1/robots/cell-7/revisions/1"
    first = r.json()
    full = PMCParameters(tau_max=8.0, payload=0.35)
    assert first["name"] == "cell-7" and first["revision"] == 1
    assert first["parameters"] == full.to_dict()
    assert first["sha256"] == parameters_sha256(full)
    assert first["description"] == "gripper G2"
    assert first["created_at"].endswith("Z")
    second = _put(c, "cell-7", {"tau_max": 9.0}).json()
    assert second["revision"] == 2 and second["description"] == ""
    got = c.get("/v1/robots/cell-7")
    assert got.status_code == 200 and got.headers["etag"] == '"cell-7@2"'
    assert stable(got.json()) == stable(second)
    one = c.get("/v1/robots/cell-7/revisions/1")
    assert stable(one.json()) == stable(first) and one.headers["etag"] == '"cell-7@1"'
    _put(c, "a.b_c-9", {})
    listed = c.get("/v1/robots").json()["robots"]
    assert [(e["name"], e["revision"]) for e in listed] == [("a.b_c-9", 1), ("cell-7", 2)]
    assert listed[1] == {k: v for k, v in second.items() if k not in ("parameters", "meta")}


def test_if_match_guards_a_put_and_a_delete(store_client):
    c = store_client
    _put(c, "cell-7", {"tau_max": 8.0})
    ok = _put(c, "cell-7", {"tau_max": 7.0}, headers={"If-Match": '"cell-7@1"'})
    assert ok.status_code == 201 and ok.json()["revision"] == 2
    stale = _put(c, "cell-7", {"tau_max": 6.0}, headers={"If-Match": '"cell-7@1"'})
    check_error(stale, 412, "precondition_failed", field="If-Match", current='"cell-7@2"')
    assert c.get("/v1/robots/cell-7").json()["revision"] == 2  # nothing stored
    check_error(c.get("/v1/robots/cell-7/revisions/3"), 404, "unknown_revision")
    weak = _put(c, "cell-7", {}, headers={"If-Match": 'W/"cell-7@2"'})
    check_error(weak, 412, "precondition_failed")
    assert _put(c, "cell-7", {}, headers={"If-Match": "*"}).json()["revision"] == 3
    check_error(_put(c, "new", {}, headers={"If-Match": "*"}), 412, "precondition_failed")
    check_error(
        c.delete("/v1/robots/cell-7", headers={"If-Match": '"cell-7@2"'}),
        412,
        "precondition_failed",
    )
    assert c.delete("/v1/robots/cell-7", headers={"If-Match": '"cell-7@3"'}).status_code == 204


def test_delete_keeps_revisions_readable(store_client, body):
    c = store_client
    _put(c, "cell-7", {"tau_max": 8.0})
    r = c.delete("/v1/robots/cell-7")
    assert r.status_code == 204 and r.content == b""
    check_error(c.get("/v1/robots/cell-7"), 404, "unknown_robot", field="name")
    check_error(c.delete("/v1/robots/cell-7"), 404, "unknown_robot")
    assert c.get("/v1/robots/cell-7/revisions/1").json()["parameters"]["tau_max"] == 8.0
    assert c.get("/v1/robots").json()["robots"] == []
    small = adept_body(SMALL)
    by_name = post_json(c, "/v1/schedule?include=summary", {**small, "robot": "cell-7"})
    check_error(by_name, 404, "unknown_robot", field="robot")
    pinned = post_json(c, "/v1/schedule?include=summary", {**small, "robot": "cell-7@1"})
    assert pinned.status_code == 200  # a revision stays usable for traceability
    again = _put(c, "cell-7", {"tau_max": 9.0})
    assert again.json()["revision"] == 2  # numbering goes on, no revision reused


@pytest.mark.parametrize("method", ["put", "delete"])
def test_default_is_read_only(store_client, method):
    c = store_client
    r = _put(c, "default", {"tau_max": 8.0}) if method == "put" else c.delete("/v1/robots/default")
    check_error(r, 409, "read_only_robot", field="name")
    check_error(c.get("/v1/robots/default/revisions/1"), 404, "unknown_revision")
    assert c.get("/v1/robots/default").json()["name"] == "default"


@pytest.mark.parametrize("name", ["bad name", "a" * 65, "caf\u00e9", "x@1", "semi;colon", "%2e%2e"])
def test_bad_names_are_422_naming_the_field(store_client, name):
    put, get = _put(store_client, name, {}), store_client.get(f"/v1/robots/{name}")
    if name == "%2e%2e":  # '..' fits the pattern, but no URL can address it: not stored
        check_error(put, 422, "invalid_name", field="name")
        assert get.status_code == 404
        return
    for r in (put, get):
        check_error(r, 422, "invalid_request", field="name")


@pytest.mark.parametrize(
    "parameters, code, field",
    [
        ({"tau_maxx": 8.0}, "invalid_parameter", "parameters.tau_maxx"),
        ({"tau_max": -1.0}, "invalid_parameter", "parameters.tau_max"),
        ({"payload": -0.1}, "invalid_parameter", "parameters.payload"),
        ({"tau_max": "8"}, "invalid_request", "parameters.tau_max"),
    ],
)
def test_bad_parameters_are_422_naming_the_field(store_client, parameters, code, field):
    check_error(_put(store_client, "cell-7", parameters), 422, code, field=field)
    check_error(store_client.get("/v1/robots/cell-7"), 404, "unknown_robot")  # nothing stored


def test_bad_bodies_and_revisions(store_client):
    c = store_client
    r = c.put("/v1/robots/x", json={"parameters": {}, "colour": "red"})
    check_error(r, 422, "unknown_field", field="colour")
    check_error(c.get("/v1/robots/x/revisions/0"), 422, "invalid_request", field="revision")
    check_error(c.get("/v1/robots/x/revisions/1"), 404, "unknown_robot", field="name")
    check_error(c.get("/v1/robots/ghost"), 404, "unknown_robot", field="name")


@pytest.mark.parametrize(
    "robot, code, status",
    [
        ("ghost", "unknown_robot", 404),
        ("cell-7@2", "unknown_revision", 404),
        ("default@1", "unknown_revision", 404),
        ("cell 7", "invalid_request", 422),
        ("cell-7@0", "invalid_request", 422),
        (7, "invalid_request", 422),
    ],
)
def test_bad_robot_names_in_a_body(store_client, robot, code, status):
    _put(store_client, "cell-7", {"tau_max": 8.0})
    r = post_json(
        store_client, "/v1/schedule?include=summary", {**adept_body(SMALL), "robot": robot}
    )
    check_error(r, status, code, field="robot")


def _strip(answer: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in answer.items() if k != "meta"}


def test_schedule_by_name_equals_inline_overrides(store_client):
    c = store_client
    overrides = {"tau_max": 8.0, "payload": 0.35, "m_arm": 1.7}
    _put(c, "cell-7", overrides)
    _put(c, "cell-7", {"tau_max": 9.0})
    small = adept_body(SMALL)
    inline = post_json(c, "/v1/schedule", {**small, "robot": overrides}).json()
    pinned = post_json(c, "/v1/schedule", {**small, "robot": "cell-7@1"}).json()
    latest = post_json(c, "/v1/schedule", {**small, "robot": "cell-7"}).json()
    latest_inline = post_json(c, "/v1/schedule", {**small, "robot": {"tau_max": 9.0}}).json()
    assert _strip(pinned) == _strip(inline)
    assert _strip(latest) == _strip(latest_inline) != _strip(inline)
    sha1 = parameters_sha256(PMCParameters(**overrides))
    assert inline["meta"]["robot"] == {"name": None, "revision": None, "sha256": sha1}
    assert pinned["meta"]["robot"] == {"name": "cell-7", "revision": 1, "sha256": sha1}
    assert latest["meta"]["robot"]["revision"] == 2
    assert latest["meta"]["robot"]["sha256"] == latest_inline["meta"]["robot"]["sha256"]


def test_top_level_payload_on_a_profile(store_client):
    c = store_client
    _put(c, "cell-7", {"tau_max": 8.0})
    small = adept_body(SMALL)
    named = post_json(
        c, "/v1/schedule?include=summary", {**small, "robot": "cell-7", "payload": 0.5}
    )
    inline = post_json(
        c, "/v1/schedule?include=summary", {**small, "robot": {"tau_max": 8.0}, "payload": 0.5}
    )
    assert _strip(named.json()) == _strip(inline.json())
    meta = named.json()["meta"]["robot"]
    assert meta["name"] == "cell-7" and meta["revision"] == 1
    assert meta["sha256"] == parameters_sha256(PMCParameters(tau_max=8.0, payload=0.5))
    bad = post_json(c, "/v1/schedule", {**small, "robot": "cell-7", "payload": -1.0})
    check_error(bad, 422, "invalid_request", field="payload")


def test_meta_robot_on_every_operation(store_client):
    c = store_client
    _put(c, "cell-7", {"tau_max": 12.0})
    sha = c.get("/v1/robots/cell-7").json()["sha256"]
    want = {"robot": {"name": "cell-7", "revision": 1, "sha256": sha}}
    small = adept_body(SMALL)
    cases = [
        ("/v1/schedule", {**small, "robot": "cell-7"}),
        ("/v1/schedule?include=summary", {**small, "robot": "cell-7"}),
        ("/v1/compare/toppra", {**small, "robot": "cell-7", "gridpoints": 100}),
        ("/v1/cycle-time/minimum", {**small, "robot": "cell-7@1", "knots": 8, "toppra": False}),
        (
            "/v1/simulate?include=summary",
            {"adept": {"frequency": 2.0, "samples": SMALL}, "robot": "cell-7",
             "control_rate": 1000.0},
        ),
    ]  # fmt: skip
    for url, body in cases:
        r = post_json(c, url, body)
        assert r.status_code == 200, (url, r.text[:300])
        assert {"robot": r.json()["meta"]["robot"]} == want, url
    default = post_json(c, "/v1/schedule?include=summary", small).json()["meta"]
    assert {"robot": default["robot"]} == {
        "robot": {"name": None, "revision": None, "sha256": parameters_sha256(PMCParameters())}
    }
    named_default = post_json(c, "/v1/schedule?include=summary", {**small, "robot": "default"})
    assert named_default.json()["meta"]["robot"] == {**default["robot"], "name": "default"}
    for url in ("/v1/schedule/plot?format=svg", "/v1/compare/toppra/plot?format=svg"):
        r = post_json(c, url, {**small, "robot": "cell-7", "gridpoints": 100} if "compare" in url
                      else {**small, "robot": "cell-7"})  # fmt: skip
        assert r.status_code == 200, r.text[:300]
        assert r.headers["x-robot"] == f"cell-7@1 {sha}"


def test_database_unreachable_fails_readiness_not_inline_requests(make_client, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")  # the data directory cannot be created under a file
    c = make_client(data_dir=blocker / "data")
    r = c.get("/readyz")
    assert r.status_code == 503
    assert r.json()["checks"]["database"].startswith("unreachable")
    small = adept_body(SMALL)
    assert post_json(c, "/v1/schedule?include=summary", small).status_code == 200
    by_name = post_json(c, "/v1/schedule?include=summary", {**small, "robot": "cell-7"})
    check_error(by_name, 503, "database_unavailable")
    check_error(_put(c, "cell-7", {}), 503, "database_unavailable")


def test_openapi_documents_the_robot_routes(client):
    doc = client.get("/openapi.json").json()
    paths = doc["paths"]
    for path, method, statuses in [
        ("/v1/robots", "get", {"200", "401", "503"}),
        ("/v1/robots/{name}", "get", {"200", "401", "404", "422", "503"}),
        ("/v1/robots/{name}", "put", {"201", "401", "409", "412", "422", "503"}),
        ("/v1/robots/{name}", "delete", {"204", "401", "404", "409", "412", "422", "503"}),
        ("/v1/robots/{name}/revisions/{revision}", "get", {"200", "401", "404", "422", "503"}),
    ]:
        op = paths[path][method]
        assert statuses <= set(op["responses"]), (path, method, set(op["responses"]))
        for status, resp in op["responses"].items():
            if status[0] in "45":
                ref = resp["content"]["application/json"]["schema"]["$ref"]
                assert ref.endswith("/ErrorBody"), (path, method, status)
        for param in op.get("parameters", []):
            if param["in"] == "path":  # reads show the built-in robot, writes a cell's name
                values = [e["value"] for e in param["examples"].values()]
                name = ["cell-7"] if method in ("put", "delete") else ["default"]
                assert values == (name if param["name"] == "name" else [1])
    for path in ("/v1/schedule", "/v1/compare/toppra", "/v1/cycle-time/minimum", "/v1/simulate"):
        assert {"404", "503"} <= set(paths[path]["post"]["responses"]), path
    for name in ("ScheduleSummary", "ScheduleResponse", "CompareToppraResponse",
                 "MinimumCycleTimeResponse", "SimulateResponse"):  # fmt: skip
        schema = doc["components"]["schemas"][name]
        assert "meta" in schema["required"] and schema["properties"]["meta"]["$ref"].endswith(
            "/Meta"
        ), name


def test_405_allows_every_method_of_the_path(client):
    """One route per method on /v1/robots/{name}: Allow lists them all, not the first."""
    for path in ("/v1/robots/cell-7", "/v1/robots/default"):
        r = client.patch(path)
        check_error(r, 405, "method_not_allowed")
        assert r.headers["allow"] == "GET, PUT, DELETE"
    assert client.get("/v1/schedule").headers["allow"] == "POST"


def _csv(samples: int = 51) -> bytes:
    body = adept_body(samples)["trajectory"]
    rows = [
        f"{t},{x},{y},{z},{p}" for t, (x, y, z, p) in zip(body["times"], body["poses"], strict=True)
    ]
    return ("t,x,y,z,phi\n" + "\n".join(rows) + "\n").encode()


@pytest.mark.parametrize(
    "url",
    [
        "/v1/schedule?include=summary",
        "/v1/schedule/plot?format=svg",
        "/v1/compare/toppra/plot?format=svg&gridpoints=40",
    ],
)
def test_a_csv_body_names_its_robot_in_the_query(store_client, url):
    """Every operation that takes a text/csv body takes ``robot`` (a name or name@revision)
    in the query, as a JSON body takes it as a field; the answer says which was used."""
    c = store_client
    assert _put(c, "cell-7", {"tau_max": 5.0}).status_code == 201
    assert _put(c, "cell-7", {"tau_max": 6.0}).status_code == 201
    csv = {"content-type": "text/csv"}
    for ref, revision in (("cell-7", 2), ("cell-7@1", 1)):
        sep = "&" if "?" in url else "?"
        r = c.post(f"{url}{sep}robot={ref}", content=_csv(), headers=csv)
        assert r.status_code == 200, r.text
        if "plot" in url:
            assert r.headers["x-robot"].startswith(f"cell-7@{revision} "), r.headers
        else:
            assert r.json()["meta"]["robot"]["revision"] == revision
            assert r.json()["limits"]["tau_max"] == 5.0 + revision - 1
    check_error(c.post(f"{url}&robot=nobody", content=_csv(), headers=csv), 404, "unknown_robot")
    bad = check_error(
        c.post(f"{url}&robot=a b", content=_csv(), headers=csv), 422, "invalid_request"
    )
    assert bad["detail"]["field"] == "robot", bad


def test_the_robot_query_beside_a_json_body_must_agree_with_it(store_client):
    c = store_client
    assert _put(c, "cell-7", {}).status_code == 201
    body = adept_body(51, robot="cell-7")
    ok = post_json(c, "/v1/schedule?include=summary&robot=cell-7", body)
    assert ok.status_code == 200, ok.text
    clash = post_json(c, "/v1/schedule?include=summary&robot=cell-7@1", body)
    err = check_error(clash, 422, "invalid_request", field="robot", type="conflict")
    assert err["detail"]["body_field"] == "robot"
