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

Database faults. A pooled PostgreSQL connection dies when the server restarts; the pool's
liveness check (``pool_pre_ping``: a ping at each checkout, one round trip) finds it dead
before the request uses it, invalidates the pool and reconnects. A read that still meets a
disconnect (the server went away between the ping and the query) is retried once on a fresh
connection (:data:`READ_ATTEMPTS`): reads are idempotent. Writes are not retried on a
disconnect (the commit may or may not have happened): they answer 503. While the database
does not answer, every operation that needs it answers 503 ``database_unavailable`` with
``Retry-After`` (:data:`RETRY_AFTER_S`), never a 500.
"""

from __future__ import annotations

import random
import re
import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, TypeVar

import orjson
from sqlalchemy import Connection, Engine, create_engine, event, insert, select, text, update
from sqlalchemy.engine import make_url
from sqlalchemy.exc import DBAPIError, IntegrityError, SQLAlchemyError

from pmc_core import PMCParameters

from ..core.errors import ApiError
from ..core.names import NAME_LENGTH, NAME_PATTERN, REF_PATTERN
from .canonical import canonical_parameters, parameters_sha256
from .errors import (
    DatabaseUnavailable,
    PreconditionFailed,
    ReadOnlyRobot,
    UnknownRevision,
    UnknownRobot,
)
from .schema import metadata, revisions, robots

__all__ = [
    "DEFAULT_ROBOT",
    "NAME_PATTERN",
    "REF_PATTERN",
    "RobotProfile",
    "RobotStore",
    "etag",
    "etag_matches",
]

_T = TypeVar("_T")

#: The built-in profile (the library's defaults): read-only, never stored.
DEFAULT_ROBOT = "default"
_NAME = re.compile(NAME_PATTERN)
#: Attempts of a PUT that lost a race (IntegrityError, serialization failure, deadlock).
MAX_ATTEMPTS = 50
#: PostgreSQL SQLSTATEs worth a retry: serialization failure, deadlock detected.
_RETRY_SQLSTATES = frozenset({"40001", "40P01"})
#: Seconds a SQLite writer waits for the write lock before giving up.
SQLITE_BUSY_TIMEOUT = 30.0
#: Attempts of an idempotent read that met a dropped connection: the first, one retry.
READ_ATTEMPTS = 2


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


@contextmanager
def _db_errors() -> Iterator[None]:
    """A database that does not answer is a 503, not a 500."""
    try:
        yield
    except SQLAlchemyError as exc:
        raise DatabaseUnavailable(type(exc).__name__) from exc


def _disconnected(exc: BaseException) -> bool:
    """Whether a SQLAlchemy error is a dropped connection (the pool has invalidated it)."""
    return isinstance(exc, DBAPIError) and bool(exc.connection_invalidated)


def _sqlite_engine(url: str) -> Engine:
    engine = create_engine(
        url, connect_args={"check_same_thread": False, "timeout": SQLITE_BUSY_TIMEOUT}
    )

    @event.listens_for(engine, "connect")
    def _connect(dbapi_conn: Any, _record: Any) -> None:
        dbapi_conn.isolation_level = None  # SQLAlchemy's "begin" below emits BEGIN itself
        cur = dbapi_conn.cursor()
        # the wait first: switching to WAL takes a lock another worker may hold right now
        cur.execute(f"PRAGMA busy_timeout={int(SQLITE_BUSY_TIMEOUT * 1000)}")
        cur.execute("PRAGMA journal_mode=WAL")  # readers never wait for the writer
        cur.execute("PRAGMA foreign_keys=ON")
        cur.close()

    @event.listens_for(engine, "begin")
    def _begin(conn: Connection) -> None:
        # a write takes SQLite's write lock at BEGIN: two PUTs never read the same latest
        write = conn.get_execution_options().get("pmc_write", False)
        conn.exec_driver_sql("BEGIN IMMEDIATE" if write else "BEGIN")

    return engine


class RobotStore:
    """Robot profiles in the database at ``url`` (SQLAlchemy URL). Thread-safe; blocking."""

    def __init__(self, url: str, *, cache_size: int = 1024):
        self.url = make_url(url)
        self.is_sqlite = self.url.get_backend_name() == "sqlite"
        if self.is_sqlite:
            self.engine = _sqlite_engine(url)
        else:
            # pre-ping: a connection a server restart has killed is found dead at checkout
            # and replaced (with every other pooled one), instead of failing its request
            self.engine = create_engine(
                url, pool_pre_ping=True, pool_recycle=3600, connect_args={"connect_timeout": 5}
            )
        # the hot lookup of latest_revision, in the driver's own parameter style
        self._autocommit_reads = self.url.get_backend_name() == "postgresql"
        self._named = self.engine.dialect.paramstyle in ("named", "pyformat")
        marker = {"named": ":name", "pyformat": "%(name)s"}.get(self.engine.dialect.paramstyle, "?")
        self._latest_sql = (
            f"SELECT latest_revision FROM {robots.name} WHERE name = {marker} AND NOT deleted"
        )
        self._cache: OrderedDict[tuple[str, int], RobotProfile] = OrderedDict()
        self._cache_size = cache_size
        self._lock = threading.Lock()
        self._schema_ready = False

    # -- lifecycle -----------------------------------------------------------------------

    def open(self) -> None:
        """Create the SQLite file's directory and the schema (idempotent; replicas starting
        together may race on ``CREATE TABLE``: the loser retries and finds the tables)."""
        if self.is_sqlite and self.url.database not in (None, "", ":memory:"):
            Path(self.url.database).parent.mkdir(parents=True, exist_ok=True)
        for attempt in range(5):
            try:
                metadata.create_all(self.engine)
                break
            except SQLAlchemyError:
                if attempt == 4:
                    raise
                time.sleep(0.1 * (attempt + 1))
        self._schema_ready = True

    def check(self) -> str:
        """``'ok'`` when the database answers (creating the schema if startup could not),
        else why not; for ``/readyz``. Never raises."""
        try:
            if not self._schema_ready:
                self.open()
            with self.engine.connect() as conn:
                conn.execute(text("SELECT 1"))
            return "ok"
        except Exception as exc:  # reported by /readyz, not raised
            return f"unreachable: {type(exc).__name__}"

    def dispose(self) -> None:
        """Close the pooled connections."""
        self.engine.dispose()

    # -- writes --------------------------------------------------------------------------

    @contextmanager
    def _write(self) -> Iterator[Connection]:
        with self.engine.connect() as conn:
            conn.execution_options(pmc_write=True)
            with conn.begin():
                yield conn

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
        self._ensure_schema()
        canonical = canonical_parameters(parameters)
        sha = parameters_sha256(parameters)
        for attempt in range(MAX_ATTEMPTS):
            try:
                with _db_errors_but_retryable(), self._write() as conn:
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
        self._ensure_schema()
        with _db_errors(), self._write() as conn:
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
        (never stored or deleted). One primary-key lookup, on the DBAPI connection itself:
        it runs on every request by name, and SQLAlchemy's statement machinery costs ~5x
        the query (0.2 ms against 0.04 ms on SQLite). A dropped connection is retried once
        on a new one (:data:`READ_ATTEMPTS`)."""
        self._ensure_schema()
        for attempt in range(READ_ATTEMPTS):
            try:
                row = self._latest_row(name)
                break
            except DatabaseUnavailable as exc:
                if not exc.retryable or attempt == READ_ATTEMPTS - 1:
                    raise
        if row is None:
            raise UnknownRobot(name, field)
        return int(row[0])

    def _latest_row(self, name: str) -> Any:
        try:
            raw = self.engine.raw_connection()
        except Exception as exc:  # no connection: 503
            raise DatabaseUnavailable(type(exc).__name__) from exc
        cur = None
        try:
            driver = raw.driver_connection
            if self._autocommit_reads:  # one round trip: no BEGIN, no ROLLBACK on return
                driver.autocommit = True  # type: ignore[union-attr]
            cur = raw.cursor()
            try:
                cur.execute(self._latest_sql, {"name": name} if self._named else (name,))
                row = cur.fetchone()
            finally:
                cur.close()
            if self._autocommit_reads:
                driver.autocommit = False  # type: ignore[union-attr]
            return row
        except Exception as exc:  # a driver error: drop the connection, answer 503
            dbapi = self.engine.dialect.loaded_dbapi
            lost = isinstance(exc, dbapi.Error) and self.engine.dialect.is_disconnect(
                exc, raw.driver_connection, cur
            )
            raw.invalidate(exc)
            raise DatabaseUnavailable(type(exc).__name__, retryable=lost) from exc
        finally:
            raw.close()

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

        row, known = self._read(read)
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
        return self._read(lambda conn: [_profile(row) for row in conn.execute(query)])

    # -- helpers -------------------------------------------------------------------------

    def _ensure_schema(self) -> None:
        """The schema, if startup could not create it (the database was down then)."""
        if not self._schema_ready:
            try:
                self.open()
            except (SQLAlchemyError, OSError) as exc:  # no server, no directory for the file
                raise DatabaseUnavailable(type(exc).__name__) from exc

    def _read(self, read: Callable[[Connection], _T]) -> _T:
        """``read(conn)`` on a pooled connection; once more on a new one when the first
        meets a dropped connection (reads are idempotent); 503 when the database is down."""
        self._ensure_schema()
        for attempt in range(READ_ATTEMPTS):
            try:
                with self.engine.connect() as conn:
                    return read(conn)
            except SQLAlchemyError as exc:
                if not _disconnected(exc) or attempt == READ_ATTEMPTS - 1:
                    raise DatabaseUnavailable(type(exc).__name__) from exc
        raise AssertionError("unreachable")  # pragma: no cover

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
