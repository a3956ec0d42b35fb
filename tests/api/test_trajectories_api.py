"""``GET /v1/trajectories/adept``: the library's reference cycle, usable as a schedule body,
and its errors (its sample limit: ``test_limits_api.py``)."""

from __future__ import annotations

import numpy as np

from pmc_core import adept_cycle, schedule

from .helpers import check_error, post_json


def test_adept_errors(client):
    check_error(
        client.get("/v1/trajectories/adept?frequency=0"),
        422,
        "invalid_trajectory",
        field="frequency",
    )
    check_error(
        client.get("/v1/trajectories/adept?samples=3"), 422, "invalid_trajectory", field="samples"
    )
    check_error(
        client.get("/v1/trajectories/adept?samples=abc"),
        422,
        "invalid_request",
        field="samples",
        **{"in": "query"},
    )
    check_error(
        client.get("/v1/trajectories/adept?length=km"), 422, "invalid_request", field="length"
    )


def test_adept_body_round_trip(client):
    """GET /v1/trajectories/adept is usable as is as a schedule body, also in mm/deg."""
    for query in ("", "?length=mm&angle=deg"):
        adept = client.get(f"/v1/trajectories/adept{query}").json()
        r = post_json(client, "/v1/schedule?include=summary", {**adept, "basis": "acceleration"})
        assert r.status_code == 200, r.text
        ref = schedule(adept_cycle(), basis="acceleration")
        got = [[p["t"], p["A"], p["B"]] for p in r.json()["critical_points"]]
        np.testing.assert_allclose(got, ref.critical_points, rtol=1e-9)
