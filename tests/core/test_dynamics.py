"""Tests of the 11-body dynamics (paper eq. 4-5, PMC_MODEL.md section 3).

Each model quantity is checked against something independent of the fast path:
a Lagrangian model in pose coordinates built here with casadi from the IK formulas, the
NOC sums over explicit twist-shaping matrices, the power balance, the statics of a payload,
scipy's integrator and finite differences.
"""

import casadi as ca
import numpy as np
import pytest
from _workspace import workspace_poses
from hypothesis import given, settings
from hypothesis import strategies as st

from pmc_core import (
    DimensionError,
    PMCParameters,
    PoseTrajectory,
    UnreachablePoseError,
    adept_cycle,
    bias_forces,
    energy,
    forward_dynamics,
    inverse_dynamics,
    jacobian,
    joint_derivatives,
    mass_matrix,
    motor_torques,
    path_coefficients,
    pose_accelerations,
    rk4_step,
    schedule,
    simulate,
    twist_shaping,
    twist_shaping_rate,
)
from pmc_core.dynamics import COULOMB_SPEED, inertia_dyads
from pmc_core.trajectory import adept_pose

DEFAULT = PMCParameters()
# another robot: other geometry and inertia, a payload (used with a wrench)
OTHER = PMCParameters(
    p=0.05,
    q=0.03,
    G=24.0,
    r=0.32,
    l=0.47,
    J_screw=3.0e-4,
    m_arm=1.2,
    c_arm=0.12,
    I_arm=0.012,
    m_forearm=0.6,
    m_nut=0.25,
    m_pm=1.8,
    I_pm=3.0e-3,
    payload=0.7,
    b_motor=3.0e-4,
)
WRENCH = np.array([0.3, -0.2, 0.15, 2.0, -1.5, -4.0])


def random_states(n, seed, params=None):
    rng = np.random.default_rng(seed + 1)
    x = workspace_poses(n, seed, params)
    scale = np.array([0.5, 0.5, 0.5, 5.0])
    return x, rng.normal(size=(n, 4)) * scale, rng.normal(size=(n, 4)) * 5 * scale


def rel(a, b):
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


# --------------------------------------------------------------------------- independent model


