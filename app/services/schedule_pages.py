"""``GET /v1/schedules/{id}/setpoints``: a stored schedule's fixed-period setpoints, a page at
a time, that fits a PLC's buffer: JSON, or the cam table with ``Accept: text/csv``.

Computed from the stored schedule, never re-solving it: :func:`pmc_core.resample` of the
restored result (its exact pose rates), encoded by :mod:`pmc_core.io.setpoints` as
``POST /v1/schedule`` does with the same ``output``. Each worker keeps the tables it has built
(:data:`TABLE_CACHE`): a page is then a slice. A page is immutable: the same query gives the
same bytes from any replica at any time (no request id in it), so its ``ETag`` is the hash of
the query and a repeated ``If-None-Match`` is a 304 without building it.

Every page says where the next starts: JSON ``offset``, ``count``, ``total`` and
``next_offset`` (null at the end); the CSV the same as ``# page.<key>: <value>`` lines, and
both a ``Link: <...>; rel="next"`` header. ``max_bytes`` puts as many whole ticks on a page as
fit in that many bytes of body; the rows (the arrays) of the pages concatenate exactly to the
whole table's.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any
from urllib.parse import urlencode

import numpy as np
import orjson

from pmc_core import ParameterError
from pmc_core.io.setpoints import DEFAULT_SETPOINT_FIELDS, cam_head, cam_rows, setpoints_json

from ..core.errors import ApiError
from ..store import ScheduleStore
from .common import meta_comment_lines

if TYPE_CHECKING:
    from pmc_core import ScheduleResult, Setpoints

__all__ = ["MIN_PAGE_BYTES", "TABLE_CACHE", "PageQuery", "setpoints_page_of"]

#: Smallest ``max_bytes`` a query may ask for.
MIN_PAGE_BYTES = 1024
#: Tables (one schedule at one tick spacing, fields, decimals) each worker keeps.
TABLE_CACHE = 32
#: ``Cache-Control`` of a page: it changes only by the schedule's deletion (then 404).
PAGE_CACHE_CONTROL = "public, max-age=86400"
_OPTIONS = orjson.OPT_SERIALIZE_NUMPY


@dataclass(frozen=True)
class PageQuery:
    """The query of a page as given (``None``: the stored ``output``'s, else the default)."""

    period: float | None = None
    samples: int | None = None
    fields: Sequence[str] | None = None
    decimals: int | None = None
    offset: int = 0
    limit: int | None = None
    max_bytes: int | None = None


@dataclass
class Table:
    """One schedule's setpoints at one tick spacing, its CSV rows and each tick's JSON size."""

    sp: Setpoints
    fields: tuple[str, ...]
    decimals: int | None
    units: dict[str, str]
    rows: list[bytes]
    json_cost: np.ndarray
    meta_lines: bytes
    lock: threading.Lock = field(default_factory=threading.Lock)


_tables: OrderedDict[tuple[Any, ...], Table] = OrderedDict()
_tables_lock = threading.Lock()


def _resolved(
    q: PageQuery, output: dict[str, Any] | None
) -> tuple[dict[str, Any], tuple[str, ...]]:
    """The tick spacing (``period`` or ``samples``), the fields and decimals of a page: the
    query's, else the stored output's, else the defaults; 422 when there is no spacing."""
    out = output or {}
    if q.period is not None and q.samples is not None:
        raise ApiError(422, "invalid_request", "period, samples: give one of them, not both",
                       {"field": "period", "in": "query"})  # fmt: skip
    if q.period is not None or q.samples is not None:
        spacing = {"period": q.period, "samples": q.samples}
    else:
        spacing = {"period": out.get("period"), "samples": out.get("samples")}
    if spacing["period"] is None and spacing["samples"] is None:
        raise ApiError(
            422, "invalid_request",
            "period: give the tick spacing (?period=0.004 s, or ?samples=M): the stored "
            "request has no output to take it from",
            {"field": "period", "in": "query", "type": "missing"},
        )  # fmt: skip
    fields = tuple(q.fields or out.get("fields") or DEFAULT_SETPOINT_FIELDS)
    decimals = q.decimals if q.decimals is not None else out.get("decimals")
    return {**spacing, "decimals": decimals}, fields


def _build(
    result: ScheduleResult,
    request: dict[str, Any],
    meta: dict[str, Any],
    spacing: dict[str, Any],
    fields: tuple[str, ...],
    max_samples: int,
) -> Table:
    from pmc_core import resample  # scipy.interpolate loads on first use

    duration = float(result.times[-1] - result.times[0])
    ticks = spacing["samples"] or duration / spacing["period"] + 1.0
    name = "samples" if spacing["samples"] else "period"
    if ticks > max_samples:
        raise ApiError(
            413, "too_many_samples",
            f"{name}: {ticks:.0f} ticks, more than this service's limit of {max_samples}",
            {"field": name, "in": "query", "samples": int(min(ticks, 2.0**62)),
             "max_samples": max_samples},
        )  # fmt: skip
    wrench = request.get("wrench")
    sp = resample(
        result, period=spacing["period"], samples=spacing["samples"],
        wrench=None if wrench is None else np.asarray(wrench, dtype=float),
    )  # fmt: skip
    units = request["units"]
    opts = {"fields": fields, "decimals": spacing["decimals"],
            "length_unit": units["length"], "angle_unit": units["angle"]}  # fmt: skip
    rows = [(r + "\n").encode() for r in cam_rows(sp, **opts)]
    whole = setpoints_json(sp, **opts)
    cost = np.array([len(orjson.dumps(t)) + 1 for t in whole["times"].tolist()])
    for f in fields:  # each tick's element of every array, with its comma
        cost += np.array([len(orjson.dumps(row)) + 1 for row in whole[f].tolist()])
    return Table(sp, fields, spacing["decimals"], units, rows, cost, meta_comment_lines(meta))


def _table(
    schedules: ScheduleStore, sid: str, q: PageQuery, max_samples: int
) -> tuple[Table, dict[str, Any], dict[str, Any]]:
    """The page table of ``q``'s spacing and fields (cached), that spacing, and the stored
    meta; one lookup of the schedule."""
    stored, result = schedules.load(sid)
    spacing, fields = _resolved(q, stored.request.get("output"))
    key = (sid, spacing["period"], spacing["samples"], fields, spacing["decimals"])
    with _tables_lock:
        table = _tables.get(key)
        if table is not None:
            _tables.move_to_end(key)
            return table, spacing, stored.meta
    try:
        table = _build(result, stored.request, stored.meta, spacing, fields, max_samples)
    except ParameterError as exc:  # the library names period, samples, fields, decimals
        raise ApiError(422, "invalid_parameter", exc.message,
                       {"field": exc.field, "in": "query"}) from None  # fmt: skip
    with _tables_lock:
        _tables[key] = table
        while len(_tables) > TABLE_CACHE:
            _tables.popitem(last=False)
    return table, spacing, stored.meta


def _page_lines(offset: int, count: int, total: int, nxt: int | None) -> bytes:
    items = (("offset", offset), ("count", count), ("total", total), ("next_offset", nxt))
    return b"".join(b"# page." + k.encode() + b": " + orjson.dumps(v) + b"\n" for k, v in items)


def _csv(table: Table, offset: int, count: int) -> bytes:
    total = len(table.sp)
    nxt = offset + count if offset + count < total else None
    head = cam_head(table.sp, fields=table.fields, offset=offset, count=count,
                    length_unit=table.units["length"], angle_unit=table.units["angle"])  # fmt: skip
    return b"".join(
        [table.meta_lines, _page_lines(offset, count, total, nxt),
         ("\n".join(head) + "\n").encode(), *table.rows[offset : offset + count]]
    )  # fmt: skip


def _json(table: Table, sid: str, meta: dict[str, Any], offset: int, count: int) -> bytes:
    total = len(table.sp)
    page = setpoints_json(table.sp, fields=table.fields, decimals=table.decimals, offset=offset,
                          limit=max(count, 1), length_unit=table.units["length"],
                          angle_unit=table.units["angle"])  # fmt: skip
    body: dict[str, Any] = {
        "id": sid, "offset": offset, "count": count, "total": total,
        "next_offset": offset + count if offset + count < total else None,
        "period": page["period"], "times": page["times"][:count],
    }  # fmt: skip
    body.update({f: page[f][:count] for f in table.fields})
    body["meta"] = meta
    return orjson.dumps(body, option=_OPTIONS)


def _fit(
    table: Table, build: Any, csv: bool, offset: int, limit: int | None, max_bytes: int | None
) -> tuple[int, bytes]:
    """The most whole ticks from ``offset`` (at most ``limit``) whose page fits ``max_bytes``
    (from the ticks' sizes, then checked on the page itself), and that page."""
    total = len(table.sp)
    count = max(0, total - offset) if limit is None else max(0, min(limit, total - offset))
    if max_bytes is None or count == 0:
        return count, build(offset, count)
    sizes = (
        np.fromiter((len(r) for r in table.rows[offset : offset + count]), dtype=np.int64)
        if csv
        else table.json_cost[offset : offset + count]
    )
    fixed = len(build(offset, 0)) + 8  # the page's frame, with room for its numbers' digits
    k = int(np.searchsorted(np.cumsum(sizes), max_bytes - fixed, side="right"))
    while k > 0:
        page = build(offset, k)
        if len(page) <= max_bytes:
            return k, page
        k -= 1
    one = len(build(offset, 1))
    raise ApiError(
        422, "invalid_request",
        f"max_bytes: {max_bytes} bytes cannot hold one tick of this table: a page of one "
        f"tick needs {one} bytes",
        {"field": "max_bytes", "in": "query", "needed": one},
    )  # fmt: skip


def setpoints_page_of(
    schedules: ScheduleStore,
    sid: str,
    q: PageQuery,
    *,
    csv: bool,
    max_samples: int,
    if_none_match: str | None = None,
) -> tuple[bytes | None, dict[str, str]]:
    """The page ``q`` of the stored schedule ``sid`` (JSON or CSV) and its headers; ``None``
    for the body when ``if_none_match`` names its ETag (304). 404 ``unknown_schedule``."""
    if q.max_bytes is not None and q.max_bytes < MIN_PAGE_BYTES:
        raise ApiError(422, "invalid_request",
                       f"max_bytes: must be >= {MIN_PAGE_BYTES}, got {q.max_bytes}",
                       {"field": "max_bytes", "in": "query"})  # fmt: skip
    table, spacing, meta = _table(schedules, sid, q, max_samples)  # 404 if gone anywhere
    params: dict[str, Any] = (
        {"samples": spacing["samples"]} if spacing["samples"] else {"period": spacing["period"]}
    )
    params["fields"] = ",".join(table.fields)
    if table.decimals is not None:
        params["decimals"] = table.decimals
    for name in ("limit", "max_bytes"):
        if getattr(q, name) is not None:
            params[name] = getattr(q, name)
    url = f"/v1/schedules/{sid}/setpoints?"
    key = orjson.dumps({**params, "offset": q.offset, "csv": csv, "id": sid})
    etag = f'"{hashlib.sha256(key).hexdigest()[:32]}"'
    headers = {"ETag": etag, "Cache-Control": PAGE_CACHE_CONTROL, "Vary": "Accept"}
    if if_none_match is not None and etag in [t.strip() for t in if_none_match.split(",")]:
        return None, headers
    with table.lock:
        if csv:
            build: Any = lambda o, k: _csv(table, o, k)  # noqa: E731
        else:
            build = lambda o, k: _json(table, sid, meta, o, k)  # noqa: E731
        count, body = _fit(table, build, csv, q.offset, q.limit, q.max_bytes)
    if q.offset + count < len(table.sp):
        headers["Link"] = f'<{url}{urlencode({**params, "offset": q.offset + count})}>; rel="next"'
    return body, headers
