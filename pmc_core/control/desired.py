"""The desired motion on the controller's sample grid, computed once before the loop.

The trajectory's poses are interpolated by a quintic spline (:data:`SPLINE_DEGREE`) and
differentiated exactly at the controller's sample times ``t_k = t_0 + k dt``; the motor
profiles ``psi_d``, ``psi_dot_d`` follow by the chain rule, and the feed-forward torque
``tau_d`` of eq. 17 is the inverse dynamics of the controller's model.

``tau_d[k]`` is the desired torque at the middle of the hold interval, ``t_k + dt / 2``: the
held torque then matches the continuous profile to O(dt^2). Sampling it at ``t_k`` instead
delays the feed-forward by half a sample, an O(dt) tracking error that, with a perfect
model, was ~99 % of LQR's error at 4 Hz (0.013 mm against 8e-5 mm).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import make_interp_spline

from .. import dynamics
from ..errors import ParameterError
from ..kinematics import joint_derivatives
from ..params import PMCParameters
from ..trajectory import PoseTrajectory

__all__ = [
    "SPLINE_DEGREE",
    "DesiredMotion",
    "desired_motion",
    "feedforward_torque",
    "interpolate_poses",
    "sample_times",
]

Array = NDArray[np.float64]

#: Spline degree of the desired-motion interpolation.
SPLINE_DEGREE = 5


@dataclass(frozen=True)
class DesiredMotion:
    """The desired motion at the controller's ``K`` sample times.

    Attributes
    ----------
    dt : float
        Controller sampling step (s).
    time : ndarray (K,)
        Sample times ``t_k = t_0 + k dt`` (s).
    poses, velocities : ndarray (K, 4)
        ``x_d`` and ``x_dot_d`` (m, rad; m/s, rad/s).
    psi, psi_dot : ndarray (K, 4)
        Motor angles and rates of the controller's model (rad, rad/s).
    torque : ndarray (K, 4)
        Feed-forward ``tau_d`` of eq. 17 held over ``[t_k, t_k + dt]`` (N m).
    """

    dt: float
    time: Array
    poses: Array
    velocities: Array
    psi: Array
    psi_dot: Array
    torque: Array


def sample_times(trajectory: PoseTrajectory, rate: float) -> Array:
    """Controller sample times ``t_0 + k / rate`` within the trajectory, shape (K,), K >= 3.

    Raises
    ------
    ParameterError
        ``rate`` gives fewer than 2 steps over the trajectory's duration.
    """
    dt = 1.0 / rate
    n_steps = int(math.floor(trajectory.duration * rate + 1e-9))
    if n_steps < 2:
        raise ParameterError(
            f"control_rate: {rate} Hz gives fewer than 2 samples over {trajectory.duration} s",
            field="control_rate",
        )
    return trajectory.times[0] + dt * np.arange(n_steps + 1)


def interpolate_poses(trajectory: PoseTrajectory, times: Array) -> tuple[Array, Array, Array]:
    """Poses, velocities and accelerations of the quintic interpolating spline at ``times``."""
    spl = make_interp_spline(trajectory.times, trajectory.poses, k=SPLINE_DEGREE)
    return spl(times), spl(times, 1), spl(times, 2)


def feedforward_torque(
    trajectory: PoseTrajectory,
    times: Array,
    dt: float,
    model: PMCParameters,
    wrench: Array | None,
) -> Array:
    """Feed-forward ``tau_d`` held over ``[t_k, t_k + dt]``, shape (K, 4) (eq. 17).

    The inverse dynamics of ``model`` at the interval's midpoint (clipped to the trajectory's
    end), which the held value matches to O(dt^2); ``tau_d(t_k)`` would lag by ``dt / 2``.
    """
    th = np.minimum(times + 0.5 * dt, trajectory.times[-1])
    xh, vh, ah = interpolate_poses(trajectory, th)
    return np.asarray(dynamics.inverse_dynamics(xh, vh, ah, model, wrench, check=False))


def desired_motion(
    trajectory: PoseTrajectory,
    rate: float,
    model: PMCParameters,
    wrench: Array | None,
) -> DesiredMotion:
    """Sample ``trajectory`` for a controller running at ``rate`` (Hz) on ``model``.

    Parameters
    ----------
    trajectory : PoseTrajectory
        The motion to track.
    rate : float
        Controller sampling rate (Hz), > 0.
    model : PMCParameters
        The controller's model (motor profiles and ``tau_d``).
    wrench : ndarray (6,) or None
        Constant external wrench ``[n; f]`` at C of the model.

    Returns
    -------
    DesiredMotion
    """
    dt = 1.0 / rate
    t = sample_times(trajectory, rate)
    xd, vd, ad = interpolate_poses(trajectory, t)
    psi_d, psid_d, _, _ = joint_derivatives(xd, vd, ad, None, model, check=False)
    tau_d = feedforward_torque(trajectory, t, dt, model, wrench)
    return DesiredMotion(dt, t, xd, vd, psi_d, psid_d, tau_d)