def lagrange_model(P):
    """Lagrange's equations in pose coordinates, written from the IK formulas with casadi SX.

    Positions and angles of all 11 bodies from ``x``; ``T`` and ``V``; ``M_x = d2T/dxd2``;
    ``F = M_x xdd + (dp/dx) xd - dT/dx + dV/dx - Q_friction - Q_wrench``; ``tau = J^-T F``.
    """
    x, xd, xdd, wr = ca.SX.sym("x", 4), ca.SX.sym("xd", 4), ca.SX.sym("xdd", 4), ca.SX.sym("w", 6)
    xc, yc, zc, phi = x[0], x[1], x[2], x[3]
    k = P.q / (2 * np.pi)
    h1, h2 = zc - k * phi, zc + k * phi

    def elbow(w, h):
        kk = ca.sqrt(w**2 + h**2)
        return ca.atan(h / w) + ca.acos((P.r**2 - P.l**2 + kk**2) / (2 * P.r * kk))

    g1, g2 = elbow(yc, h1), elbow(xc, h2)
    E1 = ca.vertcat(xc, P.r * ca.cos(g1), P.r * ca.sin(g1))
    E2 = ca.vertcat(P.r * ca.cos(g2), yc, P.r * ca.sin(g2))
    N1, N2, C = ca.vertcat(xc, yc, h1), ca.vertcat(xc, yc, h2), ca.vertcat(xc, yc, zc)
    A1 = ca.vertcat(xc, P.c_arm * ca.cos(g1), P.c_arm * ca.sin(g1))
    A2 = ca.vertcat(P.c_arm * ca.cos(g2), yc, P.c_arm * ca.sin(g2))
    rho1 = ca.atan2(N1[2] - E1[2], N1[1] - E1[1])
    rho2 = ca.atan2(N2[2] - E2[2], N2[0] - E2[0])
    a, b = 2 * np.pi / P.p, P.G
    JC = np.array([[a, b, 0, 0], [-a, b, 0, 0], [0, 0, a, b], [0, 0, -a, b]])
    psi = ca.mtimes(JC, ca.vertcat(xc, g1, yc, 2 * np.pi - g2))

    def rate(q):
        return ca.mtimes(ca.jacobian(q, x), xd)

    mp = P.m_pm + P.payload
    points = [
        (P.m_arm, A1),
        (P.m_arm, A2),
        (P.m_forearm, (E1 + N1) / 2),
        (P.m_forearm, (E2 + N2) / 2),
        (P.m_nut, N1),
        (P.m_nut, N2),
        (mp, C),
    ]
    angles = [
        (P.I_arm, g1),
        (P.I_arm, g2),
        (P.m_forearm * P.l**2 / 12, rho1),
        (P.m_forearm * P.l**2 / 12, rho2),
        (P.I_pm, phi),
    ]
    angles += [(P.J_screw, psi[j]) for j in range(4)]
    T, V = 0, 0
    for m, p in points:
        v = rate(p)
        T += 0.5 * m * ca.dot(v, v)
        V += m * P.g * p[2]
    for inertia, ang in angles:
        T += 0.5 * inertia * rate(ang) ** 2
    p_x = ca.gradient(T, xd)
    F = (
        ca.mtimes(ca.hessian(T, xd)[0], xdd)
        + ca.mtimes(ca.jacobian(p_x, x), xd)
        - ca.gradient(T, x)
        + ca.gradient(V, x)
    )
    J = ca.jacobian(psi, x)
    Q_fric = -ca.mtimes(J.T, P.b_motor * ca.mtimes(J, xd))
    Q_wr = ca.mtimes(ca.jacobian(C, x).T, wr[3:]) + ca.mtimes(ca.jacobian(phi, x).T, wr[2])
    tau = ca.solve(J.T, F - Q_fric - Q_wr)
    Mpsi = ca.solve(J.T, ca.solve(J.T, ca.hessian(T, xd)[0]).T)  # J^-T M_x J^-1
    tau_f = ca.Function("tau", [x, xd, xdd, wr], [tau])
    m_f = ca.Function("M", [x], [Mpsi])
    e_f = ca.Function("E", [x, xd], [T, V])
    return tau_f, m_f, e_f


@pytest.fixture(scope="module")
def lagrange_default():
    return lagrange_model(DEFAULT)


@pytest.fixture(scope="module")
def lagrange_other():
    return lagrange_model(OTHER)


@pytest.mark.parametrize("which", ["default", "other"])
def test_agrees_with_independent_lagrange_model(which, lagrange_default, lagrange_other):
    P, wrench = (DEFAULT, np.zeros(6)) if which == "default" else (OTHER, WRENCH)
    tau_f, m_f, e_f = lagrange_default if which == "default" else lagrange_other
    x, xd, xdd = random_states(25, seed=3, params=P)
    tau = inverse_dynamics(x, xd, xdd, P, wrench)
    M = mass_matrix(x, P)
    K, V = energy(x, xd, P)
    for i in range(len(x)):
        ref = np.array(tau_f(x[i], xd[i], xdd[i], wrench)).ravel()
        assert rel(tau[i], ref) < 1e-8, (i, tau[i], ref)
        assert rel(M[i], np.array(m_f(x[i]))) < 1e-8
        T_ref, V_ref = (float(v) for v in e_f(x[i], xd[i]))
        assert abs(K[i] - T_ref) <= 1e-10 * abs(T_ref) and abs(V[i] - V_ref) <= 1e-10 * abs(V_ref)


def test_the_lagrange_reference_is_sensitive():
    """The comparison above would catch a wrong inertia: a 1 % forearm error shows."""
    tau_f, _, _ = lagrange_model(DEFAULT.replace(m_forearm=0.505))
    x, xd, xdd = random_states(3, seed=4)
    tau = inverse_dynamics(x, xd, xdd)
    ref = np.array([np.array(tau_f(x[i], xd[i], xdd[i], np.zeros(6))).ravel() for i in range(3)])
    assert rel(tau, ref) > 1e-4


