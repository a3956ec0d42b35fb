"""A pick-and-place sent by its points to the HTTP service: a request of a few hundred bytes.

Shows: what a PLC or an MES posts when it knows the pick and the place, not the samples: the
paper's Adept cycle as a ``motion`` (25 mm up, 300 mm across with a 180° turn, 25 mm down, and
back) in mm and degrees, with a 4 ms cam table asked for. The body is ~300 bytes (the same
cycle as 1001 sampled poses is ~45 kB, over a CODESYS HTTP client's 20 kB buffer). The
service builds the motion (``pmc_core.motions.pick_place``), schedules it and answers the
summary, then the cam table (``Accept: text/csv``).

Run: python examples/08_pick_place_http.py [output directory] [--url http://127.0.0.1:8000]
Without ``--url`` (or ``PMC_URL``) the example starts the service itself on a free loopback
port for the time it runs (uvicorn, as ``make run`` does).
"""

import json
import os
import socket
import sys
import tempfile
import threading
import time
import urllib.request
from pathlib import Path

args = [a for a in sys.argv[1:] if not a.startswith("--url")]
url = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--url=")), None)
url = url or os.environ.get("PMC_URL")
out = Path(args[0]) if args else Path(tempfile.mkdtemp(prefix="pmc_http_"))
out.mkdir(parents=True, exist_ok=True)

# The request: the motion by its two poses, in mm and degrees; the cam table every 4 ms.
body = {
    "motion": {
        "kind": "pick_place",
        "start": [150.0, 362.132034, -450.0, 0.0],
        "end": [362.132034, 150.0, -450.0, -180.0],
        "lift": 25.0,
        "round_trip": True,
        "law": "septic",
    },
    "cycle_time": 1.0,
    "units": {"length": "mm", "angle": "deg"},
    "output": {"period": 0.004, "fields": ["psi", "psi_dot"], "decimals": 6},
}
data = json.dumps(body, separators=(",", ":")).encode()
(out / "pick_place.json").write_bytes(data)
print(f"request: {len(data)} bytes ({out / 'pick_place.json'})")

server = None
if url is None:  # the service in this process, on a free loopback port
    import uvicorn

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    config = uvicorn.Config("app.main:create_app", factory=True, host="127.0.0.1", port=port,
                            log_level="warning", access_log=False)  # fmt: skip
    server = uvicorn.Server(config)
    threading.Thread(target=server.run, daemon=True).start()
    url = f"http://127.0.0.1:{port}"
    for _ in range(600):  # ready once /readyz answers 200 (the warm-up done)
        try:
            with urllib.request.urlopen(f"{url}/readyz", timeout=1) as r:
                if r.status == 200:
                    break
        except OSError:
            time.sleep(0.1)


def post(path: str, accept: str) -> bytes:
    req = urllib.request.Request(
        f"{url}{path}",
        data=data,
        method="POST",
        headers={"Content-Type": "application/json", "Accept": accept},
    )
    with urllib.request.urlopen(req, timeout=60) as r:  # fmt: skip
        return bytes(r.read())


summary = json.loads(post("/v1/schedule?include=summary", "application/json"))
pk = summary["peaks"]["torque"]
print(f"peak torque: {max(pk['original']):.4f} -> {max(pk['scheduled']):.4f} N*m, "
      f"reduction {100 * pk['reduction']:.2f} %")  # fmt: skip
print(f"robot: {summary['meta']['robot']['sha256'][:12]}..., motion echoed in meta: "
      f"{summary['meta']['options']['motion']['kind']}")  # fmt: skip
cam = post("/v1/schedule", "text/csv")
(out / "cam.csv").write_bytes(cam)
rows = [line for line in cam.decode().splitlines() if line and not line.startswith("#")]
print(f"cam table: {len(rows) - 1} ticks, {len(cam)} bytes ({out / 'cam.csv'}), "
      f"header {rows[0]}")  # fmt: skip

if server is not None:
    server.should_exit = True
