"""POST /v1/schedule: the answer is the library's answer, in the requested units."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from app.schemas.schedule import ScheduleResponse, ScheduleSummary
from pmc_core import TABLE1_POINTS, PMCParameters, PoseTrajectory, adept_cycle, schedule
from pmc_core.dynamics import motor_torques

from .helpers import adept_body, post_json, stable

SUMMARY_KEYS = {
    "cycle_time",
    "basis",
    "critical_points",
    "peaks",
    "limits",
    "status",
    "message",
    "units",
    "meta",
}


def _points(result: Any) -> list[dict[str, float]]:
    return [{"t": t, "A": A, "B": B} for t, A, B in result.critical_points]


def assert_matches_library(data: dict[str, Any], result: Any, angle: float = 1.0) -> None:
    """Every number of the answer equals the library's (JSON floats round-trip exactly)."""
    assert data["cycle_time"] == result.cycle_time
    assert data["basis"] == result.basis
    assert data["critical_points"] == _points(result)
    np.testing.assert_array_equal(data["times"], result.times)
    np.testing.assert_array_equal(data["ct"], result.ct)
    np.testing.assert_array_equal(data["trajectory"]["times"], result.times)
    for key in ("psi", "psi_dot", "psi_ddot"):
        np.testing.assert_allclose(
            data["joints"][key], getattr(result.scheduled, key) * angle, rtol=1e-15, atol=0
        )
    for basis, stats in result.peaks.items():
        scale = angle if basis == "acceleration" else 1.0
        np.testing.assert_allclose(
            data["peaks"][basis]["original"], stats.original * scale, rtol=1e-15
        )
        np.testing.assert_allclose(
            data["peaks"][basis]["scheduled"], stats.scheduled * scale, rtol=1e-15
        )
        assert data["peaks"][basis]["reduction"] == stats.reduction
    if result.torque_scheduled is None:
        assert data["torque"] is None and data["peaks"].get("torque") is None
    else:
        np.testing.assert_array_equal(data["torque"], result.torque_scheduled)
        np.testing.assert_array_equal(data["torque_original"], result.torque_original)
    lim = result.limits
    assert data["limits"]["tau_max"] == lim.tau_max
    assert data["limits"]["omega_max"] == pytest.approx(lim.omega_max * angle, rel=1e-15)
    for name in ("original", "scheduled"):
        got, want = data["limits"][name], getattr(lim, name)
        assert got["ok"] == want.ok
        assert got["peak_speed"] == pytest.approx(want.peak_speed * angle, rel=1e-15)
        for k in ("speed_ok", "speed_exceedance", "peak_torque", "torque_ok", "torque_exceedance"):
            assert got.get(k) == getattr(want, k)


@pytest.mark.parametrize("basis", ["torque", "acceleration"])
def test_schedule_equals_library(client, body, basis):
    r = post_json(client, "/v1/schedule", {**body, "basis": basis})
    assert r.status_code == 200, r.text
    assert r.headers["content-type"] == "application/json"
    data = r.json()
    ScheduleResponse.model_validate(data)  # the documented schema holds
    assert_matches_library(data, schedule(adept_cycle(), basis=basis))
    assert data["status"] == "ok" and data["units"] == {"length": "m", "angle": "rad"}
    assert len(data["times"]) == 1001 and len(data["ct"]) == 1000
    assert data["trajectory"]["poses"] == body["trajectory"]["poses"]


def test_default_basis_is_torque_with_torques(client, body):
    data = post_json(client, "/v1/schedule", body).json()
    assert data["basis"] == "torque"
    assert np.shape(data["torque"]) == (1001, 4)
    assert isinstance(data["peaks"]["torque"]["reduction"], float)
    assert data["limits"]["scheduled"]["peak_torque"] == pytest.approx(
        np.abs(data["torque"]).max(), rel=1e-15
    )


def test_summary_is_what_a_plc_needs(client, body):
    full = post_json(client, "/v1/schedule", body).json()
    r = post_json(client, "/v1/schedule?include=summary", body)
    assert r.status_code == 200
    data = r.json()
    assert set(data) == SUMMARY_KEYS
    ScheduleSummary.model_validate(data)
    assert stable(data) == stable({k: full[k] for k in SUMMARY_KEYS})


def test_include_must_be_known(client, body):
    r = post_json(client, "/v1/schedule?include=everything", body)
    assert r.status_code == 422
    assert r.json()["detail"]["field"] == "include"
    assert r.json()["detail"]["in"] == "query"


def test_units_mm_deg_in_and_out(client, body):
    tr = adept_cycle()
    poses_mm_deg = tr.poses * np.array([1e3, 1e3, 1e3, 180.0 / math.pi])
    b = {
        "trajectory": {"times": tr.times.tolist(), "poses": poses_mm_deg.tolist()},
        "units": {"length": "mm", "angle": "deg"},
        "basis": "acceleration",
    }
    r = post_json(client, "/v1/schedule", b)
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["units"] == {"length": "mm", "angle": "deg"}
    back = PoseTrajectory(tr.times, poses_mm_deg * np.array([1e-3, 1e-3, 1e-3, math.pi / 180]))
    ref = schedule(back, basis="acceleration")
    deg = 180.0 / math.pi
    np.testing.assert_allclose(data["joints"]["psi_dot"], ref.scheduled.psi_dot * deg, rtol=1e-14)
    np.testing.assert_allclose(
        data["peaks"]["acceleration"]["scheduled"],
        ref.peaks["acceleration"].scheduled * deg,
        rtol=1e-14,
    )
    assert data["limits"]["omega_max"] == pytest.approx(628.0 * deg)
    # poses come back in the request's units, unchanged
    assert data["trajectory"]["poses"] == b["trajectory"]["poses"]
    # and the same motion in SI gives the same schedule (up to the unit round trip)
    si = post_json(client, "/v1/schedule", {**body, "basis": "acceleration"}).json()
    np.testing.assert_allclose(data["times"], si["times"], rtol=1e-9)
    np.testing.assert_allclose(
        np.asarray(data["joints"]["psi"]) / deg, si["joints"]["psi"], rtol=1e-12
    )