# --------------------------------------------------------------------------- NOC, eq. 4b-4c


def cpm(w):
    out = np.zeros(w.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return out


@pytest.mark.parametrize("P,wrench", [(DEFAULT, None), (OTHER, WRENCH)])
def test_noc_sums_over_twist_shaping_matrices_agree_with_fast_path(P, wrench):
    x, xd, xdd = random_states(40, seed=5, params=P)
    _, psi_d, psi_dd, _ = joint_derivatives(x, xd, xdd, params=P)
    T = twist_shaping(x, P)
    Td = twist_shaping_rate(x, xd, P)
    M = inertia_dyads(P)
    assert T.shape == Td.shape == (40, 11, 6, 4)
    t = np.einsum("nbki,ni->nbk", T, psi_d)
    W = np.zeros((40, 11, 6, 6))
    W[:, :, :3, :3] = cpm(t[:, :, :3])
    I = np.einsum("nbki,bkl,nblj->nij", T, M, T)
    C = np.einsum("nbki,bkl,nblj->nij", T, M, Td) + np.einsum("nbki,nbkl,blm,nbmj->nij", T, W, M, T)
    wG = np.zeros((40, 11, 6))
    wG[:, :, 5] = -P.g * M[:, 5, 5]
    wE = np.zeros((40, 11, 6))
    if wrench is not None:
        wE[:, 10] = wrench
    gamma = np.einsum("nbki,nbk->ni", T, wG)
    eta = np.einsum("nbki,nbk->ni", T, wE)
    delta = -P.b_motor * psi_d
    bias = np.einsum("nij,nj->ni", C, psi_d) - gamma - eta - delta
    tau = np.einsum("nij,nj->ni", I, psi_dd) + bias
    assert rel(mass_matrix(x, P), I) < 1e-12
    assert rel(bias_forces(x, xd, P, wrench), bias) < 1e-9
    assert rel(inverse_dynamics(x, xd, xdd, P, wrench), tau) < 1e-9
    # the twists themselves: v of the peppermill is the pose velocity
    np.testing.assert_allclose(t[:, 10, 3:], xd[:, :3], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(t[:, 10, 2], xd[:, 3], rtol=1e-10, atol=1e-12)


def test_twist_shaping_rate_against_finite_difference():
    x, xd, _ = random_states(10, seed=6)
    h = 1e-6
    fd = (twist_shaping(x + h * xd) - twist_shaping(x - h * xd)) / (2 * h)
    Td = twist_shaping_rate(x, xd)
    assert np.abs(fd - Td).max() < 1e-7 * np.abs(Td).max()


# --------------------------------------------------------------------------- properties


def test_mass_matrix_symmetric_positive_definite_over_workspace():
    x = workspace_poses(1000, seed=1)
    M = mass_matrix(x)
    assert M.shape == (1000, 4, 4)
    np.testing.assert_allclose(M, np.swapaxes(M, 1, 2), rtol=0, atol=1e-14 * np.abs(M).max())
    eig = np.linalg.eigvalsh(M)
    assert (eig > 0).all()
    # bounded below by the screws alone (every other body adds a PSD term)
    assert eig.min() >= DEFAULT.J_screw * (1 - 1e-9)


def analytic_motion(t):
    """A smooth pose trajectory in the workspace with analytic derivatives."""
    x0 = np.array([0.22, 0.28, -0.45, 0.2])
    amp = np.array([0.05, 0.04, 0.06, 1.5])
    w = np.array([5.0, 7.0, 6.0, 4.0])
    ph = np.array([0.1, 0.7, 1.3, 2.0])
    arg = np.outer(t, w) + ph
    return x0 + amp * np.sin(arg), amp * w * np.cos(arg), -amp * w**2 * np.sin(arg)


def test_power_balance_along_analytic_trajectory():
    t = np.linspace(0.0, 1.5, 301)
    x, xd, xdd = analytic_motion(t)
    tau = inverse_dynamics(x, xd, xdd)
    _, psi_d, _, _ = joint_derivatives(x, xd, xdd)
    # d/dt (T + V) by an 8th-order central difference of the exact-motion energy
    h = 1e-3
    coef = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])
    dE = np.zeros_like(t)
    for c, k in zip(coef, range(-4, 5), strict=True):
        if c:
            xs, xds, _ = analytic_motion(t + k * h)
            K, V = energy(xs, xds)
            dE += c * (K + V) / h
    power = np.einsum("ni,ni->n", tau, psi_d)
    resid = power - dE - DEFAULT.b_motor * np.einsum("ni,ni->n", psi_d, psi_d)
    assert np.abs(resid).max() <= 1e-6 * np.abs(power).max()


