"""Schedule the velocity along the reference Adept cycle with C_t (paper eq. 1-2).

Shows: the reference test cycle (docs/model.md section 5), the automatic critical points
(section 6), the peak motor acceleration and torque before and after scheduling, and that the
cycle time is kept. Then the same with the paper's Table 1 points, for comparison.

Run: python examples/01_schedule_adept.py
"""

from pmc_core import TABLE1_POINTS, adept_cycle, schedule

# The Adept cycle at 1 Hz (T = 1 s), 1001 samples uniform in time: a PoseTrajectory whose
# poses are [xc, yc, zc, phi] (m, m, m, rad).
cycle = adept_cycle(frequency=1.0, samples=1001)
print(f"Adept cycle: {len(cycle)} samples, T = {cycle.duration:g} s")

# critical_points="auto" finds the peaks of the basis signal (the envelope of the four motor
# accelerations or torques) above its RMS; each becomes one (t_i/T, A_i, B_i/T) of eq. 2.
for basis, unit in (("acceleration", "rad/s^2"), ("torque", "N*m")):
    result = schedule(cycle, critical_points="auto", basis=basis)
    peaks = result.peaks[basis]  # PeakStats: .original (4,), .scheduled (4,), .reduction
    print(f"\nauto, {basis} basis: {len(result.critical_points)} critical points")
    for t, A, B in result.critical_points:
        print(f"  t/T = {t:.3f}  A = {A:.3f}  B/T = {B:.3f}")
    print(
        f"  peak {basis}: {peaks.original.max():.4g} -> {peaks.scheduled.max():.4g} {unit}, "
        f"reduction {100 * peaks.reduction:.2f} %"
    )
    # every pose is kept, only the time steps change: dt'_k = C_t(t_k) dt_k, sum dt' = T
    print(
        f"  cycle time: {result.times[-1] - result.times[0]:.12f} s "
        f"(relative error {result.cycle_time_error:.1e}); "
        f"C_t in [{result.ct.min():.3f}, {result.ct.max():.3f}]"
    )
    # the motor limits of the default robot, checked on the scheduled motion
    print(f"  within the motor limits after scheduling: {result.limits.scheduled.ok}")

# The paper's Table 1 points (found on the physical robot): on this model's default
# parameters they are not where the peaks are, so they need not lower them.
table1 = schedule(cycle, critical_points=TABLE1_POINTS, basis="torque")
for basis in ("acceleration", "torque"):
    red = table1.peaks[basis].reduction
    print(
        f"\nTable 1 points, {basis}: reduction {100 * red:.2f} %"
        + (" (the peak rises)" if red < 0 else "")
    )
