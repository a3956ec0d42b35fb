"""A trajectory as a CSV log (header t,x,y,z,phi): write it, read it back, schedule it.

Shows: writing a PoseTrajectory as CSV in the units a PLC log uses (mm, degrees), reading it
back into a validated trajectory, scheduling the trajectory read from the file and writing the
scheduled one (same poses, new times) as CSV, and the error a malformed line gives (it names
the file and the line).

Run: python examples/02_csv_log.py [output directory]   (default: a temporary directory)
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

# pmc_core.io: reading and writing trajectories (read_csv, write_csv, to_csv, ...)
from pmc_core import PmcError, adept_cycle, io, schedule

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="pmc_csv_"))
out.mkdir(parents=True, exist_ok=True)

# A 2 Hz Adept cycle, written in millimetres and degrees.
cycle = adept_cycle(frequency=2.0, samples=501)
log = out / "cycle.csv"
io.write_csv(log, cycle, length_unit="mm", angle_unit="deg")
lines = log.read_text(encoding="utf-8").splitlines()
print(f"wrote {log} ({len(lines) - 1} samples)")
print(f"  {lines[0]}\n  {lines[1]}")

# Read it back: a CSV carries no units, the caller says which; the result is in SI again.
back = io.read_csv(log, length_unit="mm", angle_unit="deg")
err = float(np.abs(back.poses - cycle.poses).max())
print(f"read back {len(back)} samples, T = {back.duration:g} s, max pose difference {err:.1e}")

# Schedule the trajectory read from the file (torque basis: the 11-body dynamics).
result = schedule(back, critical_points="auto", basis="torque")
peaks = result.peaks["torque"]
print(
    f"peak torque: {peaks.original.max():.4f} -> {peaks.scheduled.max():.4f} N*m, "
    f"reduction {100 * peaks.reduction:.2f} %"
)

# The scheduled trajectory keeps every pose; only its time stamps differ. Write it in SI.
scheduled_csv = out / "scheduled.csv"
io.write_csv(scheduled_csv, result.trajectory)
again = io.read_csv(scheduled_csv)
same = bool(np.array_equal(again.poses, back.poses))
print(f"wrote {scheduled_csv}: same poses {same}, last time {again.times[-1]:.12f} s")

# A malformed line: the error names the file and the line (the header is line 1).
bad = out / "bad.csv"
bad.write_text("t,x,y,z,phi\n0.0,150,362,-450,0\n0.1,150,362,-450\n", encoding="utf-8")
try:
    io.read_csv(bad, length_unit="mm", angle_unit="deg")
except PmcError as exc:  # CsvError, a TrajectoryError: every library error is a PmcError
    print(f"error, as expected: {exc}")
