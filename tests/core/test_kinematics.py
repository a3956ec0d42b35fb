import numpy as np
import pytest
from _workspace import workspace_poses
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pmc_core import (
    FOREARM_SIN_MIN,
    DimensionError,
    PMCParameters,
    UnreachablePoseError,
    drive_matrix,
    forward_kinematics,
    inverse_kinematics,
    jacobian,
    joint_coordinates,
    joint_derivatives,
    validate_poses,
)

# PMC_MODEL.md section 2 check values (IK, default parameters, 6 decimals)
CHECK = [
    (
        [0.150000, 0.15 + 0.3 / np.sqrt(2), -0.450000, 0.0],
        [23.130501, -23.993389, 247.917943, 134.150809],
    ),
    ([0.250000, 0.250000, -0.430000, -np.pi / 2], [42.008864, -36.530953, 227.043066, 148.503250]),
]


@pytest.mark.parametrize("pose,psi", CHECK)
def test_ik_check_values(pose, psi):
    np.testing.assert_allclose(inverse_kinematics(pose), psi, atol=5e-7, rtol=0)


def test_ik_single_and_batch_agree_and_d_is_exposed():
    x = np.array([c[0] for c in CHECK])
    batch = inverse_kinematics(x)
    assert batch.shape == (2, 4)
    np.testing.assert_allclose(batch[1], inverse_kinematics(x[1]), rtol=1e-15)
    d = joint_coordinates(x)
    np.testing.assert_allclose(d @ drive_matrix().T, batch, rtol=1e-14)
    assert d[0, 0] == x[0, 0] and d[0, 2] == x[0, 1]  # u1 = xc, u2 = yc


def test_drive_matrix_has_G_in_both_blocks():
    P = PMCParameters()
    JC = drive_matrix(P)
    assert JC[2, 3] == JC[3, 3] == JC[0, 1] == P.G
    assert JC[0, 0] == pytest.approx(2 * np.pi / P.p)


def _validated(x, **margins):
    try:
        validate_poses(x, **margins)
    except UnreachablePoseError:
        return False
    return True


# the box reaches above the drive axes (zc > 0), where the IK's +beta branch puts a nut above
# its elbow: those poses are rejected (assembly_mode) instead of breaking the round trip
@settings(max_examples=400, deadline=None)
@given(st.floats(0.05, 0.7), st.floats(0.05, 0.7), st.floats(-0.75, 0.35), st.floats(-7.0, 7.0))
def test_fk_inverts_ik_on_the_whole_validated_workspace(xc, yc, zc, phi):
    """docs/model.md 2.5: every pose validate_poses accepts comes back from FK(IK(x))."""
    x = np.array([xc, yc, zc, phi])
    assume(_validated(x))
    psi = inverse_kinematics(x)
    back = forward_kinematics(psi)
    np.testing.assert_allclose(back, x, atol=1e-12, rtol=0)
    np.testing.assert_allclose(inverse_kinematics(back), psi, atol=1e-10, rtol=0)


def test_fk_round_trip_of_a_dense_batch_has_no_exception():
    """The same without sampling luck: 20 000 poses, every validated one round-trips."""
    rng = np.random.default_rng(7)
    n = 20000
    x = np.column_stack(
        [
            rng.uniform(0.05, 0.7, n),
            rng.uniform(0.05, 0.7, n),
            rng.uniform(-0.75, 0.35, n),
            rng.uniform(-7, 7, n),
        ]
    )
    ok = np.array([_validated(xi) for xi in x])
    assert ok.sum() > 10000
    np.testing.assert_allclose(forward_kinematics(inverse_kinematics(x[ok])), x[ok], atol=1e-12)


@pytest.mark.parametrize(
    "pose,limb,reason",
    [
        ([0.3, 0.05, 0.3, 0.0], 1, "assembly_mode"),  # nut 1 above the drive axis and elbow
        ([0.05, 0.4, 0.2, 0.0], 2, "assembly_mode"),
        ([0.3, 0.2, 0.14, 0.0], 1, "forearm_horizontal"),  # -D_h1 / l = 0.060
        ([0.2, 0.3, 0.14, 0.0], 2, "forearm_horizontal"),
    ],
)
def test_assembly_mode_and_parallel_singularity_are_rejected(pose, limb, reason):
    good = [0.2, 0.3, -0.45, 0.0]
    x = np.array([good, good, good, pose, good])
    with pytest.raises(UnreachablePoseError, match=rf"poses\[3\], limb {limb}: {reason}") as err:
        inverse_kinematics(x)
    assert (err.value.index, err.value.limb, err.value.reason) == (3, limb, reason)
    # the independent truth: the forearm's vertical extent D_h = h - z(E) of the IK elbow
    P = PMCParameters()
    d = joint_coordinates(np.array(pose), check=False)
    g = d[1] if limb == 1 else 2 * np.pi - d[3]
    h = pose[2] + (1 if limb == 2 else -1) * P.q * pose[3] / (2 * np.pi)
    Dh = h - P.r * np.sin(g)
    assert (Dh > 0) == (reason == "assembly_mode")
    if reason == "forearm_horizontal":
        assert 0 <= -Dh / P.l < FOREARM_SIN_MIN
        inverse_kinematics(np.array(pose), forearm_sin_min=-Dh / P.l * 0.9)  # margin lowered


