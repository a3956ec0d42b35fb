"""The committed openapi/openapi.json is what the app serves; operationIds are stable."""

from __future__ import annotations

import json
from pathlib import Path

from app.openapi import DEFAULT_PATH, render, spec

OPERATIONS = {
    ("post", "/v1/schedule"): "schedule_trajectory",
    ("post", "/v1/compare/toppra"): "compare_toppra",
    ("get", "/v1/trajectories/adept"): "get_adept_cycle",
    ("get", "/v1/robots"): "list_robots",
    ("get", "/v1/robots/{name}"): "get_robot",
    ("put", "/v1/robots/{name}"): "put_robot",
    ("delete", "/v1/robots/{name}"): "delete_robot",
    ("get", "/v1/robots/{name}/revisions/{revision}"): "get_robot_revision",
    ("post", "/v1/robots/{name}/identify"): "identify_robot",
    ("get", "/v1/trajectories/excitation"): "get_excitation_trajectory",
    ("get", "/healthz"): "get_health",
    ("get", "/readyz"): "get_readiness",
    ("get", "/metrics"): "get_metrics",
}


def test_committed_spec_matches_the_app(client):
    committed = Path(DEFAULT_PATH).read_text(encoding="utf-8")
    served = client.get("/openapi.json").json()
    assert json.loads(committed) == served, "openapi/openapi.json is stale: run `make openapi`"
    assert committed == render(spec()), "openapi/openapi.json is not as `make openapi` writes it"


def test_operation_ids_are_stable(client):
    """These ids are what generated clients call; other routes may come, these stay."""
    doc = client.get("/openapi.json").json()
    found = {(m, p): op["operationId"] for p, ops in doc["paths"].items() for m, op in ops.items()}
    assert {k: found.get(k) for k in OPERATIONS} == OPERATIONS
    ids = list(found.values())
    assert len(ids) == len(set(ids))
    # every id is written by hand, none generated from the path ("..._v1_schedule_post")
    assert not [
        i for i in ids if i.endswith(("_get", "_post", "_put", "_delete")) or "_v1_" in i
    ], ids


def test_no_operation_of_its_own_for_the_built_in_robot(client):
    """``default`` is a name like any other: ``get_robot`` answers it, ``put_robot`` and
    ``delete_robot`` answer it 409 ``read_only_robot`` (documented there). The operations
    that only ever answered 409 (``put_default_robot``, ``delete_default_robot``) and the
    second GET (``get_default_robot``) were dropped: the spec states what exists."""
    doc = client.get("/openapi.json").json()
    assert "/v1/robots/default" not in doc["paths"]
    ids = {op["operationId"] for ops in doc["paths"].values() for op in ops.values()}
    assert not ids & {"get_default_robot", "put_default_robot", "delete_default_robot"}
    named = doc["paths"]["/v1/robots/{name}"]
    assert "409" in named["put"]["responses"] and "409" in named["delete"]["responses"]
    for method in ("put", "delete"):
        param = next(p for p in named[method]["parameters"] if p["name"] == "name")
        assert "read_only_robot" in param["description"]
    assert client.get("/v1/robots/default").json()["name"] == "default"
    assert client.put("/v1/robots/default", json={"parameters": {}}).json()["code"] == (
        "read_only_robot"
    )
    assert client.delete("/v1/robots/default").json()["code"] == "read_only_robot"


def test_spec_does_not_depend_on_settings(make_client):
    a = make_client().get("/openapi.json").json()
    b = (
        make_client(api_key="k", max_samples=10, cors_origins="http://x")
        .get("/openapi.json")
        .json()
    )
    assert a == b


def test_schedule_documents_errors_and_both_answers(client):
    op = client.get("/openapi.json").json()["paths"]["/v1/schedule"]["post"]
    assert {"200", "401", "413", "422"} <= set(op["responses"])
    schema = op["responses"]["200"]["content"]["application/json"]["schema"]
    refs = json.dumps(schema)
    assert "ScheduleResponse" in refs and "ScheduleSummary" in refs
    assert op["security"] == [{"ApiKey": []}]
