"""Dynamics along a geometric path: ``tau = a(s) s_ddot + b(s) s_dot^2 + c(s)`` (the form of
TOPP-RA's second-order constraint and of the optimal C_t).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import PMCParameters, or_default
from .inputs import broadcast_rows, checked_poses, wrench_force
from .noc import noc_torques

Array = NDArray[np.float64]

__all__ = ["path_coefficients"]


def path_coefficients(
    poses: ArrayLike,
    dposes_ds: ArrayLike,
    d2poses_ds2: ArrayLike,
    params: PMCParameters | None = None,
    wrench: ArrayLike | None = None,
    *,
    check: bool = True,
) -> tuple[Array, Array, Array]:
    """Coefficients of ``tau = a(s) s_ddot + b(s) s_dot^2 + c(s)`` along a path ``x(s)``.

    Without viscous (and Coulomb) friction, which is not of this form (TOPP-RA's
    second-order constraint). ``a = tau(x, 0, x')``, ``b = tau(x, x', x'')`` without gravity and
    load, ``c = tau(x, 0, 0)`` with gravity and ``wrench``; one batch of 3N samples.

    Returns
    -------
    a, b, c : ndarray, each (N, 4)
    """
    P = or_default(params)
    x, _ = checked_poses(poses, P, check)
    n = x.shape[0]
    xs = broadcast_rows(dposes_ds, "dposes_ds", n)
    xss = broadcast_rows(d2poses_ds2, "d2poses_ds2", n)
    zero = np.zeros((n, 4))
    X = np.concatenate((x, x, x))
    grav = np.concatenate((np.zeros(2 * n), np.full(n, P.g)))
    fe = wrench_force(wrench, n)
    fext = None if fe is None else np.concatenate((zero, zero, fe))
    tau = noc_torques(
        X,
        np.concatenate((zero, xs, zero)),
        np.concatenate((xs, xss, zero)),
        P,
        grav,
        fext,
        False,
        0.0,
    )
    return tau[:n], tau[n : 2 * n], tau[2 * n :]
