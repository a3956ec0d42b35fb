"""PID baseline: one independent loop per motor on ``psi``, no model feed-forward.

Tuning (done once, for the 1 Hz cycle, and kept at every frequency): each motor is modelled
as the rigid inertia ``m_i = I_ii(psi)`` (the diagonal of the 11-body motor-space inertia at
the design pose); the three closed-loop poles of ``m s^2 + kd s + kp + ki / s`` are placed at
``-omega`` (a triple pole) with ``omega = 2 pi PID_BANDWIDTH_HZ``:

``kp = 3 m omega^2``, ``kd = 3 m omega``, ``ki = m omega^3``.

:data:`PID_BANDWIDTH_HZ` = 25 Hz was chosen at 1 Hz: on the 1 Hz Adept cycle it tracks within
about 0.006 mm and 0.6 mrad with a peak torque of 0.5 N m (no saturation), and 25 Hz is 1/80
of the default 2 kHz sampling rate (ample phase margin for the sampled loop). The same gains
are used at every cycle frequency (the paper's baseline).

Discrete implementation at the controller's step ``dt``: the error is ``e = psi_d - psi_m``;
the derivative term is ``kd (psi_dot_d - w)`` with ``w`` the backward difference of the
measured angle through a first-order low-pass of time constant
``1 / (PID_DERIVATIVE_FILTER * omega)``; anti-windup by conditional integration (the
integrator is frozen while the output saturates in the direction that the error would push
it further).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..defaults import PID_BANDWIDTH_HZ, PID_BANDWIDTH_MAX_HZ
from ..dynamics import mass_matrix
from ..errors import DimensionError, ParameterError
from ..params import DEFAULT_PARAMETERS, PMCParameters

__all__ = ["PID_DERIVATIVE_FILTER", "PIDGains", "tune_pid"]

Array = NDArray[np.float64]

#: The derivative low-pass is this many times faster than the loop bandwidth.
PID_DERIVATIVE_FILTER = 10.0


@dataclass(frozen=True)
class PIDGains:
    """Per-motor PID gains, each (4,): ``kp`` N m/rad, ``ki`` N m/(rad s), ``kd`` N m s/rad.

    ``filter_time`` (s) is the derivative low-pass time constant; ``bandwidth_hz`` the design
    bandwidth and ``inertia`` (4,) the ``I_ii`` used (kg m^2).
    """

    kp: Array
    ki: Array
    kd: Array
    filter_time: float
    bandwidth_hz: float
    inertia: Array


def tune_pid(
    pose: ArrayLike,
    params: PMCParameters | None = None,
    *,
    bandwidth_hz: float = PID_BANDWIDTH_HZ,
) -> PIDGains:
    """Triple-pole PID gains per motor at ``pose`` (see the module docstring).

    Parameters
    ----------
    pose : array_like, shape (4,)
        Design pose (m, rad) for the inertia ``I_ii``.
    params : PMCParameters, optional
        The controller's model.
    bandwidth_hz : float
        ``omega / (2 pi)`` of the triple pole.
    """
    if not (np.isfinite(bandwidth_hz) and 0 < bandwidth_hz <= PID_BANDWIDTH_MAX_HZ):
        raise ParameterError(
            f"pid_bandwidth: must be in (0, {PID_BANDWIDTH_MAX_HZ:g}] Hz, got {bandwidth_hz}",
            field="pid_bandwidth",
        )
    x = np.asarray(pose, dtype=float)
    if x.shape != (4,):
        raise DimensionError("pose", "(4,)", x.shape)
    P = DEFAULT_PARAMETERS if params is None else params
    m = np.diag(np.asarray(mass_matrix(x[None, :], P)).reshape(4, 4)).copy()
    w = 2.0 * np.pi * float(bandwidth_hz)
    return PIDGains(
        kp=3.0 * m * w**2,
        ki=m * w**3,
        kd=3.0 * m * w,
        filter_time=1.0 / (PID_DERIVATIVE_FILTER * w),
        bandwidth_hz=float(bandwidth_hz),
        inertia=m,
    )
