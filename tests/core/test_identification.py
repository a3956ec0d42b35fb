"""Tests of the identification (docs/model.md section 3.5).

The regressor against the model itself (``Y theta`` is ``inverse_dynamics``; each column a
finite difference of ``motor_torques`` in its base parameter), the base set against a rank
computation on the full set of constants, the estimate against the truth of a simulated log,
and the excitation motion against the workspace checks and the motor limits.
"""

import numpy as np
import pytest
import scipy.linalg
from _identification import log_of, random_robot
from _workspace import workspace_poses

from pmc_core import (
    DimensionError,
    ParameterError,
    PMCParameters,
    PoseTrajectory,
    TrajectoryError,
    adept_cycle,
    base_parameters,
    excitation_trajectory,
    identify,
    inverse_dynamics,
    motor_torques,
    validate_poses,
)
from pmc_core.dynamics.noc import LUMPED_NAMES, lumped_parameters, noc_torques
from pmc_core.identification import BASE_NAMES, motor_regressor, parameters_from_base, regressor
from pmc_core.identification.excitation import (
    EXCITATION_FOREARM_SIN_MIN,
    workspace_margins,
)
from pmc_core.identification.regressor import base_matrix, base_vector


def random_state(n, seed):
    rng = np.random.default_rng(seed)
    x = workspace_poses(n, seed=seed)
    xd = rng.normal(size=(n, 4)) * [0.3, 0.3, 0.2, 3.0]
    xdd = rng.normal(size=(n, 4)) * [3.0, 3.0, 2.0, 30.0]
    return x, xd, xdd


def rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_regressor_times_base_parameters_is_the_model_torque(seed):
    rng = np.random.default_rng(seed)
    P = random_robot(rng)
    x, xd, xdd = random_state(400, seed)
    Y = regressor(x, xd, xdd, P)
    assert Y.shape == (400, 4, len(BASE_NAMES))
    tau = inverse_dynamics(x, xd, xdd, P)
    assert rel(Y @ base_vector(P), tau) < 1e-10


def test_motor_space_regressor_is_the_pose_space_one():
    P = random_robot(np.random.default_rng(5))
    tr = adept_cycle(2.0, 401, params=P)
    j = tr.joints
    Y = motor_regressor(j.psi, j.psi_dot, j.psi_ddot, P)
    assert rel(Y @ base_vector(P), motor_torques(tr)) < 1e-9


@pytest.mark.parametrize("name", BASE_NAMES)
def test_each_column_is_the_derivative_of_the_torque_in_its_base_parameter(name):
    """Central differences of ``motor_torques`` through a full parameter set with that base
    parameter moved (``parameters_from_base``): the torque depends on the base set only."""
    P = random_robot(np.random.default_rng(11))
    tr = adept_cycle(2.0, 301, params=P)
    j = BASE_NAMES.index(name)
    b = base_parameters(P)
    h = 1e-4 * b[name]
    taus = []
    for sign in (1.0, -1.0):
        Q, bad = parameters_from_base({**b, name: b[name] + sign * h}, P)
        assert bad == ()
        assert base_parameters(Q)[name] == pytest.approx(b[name] + sign * h, rel=1e-12)
        taus.append(motor_torques(tr, params=Q))
    fd = (taus[0] - taus[1]) / (2 * h)
    Y = regressor(tr.poses, tr.velocities, tr.accelerations, P)
    assert rel(fd, Y[:, :, j]) < 1e-6


