"""The compute budget of a request (``compute_limit``): wall-clock time from when the request
arrived, whatever the load.

Two guards hold it. The library checks the same deadline inside its long loops and stops
there (:mod:`pmc_core.deadline`: every TOPP-RA pass, conic solve and dense evaluation), which
frees the worker thread within milliseconds. And the route does not wait for that: it awaits
the thread only until the deadline (plus :data:`GUARD_GRACE_S`) and then answers the 504
itself, so a computation stuck in a C call without a check cannot hold the answer back;
that thread is abandoned and stops at its next check.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

import anyio

from pmc_core.deadline import ComputeLimitError

from .context import current_request

__all__ = ["GUARD_GRACE_S", "request_started", "run_within_budget"]

T = TypeVar("T")

#: How long after the deadline the route answers the 504 itself when the computation has not
#: stopped by then (its own checks normally raise first, within milliseconds).
GUARD_GRACE_S = 0.02


def request_started() -> float:
    """:func:`time.perf_counter` when the request arrived (now, outside a request)."""
    info = current_request()
    return info.started if info is not None else time.perf_counter()


async def run_within_budget(limit: float, started: float, func: Callable[[], T]) -> T:
    """``func()`` in the thread pool, answered by :class:`ComputeLimitError` no later than
    ``limit`` seconds after ``started`` (plus :data:`GUARD_GRACE_S`) if it has not returned
    by then. ``func`` should check the same deadline (``started``, ``limit``) to stop."""
    wait = started + limit + GUARD_GRACE_S - time.perf_counter()
    with anyio.move_on_after(max(wait, 0.0)):
        return await anyio.to_thread.run_sync(func, abandon_on_cancel=True)
    raise ComputeLimitError(limit, "the answer (the computation did not stop in time)")
