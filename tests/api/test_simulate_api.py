"""POST /v1/simulate: the service answers what the library computes, with its defaults."""

from __future__ import annotations

import numpy as np
import pytest

from pmc_core import adept_cycle
from pmc_core.control import simulate_adept
from pmc_core.io.json import simulation_summary

FAST = {"control_rate": 1000.0}


def post(client, body, **params):
    return client.post("/v1/simulate", json=body, params=params)


def test_adept_summary_equals_the_library(client):
    r = post(client, {"adept": {"frequency": 4.0}, "controller": "lqr", **FAST}, include="summary")
    assert r.status_code == 200, r.text
    data = r.json()
    assert set(data) == {"summary", "meta"}
    lib = simulation_summary(simulate_adept(4.0, "lqr", **FAST))
    s = data["summary"]
    assert s["status"] == "ok"
    for key in (
        "max_torque",
        "max_position_error_mm",
        "rms_position_error_mm",
        "max_orientation_error_mrad",
        "max_observer_error",
        "samples",
    ):
        assert s[key] == pytest.approx(lib[key], rel=1e-12), key


def test_full_answer_has_decimated_series(client):
    r = post(client, {"adept": {"frequency": 4.0}, "controller": "pid", "max_points": 50, **FAST})
    assert r.status_code == 200, r.text
    data = r.json()
    ser = data["series"]
    n = len(ser["time"])
    assert 2 <= n <= 50
    assert ser["time"][0] == 0.0 and ser["time"][-1] == pytest.approx(0.25)
    for key in ("desired_poses", "actual_poses", "desired_psi", "actual_psi", "torques"):
        assert np.asarray(ser[key]).shape == (n, 4), key
    assert np.asarray(ser["normalized_error"]).shape == (n, 8)
    assert ser["observer_error"] is None  # PID has no observer
    assert max(ser["position_error_mm"]) <= data["summary"]["max_position_error_mm"] + 1e-12


def test_trajectory_in_mm_deg_equals_adept_in_si(client):
    tr = adept_cycle(4.0, 201)
    poses = tr.poses * np.array([1e3, 1e3, 1e3, 180 / np.pi])
    a = post(
        client, {"adept": {"frequency": 4.0, "samples": 201}, **FAST}, include="summary"
    ).json()["summary"]
    b = post(
        client,
        {
            "trajectory": {"times": tr.times.tolist(), "poses": poses.tolist()},
            "units": {"length": "mm", "angle": "deg"},
            "pose": [0.15 + 0.15 / np.sqrt(2), 0.15 + 0.15 / np.sqrt(2), -0.425, -np.pi / 2],
            **FAST,
        },
        include="summary",
    ).json()["summary"]
    assert b["frequency"] == pytest.approx(4.0)
    assert b["max_position_error_mm"] == pytest.approx(a["max_position_error_mm"], rel=1e-6)


def test_options_reach_the_library(client):
    body = {
        "adept": {"frequency": 4.0},
        "controller": "lqr",
        "velocity_scheduling": True,
        "noise": {"std": 1e-4, "encoder_counts": 8192, "seed": 3},
        "mismatch": {"payload": 0.5},
        "tau_max": 7.0,
        **FAST,
    }
    s = post(client, body, include="summary").json()["summary"]
    lib = simulation_summary(
        simulate_adept(
            4.0,
            "lqr",
            velocity_scheduling=True,
            noise_std=1e-4,
            encoder_counts=8192,
            seed=3,
            unknown_payload=0.5,
            tau_max=7.0,
            **FAST,
        )
    )
    assert s["max_torque"] == pytest.approx(lib["max_torque"], rel=1e-12)
    assert s["tau_max"] == 7.0 and max(s["max_torque"]) <= 7.0


@pytest.mark.parametrize(
    "body, field",
    [
        ({"controller": "lqr"}, None),  # neither trajectory nor adept
        ({"adept": {"frequency": 4.0}, "controller": "mpc"}, None),
        (
            {
                "adept": {"frequency": 4.0},
                "Q": (np.diag([1e6] * 4 + [1e2] * 4) + np.eye(8, k=2)).tolist(),
            },
            "Q",
        ),
        ({"adept": {"frequency": 4.0}, "R": [[1.0]]}, "R"),
        ({"adept": {"frequency": 0.01}, "control_rate": 2000.0}, "control_rate"),
        ({"adept": {"frequency": 4.0}, "robot": {"tau_max": -1.0}}, "robot.tau_max"),
        # the request field, as on /v1/schedule (were 'payload', a field simulate lacks, and
        # the bare name)
        ({"adept": {"frequency": 4.0}, "robot": {"payload": -1.0}}, "robot.payload"),
        ({"adept": {"frequency": 4.0}, "robot": {"no_such": 1.0}}, "robot.no_such"),
    ],
)
def test_bad_requests_are_422_with_the_field(client, body, field):
    r = post(client, body, include="summary")
    assert r.status_code == 422, r.text
    data = r.json()
    assert set(data) == {"code", "message", "detail"}
    if field is not None:
        assert data["detail"].get("field") == field, data
