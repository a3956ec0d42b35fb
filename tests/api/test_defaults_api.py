"""Every default of the API equals the library's: same trajectory, same answer."""

from __future__ import annotations

import inspect

import numpy as np

from app.core.settings import Settings
from app.schemas import ADEPT_DEFAULTS, ScheduleRequest, Units
from pmc_core import (
    COS_BETA_MAX,
    PMCParameters,
    PoseTrajectory,
    adept_cycle,
    schedule,
)

from .helpers import post_json


def _library_defaults(func):
    return {
        n: p.default
        for n, p in inspect.signature(func).parameters.items()
        if p.default is not inspect.Parameter.empty
    }


def test_schedule_request_defaults_equal_library_signature():
    lib = _library_defaults(schedule)
    req = ScheduleRequest(
        trajectory={"times": [0, 1, 2, 3, 4], "poses": [[0.2, 0.3, -0.45, 0]] * 5}
    )
    assert req.critical_points == lib["critical_points"] == "auto"
    assert req.basis == lib["basis"] == "torque"
    assert req.cycle_time is lib["cycle_time"] is None
    assert req.wrench is lib["wrench"] is None
    assert req.gain is lib["gain"]  # None: the library picks its gain per basis
    assert req.cos_beta_max == _library_defaults(PoseTrajectory.__init__)["cos_beta_max"]
    assert req.cos_beta_max == COS_BETA_MAX
    assert req.robot == {} and req.payload is None  # -> PMCParameters() unchanged
    assert req.units == Units(length="m", angle="rad")  # the library's SI units


def test_openapi_shows_the_library_defaults(client):
    props = client.get("/openapi.json").json()["components"]["schemas"]["ScheduleRequest"][
        "properties"
    ]
    assert props["basis"]["default"] == "torque"
    assert props["critical_points"]["default"] == "auto"
    assert props["gain"].get("default") == _library_defaults(schedule)["gain"]
    assert props["cos_beta_max"]["default"] == COS_BETA_MAX


def test_adept_query_defaults_equal_library(client):
    assert ADEPT_DEFAULTS["frequency"] == _library_defaults(adept_cycle)["frequency"]
    params = client.get("/openapi.json").json()["paths"]["/v1/trajectories/adept"]["get"][
        "parameters"
    ]
    by_name = {p["name"]: p["schema"].get("default") for p in params}
    lib = _library_defaults(adept_cycle)
    assert by_name["frequency"] == lib["frequency"] and by_name["samples"] == lib["samples"]
    data = client.get("/v1/trajectories/adept").json()
    tr = adept_cycle()
    np.testing.assert_array_equal(data["trajectory"]["times"], tr.times)
    np.testing.assert_array_equal(data["trajectory"]["poses"], tr.poses)


def test_minimal_body_gives_the_library_default_answer(client):
    """Only a trajectory: bit for bit what ``schedule(PoseTrajectory(t, x))`` returns."""
    tr = adept_cycle(frequency=1.25, samples=401)
    r = post_json(client, "/v1/schedule", {"trajectory": {"times": tr.times, "poses": tr.poses}})
    assert r.status_code == 200, r.text
    ref = schedule(PoseTrajectory(tr.times, tr.poses))
    data = r.json()
    assert data["basis"] == ref.basis
    np.testing.assert_array_equal(data["times"], ref.times)
    np.testing.assert_array_equal(data["torque"], ref.torque_scheduled)
    np.testing.assert_array_equal(data["joints"]["psi_ddot"], ref.scheduled.psi_ddot)
    assert data["critical_points"] == [{"t": t, "A": A, "B": B} for t, A, B in ref.critical_points]
    assert data["limits"]["tau_max"] == PMCParameters().tau_max


def test_service_limits_are_the_issue_defaults():
    s = Settings()
    assert (s.host, s.port, s.workers) == ("127.0.0.1", 8000, 1)
    assert s.api_key is None and s.cors_origin_list == []
