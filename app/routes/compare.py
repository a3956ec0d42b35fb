"""``POST /v1/compare/toppra``: C_t and TOPP-RA on the same path, and the peak-torque bound."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from fastapi import APIRouter
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.errors import ApiError
from ..core.routing import FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.compare import CompareToppraRequest, CompareToppraResponse
from ..service import ANGLE_TO_RAD, _check_size, _robot, build_trajectory, encode

if TYPE_CHECKING:
    from pmc_core import PMCParameters, PoseTrajectory
    from pmc_core.topp import MethodResult, ToppraComparison

__all__ = ["compare_request", "router", "run_compare"]

router = APIRouter(tags=["comparison"], route_class=FastJSONRoute)


def _method(m: MethodResult, angle: float) -> dict[str, Any]:
    out: dict[str, Any] = {
        "status": m.status,
        "message": m.message,
        "duration": m.duration,
        "peak_torque_dense": m.peak_torque_dense,
        "peak_torque_grid": m.peak_torque_grid,
        "peak_speed": None if m.peak_speed is None else m.peak_speed * angle,
        "peak_jerk": None if m.peak_jerk is None else m.peak_jerk * angle,
        "compute_ms": m.compute_ms,
        "value": m.value,
        "optimal_duration": m.optimal_duration,
        "limit_exceedance": m.limit_exceedance,
        "dense_over_grid": m.dense_over_grid,
        "within_limits": m.within_limits,
        "critical_points": m.extra.get("critical_points"),
        "segment_durations": m.extra.get("segment_durations"),
    }
    return out


def compare_request(
    req: CompareToppraRequest, *, max_samples: int
) -> tuple[ToppraComparison, PoseTrajectory, PMCParameters]:
    """Validate and compare with the library's defaults for everything not given.

    Shared by ``/v1/compare/toppra`` and its ``/plot`` twin, so both answer the same
    comparison for the same body. Returns the comparison, the trajectory and the robot.
    """
    # imported here: toppra (and its matplotlib) load on the first comparison, not in every
    # idle worker
    from pmc_core.topp import ComputeLimitError, compare_toppra

    _check_size(len(req.trajectory.times), len(req.trajectory.poses), max_samples)
    params = _robot(req)
    trajectory = build_trajectory(req, params)
    points: Any = req.critical_points
    if not isinstance(points, str):
        points = [(p.t, p.A, p.B) for p in points]
    wrench = None if req.wrench is None else np.asarray(req.wrench, dtype=float)
    try:
        r = compare_toppra(
            trajectory,
            critical_points=points,
            params=params,
            wrench=wrench,
            cycle_time=req.cycle_time,
            torque_limit=req.torque_limit,
            velocity_limit=req.velocity_limit,
            gridpoints=req.gridpoints,
            compute_limit=req.compute_limit,
            discretization=req.discretization,
            basis=req.basis,
            gain=req.gain,
            max_jerk_ratio=req.max_jerk_ratio,
        )
    except ComputeLimitError as exc:
        raise ApiError(504, exc.code, exc.message, exc.to_detail()) from exc
    return r, trajectory, params


def run_compare(req: CompareToppraRequest, *, max_samples: int) -> bytes:
    """The comparison of :func:`compare_request`, encoded as the JSON answer."""
    r, _, _ = compare_request(req, max_samples=max_samples)
    angle = 1.0 / ANGLE_TO_RAD[req.units.angle]
    return encode(
        {
            "cycle_time": r.cycle_time,
            "torque_limit": r.torque_limit,
            "velocity_limit": r.velocity_limit,
            "gridpoints": r.gridpoints,
            "segments": [list(s) for s in r.segments],
            "ct_auto_over_bound": r.ct_auto_over_bound,
            "friction": r.friction,
            "discretization": r.discretization,
            "compute_ms": r.compute_ms,
            "methods": {k: _method(m, angle) for k, m in r.methods.items()},
            "units": req.units.model_dump(),
        }
    )


@router.post(
    "/compare/toppra",
    operation_id="compare_toppra",
    summary="Compare C_t with TOPP-RA on the same path and bound the peak torque",
    response_model=CompareToppraResponse,
    responses={
        413: {"model": ErrorBody, "description": "body or sample count over the limit"},
        422: {"model": ErrorBody, "description": "invalid trajectory, pose or option"},
        504: {"model": ErrorBody, "description": "the compute budget (compute_limit) ran out"},
    },
)
async def compare_toppra_route(body: CompareToppraRequest, settings: SettingsDep) -> Response:
    """Re-time the trajectory's pose path by C_t (auto and given points) and by TOPP-RA
    (time-optimal, and at the cycle time with TOPPRAsd) under the same 11-body dynamics and
    motor limits, and find the smallest peak motor torque any re-timing can have at the cycle
    time. Infeasible limits, unreachable durations and solver failures are entries with a
    ``status``, not errors; a spent compute budget answers 504.
    """
    content = await run_in_threadpool(run_compare, body, max_samples=settings.max_samples)
    return Response(content, media_type="application/json")