def test_explicit_points_cycle_time_robot_payload_wrench(client, body):
    points = [{"t": t, "A": A, "B": B} for t, A, B in TABLE1_POINTS]
    wrench = [0.0, 0.0, 0.1, 0.0, 0.0, -5.0]
    b = {
        **body,
        "critical_points": points,
        "cycle_time": 0.8,
        "robot": {"tau_max": 8.0},
        "payload": 0.5,
        "wrench": wrench,
    }
    r = post_json(client, "/v1/schedule", b)
    assert r.status_code == 200, r.text
    params = PMCParameters(tau_max=8.0, payload=0.5)
    ref = schedule(
        PoseTrajectory(adept_cycle().times, adept_cycle().poses, params),
        critical_points=TABLE1_POINTS,
        cycle_time=0.8,
        wrench=np.array(wrench),
    )
    data = r.json()
    assert_matches_library(data, ref)
    assert data["cycle_time"] == 0.8
    assert data["times"][-1] - data["times"][0] == pytest.approx(0.8, rel=1e-12)
    assert data["limits"]["tau_max"] == 8.0
    # the payload and the wrench change the torques
    plain = post_json(
        client, "/v1/schedule", {**body, "critical_points": points, "cycle_time": 0.8}
    ).json()
    assert not np.allclose(plain["torque"], data["torque"])


def test_wrench_per_sample(client):
    b = adept_body(samples=201)
    wrench = np.zeros((201, 6))
    wrench[:, 5] = -2.0
    r = post_json(client, "/v1/schedule", {**b, "wrench": wrench})
    assert r.status_code == 200, r.text
    const = post_json(client, "/v1/schedule", {**b, "wrench": [0, 0, 0, 0, 0, -2.0]}).json()
    np.testing.assert_array_equal(r.json()["torque"], const["torque"])


def test_gain_zero_means_no_points(client, body):
    data = post_json(client, "/v1/schedule", {**body, "gain": 0.0, "basis": "acceleration"}).json()
    assert data["critical_points"] == []
    np.testing.assert_allclose(data["ct"], 1.0, rtol=1e-12)


def test_robot_payload_in_robot_overrides(client, body):
    a = post_json(client, "/v1/schedule", {**body, "robot": {"payload": 0.7}}).json()
    b = post_json(client, "/v1/schedule", {**body, "payload": 0.7}).json()
    assert a["torque"] == b["torque"]


def test_large_requests_give_memory_back(client, monkeypatch):
    """After a large request the heap is trimmed (glibc), once the answer is sent."""
    from app.services import common

    calls = []
    monkeypatch.setattr(common, "TRIM_SAMPLES", 50)
    monkeypatch.setattr(common, "_malloc_trim", lambda pad: calls.append(pad) or 1)
    assert post_json(client, "/v1/schedule", adept_body(samples=49)).status_code == 200
    assert calls == []
    assert post_json(client, "/v1/schedule", adept_body(samples=51)).status_code == 200
    assert calls == [0]


def test_malloc_trim_is_callable_here():
    from app.services import common

    trim = common._load_malloc_trim()
    assert trim is None or trim(0) in (0, 1)


def test_schedule_optimal_keeps_poses_and_matches_an_independent_evaluation(client):
    body = adept_body(samples=401, critical_points="optimal", max_jerk_ratio=2.0)
    r = post_json(client, "/v1/schedule", body)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["status"] in ("optimal", "improved"), out["message"]
    assert out["optimizer"]["form"] == "spline"
    tr = adept_cycle(samples=401)
    rebuilt = PoseTrajectory(out["times"], tr.poses)
    peak = float(np.abs(motor_torques(rebuilt)).max())
    assert max(out["peaks"]["torque"]["scheduled"]) == pytest.approx(peak, rel=1e-3)
    assert peak < max(out["peaks"]["torque"]["original"])
    jerk0 = np.abs(tr.joints.psi_dddot).max()
    # 1 %: on this coarse grid the one-sided end stencils of the two grids differ a little
    assert np.abs(rebuilt.joints.psi_dddot).max() <= 2.0 * jerk0 * (1 + 1e-2)
    assert out["times"][-1] - out["times"][0] == pytest.approx(1.0, rel=1e-12)


def test_max_jerk_ratio_without_optimal_is_a_422(client):
    r = post_json(client, "/v1/schedule", adept_body(samples=101, max_jerk_ratio=2.0))
    assert r.status_code == 422
    assert r.json()["detail"]["field"] == "max_jerk_ratio"
