"""End to end: the real server answers the Adept cycle with the library's numbers."""

from __future__ import annotations

import threading
import time

import httpx
import numpy as np
import orjson
import pytest

from pmc_core import PoseTrajectory, adept_cycle, schedule


def test_adept_cycle_through_the_real_server(server):
    with httpx.Client(base_url=server.url, timeout=30) as c:
        adept = c.get("/v1/trajectories/adept")
        assert adept.status_code == 200
        body = adept.json()
        r = c.post(
            "/v1/schedule", content=adept.content, headers={"content-type": "application/json"}
        )
        assert r.status_code == 200, r.text
        data = r.json()
    tr = adept_cycle()
    np.testing.assert_array_equal(body["trajectory"]["times"], tr.times)
    ref = schedule(PoseTrajectory(body["trajectory"]["times"], body["trajectory"]["poses"]))
    assert data["basis"] == ref.basis == "torque"
    assert data["critical_points"] == [{"t": t, "A": A, "B": B} for t, A, B in ref.critical_points]
    np.testing.assert_array_equal(data["times"], ref.times)
    np.testing.assert_array_equal(data["ct"], ref.ct)
    np.testing.assert_array_equal(data["torque"], ref.torque_scheduled)
    np.testing.assert_array_equal(data["joints"]["psi_dot"], ref.scheduled.psi_dot)
    np.testing.assert_array_equal(
        data["peaks"]["torque"]["scheduled"], ref.peaks["torque"].scheduled
    )
    assert data["peaks"]["torque"]["reduction"] == ref.peaks["torque"].reduction
    assert data["limits"]["scheduled"]["ok"] == ref.limits.scheduled.ok


def test_healthz_answers_while_a_large_request_computes(server):
    tr = adept_cycle(samples=100_000)
    big = orjson.dumps(
        {"trajectory": {"times": tr.times, "poses": tr.poses}}, option=orjson.OPT_SERIALIZE_NUMPY
    )
    done: dict[str, float] = {}

    def post() -> None:
        t0 = time.perf_counter()
        r = httpx.post(
            f"{server.url}/v1/schedule",
            content=big,
            timeout=60,
            headers={"content-type": "application/json"},
        )
        done["status"] = r.status_code
        done["seconds"] = time.perf_counter() - t0

    worker = threading.Thread(target=post)
    worker.start()
    health = []
    with httpx.Client(base_url=server.url, timeout=10) as c:
        while worker.is_alive():
            t0 = time.perf_counter()
            assert c.get("/healthz").status_code == 200
            health.append(time.perf_counter() - t0)
            time.sleep(0.01)
    worker.join()
    assert done["status"] == 200
    assert len(health) >= 3, (health, done)
    # the loop is never blocked for long (only while parsing the body)
    assert max(health) < max(0.5, 0.6 * done["seconds"]), (max(health), done)


def test_errors_and_404_from_the_real_server(server):
    with httpx.Client(base_url=server.url, timeout=10) as c:
        r = c.get("/nope")
        assert r.status_code == 404 and r.json()["code"] == "not_found"
        r = c.post("/v1/schedule", content=b"{", headers={"content-type": "application/json"})
        assert r.status_code == 422 and r.json()["code"] == "invalid_json"
        assert "server" not in {k.lower() for k in r.headers}
        m = c.get("/metrics").text
        assert 'route="/v1/schedule"' in m


def test_make_run_prints_the_docs_url(server):
    port = server.url.rsplit(":", 1)[1]
    assert f"docs at http://127.0.0.1:{port}/docs" in server.log.read_text()
    assert httpx.get(f"{server.url}/docs", timeout=10).status_code == 200


def test_a_motion_by_its_points_through_the_real_server(server):
    """The literal gate Adept cycle as a ~200-byte motion: schedule, TOPP-RA comparison and
    minimum cycle time through uvicorn, the schedule equal to the library's own."""
    from app.schemas.motion import EXAMPLE_PICK_PLACE
    from pmc_core.motions import adept_gate

    body = orjson.dumps(EXAMPLE_PICK_PLACE)
    assert len(body) < 1024
    json_type = {"content-type": "application/json"}
    with httpx.Client(base_url=server.url, timeout=120) as c:
        r = c.post("/v1/schedule?include=summary", content=body, headers=json_type)
        assert r.status_code == 200, r.text
        lib = schedule(adept_gate(1.0, law="septic"))
        assert r.json()["peaks"]["torque"]["reduction"] == pytest.approx(
            lib.peaks["torque"].reduction, rel=1e-6
        )  # the example's poses are the gate's rounded to 6 decimals in mm
        compare = {**EXAMPLE_PICK_PLACE, "gridpoints": 200}
        r = c.post("/v1/compare/toppra", content=orjson.dumps(compare), headers=json_type)
        assert r.status_code == 200, r.text
        assert r.json()["ct_auto_over_bound"] > 1.0  # nothing beats the bound
        minimum = {k: v for k, v in EXAMPLE_PICK_PLACE.items() if k != "cycle_time"}
        r = c.post("/v1/cycle-time/minimum", content=orjson.dumps(minimum), headers=json_type)
        assert r.status_code == 200, r.text
        methods = r.json()["methods"]
        assert methods["toppra_time_optimal"]["cycle_time"] <= methods["ct_optimal"]["cycle_time"]
        assert methods["ct_optimal"]["cycle_time"] < methods["unscheduled"]["cycle_time"]
