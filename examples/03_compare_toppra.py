"""C_t against TOPP-RA on the same path and the same 11-body dynamics, at 4 Hz.

Shows: the four re-timings of one pose path (automatic C_t; TOPP-RA time-optimal under the
motor limits; TOPP-RA at the cycle time) and the lower bound on the peak motor torque that any
re-timing of this path can have at the cycle time (``min_peak_bound``).

Run: python examples/03_compare_toppra.py
"""

from pmc_core import adept_cycle, compare_toppra

cycle = adept_cycle(frequency=4.0, samples=1001)  # T = 0.25 s

# gridpoints=200 (the default is 1000) keeps this run well under a second; the bound is a
# little lower on a coarse grid (toppra's collocation relaxes the limits between gridpoints).
cmp = compare_toppra(cycle, gridpoints=200)

print(
    f"cycle time {cmp.cycle_time:g} s, torque limit {cmp.torque_limit.max():g} N*m, "
    f"{cmp.gridpoints} gridpoints, {len(cmp.segments)} rest-to-rest segments"
)
print(f"{'method':24s} {'status':10s} {'duration (s)':>12s} {'peak torque (N*m)':>18s}")
for name, m in cmp.methods.items():
    if name == "min_peak_bound":
        peak = m.value  # the bound itself
    elif m.peak_torque_dense is not None:
        peak = float(m.peak_torque_dense.max())  # largest |tau| over time and motors, dense
    else:
        peak = None  # a failed or infeasible method carries no torque
    duration = "" if m.duration is None else f"{m.duration:.6f}"
    print(f"{name:24s} {m.status:10s} {duration:>12s} {'' if peak is None else f'{peak:.4f}':>18s}")

bound_method = cmp.methods["min_peak_bound"]
bound = bound_method.value
print(f"bound: {bound:.4f} N*m")
# the bound's own re-timing, evaluated densely: a little above the bound, which only the
# gridpoints are held to
print(f"bound re-timing, dense peak: {float(bound_method.peak_torque_dense.max()):.4f} N*m")
# C_t keeps the path and its smoothness; how far its peak is above the bound:
print(f"C_t (auto) peak / bound = {cmp.ct_auto_over_bound:.4f}")
fastest = cmp.methods["toppra_time_optimal"]
print(
    f"TOPP-RA time-optimal: {fastest.duration:.4f} s at the limits "
    f"(dense torque within the limits: {fastest.within_limits})"
)
