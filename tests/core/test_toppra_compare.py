"""TOPP-RA comparison: path, constraints, the bound and failures as results (issue 5).

Independent references: the trajectory's own velocities (path tangent), the full inverse
dynamics evaluated here (grid and dense torques), toppra's own ``ParametrizeConstAccel``
(durations), the bound's defining property (time-optimal duration at the bound = T), and
the bound's two methods against each other (one conic program, a bisection over TOPP-RA).
"""

from __future__ import annotations

import numpy as np
import pytest
import toppra.algorithm as talgo
from toppra.exceptions import ToppraError
from toppra.parametrizer import ParametrizeConstAccel

from pmc_core import PmcError, adept_cycle
from pmc_core.dynamics import inverse_dynamics
from pmc_core.errors import ParameterError
from pmc_core.kinematics import jacobian
from pmc_core.params import limit_vector
from pmc_core.topp import (
    ComputeLimitError,
    compare_toppra,
    rest_segments,
    segment_path,
)
from pmc_core.topp.bound import BOUND_METHODS, min_peak_bound
from pmc_core.topp.convex import solve_convex_bound
from pmc_core.topp.solve import Deadline, build_segments

GRID = 400  # small grid: the checks below hold on any grid; keeps the tests fast


@pytest.fixture(scope="module")
def cycle():
    return adept_cycle(1.0)


@pytest.fixture(scope="module")
def result(cycle):
    return compare_toppra(cycle, gridpoints=GRID)


def test_rest_points_split_the_round_trip(cycle):
    assert rest_segments(cycle) == [(0, 500), (500, 1000)]


def test_path_interpolates_the_samples_along_the_trajectory_tangent(cycle):
    path, length = segment_path(cycle, 0, 500)
    k = np.arange(50, 451, 50)
    v = cycle.velocities[k]
    # find each sample's s on the path: the spline passes through the kept samples
    s = np.linspace(0.0, 1.0, 20001)
    X = path(s)
    j = np.argmin(np.linalg.norm(X[None, :, :] - cycle.poses[k][:, None, :], axis=2), axis=1)
    assert np.allclose(X[j], cycle.poses[k], atol=2e-4)
    tangent = path(s[j], 1)
    cos = np.sum(tangent * v, axis=1) / np.linalg.norm(tangent, axis=1) / np.linalg.norm(v, axis=1)
    assert np.all(cos > 1 - 1e-6)
    # s is the normalised motor-space arc length: |dpsi/ds| = length
    dpsi = np.einsum("nij,nj->ni", jacobian(X[j], check=False), tangent)
    assert np.allclose(np.linalg.norm(dpsi, axis=1), length, rtol=1e-3)


def test_fixed_duration_lasts_the_cycle_time(result):
    m = result.methods["toppra_fixed_duration"]
    assert m.status == "ok"
    assert abs(m.duration - 1.0) < 1e-4
    # toppra's own output parametrisation agrees on the duration
    from pmc_core.topp import PosePath  # noqa: F401  (type of the path)

    total = 0.0
    for grid, sd in zip(m.grid, m.sd, strict=True):
        dummy = _LinePath()
        total += ParametrizeConstAccel(dummy, grid, sd).duration
    assert abs(total - 1.0) < 1e-4


class _LinePath:
    """Stand-in geometric path for ParametrizeConstAccel (only the timing is used)."""

    dof = 4
    path_interval = np.array([0.0, 1.0])

    def __call__(self, s, order=0):
        return np.zeros((np.size(s), 4))


def test_bound_is_below_every_dense_peak_and_is_tight(result, cycle):
    bound = result.methods["min_peak_bound"]
    assert bound.status == "ok" and bound.value > 0
    for name, m in result.methods.items():
        assert m.status == "ok", name
        assert bound.value <= m.peak_torque_dense.max() * (1 + 1e-9), name
    assert result.ct_auto_over_bound >= 1.0
    # the defining property: time-optimal at the bound as limit lasts T
    again = compare_toppra(cycle, gridpoints=GRID, torque_limit=bound.value)
    assert abs(again.methods["toppra_time_optimal"].duration - 1.0) < 1e-3


def test_grid_torque_keeps_the_limit_and_dense_exceedance_is_measured(result):
    m = result.methods["toppra_time_optimal"]
    lim = result.torque_limit
    assert np.all(m.peak_torque_grid <= lim * (1 + 1e-6))
    assert m.peak_torque_grid.max() > 0.999 * lim.max()  # time-optimal: the limit is active
    # between gridpoints the constant-sdd output exceeds it (collocation): a few percent
    assert 0.0 < m.limit_exceedance < 0.5
    assert m.dense_over_grid == pytest.approx(
        m.peak_torque_dense.max() / m.peak_torque_grid.max() - 1
    )


