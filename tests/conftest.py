"""Every test session gets its own empty data directory: the service's default SQLite store
(``PMC_DATA_DIR``) never lands in the work tree nor in a developer's ``./data``, and a
``PMC_DATABASE_URL`` of the calling shell never reaches a test server."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from _postgres import PostgresServer, postgres_server

_DATA_DIR: list[str] = []


def pytest_configure(config: pytest.Config) -> None:
    data = tempfile.mkdtemp(prefix="pmc-test-data-")
    _DATA_DIR.append(data)
    os.environ["PMC_DATA_DIR"] = data  # each xdist worker configures its own
    os.environ.pop("PMC_DATABASE_URL", None)


def pytest_unconfigure(config: pytest.Config) -> None:
    for d in _DATA_DIR:
        shutil.rmtree(d, ignore_errors=True)


def _started_postgres() -> Iterator[PostgresServer]:
    """A started server, stopped afterwards. Skipped with the reason when PostgreSQL is not
    installed, except in CI (``CI`` set), where the store must be tested on it: there it is
    an error."""
    try:
        cm = postgres_server()
        server = cm.__enter__()
    except RuntimeError as exc:
        if os.environ.get("CI"):
            raise
        pytest.skip(f"no PostgreSQL server for the store tests: {exc}")
    try:
        yield server
    finally:
        cm.__exit__(None, None, None)


@pytest.fixture(scope="session")
def postgres() -> Iterator[PostgresServer]:
    """A PostgreSQL server for the session (each xdist worker starts its own)."""
    yield from _started_postgres()


@pytest.fixture
def own_postgres() -> Iterator[PostgresServer]:
    """A PostgreSQL server of the test's own, which it may stop, start and restart."""
    yield from _started_postgres()


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """A fresh, empty store database: a SQLite file in ``tmp_path`` or a new database on the
    session's PostgreSQL server."""
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'store.sqlite3'}"
    server: PostgresServer = request.getfixturevalue("postgres")
    return server.new_database()
