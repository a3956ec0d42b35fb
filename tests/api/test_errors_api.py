"""Every error path: one body {code, message, detail}, naming field, sample index and limb;
JSON 404/405; no traceback or internal path ever in a body (the 413 limits:
``test_limits_api.py``)."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest

from app.services import schedule as schedule_service
from pmc_core import adept_cycle

from .helpers import adept_body, check_error, post_json


def with_pose(body: dict[str, Any], i: int, pose: Any) -> dict[str, Any]:
    b = copy.deepcopy(body)
    b["trajectory"]["poses"][i] = pose
    return b


@pytest.fixture(scope="module")
def small() -> dict[str, Any]:
    return adept_body(samples=51)


def test_pose_with_three_values(client, small):
    r = post_json(client, "/v1/schedule", with_pose(small, 7, [0.2, 0.2, -0.45]))
    check_error(r, 422, "invalid_shape", field="trajectory.poses", index=7)


def test_poses_and_times_differ_in_length(client, small):
    b = copy.deepcopy(small)
    b["trajectory"]["poses"].pop()
    data = check_error(
        post_json(client, "/v1/schedule", b), 422, "invalid_shape", field="trajectory.poses"
    )
    assert data["detail"]["found"] == [50, 4]


def test_times_not_a_list(client, small):
    b = copy.deepcopy(small)
    b["trajectory"]["times"] = [[0.0, 1.0]] * 51
    check_error(
        post_json(client, "/v1/schedule", b),
        422,
        "invalid_request",
        field="trajectory.times",
        index=0,
    )


def test_too_few_samples(client):
    b = adept_body(samples=5)
    b["trajectory"]["times"] = b["trajectory"]["times"][:4]
    b["trajectory"]["poses"] = b["trajectory"]["poses"][:4]
    check_error(
        post_json(client, "/v1/schedule", b), 422, "invalid_trajectory", field="trajectory.times"
    )


def test_non_increasing_times(client, small):
    b = copy.deepcopy(small)
    b["trajectory"]["times"][12] = b["trajectory"]["times"][11]
    check_error(
        post_json(client, "/v1/schedule", b),
        422,
        "invalid_trajectory",
        field="trajectory.times",
        index=12,
    )


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_time(client, small, token):
    raw = post_json.__globals__["orjson"].dumps(small).decode()
    t9 = repr(small["trajectory"]["times"][9])
    raw = raw.replace(f",{t9},", f",{token},", 1)
    r = post_json(client, "/v1/schedule", raw.encode())
    check_error(r, 422, "invalid_trajectory", field="trajectory.times", index=9)


def test_non_finite_pose(client, small):
    b = with_pose(small, 20, [0.2, float("nan"), -0.45, 0.0])
    import json

    r = post_json(client, "/v1/schedule", json.dumps(b).encode())  # json writes NaN
    data = check_error(r, 422, "unreachable_pose", field="trajectory.poses", index=20)
    assert data["detail"]["reason"] == "not_finite"


def test_unreachable_pose_names_index_and_limb(client, small):
    b = with_pose(small, 30, [0.75, 0.36, -0.45, 0.0])
    data = check_error(
        post_json(client, "/v1/schedule", b),
        422,
        "unreachable_pose",
        field="trajectory.poses",
        index=30,
        reason="unreachable",
    )
    assert data["detail"]["limb"] in (1, 2)
    assert "poses[30]" in data["message"]


def test_pose_outside_quadrant(client, small):
    b = with_pose(small, 3, [-0.1, 0.3, -0.45, 0])
    data = check_error(
        post_json(client, "/v1/schedule", b),
        422,
        "unreachable_pose",
        field="trajectory.poses",
        index=3,
    )
    assert data["detail"]["reason"] == "outside_quadrant"


def test_singular_pose_names_limb(client, small):
    """A pose inside the reach but beyond the singularity margin: reason 'singular'."""
    from pmc_core.kinematics import validate_poses

    tr = adept_cycle(samples=51)
    poses = np.array(tr.poses)
    # limb 1 works in the plane (yc, h1): stretch it towards k1 -> r + l (beta1 -> 0)
    for y in np.linspace(0.60, 0.749, 400):
        pose = [0.2, y, -0.45 * 0.2, 0.0]
        try:
            validate_poses(np.array([pose]))
        except Exception as exc:  # noqa: BLE001 - looking for the first singular pose
            if getattr(exc, "reason", "") == "singular":
                break
    else:
        pytest.skip("no singular test pose found")
    poses[17] = pose
    b = {"trajectory": {"times": tr.times.tolist(), "poses": poses.tolist()}}
    data = check_error(
        post_json(client, "/v1/schedule", b),
        422,
        "unreachable_pose",
        field="trajectory.poses",
        index=17,
        reason="singular",
    )
    assert data["detail"]["limb"] in (1, 2)


def test_singularity_margin_is_a_request_option(client, small):
    check_error(
        post_json(client, "/v1/schedule", {**small, "cos_beta_max": 1.5}),
        422,
        "invalid_request",
        field="cos_beta_max",
    )


def test_unknown_robot_parameter(client, small):
    data = check_error(
        post_json(client, "/v1/schedule", {**small, "robot": {"zz": 1.0}}),
        422,
        "invalid_parameter",
        field="robot.zz",
    )
    assert "unknown robot parameter" in data["message"]


def test_invalid_robot_value(client, small):
    check_error(
        post_json(client, "/v1/schedule", {**small, "robot": {"G": -3.0}}),
        422,
        "invalid_parameter",
        field="robot.G",
    )
    check_error(
        post_json(client, "/v1/schedule", {**small, "robot": {"G": "x"}}),
        422,
        "invalid_request",
        field="robot.G",
    )


def test_negative_payload(client, small):
    check_error(
        post_json(client, "/v1/schedule", {**small, "payload": -1}),
        422,
        "invalid_request",
        field="payload",
    )
    check_error(
        post_json(client, "/v1/schedule", {**small, "robot": {"payload": -1}}),
        422,
        "invalid_parameter",
        field="robot.payload",
    )


def test_bad_critical_points(client, small):
    bad = [{"t": 0.2, "A": 0.3, "B": 0.1}, {"t": 1.5, "A": 0.3, "B": 0.1}]
    check_error(
        post_json(client, "/v1/schedule", {**small, "critical_points": bad}),
        422,
        "invalid_request",
        field="critical_points",
        index=1,
        path="critical_points[1].t",
    )
    check_error(
        post_json(client, "/v1/schedule", {**small, "critical_points": "manual"}),
        422,
        "invalid_request",
        field="critical_points",
    )
    check_error(
        post_json(client, "/v1/schedule", {**small, "critical_points": [{"t": 0.5, "A": 1.0}]}),
        422,
        "missing_field",
        field="critical_points",
        index=0,
    )


def test_library_scheduling_error(client, small):
    """Each A > -1 but together C_t <= 0: the library's SchedulingError, with the step."""
    pts = [{"t": 0.5, "A": -0.9, "B": 0.5}, {"t": 0.5, "A": -0.9, "B": 0.5}]
    check_error(
        post_json(client, "/v1/schedule", {**small, "critical_points": pts}),
        422,
        "invalid_schedule",
        field="critical_points",
    )


