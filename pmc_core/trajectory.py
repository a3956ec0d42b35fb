"""Pose trajectories: validated samples, derivatives on non-uniform grids, joint profiles,
and the reference Adept test cycle (docs/model.md section 5)."""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .defaults import MIN_SAMPLES
from .differentiation import (
    Derivatives,
    GridDerivative,
    affine_factor,
    check_derivatives,
    scale_derivatives,
)
from .errors import DimensionError, TrajectoryError
from .kinematics import (
    COS_BETA_MAX,
    FOREARM_SIN_MIN,
    LimbMotion,
    forward_kinematics,
    limb_states,
    motor_profiles,
    validate_poses,
)
from .kinematics.motion import limb_states_from, with_angle_and_jerk
from .kinematics.workspace import checked_elbows
from .params import DEFAULT_PARAMETERS, PMCParameters

__all__ = ["MIN_SAMPLES", "PoseTrajectory", "JointProfiles", "adept_cycle", "adept_pose"]


Array = NDArray[np.float64]


@dataclass(frozen=True)
class JointProfiles:
    """Motor angles and their derivatives, each (N, 4): rad, rad/s, rad/s^2, rad/s^3."""

    psi: Array
    psi_dot: Array
    psi_ddot: Array
    psi_dddot: Array

    def as_dict(self) -> dict[str, Array]:
        return {
            "psi": self.psi,
            "psi_dot": self.psi_dot,
            "psi_ddot": self.psi_ddot,
            "psi_dddot": self.psi_dddot,
        }


def _check_times(times: ArrayLike, field: str = "times") -> Array:
    t = np.asarray(times, dtype=float)
    if t.ndim != 1:
        raise DimensionError(field, "(N,)", t.shape)
    if t.shape[0] < MIN_SAMPLES:
        raise TrajectoryError(
            f"{field}: at least {MIN_SAMPLES} samples are needed, got {t.shape[0]}", field=field
        )
    finite = np.isfinite(t)
    if not finite.all():
        i = int(np.argmin(finite))
        raise TrajectoryError(f"{field}[{i}]: time is NaN or inf", field=field, index=i)
    step = t[1:] - t[:-1]  # np.diff, without its call overhead
    if not (step > 0).all():
        i = int(np.argmax(~(step > 0))) + 1
        raise TrajectoryError(
            f"{field}[{i}]: times must be strictly increasing "
            f"(t[{i - 1}] = {t[i - 1]:.9g} s, t[{i}] = {t[i]:.9g} s)",
            field=field,
            index=i,
        )
    return t


