"""``POST /v1/simulate``: closed-loop simulation of the PMC under PID or LQR (issue 6)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from fastapi import APIRouter, Query
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from pmc_core import PMCParameters, PoseTrajectory, adept_cycle

from ..core.deps import SettingsDep
from ..core.errors import ApiError
from ..core.routing import FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.simulate import SimulateRequest, SimulateResponse
from ..service import ANGLE_TO_RAD, LENGTH_TO_M, encode

router = APIRouter(tags=["control"], route_class=FastJSONRoute)

#: Most controller samples (duration x control_rate) one request may simulate (~1 ms each).
MAX_SIMULATION_STEPS = 20_000

_SERIES = (
    "time",
    "desired_poses",
    "actual_poses",
    "desired_psi",
    "actual_psi",
    "torques",
    "position_error_mm",
    "orientation_error_mrad",
    "normalized_error",
    "observer_error",
)


def _motion(
    req: SimulateRequest, plant: PMCParameters, max_samples: int
) -> tuple[PoseTrajectory, float | None, Any]:
    if req.adept is not None:
        if req.adept.samples > max_samples:
            raise ApiError(
                413,
                "too_many_samples",
                f"adept.samples: {req.adept.samples} is more than this service's "
                f"limit of {max_samples}",
                {"field": "adept.samples"},
            )
        from pmc_core.control import adept_design_pose

        tr = adept_cycle(req.adept.frequency, req.adept.samples, params=plant)
        return tr, req.adept.frequency, adept_design_pose()
    assert req.trajectory is not None
    n = max(len(req.trajectory.times), len(req.trajectory.poses))
    if n > max_samples:
        raise ApiError(
            413,
            "too_many_samples",
            f"trajectory: {n} samples, more than this service's limit of {max_samples}",
            {"field": "trajectory.times"},
        )
    poses = np.asarray(req.trajectory.poses, dtype=float).reshape(-1, 4)
    lf, af = LENGTH_TO_M[req.units.length], ANGLE_TO_RAD[req.units.angle]
    poses = poses * np.array([lf, lf, lf, af])
    return PoseTrajectory(req.trajectory.times, poses, plant), None, None


def run_simulate(req: SimulateRequest, *, max_samples: int, summary: bool) -> bytes:
    """Build the motion, run :func:`pmc_core.control.simulate_closed_loop`, encode."""
    from pmc_core.control import simulate_closed_loop  # scipy.signal loads on first use

    plant = PMCParameters.from_dict(req.robot) if req.robot else PMCParameters()
    traj, f_adept, pose = _motion(req, plant, max_samples)
    steps = traj.duration * req.control_rate
    if steps > MAX_SIMULATION_STEPS:
        raise ApiError(
            422,
            "too_many_steps",
            f"control_rate: {req.control_rate:g} Hz over {traj.duration:g} s is {steps:.0f} "
            f"controller samples, more than this service's limit of {MAX_SIMULATION_STEPS}",
            {"field": "control_rate", "steps": int(steps), "max_steps": MAX_SIMULATION_STEPS},
        )

    def arr(m: Any) -> Any:
        return None if m is None else np.asarray(m, dtype=float)

    res = simulate_closed_loop(
        traj,
        controller=req.controller,
        params=plant,
        unknown_payload=req.mismatch.payload,
        velocity_scheduling=req.velocity_scheduling,
        frequency=req.frequency if req.frequency is not None else f_adept,
        pose=arr(req.pose) if req.pose is not None else pose,
        Q=arr(req.Q),
        R=arr(req.R),
        N=arr(req.N),
        observer_poles=arr(req.observer_poles),
        observer_factor=req.observer_factor,
        observer_initial_error=arr(req.observer_initial_error),
        pid_bandwidth=req.pid_bandwidth,
        control_rate=req.control_rate,
        plant_substeps=req.plant_substeps,
        tau_max=req.tau_max,
        encoder_counts=req.noise.encoder_counts,
        noise_std=req.noise.std,
        seed=req.noise.seed,
    )
    body: dict[str, Any] = {"summary": res.summary()}
    if not summary:
        k = res.time.shape[0]
        idx = np.unique(np.linspace(0, k - 1, min(k, req.max_points)).round().astype(int))
        body["series"] = {
            name: (
                None
                if getattr(res, name) is None
                else np.ascontiguousarray(getattr(res, name)[idx])
            )
            for name in _SERIES
        }
    return encode(body)


@router.post(
    "/simulate",
    operation_id="simulate_closed_loop",
    summary="Simulate the closed loop (PID or normalised-variable LQR) on the 11-body model",
    response_model=SimulateResponse,
    responses={
        413: {"model": ErrorBody, "description": "sample count over the limit"},
        422: {
            "model": ErrorBody,
            "description": "invalid motion, weights or option, or too many controller samples",
        },
    },
)
async def simulate(
    body: SimulateRequest,
    settings: SettingsDep,
    include: Annotated[
        Literal["full", "summary"],
        Query(description="'summary': only the scalars, no time series"),
    ] = "full",
) -> Response:
    """Track the desired motion with the sampled controller (zero-order hold, torque
    saturation, optional encoder quantisation, seeded noise and unknown payload) on the full
    11-body forward dynamics; answer the peaks and tracking errors and, unless
    ``include=summary``, decimated time series. A run whose plant leaves the workspace
    answers 200 with ``summary.status`` saying so."""
    content = await run_in_threadpool(
        run_simulate, body, max_samples=settings.max_samples, summary=include == "summary"
    )
    return Response(content, media_type="application/json")
