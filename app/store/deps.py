"""The stores of the app (``app.state.store``, ``app.state.schedules``, built by
``create_app``) as dependencies."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request

from .schedules import ScheduleStore
from .store import RobotStore

__all__ = ["SchedulesDep", "StoreDep", "app_schedules", "app_store"]


async def app_store(request: Request) -> RobotStore:
    """The app's :class:`RobotStore` (``async``: no thread hop)."""
    store: RobotStore = request.app.state.store
    return store


async def app_schedules(request: Request) -> ScheduleStore:
    """The app's :class:`ScheduleStore` (``async``: no thread hop)."""
    schedules: ScheduleStore = request.app.state.schedules
    return schedules


StoreDep = Annotated[RobotStore, Depends(app_store)]
SchedulesDep = Annotated[ScheduleStore, Depends(app_schedules)]
