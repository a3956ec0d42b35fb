"""Timing laws along a path, at rest at both ends (docs/model.md section 8.4).

A law is a polynomial ``sigma(tau)`` on ``[0, 1]`` with ``sigma(0) = 0``, ``sigma(1) = 1``:

``quintic``
    ``10 tau^3 - 15 tau^4 + 6 tau^5``: zero velocity and acceleration at both ends (C²).
``septic``
    ``35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7``: zero jerk too (C³); the Adept cycle's
    4-5-6-7 law (docs/model.md section 5).

The same polynomial is the smoothstep of ``phi`` along the path (:func:`smoothstep`), so
``phi`` is as smooth as the timing.
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import Polynomial
from numpy.typing import NDArray

__all__ = ["LAWS", "smoothstep", "path_timing"]

Array = NDArray[np.float64]

#: The timing laws by name: their polynomial ``sigma(tau)``.
LAWS: dict[str, Polynomial] = {
    "quintic": Polynomial([0.0, 0.0, 0.0, 10.0, -15.0, 6.0]),
    "septic": Polynomial([0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0]),
}
#: Each law and its first three derivatives as ``(z, c)``: ``u^z (c_0 + c_1 u + ...)`` with
#: the powers of ``u`` the polynomial starts with taken out, built once.
_FACTORED = {
    name: [
        (int(np.flatnonzero(q.coef)[0]), tuple(float(c) for c in np.trim_zeros(q.coef, "f")))
        for q in (p.deriv(k) if k else p for k in range(4))
    ]
    for name, p in LAWS.items()
}


def _evaluate(z: int, c: tuple[float, ...], u: Array, powers: list[Array]) -> Array:
    """``u^z`` (from ``powers``) times the Horner sum of ``c`` at ``u``: a dozen in-place
    array operations (``Polynomial.__call__`` costs ~45 us a call at 1001 samples)."""
    out = np.full_like(u, c[-1])
    for a in c[-2::-1]:
        out *= u
        out += a
    if z:
        out *= powers[z]
    return out


def smoothstep(law: str, u: Array) -> tuple[Array, Array, Array, Array]:
    """The law's polynomial and its first three derivatives at ``u`` (any shape, in [0, 1]).

    Parameters
    ----------
    law : {"quintic", "septic"}
        A key of :data:`LAWS` (checked by the caller).
    u : ndarray
        Normalised parameter (1).

    Returns
    -------
    sigma, sigma', sigma'', sigma''' : ndarray, shape of ``u``
    """
    u = np.asarray(u, dtype=float)
    terms = _FACTORED[law]
    powers = [np.ones_like(u), u]
    for _ in range(2, max(z for z, _ in terms) + 1):
        powers.append(powers[-1] * u)
    f, f1, f2, f3 = (_evaluate(z, c, u, powers) for z, c in terms)
    return f, f1, f2, f3


def path_timing(
    law: str, times: Array, cycle_time: float, round_trip: bool
) -> tuple[Array, Array, Array, Array]:
    """The path fraction ``f(t) = s(t) / L`` and its first three time derivatives.

    Parameters
    ----------
    law : {"quintic", "septic"}
        Timing law (checked by the caller).
    times : ndarray, shape (N,)
        Sample times in ``[0, cycle_time]`` (s).
    cycle_time : float
        ``T`` (s): one leg from rest to rest, or with ``round_trip`` the way out on
        ``[0, T/2]`` and the way back, ``f(t) = f(T - t)``, on ``[T/2, T]``.
    round_trip : bool
        Out and back along the same path.

    Returns
    -------
    f, f_dot, f_ddot, f_dddot : ndarray, shape (N,)
        1, 1/s, 1/s², 1/s³; zero rates at the rests (the ends, and ``T/2`` on a round trip).
    """
    if round_trip:
        leg = 0.5 * cycle_time
        back = times > leg
        tau = np.where(back, cycle_time - times, times) / leg
        rate = np.where(back, -1.0, 1.0) / leg
    else:
        tau = times / cycle_time
        rate = np.full_like(times, 1.0 / cycle_time)
    f, f1, f2, f3 = smoothstep(law, np.clip(tau, 0.0, 1.0))
    return f, f1 * rate, f2 * rate**2, f3 * rate**3
