"""Motor torque and speed limits as toppra constraints (its canonical linear form)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from toppra.constraint import DiscretizationType, LinearConstraint
from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

Array = NDArray[np.float64]

__all__ = ["TorqueConstraint", "SpeedConstraint"]


class TorqueConstraint(LinearConstraint):
    """Motor torque limits ``|a u + b x + c + c_extra| <= limit`` from precomputed arrays.

    Parameters
    ----------
    a, b, c : ndarray, shape (N+1, 4)
        Path coefficients at the gridpoints (N m per unit ``sdd`` / ``sd^2`` / 1).
    limit : ndarray, shape (4,)
        Torque limit per motor (N m); change it with :meth:`set_limit`.
    interpolation : bool
        toppra's interpolation discretisation (constraints at both ends of each interval)
        instead of collocation (at its start only).
    """

    def __init__(self, a: Array, b: Array, c: Array, limit: Array, *, interpolation: bool):
        super().__init__()
        self.a, self.b, self.c = a, b, c
        self.c_extra = np.zeros_like(c)
        self.dof = 4
        self.identical = True
        self._F = np.vstack((np.eye(4), -np.eye(4)))
        self.set_limit(limit)
        self.set_discretization_type(
            DiscretizationType.Interpolation if interpolation else DiscretizationType.Collocation
        )
        self._format_string = "    Motor torque limits from precomputed coefficients\n"

    def set_limit(self, limit: Array) -> None:
        self.limit = np.asarray(limit, dtype=float)
        self._g = np.concatenate((self.limit, self.limit))

    def compute_constraint_params(self, path: Any, gridpoints: Array) -> tuple[Any, ...]:
        if len(gridpoints) != self.a.shape[0]:
            raise ValueError(
                f"gridpoints: expected {self.a.shape[0]} points, found {len(gridpoints)}"
            )
        c = self.c + self.c_extra
        if self.discretization_type == DiscretizationType.Collocation:
            return self.a, self.b, c, self._F, self._g, None, None
        return canlinear_colloc_to_interpolate(
            self.a, self.b, c, self._F, self._g, None, None, gridpoints, identical=True
        )


class SpeedConstraint(LinearConstraint):
    """Motor speed limits ``|psi'(s)| sd <= omega`` as bounds on ``x = sd^2``.

    Parameters
    ----------
    dpsi_ds : ndarray, shape (N+1, 4)
        Motor angle derivatives along the path at the gridpoints (rad per unit ``s``).
    limit : ndarray, shape (4,)
        Speed limit per motor (rad/s).
    """

    def __init__(self, dpsi_ds: Array, limit: Array):
        super().__init__()
        self.dof = 4
        with np.errstate(divide="ignore"):
            ratio = np.asarray(limit)[None, :] / np.abs(dpsi_ds)
        x_max = np.minimum(np.min(ratio, axis=1) ** 2, 1e16)
        self.xbound = np.column_stack((np.zeros_like(x_max), x_max))
        self._format_string = "    Motor speed limits\n"

    def compute_constraint_params(self, path: Any, gridpoints: Array) -> tuple[Any, ...]:
        return None, None, None, None, None, None, self.xbound
