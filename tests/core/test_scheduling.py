import numpy as np
import pytest
from scipy.integrate import quad

from pmc_core import (
    TABLE1_POINTS,
    PoseTrajectory,
    SchedulingError,
    adept_cycle,
    auto_critical_points,
    ct,
    ct_integral,
    schedule,
)


def eq1_raw(t, T, pts):
    return 1.0 + sum(A * np.exp(-3 * (t - ti * T) ** 2 / (B * T) ** 2) for ti, A, B in pts)


@pytest.mark.parametrize("T", [1.0, 0.25, 3.0])
@pytest.mark.parametrize(
    "pts", [TABLE1_POINTS, [(0.0, 2.0, 0.3)], [(1.0, 0.7, 0.05), (0.5, -0.4, 0.2)]]
)
def test_ct_integral_closed_form_against_quadrature(T, pts):
    ref = sum(
        A
        * quad(
            lambda t, ti=ti, B=B: np.exp(-3 * (t - ti * T) ** 2 / (B * T) ** 2),
            0,
            T,
            epsabs=0.0,
            epsrel=1e-13,  # 1e-14 is below what quad can reach: roundoff warnings
            limit=200,
        )[0]
        for ti, A, B in pts
    )
    assert ct_integral(T, pts) == pytest.approx(ref, rel=1e-12, abs=1e-15)
    # eq. 2: the normalised C_t integrates to T
    total = quad(lambda t: float(ct(t, T, pts)), 0, T, epsabs=0, epsrel=1e-13, limit=200)[0]
    assert total == pytest.approx(T, rel=1e-12)


def test_ct_shape_of_eq_2():
    T = 2.0
    t = np.linspace(0, T, 7)
    expected = eq1_raw(t, T, TABLE1_POINTS) * T / (T + ct_integral(T, TABLE1_POINTS))
    np.testing.assert_allclose(ct(t, T, TABLE1_POINTS), expected, rtol=1e-15)
    np.testing.assert_allclose(ct(t, T, []), 1.0)


def test_schedule_keeps_poses_and_cycle_time_and_scales_steps():
    tr = adept_cycle()
    r = schedule(tr, critical_points=TABLE1_POINTS, basis="acceleration")
    T = tr.duration
    assert abs((r.times[-1] - r.times[0]) - T) / T <= 1e-12
    assert r.cycle_time_error <= 1e-12
    np.testing.assert_array_equal(r.trajectory.poses, tr.poses)
    dt, dt2 = np.diff(tr.times), np.diff(r.times)
    raw = eq1_raw(tr.times[:-1], T, TABLE1_POINTS)
    c = T / np.sum(raw * dt)  # card section 6: normalised on the discrete grid
    np.testing.assert_allclose(dt2, c * raw * dt, rtol=1e-9)
    np.testing.assert_allclose(r.ct, c * raw, rtol=1e-12)
    # the discrete normalisation is close to eq. 2's continuous one
    np.testing.assert_allclose(r.ct, ct(tr.times[:-1], T, TABLE1_POINTS), rtol=1e-3)


def test_scheduled_profiles_equal_direct_differentiation_on_the_new_grid():
    tr = adept_cycle()
    r = schedule(tr, critical_points="auto", basis="acceleration")
    direct = PoseTrajectory(r.times, tr.poses).joints
    for name, tol in (("psi", 1e-15), ("psi_dot", 1e-6), ("psi_ddot", 1e-4), ("psi_dddot", 2e-2)):
        a, b = getattr(r.scheduled, name), getattr(direct, name)
        assert np.abs(a - b).max() / np.abs(b).max() < tol, name


def test_auto_points_on_the_adept_cycle_and_peak_reduction():
    tr = adept_cycle()
    r = schedule(tr, critical_points="auto", basis="acceleration")
    pts = np.array(r.critical_points)
    assert len(pts) == 4  # one per accelerating/braking phase, like Table 1
    np.testing.assert_allclose(np.sort(pts[:, 0]), np.sort(1 - pts[:, 0]), atol=2e-3)  # symmetric
    assert np.all(pts[:, 1] > 0) and np.all(pts[:, 2] > 0)
    # independent peak computation, from derivatives on the scheduled grid itself
    before = np.abs(tr.joints.psi_ddot).max()
    after = np.abs(PoseTrajectory(r.times, tr.poses).joints.psi_ddot).max()
    assert r.peaks["acceleration"].reduction == pytest.approx(1 - after / before, abs=2e-3)
    assert 1 - after / before > 0.12  # measured 15 %


def test_table1_points_report_what_they_do():
    """With Table 1 the peak acceleration of our cycle goes up: report it as measured."""
    tr = adept_cycle()
    r = schedule(tr, critical_points=TABLE1_POINTS, basis="acceleration")
    before = np.abs(tr.joints.psi_ddot).max(axis=0)
    np.testing.assert_allclose(r.peaks["acceleration"].original, before, rtol=1e-12)
    after = np.abs(PoseTrajectory(r.times, tr.poses).joints.psi_ddot).max()
    assert r.peaks["acceleration"].reduction == pytest.approx(1 - after / before.max(), abs=2e-3)