def test_inverse_then_forward_dynamics_reproduces_accelerations():
    x, xd, xdd = random_states(50, seed=7, params=OTHER)
    tau = inverse_dynamics(x, xd, xdd, OTHER, WRENCH, coulomb=0.05)
    back = pose_accelerations(x, xd, tau, OTHER, WRENCH, coulomb=0.05)
    assert rel(back, xdd) < 1e-9
    _, _, psi_dd, _ = joint_derivatives(x, xd, xdd, params=OTHER)
    assert rel(forward_dynamics(x, xd, tau, OTHER, WRENCH, coulomb=0.05), psi_dd) < 1e-9


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.floats(0.0, 2.0))
def test_tau_equals_mass_matrix_times_psi_ddot_plus_bias(seed, payload):
    P = DEFAULT.replace(payload=payload)
    x, xd, xdd = random_states(1, seed, P)
    _, _, psi_dd, _ = joint_derivatives(x, xd, xdd, params=P)
    tau = inverse_dynamics(x, xd, xdd, P)
    rebuilt = np.einsum("nij,nj->ni", mass_matrix(x, P), psi_dd) + bias_forces(x, xd, P)
    assert rel(rebuilt, tau) < 1e-10


def test_static_payload_changes_torques_by_jacobian_transpose():
    x = workspace_poses(50, seed=8)
    z = np.zeros_like(x)
    m = 0.8
    d_tau = inverse_dynamics(x, z, z, DEFAULT.replace(payload=m)) - inverse_dynamics(
        x, z, z, DEFAULT
    )
    J = jacobian(x)
    ref = np.linalg.solve(np.swapaxes(J, 1, 2), np.array([0, 0, m * DEFAULT.g, 0])[None, :, None])
    np.testing.assert_allclose(d_tau, ref[..., 0], rtol=1e-10, atol=1e-13)
    # and a downward force on C is the same thing as that payload
    d_w = inverse_dynamics(x, z, z, wrench=[0, 0, 0, 0, 0, -m * DEFAULT.g]) - inverse_dynamics(
        x, z, z
    )
    np.testing.assert_allclose(d_w, d_tau, rtol=1e-10, atol=1e-13)


def test_friction_terms():
    x, xd, xdd = random_states(20, seed=9)
    _, psi_d, _, _ = joint_derivatives(x, xd, xdd)
    base = inverse_dynamics(x, xd, xdd, friction=False)
    visc = inverse_dynamics(x, xd, xdd)
    np.testing.assert_allclose(visc - base, DEFAULT.b_motor * psi_d, rtol=1e-9, atol=1e-14)
    coul = inverse_dynamics(x, xd, xdd, coulomb=0.02)
    np.testing.assert_allclose(
        coul - visc, 0.02 * np.tanh(psi_d / COULOMB_SPEED), rtol=1e-9, atol=1e-14
    )


def test_path_coefficients_reproduce_inverse_dynamics_without_friction():
    s = np.linspace(0.02, 0.98, 60)
    x = adept_pose(s)
    xs = np.zeros_like(x)
    xss = np.zeros_like(x)
    xs[:, 0], xs[:, 1] = 0.3 / np.sqrt(2), -0.3 / np.sqrt(2)
    xs[:, 2] = -0.025 * 16 * (2 * s - 1) ** 7
    xs[:, 3] = -np.pi
    xss[:, 2] = -0.025 * 16 * 14 * (2 * s - 1) ** 6
    a, b, c = path_coefficients(x, xs, xss, OTHER, WRENCH)
    rng = np.random.default_rng(10)
    sd, sdd = rng.uniform(0.1, 3, 60)[:, None], rng.normal(size=60)[:, None] * 10
    tau = inverse_dynamics(x, xs * sd, xs * sdd + xss * sd**2, OTHER, WRENCH, friction=False)
    assert rel(a * sdd + b * sd**2 + c, tau) < 1e-10


