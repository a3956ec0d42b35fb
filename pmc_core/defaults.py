"""Named defaults and limits that every layer and the service read.

Light on purpose: no import but the standard library, so ``app`` can build its request
models from these values without loading scipy, casadi or toppra. Each value is used as the
default of the function it governs (named in its comment), so the library and the API
cannot disagree.
"""

from typing import Final

__all__ = [
    "COS_BETA_MAX",
    "FOREARM_SIN_MIN",
    "MIN_SAMPLES",
    "MOTION_LAWS",
    "DEFAULT_LAW",
    "MAX_WAYPOINTS",
    "AUTO_GAIN",
    "AUTO_GAIN_TORQUE",
    "DEFAULT_MAX_ITERATIONS",
    "MAX_ITERATIONS_LIMIT",
    "DEFAULT_KNOTS",
    "OPTIMAL_KNOTS",
    "OPTIMAL_SAMPLES_PER_SPAN",
    "CT_MIN",
    "CYCLE_TIME_MAX_ITERATIONS",
    "DEFAULT_GRIDPOINTS",
    "MIN_SEGMENT_INTERVALS",
    "MAX_GRIDPOINTS",
    "DEFAULT_COMPUTE_LIMIT",
    "DEFAULT_DISCRETIZATION",
    "DEFAULT_CONTROLLER",
    "DEFAULT_CONTROL_RATE",
    "PLANT_SUBSTEPS",
    "PID_BANDWIDTH_HZ",
    "PID_BANDWIDTH_MAX_HZ",
    "OBSERVER_POLE_FACTOR",
]

# --- workspace

#: Default singularity margin: poses with ``|cos beta_i|`` above it are rejected.
COS_BETA_MAX = 0.98
#: Default parallel-singularity margin: poses whose forearm inclination below the horizontal,
#: ``-D_h,i / l``, is smaller are rejected (docs/model.md section 2.4); a nut above its elbow
#: (``D_h,i > 0``, the other assembly mode) is rejected whatever the margin.
FOREARM_SIN_MIN = 0.1

# --- trajectories

#: Fewest samples a trajectory may have (the derivative stencil has 5).
MIN_SAMPLES = 5

# --- motions from points (pmc_core.motions)

#: The timing laws along a path (:data:`pmc_core.motions.laws.LAWS`, docs/model.md 8.4).
MOTION_LAWS: Final = ("quintic", "septic")
#: The law of :func:`pmc_core.motions.pick_place` and :func:`~pmc_core.motions.waypoints`.
DEFAULT_LAW: Final = "quintic"
#: Most points :func:`pmc_core.motions.waypoints` takes.
MAX_WAYPOINTS = 64

# --- automatic critical points (pmc_core.scheduling.critical)

#: Gain on ``peak/rms - 1`` of the automatic rule.
AUTO_GAIN = 1.0
#: The gain :func:`schedule` uses with ``basis="torque"`` (unless ``gain`` is given). The torque
#: envelope carries a static (gravity) part that no retiming lowers, so the same peak/RMS
#: ratio asks for less slowing: with 1.0 the sped-up rest of the Adept cycle rose above the
#: slowed peaks (-15 % at 1 Hz); a scan over 1-4 Hz gives 10-13 % at 1 Hz for 0.3-0.45 and
#: 0.35 sits mid-plateau (12 % at 1 Hz, 12-14 % at 2-4 Hz).
AUTO_GAIN_TORQUE = 0.35

# --- optimal C_t (pmc_core.scheduling.optimal)

#: Iteration budget of one optimal C_t solve: the interior point's Newton steps (spline form)
#: or IPOPT's ``max_iter`` (eq. 2 form). The solve stops on it, never on the wall clock, so
#: an answer does not depend on the machine's load. The spline form converges on the Adept
#: cycle in 24-29 steps at 1-4 Hz, free or with a jerk cap (bench/bench_optimal.py); 200
#: leaves more than 5 times that.
DEFAULT_MAX_ITERATIONS = 200
#: Largest accepted ``max_iterations`` (of the optimal C_t and of the minimum cycle time).
MAX_ITERATIONS_LIMIT = 3000
#: Coefficients of the optimal C_t's spline form (uniform knots). The peak is limited by
#: them: on the Adept cycle at 1-4 Hz 40 come within 1.7-3.6 % of TOPP-RA's bound, 80
#: within 0.4-0.9 %, 100 within 0.3-0.6 % (bench/bench_optimal.py). Above 100 the motor
#: jerk of the chain rule (the cap's model) and that of the rebuilt trajectory part by more
#: than 0.1 % at a jerk cap of 2 (1.6 % at 120): the C_t varies too fast for the grid.
OPTIMAL_KNOTS = 100
#: Steps per knot span of the optimal C_t's default spline at least (100 knots: 10.3 steps
#: per span at 1001 samples; fewer knots on coarser grids, see the note above).
OPTIMAL_SAMPLES_PER_SPAN = 10
#: Coefficients of the spline form of the minimum cycle time (``ct_optimal``, uniform knots).
DEFAULT_KNOTS = 40
#: Default lower bound on C_t: the scheduled steps stay positive (``C_t > 0``).
CT_MIN = 1e-2

# --- minimum cycle time (pmc_core.topp.cycle_time)

#: Iteration budget of the ``ct_optimal`` solve (IPOPT's ``max_iter``); the Adept cycle
#: converges in 40-75 iterations at 1-4 Hz, with or without a jerk cap.
CYCLE_TIME_MAX_ITERATIONS = 300

# --- TOPP-RA comparison (pmc_core.topp)

#: Default number of TOPP-RA gridpoints over the whole cycle (shared among the segments in
#: proportion to their motor-space path length).
DEFAULT_GRIDPOINTS = 1000
#: Fewest grid intervals a segment gets.
MIN_SEGMENT_INTERVALS = 20
#: Largest accepted ``gridpoints``.
MAX_GRIDPOINTS = 20000
#: Default wall-clock budget per comparison (s). It only aborts (ComputeLimitError, HTTP 504):
#: every answered comparison stops on iteration counts, never on the clock.
DEFAULT_COMPUTE_LIMIT = 10.0
#: Default discretisation scheme of toppra: constraints at the start of each grid interval.
DEFAULT_DISCRETIZATION: Final = "collocation"

# --- closed loop (pmc_core.control.closed_loop)

#: Default controller: LQR with observer and feed-forward (eq. 17); ``"pid"`` the baseline.
DEFAULT_CONTROLLER: Final = "lqr"
#: Default controller sampling rate (Hz).
DEFAULT_CONTROL_RATE = 2000.0
#: Default plant RK4 steps per controller sample.
PLANT_SUBSTEPS = 1

# --- PID (pmc_core.control.pid)

#: Closed-loop bandwidth of the PID design (Hz), chosen on the 1 Hz cycle.
PID_BANDWIDTH_HZ = 25.0
#: Largest accepted bandwidth (Hz): far above any sampled loop's Nyquist rate, and low enough
#: that ``m w^3`` stays finite (above ~1e100 Hz it overflowed: OverflowError, or inf gains
#: that made the simulated torques NaN).
PID_BANDWIDTH_MAX_HZ = 1e9

# --- observer (pmc_core.control.observer)

#: Observer poles are this multiple of the dominant closed-loop pole magnitudes.
OBSERVER_POLE_FACTOR = 3.0
