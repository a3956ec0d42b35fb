"""The tables of the robot profile store (SQLAlchemy Core; SQLite and PostgreSQL).

- ``robots``: one row per name, the latest revision and whether the name is deleted. A PUT
  locks this row (``SELECT ... FOR UPDATE`` on PostgreSQL, ``BEGIN IMMEDIATE`` on SQLite),
  so revisions of one name are numbered one at a time.
- ``robot_revisions``: one immutable row per revision, primary key ``(name, revision)``:
  a revision can never be stored twice; the full parameter set in canonical JSON
  (:mod:`app.store.canonical`) and its SHA-256.

One schema revision so far (``SCHEMA_VERSION``), created at startup; a second one would bring
Alembic migrations.
"""

from __future__ import annotations

from sqlalchemy import (
    Boolean,
    Column,
    DateTime,
    ForeignKey,
    Integer,
    MetaData,
    PrimaryKeyConstraint,
    String,
    Table,
    Text,
)

from ..core.names import NAME_LENGTH

__all__ = ["NAME_LENGTH", "SCHEMA_VERSION", "metadata", "revisions", "robots"]

#: The schema's revision (the tables below).
SCHEMA_VERSION = 1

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
