"""The store of the app (``app.state.store``, built by ``create_app``) as a dependency."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request

from .store import RobotStore

__all__ = ["StoreDep", "app_store"]


async def app_store(request: Request) -> RobotStore:
    """The app's :class:`RobotStore` (``async``: no thread hop)."""
    store: RobotStore = request.app.state.store
    return store


StoreDep = Annotated[RobotStore, Depends(app_store)]
