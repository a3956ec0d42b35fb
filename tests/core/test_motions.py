"""Motions from points (pmc_core.motions) against independent truths: straight lines and
their closed forms, the clothoid's curvature law, a G1-only circular-arc blend that the same
checks must flag, finite differences of densely sampled motions, the timing laws' rest
conditions, and the same motion built a second way."""

from __future__ import annotations

import numpy as np
import pytest

from pmc_core import (
    DimensionError,
    ParameterError,
    PoseTrajectory,
    TrajectoryError,
    UnreachablePathError,
    UnreachablePoseError,
    adept_gate,
    pick_place,
    validate_poses,
    waypoints,
)
from pmc_core.motions import (
    GATE_END,
    GATE_LIFT,
    GATE_START,
    LAWS,
    path_timing,
    pick_place_path,
    waypoints_path,
)

A = np.array(GATE_START)
B = np.array(GATE_END)
UP = np.array([0.0, 0.0, 1.0])


def curvature(P1, P2):
    """``|P' x P''| / |P'|^3`` of each row: the curvature of any parameterisation."""
    return np.linalg.norm(np.cross(P1, P2), axis=1) / np.linalg.norm(P1, axis=1) ** 3


def junction_jumps(evaluate, junctions, eps=1e-9):
    """Curvature on either side of each junction, (J, 2), from a path's analytic derivatives."""
    s = np.concatenate((junctions - eps, junctions + eps))
    _, P1, P2, _ = evaluate(s)
    k = curvature(P1[:, :3], P2[:, :3])
    return np.column_stack((k[: len(junctions)], k[len(junctions) :]))


def arc_gate(lift=GATE_LIFT, blend=0.0125):
    """The gate with each corner a circular arc tangent to both legs (G1, not G2): a control
    for the checks. ``evaluate(s)`` gives positions and their arc-length derivatives."""
    top1, top2 = A[:3] + lift * UP, B[:3] + lift * UP
    legs = [(A[:3], top1), (top1, top2), (top2, B[:3])]
    u = [(q - p) / np.linalg.norm(q - p) for p, q in legs]
    R = blend / np.tan(np.pi / 4)  # both corners turn by 90 degrees
    pieces, s = [], 0.0
    lengths = [lift - blend, np.linalg.norm(top2 - top1) - 2 * blend, lift - blend]
    for i, (p, _) in enumerate(legs):
        start = p + (blend * u[i] if i else 0.0)
        pieces.append(("line", s, lengths[i], start, u[i], None))
        s += lengths[i]
        if i < 2:
            n = u[i + 1]  # 90 degrees: the normal towards the next leg is its direction
            pieces.append(("arc", s, R * np.pi / 2, start + lengths[i] * u[i], u[i], n))
            s += R * np.pi / 2

    def evaluate(sv):
        sv = np.atleast_1d(sv)
        out = [np.zeros((len(sv), 4)) for _ in range(4)]
        for kind, s0, length, start, u1, n in pieces:
            on = (sv >= s0) & (sv <= s0 + length)
            q = (sv[on] - s0)[:, None]
            if kind == "line":
                vals = (start + q * u1, np.tile(u1, (len(q), 1)), 0 * q * u1, 0 * q * u1)
            else:
                c, sn = np.cos(q / R), np.sin(q / R)
                vals = (start + R * sn * u1 + R * (1 - c) * n, c * u1 + sn * n,
                        (c * n - sn * u1) / R, -(c * u1 + sn * n) / R**2)  # fmt: skip
            for o, v in zip(out, vals, strict=True):
                o[on, :3] = v
        return out

    breaks = np.cumsum([p[2] for p in pieces])[:-1]
    return evaluate, breaks, s


def timed(evaluate, length, law, T, n):
    """A path timed by a law into a PoseTrajectory with its chain-rule derivatives (phi 0)."""
    t = np.linspace(0.0, T, n)
    f, f1, f2, f3 = path_timing(law, t, T, False)
    x, x1, x2, x3 = evaluate(length * f)
    sd, sdd, sddd = (length * f1)[:, None], (length * f2)[:, None], (length * f3)[:, None]
    v, a = x1 * sd, x2 * sd**2 + x1 * sdd
    j = x3 * sd**3 + 3 * x2 * sd * sdd + x1 * sddd
    return PoseTrajectory(t, x, derivatives=(v, a, j))