def test_shapes_single_rows_and_errors():
    x, xd, xdd = random_states(3, seed=11)
    tau = inverse_dynamics(x, xd, xdd)
    assert tau.shape == (3, 4)
    np.testing.assert_allclose(inverse_dynamics(x[1], xd[1], xdd[1]), tau[1], rtol=1e-13)
    assert mass_matrix(x[0]).shape == (4, 4)
    # a constant (6,) wrench equals the same wrench per sample
    np.testing.assert_allclose(
        inverse_dynamics(x, xd, xdd, wrench=WRENCH),
        inverse_dynamics(x, xd, xdd, wrench=np.tile(WRENCH, (3, 1))),
    )
    with pytest.raises(DimensionError, match="velocities: expected shape"):
        inverse_dynamics(x, xd[:2], xdd)
    with pytest.raises(DimensionError, match="wrench"):
        inverse_dynamics(x, xd, xdd, wrench=np.zeros(5))
    with pytest.raises(UnreachablePoseError, match=r"poses\[1\]"):
        inverse_dynamics(np.array([x[0], [0.2, 0.3, -2.0, 0.0]]), xd[:2], xdd[:2])


def test_motor_torques_on_a_trajectory():
    tr = adept_cycle(2.0)
    tau = motor_torques(tr)
    np.testing.assert_allclose(
        tau, inverse_dynamics(tr.poses, tr.velocities, tr.accelerations), rtol=1e-14
    )
    # sanity of scale: the 2 Hz cycle stays below the motors' peak torque
    assert 0.5 < np.abs(tau).max() < DEFAULT.tau_max


# --------------------------------------------------------------------------- simulation


def test_free_motion_conserves_energy():
    """Zero torque, no friction: T + V constant over 1 s.

    The free robot falls out of the workspace in about 0.4 s from rest, so it starts in the
    middle of the workspace moving up at 1.4 m/s: it rises and falls back within 1 s.
    """
    P = DEFAULT.replace(b_motor=0.0)
    x0 = np.array([0.25, 0.25, -0.45, 0.0])
    v0 = np.array([0.02, -0.02, 1.4, 0.1])
    res = simulate((0.0, 1.0), x0, v0, lambda t, x, xd: np.zeros(4), P)
    assert res.status == "ok", res.message
    assert res.t[-1] == 1.0
    K, V = energy(res.poses, res.velocities, P, check=False)
    E = K + V
    exchanged = K.max() + np.ptp(V)
    assert np.ptp(V) > 0.1 * K[0]  # it really moved through the gravity field
    assert np.abs(E - E[0]).max() <= 1e-6 * exchanged
    assert np.abs(E - E[0]).max() <= 1e-6 * abs(E[0])


def test_simulation_stops_at_the_workspace_boundary():
    res = simulate(
        (0.0, 2.0), np.array([0.25, 0.25, -0.45, 0.0]), np.zeros(4), lambda t, x, xd: np.zeros(4)
    )
    assert res.status == "left_workspace" and "left the workspace" in res.message
    assert 0.1 < res.t[-1] < 2.0


