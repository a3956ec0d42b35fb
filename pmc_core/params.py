"""Robot parameters: the default set of docs/model.md section 4."""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ParameterError

__all__ = [
    "PMCParameters",
    "PARAMETER_UNITS",
    "DEFAULT_PARAMETERS",
    "LimitVerdict",
    "check_limits",
    "limit_vector",
    "or_default",
]

#: SI unit of every parameter, by name.
PARAMETER_UNITS: dict[str, str] = {
    "p": "m/rev",
    "q": "m/rev",
    "G": "1",
    "r": "m",
    "l": "m",
    "J_screw": "kg*m^2",
    "m_arm": "kg",
    "c_arm": "m",
    "I_arm": "kg*m^2",
    "m_forearm": "kg",
    "m_nut": "kg",
    "m_pm": "kg",
    "I_pm": "kg*m^2",
    "payload": "kg",
    "b_motor": "N*m*s/rad",
    "g": "m/s^2",
    "tau_max": "N*m",
    "omega_max": "rad/s",
}

_DESCRIPTIONS: dict[str, str] = {
    "p": "pitch of the C-drive screws",
    "q": "pitch of the peppermill screws",
    "G": "gear reduction of belt and strain-wave gear",
    "r": "arm length (drive axis to elbow)",
    "l": "forearm length (elbow to nut)",
    "J_screw": "axial inertia of a screw with its motor rotor",
    "m_arm": "mass of an arm with its carriage",
    "c_arm": "distance of the arm's centre of mass from the drive axis",
    "I_arm": "arm inertia about its centre of mass, axis parallel to the drive axis",
    "m_forearm": "mass of a forearm (uniform slender rod)",
    "m_nut": "mass of a nut (collar)",
    "m_pm": "mass of the peppermill (rod and gripper)",
    "I_pm": "peppermill inertia about +Z",
    "payload": "mass carried by the gripper, at C",
    "b_motor": "viscous friction at each motor",
    "g": "gravitational acceleration",
    "tau_max": "peak motor torque",
    "omega_max": "peak motor speed",
}

# Fields that may be zero; every other field must be strictly positive.
_NON_NEGATIVE = frozenset({"payload", "b_motor", "g"})


@dataclass(frozen=True)
class PMCParameters:
    """Geometry, inertia, friction and limits of the PMC (docs/model.md section 4).

    All values SI. Construct with keywords, e.g. ``PMCParameters(p=0.05, G=50.0)``;
    values are validated and a :class:`~pmc_core.errors.ParameterError` names the field.
    """

    p: float = 0.040
    q: float = 0.040
    G: float = 30.0
    r: float = 0.300
    l: float = 0.450
    J_screw: float = 2.0e-4
    m_arm: float = 1.5
    c_arm: float = 0.150
    I_arm: float = 0.010
    m_forearm: float = 0.5
    m_nut: float = 0.2
    m_pm: float = 1.5
    I_pm: float = 2.0e-3
    payload: float = 0.0
    b_motor: float = 2.0e-4
    g: float = 9.81
    tau_max: float = 10.0
    omega_max: float = 628.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
                raise ParameterError(
                    f"{f.name}: expected a number, got {type(value).__name__}", field=f.name
                )
            value = float(value)
            if not math.isfinite(value):
                raise ParameterError(f"{f.name}: must be finite, got {value}", field=f.name)
            if f.name in _NON_NEGATIVE:
                if value < 0.0:
                    raise ParameterError(f"{f.name}: must be >= 0, got {value}", field=f.name)
            elif value <= 0.0:
                raise ParameterError(f"{f.name}: must be > 0, got {value}", field=f.name)
            object.__setattr__(self, f.name, value)

    @property
    def m_platform(self) -> float:
        """Mass translating with C: peppermill plus payload (kg)."""
        return self.m_pm + self.payload

    def replace(self, **changes: Any) -> PMCParameters:
        """A copy with some fields changed (validated like the constructor)."""
        return PMCParameters.from_dict({**self.to_dict(), **changes})

    def to_dict(self) -> dict[str, float]:
        """Plain ``{name: value}`` dictionary."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> PMCParameters:
        """Build from a mapping; unknown names raise :class:`ParameterError`."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ParameterError(
                f"{unknown[0]}: unknown robot parameter (known: {', '.join(sorted(known))})",
                field=unknown[0],
            )
        return cls(**dict(data))

    @staticmethod
    def describe() -> dict[str, dict[str, Any]]:
        """Defaults with units and descriptions, by name."""
        defaults = PMCParameters().to_dict()
        return {
            name: {
                "value": defaults[name],
                "unit": PARAMETER_UNITS[name],
                "description": _DESCRIPTIONS[name],
            }
            for name in defaults
        }


DEFAULT_PARAMETERS = PMCParameters()


def or_default(params: PMCParameters | None) -> PMCParameters:
    """``params``, or the default set for ``None`` (every function's ``params=None``)."""
    return DEFAULT_PARAMETERS if params is None else params


def limit_vector(value: ArrayLike | float | None, default: float, name: str) -> NDArray[np.float64]:
    """Per-motor limits (4,) from one number, four numbers or ``None`` (``default`` for all).

    The one check of motor torque and speed limits: a :class:`ParameterError` naming ``name``
    unless every value is finite and > 0.
    """
    if value is None:
        return np.full(4, float(default))
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(4, float(arr))
    if arr.shape != (4,):
        raise ParameterError(
            f"{name}: expected a number or 4 values, got shape {arr.shape}", field=name
        )
    if not (np.isfinite(arr).all() and (arr > 0).all()):
        raise ParameterError(
            f"{name}: every value must be finite and > 0, got {arr.tolist()}", field=name
        )
    return arr


@dataclass(frozen=True)
class LimitVerdict:
    """Peaks (4,) measured against per-motor limits (4,): the largest ``peak / limit`` of the
    torques and of the speeds, and whether every motor keeps each (``<=``, exactly)."""

    torque_ratio: float
    speed_ratio: float
    torque_ok: bool
    speed_ok: bool

    @property
    def within(self) -> bool:
        """Every motor keeps both limits."""
        return self.torque_ok and self.speed_ok

    @property
    def torque_exceedance(self) -> float:
        """``torque_ratio - 1``: > 0 when a torque exceeds its limit."""
        return self.torque_ratio - 1.0


def check_limits(
    peak_torque: ArrayLike, peak_speed: ArrayLike, torque_limit: ArrayLike, speed_limit: ArrayLike
) -> LimitVerdict:
    """The one check of motor peaks against limits (every scheduler and TOPP-RA entry uses it).

    Parameters
    ----------
    peak_torque, peak_speed : array_like, shape (4,)
        Peak ``|tau|`` (N m) and ``|psi_dot|`` (rad/s) per motor.
    torque_limit, speed_limit : array_like, shape (4,) or scalar
        The limits, as :func:`limit_vector` gives them.
    """
    pt, ps = np.asarray(peak_torque, dtype=float), np.asarray(peak_speed, dtype=float)
    tl, sl = np.asarray(torque_limit, dtype=float), np.asarray(speed_limit, dtype=float)
    return LimitVerdict(
        torque_ratio=float(np.max(pt / tl)),
        speed_ratio=float(np.max(ps / sl)),
        torque_ok=bool((pt <= tl).all()),
        speed_ok=bool((ps <= sl).all()),
    )
