"""What every service shares: the robot and the trajectory of a request, the answer's
``meta``, the sample limit, JSON encoding and giving a large request's memory back.

No numerics of its own: poses are scaled into SI/radians on the way in
(:func:`pmc_core.units.pose_scale`); everything else is the library's.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import orjson
from numpy.typing import NDArray
from pydantic import BaseModel
from starlette.background import BackgroundTask

from pmc_core import ParameterError, PMCParameters, PoseTrajectory
from pmc_core import __version__ as LIBRARY_VERSION
from pmc_core.defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from pmc_core.units import ANGLE_TO_RAD, pose_scale

from .. import __version__ as SERVICE_VERSION
from ..core.context import current_request, note_samples
from ..core.errors import ApiError
from ..schemas.common import CriticalPoint, TrajectoryInput, Units
from ..store import (
    DEFAULT_ROBOT,
    RobotStore,
    UnknownRevision,
    default_sha256,
    parameters_sha256,
)
from .motion import build_motion, motion_samples

__all__ = [
    "TRIM_SAMPLES",
    "RequestRobot",
    "build_meta",
    "default_robot",
    "point_method",
    "request_options",
    "request_trajectory",
    "build_trajectory",
    "check_samples",
    "encode",
    "input_samples",
    "library_points",
    "meta_comment_lines",
    "optional_array",
    "release_memory",
    "release_task",
    "request_robot",
    "resolve_robot",
    "trajectory_samples",
]

_ORJSON_OPTS = orjson.OPT_SERIALIZE_NUMPY

#: After a request with at least this many samples, freed memory goes back to the OS.
TRIM_SAMPLES = 20_000


def _load_malloc_trim() -> Callable[[int], int] | None:
    try:  # glibc only; elsewhere a no-op
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        trim: Callable[[int], int] = libc.malloc_trim
    except (OSError, AttributeError):
        return None
    return trim


_malloc_trim = _load_malloc_trim()


def release_memory(samples: int) -> None:
    """Give the heap of a large request back to the OS (glibc keeps freed memory in
    per-thread arenas; the worker threads would otherwise hold ~100 MB after N = 1e5)."""
    if _malloc_trim is not None and samples >= TRIM_SAMPLES:
        _malloc_trim(0)


def release_task(samples: int) -> BackgroundTask | None:
    """:func:`release_memory` as a response's background task, only for large requests: a
    background task is one more thread-pool hop, ~0.1 ms on every small request otherwise."""
    if _malloc_trim is None or samples < TRIM_SAMPLES:
        return None
    return BackgroundTask(release_memory, samples)


def _default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):  # non-contiguous or non-float64 arrays
        return np.ascontiguousarray(obj, dtype=float)
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"cannot encode {type(obj).__name__}")


def encode(content: Any) -> bytes:
    """JSON bytes; numpy arrays are written by orjson directly (no ``tolist``)."""
    return orjson.dumps(content, default=_default, option=_ORJSON_OPTS)


def request_robot(
    robot: Mapping[str, float], payload: float | None = None, *, field: str = "robot"
) -> PMCParameters:
    """The robot of a request: the default parameters with the body's ``robot`` overrides and
    its top-level ``payload`` (which wins over ``robot.payload``).

    A bad value is a :class:`~pmc_core.ParameterError` naming ``<field>.<name>`` (``payload``
    when the top-level payload is at fault); ``field`` is where the overrides sit in the
    body (``robot``, or ``parameters`` of a stored profile).
    """
    overrides: dict[str, Any] = dict(robot)
    if payload is not None:
        overrides["payload"] = payload
    try:
        return PMCParameters.from_dict(overrides) if overrides else PMCParameters()
    except ParameterError as exc:
        name = exc.field or ""
        if name == "payload" and payload is not None:
            raise
        raise ParameterError(f"{field}.{exc.message}", field=f"{field}.{name}") from exc


@dataclass(frozen=True)
class RequestRobot:
    """The robot a request is computed for, and what ``meta.robot`` says of it."""

    params: PMCParameters
    name: str | None
    revision: int | None
    sha256: str


def resolve_robot(
    robot: Mapping[str, float] | str,
    payload: float | None,
    store: RobotStore,
    *,
    field: str = "robot",
) -> RequestRobot:
    """The robot of a body's ``robot``: overrides of the defaults (a dict, name and revision
    ``None``), or a stored profile's name (``"cell-7"``, ``"cell-7@3"``; ``"default"`` is the
    built-in set), with the top-level ``payload`` on top. Blocking (the store): call it in
    the thread pool. Unknown names are 404 ``unknown_robot`` / ``unknown_revision`` naming
    ``field``."""
    if not isinstance(robot, str):
        if not robot and payload is None:
            return RequestRobot(PMCParameters(), None, None, default_sha256())
        params = request_robot(robot, payload, field=field)
        return RequestRobot(params, None, None, parameters_sha256(params))
    name, _, rev = robot.partition("@")
    if name == DEFAULT_ROBOT:
        if rev:
            raise UnknownRevision(name, int(rev), field)
        params, revision, sha = PMCParameters(), None, default_sha256()
    else:
        profile = store.resolve(name, int(rev) if rev else None, field)
        params, revision, sha = profile.parameters, profile.revision, profile.sha256
    if payload is not None and payload != params.payload:
        params = params.replace(payload=payload)  # a bad payload names `payload`
        sha = parameters_sha256(params)
    return RequestRobot(params, name, revision, sha)


#: Body fields that are data, not options: ``meta.options`` leaves them out.
_DATA_FIELDS = frozenset({"trajectory", "robot", "meta", "log", "payload", "label"})
# (a ``motion`` is an option: its few fields are echoed in ``meta.options.motion``)


def request_options(req: BaseModel | None, **resolved: Any) -> dict[str, Any]:
    """Every option of a request body after defaults (the trajectory, the robot and other
    data left out; a per-sample wrench as its sample count), with ``resolved`` values (what
    a default of ``None`` stood for) put over them. Keys sorted, so equal requests give
    equal options."""
    options: dict[str, Any] = {}
    if req is not None:
        wrench = getattr(req, "wrench", None)
        rows = (
            len(wrench)
            if isinstance(wrench, list) and wrench and isinstance(wrench[0], list)
            else None
        )
        exclude = _DATA_FIELDS if rows is None else _DATA_FIELDS | {"wrench"}
        options = req.model_dump(mode="json", exclude=set(exclude))  # no sample arrays
        if rows is not None:
            options["wrench"] = {"per_sample": rows}
    options.update(resolved)
    return dict(sorted(options.items()))


def build_meta(
    robot: RequestRobot | None,
    options: Mapping[str, Any] | None = None,
    *,
    started: float | None = None,
    method_ms: Mapping[str, float] | None = None,
) -> dict[str, Any]:
    """``meta`` of an answer: the request's id, the versions, the robot it was computed for
    (name, revision, sha256 of the parameters used), the effective options
    (:func:`request_options`) and the computation's wall time since ``started``
    (:func:`time.perf_counter`; default: since the request arrived)."""
    info = current_request()
    if started is None:
        started = info.started if info is not None else time.perf_counter()
    meta: dict[str, Any] = {
        "request_id": info.request_id if info is not None else None,
        "service_version": SERVICE_VERSION,
        "library_version": LIBRARY_VERSION,
        "robot": None
        if robot is None
        else {"name": robot.name, "revision": robot.revision, "sha256": robot.sha256},
        "options": dict(options or {}),
        "computed_ms": round((time.perf_counter() - started) * 1e3, 3),
    }
    if method_ms is not None:
        meta["method_ms"] = {k: round(float(v), 3) for k, v in method_ms.items()}
    return meta


def meta_comment_lines(meta: Mapping[str, Any]) -> bytes:
    """``meta`` for a CSV answer: one ``# meta.<key>: <value>`` line per key, in ``meta``'s
    order, each value as compact JSON (so a reader gets back exactly the JSON answer's
    ``meta`` with ``json.loads``). Comment lines, which every CSV reader of the library and
    ``numpy.loadtxt(comments="#")`` skip."""
    return b"".join(b"# meta." + key.encode() + b": " + encode(value) + b"\n"
                    for key, value in meta.items())  # fmt: skip


def check_samples(counts: Mapping[str, int], max_samples: int) -> None:
    """The service's one sample limit: 413 ``too_many_samples`` when a request asks for more
    than ``max_samples`` samples. ``counts`` maps request fields to their sample counts
    (:func:`trajectory_samples`, or ``{"samples": n}`` for a generated cycle); the error names
    the field with the most (the first of equal ones)."""
    field, n = max(counts.items(), key=lambda item: item[1])
    note_samples(n)  # for the request's log line and the samples histogram
    if n > max_samples:
        raise ApiError(
            413,
            "too_many_samples",
            f"{field}: {n} samples, more than this service's limit of {max_samples}",
            {"field": field, "samples": n, "max_samples": max_samples},
        )


def trajectory_samples(trajectory: TrajectoryInput, field: str = "trajectory") -> dict[str, int]:
    """Sample counts of a request's trajectory for :func:`check_samples`, by request field."""
    counts = {f"{field}.times": len(trajectory.times)}
    for name in ("poses", "motors"):
        rows = getattr(trajectory, name)
        if rows is not None:
            counts[f"{field}.{name}"] = len(rows)
    return counts


