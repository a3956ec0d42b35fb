"""Every optimiser stops on a count, never on the wall clock; no timing is in an answer.

The optimal C_t (``critical_points="optimal"``), the minimum cycle time and the TOPP-RA
comparison stop on iteration budgets (``max_iterations``, the friction fixed point, the
bisections), so the same request gives bit-identical numbers on an idle and on a loaded
machine; the wall clock only aborts (``compute_limit``: :class:`ComputeLimitError`, 504).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from pmc_core import adept_cycle
from pmc_core.io.json import comparison_json, cycle_time_json, plain, schedule_json
from pmc_core.scheduling.optimal import optimal_schedule

#: A key that names a wall-clock measurement or budget.
TIMING = re.compile(r"(^|_)(ms|s|sec|seconds)$|compute|elapsed|wall|cpu|time_limit|solve_")


def _keys(obj: Any, path: str = "") -> Iterator[str]:
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield f"{path}.{k}"
            yield from _keys(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for v in obj:
            yield from _keys(v, path)


def _busy(n: int) -> list[subprocess.Popen[bytes]]:
    """``n`` processes spinning a core each (the caller ends them)."""
    code = "while True: pass"
    return [subprocess.Popen([sys.executable, "-c", code]) for _ in range(n)]


def _arrays(res: Any) -> dict[str, Any]:
    info = res.optimizer
    return {
        "times": res.times,
        "ct": res.ct,
        "torque": res.torque_scheduled,
        "coefficients": np.array(info.coefficients),
        "iterations": info.iterations,
        "status": str(res.status),
        "message": res.message,
    }


def test_optimal_schedule_is_bit_identical_on_a_loaded_machine():
    # the jerk-capped solve takes ~1 s idle: under load it outlasted the former 2 s wall-clock
    # budget, so a loaded machine gave another (earlier) iterate
    tr = adept_cycle(1.0)
    t0 = time.perf_counter()
    idle = _arrays(optimal_schedule(tr, max_jerk_ratio=2.0))
    idle_s = time.perf_counter() - t0
    procs = _busy(os.cpu_count() or 2)
    try:
        time.sleep(0.2)
        t0 = time.perf_counter()
        loaded = _arrays(optimal_schedule(tr, max_jerk_ratio=2.0))
        loaded_s = time.perf_counter() - t0
    finally:
        for p in procs:
            p.kill()
            p.wait()
    assert idle["status"] == "optimal"
    for k, v in idle.items():
        if isinstance(v, np.ndarray):
            assert v.tobytes() == loaded[k].tobytes(), k  # bit for bit
        else:
            assert v == loaded[k], k
    print(f"idle {idle_s:.2f} s, loaded {loaded_s:.2f} s: bit-identical")


@pytest.fixture(scope="module")
def answers() -> dict[str, dict[str, Any]]:
    from pmc_core.topp import compare_toppra
    from pmc_core.topp.cycle_time import minimum_cycle_time

    tr = adept_cycle(2.0, samples=201)
    cmp = compare_toppra(tr, critical_points="optimal", gridpoints=200)
    mct = minimum_cycle_time(tr, knots=12)
    return {
        "schedule": plain(schedule_json(optimal_schedule(tr))),
        "comparison": plain(comparison_json(cmp)),
        "cycle_time": plain(cycle_time_json(mct)),
        "_cmp": {"methods": list(cmp.methods), "method_ms": cmp.method_ms},
        "_mct": {"methods": list(mct.methods), "method_ms": mct.method_ms},
    }


@pytest.mark.parametrize("name", ["schedule", "comparison", "cycle_time"])
def test_no_timing_in_an_encoded_answer(answers, name):
    keys = list(_keys(answers[name]))
    assert any(k.endswith(".status") for k in keys)  # the walk sees nested keys
    assert not [k for k in keys if TIMING.search(k.rsplit(".", 1)[-1])]


def test_timings_are_kept_apart_per_method(answers):
    for part in ("_cmp", "_mct"):
        info = answers[part]
        assert set(info["method_ms"]) == set(info["methods"])
        assert all(v >= 0.0 for v in info["method_ms"].values())
    assert {"ct_auto", "ct_optimal", "min_peak_bound"} <= set(answers["_cmp"]["method_ms"])
