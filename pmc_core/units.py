"""Units at the edges: the library works in SI and radians; inputs and answers may be in
millimetres and degrees. One table of factors, one place that checks a unit's name."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .errors import ParameterError

__all__ = ["ANGLE_TO_RAD", "LENGTH_TO_M", "AngleUnit", "LengthUnit", "pose_scale"]

LengthUnit = Literal["m", "mm"]
AngleUnit = Literal["rad", "deg"]

#: Factor from a length unit to metres.
LENGTH_TO_M: dict[str, float] = {"m": 1.0, "mm": 1e-3}
#: Factor from an angle unit to radians.
ANGLE_TO_RAD: dict[str, float] = {"rad": 1.0, "deg": math.pi / 180.0}


def pose_scale(length_unit: str = "m", angle_unit: str = "rad") -> NDArray[np.float64]:
    """Factors (4,) from a pose ``[x, y, z, phi]`` in these units to SI (m, rad).

    Raises
    ------
    ParameterError
        Naming ``length_unit`` or ``angle_unit`` when it is not one of the table's.
    """
    if length_unit not in LENGTH_TO_M:
        raise ParameterError(
            f"length_unit: must be 'm' or 'mm', got {length_unit!r}", field="length_unit"
        )
    if angle_unit not in ANGLE_TO_RAD:
        raise ParameterError(
            f"angle_unit: must be 'rad' or 'deg', got {angle_unit!r}", field="angle_unit"
        )
    lf, af = LENGTH_TO_M[length_unit], ANGLE_TO_RAD[angle_unit]
    return np.array([lf, lf, lf, af])
