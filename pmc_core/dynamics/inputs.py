"""Input handling shared by the dynamics functions: broadcast rows, the checked pose-space
state and the generalized force of an external wrench.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import DimensionError, ParameterError
from ..kinematics import as_samples, validate_poses
from ..params import PMCParameters

Array = NDArray[np.float64]

__all__ = ["broadcast_rows", "checked_poses", "wrench_force", "pose_state"]


def broadcast_rows(values: ArrayLike, field: str, n: int, width: int = 4) -> Array:
    """``(n, width)`` from ``(n, width)``, ``(1, width)`` or ``(width,)`` (broadcast)."""
    arr, _ = as_samples(values, field, width)
    if arr.shape[0] == n:
        return arr
    if arr.shape[0] == 1:
        return np.broadcast_to(arr, (n, width))
    raise DimensionError(field, f"({n}, {width}) or ({width},)", arr.shape)


def checked_poses(poses: ArrayLike, P: PMCParameters, check: bool) -> tuple[Array, bool]:
    x, single = as_samples(poses, "poses")
    if check:
        validate_poses(x, P)
    return x, single


def wrench_force(wrench: ArrayLike | None, n: int) -> Array | None:
    """Pose-space generalized force ``[f_x, f_y, f_z, n_z]`` of a wrench at C, (n, 4).

    The power of ``[n; f]`` on the peppermill (twist ``[phi_dot e_z; v_C]``) is
    ``n_z phi_dot + f . v_C``; ``n_x, n_y`` do no work (the constraint forces take them).
    """
    if wrench is None:
        return None
    w = broadcast_rows(wrench, "wrench", n, 6)
    if not np.isfinite(w).all():
        raise ParameterError("wrench: must be finite", field="wrench")
    return w[:, [3, 4, 5, 2]]


def pose_state(
    poses: ArrayLike,
    velocities: ArrayLike,
    accelerations: ArrayLike | None,
    P: PMCParameters,
    check: bool,
) -> tuple[Array, Array, Array, bool]:
    x, single = checked_poses(poses, P, check)
    n = x.shape[0]
    xd = broadcast_rows(velocities, "velocities", n)
    xdd = (
        np.zeros((n, 4))
        if accelerations is None
        else broadcast_rows(accelerations, "accelerations", n)
    )
    if check and not (np.isfinite(xd).all() and np.isfinite(xdd).all()):
        raise ParameterError("velocities/accelerations: must be finite", field="velocities")
    single = (
        single
        and np.ndim(velocities) == 1
        and (accelerations is None or np.ndim(accelerations) == 1)
    )
    return x, xd, xdd, single
