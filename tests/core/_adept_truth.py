"""The analytic Adept cycle (docs/model.md section 5) and its exact time derivatives.

The go leg is ``s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7`` with ``tau = 2t/T``, the
return leg ``x(t) = x(T - t)``; the pose derivatives follow from the law by the chain rule
(numpy's polynomial derivatives of ``s``), independently of any grid differentiation.
"""

import numpy as np
from numpy.polynomial import Polynomial

from pmc_core import inverse_dynamics, joint_derivatives

LAW = Polynomial([0, 0, 0, 0, 35, -84, 70, -20])
START = np.array([0.150, 0.150 + 0.300 / np.sqrt(2.0), -0.450])
LENGTH, LIFT, ROTATION = 0.300, 0.025, -np.pi
DIRECTION = np.array([1.0, -1.0]) / np.sqrt(2.0)


def adept_states(t, T=1.0):
    """Poses, pose velocities and accelerations (M, 4) of the analytic cycle at times ``t``."""
    t = np.asarray(t, dtype=float)
    go = t <= T / 2
    tau = 2.0 * np.where(go, t, T - t) / T
    dtau = np.where(go, 2.0 / T, -2.0 / T)
    s, s1, s2 = LAW(tau), LAW.deriv(1)(tau) * dtau, LAW.deriv(2)(tau) * dtau**2
    u = 2.0 * s - 1.0
    g, g1, g2 = LIFT * (1.0 - u**8), -16.0 * LIFT * u**7, -224.0 * LIFT * u**6
    x = np.column_stack(
        [START[0] + LENGTH * s * DIRECTION[0], START[1] + LENGTH * s * DIRECTION[1],
         START[2] + g, ROTATION * s]
    )  # fmt: skip
    v = np.column_stack([LENGTH * s1 * DIRECTION[0], LENGTH * s1 * DIRECTION[1], g1 * s1,
                         ROTATION * s1])  # fmt: skip
    a = np.column_stack([LENGTH * s2 * DIRECTION[0], LENGTH * s2 * DIRECTION[1],
                         g2 * s1**2 + g1 * s2, ROTATION * s2])  # fmt: skip
    return x, v, a


def adept_truth(t, T=1.0, params=None):
    """``psi, psi_dot, psi_ddot, torque`` (M, 4) of the analytic cycle at ``t``."""
    x, v, a = adept_states(t, T)
    psi, pd, pdd, _ = joint_derivatives(x, v, a, None, params)
    return psi, pd, pdd, inverse_dynamics(x, v, a, params)
