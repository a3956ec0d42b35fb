import numpy as np
import pytest

from pmc_core import (
    DimensionError,
    PoseTrajectory,
    TrajectoryError,
    UnreachablePoseError,
    adept_cycle,
    inverse_kinematics,
)
from pmc_core.differentiation import GridDerivative


def analytic(t):
    """A smooth workspace trajectory with closed-form derivatives up to jerk."""
    x = np.column_stack(
        [
            0.25 + 0.05 * np.sin(3 * t),
            0.3 + 0.04 * np.cos(2 * t),
            -0.45 + 0.02 * np.sin(5 * t),
            1.5 * np.sin(t),
        ]
    )
    v = np.column_stack(
        [0.15 * np.cos(3 * t), -0.08 * np.sin(2 * t), 0.1 * np.cos(5 * t), 1.5 * np.cos(t)]
    )
    a = np.column_stack(
        [-0.45 * np.sin(3 * t), -0.16 * np.cos(2 * t), -0.5 * np.sin(5 * t), -1.5 * np.sin(t)]
    )
    j = np.column_stack(
        [-1.35 * np.cos(3 * t), 0.32 * np.sin(2 * t), -2.5 * np.cos(5 * t), -1.5 * np.cos(t)]
    )
    return x, v, a, j


def jittered_grid(n, seed=0, span=2.0):
    rng = np.random.default_rng(seed)
    u = np.linspace(0.0, span, n)
    t = u + rng.uniform(-0.4, 0.4, n) * span / (n - 1)
    return np.sort(t)


@pytest.mark.parametrize("grid", ["jitter", "smooth"])
def test_derivatives_on_non_uniform_grid(grid):
    n = 1001
    u = np.linspace(0, 2.0, n)
    t = jittered_grid(n) if grid == "jitter" else u + 0.1 * np.sin(np.pi * u)
    x, v, a, j = analytic(t)
    tr = PoseTrajectory(t, x)
    rel = lambda num, ref: np.abs(num - ref).max() / np.abs(ref).max()  # noqa: E731
    assert rel(tr.velocities, v) < 1e-8
    assert rel(tr.accelerations, a) <= 1e-4
    assert rel(tr.jerks, j) < 1e-2


def test_derivative_order_of_accuracy():
    """Halving the step lowers the acceleration error by >= 2^2 (at least second order)."""
    errs = []
    for n in (101, 201, 401):
        t = jittered_grid(n, seed=n)
        x, _, a, _ = analytic(t)
        _, acc = GridDerivative(t)(x, orders=(1, 2))
        errs.append(np.abs(acc - a).max())
    assert errs[0] / errs[1] > 4 and errs[1] / errs[2] > 4


def test_derivative_of_polynomials_is_exact():
    t = jittered_grid(50, seed=5)
    f = 1 + 2 * t - t**2 + 0.5 * t**3 - 0.1 * t**4
    d1, d2, d3 = GridDerivative(t)(f)
    np.testing.assert_allclose(d1, 2 - 2 * t + 1.5 * t**2 - 0.4 * t**3, atol=1e-9)
    np.testing.assert_allclose(d2, -2 + 3 * t - 1.2 * t**2, atol=1e-7)
    np.testing.assert_allclose(d3, 3 - 2.4 * t, atol=1e-5)


def test_joint_profiles_chain_rule_vs_differentiating_psi():
    t = np.linspace(0, 2.0, 2001)
    x, v, a, j = analytic(t)
    tr = PoseTrajectory(t, x)
    psi = inverse_kinematics(x)
    d1, d2, d3 = GridDerivative(t)(psi)
    J = tr.joints
    np.testing.assert_allclose(J.psi, psi, rtol=1e-14)
    for chain, direct, tol in (
        (J.psi_dot, d1, 1e-8),
        (J.psi_ddot, d2, 1e-5),
        (J.psi_dddot, d3, 1e-3),
    ):
        assert np.abs(chain - direct).max() / np.abs(direct).max() < tol


def test_adept_cycle_matches_card_section_5():
    tr = adept_cycle()
    assert len(tr) == 1001 and tr.times[0] == 0.0 and tr.times[-1] == 1.0
    x = tr.poses
    A = np.array([0.150, 0.150 + 0.300 / np.sqrt(2), -0.450, 0.0])
    B = A + np.array([0.300 / np.sqrt(2), -0.300 / np.sqrt(2), 0.0, -np.pi])
    np.testing.assert_allclose(x[0], A, atol=1e-15)
    np.testing.assert_allclose(x[500], B, atol=1e-15)
    np.testing.assert_allclose(x[-1], A, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(B[:2] - A[:2]), 0.300, rtol=1e-14)
    np.testing.assert_allclose(x[::-1], x, atol=1e-15)  # return leg x(T - t) = x(t)
    assert x[:, 2].max() == pytest.approx(A[2] + 0.025, abs=1e-12)  # lift of 25 mm at s = 1/2
    # the 4-5-6-7 law at tau = 1/2 is s = 1/2 (zc at the top, phi at -pi/2)
    np.testing.assert_allclose(x[250, 2:], [A[2] + 0.025, -np.pi / 2], atol=1e-12)
    # rests at the ends and at the turnaround
    np.testing.assert_allclose(tr.velocities[[0, 500, 1000]], 0.0, atol=1e-6)
    assert np.all(np.diff(x[:501, 3]) <= 0)  # clockwise turn, phi: 0 -> -pi