def test_auto_rule_on_a_single_synthetic_peak():
    t = np.linspace(0, 1, 2001)
    y = np.column_stack([1 + 4 * np.exp(-(((t - 0.3) / 0.05) ** 2))] + [np.ones_like(t)] * 3)
    ((tc, A, B),) = auto_critical_points(t, y)
    rms = np.sqrt(np.trapezoid(y[:, 0] ** 2, t))
    above = t[y[:, 0] > rms]
    assert tc == pytest.approx(0.3, abs=1e-3)
    assert A == pytest.approx(5 / rms - 1, rel=1e-9)
    assert B == pytest.approx(above[-1] - above[0], rel=1e-9)
    assert auto_critical_points(t, np.ones((len(t), 4))) == []


def test_empty_points_is_identity_and_cycle_time_rescales():
    tr = adept_cycle(samples=401)
    r = schedule(tr, critical_points=[], basis="acceleration")
    np.testing.assert_allclose(r.times, tr.times, atol=1e-15)
    assert r.peaks["acceleration"].reduction == pytest.approx(0, abs=1e-12)
    r2 = schedule(tr, critical_points=[], basis="acceleration", cycle_time=0.5)
    assert r2.times[-1] == pytest.approx(0.5, rel=1e-12)
    np.testing.assert_allclose(r2.original.psi_ddot, 4 * tr.joints.psi_ddot, rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize(
    "points,match",
    [
        ("best", "critical_points: expected 'auto' or a list"),
        ([(0.5, 0.3)], r"critical_points\[0\]: expected \(t/T, A, B/T\)"),
        ([(0.5, 0.3, 0.1), (1.5, 0.3, 0.1)], r"critical_points\[1\].t: t/T = 1.5 outside"),
        ([(0.5, -1.0, 0.1)], r"critical_points\[0\].A: A = -1.0 must be > -1"),
        ([(0.5, 0.3, 0.0)], r"critical_points\[0\].B: B/T = 0.0 must be > 0"),
        ([(0.5, np.nan, 0.1)], r"critical_points\[0\]: values must be finite"),
        ([(0.3, -0.9, 0.3), (0.35, -0.9, 0.3)], "C_t <= 0 at step"),
    ],
)
def test_bad_critical_points(points, match):
    with pytest.raises(SchedulingError, match=match):
        schedule(adept_cycle(samples=101), critical_points=points, basis="acceleration")


def test_bad_basis_and_cycle_time():
    tr = adept_cycle(samples=101)
    with pytest.raises(SchedulingError, match="basis: expected 'torque' or 'acceleration'"):
        schedule(tr, basis="jerk")  # type: ignore[arg-type]
    with pytest.raises(SchedulingError, match="cycle_time: must be > 0"):
        schedule(tr, basis="acceleration", cycle_time=-1)


@pytest.mark.parametrize(
    "points,match",
    [
        # the normalisation squeezes every other step below the float resolution of t
        ([(0.5, 1e300, 1e-3)], "critical_points: the scheduled time steps collapse at step"),
        # a 1e12 bump narrower than a sample: the time map t'(t) is not resolved by the grid
        ([(0.5, 1e12, 1e-4)], "critical_points: the time map is not resolved by the grid"),
    ],
)
@pytest.mark.parametrize("basis", ["acceleration", "torque"])
def test_degenerate_critical_points_are_blamed_not_the_times(points, match, basis):
    with pytest.raises(SchedulingError, match=match) as err:
        schedule(adept_cycle(), critical_points=points, basis=basis)
    assert err.value.field == "critical_points"
    assert err.value.index is not None


def test_rms_is_over_each_grid_and_per_cycle_time():
    """RMS per motor against scipy's Simpson rule, on a re-timed (T = 0.5 s) cycle."""
    from scipy.integrate import simpson

    tr = adept_cycle()
    T = 0.5
    r = schedule(tr, critical_points=TABLE1_POINTS, basis="torque", cycle_time=T)
    t0 = tr.times * T
    for key, before, after in (
        ("acceleration", r.original.psi_ddot, r.scheduled.psi_ddot),
        ("torque", r.torque_original, r.torque_scheduled),
    ):
        ref0 = np.sqrt(simpson(before**2, x=t0, axis=0) / T)
        ref1 = np.sqrt(simpson(after**2, x=r.times, axis=0) / T)
        np.testing.assert_allclose(r.rms[key].original, ref0, rtol=1e-4)
        np.testing.assert_allclose(r.rms[key].scheduled, ref1, rtol=1e-4)
        assert np.abs(ref1 / ref0 - 1).max() > 1e-3  # the scheduled grid really is another one


@pytest.mark.parametrize("T", [7.8e307, 1e-300])
def test_time_scales_beyond_float64_blame_the_cycle_time_not_the_points(T):
    """At these steps the grid derivatives (1/step^4) overflow: the cycle time is at fault."""
    with pytest.raises(SchedulingError, match="cycle_time: ") as err:
        schedule(adept_cycle(samples=21), basis="acceleration", cycle_time=T)
    assert err.value.field == "cycle_time"
