"""Every result family has one status vocabulary (a StrEnum) and a messages table covering it."""

from __future__ import annotations

import json

import pytest

from pmc_core.control.result import CLOSED_LOOP_MESSAGES, ClosedLoopStatus
from pmc_core.dynamics.integrate import OPEN_LOOP_MESSAGES, OpenLoopStatus
from pmc_core.scheduling.measures import SCHEDULE_MESSAGES, ScheduleStatus
from pmc_core.scheduling.minimum import CYCLE_TIME_MESSAGES, CycleTimeStatus
from pmc_core.topp.result import COMPARE_MESSAGES, CompareStatus

FAMILIES = [
    (ScheduleStatus, SCHEDULE_MESSAGES, {"ok", "optimal", "improved", "not_improved"}),
    (CompareStatus, COMPARE_MESSAGES, {"ok", "infeasible", "duration_unreachable", "failed"}),
    (CycleTimeStatus, CYCLE_TIME_MESSAGES, {"ok", "infeasible", "not_converged", "failed"}),
    (ClosedLoopStatus, CLOSED_LOOP_MESSAGES, {"ok", "left_workspace", "diverged"}),
    (OpenLoopStatus, OPEN_LOOP_MESSAGES, {"ok", "left_workspace", "failed"}),
]


@pytest.mark.parametrize(
    "status, messages, values", FAMILIES, ids=[f[0].__name__ for f in FAMILIES]
)
def test_one_vocabulary_with_a_message_for_each_status(status, messages, values):
    # the wire values are the ones the earlier answers used (the service's JSON keeps them)
    assert {s.value for s in status} == values
    assert set(messages) == set(status)
    assert all(isinstance(m, str) and m for m in messages.values())
    # a status is its string: compared with it, and written as it to JSON
    for s in status:
        assert s == s.value and json.dumps(s) == json.dumps(s.value)