class PoseTrajectory:
    """A sampled pose trajectory ``x(t)`` of the peppermill.

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing sample times (s), N >= 5.
    poses : array_like, shape (N, 4)
        ``[xc, yc, zc, phi]`` (m, rad) at each time.
    params : PMCParameters, optional
        Robot used for the workspace check and the joint profiles.
    check_workspace : bool
        Validate every pose (reachable, away from singularities); default True.
    cos_beta_max, forearm_sin_min : float
        Serial and parallel singularity margins of that check
        (:func:`pmc_core.kinematics.validate_poses`).
    derivatives : (array_like, array_like, array_like), optional
        The exact pose velocities, accelerations and jerks, each (N, 4) (m/s, m/s², m/s³ and
        rad/s, ...), of a motion known in closed form (:mod:`pmc_core.motions`); checked for
        shape and finiteness, not against the poses.

    Raises
    ------
    DimensionError, TrajectoryError, UnreachablePoseError
        With the field and the first offending sample index.

    Notes
    -----
    Pose derivatives (:attr:`velocities`, :attr:`accelerations`, :attr:`jerks`) are the exact
    ones when given (:attr:`analytic`), else those of the local degree-4 interpolant
    (:mod:`pmc_core.differentiation`). :meth:`with_times` keeps exact ones on a grid that is
    an affine map of theirs, ``t0' + k (t - t0)`` (divided by ``k, k², k³``), and falls back
    to the interpolant on any other grid; mapped back onto an affine grid of theirs (as a
    schedule's :attr:`~pmc_core.scheduling.ScheduleResult.original_times`), a trajectory has
    them again. Joint profiles
    (:attr:`joints`) are computed by the **chain rule** through the exact closure geometry of
    each limb (:func:`pmc_core.kinematics.joint_derivatives`) from those pose derivatives, not
    by differentiating ``psi`` numerically; the tests check one against the other.
    """

    def __init__(
        self,
        times: ArrayLike,
        poses: ArrayLike,
        params: PMCParameters | None = None,
        *,
        check_workspace: bool = True,
        cos_beta_max: float = COS_BETA_MAX,
        forearm_sin_min: float = FOREARM_SIN_MIN,
        derivatives: tuple[ArrayLike, ArrayLike, ArrayLike] | None = None,
    ):
        t = _check_times(times)
        x = np.asarray(poses, dtype=float)
        if x.ndim != 2 or x.shape[1] != 4 or x.shape[0] != t.shape[0]:
            raise DimensionError("poses", f"({t.shape[0]}, 4)", x.shape)
        self.params = DEFAULT_PARAMETERS if params is None else params
        # the elbows' cos g, sin g (2, N) of the check, for the limb motion of these poses
        self._elbows: tuple[Array, Array] | None = None
        if check_workspace:
            _, c, s = checked_elbows(
                x, self.params, cos_beta_max=cos_beta_max, forearm_sin_min=forearm_sin_min
            )
            self._elbows = (c, s)
        elif not np.isfinite(x).all():
            i = int(np.argmin(np.isfinite(x).all(axis=1)))
            raise TrajectoryError(f"poses[{i}]: NaN or inf", field="poses", index=i)
        exact = None if derivatives is None else check_derivatives(derivatives, t.shape[0])
        self.times = t
        self.poses = x
        self.times.setflags(write=False)
        self.poses.setflags(write=False)
        self._exact: Derivatives | None = exact
        # the grid the exact derivatives belong to, kept through any re-timing
        self._source: tuple[Array, Derivatives] | None = None if exact is None else (t, exact)

    @classmethod
    def from_motors(
        cls,
        times: ArrayLike,
        psi: ArrayLike,
        params: PMCParameters | None = None,
        *,
        cos_beta_max: float = COS_BETA_MAX,
        forearm_sin_min: float = FOREARM_SIN_MIN,
        field: str = "psi",
    ) -> PoseTrajectory:
        """A trajectory from motor angles (a PLC's motor-axis log), by the closed-form FK.

        Parameters
        ----------
        times : array_like, shape (N,)
            Strictly increasing sample times (s), N >= 5.
        psi : array_like, shape (N, 4)
            ``[psi_1L, psi_1R, psi_2L, psi_2R]`` (rad) at each time.
        params : PMCParameters, optional
            Robot of the FK and of the trajectory.
        cos_beta_max, forearm_sin_min : float
            Singularity margins of the check of the poses (as the constructor's).
        field : str
            Name of the motor angles in the errors (``psi``; the service's
            ``trajectory.motors``).

        Returns
        -------
        PoseTrajectory
            The poses ``FK(psi)`` (docs/model.md section 2.5), validated like any other
            trajectory: the same pipeline as pose input from here on.

        Raises
        ------
        DimensionError, TrajectoryError
            Shapes and times.
        UnreachablePoseError
            Naming ``field``, the first offending sample and the limb: a forearm that cannot
            reach, an elbow on the other IK branch, or a pose that fails the workspace check.
        """
        t = _check_times(times)
        m = np.asarray(psi, dtype=float)
        if m.ndim != 2 or m.shape[1] != 4 or m.shape[0] != t.shape[0]:
            raise DimensionError(field, f"({t.shape[0]}, 4)", m.shape)
        P = DEFAULT_PARAMETERS if params is None else params
        x = forward_kinematics(m, P, field=field)
        validate_poses(
            x, P, cos_beta_max=cos_beta_max, forearm_sin_min=forearm_sin_min, field=field
        )
        return cls(t, x, P, check_workspace=False)

    def __len__(self) -> int:
        return int(self.times.shape[0])

    def __repr__(self) -> str:
        kind = ", analytic" if self.analytic else ""
        return f"PoseTrajectory(N={len(self)}, duration={self.duration:.6g} s{kind})"

    @property
    def analytic(self) -> bool:
        """Whether the pose derivatives are exact (given in closed form) on this grid, rather
        than the grid interpolant's."""
        return self._exact is not None

    @property
    def exact_source(self) -> tuple[Array, tuple[Array, Array, Array]] | None:
        """The grid the exact pose derivatives were given on and those derivatives, kept
        through every re-timing (:meth:`with_times`), or ``None`` for a sampled trajectory:
        ``PoseTrajectory(grid, poses, params, derivatives=...).with_times(self.times)`` is
        this trajectory again (how a stored schedule is restored)."""
        return self._source

    @property
    def duration(self) -> float:
        """Last minus first time (s)."""
        return float(self.times[-1] - self.times[0])

    @cached_property
    def derivative(self) -> GridDerivative:
        """The differentiation operator of this time grid."""
        return GridDerivative(self.times)

    @cached_property
    def _pose_derivatives(self) -> tuple[Array, Array, Array]:
        if self._exact is not None:
            return self._exact
        v, a, j = self.derivative(self.poses)
        return v, a, j

    @property
    def velocities(self) -> Array:
        """Pose velocities (N, 4): m/s and rad/s."""
        return self._pose_derivatives[0]

    @property
    def accelerations(self) -> Array:
        """Pose accelerations (N, 4)."""
        return self._pose_derivatives[1]

    @property
    def jerks(self) -> Array:
        """Pose jerks (N, 4)."""
        return self._pose_derivatives[2]

    @cached_property
    def limbs(self) -> LimbMotion:
        """The elbows' rates to the second and the closure geometry of both limbs, (2, N)
        (:func:`pmc_core.kinematics.limb_states` without the angle and the jerk, which only
        :attr:`joints` needs): shared by the joints and the torques. The elbows' ``cos g,
        sin g`` are those of the workspace check, when the constructor made it."""
        v, a, _ = self._pose_derivatives
        if self._elbows is not None:
            return limb_states_from(self.poses, v, a, *self._elbows, self.params)
        return limb_states(self.poses, v, a, None, self.params, angle=False)

    @cached_property
    def joints(self) -> JointProfiles:
        """Motor profiles ``psi, psi_dot, psi_ddot, psi_dddot`` (N, 4), by the chain rule."""
        v, a, j = self._pose_derivatives
        L = with_angle_and_jerk(self.poses, j, self.limbs, self.params)
        psi, pd, pdd, pddd = motor_profiles(self.poses, v, a, j, L, self.params)
        assert pddd is not None
        return JointProfiles(psi, pd, pdd, pddd)

    def with_times(
        self, times: ArrayLike, *, check: bool = True, params: PMCParameters | None = None
    ) -> PoseTrajectory:
        """The same poses on another time grid (poses are not re-validated).

        ``check=False`` skips the grid's checks, for a grid its maker has already checked
        strictly increasing (the scheduler's); ``params`` changes the robot. Exact pose
        derivatives are kept, scaled, on an affine map of their grid (to
        :data:`~pmc_core.differentiation.AFFINE_RTOL` of the duration) and dropped on any
        other (class docstring).
        """
        if check:
            t = _check_times(times)
            if t.shape != self.times.shape:
                raise DimensionError("times", f"({len(self)},)", t.shape)
        else:
            t = np.asarray(times, dtype=float)
        out = PoseTrajectory.__new__(PoseTrajectory)
        out.params = self.params if params is None else params
        out.times = t
        out.times.setflags(write=False)
        out.poses = self.poses
        out._elbows = self._elbows if out.params is self.params else None
        out._source = self._source
        out._exact = None
        if self._source is not None:
            reference, exact = self._source
            k = affine_factor(reference, t)
            out._exact = None if k is None else scale_derivatives(exact, k)
        return out


