"""The schema of the store by migration (Alembic): every database is brought to the newest
revision at startup, whatever it was.

- revision ``0001``: the robot profiles (``robots``, ``robot_revisions``);
- revision ``0002``: the stored schedules (``schedules``).

A database made before migrations (the profiles' tables, created directly by an earlier
version, and no ``alembic_version``) is stamped ``0001`` first, so its profiles are kept.
Replicas and workers starting together take turns: PostgreSQL under a transaction-scoped
advisory lock, SQLite under its write lock (``BEGIN IMMEDIATE``); the second finds the
schema new and does nothing. The scripts live in ``app/store/migrations/versions``.
"""

from __future__ import annotations

from pathlib import Path

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from sqlalchemy import Engine, inspect

__all__ = ["BASE_REVISION", "HEAD_REVISION", "MIGRATIONS", "alembic_config", "migrate"]

#: The directory of the migration scripts.
MIGRATIONS = Path(__file__).with_name("migrations")
#: The revision of a database made before migrations (the profiles alone).
BASE_REVISION = "0001"
#: The newest revision.
HEAD_REVISION = "0002"
#: PostgreSQL advisory lock that serialises migrations between replicas (any fixed int64).
_LOCK_KEY = 0x504D435F4D494752  # "PMC_MIGR"


def alembic_config() -> Config:
    """Alembic's configuration of the store's scripts (no alembic.ini needed)."""
    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS))
    return cfg


def migrate(engine: Engine) -> None:
    """Bring the database of ``engine`` to :data:`HEAD_REVISION`, in one transaction."""
    cfg = alembic_config()
    with engine.connect() as conn:
        conn.execution_options(pmc_write=True)  # SQLite: BEGIN IMMEDIATE, the write lock
        with conn.begin():
            if conn.dialect.name == "postgresql":
                conn.exec_driver_sql(f"SELECT pg_advisory_xact_lock({_LOCK_KEY})")
            cfg.attributes["connection"] = conn
            current = MigrationContext.configure(conn).get_current_revision()
            if current is None and inspect(conn).has_table("robots"):
                command.stamp(cfg, BASE_REVISION)  # made before migrations: its profiles stay
            command.upgrade(cfg, "head")
