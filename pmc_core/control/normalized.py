"""Normalised, dimensionally homogeneous controller states (paper eq. 6-9, docs/model.md section 7).

With the cycle frequency ``f`` (Hz), the C-drive pitch ``p`` and the gear ratio ``G``, the
motor angles ``psi`` (rad) and rates ``psi_dot`` (rad/s) map to

* ``sigma_p = J_p psi``, ``J_p = (p f / 2) H`` (eq. 7), i.e. ``[2 pi f u_i, G p f theta_i]``
  (eq. 6);
* ``sigma_v = J_v psi_dot``, ``J_v = (p / (4 pi)) H = J_p / (2 pi f)`` (eq. 8b);
* ``sigma = [sigma_p; sigma_v] = blockdiag(J_p, J_v) [psi; psi_dot]`` (eq. 9),

with ``H = blockdiag([[1, -1], [1, 1]], [[1, -1], [1, 1]])``. Every component of ``sigma`` is in
m/s. ``H H^T = 2 * 1``, so ``J_p`` is a multiple of an orthogonal matrix: its condition number
in the weighted Frobenius norm (:func:`weighted_frobenius_norm`) is exactly 1, while that of the
drive Jacobian ``J_C`` is large (the pitch makes ``2 pi / p`` and ``G`` differ by ~5x).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import DimensionError, ParameterError
from ..params import DEFAULT_PARAMETERS, PMCParameters

__all__ = [
    "H_MATRIX",
    "check_frequency",
    "position_matrix",
    "velocity_matrix",
    "state_matrix",
    "normalized_states",
    "weighted_frobenius_norm",
    "condition_number",
]

Array = NDArray[np.float64]

_H2 = np.array([[1.0, -1.0], [1.0, 1.0]])
#: ``H`` of eq. 7 / 8b: the sum/difference pattern of each C-drive's two motors.
H_MATRIX: Array = np.kron(np.eye(2), _H2)
H_MATRIX.setflags(write=False)


def check_frequency(frequency: float, field: str = "frequency") -> float:
    """``frequency`` as a finite float > 0 (Hz), else :class:`ParameterError`."""
    try:
        f = float(frequency)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{field}: expected a number, got {frequency!r}", field=field) from exc
    if not (np.isfinite(f) and f > 0.0):
        raise ParameterError(f"{field}: must be finite and > 0 Hz, got {frequency}", field=field)
    return f


def position_matrix(frequency: float, params: PMCParameters | None = None) -> Array:
    """``J_p = (p f / 2) H`` of eq. 7 (m/s per rad), shape (4, 4)."""
    P = DEFAULT_PARAMETERS if params is None else params
    return 0.5 * P.p * check_frequency(frequency) * H_MATRIX


def velocity_matrix(params: PMCParameters | None = None) -> Array:
    """``J_v = (p / (4 pi)) H`` of eq. 8b (m per rad), shape (4, 4)."""
    P = DEFAULT_PARAMETERS if params is None else params
    return P.p / (4.0 * np.pi) * H_MATRIX


def state_matrix(frequency: float, params: PMCParameters | None = None) -> Array:
    """``blockdiag(J_p, J_v)`` of eq. 9, shape (8, 8): ``sigma = S [psi; psi_dot]``."""
    S = np.zeros((8, 8))
    S[:4, :4] = position_matrix(frequency, params)
    S[4:, 4:] = velocity_matrix(params)
    return S


def normalized_states(
    psi: ArrayLike,
    psi_dot: ArrayLike,
    frequency: float,
    params: PMCParameters | None = None,
) -> Array:
    """``sigma = [J_p psi, J_v psi_dot]`` (eq. 9).

    Parameters
    ----------
    psi, psi_dot : array_like, shape (N, 4)
        Motor angles (rad) and rates (rad/s).
    frequency : float
        Cycle frequency ``f`` (Hz).

    Returns
    -------
    ndarray, shape (N, 8)
        ``sigma`` in m/s.
    """
    a = np.asarray(psi, dtype=float)
    b = np.asarray(psi_dot, dtype=float)
    if a.ndim != 2 or a.shape[1] != 4:
        raise DimensionError("psi", "(N, 4)", a.shape)
    if b.shape != a.shape:
        raise DimensionError("psi_dot", f"({a.shape[0]}, 4)", b.shape)
    return np.hstack((a @ position_matrix(frequency, params).T, b @ velocity_matrix(params).T))


def weighted_frobenius_norm(a: ArrayLike) -> float:
    """``||A||_W = sqrt(tr(A W A^T))`` with ``W = (1/n) 1`` for an ``n x n`` matrix.

    The normalisation makes ``||1||_W = 1`` (Angeles' weighted Frobenius norm, used by the
    paper for the condition number of ``J_p``).
    """
    m = np.asarray(a, dtype=float)
    if m.ndim != 2 or m.shape[0] != m.shape[1]:
        raise DimensionError("a", "(n, n)", m.shape)
    return float(np.sqrt(np.trace(m @ m.T) / m.shape[0]))


def condition_number(a: ArrayLike) -> float:
    """``kappa(A) = ||A||_W ||A^-1||_W`` in the weighted Frobenius norm; 1 iff A is isotropic."""
    m = np.asarray(a, dtype=float)
    return weighted_frobenius_norm(m) * weighted_frobenius_norm(np.linalg.inv(m))
