"""The C_t that minimises the peak motor torque, and the shortest feasible cycle time.

Shows: ``optimal_schedule`` (a spline C_t found by an interior point at a fixed cycle time)
against the automatic C_t, and ``minimum_cycle_time`` (the shortest cycle time keeping the
motor torque and speed limits: unscheduled, automatic C_t, optimal C_t, TOPP-RA).

Run: python examples/04_optimal_ct.py
"""

from pmc_core import adept_cycle, minimum_cycle_time, optimal_schedule, schedule

cycle = adept_cycle(frequency=1.0, samples=1001)

auto = schedule(cycle, critical_points="auto", basis="torque")
best = optimal_schedule(cycle, basis="torque")  # a 2 s compute budget by default
print(f"optimal_schedule: status {best.status}")
print(f"  {best.message}")
for name, res in (("auto", auto), ("optimal", best)):
    pk = res.peaks["torque"]
    print(
        f"  {name:8s} peak torque {pk.scheduled.max():.4f} N*m, "
        f"reduction {100 * pk.reduction:.2f} %"
    )
print(f"  optimal cycle time kept: {best.times[-1] - best.times[0]:.12f} s")

# The shortest cycle time of the same path under the default limits (10 N*m, 628 rad/s).
# toppra_compute_limit bounds TOPP-RA's share of the run (s).
mct = minimum_cycle_time(cycle, toppra_compute_limit=5.0)
print(
    f"\nminimum cycle time (torque limit {mct.torque_limit.max():g} N*m, "
    f"speed limit {mct.velocity_limit.max():g} rad/s):"
)
for name, e in mct.methods.items():
    T = "" if e.cycle_time is None else f"{e.cycle_time:.5f} s"
    hz = "" if e.frequency is None else f"{e.frequency:.3f} Hz"
    print(f"  {name:20s} {e.status:14s} {T:>10s} {hz:>10s}  binding {e.binding}")