def build_trajectory(
    trajectory: TrajectoryInput,
    units: Units,
    params: PMCParameters,
    cos_beta_max: float = COS_BETA_MAX,
    forearm_sin_min: float = FOREARM_SIN_MIN,
) -> PoseTrajectory:
    """The request's trajectory in SI units, validated by the library: its poses, or the
    forward kinematics of its motor angles (:meth:`pmc_core.PoseTrajectory.from_motors`,
    whose errors name ``trajectory.motors``)."""
    if trajectory.motors is not None:
        psi = np.asarray(trajectory.motors, dtype=float).reshape(-1, 4)  # rows of 4 (schema)
        if units.angle != "rad":
            psi = psi * ANGLE_TO_RAD[units.angle]
        return PoseTrajectory.from_motors(
            trajectory.times,
            psi,
            params,
            cos_beta_max=cos_beta_max,
            forearm_sin_min=forearm_sin_min,
            field="motors",
        )
    poses = np.asarray(trajectory.poses, dtype=float).reshape(-1, 4)  # rows of 4 (schema)
    if units.length != "m" or units.angle != "rad":
        poses = poses * pose_scale(units.length, units.angle)
    return PoseTrajectory(
        trajectory.times,
        poses,
        params,
        cos_beta_max=cos_beta_max,
        forearm_sin_min=forearm_sin_min,
    )