def test_the_base_set_is_the_rank_of_the_model():
    """QR with column pivoting on the torques of the nine constants the model is linear in:
    rank 7, and the two dependent columns are the combinations docs/model.md names."""
    P = PMCParameters()
    x, xd, xdd = random_state(1500, 3)
    unit = np.eye(len(LUMPED_NAMES))
    Yl = np.stack(
        [noc_torques(x, xd, xdd, P, P.g, None, True, 0.0, unit[i]) for i in range(9)], -1
    ).reshape(-1, 9)
    tau = inverse_dynamics(x, xd, xdd, P).reshape(-1)
    assert rel(Yl @ lumped_parameters(P), tau) < 1e-12  # linear in the nine constants
    Ys = Yl / np.linalg.norm(Yl, axis=0)
    _, R, _ = scipy.linalg.qr(Ys, mode="economic", pivoting=True)
    d = np.abs(np.diag(R))
    assert int(np.sum(d > 1e-10 * d[0])) == 7
    K = base_matrix(P)  # theta_base = K theta_lumped, and Y_lumped = Y_base K
    Yb = regressor(x, xd, xdd, P).reshape(-1, 7)
    assert rel(Yb @ K, Yl) < 1e-12
    s = scipy.linalg.svdvals(Yb / np.linalg.norm(Yb, axis=0))
    assert s[-1] / s[0] > 1e-4  # the seven are independent


def test_parameters_from_base_keeps_the_named_members():
    rng = np.random.default_rng(2)
    truth, prior = random_robot(rng), random_robot(rng)
    Q, bad = parameters_from_base(base_parameters(truth), prior)
    assert bad == ()
    for k, v in base_parameters(truth).items():
        assert base_parameters(Q)[k] == pytest.approx(v, rel=1e-12)
    assert (Q.I_arm, Q.m_nut, Q.payload) == (prior.I_arm, prior.m_nut, prior.payload)
    assert (Q.p, Q.G, Q.tau_max) == (prior.p, prior.G, prior.tau_max)
    # a mass at C smaller than the stated payload: not physical, the prior's m_pm kept
    Q, bad = parameters_from_base({"m_C": 0.1}, prior.replace(payload=1.0))
    assert bad == ("m_C",) and Q.m_pm == prior.m_pm


@pytest.fixture(scope="module")
def excitation():
    return excitation_trajectory(10.0, period=0.001, seed=0)


def test_acceptance_identification_on_a_simulated_log(excitation):
    """The issue's acceptance: a robot with every inertial parameter drawn within +-50 % of
    the default (a payload in [0, 0.75] kg, half the peppermill's mass, as +-50 % of a zero
    default would be none), the excitation motion, 1 kHz, 10 s, torque noise 1 % of the peak.

    "Simulated with the library's own forward model": the motion is given (it is what the
    robot is commanded and what the encoders log), so the torques are the model's inverse
    dynamics of the true robot along it, ``tau = model(psi, psi_dot, psi_ddot; truth)``,
    plus the noise. That is the torque a forward simulation would have to be driven with to
    follow the motion; integrating the forward dynamics with it would give the motion back
    up to the integrator's error, and that error (drift, not noise) would only blur what the
    test checks, the estimator. Every base parameter with a relative standard error under
    1 % is within 3 % of the truth; the identified robot predicts the torques of another
    motion (the Adept cycle at 2 Hz) within 2 % RMS.
    """
    rng = np.random.default_rng(20261215)
    truth = random_robot(rng)
    res = identify(*log_of(excitation, truth, rng, noise=0.01))
    true_base = base_parameters(truth)
    assert set(res.base) == set(BASE_NAMES)
    precise = [k for k, e in res.relative_std_errors.items() if e < 0.01]
    assert len(precise) >= 4
    for k in precise:
        assert res.base[k] == pytest.approx(true_base[k], rel=0.03), k
    adept = adept_cycle(2.0)
    tau_true = motor_torques(adept, params=truth)
    tau_pred = motor_torques(adept, params=res.parameters)
    rms = np.sqrt(np.mean((tau_pred - tau_true) ** 2)) / np.sqrt(np.mean(tau_true**2))
    assert rms < 0.02
    assert res.status == "ok" and res.residual_rms.shape == (4,)


