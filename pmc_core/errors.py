"""Exceptions of the PMC library.

Every error is a :class:`PmcError` and also a builtin (``ValueError`` ...), so callers
can catch either. Errors about data carry the offending argument (``.field``) and,
where it applies, the first offending sample (``.index``).
"""

from __future__ import annotations

__all__ = [
    "PmcError",
    "ParameterError",
    "DimensionError",
    "TrajectoryError",
    "UnreachablePoseError",
    "UnreachablePathError",
    "SchedulingError",
]


class PmcError(Exception):
    """Base class of every error raised by :mod:`pmc_core`."""

    code = "pmc_error"

    def __init__(self, message: str, *, field: str | None = None, index: int | None = None):
        super().__init__(message)
        self.message = message
        self.field = field
        self.index = index

    def to_detail(self) -> dict[str, object]:
        """Machine-readable description (used by the HTTP service)."""
        detail: dict[str, object] = {}
        if self.field is not None:
            detail["field"] = self.field
        if self.index is not None:
            detail["index"] = self.index
        return detail


class ParameterError(PmcError, ValueError):
    """A robot parameter (or an option) has an invalid value or name."""

    code = "invalid_parameter"


class DimensionError(PmcError, ValueError):
    """An array argument has the wrong shape."""

    code = "invalid_shape"

    def __init__(self, field: str, expected: str, found: tuple[int, ...]):
        super().__init__(f"{field}: expected shape {expected}, found {tuple(found)}", field=field)
        self.expected = expected
        self.found = tuple(found)

    def to_detail(self) -> dict[str, object]:
        d = super().to_detail()
        d.update(expected=self.expected, found=list(self.found))
        return d


class TrajectoryError(PmcError, ValueError):
    """Trajectory data are invalid: NaN/inf, non-increasing times, too few samples."""

    code = "invalid_trajectory"


class UnreachablePoseError(PmcError, ValueError):
    """A pose is outside the workspace or too close to a singularity.

    Attributes
    ----------
    index : int or None
        First offending sample; ``None`` for an argument that is one pose (its message then
        names ``field`` alone).
    limb : int or None
        1 or 2 (the C-drive / limb concerned), ``None`` when it is not limb specific.
    reason : str
        ``"unreachable"``, ``"singular"``, ``"outside_quadrant"`` or ``"not_finite"``.
    """

    code = "unreachable_pose"

    def __init__(
        self, index: int | None, limb: int | None, reason: str, message: str, field: str = "poses"
    ):
        limb_txt = f", limb {limb}" if limb is not None else ""
        where = field if index is None else f"{field}[{index}]"
        super().__init__(f"{where}{limb_txt}: {reason}: {message}", field=field, index=index)
        self.limb = limb
        self.reason = reason

    def to_detail(self) -> dict[str, object]:
        d = super().to_detail()
        d.update(limb=self.limb, reason=self.reason)
        return d


class UnreachablePathError(UnreachablePoseError):
    """A motion built from points (:mod:`pmc_core.motions`) leaves the workspace between them.

    Attributes
    ----------
    s : float
        Where along the path, as the fraction of its length in [0, 1], the first offending
        sample lies.
    pose : list of float
        That sample's pose ``[xc, yc, zc, phi]`` (m, rad).

    ``index`` (the sample), ``limb`` and ``reason`` are those of :class:`UnreachablePoseError`.
    """

    def __init__(
        self,
        index: int,
        limb: int | None,
        reason: str,
        message: str,
        *,
        s: float,
        pose: list[float],
        field: str = "path",
    ):
        super().__init__(index, limb, reason, message, field)
        self.s = s
        self.pose = pose

    def to_detail(self) -> dict[str, object]:
        d = super().to_detail()
        d.update(s=self.s, pose=self.pose)
        return d


class SchedulingError(PmcError, ValueError):
    """Invalid critical points or scheduling options."""

    code = "invalid_schedule"
