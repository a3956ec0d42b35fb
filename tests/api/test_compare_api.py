"""``POST /v1/compare/toppra``: the comparison over HTTP, failures as entries, 504 on budget."""

from __future__ import annotations

import pytest

from .helpers import adept_body, post_json

URL = "/v1/compare/toppra"


def test_compare_answers_every_method(client):
    r = post_json(
        client, URL, adept_body(gridpoints=200, critical_points=[{"t": 0.15, "A": 0.5, "B": 0.15}])
    )
    assert r.status_code == 200, r.text
    body = r.json()
    assert set(body["methods"]) == {
        "ct_auto",
        "ct_given",
        "toppra_time_optimal",
        "toppra_fixed_duration",
        "min_peak_bound",
    }
    assert all(m["status"] == "ok" for m in body["methods"].values())
    assert body["methods"]["toppra_fixed_duration"]["duration"] == pytest.approx(1.0, abs=1e-4)
    bound = body["methods"]["min_peak_bound"]["value"]
    assert all(bound <= max(m["peak_torque_dense"]) for m in body["methods"].values())
    assert body["ct_auto_over_bound"] >= 1.0
    assert "friction" in body["friction"]
    assert body["segments"] == [[0, 500], [500, 1000]]


def test_degrees_scale_speeds_not_torques(client):
    rad = post_json(client, URL, adept_body(gridpoints=100)).json()
    deg = post_json(
        client,
        URL,
        adept_body(gridpoints=100, units={"angle": "deg"}, trajectory=_deg_trajectory()),
    ).json()
    a, b = rad["methods"]["ct_auto"], deg["methods"]["ct_auto"]
    assert b["peak_speed"][0] == pytest.approx(
        a["peak_speed"][0] * 180 / 3.141592653589793, rel=1e-6
    )
    assert b["peak_torque_dense"][0] == pytest.approx(a["peak_torque_dense"][0], rel=1e-9)


def _deg_trajectory():
    tr = adept_body()["trajectory"]
    poses = [[p[0], p[1], p[2], p[3] * 180 / 3.141592653589793] for p in tr["poses"]]
    return {"times": tr["times"], "poses": poses}


def test_infeasible_limits_are_entries_not_errors(client):
    r = post_json(client, URL, adept_body(gridpoints=100, torque_limit=1e-3))
    assert r.status_code == 200
    m = r.json()["methods"]
    assert m["toppra_time_optimal"]["status"] == "infeasible"
    assert m["toppra_fixed_duration"]["status"] == "infeasible"


def test_unreachable_duration_reports_the_optimum(client):
    r = post_json(client, URL, adept_body(gridpoints=100, cycle_time=0.15))
    m = r.json()["methods"]["toppra_fixed_duration"]
    assert m["status"] == "duration_unreachable" and m["optimal_duration"] > 0.15


def test_compute_limit_answers_504_and_the_worker_stays_healthy(client):
    r = post_json(client, URL, adept_body(compute_limit=1e-4))
    assert r.status_code == 504
    body = r.json()
    assert body["code"] == "compute_limit_exceeded"
    assert body["detail"]["field"] == "compute_limit" and "budget" in body["message"]
    # the library's own detail, mapped by the one PmcError handler (core/errors.py)
    assert set(body["detail"]) == {"field", "limit_s", "stage", "request_id"}
    assert body["detail"]["limit_s"] == 1e-4
    assert client.get("/healthz").status_code == 200
    again = post_json(client, URL, adept_body(gridpoints=100))
    assert again.status_code == 200


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ({"gridpoints": 3}, "gridpoints"),
        ({"torque_limit": [1, 2]}, "torque_limit"),
        ({"compute_limit": 0}, "compute_limit"),
        ({"discretization": "spline"}, "discretization"),
    ],
)
def test_invalid_options_are_422_naming_the_field(client, extra, field):
    r = post_json(client, URL, adept_body(**extra))
    assert r.status_code == 422
    assert r.json()["detail"]["field"] == field


def test_time_varying_wrench_is_422(client):
    body = adept_body(gridpoints=100)
    body["wrench"] = [[0, 0, 0, 0, 0, 0]] * 1001
    r = post_json(client, URL, body)
    assert r.status_code == 422 and r.json()["detail"]["field"] == "wrench"


def test_explicit_null_limits_take_the_defaults(client):
    r = post_json(client, URL, adept_body(gridpoints=100, torque_limit=None, velocity_limit=None))
    assert r.status_code == 200
    assert r.json()["torque_limit"] == [10.0] * 4


def test_compare_has_ct_optimal_at_or_above_the_bound(client):
    body = adept_body(samples=401, critical_points="optimal", gridpoints=400)
    r = post_json(client, "/v1/compare/toppra", body)
    assert r.status_code == 200, r.text
    m = r.json()["methods"]
    opt = max(m["ct_optimal"]["peak_torque_dense"])
    assert m["min_peak_bound"]["value"] * 0.98 <= opt < max(m["ct_auto"]["peak_torque_dense"])


def test_profiles_are_the_torques_the_peaks_were_measured_on(client):
    """``include=profiles``: each method's torque profile, whose peaks are its
    peak_torque_dense; the default answer is unchanged (no profile key)."""
    body = adept_body(gridpoints=100)
    plain = post_json(client, URL, body).json()
    assert all("profile" not in m for m in plain["methods"].values())
    r = post_json(client, URL + "?include=profiles", body)
    assert r.status_code == 200, r.text
    methods = r.json()["methods"]
    for name, m in methods.items():
        assert {k: v for k, v in m.items() if k != "profile"} == plain["methods"][name], name
        p = m["profile"]
        assert len(p["times"]) == len(p["torque"]) > 10 and p["times"][0] == 0.0
        peaks = [max(abs(row[j]) for row in p["torque"]) for j in range(4)]
        assert peaks == pytest.approx(m["peak_torque_dense"], rel=1e-12), name
        assert p["times"][-1] == pytest.approx(m["duration"], rel=1e-6), name
    assert post_json(client, URL + "?include=everything", body).status_code == 422