@pytest.mark.parametrize("value", [0.0, -0.1, 1.0, np.nan])
def test_forearm_margin_is_validated(value):
    from pmc_core import ParameterError

    with pytest.raises(ParameterError, match=r"forearm_sin_min: must be in \(0, 1\)") as err:
        validate_poses([0.2, 0.3, -0.45, 0.0], forearm_sin_min=value)
    assert err.value.field == "forearm_sin_min"


def test_fk_rejects_the_other_elbow_branch_and_names_the_field():
    psi = inverse_kinematics(np.array([c[0] for c in CHECK]))
    # mirror elbow 1 about the line from the axis to the nut: same nut, beta1 -> -beta1
    P = PMCParameters()
    x = np.array(CHECK[1][0])
    h1 = x[2] - P.q * x[3] / (2 * np.pi)
    d = joint_coordinates(x)
    alpha1 = np.arctan(h1 / x[1])
    d[1] = 2 * alpha1 - d[1]
    psi[1] = drive_matrix(P) @ d
    with pytest.raises(UnreachablePoseError, match=r"motors\[1\], limb 1: unreachable") as err:
        forward_kinematics(psi, field="motors")
    assert (err.value.index, err.value.limb, err.value.field) == (1, 1, "motors")


def test_fk_round_trip_other_robot_batch():
    P = PMCParameters(p=0.05, q=0.03, G=50, r=0.25, l=0.5)
    x = workspace_poses(200, seed=3, params=P)
    np.testing.assert_allclose(forward_kinematics(inverse_kinematics(x, P), P), x, atol=1e-9)


def test_jacobian_against_central_differences():
    x = workspace_poses(50, seed=1)
    J = jacobian(x)
    h = 1e-6
    Jfd = np.stack(
        [
            (
                inverse_kinematics(x + h * e, check=False)
                - inverse_kinematics(x - h * e, check=False)
            )
            / (2 * h)
            for e in np.eye(4)
        ],
        axis=-1,
    )
    np.testing.assert_allclose(J, Jfd, rtol=1e-6, atol=1e-6 * np.abs(J).max())
    assert jacobian(x[0]).shape == (4, 4)


def test_joint_derivatives_against_finite_differences_of_ik():
    """Chain rule through the closure geometry vs differentiating psi(x(t)) numerically."""
    t0, h = 0.3, 1e-3

    def x_of(t):
        return np.array(
            [
                0.25 + 0.05 * np.sin(3 * t),
                0.3 + 0.04 * np.cos(2 * t),
                -0.45 + 0.02 * np.sin(5 * t),
                1.5 * np.sin(t),
            ]
        )

    def derivs(t):
        return (
            np.array(
                [0.15 * np.cos(3 * t), -0.08 * np.sin(2 * t), 0.1 * np.cos(5 * t), 1.5 * np.cos(t)]
            ),
            np.array(
                [
                    -0.45 * np.sin(3 * t),
                    -0.16 * np.cos(2 * t),
                    -0.5 * np.sin(5 * t),
                    -1.5 * np.sin(t),
                ]
            ),
            np.array(
                [
                    -1.35 * np.cos(3 * t),
                    0.32 * np.sin(2 * t),
                    -2.5 * np.cos(5 * t),
                    -1.5 * np.cos(t),
                ]
            ),
        )

    v, a, j = derivs(t0)
    psi, pd, pdd, pddd = joint_derivatives(x_of(t0), v, a, j)
    ts = t0 + h * np.arange(-3, 4)
    P = inverse_kinematics(np.array([x_of(t) for t in ts]))
    # 7-point central stencils (6th order for d1, d2; 4th order for d3)
    d1 = (-P[0] + 9 * P[1] - 45 * P[2] + 45 * P[4] - 9 * P[5] + P[6]) / (60 * h)
    d2 = (2 * P[0] - 27 * P[1] + 270 * P[2] - 490 * P[3] + 270 * P[4] - 27 * P[5] + 2 * P[6]) / (
        180 * h**2
    )
    d3 = (P[0] - 8 * P[1] + 13 * P[2] - 13 * P[4] + 8 * P[5] - P[6]) / (8 * h**3)
    np.testing.assert_allclose(psi[0], P[3], rtol=1e-14)
    np.testing.assert_allclose(pd[0], d1, rtol=1e-8)
    np.testing.assert_allclose(pdd[0], d2, rtol=1e-5)
    np.testing.assert_allclose(pddd[0], d3, rtol=1e-4)
    # velocity is J x_dot
    np.testing.assert_allclose(pd[0], jacobian(x_of(t0)) @ v, rtol=1e-12)


