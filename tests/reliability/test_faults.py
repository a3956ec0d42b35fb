"""Faults, short versions of ``bench/fault_test.py`` (same code, smaller numbers): a worker
killed under load, a request over the compute limit, clients that vanish mid-request."""

from __future__ import annotations

import asyncio
import sys

import pytest

from .conftest import REPO

sys.path.insert(0, str(REPO / "bench"))
import fault_test  # noqa: E402

#: Errors a client may see for the requests that were inside the killed worker.
DROPPED = {"ReadError", "RemoteProtocolError", "ConnectError", "ReadTimeout"}


@pytest.mark.slow
def test_a_killed_worker_is_replaced_and_the_service_keeps_answering():
    r = asyncio.run(fault_test.kill_worker_under_load(seconds=9.0))
    assert r["supervisor_alive"], r
    assert r["new_workers"] and r["replaced_after_s"] is not None, r  # a new worker came
    # only the requests in flight in the killed worker fail (4 clients): each was sent
    # before the kill; none sent after it fails, however long the machine takes
    assert r["failed"] <= 4 and set(r["failures"]) <= DROPPED, r
    if r["failures_sent_s"]:
        assert r["failures_sent_s"][1] <= 0.0, r
    assert r["after_all_200"], r
    assert r["new_worker_cpu_s_under_load"] > 0.05, r  # the new worker serves


def test_over_the_compute_limit_is_504_at_the_budget_with_both_cores_busy():
    """The budget is wall-clock time from the request's arrival, whatever the load: with two
    processes spinning on the two cores (and whatever else runs), the 504 comes within 0.3 s
    of the budget, the first request after /readyz too (nothing is imported late)."""
    r = fault_test.compute_limit_fault(repeat=3, load=True)
    for run in r["runs"]:
        assert run["status"] == 504 and run["code"] == "compute_limit_exceeded", run
        assert run["answer_s"] < run["limit_s"] + 0.3, r  # stopped at the budget
        assert run["healthz"] == 200 and run["schedule_after"] == 200, run
    assert r["idle_cpu_s_in_2s_after"] < 0.3, r  # the solve stopped, nothing runs on
    assert r["alive"], r


@pytest.mark.slow
def test_clients_disconnecting_mid_request_leave_rss_flat():
    r = fault_test.disconnect_fault(n=1000, bursts=1)
    print(f"disconnect: {r}")
    assert r["alive"] and r["schedule_after"] == 200 and r["healthz_after"] == 200, r
    assert r["rss_growth_over_idle_mb"] < 50.0, r  # over the warmed idle worker
