"""The robot profile store: named, revisioned, immutable robot parameter sets.

:class:`RobotStore` is SQLAlchemy Core on any URL, SQLite by default (a file under
``PMC_DATA_DIR``) and PostgreSQL (psycopg 3) when several replicas share the profiles. Every
method is blocking: the service calls them in the thread pool, never on the event loop.

Revisions of a name are numbered 1, 2, ... one at a time: a PUT runs in one transaction that
first locks the name's row of ``robots`` (``SELECT ... FOR UPDATE`` on PostgreSQL; on SQLite
the transaction is ``BEGIN IMMEDIATE``, the database's write lock, with a busy timeout), and
the primary key ``(name, revision)`` of ``robot_revisions`` refuses a duplicate; the one
race left, two first PUTs of a new name, ends in an ``IntegrityError`` for one of them, which
is retried. So no revision is lost or stored twice, across threads, workers and replicas.

A revision never changes, so each worker keeps the revisions it has read
(:meth:`RobotStore.resolve`, an LRU of ``cache_size`` entries); a request by name costs one
indexed lookup of the latest revision number, a pinned ``name@rev`` none at all once cached.

The database (:class:`app.store.database.Database`, shared with the stored schedules) says how
faults are met: a restarted PostgreSQL fails no request, a database that does not answer is
503 ``database_unavailable`` with ``Retry-After``, never a 500.
"""

from __future__ import annotations

import random
import re
import threading
import time
from collections import OrderedDict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any

import orjson
from sqlalchemy import Connection, Engine, insert, select, update
from sqlalchemy.engine import URL
from sqlalchemy.exc import DBAPIError, IntegrityError, SQLAlchemyError

from pmc_core import PMCParameters

from ..core.errors import ApiError
from ..core.names import NAME_LENGTH, NAME_PATTERN, REF_PATTERN
from .canonical import canonical_parameters, parameters_sha256
from .database import Database, db_errors
from .errors import (
    DatabaseUnavailable,
    PreconditionFailed,
    ReadOnlyRobot,
    UnknownRevision,
    UnknownRobot,
)
from .schema import revisions, robots

__all__ = [
    "DEFAULT_ROBOT",
    "NAME_PATTERN",
    "REF_PATTERN",
    "RobotProfile",
    "RobotStore",
    "etag",
    "etag_matches",
]

#: The built-in profile (the library's defaults): read-only, never stored.
DEFAULT_ROBOT = "default"
_NAME = re.compile(NAME_PATTERN)
#: Attempts of a PUT that lost a race (IntegrityError, serialization failure, deadlock).
MAX_ATTEMPTS = 50
#: PostgreSQL SQLSTATEs worth a retry: serialization failure, deadlock detected.
_RETRY_SQLSTATES = frozenset({"40001", "40P01"})


def etag(name: str, revision: int) -> str:
    """The ``ETag`` of a revision: ``"<name>@<revision>"`` (quoted, strong)."""
    return f'"{name}@{revision}"'


def etag_matches(if_match: str, current: str | None) -> bool:
    """``If-Match`` (a list of ETags or ``*``) against the current ETag (``None``: no
    profile), by strong comparison (RFC 9110 13.1.1): a weak ``W/`` tag never matches."""
    tags = [t.strip() for t in if_match.split(",") if t.strip()]
    if current is None:
        return False
    return "*" in tags or current in tags


@dataclass(frozen=True)
class RobotProfile:
    """One immutable revision of a named robot."""

    name: str
    revision: int
    parameters: PMCParameters
    sha256: str
    description: str
    created_at: datetime

    @property
    def etag(self) -> str:
        return etag(self.name, self.revision)


def _utc(value: datetime) -> datetime:
    # SQLite hands back naive datetimes (stored as UTC)
    return value if value.tzinfo is not None else value.replace(tzinfo=UTC)


def _profile(row: Any) -> RobotProfile:
    return RobotProfile(
        name=row.name,
        revision=int(row.revision),
        parameters=PMCParameters.from_dict(orjson.loads(row.parameters)),
        sha256=row.sha256,
        description=row.description,
        created_at=_utc(row.created_at),
    )


def _retryable(exc: DBAPIError) -> bool:
    if isinstance(exc, IntegrityError):
        return True
    return getattr(exc.orig, "sqlstate", None) in _RETRY_SQLSTATES


