"""A pick-and-place by its points over HTTP, against the same path posted as samples.

    .venv/bin/python bench/bench_motions_http.py [--requests 200]

One real uvicorn worker on loopback, sequential keep-alive requests, the two bodies
alternated so that both see the same machine load:

- ``motion``: the paper's Adept cycle as a gate (``pick_place``: 25 mm up, 300 mm across with
  a 180 degree turn, 25 mm down, and back; septic law, N = 1001, 1 s), in mm and degrees;
- ``trajectory``: that motion built in process (``pmc_core.motions.adept_gate``) and posted
  as its 1001 sampled poses (what a client had to send before), at full precision, so that
  the service computes the same schedule (the size of the same body at 6 decimals, a PLC's
  usual rounding, is printed too: its rounding moves the accelerations by ~1 m/s^2 and
  with them the automatic critical points).

Both ask ``POST /v1/schedule?include=setpoints`` with automatic critical points on the torque
and the 4 ms setpoints of the motor angles, 6 decimals (251 ticks). Printed: each body's size
(the motion's must be under 1 kB), the p50 and p99 of each, and motion / trajectory (the
motion is built by the service, the trajectory is parsed and differentiated: it must not be
slower, ratio <= 1).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import httpx
import numpy as np
import orjson

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from app.schemas.motion import EXAMPLE_PICK_PLACE  # noqa: E402
from pmc_core.motions import adept_gate  # noqa: E402
from tests._server import start_uvicorn  # noqa: E402

OUTPUT = {"period": 0.004, "fields": ["psi"], "decimals": 6}
PATH = "/v1/schedule?include=setpoints"
#: The motion body's bound (bytes).
MOTION_MAX_BYTES = 1024


def bodies(decimals: int | None = None) -> dict[str, bytes]:
    """The two bodies of the same path: by its points, and by its samples (rounded to
    ``decimals``, or at full precision)."""
    motion = {**EXAMPLE_PICK_PLACE, "output": OUTPUT}
    gate = adept_gate(1.0, samples=1001, law="septic")
    times, poses = gate.times, gate.poses
    if decimals is not None:
        times, poses = times.round(decimals), poses.round(decimals)
    sampled = {"trajectory": {"times": times.tolist(), "poses": poses.tolist()}, "output": OUTPUT}
    return {"motion": orjson.dumps(motion), "trajectory": orjson.dumps(sampled)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=200, help="timed requests per body")
    args = ap.parse_args()
    data = bodies()
    log = Path(tempfile.mkdtemp(prefix="pmc-bench-motions-")) / "server.log"
    srv = start_uvicorn(log)
    times: dict[str, list[float]] = {k: [] for k in data}
    try:
        headers = {"content-type": "application/json"}
        with httpx.Client(base_url=srv.url, timeout=60) as c:
            answers = {}
            for name, body in data.items():  # warm, and the answers agree
                r = c.post(PATH, content=body, headers=headers)
                assert r.status_code == 200, r.text
                answers[name] = r.json()
            for _ in range(args.requests):
                for name, body in data.items():
                    t0 = time.perf_counter()
                    r = c.post(PATH, content=body, headers=headers)
                    times[name].append(time.perf_counter() - t0)
                    assert r.status_code == 200
    finally:
        srv.stop()
    a, b = answers["motion"]["setpoints"], answers["trajectory"]["setpoints"]
    psi_deg = np.radians(np.asarray(a["psi"]))
    gap = float(np.abs(psi_deg - np.asarray(b["psi"])).max())
    print(
        f"setpoints: {a['total']} ticks each; motion (deg) vs trajectory (rad) psi differ by "
        f"at most {gap:.2e} rad (exact derivatives against the samples' grid stencil)"
    )
    print(f"the samples at 6 decimals would be {len(bodies(6)['trajectory'])} bytes")  # fmt: skip
    print(f"{'body':<12}{'bytes':>8}{'p50 ms':>10}{'p99 ms':>10}")
    p50 = {}
    for name, body in data.items():
        t = np.asarray(times[name]) * 1e3
        p50[name] = statistics.median(t)
        print(f"{name:<12}{len(body):>8}{p50[name]:>10.3f}{np.percentile(t, 99):>10.3f}")
    ratio = p50["motion"] / p50["trajectory"]
    size_ok = len(data["motion"]) < MOTION_MAX_BYTES
    print(f"motion / trajectory p50: {ratio:.3f} (target <= 1: "
          f"{'met' if ratio <= 1.0 else 'missed'}); motion body under 1 kB: "
          f"{'met' if size_ok else 'missed'} ({len(data['motion'])} bytes, the samples "
          f"{len(data['trajectory'])} bytes)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
