"""Optimal C_t and minimum cycle time (issue 7), checked against independent evaluations.

Every peak is re-evaluated on a trajectory rebuilt from the result's grid and the original
poses (its own grid derivatives, :func:`pmc_core.dynamics.motor_torques`), and compared with
TOPP-RA's bound (:func:`pmc_core.topp.compare_toppra`), never with stored numbers.
"""

from __future__ import annotations

import numpy as np
import pytest

from pmc_core import PoseTrajectory, SchedulingError, adept_cycle, schedule
from pmc_core.differentiation import GridDerivative
from pmc_core.dynamics import motor_torques, path_coefficients
from pmc_core.scheduling.optimal import default_knots, optimal_schedule
from pmc_core.scheduling.timemap import TimeMap
from pmc_core.topp import compare_toppra
from pmc_core.topp.cycle_time import minimum_cycle_time

#: Model peak vs the rebuilt trajectory's: the two differ only by the grid derivatives.
INDEPENDENT_RTOL = 1e-3
#: TOPP-RA's bound is computed on its own grid: allow it this much above a true re-timing.
BOUND_SLACK = 0.02
#: The same, tighter, for the default grid (1000 points): the bound moves by less than 1e-3
#: between 1000 and 8000 gridpoints on the Adept cycle, and a C_t is measured at its samples
#: only (its peak between samples is not seen): no C_t may come below it by more.
BOUND_GRID_RTOL = 2e-3
#: The issue's target for the optimal C_t without a jerk cap: within 1 % of the bound.
FREE_TARGET = 1.01


@pytest.fixture(scope="module")
def cycle() -> PoseTrajectory:
    return adept_cycle(1.0)


@pytest.fixture(scope="module")
def bound(cycle: PoseTrajectory) -> float:
    m = compare_toppra(cycle).methods["min_peak_bound"]
    assert m.status == "ok" and m.value is not None
    return float(m.value)


@pytest.fixture(scope="module")
def free(cycle: PoseTrajectory):
    return optimal_schedule(cycle)


@pytest.fixture(scope="module")
def capped(cycle: PoseTrajectory):
    return optimal_schedule(cycle, max_jerk_ratio=2.0)


def independent(result, poses):
    """Peak |torque|, peak |jerk| of a trajectory rebuilt from the result's grid."""
    tr = PoseTrajectory(result.times, poses)
    return float(np.abs(motor_torques(tr)).max()), float(np.abs(tr.joints.psi_dddot).max())


# --------------------------------------------------------------------------- the model


def test_time_map_is_the_grid_derivative_of_the_scheduled_grid():
    t = np.cumsum(np.r_[0.0, 1e-3 * (1.0 + 0.5 * np.sin(np.arange(400) / 7.0))])
    steps = np.diff(t) * (1.0 + 0.3 * np.cos(np.arange(400) / 30.0))
    new = np.r_[t[0], t[0] + np.cumsum(steps)]
    for mine, ref in zip(TimeMap(t)(steps), GridDerivative(t)(new), strict=True):
        np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-8 * np.abs(ref).max())


def test_closed_form_torque_is_the_inverse_dynamics_of_schedule(cycle):
    res = schedule(cycle)  # its torques come from inverse_dynamics on the re-timed poses
    P = cycle.params
    a, b, c = path_coefficients(cycle.poses, cycle.velocities, cycle.accelerations, P)
    s1, s2, _ = TimeMap(cycle.times)(np.diff(res.times))
    tau = (a * (-s2 / s1**3)[:, None] + b / (s1**2)[:, None] + c
           + P.b_motor * cycle.joints.psi_dot / s1[:, None])  # fmt: skip
    np.testing.assert_allclose(tau, res.torque_scheduled, atol=1e-9)


# --------------------------------------------------------------------------- optimal C_t