def max_tick_step(tr):
    return float(np.abs(np.diff(tr.joints.psi_ddot, axis=0)).max())


# --------------------------------------------------------------------------- the path


def test_the_legs_are_straight_and_vertical():
    gate = adept_gate(samples=2001)
    path = pick_place_path(A, B, lift=GATE_LIFT, law="septic").geometry
    b = 0.0125  # the default blend: half the 25 mm lift
    x = gate.poses[:1001]
    up = (x[:, 2] <= A[2] + GATE_LIFT - b) & (np.arange(1001) < 500)  # the straight lift
    down = (x[:, 2] <= B[2] + GATE_LIFT - b) & (np.arange(1001) > 500)
    assert up.sum() > 100 and down.sum() > 100
    np.testing.assert_allclose(x[up, :2], np.tile(A[:2], (up.sum(), 1)), rtol=0, atol=1e-12)
    np.testing.assert_allclose(x[down, :2], np.tile(B[:2], (down.sum(), 1)), rtol=0, atol=1e-12)
    assert np.all(np.diff(x[up, 2]) > 0) and np.all(np.diff(x[down, 2]) < 0)
    # the traverse: every point of that piece on the line through the two tops, level
    s = np.linspace(path.breaks[2], path.breaks[3], 500)
    P, P1, P2, _ = path.evaluate(s)
    top1, top2 = A[:3] + GATE_LIFT * UP, B[:3] + GATE_LIFT * UP
    d = (top2 - top1) / np.linalg.norm(top2 - top1)
    off = (P - top1) - ((P - top1) @ d)[:, None] * d
    assert np.abs(off).max() <= 1e-12
    np.testing.assert_allclose(P1, np.tile(d, (500, 1)), atol=1e-15)
    assert np.abs(P2).max() == 0.0
    # the straight vertical legs are the lift and the descent less the blend
    np.testing.assert_allclose(path.breaks[1], GATE_LIFT - b, rtol=1e-15)
    np.testing.assert_allclose(path.length - path.breaks[-2], GATE_LIFT - b, rtol=1e-12)


def test_the_corners_are_g2_and_the_arc_control_is_not():
    path = pick_place_path(A, B, lift=GATE_LIFT).geometry
    mids = path.breaks[:-1][path.corner] + path.half[path.corner]
    jumps = junction_jumps(
        lambda s: [np.column_stack((p, np.zeros(len(s)))) for p in path.evaluate(s)],
        np.concatenate((path.breaks[1:-1], mids)),
    )
    # continuous at every junction (to the eps = 1e-9 m of the probe times kappa' ~ 1e4)
    assert np.abs(jumps[:, 0] - jumps[:, 1]).max() < 1e-4
    # the clothoid's middle: kappa = delta / Ls from both sides, nonzero (~150 1/m)
    kappa_mid = path.delta[path.corner] / path.half[path.corner]
    np.testing.assert_allclose(jumps[-2:], np.column_stack((kappa_mid, kappa_mid)), rtol=1e-6)
    assert kappa_mid.min() > 100.0
    # the same check on a circular-arc blend: the curvature steps from 0 to 1/R = 80 1/m
    evaluate, breaks, _ = arc_gate()
    arc = junction_jumps(evaluate, breaks)
    assert np.abs(arc[:, 0] - arc[:, 1]).max() == pytest.approx(80.0, rel=1e-9)


