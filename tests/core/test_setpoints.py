"""Fixed-period setpoints (resample), motor-axis input (from_motors) and per-axis limits,
against independent truths: the analytic Adept cycle and its derivatives, scipy's own
Hermite construction, the dense schedule at coinciding ticks, finite differences."""

import dataclasses

import numpy as np
import pytest
from _adept_truth import adept_truth
from scipy.interpolate import BPoly

from pmc_core import (
    ParameterError,
    PoseTrajectory,
    UnreachablePoseError,
    adept_cycle,
    check_axis_limits,
    inverse_kinematics,
    motor_torques,
    resample,
    schedule,
)
from pmc_core.scheduling.setpoints import INTERPOLATION, pose_curve

#: The bounds of the issue: |psi| absolute (rad), the rest relative to the truth's peak.
BOUNDS = {"psi": 1e-7, "psi_dot": 1e-6, "psi_ddot": 1e-4, "torque": 1e-4}


def accuracy_table(samples=777, period=0.8e-3):
    """Measured error of resample against the analytic 4-5-6-7 law, per quantity."""
    r = schedule(adept_cycle(samples=samples), critical_points=[], basis="torque")
    sp = resample(r, period=period)
    truth = dict(zip(("psi", "psi_dot", "psi_ddot", "torque"), adept_truth(sp.times), strict=True))
    out = {}
    for name, ref in truth.items():
        err = float(np.abs(getattr(sp, name) - ref).max())
        out[name] = err if name == "psi" else err / float(np.abs(ref).max())
    return sp, out


def test_setpoints_meet_the_accuracy_bounds_against_the_analytic_cycle():
    sp, err = accuracy_table()
    assert len(sp) == 1251 and sp.period == 0.8e-3  # ticks fall between the 777 samples
    np.testing.assert_allclose(np.diff(sp.times), 0.8e-3, rtol=1e-9)
    assert (sp.times[0], sp.times[-1]) == (0.0, 1.0)
    for name, bound in BOUNDS.items():
        assert err[name] <= bound, (name, err[name], bound)


def test_setpoints_equal_the_dense_answer_where_ticks_are_samples():
    tr = adept_cycle(samples=1001)
    r = schedule(tr, critical_points="auto", basis="torque")
    sp = resample(r, samples=1001)
    # the ends are samples of every schedule; equal within the rounding of the original grid,
    # which resample rebuilds from the schedule's times and factors (1e-9 of each peak)
    S = r.scheduled
    for j in (0, -1):
        for got, want in (
            (sp.psi, S.psi),
            (sp.psi_dot, S.psi_dot),
            (sp.psi_ddot, S.psi_ddot),
            (sp.torque, r.torque_scheduled),
        ):
            atol = 1e-9 * np.abs(want).max()
            np.testing.assert_allclose(got[j], want[j], rtol=0, atol=atol)
    # the interpolant passes through every scheduled sample with its rates
    from pmc_core import joint_derivatives

    c = sp.curve
    psi, pd, pdd, _ = joint_derivatives(c(r.times), c(r.times, 1), c(r.times, 2), None)
    np.testing.assert_allclose(psi, S.psi, rtol=0, atol=1e-10)
    np.testing.assert_allclose(pd, S.psi_dot, rtol=0, atol=1e-9 * np.abs(S.psi_dot).max())
    np.testing.assert_allclose(pdd, S.psi_ddot, rtol=0, atol=1e-9 * np.abs(S.psi_ddot).max())
    # on a uniform trajectory every tick of a 2x finer period is a sample or a midpoint
    sp2 = resample(tr, samples=2001)
    np.testing.assert_allclose(sp2.psi[::2], tr.joints.psi, rtol=0, atol=1e-10)
    np.testing.assert_allclose(sp2.psi_dot[::2], tr.joints.psi_dot, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(sp2.psi_ddot[::2], tr.joints.psi_ddot, rtol=1e-10, atol=1e-8)
    np.testing.assert_allclose(sp2.torque[::2], motor_torques(tr), rtol=1e-10, atol=1e-12)


def test_the_quintic_is_scipys_hermite_and_c2():
    tr = adept_cycle(samples=41)
    t, x, v, a = tr.times, tr.poses, tr.velocities, tr.accelerations
    curve = pose_curve(t, x, v, a)
    ref = BPoly.from_derivatives(t, np.stack([x, v, a], axis=1))
    tt = np.linspace(0, 1, 997)
    for nu in range(4):
        scale = np.abs(ref(tt, nu)).max()
        np.testing.assert_allclose(curve(tt, nu), ref(tt, nu), rtol=0, atol=1e-10 * scale)
    eps = 1e-9
    for nu in range(3):  # continuous value, slope and curvature at every knot
        left, right = curve(t[1:-1] - eps, nu), curve(t[1:-1] + eps, nu)
        scale = np.abs(curve(tt, nu + 1)).max()
        assert np.abs(left - right).max() <= 3 * eps * scale
    assert "quintic Hermite" in INTERPOLATION and "exact IK" in INTERPOLATION


def test_jerk_is_the_derivative_of_the_acceleration():
    sp = resample(adept_cycle(samples=201), samples=20001)
    p = sp.period
    fd = (sp.psi_ddot[2:] - sp.psi_ddot[:-2]) / (2 * p)
    peak = np.abs(sp.psi_dddot).max()
    # the quintic's third derivative is piecewise smooth: central differences agree except
    # at the few ticks next to a knot, where it may jump
    err = np.abs(fd - sp.psi_dddot[1:-1]).max(axis=1)
    assert np.quantile(err, 0.9) <= 1e-4 * peak


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (
            {"period": 0.0007},
            r"period: 0.0007 s does not divide .* are 0.000699790063 s and 0.000700280112 s",
        ),
        ({"period": -0.001}, r"period: must be finite and > 0"),
        ({"period": float("inf")}, r"period: must be finite and > 0"),
        ({"period": 2.0}, r"nearest periods that do are 0.5 s and 1 s"),
        ({"samples": 1}, r"samples: must be an integer >= 2"),
        ({"samples": 2.5}, r"samples: must be an integer >= 2"),
        ({}, r"exactly one"),
        ({"period": 0.001, "samples": 11}, r"exactly one"),
    ],
)
def test_bad_periods_and_samples_are_named(kwargs, match):
    tr = adept_cycle(samples=101)
    with pytest.raises(ParameterError, match=match) as err:
        resample(tr, **kwargs)
    assert err.value.field == ("samples" if "samples" in match else "period")


