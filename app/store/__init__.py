"""The service's store in one SQL database (SQLAlchemy Core; SQLite by default, PostgreSQL for
several replicas; the schema by Alembic migrations): the named, revisioned robot profiles and
the stored schedules. ``pmc_core`` knows nothing of it; the services resolve a request's
``"robot": "name"`` and keep the schedules a PLC reads page by page through it."""

from .canonical import canonical_parameters, default_sha256, parameters_sha256
from .database import Database
from .deps import SchedulesDep, StoreDep, app_schedules, app_store
from .errors import (
    DatabaseUnavailable,
    PreconditionFailed,
    ReadOnlyRobot,
    UnknownRevision,
    UnknownRobot,
    UnknownSchedule,
)
from .schedules import SCHEDULE_ID_PATTERN, ScheduleStore, StoredSchedule, valid_schedule_id
from .store import (
    DEFAULT_ROBOT,
    NAME_PATTERN,
    REF_PATTERN,
    RobotProfile,
    RobotStore,
    etag,
    etag_matches,
)

__all__ = [
    "DEFAULT_ROBOT",
    "SCHEDULE_ID_PATTERN",
    "Database",
    "ScheduleStore",
    "SchedulesDep",
    "StoredSchedule",
    "UnknownSchedule",
    "app_schedules",
    "valid_schedule_id",
    "NAME_PATTERN",
    "REF_PATTERN",
    "DatabaseUnavailable",
    "PreconditionFailed",
    "ReadOnlyRobot",
    "RobotProfile",
    "RobotStore",
    "StoreDep",
    "UnknownRevision",
    "UnknownRobot",
    "app_store",
    "canonical_parameters",
    "default_sha256",
    "etag",
    "etag_matches",
    "parameters_sha256",
]