def test_noise_free_log_gives_the_truth_and_the_prior_keeps_the_splits(excitation):
    truth = random_robot(np.random.default_rng(4))
    prior = PMCParameters(payload=truth.payload)
    res = identify(*log_of(excitation, truth), params=prior)
    true_base = base_parameters(truth)
    for k in BASE_NAMES:
        assert res.base[k] == pytest.approx(true_base[k], rel=2e-3), k
    assert {"I_arm", "m_nut", "payload"} <= set(res.unidentifiable)
    assert res.parameters.I_arm == prior.I_arm and res.parameters.m_nut == prior.m_nut
    assert res.condition_number < 1e3


def test_known_wrench_is_subtracted(excitation):
    truth = random_robot(np.random.default_rng(6))
    wrench = [0.0, 0.0, 0.3, 2.0, -1.0, -5.0]
    res = identify(*log_of(excitation, truth, wrench=wrench), wrench=wrench)
    for k, v in base_parameters(truth).items():
        assert res.base[k] == pytest.approx(v, rel=2e-3), k


def test_a_log_without_rotation_reports_the_peppermill_inertia_unidentifiable():
    tr = adept_cycle(0.5, 4001, rotation=0.0)  # no turn: I_C never enters
    truth = random_robot(np.random.default_rng(7))
    prior = PMCParameters()
    res = identify(*log_of(tr, truth), params=prior)
    assert "I_C" in res.unidentifiable and "I_C" not in res.base
    assert res.parameters.I_pm == prior.I_pm
    assert res.condition_number > 1e4  # against < 1e3 on the excitation motion


def test_bad_logs_name_the_field_and_sample():
    t = np.arange(500) * 1e-3
    psi = np.tile(excitation_trajectory(2.0, period=1e-3).joints.psi[:1], (500, 1))
    tau = np.zeros((500, 4))
    bad = psi.copy()
    bad[123, 2] = np.nan
    with pytest.raises(TrajectoryError) as e:
        identify(t, bad, tau)
    assert (e.value.field, e.value.index) == ("psi", 123)
    bad = tau.copy()
    bad[7, 0] = np.inf
    with pytest.raises(TrajectoryError) as e:
        identify(t, psi, bad)
    assert (e.value.field, e.value.index) == ("torque", 7)
    tj = t.copy()
    tj[300:] += 0.5e-3  # one step of 1.5 ms
    with pytest.raises(TrajectoryError) as e:
        identify(tj, psi, tau)
    assert (e.value.field, e.value.index) == ("times", 300)
    with pytest.raises(TrajectoryError) as e:
        identify(t[:50], psi[:50], tau[:50])
    assert e.value.field == "times"
    with pytest.raises(DimensionError) as e:
        identify(t, psi[:, :3], tau)
    assert e.value.field == "psi"
    with pytest.raises(ParameterError) as e:
        identify(t, psi, tau, cutoff_hz=600.0)
    assert e.value.field == "cutoff_hz"


def test_excitation_is_valid_at_rest_at_both_ends_and_deterministic(excitation):
    tr = excitation
    P = PMCParameters()
    assert len(tr) == 10001 and tr.times[-1] == pytest.approx(10.0)
    validate_poses(tr.poses, P)
    _, fs = workspace_margins(tr.poses, P)
    assert fs.min() >= EXCITATION_FOREARM_SIN_MIN  # nut well below its elbow
    assert np.abs(tr.joints.psi_dot).max() <= P.omega_max
    assert np.abs(motor_torques(tr)).max() <= P.tau_max
    assert np.allclose(tr.poses[0], tr.poses[-1], atol=1e-12)
    for v in (tr.velocities, tr.accelerations):
        assert np.abs(v[[0, -1]]).max() < 1e-6 * np.abs(v).max()
    again = excitation_trajectory(10.0, period=0.001, seed=0)
    assert np.array_equal(again.poses, tr.poses)
    assert not np.array_equal(excitation_trajectory(4.0, seed=1).poses[:10], tr.poses[:10])
    assert isinstance(tr, PoseTrajectory)