def test_the_corner_is_an_euler_spiral_by_exact_arc_length():
    path = pick_place_path(A, B, lift=GATE_LIFT).geometry
    k = int(np.argmax(path.corner))
    s0, Ls, delta = path.breaks[k], path.half[k], path.delta[k]
    sigma = np.linspace(0.0, 2 * Ls, 200001)
    P, P1, P2, P3 = path.evaluate(s0 + sigma)
    # unit speed, and the chord sum of a dense sampling is the parameter's length
    np.testing.assert_allclose(np.linalg.norm(P1, axis=1), 1.0, atol=1e-15)
    chords = np.linalg.norm(np.diff(P, axis=0), axis=1).sum()
    assert chords == pytest.approx(2 * Ls, rel=1e-10)
    # curvature linear in arc length, up and back down: delta min(sigma, 2 Ls - sigma) / Ls^2
    kappa = curvature(P1, P2)
    np.testing.assert_allclose(kappa, delta * np.minimum(sigma, 2 * Ls - sigma) / Ls**2,
                               rtol=1e-12, atol=1e-9)  # fmt: skip
    # the corner ends at V + b u2 on the traverse: b = 12.5 mm from the top of the lift
    V, d = A[:3] + GATE_LIFT * UP, (B[:3] - A[:3]) / np.linalg.norm(B[:3] - A[:3])
    np.testing.assert_allclose(P[-1], V + 0.0125 * d, atol=1e-15)
    np.testing.assert_allclose(P[0], V - 0.0125 * UP, atol=1e-15)
    # the middle on the bisector, the tangent there at 45 degrees
    m = P[100000] - V
    np.testing.assert_allclose(m / np.linalg.norm(m), (d - UP) / np.linalg.norm(d - UP), atol=1e-12)
    # closed-form derivatives against central differences in s (h = 1e-7 m: error ~h^2 P''')
    h = sigma[1] - sigma[0]
    inner = slice(1, -1)
    np.testing.assert_allclose((P[2:] - P[:-2]) / (2 * h), P1[inner], atol=1e-6)
    np.testing.assert_allclose((P1[2:] - P1[:-2]) / (2 * h), P2[inner], atol=1e-3)
    smooth = np.abs(sigma[1:-1] - Ls) > 2 * h  # P''' steps at the middle
    np.testing.assert_allclose(((P2[2:] - P2[:-2]) / (2 * h))[smooth], P3[inner][smooth],
                               rtol=1e-6, atol=1e-2)  # fmt: skip


# --------------------------------------------------------------------------- timing


@pytest.mark.parametrize("law", sorted(LAWS))
def test_rest_at_both_ends_and_at_the_turnaround(law):
    tr = pick_place(A, B, lift=GATE_LIFT, law=law, cycle_time=0.6, samples=601)
    for i in (0, -1):
        assert np.abs(tr.velocities[i]).max() == 0.0
        assert np.abs(tr.accelerations[i]).max() == 0.0
    jerk_end = np.abs(tr.jerks[[0, -1]]).max()
    if law == "septic":
        assert jerk_end == 0.0
    else:  # the quintic's jerk at rest is L sigma'''(0) / T^3 = 60 L / T^3 along the leg
        length = pick_place_path(A, B, lift=GATE_LIFT, law=law).length
        assert jerk_end == pytest.approx(60 * length / 0.6**3, rel=1e-12)
    np.testing.assert_allclose(tr.poses[0], A, atol=1e-15)
    np.testing.assert_allclose(tr.poses[-1], B, atol=1e-15)
    trip = pick_place(A, B, lift=GATE_LIFT, law=law, round_trip=True, cycle_time=1.2, samples=1201)
    np.testing.assert_allclose(trip.poses[600], B, atol=1e-15)
    assert trip.times[600] == pytest.approx(0.6, abs=1e-15)
    assert np.abs(trip.velocities[600]).max() < 1e-12
    assert np.abs(trip.accelerations[600]).max() < 1e-9
    np.testing.assert_allclose(trip.poses[::-1], trip.poses, atol=1e-15)  # the same path back
    np.testing.assert_allclose(trip.poses[:601], tr.poses, atol=1e-15)  # each leg T/2


@pytest.mark.parametrize("law", sorted(LAWS))
def test_exact_derivatives_against_central_differences(law):
    """Central differences of a densely sampled motion converge to the exact rates at O(h^2)
    (away from the path's junctions, where the jerk steps and the differences straddle it)."""
    path = pick_place_path(A, B, lift=GATE_LIFT, law=law)
    G = path.geometry
    junctions = np.concatenate((G.breaks[1:-1], G.breaks[:-1][G.corner] + G.half[G.corner]))
    errors = []
    for n in (4001, 8001):
        tr = pick_place(A, B, lift=GATE_LIFT, law=law, cycle_time=0.5, samples=n)
        h = tr.times[1] - tr.times[0]
        s = path.length * path_timing(law, tr.times, 0.5, False)[0]
        near = np.zeros(n - 2, dtype=bool)
        for sj in junctions:
            near |= (s[:-2] <= sj) & (s[2:] >= sj)
        keep = ~near
        row = []
        for f, df in ((tr.poses, tr.velocities), (tr.velocities, tr.accelerations),
                      (tr.accelerations, tr.jerks)):  # fmt: skip
            cd = (f[2:] - f[:-2]) / (2 * h)
            row.append(np.abs(cd - df[1:-1])[keep].max() / np.abs(df).max())
        errors.append(row)
    errors = np.array(errors)
    assert (errors[0] < [1e-5, 1e-4, 1e-3]).all(), errors
    assert (errors[0] / errors[1] > 3.5).all(), errors  # second order: 4 per halving