@pytest.mark.parametrize("name, ratio, cap", [("free", FREE_TARGET, None), ("capped", 1.06, 2.0)])
def test_optimal_peak_against_the_bound_and_an_independent_evaluation(
    request, cycle, bound, name, ratio, cap
):
    res = request.getfixturevalue(name)
    assert res.status in ("optimal", "improved"), res.message
    assert res.cycle_time_error < 1e-12
    assert res.trajectory.poses is cycle.poses or np.array_equal(res.trajectory.poses, cycle.poses)
    peak = float(res.peaks["torque"].scheduled.max())
    peak_ind, jerk_ind = independent(res, cycle.poses)
    assert peak == pytest.approx(peak_ind, rel=INDEPENDENT_RTOL)
    assert res.optimizer.model_peak == pytest.approx(peak_ind, rel=INDEPENDENT_RTOL)
    assert peak_ind >= (1.0 - BOUND_SLACK) * bound  # no re-timing beats the physical bound
    assert peak_ind <= ratio * bound
    assert peak_ind < float(np.abs(schedule(cycle).torque_scheduled).max())
    assert peak_ind < float(np.abs(motor_torques(cycle)).max())
    if cap is not None:
        jerk0 = float(np.abs(cycle.joints.psi_dddot).max())
        assert jerk_ind <= cap * jerk0 * (1.0 + INDEPENDENT_RTOL)
    info = res.optimizer
    assert 0 < info.iterations <= info.max_iterations  # the budget bounds the solve


@pytest.mark.parametrize("frequency", [1.0, 4.0])
def test_free_optimum_is_at_the_bound_within_the_target(frequency):
    # the bound is the convex program's lowest peak over every re-timing of the path
    # (pmc_core.topp), a method independent of the C_t's: the optimum cannot beat it beyond
    # the grids' tolerance, and it comes within FREE_TARGET of it
    tr = adept_cycle(frequency)
    bound = compare_toppra(tr).methods["min_peak_bound"].value
    res = optimal_schedule(tr)
    assert res.status == "optimal", res.message
    peak, _ = independent(res, tr.poses)
    assert (1.0 - BOUND_GRID_RTOL) * bound <= peak <= FREE_TARGET * bound


def test_jerk_cap_holds_on_the_rebuilt_trajectory_at_4_hz():
    tr = adept_cycle(4.0)
    res = optimal_schedule(tr, max_jerk_ratio=2.0)
    assert res.status == "optimal", res.message
    peak, jerk = independent(res, tr.poses)
    jerk0 = float(np.abs(tr.joints.psi_dddot).max())
    assert jerk <= 2.0 * jerk0 * (1.0 + INDEPENDENT_RTOL)
    assert res.optimizer.jerk_ratio <= 2.0 * (1.0 + 1e-4)  # the cap as the model measures it
    assert peak < float(np.abs(schedule(tr).torque_scheduled).max())


def test_a_cap_the_automatic_schedule_breaks_is_met(cycle):
    # the automatic C_t raises the peak jerk 3 % at 1 Hz: above a cap of 1, so the solve
    # starts from the unscheduled timing (jerk ratio 1) instead of a start that breaks it
    res = optimal_schedule(cycle, max_jerk_ratio=1.0)
    assert res.optimizer.auto_jerk_ratio > 1.0
    assert res.status == "optimal", res.message
    _, jerk = independent(res, cycle.poses)
    assert jerk <= float(np.abs(cycle.joints.psi_dddot).max()) * (1.0 + INDEPENDENT_RTOL)
    assert res.peaks["torque"].scheduled.max() < schedule(cycle).peaks["torque"].scheduled.max()


@pytest.mark.parametrize("samples, knots", [(21, None), (101, None), (41, 60)])
def test_short_grids_get_the_knots_they_resolve(samples, knots):
    # 100 coefficients on 20 steps made the start's normal equations singular (a 500 of the
    # service, found by the fuzz test): the default follows the grid, and more coefficients
    # than steps, asked for, fall back to the least-norm start
    tr = adept_cycle(2.0, samples=samples)
    res = optimal_schedule(tr, knots=knots)
    assert res.status in ("optimal", "improved", "not_improved"), res.message
    assert len(res.optimizer.coefficients) == (default_knots(samples) if knots is None else knots)
    assert res.cycle_time_error < 1e-12
    assert res.peaks["torque"].scheduled.max() <= schedule(tr).peaks["torque"].scheduled.max()


