"""The stored schedules: one immutable row per content-addressed id, in the same database as
the robot profiles (:class:`~app.store.database.Database`), the result as binary.

A stored schedule never changes: its id is the hash of what it was computed from (the
canonical request, the robot's parameters, the library version; made by the service), so a
second store of the same request finds the first. Each worker keeps the schedules it has read
(:meth:`ScheduleStore.load`, an LRU): a page of setpoints then costs one primary-key lookup
(the schedule may have been deleted on another replica) and no decoding.

Retention (checked in the transaction of every store): at most ``max_count`` schedules, the
oldest unlabelled ones leaving first (the oldest labelled ones only when no unlabelled one is
left), and unlabelled ones older than ``ttl_s`` seconds (0: never) leave too. Labelled
schedules are named by people: only the count removes them.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from typing import Any

import orjson
from sqlalchemy import Connection, and_, delete, func, insert, select, tuple_
from sqlalchemy.exc import IntegrityError

from pmc_core import ScheduleResult

from .database import Database, db_errors
from .errors import DatabaseUnavailable, UnknownSchedule
from .schema import SCHEDULE_ID_LENGTH, schedules

__all__ = ["SCHEDULE_ID_PATTERN", "ScheduleStore", "StoredSchedule", "valid_schedule_id"]

#: A stored schedule's id: 32 lower-case hex digits.
SCHEDULE_ID_PATTERN = f"^[0-9a-f]{{{SCHEDULE_ID_LENGTH}}}$"
_HEX = frozenset("0123456789abcdef")
#: The columns of a schedule without its result (listings and the resource itself).
_HEAD = [c for c in schedules.c if c.name != "result"]


def valid_schedule_id(value: str) -> bool:
    """Whether ``value`` is the form of an id (else it names no schedule: 404)."""
    return len(value) == SCHEDULE_ID_LENGTH and set(value) <= _HEX


def _utc(value: datetime) -> datetime:
    # SQLite hands back naive datetimes (stored as UTC)
    return value if value.tzinfo is not None else value.replace(tzinfo=UTC)


@dataclass(frozen=True)
class StoredSchedule:
    """One stored schedule without its result (what listings and ``GET`` answer)."""

    id: str
    created_at: datetime
    label: str | None
    robot_name: str | None
    robot_revision: int | None
    robot_sha256: str
    library_version: str
    request: dict[str, Any]
    summary: dict[str, Any]
    meta: dict[str, Any]
    result_bytes: int

    @classmethod
    def from_row(cls, row: Any) -> StoredSchedule:
        return cls(
            id=row.id,
            created_at=_utc(row.created_at),
            label=row.label,
            robot_name=row.robot_name,
            robot_revision=row.robot_revision,
            robot_sha256=row.robot_sha256,
            library_version=row.library_version,
            request=orjson.loads(row.request),
            summary=orjson.loads(row.summary),
            meta=orjson.loads(row.meta),
            result_bytes=int(row.result_bytes),
        )


class ScheduleStore:
    """Stored schedules in ``db``; retention ``max_count`` and ``ttl_s`` (module docstring).
    Thread-safe; blocking."""

    def __init__(self, db: Database, *, max_count: int, ttl_s: float, cache_size: int = 16):
        self.db = db
        self.max_count = max_count
        self.ttl_s = ttl_s
        self._exists_sql = f"SELECT 1 FROM {schedules.name} WHERE id = {db.marker}"
        self._cache: OrderedDict[str, tuple[StoredSchedule, ScheduleResult]] = OrderedDict()
        self._cache_size = cache_size
        self._lock = threading.Lock()

    # -- reads ---------------------------------------------------------------------------

    def get(self, schedule_id: str) -> StoredSchedule:
        """The schedule ``schedule_id`` without its result; :class:`UnknownSchedule`."""
        if not valid_schedule_id(schedule_id):
            raise UnknownSchedule(schedule_id)
        row = self.db.read(
            lambda conn: conn.execute(select(*_HEAD).where(schedules.c.id == schedule_id)).first()
        )
        if row is None:
            raise UnknownSchedule(schedule_id)
        return StoredSchedule.from_row(row)

    def exists(self, schedule_id: str) -> bool:
        """Whether the schedule is stored (one primary-key lookup on the DBAPI connection)."""
        if not valid_schedule_id(schedule_id):
            return False
        return self.db.fetch_one(self._exists_sql, schedule_id) is not None

    def load(self, schedule_id: str) -> tuple[StoredSchedule, ScheduleResult]:
        """The stored schedule and its result, restored exactly
        (:meth:`ScheduleResult.from_bytes`); from this worker's cache once read (a stored
        schedule never changes). :class:`UnknownSchedule` when it is not stored (checked
        every time: another replica may have deleted it)."""
        if not self.exists(schedule_id):
            raise UnknownSchedule(schedule_id)
        with self._lock:
            cached = self._cache.get(schedule_id)
            if cached is not None:
                self._cache.move_to_end(schedule_id)
                return cached
        row = self.db.read(
            lambda conn: conn.execute(
                select(schedules).where(schedules.c.id == schedule_id)
            ).first()
        )
        if row is None:
            raise UnknownSchedule(schedule_id)
        loaded = (StoredSchedule.from_row(row), ScheduleResult.from_bytes(bytes(row.result)))
        with self._lock:
            self._cache[schedule_id] = loaded
            while len(self._cache) > self._cache_size:
                self._cache.popitem(last=False)
        return loaded

    def list(
        self,
        *,
        robot: str | None = None,
        label: str | None = None,
        limit: int = 50,
        after: str | None = None,
    ) -> tuple[list[StoredSchedule], str | None]:
        """Newest first, ``limit`` at most, after the schedule ``after`` (keyset pagination:
        a page never repeats or skips one when others are stored meanwhile); and the id to
        ask the next page after, or ``None`` at the end. ``after`` that names no schedule is
        :class:`UnknownSchedule`."""
        query = select(*_HEAD)
        if robot is not None:
            query = query.where(schedules.c.robot_name == robot)
        if label is not None:
            query = query.where(schedules.c.label == label)

        def read(conn: Connection) -> list[Any]:
            q = query
            if after is not None:
                key = conn.execute(
                    select(schedules.c.created_at, schedules.c.id).where(schedules.c.id == after)
                ).first()
                if key is None:
                    raise UnknownSchedule(after)
                q = q.where(tuple_(schedules.c.created_at, schedules.c.id) < tuple_(key[0], key[1]))
            q = q.order_by(schedules.c.created_at.desc(), schedules.c.id.desc())
            return list(conn.execute(q.limit(limit + 1)))

        if after is not None and not valid_schedule_id(after):
            raise UnknownSchedule(after)
        rows = self.db.read(read)
        items = [StoredSchedule.from_row(r) for r in rows[:limit]]
        return items, (items[-1].id if len(rows) > limit and items else None)

    # -- writes --------------------------------------------------------------------------

    def put(self, record: StoredSchedule, blob: bytes) -> tuple[StoredSchedule, bool]:
        """Store ``record`` with its result ``blob`` in one transaction (retention applied in
        it); ``(the stored one, True)``, or ``(the one stored before, False)`` when the id is
        there already (nothing stored twice, nothing half-written)."""
        self.db.ensure_schema()
        row = {
            "id": record.id,
            "created_at": record.created_at,
            "label": record.label,
            "robot_name": record.robot_name,
            "robot_revision": record.robot_revision,
            "robot_sha256": record.robot_sha256,
            "library_version": record.library_version,
            "request": orjson.dumps(record.request).decode(),
            "summary": orjson.dumps(record.summary).decode(),
            "meta": orjson.dumps(record.meta).decode(),
            "result": blob,
            "result_bytes": len(blob),
        }
        try:
            with db_errors(), self.db.write() as conn:
                conn.execute(insert(schedules).values(**row))
                self._retain(conn, record.created_at)
        except DatabaseUnavailable as exc:
            if not isinstance(exc.__cause__, IntegrityError):
                raise
            return self.get(record.id), False  # stored before (or by a racing request)
        return record, True

    def delete(self, schedule_id: str) -> None:
        """Delete the schedule; :class:`UnknownSchedule` when it is not stored."""
        if not valid_schedule_id(schedule_id):
            raise UnknownSchedule(schedule_id)
        with db_errors(), self.db.write() as conn:
            gone = conn.execute(delete(schedules).where(schedules.c.id == schedule_id)).rowcount
        with self._lock:
            self._cache.pop(schedule_id, None)
        if not gone:
            raise UnknownSchedule(schedule_id)

    def _retain(self, conn: Connection, now: datetime) -> None:
        """The retention rules (module docstring), in the storing transaction."""
        if self.ttl_s > 0:
            old = now - timedelta(seconds=self.ttl_s)
            conn.execute(
                delete(schedules).where(
                    and_(schedules.c.label.is_(None), schedules.c.created_at < old)
                )
            )
        count = int(conn.execute(select(func.count()).select_from(schedules)).scalar_one())
        excess = count - self.max_count
        if excess <= 0:
            return
        oldest = (
            select(schedules.c.id)
            .order_by(
                schedules.c.label.is_not(None),  # unlabelled first (False sorts first)
                schedules.c.created_at,
                schedules.c.id,
            )
            .limit(excess)
        )
        ids = [r[0] for r in conn.execute(oldest)]
        conn.execute(delete(schedules).where(schedules.c.id.in_(ids)))