def test_joint_accelerations_have_no_step_and_the_arc_control_has_one():
    """The motor psi_ddot's largest change per tick halves when the period halves (it is
    continuous); on the G1 circular-arc gate it does not (it steps at the four junctions)."""
    end = B.copy()
    end[3] = 0.0  # no turn: the same poses as the arc control's but for the corners
    g2 = [max_tick_step(pick_place(A, end, lift=GATE_LIFT, cycle_time=0.5, samples=n))
          for n in (1001, 2001)]  # fmt: skip
    evaluate, _, length = arc_gate()
    g1 = [max_tick_step(timed(evaluate, length, "quintic", 0.5, n)) for n in (1001, 2001)]
    assert 1.8 < g2[0] / g2[1] < 2.2, g2
    assert g1[0] / g1[1] < 1.3, g1


def test_scheduled_setpoints_have_no_acceleration_step():
    from pmc_core import resample, schedule

    r = schedule(adept_gate(samples=1001), critical_points="auto")
    steps = [float(np.abs(np.diff(resample(r, period=p).psi_ddot, axis=0)).max())
             for p in (0.002, 0.001, 0.0005)]  # fmt: skip
    assert 1.6 < steps[0] / steps[1] < 2.3 and 1.7 < steps[1] / steps[2] < 2.3, steps


# --------------------------------------------------------------------------- phi


def test_phi_is_constant_on_the_vertical_legs_and_c2():
    path = pick_place_path(A, B, lift=GATE_LIFT, law="quintic")
    G = path.geometry
    s_a, s_b = G.breaks[1], G.breaks[-2]  # where the straight lift ends, the descent starts
    np.testing.assert_array_equal(path.phi.knots, [0.0, s_a, s_b, G.length])
    s = np.linspace(0.0, G.length, 5001)
    x, x1, x2, _ = path.evaluate(s)
    assert (x[s <= s_a, 3] == A[3]).all() and (x[s >= s_b, 3] == B[3]).all()
    assert np.all(np.diff(x[:, 3]) <= 0)  # monotone: 0 -> -pi, clockwise
    # the quintic smoothstep in s over [s_a, s_b], written out
    u = np.clip((s - s_a) / (s_b - s_a), 0, 1)
    np.testing.assert_allclose(x[:, 3], -np.pi * (10 * u**3 - 15 * u**4 + 6 * u**5), atol=1e-15)
    # its first two derivatives vanish at both knots (continuous with the constant legs)
    for knot in (s_a, s_b):
        _, d1, d2, _ = path.evaluate(np.array([knot - 1e-9, knot + 1e-9]))
        assert np.abs(d1[:, 3]).max() < 1e-12 and np.abs(d2[:, 3]).max() < 1e-5
    trip = adept_gate(samples=1001)
    assert np.abs(trip.poses[:, 3]).max() == pytest.approx(np.pi)


# --------------------------------------------------------------------------- waypoints


def test_two_waypoints_are_the_straight_line_of_the_law():
    p0, p1 = [0.2, 0.3, -0.45, 0.0], [0.3, 0.25, -0.42, 1.0]
    tr = waypoints([p0, p1], blend=0.01, cycle_time=0.4, samples=401)
    tau = np.linspace(0, 1, 401)
    f = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    d = np.subtract(p1, p0)
    np.testing.assert_allclose(tr.poses[:, :3], p0[:3] + f[:, None] * d[:3], atol=1e-15)
    np.testing.assert_allclose(tr.poses[:, 3], 1.0 * (10 * f**3 - 15 * f**4 + 6 * f**5), atol=1e-15)
    f1 = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / 0.4
    np.testing.assert_allclose(tr.velocities[:, :3], f1[:, None] * d[:3], atol=1e-14)
    # a third point on the line needs no rounding: the same positions
    mid = np.add(p0, p1) / 2
    mid[3] = 0.5
    tr3 = waypoints([p0, mid, p1], blend=0.01, cycle_time=0.4, samples=401)
    np.testing.assert_allclose(tr3.poses[:, :3], tr.poses[:, :3], atol=1e-15)
    G = waypoints_path([p0, mid, p1], blend=0.01).geometry
    assert not G.corner.any()
    np.testing.assert_allclose(G.stations[1], G.length / 2, rtol=1e-15)