def test_default_knots_keep_ten_steps_per_span():
    assert [default_knots(n) for n in (5, 101, 301, 1001, 4001)] == [4, 13, 33, 100, 100]


def test_the_jerk_cap_costs_peak_torque(free, capped):
    assert capped.peaks["torque"].scheduled.max() >= free.peaks["torque"].scheduled.max()


def test_deterministic():
    tr = adept_cycle(2.0, samples=401)
    r1, r2 = optimal_schedule(tr), optimal_schedule(tr)
    assert r1.status == r2.status
    np.testing.assert_array_equal(r1.times, r2.times)


def test_a_spent_iteration_budget_is_a_status_not_a_timeout(cycle):
    res = optimal_schedule(cycle, max_iterations=1)
    info = res.optimizer
    assert (info.return_status, info.iterations, info.max_iterations) == (
        "Maximum_Iterations_Exceeded", 1, 1,
    )  # fmt: skip
    assert res.status in ("improved", "not_improved")
    assert "max_iterations=1 ran out" in res.message
    auto = schedule(cycle)
    if res.status == "not_improved":  # the automatic schedule, unchanged
        assert "automatic" in res.message
        np.testing.assert_array_equal(res.times, auto.times)
        assert res.critical_points == auto.critical_points
    else:  # a better C_t than the automatic one, not proven optimal
        assert res.peaks["torque"].scheduled.max() < auto.peaks["torque"].scheduled.max()
    # the same budget gives the same numbers (it counts iterations, not seconds)
    np.testing.assert_array_equal(optimal_schedule(cycle, max_iterations=1).times, res.times)


@pytest.mark.parametrize("samples", [501, 601])
def test_the_time_map_stays_increasing_on_every_grid(samples):
    # without s1 = dt'/dt > 0 in the NLP the one-sided stencil at sample 0 folded: IPOPT
    # converged to a C_t the grid cannot apply, and the automatic schedule came back
    res = optimal_schedule(adept_cycle(1.0, samples=samples))
    assert res.status == "optimal", res.message
    assert (np.diff(res.times) > 0).all()
    auto = schedule(adept_cycle(1.0, samples=samples))
    assert res.peaks["torque"].scheduled.max() < 0.8 * auto.peaks["torque"].scheduled.max()


def test_ct_bounds_hold():
    tr = adept_cycle(2.0, samples=401)
    res = optimal_schedule(tr, ct_bounds=(0.8, 1.3))
    assert res.status in ("optimal", "improved")
    # C_t is the step ratio of the two grids
    ratio = np.diff(res.times) / np.diff(tr.times)
    assert ratio.min() >= 0.8 * (1 - 1e-9) and ratio.max() <= 1.3 * (1 + 1e-9)
    assert res.cycle_time_error < 1e-12


def test_eq2_form_is_reproduced_by_the_library_eq2():
    tr = adept_cycle(2.0, samples=401)
    res = optimal_schedule(tr, form="eq2", bumps=2)
    assert res.status in ("optimal", "improved", "not_improved")
    again = schedule(
        tr, critical_points=res.critical_points
    )  # the library's own eq. 2 with those points
    np.testing.assert_allclose(res.times, again.times, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.torque_scheduled, again.torque_scheduled, atol=1e-9)
    if res.status != "not_improved":
        assert len(res.critical_points) == 2
        assert again.peaks["torque"].scheduled.max() < schedule(tr).peaks["torque"].scheduled.max()


