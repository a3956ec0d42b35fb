"""The compute budget (pmc_core.deadline): checked deep inside a TOPP-RA comparison, counted
from a given start, never changing a number; toppra imported without matplotlib."""

from __future__ import annotations

import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from pmc_core import adept_cycle
from pmc_core.deadline import (
    ComputeLimitError,
    Deadline,
    check_deadline,
    current_deadline,
    deadline_scope,
)
from pmc_core.topp import compare_toppra
from pmc_core.topp.solve import (
    CHECK_EVERY_STAGES,
    CheckedSolver,
    build_segments,
    solve_segment,
    toppra_duration,
)


@pytest.fixture(scope="module")
def cycle():
    return adept_cycle(samples=201)


def test_a_budget_counts_from_its_start_not_from_the_call(cycle):
    """A request that waited 1 s before its comparison began has no 0.5 s budget left."""
    with pytest.raises(ComputeLimitError) as info:
        compare_toppra(cycle, gridpoints=100, compute_limit=0.5, started=time.perf_counter() - 1)
    assert info.value.stage == "the start" and info.value.to_detail()["limit_s"] == 0.5


def test_a_budget_never_changes_an_answer(cycle):
    a = compare_toppra(cycle, gridpoints=100, compute_limit=60.0)
    b = compare_toppra(cycle, gridpoints=100)
    for name, m in a.methods.items():
        assert m.status == b.methods[name].status, name
        if m.peak_torque_dense is not None:
            assert m.peak_torque_dense.tobytes() == b.methods[name].peak_torque_dense.tobytes()


def test_a_toppra_pass_stops_inside_itself_when_the_budget_is_spent(cycle):
    """Inside a deadline's scope every toppra instance checks it every CHECK_EVERY_STAGES
    stage solves: a spent budget raises from within the pass, naming it."""
    tau = np.full(4, 10.0)
    _, segs = build_segments(cycle, cycle.params, None, tau, np.full(4, 628.0),
                             gridpoints=400, interpolation=False)  # fmt: skip
    assert isinstance(segs[0].instance(False).solver_wrapper, CheckedSolver) is False
    with deadline_scope(Deadline(0.0)):
        inst = segs[0].instance(False)
        assert isinstance(inst.solver_wrapper, CheckedSolver)
        with pytest.raises(ComputeLimitError) as info:
            solve_segment(segs[0])
    assert info.value.stage == "a TOPP-RA pass"
    assert 2 * len(segs[0].grid) > CHECK_EVERY_STAGES  # a pass makes ~2 stage solves a point


def test_without_a_budget_a_solve_is_unchanged(cycle):
    tau = np.full(4, 10.0)
    _, segs = build_segments(cycle, cycle.params, None, tau, np.full(4, 628.0),
                             gridpoints=400, interpolation=False)  # fmt: skip
    plain = solve_segment(segs[0])
    with deadline_scope(Deadline(60.0)):
        checked = solve_segment(segs[0])
    assert plain.sd.tobytes() == checked.sd.tobytes()  # type: ignore[union-attr]


def _toppra_loop(xs, deltas):
    """toppra 0.6's ``_compute_duration``, as written there."""
    sds = np.sqrt(xs)
    t = 0
    for i in range(len(deltas)):
        t += 2 * deltas[i] / (sds[i + 1] + sds[i] + 1e-9)
    return t


@pytest.mark.parametrize("n", [2, 3, 17, 2001])
def test_the_vectorised_duration_is_toppras_bit_for_bit(n):
    rng = np.random.default_rng(n)
    xs, deltas = rng.random(n) * 7.0, rng.random(n - 1) * 1e-3
    assert toppra_duration(xs, deltas) == _toppra_loop(xs, deltas)


def test_each_thread_has_its_own_deadline():
    seen: list[object] = []

    def other() -> None:
        seen.append(current_deadline())
        check_deadline("elsewhere")  # none there: no raise

    with deadline_scope(Deadline(0.0)) as d:
        assert current_deadline() is d
        t = threading.Thread(target=other)
        t.start()
        t.join()
        with pytest.raises(ComputeLimitError):
            check_deadline("here")
    assert seen == [None] and current_deadline() is None


def test_toppra_comes_without_matplotlib_and_its_plots_still_load_it():
    code = (
        "import sys, pmc_core.topp, toppra.algorithm.algorithm as a\n"
        "print('matplotlib' in sys.modules)\n"
        "import matplotlib; matplotlib.use('Agg')\n"
        "import matplotlib.pyplot as plt\n"
        "print(a.plt.figure is plt.figure)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120)  # fmt: skip
    assert out.stdout.split() == ["False", "True"], out.stdout + out.stderr