def test_dense_torque_matches_an_independent_evaluation(result, cycle):
    m = result.methods["toppra_time_optimal"]
    grid, sd = m.grid[0], m.sd[0]
    path, _ = segment_path(cycle, 0, 500)
    # midpoints of each interval in time under constant sdd
    u = 0.5 * np.diff(sd**2) / np.diff(grid)
    dt = 2 * np.diff(grid) / (sd[1:] + sd[:-1])
    h = 0.5 * dt
    s = grid[:-1] + sd[:-1] * h + 0.5 * u * h**2
    sdm = sd[:-1] + u * h
    X, X1, X2 = path(s), path(s, 1), path(s, 2)
    tau = inverse_dynamics(
        X, X1 * sdm[:, None], X2 * sdm[:, None] ** 2 + X1 * u[:, None], check=False
    )
    assert np.all(np.abs(tau).max(axis=0) <= m.peak_torque_dense * (1 + 1e-9))
    assert np.abs(tau).max() > m.peak_torque_grid.max()  # midpoints already exceed the grid


def test_interpolation_scheme_shrinks_the_dense_excess(cycle):
    r = compare_toppra(cycle, gridpoints=200, discretization="interpolation")
    c = compare_toppra(cycle, gridpoints=200)
    ex_i = r.methods["toppra_time_optimal"].limit_exceedance
    ex_c = c.methods["toppra_time_optimal"].limit_exceedance
    assert ex_i < 0.2 * ex_c
    # collocation relaxes the constraints: its bound is the lower one
    assert c.methods["min_peak_bound"].value <= r.methods["min_peak_bound"].value


def test_limits_below_the_static_load_are_infeasible_results(cycle):
    r = compare_toppra(cycle, gridpoints=100, torque_limit=1e-3)
    for name in ("toppra_time_optimal", "toppra_fixed_duration"):
        assert r.methods[name].status == "infeasible"
        assert "static load" in r.methods[name].message
    assert r.methods["min_peak_bound"].status == "ok"
    assert r.methods["ct_auto"].within_limits is False


def test_too_short_cycle_time_is_unreachable_with_the_optimum(cycle):
    r = compare_toppra(cycle, gridpoints=100, cycle_time=0.15)
    fixed = r.methods["toppra_fixed_duration"]
    assert fixed.status == "duration_unreachable"
    assert fixed.optimal_duration == pytest.approx(r.methods["toppra_time_optimal"].duration)
    assert fixed.optimal_duration > 0.15
    assert r.methods["min_peak_bound"].value > 10.0  # faster than 10 N m allows


def test_speed_limit_is_kept_and_can_make_the_bound_unreachable(cycle):
    r = compare_toppra(cycle, gridpoints=200, velocity_limit=120.0)
    m = r.methods["toppra_time_optimal"]
    assert m.peak_speed.max() <= 120.0 * 1.01
    assert r.methods["min_peak_bound"].status == "ok"
    slow = compare_toppra(cycle, gridpoints=100, velocity_limit=5.0)
    assert slow.methods["min_peak_bound"].status == "duration_unreachable"
    assert slow.methods["min_peak_bound"].optimal_duration > 1.0


def test_solver_failure_is_a_failed_result(cycle, monkeypatch):
    def boom(self, *a, **k):
        raise ToppraError("solver exploded")

    monkeypatch.setattr(talgo.TOPPRA, "compute_parameterization", boom)
    r = compare_toppra(cycle, gridpoints=100)
    m = r.methods["toppra_time_optimal"]
    assert m.status == "failed" and "solver exploded" in m.message
    assert r.methods["toppra_fixed_duration"].status == "failed"


def test_compute_limit_raises_a_timeout_error(cycle):
    with pytest.raises(ComputeLimitError) as info:
        compare_toppra(cycle, gridpoints=400, compute_limit=1e-4)
    assert isinstance(info.value, PmcError) and isinstance(info.value, TimeoutError)
    assert info.value.to_detail()["field"] == "compute_limit"


def test_given_points_add_ct_given(cycle):
    r = compare_toppra(cycle, gridpoints=100, critical_points=[(0.15, 0.5, 0.15)])
    assert r.methods["ct_given"].critical_points == [[0.15, 0.5, 0.15]]


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"torque_limit": [1.0, 2.0]}, "torque_limit"),
        ({"velocity_limit": -1.0}, "velocity_limit"),
        ({"gridpoints": 5}, "gridpoints"),
        ({"compute_limit": 0.0}, "compute_limit"),
        ({"wrench": np.zeros((1001, 6))}, "wrench"),
        ({"discretization": "spline"}, "discretization"),
    ],
)
def test_invalid_options_name_the_argument(cycle, kw, field):
    with pytest.raises(ParameterError) as info:
        compare_toppra(cycle, **kw)
    assert info.value.field == field


