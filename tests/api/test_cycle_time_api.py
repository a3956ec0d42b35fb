"""``POST /v1/cycle-time/minimum``, checked against the library and independent evaluations
(``critical_points: "optimal"`` is tested with /v1/schedule and /v1/compare/toppra)."""

from __future__ import annotations

import numpy as np

from pmc_core import PoseTrajectory, adept_cycle
from pmc_core.dynamics import motor_torques

from .helpers import adept_body, post_json


def test_minimum_cycle_time_side_by_side(client):
    body = adept_body(samples=401)
    r = post_json(client, "/v1/cycle-time/minimum", body)
    assert r.status_code == 200, r.text
    m = r.json()["methods"]
    assert set(m) == {"unscheduled", "ct_auto", "ct_optimal", "toppra_time_optimal"}
    assert all(e["status"] == "ok" for e in m.values()), m
    # the unscheduled minimum, checked by scaling the trajectory to it and evaluating
    tr = adept_cycle(samples=401)
    T = m["unscheduled"]["cycle_time"]
    scaled = PoseTrajectory(tr.times * (T * (1 + 1e-6)), tr.poses)
    assert np.abs(motor_torques(scaled)).max() <= 10.0
    assert np.abs(scaled.joints.psi_dot).max() <= 628.0
    assert m["toppra_time_optimal"]["cycle_time"] * 0.98 <= m["ct_optimal"]["cycle_time"] <= T


def test_minimum_cycle_time_rejects_bad_limits(client):
    r = post_json(client, "/v1/cycle-time/minimum", adept_body(samples=101, torque_limit=-1))
    assert r.status_code == 422
