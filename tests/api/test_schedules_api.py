"""``/v1/schedules``: a schedule stored once under a content-addressed id and read page by page.

Against independent truths: the stateless ``POST /v1/schedule`` cam table (and JSON
setpoints) of the same body and output is the whole table the pages must concatenate to;
the library's own schedule of the same motion gives the summary."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pytest

from app.schemas.motion import EXAMPLE_PICK_PLACE
from app.services import schedules as schedules_service

from .helpers import adept_body, check_error, post_json

OUTPUT = {"period": 0.004, "fields": ["psi", "psi_dot"], "decimals": 6}
BODY: dict[str, Any] = {**EXAMPLE_PICK_PLACE, "output": OUTPUT}
#: The lines of a cam table that belong to one request (every other line is the schedule's).
PER_REQUEST = (b"# meta.request_id", b"# meta.computed_ms")


@pytest.fixture
def c(make_client, tmp_path):
    return make_client(data_dir=tmp_path / "data")


def _store(c, body=BODY, status=201, **kw):
    r = post_json(c, "/v1/schedules", body, **kw)
    assert r.status_code == status, r.text
    return r


def _pages(c, sid, *, csv, **query):
    """Every page from offset 0, following next_offset (and the Link header)."""
    headers = {"accept": "text/csv"} if csv else {}
    pages, offset = [], 0
    while offset is not None:
        params = {**query, "offset": offset}
        r = c.get(f"/v1/schedules/{sid}/setpoints", params=params, headers=headers)
        assert r.status_code == 200, r.text
        pages.append(r)
        if csv:
            line = next(x for x in r.text.splitlines() if x.startswith("# page.next_offset:"))
            nxt = line.split(": ", 1)[1]
            offset = None if nxt == "null" else int(nxt)
        else:
            offset = r.json()["next_offset"]
        assert ("link" in r.headers) == (offset is not None), r.headers
        if offset is not None:
            assert f"offset={offset}" in r.headers["link"] and 'rel="next"' in r.headers["link"]
    return pages


def _rows(text: str) -> list[str]:
    lines = [x for x in text.splitlines() if not x.startswith("#")]
    return lines[1:]  # the header first


def test_a_repeated_post_is_the_same_id_without_computing(c, monkeypatch):
    first = _store(c, {**BODY, "label": "tray B7"})
    sid = first.json()["id"]
    assert len(sid) == 32 and first.headers["location"] == f"/v1/schedules/{sid}"
    assert first.json()["links"] == {"self": f"/v1/schedules/{sid}",
                                     "setpoints": f"/v1/schedules/{sid}/setpoints"}  # fmt: skip
    calls: list[object] = []
    monkeypatch.setattr(schedules_service, "schedule_request",
                        lambda *a, **k: calls.append(a))  # fmt: skip
    again = _store(c, {**BODY, "label": "another"}, status=200)
    assert again.json()["id"] == sid and calls == []  # nothing recomputed
    assert again.json()["label"] == "tray B7"  # the label is not part of the id
    assert again.json()["summary"] == first.json()["summary"]
    assert again.json()["meta"]["request_id"] != first.json()["meta"]["request_id"]


def test_the_same_request_in_other_units_has_the_canonical_form_in_si(c):
    sid = _store(c).json()["id"]
    req = c.get(f"/v1/schedules/{sid}").json()["request"]
    assert req["motion"]["start"] == pytest.approx([0.15, 0.362132034, -0.45, 0.0])
    assert req["motion"]["end"][3] == pytest.approx(-np.pi)
    assert req["motion"]["lift"] == pytest.approx(0.025) and req["motion"]["samples"] == 1001
    assert req["units"] == {"length": "mm", "angle": "deg"}  # the answers' units
    assert req["robot"]["name"] is None and len(req["robot"]["sha256"]) == 64
    assert "label" not in req and "meta" not in req


def test_another_robot_revision_or_library_version_is_another_id(c, monkeypatch):
    assert c.put("/v1/robots/cell-7", json={"parameters": {}}).status_code == 201
    a = _store(c, {**BODY, "robot": "cell-7"}).json()["id"]
    assert c.put("/v1/robots/cell-7", json={"parameters": {"payload": 0.5}}).status_code == 201
    b = _store(c, {**BODY, "robot": "cell-7"}).json()["id"]
    pinned = _store(c, {**BODY, "robot": "cell-7@1"}, status=200).json()["id"]
    monkeypatch.setattr(schedules_service, "LIBRARY_VERSION", "9.9.9")
    d = _store(c, {**BODY, "robot": "cell-7@1"}).json()["id"]
    assert len({a, b, d}) == 3 and pinned == a


def test_pages_of_any_size_concatenate_to_the_one_shot_table(c):
    sid = _store(c).json()["id"]
    whole = post_json(c, "/v1/schedule", BODY, headers={"accept": "text/csv"})
    assert whole.status_code == 200
    for max_bytes in (2048, 4000, 20000, None):
        query = {} if max_bytes is None else {"max_bytes": max_bytes}
        pages = _pages(c, sid, csv=True, **query)
        rows = [r for p in pages for r in _rows(p.text)]
        assert rows == _rows(whole.text), max_bytes  # the rows, exactly
        for p in pages:
            assert max_bytes is None or len(p.content) <= max_bytes
            # every page is a whole cam table: the one-shot's lines but the per-request ones
            keep = [x for x in whole.content.splitlines(keepends=True)
                    if x.startswith(b"# meta.") and not x.startswith(PER_REQUEST)]  # fmt: skip
            assert p.content.startswith(b"".join(keep)), p.text[:500]
            assert _rows(p.text)[0] if p.text else True
        if max_bytes == 2048:
            assert len(pages) > 5


def test_json_pages_concatenate_to_the_stateless_setpoints(c):
    sid = _store(c).json()["id"]
    full = post_json(c, "/v1/schedule?include=setpoints", BODY).json()["setpoints"]
    pages = _pages(c, sid, csv=False, max_bytes=3000)
    assert len(pages) > 3 and all(len(p.content) <= 3000 for p in pages)
    joined = {k: [x for p in pages for x in p.json()[k]] for k in ("times", "psi", "psi_dot")}
    assert joined == {k: full[k] for k in joined}
    first = pages[0].json()
    assert first["total"] == full["total"] == 251 and first["offset"] == 0
    assert sum(p.json()["count"] for p in pages) == 251
    assert "request_id" not in first["meta"] and first["id"] == sid


def test_a_page_is_immutable_with_an_etag_and_a_robot_put_changes_nothing(c):
    assert c.put("/v1/robots/cell-7", json={"parameters": {}}).status_code == 201
    sid = _store(c, {**BODY, "robot": "cell-7"}).json()["id"]
    url = f"/v1/schedules/{sid}/setpoints?max_bytes=4000&offset=60"
    a = c.get(url, headers={"accept": "text/csv", "x-request-id": "one"})
    assert c.put("/v1/robots/cell-7", json={"parameters": {"tau_max": 5.0}}).status_code == 201
    b = c.get(url, headers={"accept": "text/csv", "x-request-id": "two"})
    assert a.content == b.content and a.headers["etag"] == b.headers["etag"]
    assert "max-age" in a.headers["cache-control"]
    hit = c.get(url, headers={"accept": "text/csv", "if-none-match": a.headers["etag"]})
    assert hit.status_code == 304 and not hit.content
    other = c.get(url, headers={"if-none-match": a.headers["etag"]})  # JSON: another ETag
    assert other.status_code == 200 and other.headers["etag"] != a.headers["etag"]
    res = c.get(f"/v1/schedules/{sid}")
    assert res.json()["robot"]["revision"] == 1 and res.json()["meta"]["robot"]["revision"] == 1
    assert c.get(f"/v1/schedules/{sid}", headers={"if-none-match": res.headers["etag"]}
                 ).status_code == 304  # fmt: skip


def test_the_list_is_newest_first_keyset_paginated_and_filtered(c):
    ids = []
    for i in range(5):
        body = {**BODY, "cycle_time": 1.0 + 0.1 * i, "label": "even" if i % 2 == 0 else None}
        ids.append(_store(c, {k: v for k, v in body.items() if v is not None}).json()["id"])
    seen, url = [], "/v1/schedules?limit=2"
    while url:
        page = c.get(url).json()
        assert len(page["schedules"]) <= 2
        seen += [s["id"] for s in page["schedules"]]
        url = page["next"]
    assert seen == ids[::-1]
    even = c.get("/v1/schedules", params={"label": "even"}).json()["schedules"]
    assert [s["id"] for s in even] == [ids[4], ids[2], ids[0]]
    assert c.get("/v1/schedules", params={"robot": "cell-7"}).json()["schedules"] == []
    check_error(c.get("/v1/schedules", params={"after": "f" * 32}), 404, "unknown_schedule")


def test_retention_keeps_the_newest_and_the_labelled(make_client, tmp_path):
    c = make_client(data_dir=tmp_path / "d", schedule_max=3, schedule_ttl=0)
    ids = [_store(c, {**BODY, "cycle_time": 1.0 + 0.1 * i, **({"label": "keep"} if i == 0 else {})}
                  ).json()["id"] for i in range(5)]  # fmt: skip
    kept = [s["id"] for s in c.get("/v1/schedules").json()["schedules"]]
    assert kept == [ids[4], ids[3], ids[0]]  # the oldest unlabelled left first
    c2 = make_client(data_dir=tmp_path / "ttl", schedule_ttl=1.0)
    old = _store(c2).json()["id"]
    time.sleep(1.5)  # old is more than a second old now, however loaded the machine
    new = _store(c2, {**BODY, "cycle_time": 1.25}).json()["id"]
    assert [s["id"] for s in c2.get("/v1/schedules").json()["schedules"]] == [new]
    check_error(c2.get(f"/v1/schedules/{old}"), 404, "unknown_schedule")


def test_a_stored_schedule_outlives_the_service(make_client, tmp_path):
    sid = _store(make_client(data_dir=tmp_path / "keep")).json()["id"]
    again = make_client(data_dir=tmp_path / "keep")
    assert again.get(f"/v1/schedules/{sid}").status_code == 200
    assert again.get(f"/v1/schedules/{sid}/setpoints").status_code == 200


def test_delete_then_404_everywhere(c):
    sid = _store(c).json()["id"]
    assert c.delete(f"/v1/schedules/{sid}").status_code == 204
    for r in (c.get(f"/v1/schedules/{sid}"), c.get(f"/v1/schedules/{sid}/setpoints"),
              c.delete(f"/v1/schedules/{sid}")):  # fmt: skip
        check_error(r, 404, "unknown_schedule", field="id")
    assert _store(c).json()["id"] == sid  # the same request stored again: the same id


@pytest.mark.parametrize("bad", ["nope", "0" * 31, "G" * 32, "0" * 33])
def test_an_unknown_or_malformed_id_is_404(c, bad):
    check_error(c.get(f"/v1/schedules/{bad}"), 404, "unknown_schedule")
    check_error(c.get(f"/v1/schedules/{bad}/setpoints"), 404, "unknown_schedule")


def test_page_errors_name_their_parameter(c):
    sid = _store(c).json()["id"]
    url = f"/v1/schedules/{sid}/setpoints"
    err = check_error(c.get(url, params={"max_bytes": 1024}, headers={"accept": "text/csv"}),
                      422, "invalid_request", field="max_bytes")  # fmt: skip
    assert err["detail"]["needed"] > 1024 and str(err["detail"]["needed"]) in err["message"]
    check_error(c.get(url, params={"max_bytes": 1000}), 422, "invalid_request", field="max_bytes")
    err = check_error(c.get(url, params={"period": 0.003}), 422, "invalid_parameter",
                      field="period")  # fmt: skip
    assert "nearest periods" in err["message"]
    check_error(c.get(url, params={"fields": "psi,speed"}), 422, "invalid_parameter",
                field="fields")  # fmt: skip
    check_error(c.get(url, params={"period": 0.004, "samples": 11}), 422, "invalid_request")
    bare = _store(c, {k: v for k, v in BODY.items() if k != "output"}).json()["id"]
    check_error(c.get(f"/v1/schedules/{bare}/setpoints"), 422, "invalid_request", field="period")
    assert c.get(f"/v1/schedules/{bare}/setpoints", params={"samples": 11}).json()["total"] == 11


def test_a_body_the_schedule_rejects_is_rejected_the_same_and_nothing_is_stored(c):
    bad = {**BODY, "motion": {**BODY["motion"], "end": [900.0, 150.0, -450.0, -180.0]}}
    want = post_json(c, "/v1/schedule", bad).json()
    got = check_error(post_json(c, "/v1/schedules", bad), 422, want["code"])
    assert got["detail"]["field"] == want["detail"]["field"] == "motion.end"
    check_error(post_json(c, "/v1/schedules", {**BODY, "label": ""}), 422, "invalid_request",
                field="label")  # fmt: skip
    assert c.get("/v1/schedules").json()["schedules"] == []


def test_a_csv_body_with_its_options_and_label_in_the_query(c):
    body = adept_body(101)["trajectory"]
    csv = "t,x,y,z,phi\n" + "".join(
        f"{t},{x},{y},{z},{p}\n"
        for t, (x, y, z, p) in zip(body["times"], body["poses"], strict=True)  # fmt: skip
    )
    r = c.post("/v1/schedules?period=0.01&fields=psi&label=from%20csv", content=csv,
               headers={"content-type": "text/csv"})  # fmt: skip
    assert r.status_code == 201, r.text
    sid = r.json()["id"]
    assert r.json()["label"] == "from csv"
    assert c.get(f"/v1/schedules/{sid}/setpoints").json()["total"] == 101


def test_a_database_down_is_503_with_retry_after_and_nothing_half_written(make_client, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")  # the data directory cannot be made under a file
    c = make_client(data_dir=blocker / "data")
    r = post_json(c, "/v1/schedules", BODY)
    check_error(r, 503, "database_unavailable")
    assert r.headers["retry-after"] == "2"
    check_error(c.get("/v1/schedules/" + "0" * 32), 503, "database_unavailable")


def test_the_stored_answers_carry_the_stored_meta_and_the_request_id_only_in_the_header(c):
    created = _store(c, headers={"x-request-id": "mes-1"})
    assert created.json()["meta"]["request_id"] == "mes-1"  # the POST is a request's answer
    sid = created.json()["id"]
    for url in (f"/v1/schedules/{sid}", f"/v1/schedules/{sid}/setpoints"):
        r = c.get(url, headers={"x-request-id": "plc-9"})
        assert r.headers["x-request-id"] == "plc-9"
        meta = r.json()["meta"]
        assert set(meta) == {"service_version", "library_version", "robot", "options"}, meta
        assert meta["options"]["motion"]["kind"] == "pick_place"
        assert "label" not in meta["options"]  # not part of the computation
