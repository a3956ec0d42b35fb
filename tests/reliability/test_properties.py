"""Hypothesis properties of the library (and of the API's unit conversion).

- inverse/forward kinematics are inverse to each other on the whole reachable workspace;
- ``schedule`` keeps the cycle time and every pose for any valid critical points;
- no NaN or inf anywhere in a schedule of any reachable trajectory (Adept-like cycles of any
  frequency, size, lift, turn and sample count);
- a body in mm/deg gets the same answer as the same body in m/rad (angles converted back);
- waypoints through any points are an analytic motion through their ends and their ``phi``,
  or an error that names the points or the path.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from app.core.settings import Settings
from app.main import create_app
from pmc_core import (
    PmcError,
    PoseTrajectory,
    adept_cycle,
    forward_kinematics,
    inverse_kinematics,
    schedule,
    validate_poses,
    waypoints,
)

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

SETTINGS = settings(
    max_examples=100,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)

pose = st.tuples(
    st.floats(0.02, 0.6),
    st.floats(0.02, 0.6),
    st.floats(-0.7, -0.1),
    st.floats(-2 * math.pi, 2 * math.pi),
)


def reachable(x: tuple[float, float, float, float]) -> bool:
    try:
        validate_poses(np.array(x))
    except PmcError:
        return False
    return True


@SETTINGS
@given(st.lists(pose, min_size=1, max_size=20))
def test_ik_fk_round_trip(poses):
    x = np.array([p for p in poses if reachable(p)])
    assume(len(x) > 0)
    psi = inverse_kinematics(x)
    back = forward_kinematics(psi)
    np.testing.assert_allclose(back, x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(inverse_kinematics(back), psi, rtol=0, atol=1e-8)


cycle = st.fixed_dictionaries(
    {
        "frequency": st.floats(0.1, 8.0),
        "samples": st.integers(5, 301),
        "length": st.floats(0.0, 0.3),
        "lift": st.floats(0.0, 0.05),
        "rotation": st.floats(-2 * math.pi, 2 * math.pi),
    }
)


def make_cycle(c: dict) -> PoseTrajectory:
    try:
        return adept_cycle(**c)
    except PmcError:  # a corner of the workspace (singular margin): not a reachable cycle
        assume(False)
        raise


critical_points = st.lists(
    st.tuples(st.floats(0.0, 1.0), st.floats(-0.3, 2.0), st.floats(0.02, 0.5)), max_size=3
)


@SETTINGS
@given(
    cycle,
    critical_points,
    st.sampled_from(["acceleration", "torque"]),
    st.none() | st.floats(0.05, 20.0),
)
def test_schedule_keeps_cycle_time_and_every_pose(c, points, basis, cycle_time):
    tr = make_cycle(c)
    r = schedule(tr, critical_points=points, basis=basis, cycle_time=cycle_time)
    T = tr.duration if cycle_time is None else cycle_time
    assert r.cycle_time == pytest.approx(T, rel=1e-12)
    assert abs((r.times[-1] - r.times[0]) - T) <= 1e-12 * T
    assert r.times[0] == tr.times[0]
    assert (np.diff(r.times) > 0).all()
    np.testing.assert_array_equal(r.trajectory.poses, tr.poses)
    assert r.critical_points == [tuple(map(float, p)) for p in points]


@SETTINGS
@given(
    cycle,
    st.sampled_from(["acceleration", "torque"]),
    st.floats(0.0, 5.0),
    st.none() | st.floats(0.0, 3.0),
)
def test_no_nan_in_any_output_for_a_reachable_trajectory(c, basis, payload, gain):
    from pmc_core import PMCParameters

    tr = make_cycle(c)
    params = PMCParameters.from_dict({"payload": payload})
    r = schedule(PoseTrajectory(tr.times, tr.poses, params), basis=basis, gain=gain)
    arrays = [r.times, r.ct, *r.original.as_dict().values(), *r.scheduled.as_dict().values()]
    arrays += [v for peaks in r.peaks.values() for v in (peaks.original, peaks.scheduled)]
    arrays += [v for rms in r.rms.values() for v in (rms.original, rms.scheduled)]
    if basis == "torque":
        arrays += [r.torque_original, r.torque_scheduled]
    for a in arrays:
        assert np.isfinite(np.asarray(a, dtype=float)).all()
    assert all(math.isfinite(x) for p in r.critical_points for x in p)
    assert all(math.isfinite(p.reduction) for p in r.peaks.values())


#: Poses around the Adept cycle, mostly reachable (duplicates and reversals come too).
near = st.tuples(
    st.floats(0.1, 0.4), st.floats(0.1, 0.4), st.floats(-0.55, -0.35), st.floats(-math.pi, math.pi)
)


@SETTINGS
@given(
    st.lists(near, min_size=2, max_size=6),
    st.floats(0.05, 1.0),
    st.sampled_from(["quintic", "septic"]),
)
def test_waypoints_are_a_motion_through_their_points_or_a_named_error(points, fraction, law):
    from pmc_core.motions import waypoints_path

    x = np.array(points)
    seg = np.linalg.norm(np.diff(x[:, :3], axis=0), axis=1)
    blend = fraction * 0.5 * np.minimum(seg[:-1], seg[1:])
    try:
        tr = waypoints(x, blend=blend if len(blend) else None, law=law, cycle_time=1.0,
                       samples=201)  # fmt: skip
    except PmcError as exc:
        assert exc.field in ("points", "path"), exc
        return
    assert tr.analytic and all(np.isfinite(d).all() for d in (tr.velocities, tr.jerks))
    np.testing.assert_allclose(tr.poses[[0, -1]], x[[0, -1]], atol=1e-12)
    assert np.abs(tr.velocities[[0, -1]]).max() == 0.0
    path = waypoints_path(x, blend=blend if len(blend) else None, law=law)
    at = path.evaluate(path.geometry.stations)[0]
    np.testing.assert_allclose(at[:, 3], x[:, 3], atol=1e-12)  # each phi at its station
    # a rounded corner stays within its blend of the vertex
    dist = np.linalg.norm(at[1:-1, :3] - x[1:-1, :3], axis=1)
    assert (dist <= blend * (1 + 1e-9)).all()


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(Settings())) as c:
        yield c


@settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(
    cycle,
    st.sampled_from(["acceleration", "torque"]),
    st.sampled_from([("mm", "deg"), ("mm", "rad"), ("m", "deg")]),
)
def test_mm_deg_input_equals_m_rad_input(client, c, basis, units):
    tr = make_cycle(c)
    length, angle = units
    lf = 1e3 if length == "mm" else 1.0
    af = 180.0 / math.pi if angle == "deg" else 1.0
    si = {"trajectory": {"times": tr.times.tolist(), "poses": tr.poses.tolist()}, "basis": basis}
    scaled = {
        "trajectory": {"times": tr.times.tolist(), "poses": (tr.poses * [lf, lf, lf, af]).tolist()},
        "basis": basis,
        "units": {"length": length, "angle": angle},
    }
    a, b = client.post("/v1/schedule", json=si), client.post("/v1/schedule", json=scaled)
    assert a.status_code == b.status_code == 200, (a.text[:300], b.text[:300])
    a, b = a.json(), b.json()
    tol = {"rtol": 1e-7, "atol": 1e-9}
    np.testing.assert_allclose(b["times"], a["times"], **tol)
    np.testing.assert_allclose(b["ct"], a["ct"], **tol)
    for key in ("psi", "psi_dot", "psi_ddot"):
        np.testing.assert_allclose(
            np.array(b["joints"][key]) / af, a["joints"][key], rtol=1e-7, atol=1e-7
        )
    if basis == "torque":
        np.testing.assert_allclose(b["torque"], a["torque"], rtol=1e-7, atol=1e-9)
    assert [p["t"] for p in b["critical_points"]] == pytest.approx(
        [p["t"] for p in a["critical_points"]], rel=1e-7
    )
    np.testing.assert_allclose(b["trajectory"]["poses"], scaled["trajectory"]["poses"])
