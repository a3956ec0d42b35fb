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
#: Each law with its first three derivatives, built once.
_DERIVATIVES = {name: [p.deriv(k) if k else p for k in range(4)] for name, p in LAWS.items()}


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
    p, p1, p2, p3 = _DERIVATIVES[law]
    return p(u), p1(u), p2(u), p3(u)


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
