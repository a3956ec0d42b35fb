"""``POST /v1/robots/{name}/identify`` (request -> :func:`pmc_core.identify` -> answer, and
the stored revision) and ``GET /v1/trajectories/excitation``
(:func:`pmc_core.excitation_trajectory`). Blocking (numerics, the store): the routes call
these in the thread pool."""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from typing import Any

import numpy as np

from pmc_core import PmcError, excitation_trajectory, identify
from pmc_core.io.json import identification_json, trajectory_json
from pmc_core.units import ANGLE_TO_RAD

from ..core.errors import LOG_FIELD_PATHS, relocate
from ..schemas.identify import IdentifyRequest
from ..store import (
    DEFAULT_ROBOT,
    PreconditionFailed,
    ReadOnlyRobot,
    RobotProfile,
    RobotStore,
    etag,
    etag_matches,
)
from .common import (
    RequestRobot,
    build_meta,
    check_samples,
    default_robot,
    encode,
    request_options,
    resolve_robot,
)

__all__ = ["EXCITATION_CACHE_SIZE", "run_excitation", "run_identify"]

#: Excitation motions kept per worker, by (duration, period): each ~1.5 s of CPU, and
#: 10 s at 1 kHz is ~0.5 MB of JSON.
EXCITATION_CACHE_SIZE = 16


def _prior(store: RobotStore, name: str, *, save: bool, if_match: str | None) -> RequestRobot:
    """The prior (``name``'s latest revision), checked before any computing: ``default``
    cannot be stored (409), and a stale ``If-Match`` is 412 at once (the store checks it
    again, atomically, when it writes)."""
    if save and name == DEFAULT_ROBOT:
        raise ReadOnlyRobot(name)
    prior = resolve_robot(name, None, store, field="name")
    if if_match is not None:
        current = etag(name, prior.revision) if prior.revision is not None else None
        if not etag_matches(if_match, current):
            raise PreconditionFailed(name, if_match, current)
    return prior


def _stored(p: RobotProfile) -> dict[str, Any]:
    return {
        "name": p.name,
        "revision": p.revision,
        "sha256": p.sha256,
        "description": p.description,
        "created_at": p.created_at.isoformat().replace("+00:00", "Z"),
    }


def run_identify(
    req: IdentifyRequest,
    name: str,
    *,
    store: RobotStore,
    max_samples: int,
    if_match: str | None = None,
) -> tuple[bytes, RobotProfile | None]:
    """Identify the robot of ``req.log`` with ``name``'s latest revision as the prior; with
    ``store``, save the identified parameters as its next revision. The encoded answer
    (:func:`~pmc_core.io.json.identification_json`, ``stored``, ``meta``) and the revision
    stored (``None`` without ``store``). Library errors name the body's fields
    (``log.times``, ``log.motors``, ``log.torques``, ``cutoff_hz``) and the sample."""
    started = time.perf_counter()
    log = req.log
    counts = {"log.times": len(log.times), "log.motors": len(log.motors)}
    check_samples({**counts, "log.torques": len(log.torques)}, max_samples)
    prior = _prior(store, name, save=req.store, if_match=if_match)
    psi = np.asarray(log.motors, dtype=float).reshape(-1, 4)  # rows of 4 (schema)
    if req.units.angle != "rad":
        psi = psi * ANGLE_TO_RAD[req.units.angle]
    try:
        res = identify(log.times, psi, log.torques, params=prior.params, cutoff_hz=req.cutoff_hz)
    except PmcError as exc:
        raise relocate(exc, LOG_FIELD_PATHS) from None
    answer = identification_json(res)
    saved = None
    if req.store:
        description = (
            f"identified from a log of {len(log.times)} samples at "
            f"{1.0 / res.period:.6g} Hz (prior {name}@{prior.revision}, cutoff "
            f"{res.cutoff_hz:.6g} Hz, condition number {res.condition_number:.4g}, "
            f"status {res.status.value})"
        )
        # without If-Match, the prior's own ETag: a PUT that lands while the log is being
        # identified is a 412, not silently followed by a revision built on the older prior
        guard = if_match
        if guard is None and prior.revision is not None:
            guard = etag(name, prior.revision)
        saved = store.put(name, res.parameters, description=description, if_match=guard)
    answer["stored"] = None if saved is None else _stored(saved)
    options = request_options(req, cutoff_hz=res.cutoff_hz)
    answer["meta"] = build_meta(prior, options, started=started)
    return encode(answer), saved


class _Lru:
    """A small thread-safe LRU of encoded answers (the thread pool runs requests at once)."""

    def __init__(self, size: int):
        self.size = size
        self._items: OrderedDict[tuple[float, float], dict[str, Any]] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: tuple[float, float]) -> dict[str, Any] | None:
        with self._lock:
            value = self._items.get(key)
            if value is not None:
                self._items.move_to_end(key)
            return value

    def put(self, key: tuple[float, float], value: dict[str, Any]) -> None:
        with self._lock:
            self._items[key] = value
            self._items.move_to_end(key)
            while len(self._items) > self.size:
                self._items.popitem(last=False)


_EXCITATIONS = _Lru(EXCITATION_CACHE_SIZE)


def run_excitation(duration: float, period: float, *, max_samples: int) -> bytes:
    """The excitation motion of :func:`pmc_core.excitation_trajectory` for the default
    robot as a ``POST /v1/schedule`` body, encoded; the sample limit is checked before the
    (deterministic, ~1.5 s) computation, and motions are kept per worker (:class:`_Lru`);
    ``meta`` is each request's own (a body does not read it)."""
    started = time.perf_counter()
    ratio = duration / period
    samples = round(ratio) + 1 if ratio < 2.0**62 else 2**62
    check_samples({"duration": samples}, max_samples)
    key = (float(duration), float(period))
    motion = _EXCITATIONS.get(key)
    if motion is None:
        motion = trajectory_json(excitation_trajectory(duration, period=period))
        _EXCITATIONS.put(key, motion)
    options = {"duration": float(duration), "period": float(period)}
    return encode({**motion, "meta": build_meta(default_robot(), options, started=started)})
