"""pmc_core.control: normalised states, LQR, observer, PID and the closed loop (issue 6).

Independent references: the C-drive coordinates of :func:`joint_coordinates` (eq. 6), the
Riccati equation itself and scipy's 8-state CARE (eq. 16), a continuous-time ``solve_ivp``
integration of the linear model (observer), and the motion's own amplitude (tracking).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp

from pmc_core import ParameterError, adept_cycle, drive_matrix, joint_coordinates
from pmc_core.control import (
    condition_number,
    default_observer_poles,
    design_lqr,
    design_observer,
    normalized_states,
    position_matrix,
    simulate_adept,
    simulate_closed_loop,
    velocity_matrix,
    weighted_frobenius_norm,
)
from pmc_core.control.closed_loop import adept_design_pose
from pmc_core.io.json import simulation_summary
from pmc_core.kinematics import inverse_kinematics

POSE = adept_design_pose()


@pytest.fixture(scope="module")
def runs_4hz():
    return {
        name: simulate_adept(4.0, ctrl, velocity_scheduling=vs)
        for name, ctrl, vs in (
            ("pid", "pid", False),
            ("lqr", "lqr", False),
            ("lqr_vs", "lqr", True),
        )
    }


# ------------------------------------------------------------------ normalised states


@pytest.mark.parametrize("f", [0.5, 1.0, 4.0])
def test_jp_condition_number_is_one(f):
    Jp = position_matrix(f)
    assert condition_number(Jp) == pytest.approx(1.0, abs=1e-12)
    assert condition_number(velocity_matrix()) == pytest.approx(1.0, abs=1e-12)
    # the drive Jacobian J_C is not isotropic (2 pi / p = 157 vs G = 30)
    assert condition_number(drive_matrix()) > 2.0


def test_weighted_frobenius_norm_definition():
    a = np.arange(9.0).reshape(3, 3)
    assert weighted_frobenius_norm(a) == pytest.approx(np.sqrt(np.sum(a**2) / 3))
    assert weighted_frobenius_norm(np.eye(4)) == pytest.approx(1.0)


def test_sigma_is_eq6_of_the_drive_coordinates():
    tr = adept_cycle(2.0, 101)
    f = 2.0
    x = tr.poses
    psi = inverse_kinematics(x)
    d = joint_coordinates(x)
    sigma = normalized_states(psi, tr.joints.psi_dot, f)
    from pmc_core import DEFAULT_PARAMETERS as P

    expect = np.column_stack(
        (
            2 * np.pi * f * d[:, 0],
            P.G * P.p * f * d[:, 1],
            2 * np.pi * f * d[:, 2],
            P.G * P.p * f * d[:, 3],
        )
    )
    np.testing.assert_allclose(sigma[:, :4], expect, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(velocity_matrix() * 2 * np.pi * f, position_matrix(f), rtol=1e-15)


# ------------------------------------------------------------------ LQR


@pytest.mark.parametrize("f", [1.0, 4.0])
def test_care_residual_and_hurwitz(f):
    d = design_lqr(f, pose=POSE)
    assert d.residual <= 1e-9
    # the residual recomputed here, and relative to P's own scale
    P, A, B, Q, R = d.P, d.A, d.B, d.Q, d.R
    res = A.T @ P + P @ A - P @ B @ np.linalg.solve(R, B.T @ P) + Q
    assert np.linalg.norm(res) <= 1e-9 * np.linalg.norm(Q)
    assert np.all(np.linalg.eigvals(A - B @ d.K).real < 0)
    np.testing.assert_allclose(P, P.T, atol=1e-9 * np.abs(P).max())
    assert np.linalg.eigvalsh(P).min() > 0


def test_per_drive_lqr_equals_full_care_with_cross_term():
    rng = np.random.default_rng(3)
    N = np.zeros((8, 4))
    for ix in ((0, 1), (2, 3)):
        s = [ix[0], ix[1], 4 + ix[0], 4 + ix[1]]
        N[np.ix_(s, list(ix))] = rng.normal(0, 2.0, (4, 2))
    d = design_lqr(3.0, pose=POSE, N=N)
    assert d.residual <= 1e-9
    P8 = scipy.linalg.solve_continuous_are(d.A, d.B, d.Q, d.R, s=N)
    K8 = np.linalg.solve(d.R, d.B.T @ P8 + N.T)
    np.testing.assert_allclose(d.K, K8, rtol=1e-7, atol=1e-7 * np.abs(K8).max())
    assert np.all(d.closed_loop_poles.real < 0)


def test_weights_that_couple_the_drives_are_rejected():
    Q = np.diag([1e6] * 4 + [1e2] * 4)
    Q[0, 2] = Q[2, 0] = 1.0
    with pytest.raises(ParameterError, match="coupling"):
        design_lqr(1.0, pose=POSE, Q=Q)
    with pytest.raises(ParameterError, match="R"):
        design_lqr(1.0, pose=POSE, R=-np.eye(4))


def test_model_is_the_drive_blocks_of_the_inertia():
    from pmc_core.dynamics import mass_matrix

    d = design_lqr(1.0, pose=POSE)
    I = mass_matrix(POSE[None])[0]
    np.testing.assert_allclose(d.M_star[0], I[:2, :2])
    np.testing.assert_allclose(d.M_star[1], I[2:, 2:])


# ------------------------------------------------------------------ observer


def test_observer_converges_on_the_linear_model():
    """Plant = eq. 12 exactly, integrated by solve_ivp; the observer starts 0.1 m/s off."""
    d = design_lqr(2.0, pose=POSE)
    poles = default_observer_poles(d)
    obs = design_observer(d.A, d.B, poles)
    np.testing.assert_allclose(np.sort(obs.poles.real), np.sort(poles.real), rtol=1e-8)

    def tau(t):
        return 0.01 * np.array([np.sin(20 * t), np.cos(13 * t), np.sin(7 * t), 1.0])

    def rhs(t, y):
        s, kap = y[:8], y[8:]
        u = tau(t)
        return np.concatenate((d.A @ s + d.B @ u, obs.derivative(kap, s[:4], u)))

    s0 = np.zeros(8)
    kap0 = obs.kappa(s0[:4], s0[4:] + 0.1)
    sol = solve_ivp(
        rhs, (0, 0.05), np.concatenate((s0, kap0)), rtol=1e-10, atol=1e-12, dense_output=True
    )
    for t in (0.0, 0.01, 0.02, 0.05):
        y = sol.sol(t)
        est = obs.estimate(y[8:], y[:4])
        err = np.abs(est[4:] - y[4:8]).max()
        bound = 0.1 * 3.0 * np.exp(poles.real.max() * t)  # error ~ exp(U t), small transient
        assert err <= bound + 1e-9
    assert err < 1e-6


def test_discrete_observer_is_exact_for_linear_inputs():
    d = design_lqr(1.0, pose=POSE)
    obs = design_observer(d.A, d.B, default_observer_poles(d))
    dt = 5e-4
    dob = obs.discretize(dt)
    sp0, sp_rate, u = np.array([1.0, -2, 0.5, 3]), np.array([0.2, 0.1, -0.3, 0.4]), np.ones(4)
    kap = np.array([0.1, 0.2, -0.1, 0.0])
    sol = solve_ivp(
        lambda t, k: obs.derivative(k, sp0 + sp_rate * t, u), (0, dt), kap, rtol=1e-12, atol=1e-14
    )
    k1 = dob.Ad @ kap + dob.G0 @ sp0 + dob.G1 @ (sp_rate * dt) + dob.Gt @ u
    np.testing.assert_allclose(k1, sol.y[:, -1], rtol=1e-8, atol=1e-10)


def test_observer_error_converges_in_the_closed_loop():
    r = simulate_adept(4.0, "lqr", observer_initial_error=[0.05, -0.05, 0.05, 0.05])
    e = np.abs(r.observer_error).max(axis=1)
    assert e[0] == pytest.approx(0.05, rel=1e-6)
    assert e[r.time > 0.02].max() < 0.05 * e[0]
    assert r.status == "ok"


# ------------------------------------------------------------------ closed loop


def test_lqr_tracks_within_1e3_of_the_amplitude_at_1hz():
    r = simulate_adept(1.0, "lqr")
    assert r.status == "ok"
    x = r.desired_poses
    pos_amp = 1000.0 * np.linalg.norm(x[:, :3] - x[0, :3], axis=1).max()  # mm
    rot_amp = 1000.0 * np.abs(x[:, 3] - x[0, 3]).max()  # mrad
    assert r.max_position_error_mm <= 1e-3 * pos_amp
    assert r.max_orientation_error_mrad <= 1e-3 * rot_amp
    assert r.time[-1] == pytest.approx(1.0)
    assert r.torques.shape == (2001, 4)


def test_sampled_feedforward_is_second_order_in_the_step():
    """With a perfect model the only tracking error is the sampling of tau_d under the hold.

    A held feed-forward matching the continuous torque to O(dt^2) (the interval's midpoint)
    makes the error shrink 4x when dt halves; sampling it at t_k (half a sample late) is
    first order (2x) and ~100x larger at 2 kHz.
    """
    coarse = simulate_adept(4.0, "lqr", control_rate=1000.0)
    fine = simulate_adept(4.0, "lqr", control_rate=2000.0)
    assert coarse.max_position_error_mm / fine.max_position_error_mm > 3.5
    assert coarse.max_orientation_error_mrad / fine.max_orientation_error_mrad > 3.5
    x = fine.desired_poses
    pos_amp = 1000.0 * np.linalg.norm(x[:, :3] - x[0, :3], axis=1).max()  # mm
    assert fine.max_position_error_mm <= 1e-6 * pos_amp


def test_lqr_beats_pid_at_4hz(runs_4hz):
    pid, lqr = runs_4hz["pid"], runs_4hz["lqr"]
    assert pid.tau_max == lqr.tau_max
    assert lqr.max_position_error_mm < pid.max_position_error_mm
    assert lqr.max_orientation_error_mrad < pid.max_orientation_error_mrad
    assert np.abs(lqr.normalized_error[:, :4]).max() < np.abs(pid.normalized_error[:, :4]).max()


def test_scheduling_lowers_the_lqr_max_torque(runs_4hz):
    assert runs_4hz["lqr_vs"].max_torque.max() <= runs_4hz["lqr"].max_torque.max()
    assert runs_4hz["lqr_vs"].status == "ok"


def test_result_is_frozen_and_consistent(runs_4hz):
    r = runs_4hz["lqr"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.status = "x"  # type: ignore[misc]
    np.testing.assert_allclose(r.max_torque, np.abs(r.torques).max(axis=0))
    np.testing.assert_allclose(r.actual_psi, inverse_kinematics(r.actual_poses), atol=1e-9)
    assert r.observer_error is not None
    assert runs_4hz["pid"].observer_error is None
    s = simulation_summary(r)
    assert s["max_position_error_mm"] == r.max_position_error_mm
    assert len(s["max_torque"]) == 4


def test_saturation_is_respected():
    r = simulate_adept(4.0, "pid", tau_max=3.0)
    assert np.abs(r.torques).max() <= 3.0 + 1e-12
    assert r.max_torque_demand.max() > 3.0
    assert r.saturation_fraction > 0


def test_noise_is_seeded_and_quantisation_applies():
    kw = dict(noise_std=2e-4, encoder_counts=4096, seed=7, control_rate=1000.0)
    a = simulate_adept(4.0, "lqr", **kw)
    b = simulate_adept(4.0, "lqr", **kw)
    c = simulate_adept(4.0, "lqr", **{**kw, "seed": 8})
    np.testing.assert_array_equal(a.torques, b.torques)
    assert not np.array_equal(a.torques, c.torques)
    assert a.status == "ok" and a.max_position_error_mm < 1.0


def test_unknown_payload_degrades_but_stays_stable():
    base = simulate_adept(4.0, "lqr", control_rate=1000.0)
    mis = simulate_adept(4.0, "lqr", control_rate=1000.0, unknown_payload=1.0)
    assert mis.status == "ok"
    assert mis.max_position_error_mm > base.max_position_error_mm
    assert mis.max_position_error_mm < 1.0


def test_bad_options_raise_with_the_field():
    tr = adept_cycle(4.0, 101)
    with pytest.raises(ParameterError, match="controller"):
        simulate_closed_loop(tr, controller="mpc")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="control_rate"):
        simulate_closed_loop(tr, controller="pid", control_rate=-1.0)
    with pytest.raises(ParameterError, match="encoder_counts"):
        simulate_closed_loop(tr, controller="pid", encoder_counts=0)


def test_state_space_is_eq10_in_normalised_coordinates():
    """A, B against eq. 10 built here from the 11-body inertia and b_motor (similarity)."""
    from pmc_core.control.lqr import state_space
    from pmc_core.dynamics import mass_matrix
    from pmc_core.params import DEFAULT_PARAMETERS as P

    f = 2.0
    I = np.asarray(mass_matrix(POSE[None, :])).reshape(4, 4)
    M = scipy.linalg.block_diag(I[:2, :2], I[2:, 2:])
    A, B = state_space(np.stack([I[:2, :2], I[2:, 2:]]), f)
    Jp, Jv = position_matrix(f), velocity_matrix()
    Minv = np.linalg.inv(M)
    np.testing.assert_allclose(A[:4, :4], 0.0, atol=1e-12)
    np.testing.assert_allclose(A[:4, 4:], Jp @ np.linalg.inv(Jv), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(
        A[4:, 4:], -P.b_motor * Jv @ Minv @ np.linalg.inv(Jv), rtol=1e-10, atol=1e-12
    )
    np.testing.assert_allclose(B[:4], 0.0, atol=1e-12)
    np.testing.assert_allclose(B[4:], Jv @ Minv, rtol=1e-12)


def test_pid_gains_place_a_triple_pole_at_the_bandwidth():
    """Roots of m s^3 + kd s^2 + kp s + ki, the rigid-inertia loop of each motor."""
    from pmc_core.control.pid import tune_pid

    g = tune_pid(POSE, bandwidth_hz=25.0)
    w = 2 * np.pi * 25.0
    for m, kd, kp, ki in zip(g.inertia, g.kd, g.kp, g.ki, strict=True):
        roots = np.roots([m, kd, kp, ki])
        np.testing.assert_allclose(roots, -w, rtol=1e-4)


def test_an_integral_float_plant_substeps_is_that_many_steps():
    """``plant_substeps=2.0`` passed the check, then ``range(2.0)`` raised TypeError."""
    kw = {"samples": 101, "control_rate": 1000.0}
    a = simulate_adept(4.0, "pid", plant_substeps=2.0, **kw)
    b = simulate_adept(4.0, "pid", plant_substeps=2, **kw)
    np.testing.assert_array_equal(a.actual_poses, b.actual_poses)
    with pytest.raises(ParameterError, match="plant_substeps"):
        simulate_adept(4.0, "pid", plant_substeps=2.5, **kw)
