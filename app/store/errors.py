"""The store's errors: :class:`~app.core.errors.ApiError` with their HTTP status and code,
so the one error handler answers them (``{code, message, detail}``)."""

from __future__ import annotations

from ..core.errors import ApiError

__all__ = [
    "RETRY_AFTER_S",
    "DatabaseUnavailable",
    "PreconditionFailed",
    "ReadOnlyRobot",
    "UnknownRevision",
    "UnknownRobot",
    "UnknownSchedule",
]


class UnknownRobot(ApiError):
    """404 ``unknown_robot``: no profile of that name (never stored, or deleted)."""

    def __init__(self, name: str, field: str = "name"):
        super().__init__(
            404,
            "unknown_robot",
            f"{field}: no robot profile named {name!r} (GET /v1/robots lists them)",
            {"field": field, "name": name},
        )


class UnknownRevision(ApiError):
    """404 ``unknown_revision``: the profile has no such revision."""

    def __init__(self, name: str, revision: int, field: str = "revision"):
        super().__init__(
            404,
            "unknown_revision",
            f"{field}: robot profile {name!r} has no revision {revision}",
            {"field": field, "name": name, "revision": revision},
        )


class ReadOnlyRobot(ApiError):
    """409 ``read_only_robot``: ``default`` is built in; it cannot be stored or deleted."""

    def __init__(self, name: str):
        super().__init__(
            409,
            "read_only_robot",
            f"name: {name!r} is the built-in profile (the library's defaults); it cannot be "
            "changed or deleted, store the robot under another name",
            {"field": "name", "name": name},
        )


class PreconditionFailed(ApiError):
    """412 ``precondition_failed``: ``If-Match`` names another revision than the latest."""

    def __init__(self, name: str, if_match: str, current: str | None):
        super().__init__(
            412,
            "precondition_failed",
            f"If-Match: {if_match} is not the latest revision of {name!r} "
            f"(current ETag {current or 'none: no such profile'}); nothing was stored",
            {"field": "If-Match", "name": name, "if_match": if_match, "current": current},
        )


#: ``Retry-After`` of a 503 ``database_unavailable`` (s): about what a restart takes.
RETRY_AFTER_S = 2


class DatabaseUnavailable(ApiError):
    """503 ``database_unavailable`` with ``Retry-After``: the database did not answer.

    ``retryable``: the connection was dropped under the statement (a restarted server), so
    an idempotent read may be tried once more on a new connection.
    """

    def __init__(self, reason: str, *, retryable: bool = False):
        super().__init__(
            503,
            "database_unavailable",
            f"the database is unavailable ({reason}); retry after {RETRY_AFTER_S} s",
            {"reason": reason, "retry_after_s": RETRY_AFTER_S},
            headers={"Retry-After": str(RETRY_AFTER_S)},
        )
        self.retryable = retryable


class UnknownSchedule(ApiError):
    """404 ``unknown_schedule``: no stored schedule of that id (never stored, deleted, expired,
    or no id at all). Only the form of an id (32 hex digits) is echoed back."""

    def __init__(self, schedule_id: str):
        wellformed = len(schedule_id) == 32 and set(schedule_id) <= set("0123456789abcdef")
        what = repr(schedule_id) if wellformed else "of that id (an id is 32 hex digits)"
        super().__init__(
            404,
            "unknown_schedule",
            f"id: no stored schedule {what} (POST /v1/schedules stores one; GET /v1/schedules "
            "lists them)",
            {"field": "id", **({"id": schedule_id} if wellformed else {})},
        )