def test_waypoints_blend_per_corner_and_phi_at_the_corners():
    pts = np.array([[0.2, 0.3, -0.45, 0.0], [0.2, 0.3, -0.40, 0.0], [0.3, 0.3, -0.40, 1.0],
                    [0.3, 0.2, -0.42, 1.0], [0.3, 0.2, -0.45, 2.0]])  # fmt: skip
    blends = [0.02, 0.01, 0.005]
    path = waypoints_path(pts, blend=blends)
    G = path.geometry
    assert G.corner.sum() == 3
    # each rounding starts and ends its blend from the vertex, along both legs
    corners = np.flatnonzero(G.corner)
    for i, (k, b) in enumerate(zip(corners, blends, strict=True)):
        V = pts[i + 1, :3]
        u1 = (V - pts[i, :3]) / np.linalg.norm(V - pts[i, :3])
        u2 = (pts[i + 2, :3] - V) / np.linalg.norm(pts[i + 2, :3] - V)
        P, _, P2, _ = G.evaluate(G.breaks[[k, k + 1]])
        np.testing.assert_allclose(P[0], V - b * u1, atol=1e-15)
        np.testing.assert_allclose(P[1], V + b * u2, atol=1e-15)
        np.testing.assert_allclose(P2, 0.0, atol=1e-12)  # curvature 0 where it meets a line
    # phi: each point's value at its corner's middle, constant between equal values
    x, *_ = path.evaluate(G.stations)
    np.testing.assert_allclose(x[:, 3], pts[:, 3], atol=1e-15)
    s = np.linspace(G.stations[0], G.stations[1], 100)
    assert (path.evaluate(s)[0][:, 3] == 0.0).all()
    s = np.linspace(0, G.length, 3001)
    phi = path.evaluate(s)[0][:, 3]
    assert np.all(np.diff(phi) >= 0) and phi.max() == 2.0  # no overshoot
    tr = waypoints(pts, blend=blends, cycle_time=1.0, law="septic")
    assert tr.analytic and np.abs(tr.jerks[[0, -1]]).max() == 0.0


# --------------------------------------------------------------------------- errors


GOOD = {"start": A, "end": B, "lift": GATE_LIFT, "cycle_time": 1.0}


@pytest.mark.parametrize(
    "change,exc,field,match",
    [
        ({"start": [-0.1, 0.3, -0.45, 0]}, UnreachablePoseError, "start", "start, limb 2: outside"),
        ({"end": [0.15, 0.36, 0.2, 0]}, UnreachablePoseError, "end", "end, limb .: assembly_mode"),
        ({"start": [0.2, 0.3, -0.45]}, DimensionError, "start", r"start: expected shape \(4,\)"),
        ({"end": [0.2, np.nan, -0.45, 0]}, TrajectoryError, "end", "end: NaN or inf"),
        ({"lift": -0.001}, TrajectoryError, "lift", "lift: must be a finite length >= 0"),
        ({"end_lift": -0.01}, TrajectoryError, "end_lift", "end_lift: must be a finite length"),
        ({"end": B + [0, 0, 0.03, 0]}, TrajectoryError, "lift", "default end_lift = .* is < 0"),
        ({"blend": 0.0}, TrajectoryError, "blend", "blend: must be finite and > 0"),
        ({"blend": 0.013}, TrajectoryError, "blend", "at most 0.0125 m"),
        ({"law": "cubic"}, ParameterError, "law", "law: expected one of 'quintic', 'septic'"),
        ({"cycle_time": 0.0}, TrajectoryError, "cycle_time", "cycle_time: must be finite"),
        ({"cycle_time": "1"}, TrajectoryError, "cycle_time", "got '1'"),
        ({"samples": 4}, TrajectoryError, "samples", "samples: must be an integer >= 5"),
        ({"samples": 10.5}, TrajectoryError, "samples", "samples: must be an integer"),
        ({"cos_beta_max": 1.5}, ParameterError, "cos_beta_max", "cos_beta_max: must be in"),
        ({"end": A + [0, 0, -0.02, 1]}, TrajectoryError, "end", "180° reversal"),
    ],
)
def test_pick_place_errors_name_their_argument(change, exc, field, match):
    with pytest.raises(exc, match=match) as info:
        pick_place(**{**GOOD, **change})
    assert info.value.field == field
    assert info.value.index is None


