"""TOPP-RA on the same path and dynamics as C_t, side by side, with the bound on peak torque.

- :mod:`.path`: rest-to-rest segments and their pose paths (toppra's path interface);
- :mod:`.constraints`: motor torque and speed limits as toppra constraints;
- :mod:`.solve`: segment solves with the viscous-friction fixed point and a compute budget;
- :mod:`.evaluate`: dense torque, speed and jerk of a TOPP-RA output;
- :mod:`.bound`: the lowest peak torque of any re-timing at the cycle time;
- :mod:`.compare`: :func:`compare_toppra`, the five methods measured alike;
- :mod:`.cycle_time`: :func:`minimum_cycle_time`, the C_t methods and TOPP-RA's time optimum.

Importing this package loads toppra (without the matplotlib it imports for its own debugging
plots: :mod:`.toppra_import`); :mod:`pmc_core` loads it on first use of these names.
"""

from . import toppra_import  # noqa: F401, I001  (first: before any module imports toppra)
from ..defaults import (
    DEFAULT_COMPUTE_LIMIT,
    DEFAULT_GRIDPOINTS,
    MAX_GRIDPOINTS,
    MIN_SEGMENT_INTERVALS,
)
from .compare import compare_toppra, time_optimal
from .constraints import SpeedConstraint, TorqueConstraint
from .cycle_time import minimum_cycle_time
from .path import PosePath, rest_segments, segment_path
from .result import MethodResult, ToppraComparison
from .solve import ComputeLimitError

__all__ = [
    "DEFAULT_COMPUTE_LIMIT",
    "DEFAULT_GRIDPOINTS",
    "MAX_GRIDPOINTS",
    "MIN_SEGMENT_INTERVALS",
    "ComputeLimitError",
    "MethodResult",
    "PosePath",
    "SpeedConstraint",
    "TorqueConstraint",
    "ToppraComparison",
    "compare_toppra",
    "minimum_cycle_time",
    "rest_segments",
    "segment_path",
    "time_optimal",
]
