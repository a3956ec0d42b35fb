"""``pmc schedule -o`` writes the very answer ``POST /v1/schedule`` gives for the same input
in SI units (the CLI writes SI; the service answers in the request's units).

Both go through :func:`pmc_core.io.json.schedule_json`; before, the CLI had a copy of the
encoding that dropped the ``optimizer`` block of ``--points optimal``.
"""

from __future__ import annotations

import json

import pytest

from pmc_core import adept_cycle
from pmc_core.cli import main
from pmc_core.io.csv import to_csv
from tests.golden.cases import strip_timing
from tests.golden.test_golden import differences

from .helpers import post_json


@pytest.mark.parametrize(
    "points, basis", [("auto", "torque"), ("optimal", "torque"), ("table1", "acceleration")]
)
def test_cli_schedule_json_is_the_http_answer(tmp_path, client, points, basis):
    tr = adept_cycle(2.0, 301)
    csv = tmp_path / "cycle.csv"
    csv.write_text(to_csv(tr.times, tr.poses))
    out = tmp_path / "result.json"
    argv = ["-q", "schedule", str(csv), "--points", points, "--basis", basis, "-o", str(out)]
    assert main(argv) == 0
    cli = json.loads(out.read_text())
    body = {"trajectory": {"times": tr.times, "poses": tr.poses}, "basis": basis}
    if points == "table1":
        body["critical_points"] = [
            {"t": t, "A": A, "B": B} for t, A, B in ((0.15, 0.5, 0.15), (0.31, 0.3, 0.12),
                                                     (0.69, 0.3, 0.12), (0.85, 0.5, 0.15))
        ]  # fmt: skip
    else:
        body["critical_points"] = points
    r = post_json(client, "/v1/schedule", body)
    assert r.status_code == 200, r.text
    api = r.json()
    assert ("optimizer" in api) == (points == "optimal") == ("optimizer" in cli)
    diffs = list(differences(strip_timing(cli), strip_timing(api)))
    assert not diffs, "\n".join(diffs[:10])
