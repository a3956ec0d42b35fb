"""``/v1/robots``: stored robot profiles (request -> :class:`~app.store.RobotStore` -> answer)
and the built-in ``default``. Blocking (the database): the routes call these in the thread
pool."""

from __future__ import annotations

from typing import Any

from pmc_core import PMCParameters

from ..schemas.robots import RobotProfileBody
from ..store import DEFAULT_ROBOT, RobotProfile, RobotStore, UnknownRevision
from .common import request_robot

__all__ = [
    "default_answer",
    "delete_robot",
    "get_revision",
    "get_robot",
    "list_robots",
    "profile_answer",
    "put_robot",
]


def default_answer() -> dict[str, Any]:
    """``GET /v1/robots/default``: the library's parameters with units and descriptions."""
    return {"name": DEFAULT_ROBOT, "parameters": PMCParameters.describe()}


def _summary(p: RobotProfile) -> dict[str, Any]:
    return {
        "name": p.name,
        "revision": p.revision,
        "sha256": p.sha256,
        "description": p.description,
        "created_at": p.created_at.isoformat().replace("+00:00", "Z"),
    }


def profile_answer(p: RobotProfile) -> dict[str, Any]:
    """The answer of one revision: its summary and the full parameter set."""
    return {**_summary(p), "parameters": p.parameters.to_dict()}


def put_robot(
    store: RobotStore, name: str, body: RobotProfileBody, *, if_match: str | None
) -> RobotProfile:
    """Validate the overrides exactly as a body's ``robot`` (errors name
    ``parameters.<name>``) and store the full set as the next revision of ``name``."""
    params = request_robot(body.parameters, field="parameters")
    return store.put(name, params, description=body.description, if_match=if_match)


def get_robot(store: RobotStore, name: str) -> RobotProfile:
    """The latest revision of ``name`` (404 ``unknown_robot``)."""
    return store.latest(name)


def get_revision(store: RobotStore, name: str, revision: int) -> RobotProfile:
    """Revision ``revision`` of ``name``, also of a deleted name (404 ``unknown_revision``;
    ``default`` has none)."""
    if name == DEFAULT_ROBOT:
        raise UnknownRevision(name, revision)
    return store.revision(name, revision)


def list_robots(store: RobotStore) -> dict[str, Any]:
    """``GET /v1/robots``: the latest revision of every stored name."""
    return {"robots": [_summary(p) for p in store.list()]}


def delete_robot(store: RobotStore, name: str, *, if_match: str | None) -> None:
    """Delete ``name`` (its revisions stay readable)."""
    store.delete(name, if_match=if_match)
