"""Simulated identification logs, shared by tests/core and tests/api: a robot with known
parameters, and the log its motion gives (importable as ``_identification``: ``tests/`` is
on ``sys.path`` under pytest)."""

from __future__ import annotations

import numpy as np

from pmc_core import PMCParameters, motor_torques

#: The inertial and friction parameters (geometry, g and the limits are known).
INERTIAL = ("J_screw", "m_arm", "c_arm", "I_arm", "m_forearm", "m_nut", "m_pm", "I_pm", "b_motor")


def random_robot(rng, spread=0.5, payload=0.75):
    """Every inertial parameter within +-spread of the default, a payload in [0, payload] kg."""
    d = PMCParameters().to_dict()
    changes = {n: d[n] * rng.uniform(1 - spread, 1 + spread) for n in INERTIAL}
    return PMCParameters(**{**d, **changes, "payload": rng.uniform(0.0, payload)})


def log_of(tr, P, rng=None, noise=0.0, wrench=None):
    """``times, psi, torque`` of trajectory ``tr`` run by robot ``P``: the model's motor
    torques along it, plus white noise of ``noise`` times the peak when ``rng`` is given."""
    tau = motor_torques(tr, params=P, wrench=wrench)
    if rng is not None:
        tau = tau + noise * np.abs(tau).max() * rng.normal(size=tau.shape)
    return tr.times, tr.joints.psi, tau
