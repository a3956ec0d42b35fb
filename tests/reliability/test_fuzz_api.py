"""Schemathesis against the running service's own OpenAPI: every ``/v1`` operation.

Two CLI runs against one real uvicorn (API key on, so the auth checks mean something):

1. ``mode=all`` (valid and invalid data), every check but ``positive_data_acceptance``
   (reachability, singularity margins and the sample count cannot be written in a JSON
   schema, so schema-valid trajectories are mostly and rightly 422) and the built-in
   ``not_a_server_error`` (replaced by ``no_server_error``, which allows only the documented
   504 of a spent ``compute_limit``);
2. ``mode=positive`` with ``PMC_FUZZ_VALID=1``: a reachable trajectory in every body, so the
   fuzzed options reach the library (this run found the NaN and overflow bugs).

Both add ``no_internal_leak`` (no traceback or path in any error body). The response log
written by the hooks counts the cases and the 5xx independently of the CLI's summary.
The seed is fixed; the README has the same commands.
"""

from __future__ import annotations

import collections
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from .conftest import API_KEY

pytestmark = pytest.mark.slow

HOOKS = Path(__file__).with_name("st_hooks.py")
SEED = 20261214
#: Cases per operation of each run (the coverage phase adds its boundary cases on top).
MAX_EXAMPLES = {"all": 50, "valid": 10, "identify": 5}
#: The identification takes a log of at least 100 samples (three arrays, minItems 100):
#: generating valid ones is slow, so it gets a run of its own with fewer cases.
IDENTIFY = "identify_robot"
#: Every check schemathesis 4 has, by name: ``all`` would also switch on max_response_time
#: (below), which no --exclude-checks can switch off again.
CHECKS = (
    "not_a_server_error,status_code_conformance,content_type_conformance,"
    "response_headers_conformance,response_schema_conformance,negative_data_rejection,"
    "positive_data_acceptance,missing_required_header,unsupported_method,"
    "allow_header_conformance,use_after_free,ensure_resource_availability,ignored_auth,"
    "object_level_authorization,no_internal_leak,no_server_error"
)
#: use_after_free: a deleted robot's revisions stay readable on purpose (issue 15: an answer
#: stays traceable to the robot revision it was computed for), which that check calls a bug.
#: Not run: max_response_time (ST112, a 10 s limit under ``--checks all``), a wall-clock
#: limit, which a correct server misses on a loaded machine (a 12.3 s full simulation while
#: the other xdist worker ran beside it); response times are the benchmarks' business
#: (bench/), and the slowest case is printed in the summary below.
EXCLUDE = "positive_data_acceptance,not_a_server_error,use_after_free"
VALID_CHECKS = (
    "status_code_conformance,content_type_conformance,"
    "response_schema_conformance,no_server_error,no_internal_leak"
)


def schemathesis_cmd(url: str, mode: str, report_dir: Path) -> list[str]:
    """The CLI call of one run (what the README shows)."""
    exe = Path(sys.executable).with_name("schemathesis")
    cmd = [
        str(exe),
        "run",
        f"{url}/openapi.json",
        "--include-path-regex",
        "^/v1/",
        "-H",
        f"X-API-Key: {API_KEY}",
        "--seed",
        str(SEED),
        "--max-examples",
        str(MAX_EXAMPLES[mode]),
        "--workers",
        "2",
        "--request-timeout",
        "60",
        "--generation-database",
        "none",
        "--no-color",
        "--report",
        "junit",
        "--report-dir",
        str(report_dir),
    ]
    if mode == "identify":
        # no coverage phase: its negative anyOf cases of the nested log schema crashed
        # schemathesis 4.32 itself now and then ("AST constructor recursion depth mismatch")
        cmd += ["--include-operation-id", IDENTIFY, "--mode", "all", "--checks", CHECKS,
                "--exclude-checks", EXCLUDE, "--phases", "examples,fuzzing"]  # fmt: skip
    else:
        cmd += ["--exclude-operation-id", IDENTIFY]
    if mode == "all":
        cmd += ["--mode", "all", "--checks", CHECKS, "--exclude-checks", EXCLUDE]
    elif mode == "valid":
        cmd += ["--mode", "positive", "--checks", VALID_CHECKS]
    return cmd


def run(url: str, mode: str, tmp: Path) -> tuple[subprocess.CompletedProcess[str], list[str]]:
    log = tmp / f"responses-{mode}.log"
    env = {**os.environ, "SCHEMATHESIS_HOOKS": str(HOOKS), "PMC_FUZZ_LOG": str(log)}
    if mode == "valid":
        env["PMC_FUZZ_VALID"] = "1"
    proc = subprocess.run(
        schemathesis_cmd(url, mode, tmp / f"report-{mode}"),
        cwd=tmp,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    lines = log.read_text().splitlines() if log.exists() else []
    return proc, lines


def test_fuzz_every_v1_operation(served, tmp_path):
    # its own robot store: profiles other tests stored in the session's must not steer it
    srv = served(PMC_API_KEY=API_KEY, PMC_DATA_DIR=str(tmp_path / "data"))
    t0 = time.monotonic()
    results = {mode: run(srv.url, mode, tmp_path) for mode in ("all", "valid", "identify")}
    wall = time.monotonic() - t0
    statuses: collections.Counter[str] = collections.Counter()
    ops: set[str] = set()
    slowest = (0.0, "")
    for _proc, lines in results.values():
        for line in lines:
            method, path, status, elapsed = line.split()
            statuses[status] += 1
            ops.add(f"{method} {path}")
            slowest = max(slowest, (float(elapsed), f"{method} {path} {status}"))
    total = sum(statuses.values())
    five = {s: n for s, n in statuses.items() if s.startswith("5")}
    summary = (
        f"fuzz: {total} cases in {wall:.0f} s, statuses {dict(sorted(statuses.items()))}, "
        f"5xx {five}, slowest {slowest[0]:.1f} s ({slowest[1]})"
    )
    print(summary)
    (tmp_path / "summary.txt").write_text(summary + "\n")
    for mode, (proc, _) in results.items():
        assert proc.returncode == 0, f"{mode} run failed:\n{proc.stdout[-6000:]}{proc.stderr}"
    assert total >= 1000, summary
    # the only 5xx allowed is the documented 504 of compute_limit (checked per case by
    # no_server_error); every /v1 operation of the spec was called
    assert set(five) <= {"504"}, summary
    assert srv.process.poll() is None
    spec_ops = {
        l.split()[0] + " " + l.split()[1]
        for l in results["all"][1]
        if l.split()[0] in ("GET", "POST")
    }
    assert {
        "POST /v1/schedule",
        "GET /v1/trajectories/adept",
        "GET /v1/robots/{name}",
        "POST /v1/simulate",
        "POST /v1/compare/toppra",
    } <= spec_ops, sorted(ops)
    assert any("/identify" in op for op in ops), sorted(ops)
