"""The fast paths of issue 25 (perf) against the direct evaluations they replace, to the bit:
the stencil weights against the (5, 5, M) product of the Lagrange denominators, and a
trajectory's limb motion (from the workspace check's elbows, without the angle and the jerk
until the joints ask) against :func:`limb_states` of the same state."""

from __future__ import annotations

import numpy as np
import pytest

from pmc_core import PoseTrajectory, adept_cycle, motor_torques
from pmc_core.differentiation import STENCIL, GridDerivative
from pmc_core.dynamics import inverse_dynamics
from pmc_core.kinematics import limb_states, motor_profiles
from pmc_core.kinematics.motion import limb_states_from, with_angle_and_jerk
from pmc_core.kinematics.workspace import checked_elbows
from pmc_core.motions import pick_place
from pmc_core.params import DEFAULT_PARAMETERS

LIMB_FIELDS = ("c", "s", "g_d", "g_dd", "Dw", "Dh", "Dw_d", "Dh_d", "Dw_dd", "Dh_dd")


def _reference_weights(T: list[np.ndarray], te: np.ndarray) -> np.ndarray:
    """The weights (3, 5, M) as main computed them: the denominators from the (5, 5, M)
    differences with a unit diagonal."""
    n = len(T)
    Ts = np.stack(T)
    a = te[None, :] - Ts
    s1 = a.sum(axis=0)
    sq = a * a
    p2 = sq.sum(axis=0)
    p3 = (sq * a).sum(axis=0)
    e2 = 0.5 * (s1 * s1 - p2)
    e3 = (s1 * (s1 * s1 - 3.0 * p2) + 2.0 * p3) / 6.0
    diff = Ts[:, None, :] - Ts[None, :, :]
    diff[np.arange(n), np.arange(n)] = 1.0
    inv = 1.0 / diff.prod(axis=1)
    e1j = s1 - a
    e2j = e2 - a * e1j
    e3j = e3 - a * e2j
    return np.stack((e3j * inv, (2.0 * e2j) * inv, (6.0 * e1j) * inv))


def _grids() -> list[np.ndarray]:
    rng = np.random.default_rng(7)
    return [
        np.linspace(0.0, 1.0, 1001),
        np.cumsum(rng.uniform(0.2, 1.8, 400)) * 1e-3,
        np.cumsum(rng.uniform(1e-6, 1.0, STENCIL)),
        np.linspace(5e3, 5e3 + 1e-3, 21),
    ]


@pytest.mark.parametrize("t", _grids(), ids=["uniform", "random", "five", "offset"])
def test_stencil_weights_are_those_of_the_direct_product(t):
    n, m = t.shape[0], t.shape[0] - STENCIL + 1
    G = GridDerivative(t)
    Ti = [t[j : j + m] for j in range(STENCIL)]
    assert np.array_equal(G._weights[:, :, 0, :], _reference_weights(Ti, Ti[2]))
    Te = t[np.array([0, 0, n - STENCIL, n - STENCIL])[:, None] + np.arange(STENCIL)]
    edge = _reference_weights([Te[:, j] for j in range(STENCIL)], t[[0, 1, n - 2, n - 1]])
    assert np.array_equal(G._edge, edge.transpose(0, 2, 1))
    # and, independent of either formula, the five-point stencils differentiate a quartic
    # exactly, interior and edge rows alike (t scaled to [0, 1]: the offset grid's 5e3 too)
    u = (t - t[0]) / (t[-1] - t[0])
    f = 1 + 2 * u - u**2 + 0.5 * u**3 - 0.1 * u**4
    d1, d2, d3 = (d * (t[-1] - t[0]) ** k for k, d in enumerate(G(f), start=1))
    np.testing.assert_allclose(d1, 2 - 2 * u + 1.5 * u**2 - 0.4 * u**3, rtol=0, atol=1e-10)
    np.testing.assert_allclose(d2, -2 + 3 * u - 1.2 * u**2, rtol=0, atol=1e-7)
    np.testing.assert_allclose(d3, 3 - 2.4 * u, rtol=0, atol=1e-4)


def _trajectories() -> list[tuple[str, PoseTrajectory]]:
    tr = adept_cycle(1.0, 1001)
    pp = pick_place([0.15, 0.35, -0.45, 0.0], [0.32, 0.18, -0.42, 1.0], lift=0.05, cycle_time=0.6)
    t = np.sort(np.concatenate(([0.0, 0.8], np.random.default_rng(3).uniform(0, 0.8, 399))))
    waves = np.sin(np.outer(2 * np.pi * t / 0.8, [1, 2, 1, 3]) + [0, 1, 2, 3])
    poses = np.array([0.2, 0.25, -0.45, 0.2]) + np.array([0.03, 0.03, 0.02, 0.5]) * waves
    heavy = DEFAULT_PARAMETERS.replace(payload=2.0, g=9.5)
    return [
        ("adept", tr),
        ("pick_place", pp),
        ("pick_place_sampled", PoseTrajectory(pp.times, pp.poses)),
        ("random", PoseTrajectory(t, poses)),
        ("payload", PoseTrajectory(tr.times, tr.poses, heavy)),
    ]


@pytest.mark.parametrize("tr", [c[1] for c in _trajectories()], ids=[c[0] for c in _trajectories()])
def test_trajectory_limbs_joints_and_torques_are_the_direct_ones(tr):
    P, x = tr.params, tr.poses
    v, a, j = tr.velocities, tr.accelerations, tr.jerks
    full = limb_states(x, v, a, j, P)
    _, c, s = checked_elbows(x, P)
    fast = limb_states_from(x, v, a, c, s, P)
    exact = (v, a, j) if tr.analytic else None
    unchecked = PoseTrajectory(tr.times, x, P, check_workspace=False, derivatives=exact)
    for name in LIMB_FIELDS:
        assert np.array_equal(getattr(fast, name), getattr(full, name)), name
        assert np.array_equal(getattr(tr.limbs, name), getattr(full, name)), name
        assert np.array_equal(getattr(unchecked.limbs, name), getattr(full, name)), name
    both = with_angle_and_jerk(x, j, fast, P)
    assert np.array_equal(both.g, full.g) and np.array_equal(both.g_ddd, full.g_ddd)
    direct = motor_profiles(x, v, a, j, full, P)
    for got, want in zip((tr.joints.psi, tr.joints.psi_dot, tr.joints.psi_ddot,
                          tr.joints.psi_dddot), direct, strict=True):  # fmt: skip
        assert np.array_equal(got, want)
    wrench = [0.1, -0.2, 0.3, 1.0, -2.0, 5.0]
    want = inverse_dynamics(x, v, a, P, wrench, check=False)
    assert np.array_equal(motor_torques(tr, wrench=wrench), want)
