"""The one JSON encoding of every result: what the service answers and the CLI writes.

Each function turns a library result into plain containers (dict, list, float, int, str, bool,
``None``) and numpy arrays, with the field names of the service's answers. No wall-clock time
is encoded: an answer's numbers are the same on an idle and on a loaded machine (the service
puts the timings, e.g. :attr:`~pmc_core.topp.ToppraComparison.method_ms`, in its ``meta``).
Quantities are SI;
angles (motor angles and their rates, pose angles) are in ``angle_unit``. The service adds
only its envelope (the request's own poses echoed back) and encodes with orjson; the CLI
turns the arrays into lists (:func:`plain`) and writes with :mod:`json`.
"""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..identification.estimate import Identification
from ..identification.regressor import BASE_UNITS
from ..params import DEFAULT_PARAMETERS, PMCParameters
from ..scheduling.measures import LimitCheck, Limits, OptimizerInfo, PeakStats, RmsStats
from ..scheduling.result import ScheduleResult
from ..units import pose_scale

if TYPE_CHECKING:  # pragma: no cover (their packages load scipy.signal, casadi, toppra)
    from ..control.closed_loop import SimulationResult
    from ..scheduling.minimum import CycleTimeEntry, MinimumCycleTime
    from ..topp.result import MethodResult, ToppraComparison
    from ..trajectory import PoseTrajectory

__all__ = [
    "SIMULATION_SERIES",
    "comparison_json",
    "cycle_time_json",
    "identification_json",
    "profile_body",
    "optimizer_json",
    "plain",
    "schedule_json",
    "simulation_json",
    "simulation_summary",
    "trajectory_json",
]

Array = NDArray[np.float64]