def test_nearest_dividing_periods_divide():
    tr = adept_cycle(samples=101)
    with pytest.raises(ParameterError) as err:
        resample(tr, period=0.0007)
    a, b = (float(s) for s in err.value.message.split("are ")[1].rstrip(" s").split(" s and "))
    for p in (a, b):
        assert len(resample(tr, period=p)) in (1429, 1430, 1431)
    assert len(resample(tr, period=0.001 * (1 + 1e-10))) == 1001  # within 1e-9


def test_wrench_constant_per_sample_and_payload_reach_the_torques():
    tr = adept_cycle(samples=101)
    w = np.array([0.0, 0.0, 0.1, 0.0, 0.0, -5.0])
    const = resample(tr, samples=301, wrench=w)
    rows = resample(tr, samples=301, wrench=np.tile(w, (101, 1)))
    np.testing.assert_allclose(rows.torque, const.torque, rtol=1e-13, atol=1e-13)
    ramp = np.outer(np.linspace(0, 1, 101), w)
    sp = resample(tr, samples=201, wrench=ramp)  # every other tick is a sample
    np.testing.assert_allclose(sp.torque[::2], motor_torques(tr, wrench=ramp), atol=1e-12)
    heavy = resample(tr, samples=301, params=dataclasses.replace(tr.params, payload=1.0))
    assert not np.allclose(heavy.torque, const.torque)
    with pytest.raises(Exception, match="wrench"):
        resample(tr, samples=301, wrench=np.zeros((7, 6)))


def test_from_motors_is_fk_and_schedules_like_poses():
    tr = adept_cycle(samples=1001)
    psi = inverse_kinematics(tr.poses)
    back = PoseTrajectory.from_motors(tr.times, psi)
    np.testing.assert_allclose(back.poses, tr.poses, rtol=0, atol=1e-12)
    a = schedule(tr, critical_points="auto")
    b = schedule(back, critical_points="auto")
    np.testing.assert_allclose(np.array(b.critical_points), np.array(a.critical_points), atol=1e-9)
    np.testing.assert_allclose(b.times, a.times, rtol=0, atol=1e-9)
    for name in ("psi", "psi_dot", "psi_ddot"):
        x, y = getattr(a.scheduled, name), getattr(b.scheduled, name)
        np.testing.assert_allclose(y, x, rtol=0, atol=1e-9 * max(1.0, np.abs(x).max()))
    np.testing.assert_allclose(b.torque_scheduled, a.torque_scheduled, rtol=0, atol=1e-9)


