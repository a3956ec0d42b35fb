"""``POST /v1/simulate``: request -> :func:`pmc_core.control.simulate_closed_loop` -> answer.
scipy.signal loads on the first simulation, not in every idle worker."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from pmc_core import PMCParameters, PoseTrajectory, adept_cycle
from pmc_core.defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from pmc_core.io.json import simulation_json

from ..core.errors import ApiError
from ..schemas.simulate import SimulateRequest
from ..store import RobotStore
from .common import (
    build_meta,
    build_trajectory,
    check_samples,
    encode,
    optional_array,
    request_options,
    resolve_robot,
    trajectory_samples,
)
from .motion import build_motion, motion_samples

if TYPE_CHECKING:
    from pmc_core.control import SimulationResult

__all__ = ["MAX_SIMULATION_STEPS", "encode_simulation", "run_simulate"]

#: Most controller samples (duration x control_rate) one request may simulate (~1 ms each).
MAX_SIMULATION_STEPS = 20_000


def _motion(
    req: SimulateRequest, plant: PMCParameters, max_samples: int
) -> tuple[PoseTrajectory, float | None, Any]:
    if req.adept is not None:
        check_samples({"adept.samples": req.adept.samples}, max_samples)
        from pmc_core.control import adept_design_pose

        tr = adept_cycle(req.adept.frequency, req.adept.samples, params=plant)
        return tr, req.adept.frequency, adept_design_pose()
    if req.motion is not None:
        check_samples(motion_samples(req.motion), max_samples)
        motion = build_motion(
            req.motion, req.units, plant, req.cycle_time,
            cos_beta_max=COS_BETA_MAX, forearm_sin_min=FOREARM_SIN_MIN,
        )  # fmt: skip
        return motion, None, None
    assert req.trajectory is not None
    check_samples(trajectory_samples(req.trajectory), max_samples)
    return build_trajectory(req.trajectory, req.units, plant), None, None


def run_simulate(
    req: SimulateRequest, *, max_samples: int, store: RobotStore, summary: bool
) -> bytes:
    """Build the motion, run :func:`pmc_core.control.simulate_closed_loop`, encode."""
    from pmc_core.control import simulate_closed_loop  # scipy.signal loads on first use

    started = time.perf_counter()
    robot = resolve_robot(req.robot, None, store)
    plant = robot.params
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

    res = simulate_closed_loop(
        traj,
        controller=req.controller,
        params=plant,
        unknown_payload=req.mismatch.payload,
        velocity_scheduling=req.velocity_scheduling,
        frequency=req.frequency if req.frequency is not None else f_adept,
        pose=optional_array(req.pose) if req.pose is not None else pose,
        Q=optional_array(req.Q),
        R=optional_array(req.R),
        N=optional_array(req.N),
        observer_poles=optional_array(req.observer_poles),
        observer_factor=req.observer_factor,
        observer_initial_error=optional_array(req.observer_initial_error),
        pid_bandwidth=req.pid_bandwidth,
        control_rate=req.control_rate,
        plant_substeps=req.plant_substeps,
        tau_max=req.tau_max,
        encoder_counts=req.noise.encoder_counts,
        noise_std=req.noise.std,
        seed=req.noise.seed,
    )
    answer = encode_simulation(res, req, summary=summary)
    options = request_options(
        req,
        frequency=req.frequency if req.frequency is not None else f_adept,
        tau_max=req.tau_max if req.tau_max is not None else plant.tau_max,
    )
    answer["meta"] = build_meta(robot, options, started=started)
    return encode(answer)


def encode_simulation(
    res: SimulationResult, req: SimulateRequest, *, summary: bool
) -> dict[str, Any]:
    """The response of ``POST /v1/simulate`` from the library's result: the summary and,
    unless ``summary``, the time series decimated to ``req.max_points`` samples."""
    return simulation_json(res, summary=summary, max_points=req.max_points)
