"""The golden cases: every JSON route, and the library's schedule, on the Adept cycle.

Recorded once before the layout refactor (``python -m tests.golden.cases``) and compared by
``test_golden.py`` after it (within round-off across CPUs): the move must not change an answer. A
case whose answer changes on purpose (a fixed defect) is re-recorded in the same commit as
the fix, which names it.

Cases: 1 and 4 Hz, with and without the wrench ``[0, 0, 0.5, 0, 0, -30]``, basis torque and
acceleration, critical points automatic, Table 1 and optimal; the comparison with TOPP-RA,
the minimum cycle time, the closed-loop simulation, the reference cycle and the robot.
"""

from __future__ import annotations

import gzip
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import orjson

from pmc_core import TABLE1_POINTS, adept_cycle, schedule

#: The stored answers.
GOLDEN_PATH = Path(__file__).with_name("answers.json.gz")
#: Samples of the Adept cycle in every case (small: the goldens stay a few hundred kB).
SAMPLES = 301
WRENCH = [0.0, 0.0, 0.5, 0.0, 0.0, -30.0]
#: Keys whose values are wall-clock measurements, not answers.
TIMING_KEY = re.compile(r"(^|_)(compute_ms|compute_s|solve_s)$")

_POINTS = {
    "auto": "auto",
    "table1": [{"t": t, "A": A, "B": B} for t, A, B in TABLE1_POINTS],
    "optimal": "optimal",
}


def _trajectory(frequency: float) -> dict[str, Any]:
    tr = adept_cycle(frequency, SAMPLES)
    return {"times": tr.times.tolist(), "poses": tr.poses.tolist()}


def schedule_cases() -> Iterator[tuple[str, float, list[float] | None, str, str]]:
    """``(name, frequency, wrench, basis, points)`` of every schedule case."""
    for f in (1.0, 4.0):
        for wname, wrench in (("free", None), ("wrench", WRENCH)):
            for basis in ("torque", "acceleration"):
                for points in _POINTS:
                    yield f"{f:g}Hz-{wname}-{basis}-{points}", f, wrench, basis, points


def route_cases() -> Iterator[tuple[str, str, str, dict[str, Any] | None]]:
    """``(name, method, url, body)`` of every route case."""
    for name, f, wrench, basis, points in schedule_cases():
        body: dict[str, Any] = {
            "trajectory": _trajectory(f),
            "basis": basis,
            "critical_points": _POINTS[points],
        }
        if wrench is not None:
            body["wrench"] = wrench
        yield f"schedule/{name}", "POST", "/v1/schedule", body
    yield (
        "schedule/summary",
        "POST",
        "/v1/schedule?include=summary",
        {"trajectory": _trajectory(1.0)},
    )
    yield (
        "schedule/mm-deg",
        "POST",
        "/v1/schedule",
        {
            "trajectory": {
                "times": _trajectory(2.0)["times"],
                "poses": (
                    np.array(_trajectory(2.0)["poses"]) * [1e3, 1e3, 1e3, 180 / np.pi]
                ).tolist(),
            },
            "units": {"length": "mm", "angle": "deg"},
            "payload": 0.5,
            "robot": {"tau_max": 8.0},
        },
    )
    for f in (1.0, 4.0):
        for wname, wrench in (("free", None), ("wrench", WRENCH)):
            for points in ("auto", "table1", "optimal"):
                body = {
                    "trajectory": _trajectory(f),
                    "critical_points": _POINTS[points],
                    "gridpoints": 200,
                }
                if wrench is not None:
                    body["wrench"] = wrench
                yield f"compare/{f:g}Hz-{wname}-{points}", "POST", "/v1/compare/toppra", body
    for f in (1.0, 4.0):
        for wname, wrench in (("free", None), ("wrench", WRENCH)):
            body = {"trajectory": _trajectory(f), "knots": 12}
            if wrench is not None:
                body["wrench"] = wrench
            yield f"cycle-time/{f:g}Hz-{wname}", "POST", "/v1/cycle-time/minimum", body
    for controller in ("lqr", "pid"):
        for vs in (False, True):
            body = {
                "adept": {"frequency": 2.0, "samples": SAMPLES},
                "controller": controller,
                "velocity_scheduling": vs,
                "control_rate": 2000.0,
                "max_points": 50,
            }
            yield f"simulate/{controller}-vs{int(vs)}", "POST", "/v1/simulate", body
    yield "adept", "GET", "/v1/trajectories/adept?frequency=2&samples=11", None
    yield "robot", "GET", "/v1/robots/default", None


def library_answer(frequency: float, wrench: list[float] | None, basis: str, points: str) -> dict:
    """The library's :func:`schedule` result as plain arrays (every number it reports)."""
    tr = adept_cycle(frequency, SAMPLES)
    pts: Any = TABLE1_POINTS if points == "table1" else points
    r = schedule(tr, critical_points=pts, basis=basis, wrench=wrench)
    out: dict[str, Any] = {
        "times": r.times,
        "ct": r.ct,
        "critical_points": [list(p) for p in r.critical_points],
        "cycle_time": r.cycle_time,
        "status": str(r.status),
    }
    for which in ("original", "scheduled"):
        J = getattr(r, which)
        for name in ("psi", "psi_dot", "psi_ddot", "psi_dddot"):
            out[f"{which}.{name}"] = getattr(J, name)
    out["torque_original"] = r.torque_original
    out["torque_scheduled"] = r.torque_scheduled
    for b in r.peaks:
        pk = r.peaks[b]
        out[f"peaks.{b}"] = [pk.original, pk.scheduled, pk.reduction]
        out[f"rms.{b}"] = [r.rms[b].original, r.rms[b].scheduled]
    return orjson.loads(orjson.dumps(out, option=orjson.OPT_SERIALIZE_NUMPY))


def strip_timing(doc: Any, top: bool = True) -> Any:
    """``doc`` without its wall-clock entries (they are no answer) and without the top-level
    ``meta`` (which robot: not recorded, newer than the goldens; tests/api checks it)."""
    if isinstance(doc, dict):
        if top:
            doc = {k: v for k, v in doc.items() if k != "meta"}
        return {k: strip_timing(v, False) for k, v in doc.items() if not TIMING_KEY.search(k)}
    if isinstance(doc, list):
        return [strip_timing(v, False) for v in doc]
    return doc


def record() -> dict[str, Any]:
    """Every case answered by the code as it is now."""
    import warnings

    from app.core.settings import Settings
    from app.main import create_app

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from fastapi.testclient import TestClient

    out: dict[str, Any] = {}
    with TestClient(create_app(Settings())) as client:
        for name, method, url, body in route_cases():
            resp = client.request(method, url, json=body)
            assert resp.status_code == 200, (name, resp.text[:500])
            out[f"route/{name}"] = strip_timing(resp.json())
    for name, f, wrench, basis, points in schedule_cases():
        out[f"library/{name}"] = strip_timing(library_answer(f, wrench, basis, points))
    return out


if __name__ == "__main__":
    answers = record()
    GOLDEN_PATH.write_bytes(gzip.compress(orjson.dumps(answers), mtime=0))
    print(f"wrote {len(answers)} answers to {GOLDEN_PATH}")