def test_a_path_that_leaves_the_workspace_names_s_the_pose_and_the_sample():
    start, end = [0.15, 0.36, -0.2, 0.0], [0.3, 0.3, -0.2, 0.0]  # both reachable; z = 0 is not
    with pytest.raises(UnreachablePathError) as info:
        pick_place(start, end, lift=0.3, cycle_time=1.0, samples=1001)
    e = info.value
    assert e.field == "path" and isinstance(e, UnreachablePoseError)
    with pytest.raises(UnreachablePoseError) as again:  # the pose itself fails the check so
        validate_poses(e.pose)
    assert (again.value.reason, again.value.limb) == (e.reason, e.limb)
    assert 0.0 < e.s < 0.5 and e.index is not None
    path = pick_place_path(start, end, lift=0.3)
    t = np.linspace(0, 1.0, 1001)
    s = path_timing("quintic", t, 1.0, False)[0]
    np.testing.assert_allclose(e.pose, path.evaluate(s[[e.index]] * path.length)[0][0], atol=1e-15)
    assert e.s == pytest.approx(s[e.index], rel=1e-15)
    detail = e.to_detail()
    assert detail["index"] == e.index and detail["s"] == e.s and detail["pose"] == e.pose
    assert f"path[{e.index}]" in str(e) and f"s = {e.s:.6g}" in str(e)
    assert np.max(np.abs(np.array(e.pose[:2]) - start[:2])) < 1e-12  # on the straight lift


P4 = [[0.2, 0.3, -0.45, 0], [0.2, 0.3, -0.40, 0], [0.3, 0.3, -0.40, 1], [0.3, 0.3, -0.45, 1]]


@pytest.mark.parametrize(
    "points,blend,exc,field,index,match",
    [
        (P4[:1], 0.01, TrajectoryError, "points", None, "expected 2 to 64 points, got 1"),
        ([P4[0], P4[1]] * 33, 0.01, TrajectoryError, "points", None, "got 66"),
        (np.zeros((3, 3)), 0.01, DimensionError, "points", None, r"\(P, 4\)"),
        ([P4[0], P4[1], P4[1], P4[3]], 0.01, TrajectoryError, "points", 2, "the same point"),
        ([P4[0], P4[1], P4[1][:3] + [2.0], P4[3]], 0.01, TrajectoryError, "points", 2,
         "turns phi without moving"),
        ([P4[0], P4[1], P4[0]], 0.01, TrajectoryError, "points", 1, "180° reversal"),
        ([P4[0], [-0.2, 0.3, -0.4, 0]], 0.01, UnreachablePoseError, "points", 1, "outside"),
        (P4, [0.01], TrajectoryError, "blend", None, "expected one number or 2"),
        (P4, [0.01, -1.0], TrajectoryError, "blend", 1, r"blend\[1\]: must be finite and > 0"),
        (P4, [0.01, 0.03], TrajectoryError, "blend", 1, r"blend\[1\]: 0.03 m does not fit at "
         r"points\[2\]: at most 0.025 m"),
        (P4, 0.026, TrajectoryError, "blend", None, r"at points\[1\]: at most 0.025 m"),
    ],
)  # fmt: skip
def test_waypoints_errors_name_the_point_or_the_blend(points, blend, exc, field, index, match):
    with pytest.raises(exc, match=match) as info:
        waypoints(points, blend=blend, cycle_time=1.0)
    assert info.value.field == field and info.value.index == index


