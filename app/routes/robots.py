"""``GET /v1/robots/default``: the default parameter set with units."""

from __future__ import annotations

from fastapi import APIRouter

from pmc_core import PMCParameters

from ..schemas.robots import RobotParameters

__all__ = ["router"]

router = APIRouter(prefix="/robots", tags=["robots"])


@router.get(
    "/default",
    operation_id="get_default_robot",
    summary="Default robot parameters with units",
    response_model=RobotParameters,
)
async def get_default_robot() -> dict[str, object]:
    """The model card's default parameter set (SI units); any of them can be overridden in a
    ``POST /v1/schedule`` body under ``robot``."""
    return {"name": "default", "parameters": PMCParameters.describe()}
