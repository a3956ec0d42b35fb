"""Control of the PMC (paper section 5, docs/model.md section 7).

- :mod:`.normalized`: normalised states ``sigma`` (eq. 6-9), weighted-Frobenius condition number;
- :mod:`.lqr`: per-C-drive LQR from the CARE with cross term (eq. 10-17);
- :mod:`.observer`: minimum-order Luenberger observer of ``sigma_v`` (eq. 19-23);
- :mod:`.pid`: the PID baseline;
- :mod:`.closed_loop`: sampled closed loop on the 11-body plant (:func:`simulate_closed_loop`),
  built from :mod:`.desired` (the desired motion on the controller grid), :mod:`.controllers`
  (one class per controller, one ``step``), :mod:`.loop` (encoder, ZOH, RK4 plant) and
  :mod:`.result` (:class:`SimulationResult`, the post-processing);
- :mod:`.sweep`: PID / LQR / LQR + velocity scheduling at 1-4 Hz (Fig. 8-9).
"""

from .closed_loop import (
    CONTROLLERS,
    DEFAULT_CONTROL_RATE,
    SimulationResult,
    adept_design_pose,
    simulate_adept,
    simulate_closed_loop,
)
from .lqr import (
    DEFAULT_Q_P,
    DEFAULT_Q_V,
    DEFAULT_R,
    LQRDesign,
    care_residual,
    default_weights,
    design_lqr,
    design_pose,
    drive_inertia,
    solve_lqr,
    state_space,
)
from .normalized import (
    condition_number,
    normalized_states,
    position_matrix,
    state_matrix,
    velocity_matrix,
    weighted_frobenius_norm,
)
from .observer import (
    OBSERVER_POLE_FACTOR,
    DiscreteObserver,
    MinimumOrderObserver,
    default_observer_poles,
    design_observer,
)
from .pid import PID_BANDWIDTH_HZ, PIDGains, tune_pid
from .sweep import SweepResult, control_sweep, format_table

__all__ = [
    "CONTROLLERS",
    "DEFAULT_CONTROL_RATE",
    "DEFAULT_Q_P",
    "DEFAULT_Q_V",
    "DEFAULT_R",
    "OBSERVER_POLE_FACTOR",
    "PID_BANDWIDTH_HZ",
    "DiscreteObserver",
    "LQRDesign",
    "MinimumOrderObserver",
    "PIDGains",
    "SimulationResult",
    "SweepResult",
    "adept_design_pose",
    "care_residual",
    "condition_number",
    "control_sweep",
    "default_observer_poles",
    "default_weights",
    "design_lqr",
    "design_observer",
    "design_pose",
    "drive_inertia",
    "format_table",
    "normalized_states",
    "position_matrix",
    "simulate_adept",
    "simulate_closed_loop",
    "solve_lqr",
    "state_matrix",
    "state_space",
    "tune_pid",
    "velocity_matrix",
    "weighted_frobenius_norm",
]
