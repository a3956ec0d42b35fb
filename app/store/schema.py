"""The tables of the robot profile store (SQLAlchemy Core; SQLite and PostgreSQL).

- ``robots``: one row per name, the latest revision and whether the name is deleted. A PUT
  locks this row (``SELECT ... FOR UPDATE`` on PostgreSQL, ``BEGIN IMMEDIATE`` on SQLite),
  so revisions of one name are numbered one at a time.
- ``robot_revisions``: one immutable row per revision, primary key ``(name, revision)``:
  a revision can never be stored twice; the full parameter set in canonical JSON
  (:mod:`app.store.canonical`) and its SHA-256.

- ``schedules``: one row per stored schedule, its content-addressed ``id`` the primary key:
  the canonical request (JSON), its summary and ``meta`` (JSON), the robot it was computed
  for (name, revision and the sha256 of its full parameter set), the library version and the
  result itself as binary (:meth:`pmc_core.ScheduleResult.to_bytes`); indexed for the
  newest-first listing (``created_at``, ``id``), by robot and by label.

The schema is made by migration (:mod:`app.store.migrate`, Alembic): revision ``0001`` the
profiles, ``0002`` the schedules (``SCHEMA_VERSION``); a test checks that the migrated
schema is this one.
"""

from __future__ import annotations

from sqlalchemy import (
    Boolean,
    Column,
    DateTime,
    ForeignKey,
    Index,
    Integer,
    LargeBinary,
    MetaData,
    PrimaryKeyConstraint,
    String,
    Table,
    Text,
)

from ..core.names import NAME_LENGTH

__all__ = ["NAME_LENGTH", "SCHEMA_VERSION", "SCHEDULE_ID_LENGTH", "metadata", "revisions"]
__all__ += ["robots", "schedules"]

#: The schema's revision (the tables below): the Alembic revision it is made by.
SCHEMA_VERSION = 2
#: Hex digits of a stored schedule's id (128 bits of its SHA-256).
SCHEDULE_ID_LENGTH = 32

metadata = MetaData()

robots = Table(
    "robots",
    metadata,
    Column("name", String(NAME_LENGTH), primary_key=True),
    Column("latest_revision", Integer, nullable=False),
    Column("deleted", Boolean, nullable=False, default=False),
    Column("updated_at", DateTime(timezone=True), nullable=False),
)

revisions = Table(
    "robot_revisions",
    metadata,
    Column("name", String(NAME_LENGTH), ForeignKey("robots.name"), nullable=False),
    Column("revision", Integer, nullable=False),
    Column("parameters", Text, nullable=False, doc="canonical JSON of the full set"),
    Column("sha256", String(64), nullable=False),
    Column("description", Text, nullable=False, default=""),
    Column("created_at", DateTime(timezone=True), nullable=False),
    PrimaryKeyConstraint("name", "revision", name="robot_revisions_pk"),
)

schedules = Table(
    "schedules",
    metadata,
    Column("id", String(SCHEDULE_ID_LENGTH), primary_key=True),
    Column("created_at", DateTime(timezone=True), nullable=False),
    Column("label", String(64), nullable=True),
    Column("robot_name", String(NAME_LENGTH), nullable=True),
    Column("robot_revision", Integer, nullable=True),
    Column("robot_sha256", String(64), nullable=False),
    Column("library_version", String(32), nullable=False),
    Column("request", Text, nullable=False, doc="the canonical request (JSON)"),
    Column("summary", Text, nullable=False, doc="the schedule's summary (JSON)"),
    Column("meta", Text, nullable=False, doc="its provenance, no per-request field (JSON)"),
    Column("result", LargeBinary, nullable=False, doc="ScheduleResult.to_bytes()"),
    Column("result_bytes", Integer, nullable=False),
    Index("schedules_created", "created_at", "id"),
    Index("schedules_robot", "robot_name", "created_at"),
    Index("schedules_label", "label"),
)