def test_bound_search_failure_is_a_result_not_an_exception(monkeypatch):
    """A lost bracket in the bisection's root search comes back as status 'failed' (no 500)."""
    import pmc_core.topp.bound as tb

    def broken(*args, **kwargs):
        raise ValueError("f(a) and f(b) must have different signs")

    monkeypatch.setattr(tb, "brentq", broken)
    P, segs = _segments(adept_cycle(samples=201), 200)
    bound = min_peak_bound(segs, P, None, 1.0, P.omega_max * np.ones(4), Deadline(60.0), 0.0,
                           method="bisection")  # fmt: skip
    assert bound.status == "failed"
    assert "lost its bracket" in bound.message


def test_convex_solver_failure_is_a_result_not_an_exception(monkeypatch):
    """Clarabel stopping without a solution comes back as status 'failed' in the comparison."""
    import clarabel

    real = clarabel.DefaultSettings

    def few_iterations():
        s = real()
        s.max_iter = 2
        return s

    monkeypatch.setattr(clarabel, "DefaultSettings", few_iterations)
    c = compare_toppra(adept_cycle(samples=201), gridpoints=200)
    bound = c.methods["min_peak_bound"]
    assert bound.status == "failed"
    assert "convex bound program was not solved" in bound.message
    assert c.methods["toppra_time_optimal"].status == "ok"


def _segments(cycle, gridpoints, wrench=None, interpolation=False, velocity_limit=None):
    P = cycle.params
    w_lim = limit_vector(velocity_limit, P.omega_max, "velocity_limit")
    tau_lim = limit_vector(None, P.tau_max, "torque_limit")
    _, segs = build_segments(cycle, P, wrench, tau_lim, w_lim, gridpoints=gridpoints,
                             interpolation=interpolation)  # fmt: skip
    return P, segs


@pytest.mark.parametrize(
    ("frequency", "gridpoints", "wrench", "interpolation"),
    [
        (1.0, 200, None, False),
        (1.0, 1000, None, False),
        (4.0, 200, [0.0, 0.0, 0.5, 0.0, 0.0, -30.0], False),
        (1.0, 200, None, True),
        pytest.param(1.0, 4000, None, False, marks=pytest.mark.slow),
    ],
)
def test_convex_bound_equals_the_bisection(frequency, gridpoints, wrench, interpolation):
    """The one conic program and the root search over TOPP-RA solves (an independent method:
    toppra's own solver, the friction as a fixed point) give the same bound and profile."""
    cycle = adept_cycle(frequency)
    P, segs = _segments(cycle, gridpoints, wrench, interpolation)
    w_lim = np.full(4, P.omega_max)
    T = cycle.duration
    got = {
        m: min_peak_bound(segs, P, wrench, T, w_lim, Deadline(120.0), 0.0, method=m)
        for m in BOUND_METHODS
    }
    convex, bisection = got["convex"], got["bisection"]
    assert convex.status == bisection.status == "ok"
    assert convex.value == pytest.approx(bisection.value, rel=1e-4)  # the issue asks 0.2 %
    assert convex.duration == pytest.approx(T, rel=1e-5)
    # the fastest profile at the peak is TOPP-RA's time-optimal one at the bound
    for a, b in zip(convex.sd, bisection.sd, strict=True):
        assert np.abs(a - b).max() <= 1e-3 * b.max()
    # the grid torque, friction included, keeps the bound and reaches it
    assert convex.peak_torque_grid.max() == pytest.approx(convex.value, rel=1e-6)


def test_convex_friction_forms_agree_and_the_exact_one_is_one_solve(cycle):
    P, segs = _segments(cycle, 300)
    exact = solve_convex_bound(segs, P.b_motor, 1.0, Deadline(60.0), interpolation=False)
    fixed = solve_convex_bound(segs, P.b_motor, 1.0, Deadline(60.0), interpolation=False,
                               friction="fixed_point")  # fmt: skip
    assert exact.friction == "exact" and exact.solves == 1
    assert fixed.friction == "fixed_point" and fixed.solves > 1
    assert exact.value == pytest.approx(fixed.value, rel=1e-5)


def test_convex_bound_unreachable_duration_has_the_closed_form_optimum(cycle):
    """Speed limits alone: x = x_max inside, rest at the ends; TOPP-RA at an unlimited
    torque gets the same duration."""
    P, segs = _segments(cycle, 200, velocity_limit=5.0)
    w_lim = np.full(4, 5.0)
    convex = min_peak_bound(segs, P, None, 1.0, w_lim, Deadline(60.0), 0.0)
    bisection = min_peak_bound(segs, P, None, 1.0, w_lim, Deadline(60.0), 0.0,
                               method="bisection")  # fmt: skip
    assert convex.status == bisection.status == "duration_unreachable"
    assert convex.optimal_duration == pytest.approx(bisection.optimal_duration, rel=1e-6)
