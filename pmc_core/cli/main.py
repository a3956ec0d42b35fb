"""``pmc``: the library from the shell, for engineers and scripts.

::

    pmc adept --frequency 2 -o cycle.csv              the reference Adept cycle as CSV (or .json)
    pmc schedule cycle.csv --points auto -o result.json --plot fig.png
    pmc schedule --pick-place 150,362,-450,0 362,150,-450,-180 --lift 25 --length-unit mm
        --angle-unit deg --cycle-time 0.5 --period 0.004 --csv cam.csv   a gate from its points
    pmc schedule --waypoints points.csv --blend 0.01 --cycle-time 0.8   a polyline (x,y,z,phi)
    pmc compare cycle.csv                             C_t vs TOPP-RA vs the peak-torque bound
    pmc simulate --controller lqr --frequency 4       closed loop on the 11-body plant
    pmc sweep                                         PID / LQR / LQR+VS at 1-4 Hz (Fig. 8)
    pmc figures out/                                  every figure of the paper's sections 2-5
    pmc schedules post body.json --url URL            store a schedule on a service: its id
    pmc schedules pages ID --period 0.004 --max-bytes 20000 --csv cam.csv   page by page

Trajectories are CSV with the header ``t,x,y,z,phi`` (units by ``--length-unit m|mm`` and
``--angle-unit rad|deg``; time in s) or JSON as the service takes it
(``{"trajectory": {"times": [...], "poses": [[x, y, z, phi], ...]}, "units": {...}}``).
Results are JSON in SI units and radians, with the field names of ``POST /v1/schedule``.

Exit codes: 0 done; 1 a run failed (a simulation diverged, an optional dependency is missing,
a figure could not be drawn); 2 bad input or usage. An error is one line on stderr
(``pmc: error: cycle.csv line 7: ...``), never a traceback (``--debug`` shows it).
Progress bars go to stderr; ``--quiet`` silences them and every message but errors.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ..errors import PmcError
from ..io.csv import CsvError
from .common import EXIT_FAILED, EXIT_USAGE, CliError
from .parser import build_parser

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``pmc`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except KeyboardInterrupt:
        return 130
    except Exception as exc:
        if args.debug:
            raise
        msg, code = _describe(exc, args)
    print(f"pmc: error: {' '.join(msg.split())}", file=sys.stderr)
    return code


def _describe(exc: Exception, args: argparse.Namespace) -> tuple[str, int]:
    """One line and an exit status for an error."""
    if isinstance(exc, CliError):
        return str(exc), exc.code
    if isinstance(exc, CsvError):  # names its file and line already
        return str(exc), EXIT_USAGE
    if isinstance(exc, PmcError):
        src = getattr(args, "input", None)
        return (f"{src}: {exc}" if src else str(exc)), EXIT_USAGE
    if isinstance(exc, OSError):
        where = f"{exc.filename}: " if exc.filename else ""
        return f"{where}{exc.strerror or exc}", EXIT_USAGE
    return f"internal error: {type(exc).__name__}: {exc} (--debug shows the traceback)", EXIT_FAILED
