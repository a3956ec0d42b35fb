"""``GET /v1/trajectories/adept``: the reference Adept test cycle (card section 5);
``GET /v1/trajectories/excitation``: the motion to log for identification."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..schemas.common import AngleUnit, ErrorBody, LengthUnit, Units
from ..schemas.identify import ExcitationResponse
from ..schemas.trajectories import ADEPT_DEFAULTS, EXCITATION_DEFAULTS, AdeptResponse
from ..services.identify import run_excitation
from ..services.trajectories import run_adept

__all__ = ["router"]

router = APIRouter(prefix="/trajectories", tags=["trajectories"])


@router.get(
    "/adept",
    operation_id="get_adept_cycle",
    summary="The reference Adept test cycle",
    response_model=AdeptResponse,
    responses={
        413: {"model": ErrorBody, "description": "samples over the limit"},
        422: {"model": ErrorBody, "description": "invalid frequency or samples"},
    },
)
async def get_adept_cycle(
    settings: SettingsDep,
    frequency: Annotated[float, Query(description="cycles per second (Hz), T = 1/f")] = (
        ADEPT_DEFAULTS["frequency"]
    ),
    samples: Annotated[int, Query(description="number of samples N >= 5, uniform in time")] = (
        ADEPT_DEFAULTS["samples"]
    ),
    length: Annotated[LengthUnit, Query(description="unit of xc, yc, zc")] = "m",
    angle: Annotated[AngleUnit, Query(description="unit of phi")] = "rad",
) -> Response:
    """25 mm up, 300 mm across with a 180 degree clockwise turn, 25 mm down and back. The
    answer is usable as is as a ``POST /v1/schedule`` body (its ``units`` included)."""
    content = await run_in_threadpool(
        run_adept,
        frequency,
        samples,
        Units(length=length, angle=angle),
        max_samples=settings.max_samples,
    )
    return Response(content, media_type="application/json")


@router.get(
    "/excitation",
    operation_id="get_excitation_trajectory",
    summary="The excitation motion to log for identification",
    response_model=ExcitationResponse,
    responses={
        413: {"model": ErrorBody, "description": "samples over the limit"},
        422: {"model": ErrorBody, "description": "invalid duration or period"},
    },
)
async def get_excitation_trajectory(
    settings: SettingsDep,
    duration: Annotated[
        float,
        Query(
            gt=0.0,
            allow_inf_nan=False,
            description="length of the motion (s), >= 1 s; the 0.5 Hz fundamental is "
            "rounded to a whole number of periods in it",
            # "Try it out" asks for a short motion (the default's 10 001 samples are a
            # 0.7 MB answer for the docs page to render)
            openapi_examples={"short": {"summary": "2 s", "value": 2.0}},
        ),
    ] = EXCITATION_DEFAULTS["duration"],
    period: Annotated[
        float,
        Query(
            gt=0.0,
            allow_inf_nan=False,
            description="sampling period (s): the period the drives log at",
            openapi_examples={"docs": {"summary": "10 ms", "value": 0.01}},
        ),
    ] = EXCITATION_DEFAULTS["period"],
) -> Response:
    """A motion of the default robot that excites every base parameter (a finite Fourier
    series in pose space, at rest at both ends, inside the workspace margins and 80 % of the
    motor limits; ``pmc_core.excitation_trajectory``, seed 0). Run it on the robot, log the
    motor angles and torques at ``period`` and post the log to
    ``POST /v1/robots/{name}/identify``. The answer is usable as is as a
    ``POST /v1/schedule`` body. Deterministic: answers are cached per worker."""
    content = await run_in_threadpool(
        run_excitation, duration, period, max_samples=settings.max_samples
    )
    return Response(content, media_type="application/json")
