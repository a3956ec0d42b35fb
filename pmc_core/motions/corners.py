"""The symmetric clothoid pair that rounds one corner of a polyline (docs/model.md section 8.2).

A corner at the vertex ``V`` between the unit directions ``u1`` (in) and ``u2`` (out), of
deflection ``delta`` in ``(0, pi)``, is replaced from ``V - b u1`` to ``V + b u2`` (``b`` the
blend) by two Euler spirals of arc length ``Ls`` each, mirror images about the corner's
bisector: the curvature rises linearly in arc length from 0 to ``delta / Ls`` and falls back
to 0, the tangent turns by ``delta / 2`` on each. The path stays parameterised by its exact
arc length ``sigma`` in ``[0, 2 Ls]``, and with the in-plane normal ``n`` (``u2 = cos delta u1
+ sin delta n``) and ``theta`` the tangent's angle from ``u1``:

* first spiral, ``sigma <= Ls``: ``theta = delta sigma² / (2 Ls²)``,
  ``P = V - b u1 + X(sigma) u1 + Y(sigma) n``;
* second, ``rho = 2 Ls - sigma``: ``theta = delta - delta rho² / (2 Ls²)``,
  ``P = V + b u2 - X(rho) u2 - Y(rho) m`` with ``m = sin delta u1 - cos delta n``;

where ``X + iY`` is the unit spiral scaled by ``Ls / z``, ``z = sqrt(delta / pi)``:
``X(r) = (Ls/z) C(z r/Ls)``, ``Y(r) = (Ls/z) S(z r/Ls)`` (Fresnel integrals,
:func:`scipy.special.fresnel`). The derivatives in arc length are closed forms:
``P' = t = cos theta u1 + sin theta n``, ``P'' = kappa n_t`` with ``n_t = -sin theta u1 +
cos theta n`` and ``kappa = delta min(sigma, rho) / Ls²``, ``P''' = kappa' n_t - kappa² t``
with ``kappa' = +-delta / Ls²``. The symmetry puts ``V`` at
``b = (Ls / z) (C(z) + S(z) tan(delta / 2))`` from either end: :func:`spiral_length` inverts
it in closed form.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.special import fresnel

__all__ = ["spiral_length", "corner_states"]

Array = NDArray[np.float64]


def spiral_length(blend: Array | float, delta: Array | float) -> Array:
    """Arc length ``Ls`` of each spiral of the pair that rounds a corner within ``blend``.

    Parameters
    ----------
    blend : float or ndarray
        Distance from the vertex along each leg where the rounding starts (m), > 0.
    delta : float or ndarray
        Deflection of the corner (rad), in ``(0, pi)``.

    Returns
    -------
    ndarray
        ``Ls`` (m), so that the pair spans ``2 Ls``; ``Ls -> blend`` as ``delta -> 0``.
    """
    d = np.asarray(delta, dtype=float)
    z = np.sqrt(d / np.pi)
    S, C = fresnel(z)
    return np.asarray(blend * z / (C + S * np.tan(0.5 * d)), dtype=float)


def corner_states(
    sigma: Array,
    half: Array,
    delta: Array,
    start: Array,
    end: Array,
    frame: tuple[Array, Array, Array, Array],
) -> tuple[Array, Array, Array, Array]:
    """Position and its first three arc-length derivatives on clothoid pairs (module doc).

    Parameters
    ----------
    sigma : ndarray, shape (M,)
        Arc length from each sample's corner start (m), in ``[0, 2 half]``.
    half, delta : ndarray, shape (M,)
        ``Ls`` (m) and the deflection (rad) of each sample's corner.
    start, end : ndarray, shape (M, 3)
        ``V - b u1`` and ``V + b u2`` of each sample's corner (m).
    frame : 4 ndarrays, shape (M, 3)
        ``u1, n, u2, m`` of each sample's corner (unit vectors).

    Returns
    -------
    P, P', P'', P''' : ndarray, shape (M, 3)
        m, 1, 1/m, 1/m².
    """
    u1, n, u2, m = frame
    first = sigma <= half
    rho = np.where(first, sigma, 2.0 * half - sigma)
    z = np.sqrt(delta / np.pi)
    S, C = fresnel(z * rho / half)
    scale = half / z
    X, Y = (scale * C)[:, None], (scale * S)[:, None]
    P = np.where(first[:, None], start + X * u1 + Y * n, end - (X * u2 + Y * m))
    inv2 = 1.0 / (half * half)
    theta = delta * rho * rho * 0.5 * inv2
    theta = np.where(first, theta, delta - theta)
    kappa = (delta * rho * inv2)[:, None]
    dkappa = (np.where(first, delta, -delta) * inv2)[:, None]
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    t = c * u1 + s * n
    nt = c * n - s * u1
    return P, t, kappa * nt, dkappa * nt - kappa * kappa * t