def test_the_blend_limit_is_half_the_shorter_leg_and_is_the_default():
    default = pick_place_path(A, B, lift=GATE_LIFT).geometry
    exact = pick_place_path(A, B, lift=GATE_LIFT, blend=0.0125).geometry
    np.testing.assert_allclose(default.breaks, exact.breaks, rtol=1e-14)
    small = pick_place_path(A, B, lift=GATE_LIFT, blend=0.005).geometry
    assert small.breaks[1] == pytest.approx(GATE_LIFT - 0.005)
    # a higher descent: each corner's own limit (12.5 mm at the lift, 25 mm at the descent)
    low = B - [0, 0, 0.025, 0]
    G = pick_place_path(A, low, lift=GATE_LIFT).geometry
    np.testing.assert_allclose(G.length - G.breaks[-2], 0.025)  # end_lift 50 mm - 25 mm
    with pytest.raises(TrajectoryError, match="at most 0.0125 m"):
        pick_place_path(A, low, lift=GATE_LIFT, blend=0.02)
    # no lift: the (rising) traverse starts at the pick, one corner; phi turns from s = 0
    flat = pick_place_path(A, B, lift=0.0, end_lift=0.02)
    assert flat.geometry.corner.tolist() == [False, True, False]
    assert flat.geometry.u1[0][2] > 0
    assert flat.phi.knots.tolist()[:2] == [0.0, flat.geometry.breaks[2]]


# --------------------------------------------------------------------------- in process


def test_schedule_resample_and_axis_limits_take_a_motion_exactly():
    from pmc_core import check_axis_limits, motor_torques, resample, schedule

    gate = adept_gate(samples=801)
    fast = adept_gate(frequency=2.0, samples=801)  # the same motion built at T = 0.5 s
    r = schedule(gate, critical_points="auto", cycle_time=0.5)
    for name in ("psi_dot", "psi_ddot", "psi_dddot"):
        want = getattr(fast.joints, name)
        np.testing.assert_allclose(getattr(r.original, name), want, rtol=0,
                                   atol=1e-11 * np.abs(want).max())  # fmt: skip
    np.testing.assert_allclose(r.torque_original, motor_torques(fast), rtol=0, atol=1e-11)
    assert r.peaks["torque"].reduction > 0.2
    # the original motion rebuilt from the schedule is exact again (pose rates, limits)
    base = r.trajectory.with_times(r.original_times, check=False)
    assert base.analytic and not r.trajectory.analytic
    lim = check_axis_limits(r, which="original")
    np.testing.assert_allclose(lim.torque.peak, np.abs(motor_torques(fast)).max(axis=0), rtol=1e-11)
    # setpoints of the unscheduled motion at its own samples are its exact joints
    sp = resample(fast, samples=801)
    np.testing.assert_allclose(sp.psi_ddot, fast.joints.psi_ddot, rtol=0,
                               atol=1e-9 * np.abs(fast.joints.psi_ddot).max())  # fmt: skip


def test_toppra_comparison_and_minimum_cycle_time_of_a_motion():
    from pmc_core import compare_toppra, minimum_cycle_time

    gate = adept_gate(frequency=2.0, samples=401)
    cmp = compare_toppra(gate, gridpoints=80)
    assert cmp.methods["ct_auto"].status == "ok"
    assert cmp.methods["toppra_time_optimal"].status == "ok"
    assert cmp.methods["ct_auto"].duration == pytest.approx(0.5, rel=1e-9)
    mct = minimum_cycle_time(adept_gate(samples=401), toppra=False, max_iterations=30)
    T = mct.methods["unscheduled"].cycle_time
    assert 0.0 < T < 1.0
    # the motion built at that cycle time reaches a limit: the binding one at ratio 1
    again = adept_gate(frequency=1.0 / T, samples=401)
    from pmc_core import motor_torques

    ratio = max(np.abs(motor_torques(again)).max() / again.params.tau_max,
                np.abs(again.joints.psi_dot).max() / again.params.omega_max)  # fmt: skip
    assert ratio == pytest.approx(1.0, rel=1e-6)


def test_closed_loop_tracks_a_motion():
    from pmc_core import simulate_closed_loop

    gate = adept_gate(frequency=2.0, samples=401)
    r = simulate_closed_loop(gate, controller="lqr", control_rate=1000.0)
    assert r.status == "ok"
    assert float(np.max(r.position_error_mm)) < 1.0