@pytest.mark.parametrize(
    "pose,limb,reason",
    [
        ([0.2, 0.3, -0.9, 0.0], 1, "unreachable"),
        ([0.2, 0.3, -0.68, 0.0], 1, "singular"),
        ([0.3, 0.2, -0.68, 0.0], 2, "singular"),
        ([0.2, -0.1, -0.45, 0.0], 1, "outside_quadrant"),
        ([0.0, 0.3, -0.45, 0.0], 2, "outside_quadrant"),
        ([0.2, 0.3, np.nan, 0.0], None, "not_finite"),
        ([0.2, 0.3, -0.45, np.inf], None, "not_finite"),
    ],
)
def test_unreachable_poses_name_index_limb_reason(pose, limb, reason):
    good = [0.2, 0.3, -0.45, 0.0]
    x = np.array([good, good, pose, good])
    with pytest.raises(UnreachablePoseError, match=rf"poses\[2\].*{reason}") as err:
        inverse_kinematics(x)
    e = err.value
    assert (e.index, e.limb, e.reason) == (2, limb, reason)
    assert isinstance(e, ValueError)
    if limb is not None:
        assert f"limb {limb}" in str(e)


def test_singularity_margin_is_configurable():
    x = np.array([0.2, 0.3, -0.66, 0.0])  # k1 ~ 0.72: |cos beta1| ~ 0.96
    inverse_kinematics(x)
    with pytest.raises(UnreachablePoseError, match="singular"):
        inverse_kinematics(x, cos_beta_max=0.9)


def test_shape_errors():
    with pytest.raises(
        DimensionError, match=r"poses: expected shape \(N, 4\) or \(4,\), found \(3,\)"
    ):
        inverse_kinematics([1.0, 2.0, 3.0])
    with pytest.raises(DimensionError, match="psi: expected shape"):
        forward_kinematics(np.zeros((2, 3)))


def test_reach_bounds_are_open_and_both_singular_ends_are_caught():
    """Card section 2: reachable iff |r - l| < k < r + l; |cos beta| > 0.98 at either end."""
    # k1 = r + l exactly (yc = 0.75, h1 = 0): on the bound, so unreachable, not "singular"
    with pytest.raises(UnreachablePoseError, match=r"limb 1: unreachable") as err:
        inverse_kinematics([0.4, 0.75, 0.0, 0.0])
    assert err.value.reason == "unreachable"
    # k1 = 0.151, just above |r - l| = 0.15: cos beta1 = -0.99, the folded singularity
    with pytest.raises(UnreachablePoseError, match=r"limb 1: singular") as err:
        inverse_kinematics([0.3, 0.1, -np.sqrt(0.151**2 - 0.1**2), 0.0])
    assert err.value.reason == "singular"


@pytest.mark.parametrize("value", [0.0, -0.5, 1.5, np.nan])
def test_singularity_margin_is_validated(value):
    from pmc_core import ParameterError

    with pytest.raises(ParameterError, match=r"cos_beta_max: must be in \(0, 1\]") as err:
        inverse_kinematics([0.2, 0.3, -0.45, 0.0], cos_beta_max=value)
    assert err.value.field == "cos_beta_max"


def test_fk_rejects_non_finite_motor_angles_with_index():
    psi = inverse_kinematics(np.array([c[0] for c in CHECK]))
    psi[1, 2] = np.nan
    with pytest.raises(UnreachablePoseError, match=r"psi\[1\]: not_finite") as err:
        forward_kinematics(psi)
    assert (err.value.index, err.value.field) == (1, "psi")
