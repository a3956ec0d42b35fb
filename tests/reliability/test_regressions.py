"""Regressions for bugs the fuzz run found; each answered 500 or an undocumented 400 before."""

from __future__ import annotations

import pytest

from .helpers import adept_body
from .leaks import leaks


@pytest.mark.parametrize("field", ["torque_limit", "velocity_limit"])
def test_compare_accepts_an_explicit_null_limit(make_client, field):
    """``{"torque_limit": null}`` raised TypeError inside pydantic (length bound on the
    ``list | None`` union) and answered 500; null means "the robot's limit"."""
    c = make_client()
    body = adept_body(samples=11, **{field: None}, gridpoints=40, compute_limit=0.001)
    r = c.post("/v1/compare/toppra", json=body)
    assert r.status_code in (200, 504), r.text
    assert not leaks(r.text)


@pytest.mark.parametrize(
    ("value", "ok"),
    [
        (5.0, True),
        ([1, 2, 3, 4], True),
        ([1, 2], False),
        ([1, 2, 3, 0], False),
        (0, False),
        ("x", False),
    ],
)
def test_compare_limit_shapes(make_client, value, ok):
    """One positive number or four; anything else is a 422 naming the field, never a 500."""
    r = make_client().post(
        "/v1/compare/toppra",
        json=adept_body(samples=11, torque_limit=value, gridpoints=40, compute_limit=0.001),
    )
    if ok:
        assert r.status_code in (200, 504), r.text
    else:
        assert r.status_code == 422, r.text
        assert r.json()["detail"]["field"] == "torque_limit"


def test_compare_spec_states_the_limit_length(make_client):
    """The bound was written as minLength/maxLength on the anyOf (string keywords, ignored
    for arrays); the array branch carries minItems/maxItems now."""
    doc = make_client().get("/openapi.json").json()
    prop = doc["components"]["schemas"]["CompareToppraRequest"]["properties"]["torque_limit"]
    arrays = [s for s in prop["anyOf"] if s.get("type") == "array"]
    assert arrays and arrays[0]["minItems"] == arrays[0]["maxItems"] == 4
    assert "minLength" not in prop


@pytest.mark.parametrize("url", ["/v1/schedule", "/v1/simulate", "/v1/compare/toppra"])
@pytest.mark.parametrize(
    "data",
    [
        b"\xff\xfe\x00",  # not UTF-8
        b"[" * 100_000,  # nested deeper than json's recursion limit (RecursionError)
        b'{"trajectory": {"times": [' + b"9" * 5000 + b"]}}",  # int over 4300 digits (ValueError)
    ],
    ids=["not-utf8", "too-deep", "int-too-long"],
)
def test_unparsable_bodies_are_422_invalid_json(make_client, url, data):
    """Bodies orjson rejects were re-read by ``json``; its UnicodeDecodeError, RecursionError
    and ValueError escaped as FastAPI's undocumented 400 "error parsing the body"."""
    r = make_client().post(url, content=data, headers={"content-type": "application/json"})
    assert r.status_code == 422, r.text
    assert r.json()["code"] == "invalid_json"
    assert not leaks(r.text)


@pytest.mark.parametrize("matrix", ["Q", "R", "N"])
def test_simulate_ragged_matrix_is_422(make_client, matrix):
    """A ragged ``R`` (``[[], [1, 2]]``) reached ``np.asarray`` and answered 500."""
    r = make_client().post(
        "/v1/simulate?include=summary",
        json={
            "adept": {"samples": 11},
            "controller": "lqr",
            "control_rate": 100,
            matrix: [[], [1.0, 2.0]],
        },
    )
    assert r.status_code == 422, r.text
    assert r.json()["detail"]["field"] == matrix


@pytest.mark.parametrize("bandwidth", [1e60, 1e120, 1e200, 1.6e308])
def test_simulate_huge_pid_bandwidth_is_422(make_client, bandwidth):
    """``pid_bandwidth`` 1e120 overflowed ``w**3`` (OverflowError: 500); 1.6e308 gave inf
    gains, NaN torques and ``null`` peaks (a response-schema violation)."""
    r = make_client().post(
        "/v1/simulate?include=summary",
        json={
            "adept": {"samples": 11},
            "controller": "pid",
            "control_rate": 100,
            "pid_bandwidth": bandwidth,
        },
    )
    assert r.status_code == 422, r.text
    assert r.json()["detail"]["field"] == "pid_bandwidth"


def test_error_body_with_an_int_beyond_64_bits(make_client):
    """``?samples=4666791711077551848254603264`` is echoed in the 413 detail (the sample
    limit); orjson raised TypeError (Integer exceeds 64-bit range) inside the error handler:
    a 500."""
    r = make_client().get("/v1/trajectories/adept?samples=4666791711077551848254603264")
    assert r.status_code == 413, r.text
    assert r.json()["detail"]["samples"] == 4666791711077551848254603264


@pytest.mark.parametrize("field", ["torque_limit", "velocity_limit"])
def test_cycle_time_accepts_an_explicit_null_limit(make_client, field):
    """Same union/length-bound bug as compare had: ``null`` answered 500."""
    r = make_client().post("/v1/cycle-time/minimum", json=adept_body(samples=21, **{field: None}))
    assert r.status_code == 200, r.text


@pytest.mark.parametrize("url", ["/v1/schedule", "/v1/compare/toppra"])
@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ({"cycle_time": 7.8e307}, "cycle_time"),  # NaN peaks (schema violation); brentq 500
        ({"cycle_time": 1e-300}, "cycle_time"),
        ({"wrench": [1e308] * 6}, "wrench"),
        ({"robot": {"m_pm": 1e308}}, "robot"),
    ],
)
def test_float_overflow_is_422_not_nan(make_client, url, extra, field):
    """Time scales or loads at the edge of float64 made the motor profiles inf/NaN: peaks
    came back as ``null`` (a response-schema violation) and TOPP-RA's bound bracket failed
    (ValueError from brentq: a 500). ``schedule`` now raises naming the field."""
    kw = {"gridpoints": 40, "compute_limit": 2.0} if "compare" in url else {}
    r = make_client().post(url, json=adept_body(samples=21, **kw, **extra))
    assert r.status_code == 422, r.text
    assert r.json()["detail"]["field"] == field


@pytest.mark.parametrize(
    ("url", "extra", "field"),
    [
        ("/v1/schedule", {"wrench": [False, 0, 0, 0, 0, 0]}, "wrench"),
        ("/v1/schedule", {"payload": "1.5"}, "payload"),
        ("/v1/compare/toppra", {"wrench": [[False, 0, 0, 0, 0, 0]] * 21}, "wrench"),
        ("/v1/cycle-time/minimum", {"toppra": 0}, "toppra"),
        ("/v1/simulate", {"velocity_scheduling": 1}, "velocity_scheduling"),
    ],
)
def test_types_are_as_strict_as_the_spec(make_client, url, extra, field):
    """The spec says number or boolean; pydantic's lax mode took ``false`` as 0.0 and ``0``
    as False (schemathesis: "schema-violating request accepted")."""
    body = (
        {"adept": {"samples": 11}, **extra}
        if "simulate" in url
        else adept_body(samples=21, **extra)
    )
    r = make_client().post(url, json=body)
    assert r.status_code == 422, r.text
    assert r.json()["detail"]["field"] == field
