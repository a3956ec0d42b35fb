"""``/v1/robots``: the built-in ``default`` and the stored, revisioned robot profiles.

``POST /v1/robots/{name}/identify`` identifies a robot from a motor log (JSON or text/csv),
with the profile as the prior, and may store the result as its next revision.

A profile is a named robot (``PUT /v1/robots/cell-7``); each PUT stores a new immutable
revision 1, 2, ...; a body's ``robot`` names it (``"cell-7"``, ``"cell-7@3"``). Each answer
of one revision carries ``ETag: "<name>@<revision>"``; ``If-Match`` with another one is 412.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Header, Path
from fastapi.responses import Response
from starlette.concurrency import run_in_threadpool

from ..core.deps import SettingsDep
from ..core.log_csv import LOG_CSV_OPENAPI, LogCsvOrJSONRoute
from ..core.routing import FastJSONRoute
from ..schemas.common import ErrorBody
from ..schemas.identify import IDENTIFY_EXAMPLES, IdentifyRequest, IdentifyResponse
from ..schemas.robots import (
    EXAMPLE_PROFILE,
    RobotList,
    RobotParameters,
    RobotProfile,
    RobotProfileBody,
)
from ..services.common import RequestRobot, build_meta, default_robot, encode, release_task
from ..services.identify import run_identify
from ..services.robots import (
    default_answer,
    delete_robot,
    get_revision,
    get_robot,
    list_robots,
    profile_answer,
    put_robot,
)
from ..store import DEFAULT_ROBOT, NAME_PATTERN, StoreDep
from ..store import RobotProfile as StoredProfile

__all__ = ["router"]

router = APIRouter(prefix="/robots", tags=["robots"], route_class=FastJSONRoute)

NamePath = Annotated[
    str,
    Path(
        description="profile name: 1-64 characters of A-Z a-z 0-9 . _ - , not only dots "
        "('default' is the "
        "built-in, read-only profile)",
        min_length=1,
        max_length=64,
        pattern=NAME_PATTERN,
        openapi_examples={"default": {"summary": "the built-in profile", "value": "default"}},
    ),
]
WritableNamePath = Annotated[
    str,
    Path(
        description="profile name: 1-64 characters of A-Z a-z 0-9 . _ - , not only dots "
        "('default' is the built-in profile: 409 read_only_robot)",
        min_length=1,
        max_length=64,
        pattern=NAME_PATTERN,
        openapi_examples={"cell": {"summary": "a cell's robot", "value": "cell-7"}},
    ),
]
RevisionPath = Annotated[
    int,
    Path(
        ge=1,
        le=2**31 - 1,
        description="revision number (1, 2, ...)",
        openapi_examples={"first": {"summary": "the first revision", "value": 1}},
    ),
]
IfMatch = Annotated[
    str | None,
    Header(
        description='only while the latest revision has this ETag ("<name>@<revision>"), '
        "else 412 and nothing changes",
    ),
]

_E422 = {"model": ErrorBody, "description": "invalid name, parameter or body"}
_E503 = {"model": ErrorBody, "description": "the robot profile database is unavailable"}
_E404 = {"model": ErrorBody, "description": "no such robot profile (unknown_robot)"}
_E409 = {"model": ErrorBody, "description": "'default' is built in and read-only"}
_E412 = {"model": ErrorBody, "description": "If-Match is not the latest revision's ETag"}
_ETAG = {"ETag": {"description": 'the revision: "<name>@<revision>"', "schema": {"type": "string"}}}


def _json(
    content: dict[str, Any],
    robot: RequestRobot | None,
    status: int = 200,
    headers: dict[str, str] | None = None,
) -> Response:
    content = {**content, "meta": build_meta(robot)}
    return Response(
        encode(content), status_code=status, media_type="application/json", headers=headers
    )


def _profile(
    p: StoredProfile, status: int = 200, headers: dict[str, str] | None = None
) -> Response:
    robot = RequestRobot(p.parameters, p.name, p.revision, p.sha256)
    return _json(profile_answer(p), robot, status, {"ETag": p.etag, **(headers or {})})


#: The body of both PUTs, with the example "Try it out" starts from.
ProfileBody = Annotated[
    RobotProfileBody,
    Body(openapi_examples={"cell": {"summary": "a cell's robot", "value": EXAMPLE_PROFILE}}),
]


@router.get(
    "",
    operation_id="list_robots",
    summary="Stored robot profiles, the latest revision of each",
    response_model=RobotList,
    responses={503: _E503},
)
async def list_robots_route(store: StoreDep) -> Response:
    """Every stored name with its latest revision (``default`` is built in, not listed)."""
    return _json(await run_in_threadpool(list_robots, store), None)


@router.get(
    "/{name}",
    operation_id="get_robot",
    summary="A robot profile: the latest revision of a stored one, or the built-in default",
    response_model=RobotProfile | RobotParameters,
    responses={
        200: {
            "headers": _ETAG,
            "description": "the latest revision (RobotProfile); for 'default' the library's "
            "parameters with units and descriptions (RobotParameters, no ETag)",
        },
        404: _E404,
        422: _E422,
        503: _E503,
    },
)
async def get_robot_route(name: NamePath, store: StoreDep) -> Response:
    """The full parameter set of the name's latest revision, its sha256 and ``ETag``.
    ``default`` is the built-in profile: the default parameter set of docs/model.md section
    4 (SI units) with units and descriptions; any of them can be overridden in a body's
    ``robot`` or stored under another name (``PUT /v1/robots/{name}``)."""
    if name == DEFAULT_ROBOT:
        return _json(default_answer(), default_robot())
    return _profile(await run_in_threadpool(get_robot, store, name))


@router.put(
    "/{name}",
    operation_id="put_robot",
    summary="Store a robot profile as its next revision",
    status_code=201,
    response_model=RobotProfile,
    responses={
        201: {
            "headers": {
                **_ETAG,
                "Location": {"description": "the new revision", "schema": {"type": "string"}},
            },
            "description": "the new revision",
        },
        409: _E409,
        412: _E412,
        422: _E422,
        503: _E503,
    },
)
async def put_robot_route(
    name: WritableNamePath, body: ProfileBody, store: StoreDep, if_match: IfMatch = None
) -> Response:
    """Store ``parameters`` (overrides of the defaults, validated as a body's ``robot``) as
    a new immutable revision (1, 2, ...) of ``name`` and answer it, with the full set, its
    sha256, ``ETag`` and ``Location``. With ``If-Match``, only while the latest revision has
    that ETag (optimistic concurrency: 412 and nothing stored otherwise). A deleted name
    comes back with the next revision number. ``default`` is built in: 409
    ``read_only_robot``."""
    p = await run_in_threadpool(put_robot, store, name, body, if_match=if_match)
    return _profile(p, 201, {"Location": f"/v1/robots/{p.name}/revisions/{p.revision}"})


@router.delete(
    "/{name}",
    operation_id="delete_robot",
    summary="Delete a robot profile (its revisions stay readable)",
    status_code=204,
    response_class=Response,
    responses={404: _E404, 409: _E409, 412: _E412, 422: _E422, 503: _E503},
)
async def delete_robot_route(
    name: WritableNamePath, store: StoreDep, if_match: IfMatch = None
) -> Response:
    """The name answers 404 ``unknown_robot`` from now on, and bodies can no longer name it;
    its revisions stay readable under ``/revisions/{n}`` (and as ``name@n``) for
    traceability. ``default`` is built in: 409 ``read_only_robot``."""
    await run_in_threadpool(delete_robot, store, name, if_match=if_match)
    return Response(status_code=204)


@router.get(
    "/{name}/revisions/{revision}",
    operation_id="get_robot_revision",
    summary="One revision of a robot profile",
    response_model=RobotProfile,
    responses={
        200: {"headers": _ETAG, "description": "the revision"},
        404: {"model": ErrorBody, "description": "unknown_robot or unknown_revision"},
        422: _E422,
        503: _E503,
    },
)
async def get_robot_revision_route(
    name: NamePath, revision: RevisionPath, store: StoreDep
) -> Response:
    """A revision never changes; deleted names keep theirs. ``default`` has none (404)."""
    p = await run_in_threadpool(get_revision, store, name, revision)
    return _profile(p, headers={"Cache-Control": "public, max-age=31536000, immutable"})


async def identify_robot_route(
    name: NamePath,
    body: Annotated[IdentifyRequest, Body(openapi_examples=IDENTIFY_EXAMPLES)],
    settings: SettingsDep,
    store: StoreDep,
    if_match: IfMatch = None,
) -> Response:
    """The base parameters of the 11-body model (docs/model.md section 3.5) from a motion
    logged at a fixed period (motor angles and measured motor torques; record
    ``GET /v1/trajectories/excitation`` on the robot), by ``pmc_core.identify`` with the
    profile's latest revision as the prior (``default`` allowed): its geometry is taken as
    known and its values keep what the log cannot tell apart. ``meta.robot`` names the prior.

    With ``store: true`` the identified full parameter set becomes the profile's next
    revision (201, ``ETag``, ``Location``, ``stored``); ``If-Match`` as for
    ``PUT /v1/robots/{name}`` (412 and nothing stored when stale).

    The body may also be ``text/csv`` (header ``t,psi1,psi2,psi3,psi4,tau1,tau2,tau3,tau4``),
    with ``angle_unit``, ``cutoff_hz`` and ``store`` in the query; its errors name the line.
    """
    content, saved = await run_in_threadpool(
        run_identify,
        body,
        name,
        store=store,
        max_samples=settings.max_samples,
        if_match=if_match,
    )
    background = release_task(len(body.log.times))
    if saved is None:
        return Response(content, media_type="application/json", background=background)
    headers = {"ETag": saved.etag, "Location": f"/v1/robots/{name}/revisions/{saved.revision}"}
    return Response(
        content,
        status_code=201,
        media_type="application/json",
        headers=headers,
        background=background,
    )


router.add_api_route(
    "/{name}/identify",
    identify_robot_route,
    methods=["POST"],
    operation_id="identify_robot",
    summary="Identify a robot's parameters from a motor log",
    response_model=IdentifyResponse,
    responses={
        200: {"description": "the identification (store: false)"},
        201: {
            "description": "the identification, stored as the profile's next revision",
            "headers": {
                **_ETAG,
                "Location": {"description": "the new revision", "schema": {"type": "string"}},
            },
        },
        404: _E404,
        409: {"model": ErrorBody, "description": "store: true on the read-only 'default'"},
        412: {
            "model": ErrorBody,
            "description": "store: true and If-Match is not the latest revision's ETag, or "
            "(without If-Match) the profile got a new revision while the log was identified",
        },
        413: {"model": ErrorBody, "description": "body or sample count over the limit"},
        422: {"model": ErrorBody, "description": "invalid log (field and sample) or option"},
        503: _E503,
    },
    openapi_extra=LOG_CSV_OPENAPI,
    route_class_override=LogCsvOrJSONRoute,  # a JSON body or a text/csv motor log
)