def _is_real(value: object) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def adept_pose(
    s: Array,
    *,
    start: tuple[float, float, float] = (0.150, 0.150 + 0.300 / np.sqrt(2.0), -0.450),
    length: float = 0.300,
    direction: tuple[float, float] = (1.0 / np.sqrt(2.0), -1.0 / np.sqrt(2.0)),
    lift: float = 0.025,
    rotation: float = -np.pi,
) -> Array:
    """Pose of the go leg at path parameter ``s`` in [0, 1], shape (N, 4).

    docs/model.md section 5.
    """
    s = np.asarray(s, dtype=float)
    ux, uy = direction
    norm = float(np.hypot(ux, uy))
    out = np.empty(s.shape + (4,))
    out[..., 0] = start[0] + length * s * ux / norm
    out[..., 1] = start[1] + length * s * uy / norm
    out[..., 2] = start[2] + lift * (1.0 - (2.0 * s - 1.0) ** 8)
    out[..., 3] = rotation * s
    return out


def adept_cycle(
    frequency: float = 1.0,
    samples: int = 1001,
    *,
    start: tuple[float, float, float] = (0.150, 0.150 + 0.300 / np.sqrt(2.0), -0.450),
    length: float = 0.300,
    direction: tuple[float, float] = (1.0 / np.sqrt(2.0), -1.0 / np.sqrt(2.0)),
    lift: float = 0.025,
    rotation: float = -np.pi,
    params: PMCParameters | None = None,
) -> PoseTrajectory:
    """The reference Adept test cycle of docs/model.md section 5.

    Go leg on ``[0, T/2]``: ``tau = 2t/T``, ``s = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7``,
    ``(xc, yc) = A + s (B - A)``, ``zc = A_z + lift (1 - (2s - 1)^8)``, ``phi = rotation * s``;
    return leg ``x(t) = x(T - t)``. Samples uniform in time, both ends included.

    Parameters
    ----------
    frequency : float
        Cycles per second (Hz); ``T = 1 / frequency``.
    samples : int
        Number of samples N >= 5.
    start : (3,) float
        Point A (m). ``length`` (m) along ``direction`` (in the XY plane) gives B.
    lift : float
        Height of the blended lift (m).
    rotation : float
        Turn of the peppermill on the go leg (rad); ``-pi`` is 180 degrees clockwise.
    """
    if not (_is_real(frequency) and np.isfinite(frequency) and frequency > 0):
        raise TrajectoryError(f"frequency: must be > 0, got {frequency!r}", field="frequency")
    if not (_is_real(samples) and float(samples).is_integer() and samples >= MIN_SAMPLES):
        raise TrajectoryError(
            f"samples: must be an integer >= {MIN_SAMPLES}, got {samples!r}", field="samples"
        )
    geometry = {"length": length, "lift": lift, "rotation": rotation}
    geometry.update({f"start[{i}]": v for i, v in enumerate(start)})
    geometry.update({f"direction[{i}]": v for i, v in enumerate(direction)})
    for name, value in geometry.items():
        if not (_is_real(value) and np.isfinite(value)):
            raise TrajectoryError(f"{name}: must be a finite number, got {value!r}", field=name)
    if len(start) != 3 or len(direction) != 2:
        raise TrajectoryError(
            f"start, direction: expected 3 and 2 values, got {len(start)} and {len(direction)}",
            field="start" if len(start) != 3 else "direction",
        )
    if np.hypot(*direction) == 0.0:
        raise TrajectoryError("direction: must not be the zero vector", field="direction")
    T = 1.0 / frequency
    t = np.linspace(0.0, T, int(samples))
    tau = 2.0 * np.minimum(t, T - t) / T  # the return leg mirrors the go leg
    s = tau**4 * (35.0 + tau * (-84.0 + tau * (70.0 - 20.0 * tau)))
    poses = adept_pose(
        s, start=start, length=length, direction=direction, lift=lift, rotation=rotation
    )
    return PoseTrajectory(t, poses, params)
