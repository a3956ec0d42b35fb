"""Minimum-order Luenberger observer of the velocity states (paper eq. 19-23, docs/model.md
section 7).

Partition ``A = [[0, A12], [0, A22]]``, ``B = [[0], [B2]]`` (eq. 19; ``sigma_p`` is measured
through ``psi``, ``sigma_v`` is not). With ``kappa = sigma_v - L sigma_p`` (eq. 20a),

``kappa_dot = U kappa + V sigma_p + Z tau``,  ``U = A22 - L A12``, ``V = U L``, ``Z = B2``
(eq. 20b, 21), and ``sigma~ = Phi kappa~ + Lambda sigma_p`` with ``Phi = [0; 1]``,
``Lambda = [1; L]`` (eq. 22-23). The estimation error ``kappa~ - kappa`` obeys
``d/dt (kappa~ - kappa) = U (kappa~ - kappa)``: the eigenvalues of ``U`` are the observer poles,
placed with :func:`scipy.signal.place_poles` on ``(A22^T, A12^T)``.

Default poles (:func:`default_observer_poles`): per drive,
``-OBSERVER_POLE_FACTOR * |lambda|`` for the two closed-loop poles of ``A - B K`` of smallest
magnitude (the dominant ones), i.e. real poles 3x faster than the dominant closed-loop
dynamics (repeated when those are a conjugate pair, which place_poles allows since
``rank A12 = 2`` per drive). Real poles keep the velocity estimate from ringing.

Discrete time (:meth:`MinimumOrderObserver.discretize`): the controller runs the observer at
its sampling rate, exactly discretised with ``tau`` held (zero-order hold, as applied to the
plant) and ``sigma_p`` interpolated linearly between samples (first-order hold).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from ..defaults import OBSERVER_POLE_FACTOR
from ..errors import DimensionError, ParameterError
from .lqr import DRIVE_INDICES, LQRDesign

__all__ = ["DiscreteObserver", "MinimumOrderObserver", "default_observer_poles", "design_observer"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class DiscreteObserver:
    """``kappa[k+1] = Ad kappa[k] + G0 sigma_p[k] + G1 (sigma_p[k+1] - sigma_p[k]) + Gt tau[k]``."""

    Ad: Array
    G0: Array
    G1: Array
    Gt: Array
    dt: float


@dataclass(frozen=True)
class MinimumOrderObserver:
    """Matrices of eq. 20-23 for the 4 velocity states of both drives.

    Attributes
    ----------
    L : ndarray (4, 4)
        Observer gain of eq. 20a.
    U, V, Z : ndarray (4, 4)
        Eq. 21.
    Phi, Lambda : ndarray (8, 4)
        Eq. 23.
    poles : ndarray (4,)
        Eigenvalues of ``U`` (1/s).
    """

    L: Array
    U: Array
    V: Array
    Z: Array
    Phi: Array
    Lambda: Array
    poles: NDArray[np.complex128]

    def kappa(self, sigma_p: ArrayLike, sigma_v: ArrayLike) -> Array:
        """``kappa = sigma_v - L sigma_p`` (eq. 20a); arrays (..., 4)."""
        return np.asarray(sigma_v, float) - np.asarray(sigma_p, float) @ self.L.T

    def derivative(self, kappa: ArrayLike, sigma_p: ArrayLike, tau: ArrayLike) -> Array:
        """``U kappa + V sigma_p + Z tau`` (eq. 20b); arrays (..., 4)."""
        return (
            np.asarray(kappa, float) @ self.U.T
            + np.asarray(sigma_p, float) @ self.V.T
            + np.asarray(tau, float) @ self.Z.T
        )

    def estimate(self, kappa: ArrayLike, sigma_p: ArrayLike) -> Array:
        """``sigma~ = Phi kappa + Lambda sigma_p`` (eq. 22), shape (..., 8)."""
        return np.asarray(kappa, float) @ self.Phi.T + np.asarray(sigma_p, float) @ self.Lambda.T

    def discretize(self, dt: float) -> DiscreteObserver:
        """Exact discretisation with ZOH on ``tau`` and FOH on ``sigma_p`` (step ``dt`` s)."""
        if not (np.isfinite(dt) and dt > 0):
            raise ParameterError(f"dt: must be > 0, got {dt}", field="dt")
        n = 4
        big = np.zeros((4 * n, 4 * n))
        big[:n, :n] = self.U
        big[:n, n : 2 * n] = self.V
        big[:n, 3 * n :] = self.Z
        big[n : 2 * n, 2 * n : 3 * n] = np.eye(n) / dt
        E = scipy.linalg.expm(big * dt)
        return DiscreteObserver(
            E[:n, :n], E[:n, n : 2 * n], E[:n, 2 * n : 3 * n], E[:n, 3 * n :], dt
        )


def default_observer_poles(design: LQRDesign, factor: float = OBSERVER_POLE_FACTOR) -> Array:
    """``-factor |lambda|`` of each drive's two dominant closed-loop poles, shape (4,)."""
    if not (np.isfinite(factor) and factor > 0):
        raise ParameterError(f"observer_factor: must be > 0, got {factor}", field="observer_factor")
    out: list[float] = []
    for d in (0, 1):
        mags = np.sort(np.abs(design.drive_poles(d)))
        out.extend(-factor * mags[:2])
    return np.asarray(out)


def design_observer(A: ArrayLike, B: ArrayLike, poles: ArrayLike) -> MinimumOrderObserver:
    """Place the observer poles (eq. 21) for the partitioned system of eq. 19.

    Parameters
    ----------
    A, B : array_like, shape (8, 8), (8, 4)
        Eq. 12 / 19 in the state order ``[sigma_p; sigma_v]``.
    poles : array_like, shape (4,)
        Desired eigenvalues of ``U`` (1/s), two per drive in the order of
        :data:`~pmc_core.control.lqr.DRIVE_INDICES`; negative real parts.

    Raises
    ------
    ParameterError
        Poles not in the open left half-plane or not placeable.
    """
    A_ = np.asarray(A, dtype=float)
    B_ = np.asarray(B, dtype=float)
    if A_.shape != (8, 8):
        raise DimensionError("A", "(8, 8)", A_.shape)
    if B_.shape != (8, 4):
        raise DimensionError("B", "(8, 4)", B_.shape)
    p = np.asarray(poles, dtype=complex)
    if p.shape != (4,):
        raise DimensionError("observer_poles", "(4,)", p.shape)
    if not (np.isfinite(p).all() and (p.real < 0).all()):
        raise ParameterError(
            "observer_poles: must have negative real parts", field="observer_poles"
        )
    A12, A22, B2 = A_[:4, 4:], A_[4:, 4:], B_[4:, :]
    L = np.zeros((4, 4))
    for d in (0, 1):
        ix = list(DRIVE_INDICES[d])
        pd = p[2 * d : 2 * d + 2]
        if np.all(pd.imag == 0):
            pd = pd.real
        try:
            res = scipy.signal.place_poles(A22[np.ix_(ix, ix)].T, A12[np.ix_(ix, ix)].T, pd)
        except ValueError as exc:
            raise ParameterError(
                f"observer_poles: cannot place {pd.tolist()} ({exc})", field="observer_poles"
            ) from exc
        L[np.ix_(ix, ix)] = res.gain_matrix.T
    U = A22 - L @ A12
    Phi = np.vstack((np.zeros((4, 4)), np.eye(4)))
    Lam = np.vstack((np.eye(4), L))
    return MinimumOrderObserver(L, U, U @ L, B2.copy(), Phi, Lam, np.linalg.eigvals(U))
