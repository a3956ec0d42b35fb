"""A pick-and-place described by its points, scheduled and written as a 4 ms cam table.

Shows: the paper's Adept cycle read literally (docs/model.md sections 5 and 8): 25 mm
straight up, 300 mm straight across with a 180° clockwise turn, 25 mm straight down, and the
same path back, built by ``pick_place`` from its two poses. The corners are rounded by
clothoid pairs (curvature continuous), so the motor accelerations have no step; the motion
carries its exact derivatives. Then its C_t schedule (torque basis) and the cam table of the
scheduled motion at a 4 ms period.

Run: python examples/07_pick_place.py [output directory]   (default: a temporary directory)
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

from pmc_core import pick_place, resample, schedule
from pmc_core.io import write_cam_csv

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="pmc_gate_"))
out.mkdir(parents=True, exist_ok=True)

# The pick A and the place B = A + 300 mm along (1, -1, 0)/sqrt(2), phi turned by -180 deg.
A = np.array([0.150, 0.150 + 0.300 / np.sqrt(2.0), -0.450, 0.0])
B = A + np.array([0.300 / np.sqrt(2.0), -0.300 / np.sqrt(2.0), 0.0, -np.pi])

# 25 mm up, across, 25 mm down (the default end_lift keeps the traverse level), and back: the
# default blend rounds each corner within 12.5 mm of it, half the 25 mm leg.
gate = pick_place(A, B, lift=0.025, round_trip=True, law="septic", cycle_time=1.0)
print(f"gate cycle: {len(gate)} samples, T = {gate.duration:g} s, analytic {gate.analytic}")
top = gate.poses[:, 2].max() - A[2]
print(f"  at B at T/2: {np.allclose(gate.poses[len(gate) // 2], B, atol=1e-12)}; "
      f"traverse {1e3 * top:.3f} mm above A")  # fmt: skip

# C_t on the torque basis, the cycle time kept.
result = schedule(gate, critical_points="auto", basis="torque")
pk = result.peaks["torque"]
print(
    f"peak torque: {pk.original.max():.4f} -> {pk.scheduled.max():.4f} N*m, "
    f"reduction {100 * pk.reduction:.2f} %"
)
print(f"  {len(result.critical_points)} critical points; "
      f"cycle time kept: {result.times[-1] - result.times[0]:.12f} s")  # fmt: skip
print(f"  within the motor limits: {result.limits.scheduled.ok}")

# The cam table a PLC loads: motor angles, speeds and torques every 4 ms.
sp = resample(result, period=0.004)
cam = out / "cam.csv"
write_cam_csv(cam, sp, fields=["psi", "psi_dot", "torque"], decimals=6)
print(f"cam table at 4 ms: {len(sp)} ticks, {cam.stat().st_size} bytes, wrote {cam}")