def test_rk4_step_converges_to_scipy_solution():
    x0 = np.array([0.22, 0.3, -0.45, 0.2])
    v0 = np.array([0.1, -0.05, 0.2, 1.0])
    tau = np.array([0.2, -0.1, 0.15, 0.05])
    Tend = 0.05
    ref = simulate((0.0, Tend), x0, v0, lambda t, x, xd: tau, OTHER, WRENCH, rtol=1e-12, atol=1e-14)
    errs = []
    for n in (5, 10):
        x, v = x0, v0
        for _ in range(n):
            x, v = rk4_step(x, v, tau, Tend / n, OTHER, WRENCH)
        errs.append(np.abs(v - ref.velocities[-1]).max())
    assert errs[1] < 1e-6 * np.abs(ref.velocities[-1]).max()
    assert errs[0] / errs[1] > 10  # 4th order: 16 ideally
    # a batch of states in one vectorised step equals the single steps
    xb, vb = np.array([x0, x0 + 0.01]), np.array([v0, -v0])
    xn, vn = rk4_step(xb, vb, np.array([tau, tau]), 1e-3)
    for i in range(2):
        x1, v1 = rk4_step(xb[i], vb[i], tau, 1e-3)
        np.testing.assert_allclose(xn[i], x1, rtol=1e-14)
        np.testing.assert_allclose(vn[i], v1, rtol=1e-14)


# --------------------------------------------------------------------------- scheduling


def test_torque_scheduling_meets_the_issue_target():
    tr = adept_cycle(1.0)
    res = schedule(tr)  # basis="torque", critical_points="auto" are the defaults
    assert res.basis == "torque"
    assert res.peaks["torque"].reduction >= 0.08
    assert res.cycle_time_error <= 1e-12
    np.testing.assert_allclose(res.torque_original, motor_torques(tr), rtol=1e-14)
    # the scheduled torques are those of the re-timed trajectory (independent derivatives)
    direct = motor_torques(res.trajectory)
    inner = slice(10, -10)  # the grid derivative's one-sided ends differ from the chain rule
    assert rel(direct[inner], res.torque_scheduled[inner]) < 1e-3


def test_limits_report_keeps_and_exceedance_against_independent_peaks():
    """Card section 4: the result says whether each trajectory keeps tau_max and omega_max and
    by how much not; peaks recomputed here from motor_torques and J x_dot."""
    tr = adept_cycle(3.0)
    tau_peak = float(np.abs(motor_torques(tr)).max())
    speed_peak = float(np.abs(np.einsum("nij,nj->ni", jacobian(tr.poses), tr.velocities)).max())
    tight = DEFAULT.replace(tau_max=tau_peak / 2, omega_max=speed_peak / 4)
    res = schedule(PoseTrajectory(tr.times, tr.poses, tight))
    lim = res.limits
    assert (lim.tau_max, lim.omega_max) == (tight.tau_max, tight.omega_max)
    o, s = lim.original, lim.scheduled
    assert o.torque_exceedance == pytest.approx(1.0, rel=1e-9)  # peak = 2 tau_max
    assert o.speed_exceedance == pytest.approx(3.0, rel=1e-6)  # peak = 4 omega_max
    assert not (o.ok or o.torque_ok or o.speed_ok)
    sched_peak = float(np.abs(motor_torques(res.trajectory)[10:-10]).max())
    assert s.torque_exceedance == pytest.approx(sched_peak / tight.tau_max - 1, rel=2e-3)
    assert s.torque_exceedance < o.torque_exceedance  # scheduling lowered the peak
    loose = schedule(PoseTrajectory(tr.times, tr.poses, DEFAULT.replace(tau_max=2 * tau_peak)))
    for entry in (loose.limits.original, loose.limits.scheduled):
        assert entry.ok and entry.torque_ok and entry.speed_ok
        assert entry.torque_exceedance == entry.speed_exceedance == 0.0


def test_simulation_stops_where_the_pose_leaves_the_quadrant():
    """Inverse-dynamics torques for x_ddot = 0 give a straight line at 1 m/s towards yc = 0:
    the quadrant event (yc > 0) must end the run at t = 0.1 s exactly (closed form)."""
    x0, v0 = np.array([0.25, 0.1, -0.45, 0.0]), np.array([0.0, -1.0, 0.0, 0.0])

    def hold(t, x, xd):
        return inverse_dynamics(x, xd, np.zeros(4), check=False)

    with np.errstate(divide="ignore", invalid="ignore"):
        res = simulate((0.0, 0.5), x0, v0, hold)
    assert res.status == "left_workspace" and "left the workspace" in res.message
    assert res.t[-1] == pytest.approx(0.1, abs=1e-6)
    assert res.poses[-1, 1] == pytest.approx(0.0, abs=1e-6)
