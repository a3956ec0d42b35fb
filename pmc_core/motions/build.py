"""Motions described by their points: a pick-and-place gate, a polyline of waypoints, and the
paper's literal Adept cycle, as analytic :class:`~pmc_core.trajectory.PoseTrajectory`
(docs/model.md section 8).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import COS_BETA_MAX, DEFAULT_LAW, FOREARM_SIN_MIN
from ..errors import TrajectoryError, UnreachablePathError, UnreachablePoseError
from ..kinematics import validate_poses
from ..kinematics.workspace import check_margins
from ..params import PMCParameters, or_default
from ..trajectory import PoseTrajectory
from .checks import (
    MIN_LEG,
    check_blends,
    check_law,
    check_length,
    check_points,
    check_pose,
    check_timing,
    is_real,
)
from .laws import path_timing
from .path import COLLINEAR_RAD, MotionPath, PhiProfile, blended_path, deflection

__all__ = ["GATE_START", "GATE_END", "GATE_LIFT", "pick_place_path", "waypoints_path"]
__all__ += ["pick_place", "waypoints", "adept_gate"]

Array = NDArray[np.float64]

#: The paper's Adept cycle as points (docs/model.md section 5): A, B = A + 0.300 (1, -1, 0)/√2
#: with the 180° clockwise turn, and the 25 mm lift.
GATE_START = (0.150, 0.150 + 0.300 / np.sqrt(2.0), -0.450, 0.0)
GATE_END = (0.150 + 0.300 / np.sqrt(2.0), 0.150 + 0.300 / np.sqrt(2.0) - 0.300 / np.sqrt(2.0),
            -0.450, -np.pi)  # fmt: skip
GATE_LIFT = 0.025

#: A corner within this of pi (rad) is a reversal, which no rounding can blend.
_REVERSAL_RAD = 1e-9


def _corner_plan(
    pts: Array,
    names: list[str],
    blends: Array | None,
    per_point: bool,
    reversal: Callable[[int], TrajectoryError],
) -> Array:
    """Check every interior point's corner (no reversal: ``reversal(i)`` is the error; the
    blend fits) and return the blends (the largest that fits where ``blends`` is ``None``).
    ``names[i]`` names point ``i`` in the messages."""
    seg = np.diff(pts, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    u = seg / lengths[:, None]
    out = np.zeros(len(pts) - 2)
    for i in range(1, len(pts) - 1):
        delta, _, _ = deflection(u[i - 1], u[i])
        if np.pi - delta < _REVERSAL_RAD:
            raise reversal(i)
        limit = 0.5 * min(lengths[i - 1], lengths[i])
        if blends is None or delta < COLLINEAR_RAD:
            out[i - 1] = limit
            continue
        b = float(blends[i - 1])
        if b > limit * (1.0 + 1e-12):
            name = f"blend[{i - 1}]" if per_point else "blend"
            raise TrajectoryError(
                f"{name}: {b:.6g} m does not fit at {names[i]}: at most {limit:.6g} m, half "
                f"the shorter of the legs meeting there ({lengths[i - 1]:.6g} m and "
                f"{lengths[i]:.6g} m)",
                field="blend",
                index=i - 1 if per_point else None,
            )
        out[i - 1] = min(b, limit)
    return out


def pick_place_path(
    start: ArrayLike,
    end: ArrayLike,
    *,
    lift: float,
    end_lift: float | None = None,
    blend: float | None = None,
    law: str = DEFAULT_LAW,
) -> MotionPath:
    """The path of :func:`pick_place` (its arguments, same checks but the workspace's)."""
    a, b = check_pose(start, "start"), check_pose(end, "end")
    h1 = check_length(lift, "lift")
    if end_lift is None:
        h2 = a[2] + h1 - b[2]
        if h2 < 0.0:
            raise TrajectoryError(
                f"lift: {h1:.6g} m takes start to z = {a[2] + h1:.6g} m, below end (z = "
                f"{b[2]:.6g} m), so the default end_lift = start_z + lift - end_z = {h2:.6g} m "
                f"is < 0: give lift >= {b[2] - a[2]:.6g} m or an end_lift",
                field="lift",
            )
    else:
        h2 = check_length(end_lift, "end_lift")
    check_law(law)
    up = np.array([0.0, 0.0, 1.0])
    cand = [(a[:3], "start"), (a[:3] + h1 * up, "the top of the lift (start + lift)")]
    cand += [(b[:3] + h2 * up, "the top of the descent (end + end_lift)"), (b[:3], "end")]
    pts, names, kept = [cand[0][0]], [cand[0][1]], [0]
    for c, (p, name) in enumerate(cand[1:], start=1):
        if np.linalg.norm(p - pts[-1]) >= MIN_LEG:
            pts.append(p)
            names.append(name)
            kept.append(c)
        elif c == 3 and len(pts) > 1:  # the end itself, not a top within MIN_LEG of it
            pts[-1], names[-1], kept[-1] = p, name, c
    if len(pts) < 2:
        raise TrajectoryError("end: at the position of start: there is no path", field="end")
    P = np.array(pts)
    blends, _ = check_blends(blend, len(P) - 2)

    def reversal(i: int) -> TrajectoryError:
        return TrajectoryError(
            f"end: straight below or above {names[i]}: the path would turn straight back "
            "there (a 180° reversal, no traverse), which no corner rounding can blend",
            field="end",
        )

    plan = _corner_plan(P, names, blends, False, reversal)
    geometry = blended_path(P, plan)
    # phi turns from where the straight lift ends (the rounding at its top starts) to where
    # the straight descent starts; a path with no traverse turns it all along
    L = geometry.length
    s_a = geometry.spans[kept.index(1), 0] if 1 in kept else 0.0
    s_b = geometry.spans[kept.index(2), 1] if 2 in kept else L
    if not s_a < s_b:
        s_a, s_b = 0.0, L
    knots = np.array([0.0, s_a, s_b, L])
    keep = np.concatenate(([True], np.diff(knots) > 0.0))
    phi = PhiProfile(knots[keep], np.array([a[3], a[3], b[3], b[3]])[keep], law)
    return MotionPath(geometry, phi)


def waypoints_path(
    points: ArrayLike, *, blend: float | ArrayLike | None, law: str = DEFAULT_LAW
) -> MotionPath:
    """The path of :func:`waypoints` (its arguments, same checks but the workspace's)."""
    x = check_points(points)
    check_law(law)
    blends, per_point = check_blends(blend, len(x) - 2)
    names = [f"points[{i}]" for i in range(len(x))]

    def reversal(i: int) -> TrajectoryError:
        return TrajectoryError(
            f"points[{i}]: the path turns straight back there (a 180° reversal), which no "
            "corner rounding can blend: the motion would have to stop; move a point aside",
            field="points",
            index=i,
        )

    plan = _corner_plan(x[:, :3], names, blends, per_point, reversal)
    geometry = blended_path(x[:, :3], plan)
    return MotionPath(geometry, PhiProfile(geometry.stations, x[:, 3].copy(), law))


def _reachable(
    poses: Array, fields: tuple[str, ...], P: PMCParameters, margins: dict[str, float]
) -> None:
    """The workspace check of pose arguments (one check of all: a call costs ~0.2 ms), the
    error of the first offending one naming its ``fields[i]`` alone."""
    try:
        validate_poses(
            poses,
            P,
            cos_beta_max=margins["cos_beta_max"],
            forearm_sin_min=margins["forearm_sin_min"],
        )
    except UnreachablePoseError as exc:
        detail = exc.message.split(": ", 2)[-1]
        field = fields[int(exc.index or 0)]
        raise UnreachablePoseError(None, exc.limb, exc.reason, detail, field) from None


def _sample(
    path: MotionPath,
    timing: tuple[str, float, int],
    round_trip: bool,
    P: PMCParameters,
    margins: dict[str, float],
) -> PoseTrajectory:
    """The path timed by the law, sampled uniformly in time, with its exact derivatives by the
    chain rule: ``v = x' s_dot``, ``a = x'' s_dot² + x' s_ddot``,
    ``j = x''' s_dot³ + 3 x'' s_dot s_ddot + x' s_dddot``; every sample checked."""
    law, T, n = timing
    t = np.linspace(0.0, T, n)
    L = path.length
    f, f1, f2, f3 = path_timing(law, t, T, round_trip)
    s = L * f
    sd, sdd, sddd = (L * f1)[:, None], (L * f2)[:, None], (L * f3)[:, None]
    x, x1, x2, x3 = path.evaluate(s)
    v = x1 * sd
    a = x2 * (sd * sd) + x1 * sdd
    j = x3 * (sd * sd * sd) + 3.0 * x2 * (sd * sdd) + x1 * sddd
    try:  # the trajectory's own workspace check: its elbows serve the limb motion later
        return PoseTrajectory(
            t, x, P, derivatives=(v, a, j),
            cos_beta_max=margins["cos_beta_max"], forearm_sin_min=margins["forearm_sin_min"],
        )  # fmt: skip
    except UnreachablePoseError as exc:
        i = int(exc.index or 0)
        detail = exc.message.split(": ", 2)[-1]
        pose = x[i].tolist()
        where = ", ".join(f"{c:.6g}" for c in pose)
        raise UnreachablePathError(
            i, exc.limb, exc.reason,
            f"the path leaves the workspace at s = {f[i]:.6g} of its length, pose [{where}] "
            f"(sample {i}, t = {t[i]:.6g} s): {detail}",
            s=float(f[i]), pose=pose,
        ) from None  # fmt: skip


def pick_place(
    start: ArrayLike,
    end: ArrayLike,
    *,
    lift: float,
    end_lift: float | None = None,
    blend: float | None = None,
    round_trip: bool = False,
    law: str = DEFAULT_LAW,
    cycle_time: float,
    samples: int = 1001,
    params: PMCParameters | None = None,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> PoseTrajectory:
    """A pick-and-place gate: straight up from ``start``, straight across, straight down to
    ``end``, the two corners rounded G2 (docs/model.md section 8).

    Parameters
    ----------
    start, end : array_like, shape (4,)
        Poses ``[xc, yc, zc, phi]`` (m, rad) of the pick and the place, in the workspace.
    lift : float
        Height of the straight lift above ``start`` (m), >= 0.
    end_lift : float, optional
        Height of the straight descent onto ``end`` (m), >= 0; default
        ``start_z + lift - end_z``, the one that makes the traverse level (it must be >= 0).
    blend : float, optional
        Distance from each corner along both legs where the rounding starts (m), > 0; at
        most half the shorter leg there (the default at each corner).
    round_trip : bool
        Out to ``end``, at rest there at ``T/2``, and back along the same path.
    law : {"quintic", "septic"}
        Timing law along the path, at rest at both ends (section 8.4); also the smoothstep
        of ``phi``.
    cycle_time : float
        ``T`` (s), the whole cycle (each leg ``T/2`` with ``round_trip``).
    samples : int
        Samples uniform in time, both ends included, >= 5.
    params : PMCParameters, optional
        Robot of the workspace check and of the trajectory.
    cos_beta_max, forearm_sin_min : float
        Singularity margins of the check (:func:`pmc_core.kinematics.validate_poses`).

    Returns
    -------
    PoseTrajectory
        With exact pose derivatives (:attr:`~pmc_core.trajectory.PoseTrajectory.analytic`):
        ``phi`` turns from ``start``'s to ``end``'s only above the straight vertical legs.

    Raises
    ------
    DimensionError, TrajectoryError, ParameterError
        Naming the argument: ``start``, ``end``, ``lift``, ``end_lift``, ``blend`` (with the
        limit that fits), ``law``, ``cycle_time``, ``samples``, a margin.
    UnreachablePoseError
        ``start`` or ``end`` outside the workspace or in the other assembly mode (the reason).
    UnreachablePathError
        A sample of the path leaves it: its index, the path fraction ``s`` and the pose.
    """
    timing = check_timing(law, cycle_time, samples)
    check_margins(cos_beta_max, forearm_sin_min)
    margins = {"cos_beta_max": cos_beta_max, "forearm_sin_min": forearm_sin_min}
    P = or_default(params)
    a, b = check_pose(start, "start"), check_pose(end, "end")
    _reachable(np.stack((a, b)), ("start", "end"), P, margins)
    path = pick_place_path(a, b, lift=lift, end_lift=end_lift, blend=blend, law=law)
    return _sample(path, timing, bool(round_trip), P, margins)


def waypoints(
    points: ArrayLike,
    *,
    blend: float | ArrayLike | None,
    law: str = DEFAULT_LAW,
    cycle_time: float,
    samples: int = 1001,
    params: PMCParameters | None = None,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> PoseTrajectory:
    """A motion through waypoints: straight segments, each corner rounded G2 (docs/model.md
    section 8).

    Parameters
    ----------
    points : array_like, shape (P, 4)
        2 to 64 poses ``[xc, yc, zc, phi]`` (m, rad), consecutive positions distinct.
    blend : float or array_like (P - 2,) or None
        Distance from each interior point along both its segments where the rounding starts
        (m), > 0, one for all or one per interior point; at most half the shorter segment
        there. ``None``: that half at every corner. Ignored at a point on the line of its
        neighbours (no rounding needed).
    law, cycle_time, samples, params, cos_beta_max, forearm_sin_min
        As :func:`pick_place`; at rest at the first and the last point only.

    Returns
    -------
    PoseTrajectory
        Analytic; ``phi`` goes from each point's value to the next one's by the law's
        smoothstep in arc length, between the middles of their corners.

    Raises
    ------
    DimensionError, TrajectoryError, ParameterError
        ``points`` (fewer than 2 or more than 64, NaN, two consecutive at one position: the
        index of the second; a reversal), ``blend`` (the limit that fits), ``law``,
        ``cycle_time``, ``samples``, a margin.
    UnreachablePoseError
        ``points`` with the index of the first outside the workspace, and the reason.
    UnreachablePathError
        As :func:`pick_place`.
    """
    timing = check_timing(law, cycle_time, samples)
    check_margins(cos_beta_max, forearm_sin_min)
    margins = {"cos_beta_max": cos_beta_max, "forearm_sin_min": forearm_sin_min}
    P = or_default(params)
    x = check_points(points)
    validate_poses(x, P, field="points", **margins)
    path = waypoints_path(x, blend=blend, law=law)
    return _sample(path, timing, False, P, margins)


def adept_gate(
    frequency: float = 1.0,
    samples: int = 1001,
    *,
    law: str = "septic",
    blend: float | None = None,
    params: PMCParameters | None = None,
) -> PoseTrajectory:
    """The paper's Adept cycle read literally (docs/model.md sections 5, 8.7): 25 mm straight up,
    300 mm straight across with the 180° turn, 25 mm straight down, and back.

    ``pick_place(GATE_START, GATE_END, lift=0.025, round_trip=True, cycle_time=1/frequency)``
    with the 4-5-6-7 law of :func:`~pmc_core.trajectory.adept_cycle` by default, so that the
    two differ only by the path. ``frequency`` in Hz, > 0.
    """
    if not (is_real(frequency) and np.isfinite(frequency) and frequency > 0):
        raise TrajectoryError(f"frequency: must be > 0, got {frequency!r}", field="frequency")
    return pick_place(
        GATE_START, GATE_END, lift=GATE_LIFT, blend=blend, round_trip=True, law=law,
        cycle_time=1.0 / frequency, samples=samples, params=params,
    )  # fmt: skip