def test_adept_cycle_parameters():
    tr = adept_cycle(frequency=2.0, samples=201, lift=0.01, rotation=-np.pi / 2, length=0.2)
    assert tr.duration == pytest.approx(0.5)
    assert tr.poses[100, 3] == pytest.approx(-np.pi / 2)
    assert tr.poses[:, 2].max() == pytest.approx(-0.45 + 0.01)
    with pytest.raises(TrajectoryError, match="frequency: must be > 0"):
        adept_cycle(frequency=0)
    with pytest.raises(TrajectoryError, match="samples: must be an integer >= 5"):
        adept_cycle(samples=3)


@pytest.mark.parametrize(
    "times,poses,exc,match",
    [
        (
            np.linspace(0, 1, 4),
            np.tile([0.2, 0.3, -0.45, 0], (4, 1)),
            TrajectoryError,
            "at least 5 samples",
        ),
        (
            [0, 0.1, 0.1, 0.3, 0.4, 0.5],
            np.tile([0.2, 0.3, -0.45, 0], (6, 1)),
            TrajectoryError,
            r"times\[2\]: times must be strictly increasing",
        ),
        (
            [0, 0.1, np.nan, 0.3, 0.4],
            np.tile([0.2, 0.3, -0.45, 0], (5, 1)),
            TrajectoryError,
            r"times\[2\]: time is NaN",
        ),
        (np.linspace(0, 1, 5), np.zeros((5, 3)), DimensionError, r"poses: expected shape \(5, 4\)"),
        (np.linspace(0, 1, 5), np.zeros((6, 4)), DimensionError, r"found \(6, 4\)"),
        (np.zeros((5, 2)), np.zeros((5, 4)), DimensionError, r"times: expected shape \(N,\)"),
    ],
)
def test_trajectory_validation(times, poses, exc, match):
    with pytest.raises(exc, match=match):
        PoseTrajectory(times, poses)


def test_trajectory_rejects_unreachable_sample_with_index():
    x = np.tile([0.2, 0.3, -0.45, 0.0], (6, 1))
    x[4, 2] = -2.0
    with pytest.raises(UnreachablePoseError, match=r"poses\[4\], limb 1: unreachable"):
        PoseTrajectory(np.linspace(0, 1, 6), x)


def test_trajectory_is_immutable():
    tr = adept_cycle(samples=11)
    with pytest.raises(ValueError):
        tr.poses[0, 0] = 1.0


def test_adept_cycle_every_sample_follows_the_card_formulas():
    """Card section 5 written out here independently: 4-5-6-7 law, (2s - 1)^8 lift, mirror."""
    tr = adept_cycle(frequency=2.0, samples=401, lift=0.02, rotation=-2.0)
    T = 0.5
    t = np.linspace(0.0, T, 401)
    tau = np.where(t <= T / 2, 2 * t / T, 2 * (T - t) / T)
    s = 35 * tau**4 - 84 * tau**5 + 70 * tau**6 - 20 * tau**7
    A = np.array([0.150, 0.150 + 0.300 / np.sqrt(2), -0.450])
    B = A + 0.300 * np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
    np.testing.assert_allclose(tr.poses[:, 0], A[0] + s * (B[0] - A[0]), atol=1e-15)
    np.testing.assert_allclose(tr.poses[:, 1], A[1] + s * (B[1] - A[1]), atol=1e-15)
    np.testing.assert_allclose(tr.poses[:, 2], A[2] + 0.02 * (1 - (2 * s - 1) ** 8), atol=1e-15)
    np.testing.assert_allclose(tr.poses[:, 3], -2.0 * s, atol=1e-15)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"samples": np.nan}, "samples: must be an integer >= 5, got nan"),
        ({"samples": "11"}, "samples: must be an integer >= 5, got '11'"),
        ({"samples": 10.5}, "samples: must be an integer >= 5"),
        ({"frequency": "1"}, "frequency: must be > 0, got '1'"),
        ({"direction": (0.0, 0.0)}, "direction: must not be the zero vector"),
        ({"lift": np.inf}, "lift: must be a finite number"),
        ({"start": (0.15, np.nan, -0.45)}, r"start\[1\]: must be a finite number"),
        ({"start": (0.15, 0.3)}, "start, direction: expected 3 and 2 values"),
    ],
)
def test_adept_cycle_rejects_bad_generator_values_by_name(kwargs, match):
    with pytest.raises(TrajectoryError, match=match):
        adept_cycle(**kwargs)
    assert len(adept_cycle(samples=np.int64(11))) == 11  # integer-valued numbers are fine