#: Time series of a closed-loop answer, in this order.
SIMULATION_SERIES = (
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
#: Fields of :class:`OptimizerInfo` that only one form (or a solved candidate) has.
_OPTIONAL_OPTIMIZER = ("coefficients", "knots", "degree", "critical_points", "peak", "jerk_ratio")


def _per_angle(angle_unit: str) -> float:
    """Factor from radians to ``angle_unit`` (checked)."""
    return 1.0 / float(pose_scale("m", angle_unit)[3])


def _units(length_unit: str, angle_unit: str) -> dict[str, str]:
    pose_scale(length_unit, angle_unit)  # names the bad one
    return {"length": length_unit, "angle": angle_unit}


def _peak(stats: PeakStats, scale: float) -> dict[str, Any]:
    return {
        "original": stats.original * scale,
        "scheduled": stats.scheduled * scale,
        "reduction": float(stats.reduction),
    }


def _rms(stats: RmsStats, scale: float) -> dict[str, Any]:
    return {"original": stats.original * scale, "scheduled": stats.scheduled * scale}


def _check(c: LimitCheck, a: float) -> dict[str, Any]:
    out: dict[str, Any] = {
        "peak_speed": c.peak_speed * a,
        "speed_ok": c.speed_ok,
        "speed_exceedance": c.speed_exceedance,
    }
    if c.peak_torque is not None:  # no torques on the acceleration basis
        out.update(
            peak_torque=c.peak_torque, torque_ok=c.torque_ok, torque_exceedance=c.torque_exceedance
        )
    out["ok"] = c.ok
    return out


def _limits(limits: Limits, a: float) -> dict[str, Any]:
    return {
        "tau_max": limits.tau_max,
        "omega_max": limits.omega_max * a,
        "original": _check(limits.original, a),
        "scheduled": _check(limits.scheduled, a),
    }


def optimizer_json(info: OptimizerInfo) -> dict[str, Any]:
    """The optimiser's report; the fields of the other form are left out."""
    out = asdict(info)
    out["ct_bounds"] = list(info.ct_bounds)
    for name in _OPTIONAL_OPTIMIZER:
        if out[name] is None:
            del out[name]
    return out


def schedule_json(
    result: ScheduleResult,
    *,
    summary: bool = False,
    length_unit: str = "m",
    angle_unit: str = "rad",
    poses: Any = None,
) -> dict[str, Any]:
    """The answer of ``POST /v1/schedule`` for ``result``.

    ``summary``: only cycle time, critical points, peaks, limits, status (and the optimiser's
    report); else also the grid, ``C_t``, the scheduled poses (``poses`` as given, e.g. the
    request's own, else the result's in ``length_unit`` and ``angle_unit``), the motor
    profiles after and before scheduling (``joints`` on ``times``, ``joints_original`` on
    ``times_original``: the same poses, each on its own grid), torques and RMS.
    """
    a = _per_angle(angle_unit)
    body: dict[str, Any] = {
        "cycle_time": result.cycle_time,
        "basis": result.basis,
        "critical_points": [{"t": t, "A": A, "B": B} for t, A, B in result.critical_points],
        "peaks": {
            name: _peak(stats, a if name == "acceleration" else 1.0)
            for name, stats in result.peaks.items()
        },
        "limits": _limits(result.limits, a),
        "status": str(result.status),
        "message": result.message,
        "units": _units(length_unit, angle_unit),
    }
    if result.optimizer is not None:
        body["optimizer"] = optimizer_json(result.optimizer)
    if summary:
        return body
    J, O = result.scheduled, result.original
    if poses is None:
        poses = result.trajectory.poses
        if (length_unit, angle_unit) != ("m", "rad"):
            poses = poses / pose_scale(length_unit, angle_unit)
    body.update(
        times=result.times,
        ct=result.ct,
        trajectory={"times": result.times, "poses": poses},
        joints={"psi": J.psi * a, "psi_dot": J.psi_dot * a, "psi_ddot": J.psi_ddot * a},
        times_original=result.original_times,
        joints_original={"psi": O.psi * a, "psi_dot": O.psi_dot * a, "psi_ddot": O.psi_ddot * a},
        torque=result.torque_scheduled,
        torque_original=result.torque_original,
        rms={
            name: _rms(stats, a if name == "acceleration" else 1.0)
            for name, stats in result.rms.items()
        },
    )
    return body


def _method(m: MethodResult, a: float) -> dict[str, Any]:
    return {
        "status": str(m.status),
        "message": m.message,
        "duration": m.duration,
        "peak_torque_dense": m.peak_torque_dense,
        "peak_torque_grid": m.peak_torque_grid,
        "peak_speed": None if m.peak_speed is None else m.peak_speed * a,
        "peak_jerk": None if m.peak_jerk is None else m.peak_jerk * a,
        "value": m.value,
        "optimal_duration": m.optimal_duration,
        "limit_exceedance": m.limit_exceedance,
        "dense_over_grid": m.dense_over_grid,
        "within_limits": m.within_limits,
        "critical_points": m.critical_points,
        "segment_durations": m.segment_durations,
    }


def comparison_json(
    cmp: ToppraComparison, *, length_unit: str = "m", angle_unit: str = "rad"
) -> dict[str, Any]:
    """The answer of ``POST /v1/compare/toppra`` for ``cmp`` (speeds and jerks per
    ``angle_unit``; limits as given, in SI); without timings (``cmp.method_ms`` and
    ``cmp.compute_ms`` are the caller's to report, e.g. in the service's ``meta``)."""
    a = _per_angle(angle_unit)
    return {
        "cycle_time": cmp.cycle_time,
        "torque_limit": cmp.torque_limit,
        "velocity_limit": cmp.velocity_limit,
        "gridpoints": cmp.gridpoints,
        "segments": [list(s) for s in cmp.segments],
        "ct_auto_over_bound": cmp.ct_auto_over_bound,
        "friction": cmp.friction,
        "discretization": cmp.discretization,
        "methods": {k: _method(m, a) for k, m in cmp.methods.items()},
        "units": _units(length_unit, angle_unit),
    }


def _entry(e: CycleTimeEntry, a: float) -> dict[str, Any]:
    return {
        "status": str(e.status),
        "message": e.message,
        "cycle_time": e.cycle_time,
        "frequency": e.frequency,
        "peak_torque": e.peak_torque,
        "peak_speed": None if e.peak_speed is None else e.peak_speed * a,
        "binding": e.binding,
        "within_limits": e.within_limits,
    }


def cycle_time_json(
    mct: MinimumCycleTime, *, length_unit: str = "m", angle_unit: str = "rad"
) -> dict[str, Any]:
    """The answer of ``POST /v1/cycle-time/minimum`` for ``mct``."""
    a = _per_angle(angle_unit)
    return {
        "methods": {k: _entry(e, a) for k, e in mct.methods.items()},
        "torque_limit": mct.torque_limit,
        "velocity_limit": mct.velocity_limit,
        "units": _units(length_unit, angle_unit),
    }


def simulation_summary(res: SimulationResult) -> dict[str, Any]:
    """The scalars of a closed-loop run and its per-motor peaks (the answer's ``summary``)."""
    return {
        "controller": res.controller,
        "velocity_scheduling": res.velocity_scheduling,
        "frequency": res.frequency,
        "control_rate": res.control_rate,
        "duration": float(res.time[-1] - res.time[0]) if res.time.size else 0.0,
        "samples": int(res.time.size),
        "max_torque": res.max_torque.tolist(),
        "max_torque_demand": res.max_torque_demand.tolist(),
        "tau_max": res.tau_max,
        "saturation_fraction": res.saturation_fraction,
        "max_position_error_mm": res.max_position_error_mm,
        "rms_position_error_mm": res.rms_position_error_mm,
        "max_orientation_error_mrad": res.max_orientation_error_mrad,
        "rms_orientation_error_mrad": res.rms_orientation_error_mrad,
        "max_normalized_error": float(np.abs(res.normalized_error).max()),
        "max_observer_error": (
            None if res.observer_error is None else float(np.abs(res.observer_error).max())
        ),
        "status": str(res.status),
        "message": res.message,
    }


def trajectory_json(
    trajectory: PoseTrajectory, *, length_unit: str = "m", angle_unit: str = "rad"
) -> dict[str, Any]:
    """A trajectory as a ``POST /v1/schedule`` body takes it (``GET /v1/trajectories/adept``'s
    answer): times (s) and poses in ``length_unit`` and ``angle_unit``, with the units."""
    poses = trajectory.poses
    if (length_unit, angle_unit) != ("m", "rad"):
        poses = poses / pose_scale(length_unit, angle_unit)
    return {
        "trajectory": {"times": trajectory.times, "poses": poses},
        "units": _units(length_unit, angle_unit),
    }


def simulation_json(
    res: SimulationResult, *, summary: bool = False, max_points: int | None = None
) -> dict[str, Any]:
    """The answer of ``POST /v1/simulate`` for ``res``: its scalars, and (unless ``summary``)
    each time series of :data:`SIMULATION_SERIES` at ``max_points`` evenly spaced samples
    at most (all of them for ``None``)."""
    body: dict[str, Any] = {"summary": simulation_summary(res)}
    if summary:
        return body
    k = res.time.shape[0]
    m = k if max_points is None else min(k, max_points)
    idx = np.unique(np.linspace(0, k - 1, m).round().astype(int))
    body["series"] = {
        name: None if getattr(res, name) is None else np.ascontiguousarray(getattr(res, name)[idx])
        for name in SIMULATION_SERIES
    }
    return body


def identification_json(result: Identification) -> dict[str, Any]:
    """An :class:`~pmc_core.identification.Identification`: each base parameter with its
    value, standard error and unit, the fit's figures, what the log cannot tell apart and the
    full parameter set (SI)."""
    return {
        "status": result.status.value,
        "message": result.message,
        "base": {
            k: {"value": v, "std_error": result.std_errors[k], "unit": BASE_UNITS[k]}
            for k, v in result.base.items()
        },
        "condition_number": _finite_or_none(result.condition_number),
        "residual_rms": result.residual_rms,
        "weights": result.weights,
        "unidentifiable": dict(result.unidentifiable),
        "parameters": result.parameters.to_dict(),
        "cutoff_hz": result.cutoff_hz,
        "period": result.period,
        "samples": result.samples,
    }


def profile_body(
    params: PMCParameters, description: str, defaults: PMCParameters = DEFAULT_PARAMETERS
) -> dict[str, Any]:
    """The body of ``PUT /v1/robots/{name}``: the parameters that differ from ``defaults``
    (overrides, by the names of docs/model.md section 4) and a description."""
    base, new = defaults.to_dict(), params.to_dict()
    return {
        "parameters": {k: v for k, v in new.items() if v != base[k]},
        "description": description,
    }


def _finite_or_none(v: float) -> float | None:
    return v if math.isfinite(v) else None


def plain(obj: Any) -> Any:
    """``obj`` with arrays and numpy scalars as Python lists and numbers, and non-finite
    floats as ``None`` (JSON has neither)."""
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.generic):
        return plain(obj.item())
    if isinstance(obj, dict):
        return {k: plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [plain(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
