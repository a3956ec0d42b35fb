"""The robot profile store: named, revisioned robot parameter sets in a SQL database
(SQLAlchemy Core; SQLite by default, PostgreSQL for several replicas). ``pmc_core`` knows
nothing of it; the services resolve a request's ``"robot": "name"`` through it."""

from .canonical import canonical_parameters, default_sha256, parameters_sha256
from .deps import StoreDep, app_store
from .errors import (
    DatabaseUnavailable,
    PreconditionFailed,
    ReadOnlyRobot,
    UnknownRevision,
    UnknownRobot,
)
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
