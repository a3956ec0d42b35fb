"""A wall-clock budget that only aborts: :class:`Deadline`, checked where a long computation
can stop, and the deadline of the computation running now (:func:`current_deadline`).

A budget never changes a number: every method stops on an iteration count, and the clock
only decides whether there is an answer at all (:class:`ComputeLimitError`, the service's
504). The deadline lives in a context variable (:func:`deadline_scope`), so that deep code
(a TOPP-RA pass over its gridpoints, a conic solve, a dense evaluation) can check it without
every signature on the way passing it down; each thread and each request has its own, so
concurrent computations never see each other's.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

from .errors import PmcError

__all__ = [
    "ComputeLimitError",
    "Deadline",
    "check_deadline",
    "current_deadline",
    "deadline_scope",
]


class ComputeLimitError(PmcError, TimeoutError):
    """The computation did not finish within its compute budget."""

    code = "compute_limit_exceeded"

    def __init__(self, limit: float, stage: str):
        super().__init__(
            f"compute_limit: the TOPP-RA comparison exceeded its budget of {limit:g} s "
            f"(while computing {stage}); raise compute_limit or lower gridpoints",
            field="compute_limit",
        )
        self.limit = limit
        self.stage = stage

    def to_detail(self) -> dict[str, object]:
        d = super().to_detail()
        d.update(limit_s=self.limit, stage=self.stage)
        return d


class Deadline:
    """``limit`` seconds of wall clock from ``started`` (:func:`time.perf_counter`; default:
    now), e.g. from when a request arrived rather than from when its computation began."""

    def __init__(self, limit: float, *, started: float | None = None):
        self.limit = float(limit)
        self.end = (time.perf_counter() if started is None else float(started)) + self.limit

    def remaining(self) -> float:
        """Seconds left (negative once spent)."""
        return self.end - time.perf_counter()

    def check(self, stage: str) -> None:
        """Raise :class:`ComputeLimitError` naming ``stage`` once the budget is spent."""
        if time.perf_counter() > self.end:
            raise ComputeLimitError(self.limit, stage)


_current: ContextVar[Deadline | None] = ContextVar("pmc_deadline", default=None)


def current_deadline() -> Deadline | None:
    """The deadline of the computation running in this context, if any."""
    return _current.get()


def check_deadline(stage: str) -> None:
    """:meth:`Deadline.check` of :func:`current_deadline`; nothing without one."""
    deadline = _current.get()
    if deadline is not None:
        deadline.check(stage)


@contextmanager
def deadline_scope(deadline: Deadline) -> Iterator[Deadline]:
    """Make ``deadline`` the :func:`current_deadline` inside the ``with`` block."""
    token = _current.set(deadline)
    try:
        yield deadline
    finally:
        _current.reset(token)
