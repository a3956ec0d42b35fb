"""``critical_points: "optimal"`` in /v1/schedule and /v1/compare/toppra, and
``POST /v1/cycle-time/minimum``, checked against the library and independent evaluations."""

from __future__ import annotations

import numpy as np
import pytest

from pmc_core import PoseTrajectory, adept_cycle
from pmc_core.dynamics import motor_torques

from .helpers import adept_body, post_json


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


def test_compare_has_ct_optimal_at_or_above_the_bound(client):
    body = adept_body(samples=401, critical_points="optimal", gridpoints=400)
    r = post_json(client, "/v1/compare/toppra", body)
    assert r.status_code == 200, r.text
    m = r.json()["methods"]
    opt = max(m["ct_optimal"]["peak_torque_dense"])
    assert m["min_peak_bound"]["value"] * 0.98 <= opt < max(m["ct_auto"]["peak_torque_dense"])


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