def request_trajectory(
    req: Any,
    *,
    max_samples: int,
    store: RobotStore,
    cycle_time: bool = True,
    robot: RequestRobot | None = None,
) -> tuple[PoseTrajectory, RequestRobot]:
    """The prologue of every operation that takes ``trajectory`` or ``motion``, ``units``,
    ``robot``, ``payload``, ``cos_beta_max`` and ``forearm_sin_min``: the sample limit, the
    robot (a stored profile when it is a name; ``robot`` when the caller resolved it already)
    and the validated trajectory in SI units, a built motion over the body's ``cycle_time``
    (``cycle_time=False``: the operation has none, the motion is built at a nominal one)."""
    motion = getattr(req, "motion", None)
    counts = motion_samples(motion) if motion is not None else trajectory_samples(req.trajectory)
    check_samples(counts, max_samples)
    if robot is None:
        robot = resolve_robot(req.robot, req.payload, store)
    if motion is not None:
        trajectory = build_motion(
            motion, req.units, robot.params, req.cycle_time if cycle_time else None,
            cos_beta_max=req.cos_beta_max, forearm_sin_min=req.forearm_sin_min,
        )  # fmt: skip
    else:
        trajectory = build_trajectory(
            req.trajectory, req.units, robot.params, req.cos_beta_max, req.forearm_sin_min
        )
    return trajectory, robot


def input_samples(req: Any) -> int:
    """How many samples a request's trajectory or motion has (before it is built)."""
    motion = getattr(req, "motion", None)
    if motion is not None:
        return int(motion.samples)
    trajectory = getattr(req, "trajectory", None)
    return 0 if trajectory is None else len(trajectory.times)


def point_method(points: str | Sequence[CriticalPoint]) -> str:
    """``meta.options.critical_point_method``: ``auto``, ``optimal`` or ``explicit``."""
    return points if isinstance(points, str) else "explicit"


def library_points(points: str | Sequence[CriticalPoint]) -> Any:
    """Critical points as the library takes them: ``"auto"``/``"optimal"`` or ``(t, A, B)``."""
    if isinstance(points, str):
        return points
    return [(p.t, p.A, p.B) for p in points]


def optional_array(value: Any) -> NDArray[np.float64] | None:
    """``value`` as a float array, or ``None`` (the library's default) for ``None``."""
    return None if value is None else np.asarray(value, dtype=float)


def default_robot() -> RequestRobot:
    """The built-in robot, as ``meta.robot`` names it (``default``, no revision)."""
    return RequestRobot(PMCParameters(), DEFAULT_ROBOT, None, default_sha256())
