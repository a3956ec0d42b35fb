"""``motion``: a pick-and-place or waypoints by their points, built by the service, on every
computing operation: the same numbers as the library's motion, in any units, in a body of a
few hundred bytes; every bad input a 422 naming the field (and the point or sample)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import orjson
import pytest

from app.schemas.motion import EXAMPLE_PICK_PLACE
from pmc_core import resample, schedule
from pmc_core.motions import adept_gate, pick_place, waypoints

from .helpers import check_error, post_json

MM = {"length": "mm", "angle": "deg"}
#: A pick at one slot, a place 20 mm higher at another (m, rad): lift 45 mm, descent 25 mm.
START = [0.15, 0.38, -0.47, 0.0]
END = [0.40, 0.15, -0.45, -math.pi / 2]
PICK = {"kind": "pick_place", "start": START, "end": END, "lift": 0.045, "blend": 0.01}
POINTS = [[0.2, 0.3, -0.45, 0.0], [0.2, 0.3, -0.40, 0.0], [0.3, 0.3, -0.40, 1.0],
          [0.3, 0.3, -0.45, 1.0]]  # fmt: skip


def _mm(pose: list[float]) -> list[float]:
    return [1e3 * pose[0], 1e3 * pose[1], 1e3 * pose[2], math.degrees(pose[3])]


def test_the_docs_example_is_the_literal_gate_in_under_a_kilobyte(client):
    assert len(orjson.dumps(EXAMPLE_PICK_PLACE)) < 1024
    r = post_json(client, "/v1/schedule?include=summary", EXAMPLE_PICK_PLACE)
    assert r.status_code == 200, r.text
    lib = schedule(adept_gate(1.0, law="septic"))
    np.testing.assert_allclose(r.json()["peaks"]["torque"]["original"],
                               lib.peaks["torque"].original, rtol=1e-6)  # fmt: skip
    # the example's poses are the gate's to 6 decimals in mm and degrees


def test_a_schedule_of_a_motion_is_the_librarys_in_mm_and_degrees_as_in_si(client):
    lib = schedule(pick_place(START, END, lift=0.045, blend=0.01, cycle_time=0.5))
    si = post_json(client, "/v1/schedule", {"motion": PICK, "cycle_time": 0.5})
    mm = {"kind": "pick_place", "start": _mm(START), "end": _mm(END), "lift": 45.0, "blend": 10.0}
    deg = post_json(client, "/v1/schedule", {"motion": mm, "cycle_time": 0.5, "units": MM})
    assert si.status_code == 200 and deg.status_code == 200, (si.text, deg.text)
    a, b = si.json(), deg.json()
    np.testing.assert_allclose(a["times"], lib.times, rtol=0, atol=1e-15)
    np.testing.assert_allclose(a["torque"], lib.torque_scheduled, rtol=0, atol=1e-12)
    # the same motion from points in mm and degrees: the same torques to round-off of the peak
    peak = float(np.abs(a["torque"]).max())
    np.testing.assert_allclose(b["torque"], a["torque"], rtol=0, atol=1e-9 * peak)
    np.testing.assert_allclose(np.radians(b["joints"]["psi"]), a["joints"]["psi"], rtol=1e-12)
    np.testing.assert_allclose(np.array(b["trajectory"]["poses"])[:, :3] * 1e-3,
                               np.array(a["trajectory"]["poses"])[:, :3], atol=1e-12)  # fmt: skip
    assert a["meta"]["options"]["motion"] == {**PICK, "end_lift": None, "round_trip": False,
                                             "law": "quintic", "samples": 1001}  # fmt: skip
    assert b["meta"]["options"]["motion"]["start"] == _mm(START)  # as given, in its units


def test_the_setpoints_poses_are_the_built_path_at_the_ticks(client):
    body = {"motion": {**PICK, "round_trip": True}, "cycle_time": 0.5,
            "output": {"period": 0.004, "fields": ["poses", "psi"]}}  # fmt: skip
    r = post_json(client, "/v1/schedule?include=setpoints", body)
    assert r.status_code == 200, r.text
    sp = resample(schedule(pick_place(START, END, lift=0.045, blend=0.01, round_trip=True,
                                      cycle_time=0.5)), period=0.004)  # fmt: skip
    page = r.json()["setpoints"]
    assert page["total"] == 126
    np.testing.assert_allclose(page["poses"], sp.poses, rtol=0, atol=1e-13)
    np.testing.assert_allclose(page["psi"], sp.psi, rtol=0, atol=1e-10)
    np.testing.assert_allclose(page["poses"][0], START, atol=1e-15)
    np.testing.assert_allclose(page["poses"][-1], START, atol=1e-12)  # back at the pick


def test_waypoints_compare_cycle_time_and_simulate_take_a_motion(client):
    wp = {"kind": "waypoints", "points": POINTS, "blend": 0.01, "law": "septic"}
    lib = waypoints(POINTS, blend=0.01, law="septic", cycle_time=1.0)
    r = post_json(client, "/v1/schedule?include=summary", {"motion": wp, "cycle_time": 1.0})
    assert r.status_code == 200, r.text
    assert r.json()["peaks"]["torque"]["original"] == pytest.approx(
        list(schedule(lib).peaks["torque"].original), rel=1e-12
    )
    r = post_json(client, "/v1/compare/toppra", {"motion": wp, "cycle_time": 1.0,
                                                 "gridpoints": 100})  # fmt: skip
    assert r.status_code == 200 and r.json()["methods"]["min_peak_bound"]["status"] == "ok"
    r = post_json(client, "/v1/cycle-time/minimum", {"motion": wp, "toppra": False})
    assert r.status_code == 200, r.text
    auto = r.json()["methods"]["ct_auto"]["cycle_time"]
    assert 0.0 < auto < 1.0  # the limits allow faster than 1 s
    r = post_json(client, "/v1/simulate?include=summary",
                  {"motion": wp, "cycle_time": 1.0, "controller": "lqr"})  # fmt: skip
    assert r.status_code == 200 and r.json()["summary"]["duration"] == pytest.approx(1.0)


@pytest.mark.parametrize(
    "body,status,code,field",
    [
        ({"motion": PICK}, 422, "missing_field", "cycle_time"),
        ({"motion": PICK, "cycle_time": 1.0, "trajectory": {"times": [0, 1], "poses": [START] * 2}},
         422, "invalid_request", "trajectory"),
        ({"cycle_time": 1.0}, 422, "missing_field", "trajectory"),
        ({"motion": {**PICK, "kind": "arch"}, "cycle_time": 1.0}, 422, "invalid_request", "motion"),
        ({"motion": {**PICK, "lift_height": 1}, "cycle_time": 1.0}, 422, "unknown_field",
         "motion.lift_height"),
        ({"motion": {**PICK, "lift": -0.01}, "cycle_time": 1.0}, 422, "invalid_request",
         "motion.lift"),
        ({"motion": {**PICK, "blend": 0.02}, "cycle_time": 1.0}, 422, "invalid_trajectory",
         "motion.blend"),
        ({"motion": {**PICK, "end": [0.9, 0.15, -0.45, 0]}, "cycle_time": 1.0}, 422,
         "unreachable_pose", "motion.end"),
        ({"motion": {**PICK, "samples": 4}, "cycle_time": 1.0}, 422, "invalid_request",
         "motion.samples"),
        ({"motion": {**PICK, "law": "cubic"}, "cycle_time": 1.0}, 422, "invalid_request",
         "motion.law"),
        ({"motion": {"kind": "waypoints", "points": POINTS[:1], "blend": 0.01},
          "cycle_time": 1.0}, 422, "invalid_shape", "motion.points"),
        ({"motion": {"kind": "waypoints", "points": POINTS, "blend": [0.01]}, "cycle_time": 1.0},
         422, "invalid_trajectory", "motion.blend"),
        ({"motion": {"kind": "waypoints", "points": POINTS}, "cycle_time": 1.0}, 422,
         "missing_field", "motion.blend"),
    ],
)  # fmt: skip
def test_a_bad_motion_is_a_422_naming_its_field(client, body, status, code, field):
    data = check_error(post_json(client, "/v1/schedule", body), status, code)
    assert data["detail"]["field"] == field, data


def test_a_coincident_or_unreachable_waypoint_names_its_index(client):
    points = [POINTS[0], POINTS[1], POINTS[1], POINTS[3]]
    body: dict[str, Any] = {"motion": {"kind": "waypoints", "points": points, "blend": 0.01},
                            "cycle_time": 1.0}  # fmt: skip
    check_error(post_json(client, "/v1/schedule", body), 422, "invalid_trajectory",
                field="motion.points", index=2)  # fmt: skip
    body["motion"]["points"] = [POINTS[0], [-0.2, 0.3, -0.4, 0.0]]
    check_error(post_json(client, "/v1/schedule", body), 422, "unreachable_pose",
                field="motion.points", index=1)  # fmt: skip


def test_a_path_that_leaves_the_workspace_names_its_sample_and_fraction(client):
    body = {"motion": {"kind": "pick_place", "start": [0.15, 0.36, -0.2, 0.0],
                       "end": [0.3, 0.3, -0.2, 0.0], "lift": 0.3}, "cycle_time": 1.0}  # fmt: skip
    data = check_error(post_json(client, "/v1/schedule", body), 422, "unreachable_pose",
                       field="motion")  # fmt: skip
    d = data["detail"]
    assert isinstance(d["index"], int) and 0.0 < d["s"] < 0.5 and len(d["pose"]) == 4, d
    assert data["message"].startswith(f"motion[{d['index']}]"), data


def test_the_motion_is_the_first_example_of_schedule_in_the_spec(client):
    op = client.get("/openapi.json").json()["paths"]["/v1/schedule"]["post"]
    examples = op["requestBody"]["content"]["application/json"]["examples"]
    assert next(iter(examples)) == "pick_place"
    assert next(iter(examples.values()))["value"] == EXAMPLE_PICK_PLACE


def test_a_motion_with_a_short_cam_table_runs_where_the_same_samples_run():
    # the event loop for both (no thread-pool hop), the pool for long tables and the optimiser:
    # a motion's tick count comes from its required cycle_time, as a trajectory's from its times
    from app.schemas.schedule import ScheduleRequest
    from app.services.schedule import INLINE_SAMPLES, runs_inline

    tr = adept_gate()
    sampled = {"trajectory": {"times": tr.times.tolist(), "poses": tr.poses.tolist()}}
    short = {"period": 0.004, "fields": ["psi"]}
    long = {"period": 1.0 / INLINE_SAMPLES / 2, "fields": ["psi"]}  # 2 * INLINE_SAMPLES + 1
    for body in ({**EXAMPLE_PICK_PLACE}, {**sampled, "cycle_time": 1.0}):
        assert runs_inline(ScheduleRequest.model_validate({**body, "output": short}))
        assert not runs_inline(ScheduleRequest.model_validate({**body, "output": long}))
        optimal = {**body, "output": short, "critical_points": "optimal"}
        assert not runs_inline(ScheduleRequest.model_validate(optimal))