# --------------------------------------------------------------------------- exact derivatives


def test_exact_derivatives_are_used_for_the_rates_and_the_joints():
    t = np.linspace(0, 2.0, 201)
    x, v, a, j = analytic(t)
    exact = PoseTrajectory(t, x, derivatives=(v, a, j))
    grid = PoseTrajectory(t, x)
    assert exact.analytic and not grid.analytic
    assert "analytic" in repr(exact) and "analytic" not in repr(grid)
    np.testing.assert_array_equal(exact.velocities, v)
    np.testing.assert_array_equal(exact.accelerations, a)
    np.testing.assert_array_equal(exact.jerks, j)
    # the joints are the chain rule of the exact rates: joint_derivatives on them, not on
    # the grid's (which differ by the stencil's error, ~1e-4 of the jerk at 201 samples)
    from pmc_core import joint_derivatives

    psi, pd, pdd, pddd = joint_derivatives(x, v, a, j)
    np.testing.assert_array_equal(exact.joints.psi_ddot, pdd)
    np.testing.assert_array_equal(exact.joints.psi_dddot, pddd)
    assert np.abs(grid.joints.psi_dddot - pddd).max() > 1e-6 * np.abs(pddd).max()
    with pytest.raises(ValueError):
        exact.velocities[0, 0] = 1.0  # read-only, like the poses


@pytest.mark.parametrize(
    "derivatives,field",
    [
        ((np.zeros((5, 4)), np.zeros((5, 4))), "derivatives"),
        ((np.zeros((5, 4)), np.zeros((5, 3)), np.zeros((5, 4))), "derivatives.accelerations"),
        ((np.zeros((5, 4)), np.zeros((5, 4)), np.full((5, 4), np.inf)), "derivatives.jerks"),
    ],
)
def test_exact_derivatives_are_checked_by_name(derivatives, field):
    with pytest.raises((TrajectoryError, DimensionError)) as info:
        PoseTrajectory(np.linspace(0, 1, 5), np.tile([0.2, 0.3, -0.45, 0], (5, 1)),
                       derivatives=derivatives)  # fmt: skip
    assert info.value.field == field
    assert str(info.value).startswith(field)


def test_with_times_scales_exact_derivatives_on_an_affine_grid_only():
    t = np.linspace(0, 2.0, 201)
    x, v, a, j = analytic(t)
    tr = PoseTrajectory(t, x, derivatives=(v, a, j))
    k = 0.37  # t' = 5 + k t: x'(t') = x(t), so its n-th rate is x^(n) / k^n
    fast = tr.with_times(5.0 + k * t)
    assert fast.analytic
    np.testing.assert_allclose(fast.velocities, v / k, rtol=1e-14)
    np.testing.assert_allclose(fast.accelerations, a / k**2, rtol=1e-14)
    np.testing.assert_allclose(fast.jerks, j / k**3, rtol=1e-14)
    # against the grid's own differentiation of the re-timed samples (its error order)
    gv, ga, _ = GridDerivative(fast.times)(x)
    assert np.abs(gv - fast.velocities).max() < 1e-6 * np.abs(fast.velocities).max()
    assert np.abs(ga - fast.accelerations).max() < 1e-3 * np.abs(fast.accelerations).max()
    # on another grid: the grid stencil, as a sampled trajectory has it, to the last bit
    warped = t + 0.05 * np.sin(np.pi * t)
    moved = tr.with_times(warped)
    assert not moved.analytic
    np.testing.assert_array_equal(moved.velocities, PoseTrajectory(warped, x).velocities)
    # and back onto an affine map of the exact grid (to round-off): exact again
    back = moved.with_times(2.0 + (t - t[0]) * (1.0 + 1e-15), check=False)
    assert back.analytic
    np.testing.assert_allclose(back.velocities, v, rtol=1e-14)
    assert not moved.with_times(t * (1 + 1e-9 * t)).analytic  # 1e-9 off affine: the stencil


def test_a_sampled_trajectory_is_unchanged_by_with_times():
    tr = adept_cycle(samples=101)
    assert not tr.analytic
    other = tr.with_times(tr.times * 2.0)
    assert not other.analytic
    np.testing.assert_array_equal(
        other.velocities, PoseTrajectory(tr.times * 2.0, tr.poses).velocities
    )
