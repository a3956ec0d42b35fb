"""``POST /v1/compare/toppra`` (and its figure): request -> :func:`pmc_core.compare_toppra`
-> answer. toppra (and its matplotlib) load on the first comparison, not in every idle
worker."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from pmc_core.io.json import comparison_json

from ..schemas.compare import CompareToppraRequest
from ..store import RobotStore
from .common import (
    RequestRobot,
    build_meta,
    encode,
    library_points,
    optional_array,
    point_method,
    request_options,
    request_trajectory,
)

if TYPE_CHECKING:
    from pmc_core.topp import ToppraComparison

__all__ = ["compare_request", "encode_comparison", "run_compare"]


def compare_request(
    req: CompareToppraRequest,
    *,
    max_samples: int,
    store: RobotStore,
    started: float | None = None,
) -> tuple[ToppraComparison, RequestRobot]:
    """Validate and compare with the library's defaults for everything not given; the
    comparison and the robot it was computed for. ``compute_limit`` counts from ``started``
    (:func:`time.perf_counter` when the request arrived; default: now).

    Shared by ``/v1/compare/toppra`` and its ``/plot`` twin, so both answer the same
    comparison for the same body.
    """
    from pmc_core.topp import compare_toppra  # toppra loads here

    trajectory, robot = request_trajectory(req, max_samples=max_samples, store=store)
    params = robot.params
    # a spent compute_limit raises ComputeLimitError: 504 (core.errors)
    comparison = compare_toppra(
        trajectory,
        critical_points=library_points(req.critical_points),
        params=params,
        wrench=optional_array(req.wrench),
        cycle_time=req.cycle_time,
        torque_limit=req.torque_limit,
        velocity_limit=req.velocity_limit,
        gridpoints=req.gridpoints,
        compute_limit=req.compute_limit,
        discretization=req.discretization,
        basis=req.basis,
        gain=req.gain,
        max_jerk_ratio=req.max_jerk_ratio,
        max_iterations=req.max_iterations,
        started=started,
    )
    return comparison, robot


def run_compare(
    req: CompareToppraRequest,
    *,
    max_samples: int,
    store: RobotStore,
    started: float | None = None,
) -> bytes:
    """The comparison of :func:`compare_request`, encoded as the JSON answer with ``meta``;
    the budget counts from ``started`` (when the request arrived; default: now)."""
    started = time.perf_counter() if started is None else started
    r, robot = compare_request(req, max_samples=max_samples, store=store, started=started)
    answer = encode_comparison(r, req)
    points = req.critical_points
    options = request_options(
        req,
        critical_point_method=point_method(points),
        torque_limit=r.torque_limit.tolist(),
        velocity_limit=r.velocity_limit.tolist(),
    )
    answer["meta"] = build_meta(robot, options, started=started, method_ms=r.method_ms)
    return encode(answer)


def encode_comparison(r: ToppraComparison, req: CompareToppraRequest) -> dict[str, Any]:
    """The response of ``POST /v1/compare/toppra`` from the library's comparison."""
    return comparison_json(r, length_unit=req.units.length, angle_unit=req.units.angle)
