"""Dynamic parameter identification (docs/model.md section 3.5): the base parameters and the
regressor ``tau = Y theta``, weighted least squares on a logged motion, and the excitation
motion to log.

Modules: :mod:`~pmc_core.identification.regressor` (base parameters, ``Y``, the map back to a full
parameter set), :mod:`~pmc_core.identification.estimate` (:func:`identify`) and
:mod:`~pmc_core.identification.excitation` (:func:`excitation_trajectory`).
"""

from .estimate import (
    DEFAULT_CUTOFF_HZ,
    IDENTIFICATION_MESSAGES,
    Identification,
    IdentificationStatus,
    check_log,
    identify,
)
from .excitation import excitation_trajectory
from .regressor import (
    BASE_NAMES,
    BASE_UNITS,
    base_parameters,
    motor_regressor,
    parameters_from_base,
    regressor,
)

__all__ = [
    "BASE_NAMES",
    "BASE_UNITS",
    "DEFAULT_CUTOFF_HZ",
    "IDENTIFICATION_MESSAGES",
    "Identification",
    "IdentificationStatus",
    "base_parameters",
    "check_log",
    "excitation_trajectory",
    "identify",
    "motor_regressor",
    "parameters_from_base",
    "regressor",
]
