"""``pmc schedules``: the stored schedules of a running service, over HTTP (the standard
library's ``urllib``: no dependency of its own).

::

    pmc schedules post body.json --url http://cell-7:8000 --label "tray B7"
    pmc schedules pages ID --period 0.004 --max-bytes 20000 --csv cam.csv

``post`` stores the body of ``POST /v1/schedule`` (``POST /v1/schedules``) and prints the id;
``pages`` fetches every page of the cam table as a PLC with a small buffer would (each at most
``--max-bytes``, following ``# page.next_offset``) and writes the whole table: the first page's
``#`` lines (but the page's own, and naming all the ticks), the header, every page's rows: the
table ``POST /v1/schedule`` answers for the same body and output, but its per-request lines.
The URL is ``--url``, else ``PMC_URL``, else ``http://127.0.0.1:8000``; an API key
``--api-key``, else ``PMC_API_KEY``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any
from urllib.parse import quote, urlencode

from .common import EXIT_FAILED, EXIT_OK, EXIT_USAGE, CliError, say

__all__ = ["DEFAULT_URL", "add_schedules", "cmd_schedules_pages", "cmd_schedules_post"]

#: The service when neither ``--url`` nor ``PMC_URL`` names one.
DEFAULT_URL = "http://127.0.0.1:8000"
#: Seconds one HTTP request may take.
TIMEOUT_S = 120.0


def _request(
    args: argparse.Namespace, method: str, path: str, body: bytes | None = None, **headers: str
) -> tuple[int, dict[str, str], bytes]:
    base = (args.url or os.environ.get("PMC_URL") or DEFAULT_URL).rstrip("/")
    key = args.api_key or os.environ.get("PMC_API_KEY")
    hdrs = {"Content-Type": "application/json", **headers}
    if key:
        hdrs["X-API-Key"] = key
    req = urllib.request.Request(base + path, data=body, method=method, headers=hdrs)
    try:
        with urllib.request.urlopen(req, timeout=TIMEOUT_S) as r:
            return int(r.status), dict(r.headers.items()), bytes(r.read())
    except urllib.error.HTTPError as exc:  # the service's error body says why
        data = exc.read()
        try:
            err = json.loads(data)
            msg = f"{exc.code} {err['code']}: {err['message']}"
        except (ValueError, KeyError, TypeError):
            msg = f"{exc.code} {exc.reason}"
        code = EXIT_USAGE if exc.code < 500 else EXIT_FAILED
        raise CliError(f"{base}{path}: {msg}", code) from None
    except (urllib.error.URLError, OSError) as exc:
        raise CliError(f"{base}: no service answers ({exc})", EXIT_FAILED) from None


def cmd_schedules_post(args: argparse.Namespace) -> int:
    """Store the body (a file, or - for stdin) and print the id."""
    raw = sys.stdin.buffer.read() if args.body == "-" else Path(args.body).read_bytes()
    try:
        doc = json.loads(raw)
    except ValueError as exc:
        raise CliError(f"{args.body}: not JSON ({exc})") from None
    if args.label is not None:
        doc["label"] = args.label
    status, _, data = _request(args, "POST", "/v1/schedules", json.dumps(doc).encode())
    answer = json.loads(data)
    if args.output:
        Path(args.output).write_text(json.dumps(answer, indent=2) + "\n", encoding="utf-8")
    print(answer["id"])
    say(args, f"{'stored' if status == 201 else 'stored before'}: {answer['links']['setpoints']}")
    return EXIT_OK


def _next_offset(text: str) -> int | None:
    for line in text.splitlines():
        if line.startswith("# page.next_offset:"):
            value = line.split(":", 1)[1].strip()
            return None if value == "null" else int(value)
    raise CliError("the service's page has no '# page.next_offset' line", EXIT_FAILED)


def cmd_schedules_pages(args: argparse.Namespace) -> int:
    """Every page of the stored schedule's cam table, written as one table."""
    query: dict[str, Any] = {}
    for name in ("period", "samples", "fields", "decimals", "max_bytes"):
        value = getattr(args, name)
        if value is not None:
            query[name] = value
    path = f"/v1/schedules/{quote(args.id, safe='')}/setpoints"
    head: list[str] = []
    rows: list[str] = []
    offset: int | None = 0
    pages = 0
    while offset is not None:
        _, _, data = _request(
            args, "GET", f"{path}?{urlencode({**query, 'offset': offset})}", Accept="text/csv"
        )
        text = data.decode("utf-8")
        lines = text.splitlines()
        body = [x for x in lines if not x.startswith("#")]
        if not head:  # the first page's lines above its rows, but the page's own
            head = [x for x in lines if x.startswith("#") and not x.startswith("# page.")]
            head.append(body[0])
        rows += body[1:]
        offset = _next_offset(text)
        pages += 1
    # the table's first line names the ticks it holds: all of them now
    head = [
        x.rsplit("ticks ", 1)[0] + f"ticks 0..{len(rows) - 1}"
        if x.startswith("# pmc cam table:") else x
        for x in head
    ]  # fmt: skip
    Path(args.csv).write_text("\n".join([*head, *rows]) + "\n", encoding="utf-8")
    say(args, f"{len(rows)} ticks in {pages} pages -> {args.csv}")
    return EXIT_OK


def add_schedules(command: Any) -> None:
    """The ``schedules`` subcommand and its actions."""
    p = command("schedules", help="stored schedules of a running service (over HTTP)")
    acts = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    helps = {"post": "store a schedule body, print its id",
             "pages": "fetch a stored cam table page by page"}  # fmt: skip
    for sub in ("post", "pages"):
        a = acts.add_parser(sub, help=helps[sub])
        a.add_argument("--url", help=f"the service (default PMC_URL, else {DEFAULT_URL})")
        a.add_argument("--api-key", help="X-API-Key (default PMC_API_KEY)")
        a.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS)
        a.add_argument("--debug", action="store_true", default=argparse.SUPPRESS)
        if sub == "post":
            a.add_argument("body", help="the body of POST /v1/schedule: a .json file or -")
            a.add_argument("--label", help="a name for people (1-64 characters)")
            a.add_argument("-o", "--output", help="write the service's answer (JSON) here")
            a.set_defaults(func=cmd_schedules_post)
        else:
            a.add_argument("id", help="the stored schedule's id")
            tick = a.add_mutually_exclusive_group()
            tick.add_argument("--period", type=float, help="tick period (s); default: stored")
            tick.add_argument("--samples", type=int, help="ticks instead of a period")
            a.add_argument("--fields", help="comma list of poses, psi, psi_dot, psi_ddot, torque")
            a.add_argument("--decimals", type=int, help="round every number")
            a.add_argument("--max-bytes", type=int, help="most bytes a page (>= 1024)")
            a.add_argument("--csv", required=True, help="write the whole cam table here")
            a.set_defaults(func=cmd_schedules_pages)