def test_from_motors_names_field_index_and_limb():
    tr = adept_cycle(samples=11)
    psi = inverse_kinematics(tr.poses)
    psi[4, :2] += [200.0, -200.0]  # u1 = xc 1.27 m further, theta1 kept: forearm 2 fails
    with pytest.raises(UnreachablePoseError, match=r"motors\[4\], limb 2") as err:
        PoseTrajectory.from_motors(tr.times, psi, field="motors")
    assert (err.value.field, err.value.index, err.value.limb) == ("motors", 4, 2)
    psi = inverse_kinematics(tr.poses)
    psi[6] = np.nan
    with pytest.raises(UnreachablePoseError, match=r"psi\[6\]: not_finite"):
        PoseTrajectory.from_motors(tr.times, psi)
    # a horizontal forearm: the nut of x = [0.3, 0.2, 0.14, 0] (-D_h1 / l = 0.06), as motors
    psi = inverse_kinematics(tr.poses)
    psi[3] = inverse_kinematics([0.3, 0.2, 0.14, 0.0], check=False)
    with pytest.raises(UnreachablePoseError) as err:
        PoseTrajectory.from_motors(tr.times, psi)
    assert (err.value.index, err.value.limb, err.value.reason) == (3, 1, "forearm_horizontal")


def test_a_limit_just_under_a_peak_is_reported_at_its_first_time_and_motor():
    r = schedule(adept_cycle(samples=501), critical_points="auto")
    sp = resample(r, period=0.002)
    base = check_axis_limits(sp)
    assert base.ok and base.velocity.limit.tolist() == [r.trajectory.params.omega_max] * 4
    assert base.acceleration.limit is None and base.jerk.limit is None
    for quantity, values in (
        ("velocity", sp.psi_dot),
        ("acceleration", sp.psi_ddot),
        ("jerk", sp.psi_dddot),
        ("torque", sp.torque),
    ):
        mag = np.abs(values)
        m = int(np.argmax(mag.max(axis=0)))  # the motor of the largest peak
        limit = [1e9] * 4
        limit[m] = mag[:, m].max() * (1 - 1e-6)
        check = getattr(check_axis_limits(sp, **{quantity: limit}), quantity)
        k = int(np.argmax(mag[:, m] > limit[m]))
        assert not check.ok
        assert check.first_exceedance.motor == ("1L", "1R", "2L", "2R")[m]
        assert check.first_exceedance.time == sp.times[k]
        np.testing.assert_array_equal(check.peak, mag.max(axis=0))
        # one number for all motors: the first tick where any motor exceeds it
        scalar = getattr(check_axis_limits(sp, **{quantity: float(mag.max() * 0.5)}), quantity)
        k = int(np.argmax((mag > mag.max() * 0.5).any(axis=1)))
        assert scalar.first_exceedance.time == sp.times[k]


def test_axis_limits_on_schedule_samples_and_bad_limits():
    r = schedule(adept_cycle(samples=501), critical_points="auto", basis="acceleration")
    check = check_axis_limits(r, jerk=1.0)
    jerk = np.abs(r.scheduled.psi_dddot)
    np.testing.assert_array_equal(check.jerk.peak, jerk.max(axis=0))
    k = int(np.argmax((jerk > 1.0).any(axis=1)))
    assert not check.jerk.ok and check.jerk.first_exceedance.time == r.times[k]
    orig = check_axis_limits(r, which="original")
    np.testing.assert_array_equal(orig.velocity.peak, np.abs(r.original.psi_dot).max(axis=0))
    rt = schedule(adept_cycle(samples=501), critical_points="auto", basis="torque")
    np.testing.assert_allclose(  # recomputed torques (as on the acceleration basis)
        check_axis_limits(rt, wrench=np.zeros(6)).torque.peak,
        np.abs(rt.torque_scheduled).max(axis=0),
        rtol=1e-12,
    )
    assert check.torque.peak.shape == (4,) and np.isfinite(check.torque.peak).all()
    for bad in (0.0, -1.0, [1.0, 2.0], float("nan"), True, "fast"):
        with pytest.raises(ParameterError, match="acceleration") as err:
            check_axis_limits(r, acceleration=bad)
        assert err.value.field == "acceleration"
