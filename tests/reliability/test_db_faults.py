"""Database faults through a real two-worker server (``bench/db_fault_test.py`` is the same
code with larger numbers): PostgreSQL restarted between two requests, stopped and started,
and two workers writing one SQLite file."""

from __future__ import annotations

import sys
from pathlib import Path

from .conftest import REPO

sys.path.insert(0, str(REPO / "bench"))
import db_fault_test  # noqa: E402


def test_a_postgres_restart_between_two_requests_fails_none_of_them(own_postgres):
    r = db_fault_test.restart_fault(own_postgres, requests=60)
    assert r["failed"] == 0, r


def test_a_stopped_postgres_is_503_with_retry_after_and_the_next_request_after_it_succeeds(
    own_postgres,
):
    r = db_fault_test.outage_fault(own_postgres, down_requests=6)
    assert r["while_down"] == {"503 database_unavailable": 6}, r  # never a 500
    assert r["retry_after"] == ["2"], r
    assert r["readyz_while_down"] == [503], r
    assert r["inline_robot_while_down"] == 200, r  # what needs no database is served
    assert r["first_after_back"] == "200" and r["after_back"] == {"200": 10}, r
    assert r["readyz_after_back"] == 200, r


def test_two_workers_on_one_sqlite_file_never_answer_database_is_locked(tmp_path: Path):
    r = db_fault_test.sqlite_fault(tmp_path, seconds=5.0)
    answers = r["answers"]
    assert set(answers) <= {"200", "201"}, r  # no 503, no 500, no "database is locked"
    assert answers.get("201", 0) > 10 and answers.get("200", 0) > 10, r
    assert r["latest_revision"] == answers["201"] + 1, r  # every PUT stored, none twice