def test_acceleration_basis_lowers_the_independent_acceleration_peak():
    tr = adept_cycle(1.0, samples=401)
    res = optimal_schedule(tr, basis="acceleration")
    assert res.status in ("optimal", "improved")
    rebuilt = PoseTrajectory(res.times, tr.poses).joints.psi_ddot
    auto = schedule(tr, basis="acceleration").scheduled.psi_ddot
    assert np.abs(rebuilt).max() < np.abs(auto).max()
    assert np.abs(rebuilt).max() == pytest.approx(
        res.peaks["acceleration"].scheduled.max(), rel=INDEPENDENT_RTOL
    )


def test_schedule_dispatches_optimal_and_guards_the_jerk_cap():
    tr = adept_cycle(2.0, samples=401)
    via = schedule(tr, critical_points="optimal", max_jerk_ratio=4.0)
    direct = optimal_schedule(tr, max_jerk_ratio=4.0)
    np.testing.assert_array_equal(via.times, direct.times)
    with pytest.raises(SchedulingError, match="max_jerk_ratio"):
        schedule(tr, critical_points="auto", max_jerk_ratio=2.0)


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"form": "bezier"}, "form"),
        ({"knots": 2}, "knots"),
        ({"max_jerk_ratio": 0.0}, "max_jerk_ratio"),
        ({"ct_bounds": (1.2, 2.0)}, "ct_bounds"),
        ({"max_iterations": 0}, "max_iterations"),
        ({"max_iterations": 2.5}, "max_iterations"),
        ({"bumps": 0}, "bumps"),
    ],
)
def test_invalid_options_name_the_field(kw, field):
    with pytest.raises(SchedulingError) as exc:
        optimal_schedule(adept_cycle(samples=101), **kw)
    assert exc.value.field == field


# --------------------------------------------------------------------------- minimum cycle time


@pytest.fixture(scope="module")
def minimum(cycle):
    return minimum_cycle_time(cycle)


def _keeps(times, poses, tau_max, w_max):
    tr = PoseTrajectory(times, poses)
    tq = float(np.abs(motor_torques(tr)).max())
    w = float(np.abs(tr.joints.psi_dot).max())
    return tq <= tau_max * (1 + 1e-4) and w <= w_max * (1 + 1e-4), tq, w


def test_minimum_cycle_time_unscheduled_is_the_first_crossing(cycle, minimum):
    P = cycle.params
    T = minimum.methods["unscheduled"].cycle_time
    scaled = lambda k: cycle.times * (k * T / cycle.duration)  # noqa: E731
    assert _keeps(scaled(1.0 + 1e-6), cycle.poses, P.tau_max, P.omega_max)[0]
    assert not _keeps(scaled(1.0 - 1e-3), cycle.poses, P.tau_max, P.omega_max)[0]


def test_minimum_cycle_time_methods_are_ordered_and_feasible(cycle, minimum):
    P = cycle.params
    m = minimum.methods
    assert all(e.status == "ok" for e in m.values()), {k: e.message for k, e in m.items()}
    t_topp = m["toppra_time_optimal"].cycle_time
    t_opt = m["ct_optimal"].cycle_time
    assert t_topp * (1.0 - BOUND_SLACK) <= t_opt <= m["unscheduled"].cycle_time
    assert m["ct_auto"].cycle_time >= t_topp * (1.0 - BOUND_SLACK)
    ok, tq, w = _keeps(m["ct_optimal"].times, cycle.poses, P.tau_max, P.omega_max)
    assert ok, (tq, w)
    auto = schedule(cycle, cycle_time=m["ct_auto"].cycle_time)
    assert _keeps(auto.times, cycle.poses, P.tau_max, P.omega_max)[0]


def test_minimum_cycle_time_below_the_static_load_is_infeasible(cycle):
    res = minimum_cycle_time(cycle, torque_limit=0.05, toppra=False)
    for name in ("unscheduled", "ct_auto", "ct_optimal"):
        assert res.methods[name].status == "infeasible"
        assert "static load" in res.methods[name].message