class RobotStore:
    """Robot profiles in the database at ``url`` (SQLAlchemy URL). Thread-safe; blocking."""

    def __init__(self, db: Database | str, *, cache_size: int = 1024):
        self.db = db if isinstance(db, Database) else Database(db)
        # the hot lookup of latest_revision, in the driver's own parameter style
        self._latest_sql = (
            f"SELECT latest_revision FROM {robots.name} WHERE name = {self.db.marker} "
            "AND NOT deleted"
        )
        self._cache: OrderedDict[tuple[str, int], RobotProfile] = OrderedDict()
        self._cache_size = cache_size
        self._lock = threading.Lock()

    @property
    def url(self) -> URL:
        """The database's URL."""
        return self.db.url

    @property
    def engine(self) -> Engine:
        """The database's engine."""
        return self.db.engine

    @property
    def is_sqlite(self) -> bool:
        return self.db.is_sqlite

    # -- lifecycle -----------------------------------------------------------------------

    def open(self) -> None:
        """The database's schema (:meth:`Database.open`)."""
        self.db.open()

    def check(self) -> str:
        """``'ok'`` when the database answers, else why not (:meth:`Database.check`)."""
        return self.db.check()

    def dispose(self) -> None:
        """Close the pooled connections."""
        self.db.dispose()

    # -- writes --------------------------------------------------------------------------

    def put(
        self,
        name: str,
        parameters: PMCParameters,
        *,
        description: str = "",
        if_match: str | None = None,
    ) -> RobotProfile:
        """Store ``parameters`` (the full set) as the next revision of ``name`` and return it.

        ``if_match`` (an ``If-Match`` header value): stored only while the latest revision
        has that ETag, else :class:`PreconditionFailed` and nothing is stored. A deleted
        name continues its numbering (its old revisions stay readable). ``default`` is
        :class:`ReadOnlyRobot`.
        """
        self._check_writable(name)
        self.db.ensure_schema()
        canonical = canonical_parameters(parameters)
        sha = parameters_sha256(parameters)
        for attempt in range(MAX_ATTEMPTS):
            try:
                with _db_errors_but_retryable(), self.db.write() as conn:
                    row = conn.execute(
                        select(robots.c.latest_revision, robots.c.deleted)
                        .where(robots.c.name == name)
                        .with_for_update()
                    ).first()
                    current = None
                    if row is not None and not row.deleted:
                        current = etag(name, row.latest_revision)
                    if if_match is not None and not etag_matches(if_match, current):
                        raise PreconditionFailed(name, if_match, current)
                    revision = 1 if row is None else int(row.latest_revision) + 1
                    now = datetime.now(UTC)
                    if row is None:
                        conn.execute(
                            insert(robots).values(
                                name=name, latest_revision=revision, deleted=False, updated_at=now
                            )
                        )
                    else:
                        conn.execute(
                            update(robots)
                            .where(robots.c.name == name)
                            .values(latest_revision=revision, deleted=False, updated_at=now)
                        )
                    conn.execute(
                        insert(revisions).values(
                            name=name,
                            revision=revision,
                            parameters=canonical.decode(),
                            sha256=sha,
                            description=description,
                            created_at=now,
                        )
                    )
            except DBAPIError as exc:
                if not _retryable(exc) or attempt == MAX_ATTEMPTS - 1:
                    raise DatabaseUnavailable(type(exc).__name__) from exc
                time.sleep(random.uniform(0.0, 0.002 * (attempt + 1)))
                continue
            profile = RobotProfile(name, revision, parameters, sha, description, now)
            self._remember(profile)
            return profile
        raise AssertionError("unreachable")  # pragma: no cover

    def delete(self, name: str, *, if_match: str | None = None) -> None:
        """Delete the name: it answers :class:`UnknownRobot` from now on, but its revisions
        stay readable (:meth:`revision`). ``if_match`` as for :meth:`put`."""
        self._check_writable(name)
        self.db.ensure_schema()
        with db_errors(), self.db.write() as conn:
            row = conn.execute(
                select(robots.c.latest_revision, robots.c.deleted)
                .where(robots.c.name == name)
                .with_for_update()
            ).first()
            if row is None or row.deleted:
                raise UnknownRobot(name)
            if if_match is not None and not etag_matches(if_match, etag(name, row.latest_revision)):
                raise PreconditionFailed(name, if_match, etag(name, row.latest_revision))
            conn.execute(
                update(robots)
                .where(robots.c.name == name)
                .values(deleted=True, updated_at=datetime.now(UTC))
            )

    # -- reads ---------------------------------------------------------------------------

    def latest_revision(self, name: str, field: str = "name") -> int:
        """The latest revision number of ``name``; :class:`UnknownRobot` if there is none
        (never stored or deleted). One primary-key lookup on the DBAPI connection
        (:meth:`Database.fetch_one`): it runs on every request by name."""
        row = self.db.fetch_one(self._latest_sql, name)
        if row is None:
            raise UnknownRobot(name, field)
        return int(row[0])

    def latest(self, name: str) -> RobotProfile:
        """The latest revision of ``name`` (:class:`UnknownRobot` if none)."""
        return self.resolve(name)

    def revision(self, name: str, revision: int, field: str = "revision") -> RobotProfile:
        """Revision ``revision`` of ``name``, deleted names included (they stay readable);
        :class:`UnknownRevision` (:class:`UnknownRobot` if the name was never stored)."""
        key = (name, revision)
        with self._lock:
            cached = self._cache.get(key)
            if cached is not None:
                self._cache.move_to_end(key)
                return cached

        def read(conn: Connection) -> tuple[Any, bool]:
            row = conn.execute(
                select(revisions).where(revisions.c.name == name, revisions.c.revision == revision)
            ).first()
            known = row is not None or (
                conn.execute(select(robots.c.name).where(robots.c.name == name)).first() is not None
            )
            return row, known

        row, known = self.db.read(read)
        if row is None:
            if not known:
                raise UnknownRobot(name, "name" if field == "revision" else field)
            raise UnknownRevision(name, revision, field)
        profile = _profile(row)
        self._remember(profile)
        return profile

    def resolve_ref(self, ref: str, field: str = "robot") -> RobotProfile:
        """The profile of a request's ``robot`` name: ``cell-7`` (latest) or ``cell-7@3``."""
        name, _, rev = ref.partition("@")
        return self.resolve(name, int(rev) if rev else None, field)

    def resolve(self, name: str, revision: int | None = None, field: str = "name") -> RobotProfile:
        """The profile a request names: ``revision`` pinned, or the latest. Revisions come
        from this worker's cache once read (they never change)."""
        if revision is None:
            revision = self.latest_revision(name, field)
        return self.revision(name, revision, field)

    def list(self) -> list[RobotProfile]:
        """The latest revision of every stored (not deleted) name, by name."""
        query = (
            select(revisions)
            .join(
                robots,
                (robots.c.name == revisions.c.name)
                & (robots.c.latest_revision == revisions.c.revision),
            )
            .where(robots.c.deleted.is_(False))
            .order_by(revisions.c.name)
        )
        return self.db.read(lambda conn: [_profile(row) for row in conn.execute(query)])

    # -- helpers -------------------------------------------------------------------------

    @staticmethod
    def _check_writable(name: str) -> None:
        if name == DEFAULT_ROBOT:
            raise ReadOnlyRobot(name)
        if not _NAME.match(name) or not name.strip("."):
            # all dots ('.', '..') match the pattern but no URL can address them
            raise ApiError(
                422,
                "invalid_name",
                f"name: {name[:80]!r} is not 1-{NAME_LENGTH} characters of A-Z a-z 0-9 . _ - "
                "(not only dots)",
                {"field": "name", "pattern": NAME_PATTERN},
            )

    def _remember(self, profile: RobotProfile) -> None:
        with self._lock:
            self._cache[(profile.name, profile.revision)] = profile
            self._cache.move_to_end((profile.name, profile.revision))
            while len(self._cache) > self._cache_size:
                self._cache.popitem(last=False)


@contextmanager
def _db_errors_but_retryable() -> Iterator[None]:
    """As :func:`_db_errors`, but DBAPI errors pass through to the retry loop of a PUT."""
    try:
        yield
    except DBAPIError:
        raise
    except SQLAlchemyError as exc:
        raise DatabaseUnavailable(type(exc).__name__) from exc
