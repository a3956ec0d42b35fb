"""The service's one SQL database (SQLAlchemy Core): the engine every store shares (robot
profiles, stored schedules), its schema by migration, and how it meets faults.

SQLite by default (a file under ``PMC_DATA_DIR``, WAL mode with a busy timeout: the workers of
one machine share it and never answer "database is locked"), PostgreSQL (psycopg 3) when
several replicas share it. Every method is blocking: the service calls them in the thread
pool, never on the event loop.

Faults. A pooled PostgreSQL connection dies when the server restarts; the pool's liveness
check (``pool_pre_ping``: a ping at each checkout, one round trip) finds it dead before a
request uses it, invalidates the pool and reconnects. A read that still meets a disconnect
(the server went away between the ping and the query) is retried once on a fresh connection
(:data:`READ_ATTEMPTS`): reads are idempotent. Writes are not retried on a disconnect (the
commit may or may not have happened): they answer 503. While the database does not answer,
every operation that needs it answers 503 ``database_unavailable`` with ``Retry-After``, never
a 500; the schema is made on first use when the database was down at startup.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

from sqlalchemy import Connection, Engine, create_engine, event, text
from sqlalchemy.engine import make_url
from sqlalchemy.exc import DBAPIError, SQLAlchemyError

from .errors import DatabaseUnavailable
from .migrate import migrate

__all__ = ["READ_ATTEMPTS", "SQLITE_BUSY_TIMEOUT", "Database", "db_errors"]

T = TypeVar("T")

#: Seconds a SQLite writer waits for the write lock before giving up.
SQLITE_BUSY_TIMEOUT = 30.0
#: Attempts of an idempotent read that met a dropped connection: the first, one retry.
READ_ATTEMPTS = 2
#: Attempts of the schema's migration at startup (replicas starting together wait for one
#: another; a database still coming up is retried).
OPEN_ATTEMPTS = 5


@contextmanager
def db_errors() -> Iterator[None]:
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
        # a write takes SQLite's write lock at BEGIN: two writers never read the same state
        write = conn.get_execution_options().get("pmc_write", False)
        conn.exec_driver_sql("BEGIN IMMEDIATE" if write else "BEGIN")

    return engine


class Database:
    """The database at ``url`` (SQLAlchemy URL). Thread-safe; blocking."""

    def __init__(self, url: str):
        self.url = make_url(url)
        self.is_sqlite = self.url.get_backend_name() == "sqlite"
        self.is_postgresql = self.url.get_backend_name() == "postgresql"
        if self.is_sqlite:
            self.engine = _sqlite_engine(url)
        else:
            # pre-ping: a connection a server restart has killed is found dead at checkout
            # and replaced (with every other pooled one), instead of failing its request
            self.engine = create_engine(
                url, pool_pre_ping=True, pool_recycle=3600, connect_args={"connect_timeout": 5}
            )
        #: the DBAPI's parameter marker of a statement's ``name`` (hot paths on raw cursors)
        self.marker = {"named": ":name", "pyformat": "%(name)s"}.get(
            self.engine.dialect.paramstyle, "?"
        )
        self._named = self.engine.dialect.paramstyle in ("named", "pyformat")
        self._schema_ready = False

    # -- lifecycle -----------------------------------------------------------------------

    def open(self) -> None:
        """Create the SQLite file's directory and bring the schema to the newest revision
        (:func:`app.store.migrate.migrate`; idempotent, serialised between replicas)."""
        if self.is_sqlite and self.url.database not in (None, "", ":memory:"):
            Path(self.url.database).parent.mkdir(parents=True, exist_ok=True)
        for attempt in range(OPEN_ATTEMPTS):
            try:
                migrate(self.engine)
                break
            except SQLAlchemyError:
                if attempt == OPEN_ATTEMPTS - 1:
                    raise
                time.sleep(0.1 * (attempt + 1))
        self._schema_ready = True

    def ensure_schema(self) -> None:
        """The schema, if startup could not make it (the database was down then)."""
        if not self._schema_ready:
            try:
                self.open()
            except (SQLAlchemyError, OSError) as exc:  # no server, no directory for the file
                raise DatabaseUnavailable(type(exc).__name__) from exc

    def check(self) -> str:
        """``'ok'`` when the database answers (making the schema if startup could not), else
        why not; for ``/readyz``. Never raises."""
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

    # -- access --------------------------------------------------------------------------

    @contextmanager
    def write(self) -> Iterator[Connection]:
        """One write transaction (SQLite: ``BEGIN IMMEDIATE``, the write lock at once)."""
        with self.engine.connect() as conn:
            conn.execution_options(pmc_write=True)
            with conn.begin():
                yield conn

    def read(self, read: Callable[[Connection], T]) -> T:
        """``read(conn)`` on a pooled connection; once more on a new one when the first
        meets a dropped connection (reads are idempotent); 503 when the database is down."""
        self.ensure_schema()
        for attempt in range(READ_ATTEMPTS):
            try:
                with self.engine.connect() as conn:
                    return read(conn)
            except SQLAlchemyError as exc:
                if not _disconnected(exc) or attempt == READ_ATTEMPTS - 1:
                    raise DatabaseUnavailable(type(exc).__name__) from exc
        raise AssertionError("unreachable")  # pragma: no cover

    def fetch_one(self, sql: str, name: str) -> Any:
        """The first row of ``sql`` (one parameter, :attr:`marker`) for ``name``, on the DBAPI
        connection itself: for lookups on every request, where SQLAlchemy's statement
        machinery costs ~5x the query (0.2 ms against 0.04 ms on SQLite). A dropped
        connection is retried once on a new one; 503 when the database is down."""
        self.ensure_schema()
        for attempt in range(READ_ATTEMPTS):
            try:
                return self._fetch_one(sql, name)
            except DatabaseUnavailable as exc:
                if not exc.retryable or attempt == READ_ATTEMPTS - 1:
                    raise
        raise AssertionError("unreachable")  # pragma: no cover

    def _fetch_one(self, sql: str, name: str) -> Any:
        try:
            raw = self.engine.raw_connection()
        except Exception as exc:  # no connection: 503
            raise DatabaseUnavailable(type(exc).__name__) from exc
        cur = None
        try:
            driver = raw.driver_connection
            if self.is_postgresql:  # one round trip: no BEGIN, no ROLLBACK on return
                driver.autocommit = True  # type: ignore[union-attr]
            cur = raw.cursor()
            try:
                cur.execute(sql, {"name": name} if self._named else (name,))
                row = cur.fetchone()
            finally:
                cur.close()
            if self.is_postgresql:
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