def test_bad_basis_cycle_time_units_wrench(client, small):
    check_error(
        post_json(client, "/v1/schedule", {**small, "basis": "jerk"}),
        422,
        "invalid_request",
        field="basis",
    )
    check_error(
        post_json(client, "/v1/schedule", {**small, "cycle_time": 0}),
        422,
        "invalid_request",
        field="cycle_time",
    )
    check_error(
        post_json(client, "/v1/schedule", {**small, "units": {"length": "in"}}),
        422,
        "invalid_request",
        field="units.length",
    )
    check_error(
        post_json(client, "/v1/schedule", {**small, "wrench": [1, 2, 3]}),
        422,
        "invalid_request",
        field="wrench",
    )


def test_wrench_rows_must_match_samples(client, small):
    r = post_json(client, "/v1/schedule", {**small, "wrench": [[0.0] * 6] * 7})
    data = check_error(r, 422, r.json()["code"], field="wrench")
    assert data["code"] in ("invalid_shape", "invalid_parameter")


def test_unknown_field_and_missing_trajectory(client, small):
    check_error(
        post_json(client, "/v1/schedule", {**small, "speed": 1}),
        422,
        "unknown_field",
        field="speed",
    )
    check_error(
        post_json(client, "/v1/schedule", {"basis": "torque"}),
        422,
        "missing_field",
        field="trajectory",
    )


def test_invalid_json_and_wrong_body(client):
    data = check_error(
        post_json(client, "/v1/schedule", b'{"trajectory": '), 422, "invalid_json", field="body"
    )
    assert "invalid JSON" in data["message"]
    check_error(post_json(client, "/v1/schedule", b"[1, 2]"), 422, "invalid_request")
    check_error(client.post("/v1/schedule"), 422, "missing_field")


def test_unknown_route_is_json_404(client):
    data = check_error(client.get("/v2/schedule"), 404, "not_found", path="/v2/schedule")
    assert "/v2/schedule" in data["message"]
    check_error(client.get("/static/docs/nothing.js"), 404, "not_found")


def test_wrong_method_is_json_405(client):
    check_error(client.get("/v1/schedule"), 405, "method_not_allowed")
    check_error(client.delete("/healthz"), 405, "method_not_allowed")


def test_unexpected_error_is_a_bare_500(make_client, small, monkeypatch, caplog):
    """A bug deep inside: 500 with a generic body; the traceback goes to the log only."""

    def broken(*args: Any, **kwargs: Any) -> Any:
        raise RuntimeError("secret detail at /work/main/pmc_core/scheduling.py line 42")

    monkeypatch.setattr(schedule_service, "schedule", broken)
    c = make_client(raise_server_exceptions=False)
    r = post_json(c, "/v1/schedule", small)
    data = check_error(r, 500, "internal_error")
    rid = r.headers["x-request-id"]
    assert "secret" not in r.text and data["detail"] == {"request_id": rid}
    logged = [rec for rec in caplog.records if rec.exc_info]
    assert any("secret detail" in str(rec.exc_info) for rec in logged)
    # the traceback is logged under the request's id, which the client also got
    assert [rec.request_id for rec in logged] == [rid]


def test_library_value_error_outside_pmc_errors_is_500_not_leaked(make_client, small, monkeypatch):
    def broken(*args: Any, **kwargs: Any) -> Any:
        raise ValueError("operands could not be broadcast together with shapes (3,) (4,)")

    monkeypatch.setattr(schedule_service, "schedule", broken)
    r = post_json(make_client(raise_server_exceptions=False), "/v1/schedule", small)
    check_error(r, 500, "internal_error")
    assert "broadcast" not in r.text


def test_body_not_utf8_is_invalid_json(client):
    r = post_json(client, "/v1/schedule", b'{"trajectory": "\xff\xfe"}')
    check_error(r, 422, "invalid_json", field="body")
