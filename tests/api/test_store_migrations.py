"""The store's schema by migration, on SQLite and on a real PostgreSQL: a new database gets the
newest revision, the migrated schema is the one the code declares, and a database made before
migrations (the robot profiles' tables only) keeps its profiles and gains the schedules."""

from __future__ import annotations

from datetime import UTC, datetime

import orjson
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import create_engine, insert, inspect

from app.store import Database, RobotStore
from app.store.migrate import HEAD_REVISION
from app.store.schema import metadata, revisions, robots
from pmc_core import PMCParameters


def _revision(url: str) -> str | None:
    engine = create_engine(url)
    try:
        with engine.connect() as conn:
            return MigrationContext.configure(conn).get_current_revision()
    finally:
        engine.dispose()


def test_a_new_database_is_migrated_to_the_declared_schema(database_url):
    db = Database(database_url)
    db.open()
    db.open()  # idempotent: a second worker or replica starting finds it new
    assert _revision(database_url) == HEAD_REVISION
    with db.engine.connect() as conn:
        diffs = compare_metadata(MigrationContext.configure(conn), metadata)
        tables = set(inspect(conn).get_table_names())
    assert diffs == [], diffs
    assert {"robots", "robot_revisions", "schedules", "alembic_version"} <= tables
    db.dispose()


def test_a_database_from_before_migrations_keeps_its_profiles(database_url):
    engine = create_engine(database_url)
    metadata.create_all(engine, tables=[robots, revisions])  # as the previous version did
    now = datetime.now(UTC)
    params = PMCParameters(tau_max=7.5).to_dict()
    with engine.begin() as conn:
        conn.execute(insert(robots).values(name="cell-7", latest_revision=1, deleted=False,
                                           updated_at=now))  # fmt: skip
        conn.execute(insert(revisions).values(
            name="cell-7", revision=1, parameters=orjson.dumps(params).decode(),
            sha256="0" * 64, description="old", created_at=now,
        ))  # fmt: skip
    engine.dispose()
    assert _revision(database_url) is None
    store = RobotStore(database_url)
    store.open()
    assert _revision(database_url) == HEAD_REVISION
    assert store.latest("cell-7").parameters.tau_max == 7.5
    with store.engine.connect() as conn:
        assert inspect(conn).has_table("schedules")
    store.dispose()
