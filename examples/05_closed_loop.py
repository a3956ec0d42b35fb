"""Closed-loop tracking of the Adept cycle at 4 Hz: PID, LQR, LQR with velocity scheduling.

Shows: the per-C-drive LQR in normalised variables (paper eq. 6-17; docs/model.md section 7),
its closed-loop poles, and sampled closed-loop simulations on the 11-body plant with the three
schemes of the paper's Fig. 8-9: peak motor torque and tracking error of each.

Run: python examples/05_closed_loop.py
"""

import numpy as np

from pmc_core import adept_cycle, design_lqr, simulate_closed_loop

f = 4.0
cycle = adept_cycle(frequency=f, samples=1001)  # one cycle, T = 0.25 s
# The LQR design pose: the mid pose of the path (s = 0.5, lifted), docs/model.md section 7.
# The 4-5-6-7 law is symmetric, s(T/4) = 0.5: that pose is the sample at t = T/4.
mid_pose = cycle.poses[(len(cycle) - 1) // 4]

design = design_lqr(f, pose=mid_pose)
poles = np.sort_complex(design.closed_loop_poles)
print(
    f"LQR at f = {f:g} Hz: K is {design.K.shape[0]}x{design.K.shape[1]}, "
    f"CARE residual {design.residual:.1e}"
)
print(
    f"  slowest closed-loop pole |lambda| = {np.abs(poles).min():.1f} 1/s, "
    f"all in the left half-plane: {bool((poles.real < 0).all())}"
)

# One cycle per scheme; the controller samples at 2 kHz and sees only the motor angles
# (the LQR's velocities come from the minimum-order observer).
print(
    f"\n{'scheme':8s} {'status':8s} {'max torque (N*m)':>17s} "
    f"{'max pos. err (mm)':>18s} {'max orient. err (mrad)':>23s}"
)
for label, controller, vs in (
    ("PID", "pid", False),
    ("LQR", "lqr", False),
    ("LQR+VS", "lqr", True),
):
    r = simulate_closed_loop(cycle, controller=controller, velocity_scheduling=vs, pose=mid_pose)
    print(
        f"{label:8s} {r.status:8s} {r.max_torque.max():17.4f} "
        f"{r.max_position_error_mm:18.3e} {r.max_orientation_error_mrad:23.3e}"
    )
