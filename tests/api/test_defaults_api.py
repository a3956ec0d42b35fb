"""Every default of the API equals the library's: same trajectory, same answer.

The request models read them from :mod:`pmc_core.defaults` (and the light functions'
signatures) without importing the heavy modules; these tests import those modules and
compare with :func:`inspect.signature` of the functions the services call.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import BaseModel

from app.core.settings import Settings
from app.schemas.common import Units
from app.schemas.compare import CompareToppraRequest
from app.schemas.cycle_time import MinimumCycleTimeRequest
from app.schemas.schedule import ScheduleRequest
from app.schemas.simulate import AdeptSpec, MismatchSpec, NoiseSpec, SimulateRequest
from app.schemas.trajectories import ADEPT_DEFAULTS
from pmc_core import (
    COS_BETA_MAX,
    PMCParameters,
    PoseTrajectory,
    adept_cycle,
    schedule,
)

from .helpers import library_defaults as _library_defaults
from .helpers import post_json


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
    assert req.forearm_sin_min == _library_defaults(PoseTrajectory.__init__)["forearm_sin_min"]
    assert req.output is None and req.axis_limits is None  # no setpoints unless asked
    assert req.robot == {} and req.payload is None  # -> PMCParameters() unchanged
    assert req.units == Units(length="m", angle="rad")  # the library's SI units


def _api_defaults(model: type[BaseModel], names: dict[str, str]) -> dict[str, Any]:
    """Defaults of ``model``'s fields, keyed by the library argument each one is passed as."""
    return {
        lib: model.model_fields[api].get_default(call_default_factory=True)
        for api, lib in names.items()
    }


def _assert_same(api: dict[str, Any], lib: dict[str, Any]) -> None:
    expected = {name: lib[name] for name in api}
    assert api == expected
    assert {k: type(v) for k, v in api.items()} == {k: type(v) for k, v in expected.items()}


def test_simulate_request_defaults_equal_library_signature():
    from pmc_core.control import simulate_closed_loop

    lib = _library_defaults(simulate_closed_loop)
    same = (
        "controller", "velocity_scheduling", "frequency", "pose", "Q", "R", "N",
        "observer_poles", "observer_factor", "observer_initial_error", "pid_bandwidth",
        "control_rate", "plant_substeps", "tau_max",
    )  # fmt: skip
    _assert_same(_api_defaults(SimulateRequest, {n: n for n in same}), lib)
    noise = {"std": "noise_std", "encoder_counts": "encoder_counts", "seed": "seed"}
    _assert_same(_api_defaults(NoiseSpec, noise), lib)
    _assert_same(_api_defaults(MismatchSpec, {"payload": "unknown_payload"}), lib)
    adept = _api_defaults(AdeptSpec, {"frequency": "frequency", "samples": "samples"})
    _assert_same(adept, _library_defaults(adept_cycle))


def test_cycle_time_request_defaults_equal_library_signature():
    from pmc_core.topp.cycle_time import minimum_cycle_time

    names = (
        "wrench", "torque_limit", "velocity_limit", "max_jerk_ratio", "knots", "max_iterations",
        "toppra",
    )  # fmt: skip
    api = _api_defaults(MinimumCycleTimeRequest, {n: n for n in names})
    _assert_same(api, _library_defaults(minimum_cycle_time))
    cos = _api_defaults(MinimumCycleTimeRequest, {"cos_beta_max": "cos_beta_max"})
    _assert_same(cos, _library_defaults(PoseTrajectory.__init__))


def test_compare_request_defaults_and_bounds_equal_the_library():
    import pmc_core.topp as topp

    names = (
        "critical_points", "wrench", "cycle_time", "torque_limit", "velocity_limit",
        "gridpoints", "compute_limit", "discretization", "basis", "gain", "max_jerk_ratio",
    )  # fmt: skip
    api = _api_defaults(CompareToppraRequest, {n: n for n in names})
    _assert_same(api, _library_defaults(topp.compare_toppra))
    grid = CompareToppraRequest.model_json_schema()["properties"]["gridpoints"]
    assert grid["minimum"] == 2 * topp.MIN_SEGMENT_INTERVALS
    assert grid["maximum"] == topp.MAX_GRIDPOINTS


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
