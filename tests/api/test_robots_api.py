"""``GET /v1/robots/default``: the library's default parameter set with units."""

from __future__ import annotations

from pmc_core import PARAMETER_UNITS, PMCParameters


def test_robots_default_has_every_parameter_with_unit(client):
    data = client.get("/v1/robots/default").json()
    assert data["name"] == "default"
    assert data["parameters"] == PMCParameters.describe()
    assert {k: v["unit"] for k, v in data["parameters"].items()} == PARAMETER_UNITS
    assert {k: v["value"] for k, v in data["parameters"].items()} == PMCParameters().to_dict()
