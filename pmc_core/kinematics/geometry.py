"""The geometry every kinematic function shares (docs/model.md section 2): the C-drive
Jacobian ``J_C``, the nut heights and each limb's elbow angle from its nut's position.

Each limb ``i`` is a planar two-link chain in the plane normal to its drive axis: the elbow
``E = r (cos g, sin g)`` and the nut ``P = (w, h)`` with ``w = yc, h = h1`` for limb 1 and
``w = xc, h = h2`` for limb 2, ``|P - E| = l``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import DimensionError
from ..params import PMCParameters, or_default

__all__ = ["TWO_PI", "Array", "as_samples", "drive_matrix", "nut_heights", "limb_geometry"]
__all__ += ["elbow_trig"]

#: One turn (rad).
TWO_PI = 2.0 * np.pi

Array = NDArray[np.float64]


def as_samples(values: ArrayLike, field: str, width: int = 4) -> tuple[Array, bool]:
    """``(N, width)`` float array from ``(N, width)`` or ``(width,)``; flag for a single row."""
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1 and arr.shape[0] == width:
        return arr[None, :], True
    if arr.ndim != 2 or arr.shape[1] != width:
        raise DimensionError(field, f"(N, {width}) or ({width},)", arr.shape)
    return arr, False


def drive_matrix(params: PMCParameters | None = None) -> Array:
    """The C-drive Jacobian ``J_C`` of eq. 3b, ``psi = J_C d``.

    ``G`` in both blocks (docs/model.md section 2).
    """
    P = or_default(params)
    a, b = TWO_PI / P.p, P.G
    return np.array([[a, b, 0, 0], [-a, b, 0, 0], [0, 0, a, b], [0, 0, -a, b]], dtype=float)


def nut_heights(x: Array, q: float) -> tuple[Array, Array]:
    s = q * x[:, 3] / TWO_PI
    return x[:, 2] - s, x[:, 2] + s


def limb_geometry(w: Array, h: Array, P: PMCParameters) -> tuple[Array, Array, Array]:
    """Elbow angle ``g = alpha + beta``, ``cos beta`` and ``k`` for nut coordinates (w, h)."""
    k = np.sqrt(w * w + h * h)
    alpha = np.arctan(h / w)
    cos_beta = (P.r**2 - P.l**2 + k**2) / (2.0 * P.r * k)
    beta = np.arccos(np.clip(cos_beta, -1.0, 1.0))
    return alpha + beta, cos_beta, k


def elbow_trig(
    w: Array, h: Array, P: PMCParameters, angle: bool = True
) -> tuple[Array | None, Array, Array]:
    """``g``, ``cos g``, ``sin g`` without evaluating cos/sin (slow ufuncs).

    ``cos alpha = w/k``, ``sin alpha = h/k`` (w > 0) and ``sin beta = sqrt(1 - cos^2 beta)``
    (beta in [0, pi]) give ``cos(alpha + beta)`` and ``sin(alpha + beta)`` by the sum rules.
    Without ``angle`` the angle itself (arctan, arccos) is skipped: ``g`` is ``None``.
    """
    if angle:
        g, cb, k = limb_geometry(w, h, P)
    else:
        g, k = None, np.sqrt(w * w + h * h)
        cb = (P.r**2 - P.l**2 + k * k) / (2.0 * P.r * k)
    cb = np.clip(cb, -1.0, 1.0)
    sb = np.sqrt(1.0 - cb * cb)
    ca, sa = w / k, h / k
    return g, ca * cb - sa * sb, sa * cb + ca * sb
