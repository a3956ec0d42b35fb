"""Inverse and forward kinematics of the PMC, Jacobians and workspace checks (eq. 3).

Conventions (docs/model.md section 1-2): a pose is ``x = [xc, yc, zc, phi]`` (m, m, m, rad);
the motor angles are ``psi = [psi_1L, psi_1R, psi_2L, psi_2R]`` (rad); the C-drive outputs are
``d = [u1, theta1, u2, theta2]`` and ``psi = J_C d``.

Each limb ``i`` is a planar two-link chain in the plane normal to its drive axis: the elbow
``E = r (cos g, sin g)`` and the nut ``P = (w, h)`` with ``w = yc, h = h1`` for limb 1 and
``w = xc, h = h2`` for limb 2, ``|P - E| = l``. Time derivatives of the elbow angle ``g``
follow exactly from differentiating that closure constraint (see :func:`limb_motion`), which
gives motor velocities, accelerations and jerks by the chain rule, vectorised over samples.

The package: :mod:`.geometry` (``J_C``, nut heights, elbow angles), :mod:`.workspace` (the
check), :mod:`.closed_form` (IK, FK, Jacobian), :mod:`.motion` (exact limb and motor rates).
"""

from __future__ import annotations

from ..defaults import COS_BETA_MAX, FOREARM_SIN_MIN
from .closed_form import forward_kinematics, inverse_kinematics, jacobian, joint_coordinates
from .geometry import TWO_PI, as_samples, drive_matrix
from .motion import LimbMotion, joint_derivatives, limb_motion, limb_states, motor_profiles
from .workspace import forearm_inclination, validate_poses

__all__ = [
    "COS_BETA_MAX",
    "FOREARM_SIN_MIN",
    "TWO_PI",
    "as_samples",
    "drive_matrix",
    "joint_coordinates",
    "inverse_kinematics",
    "forward_kinematics",
    "jacobian",
    "validate_poses",
    "forearm_inclination",
    "joint_derivatives",
    "LimbMotion",
    "limb_motion",
    "limb_states",
    "motor_profiles",
]
