"""The figures of a request: ``POST /v1/schedule/plot`` and ``POST /v1/compare/toppra/plot``.

Each one runs the JSON endpoint's own request path (:func:`.schedule.schedule_request`,
:func:`.compare.compare_request`), so the figure of a body is that of the very answer the
JSON endpoint gives for it, then draws it with :mod:`pmc_core.plots` as PNG or SVG. The
format is ``format=`` or else chosen from ``Accept`` (:func:`choose_format`). matplotlib is
the optional ``plots`` extra: without it these answer 501.
"""

from __future__ import annotations

from typing import Any

from pmc_core import plots

from ..core.errors import ApiError
from ..schemas.compare import CompareToppraRequest
from ..schemas.schedule import ScheduleRequest
from ..store import RobotStore
from .common import RequestRobot
from .compare import compare_request
from .schedule import schedule_request

__all__ = ["MEDIA", "choose_format", "render_compare", "render_schedule"]

#: Media type of each image format.
MEDIA = {"png": "image/png", "svg": "image/svg+xml"}


def choose_format(fmt: str | None, accept: str | None) -> str:
    """``format=`` if given, else the ``Accept`` media type of highest q among PNG and SVG
    (``image/*``, ``*/*`` and no header mean PNG); 406 when it names neither."""
    if fmt is not None:
        return fmt
    if not accept:
        return "png"
    best: tuple[float, int, str] | None = None
    for part in accept.split(","):
        media, *opts = (x.strip() for x in part.split(";"))
        q = 1.0
        for o in opts:
            if o.startswith("q="):
                try:
                    q = float(o[2:])
                except ValueError:
                    q = 0.0
        kind = {"image/png": "png", "image/svg+xml": "svg", "image/*": "png", "*/*": "png"}.get(
            media.lower()
        )
        if kind is None or q <= 0:
            continue
        # highest q wins; on a tie an explicit type beats a wildcard, then the first listed
        rank = (q, 0 if "*" in media else 1)
        if best is None or rank > best[:2]:
            best = (rank[0], rank[1], kind)
    if best is None:
        raise ApiError(
            406,
            "not_acceptable",
            f"Accept {accept[:80]!r}: this route answers image/png or image/svg+xml",
            {"field": "Accept", "available": list(MEDIA.values())},
        )
    return best[2]


def _plots() -> Any:
    """:mod:`pmc_core.plots`, once matplotlib (the optional ``plots`` extra) is known to be
    installed; else a 501."""
    try:
        import matplotlib  # noqa: F401  (only checks that it is installed)
    except ImportError as exc:
        raise ApiError(
            501, "plots_unavailable", f"figures need matplotlib (extra 'plots'): {exc}"
        ) from exc
    return plots


def render_schedule(
    req: ScheduleRequest,
    *,
    kind: str | None,
    fmt: str,
    width: int,
    height: int,
    max_samples: int,
    store: RobotStore,
) -> tuple[bytes, RequestRobot]:
    """Schedule as ``POST /v1/schedule`` does, then draw ``kind``; the image and the robot."""
    plots = _plots()
    for name in ("output", "axis_limits"):  # the figure would silently leave them out
        if getattr(req, name, None) is not None:
            raise ApiError(
                422, "invalid_option",
                f"{name}: not drawn; POST /v1/schedule answers setpoints and axis limits",
                {"field": name},
            )  # fmt: skip
    result, robot = schedule_request(req, max_samples=max_samples, store=store)
    kind = kind or ("torque" if result.torque_original is not None else "acceleration")
    if kind == "torque" and result.torque_original is None:
        raise ApiError(
            422, "invalid_option", "kind: 'torque' needs basis 'torque'", {"field": "kind"}
        )
    draw = {
        "torque": plots.torque_figure,
        "acceleration": plots.acceleration_figure,
        "ct": plots.ct_figure,
    }[kind]
    data: bytes = draw(result, fmt=fmt, width=width, height=height)
    return data, robot


def render_compare(
    req: CompareToppraRequest,
    *,
    fmt: str,
    width: int,
    height: int,
    max_samples: int,
    store: RobotStore,
    started: float | None = None,
) -> tuple[bytes, RequestRobot]:
    """Compare as ``POST /v1/compare/toppra`` does (the budget from ``started``), then draw
    torque per method; the image and the robot."""
    plots = _plots()
    r, robot = compare_request(req, max_samples=max_samples, store=store, started=started)
    data: bytes = plots.toppra_figure(r, fmt=fmt, width=width, height=height)
    return data, robot
