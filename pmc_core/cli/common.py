"""What every command shares: exit codes, the one-line error, progress bars, units, the robot
from ``--robot``/``--payload``, JSON output and figures.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, TextIO

from .. import plots
from ..io.json import plain
from ..params import PMCParameters

__all__ = [
    "EXIT_OK",
    "EXIT_FAILED",
    "EXIT_USAGE",
    "CliError",
    "Progress",
    "units_of",
    "robot_of",
    "write_json",
    "say",
    "figure_format",
    "plots_module",
    "draw",
]


EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class CliError(Exception):
    """A one-line error for the user; ``code`` is the exit status."""

    def __init__(self, message: str, code: int = EXIT_USAGE):
        super().__init__(message)
        self.code = code


class Progress:
    """A progress bar on ``stream`` (stderr): redrawn in place on a terminal, one line per
    step otherwise (logs stay readable), nothing when ``enabled`` is false."""

    def __init__(
        self, total: int, label: str, *, enabled: bool = True, stream: TextIO | None = None
    ):
        self.total = max(int(total), 1)
        self.label = label
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.done = 0
        self.t0 = time.perf_counter()
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def step(self, what: str = "") -> None:
        self.done += 1
        if not self.enabled:
            return
        width = 24
        filled = int(round(width * self.done / self.total))
        bar = "#" * filled + "." * (width - filled)
        line = (
            f"{self.label} [{bar}] {self.done}/{self.total} "
            f"{time.perf_counter() - self.t0:5.1f} s {what}"
        )
        if self.tty:
            self.stream.write("\r" + line[:120].ljust(120))
            if self.done >= self.total:
                self.stream.write("\n")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def iterate(self, items: Sequence[Any], name: Callable[[Any], str] = str) -> Iterator[Any]:
        for item in items:
            yield item
            self.step(name(item))


def units_of(args: argparse.Namespace) -> dict[str, Any]:
    return {"length": args.length_unit, "angle": args.angle_unit}


def robot_of(args: argparse.Namespace) -> PMCParameters | None:
    over: dict[str, float] = {}
    for item in getattr(args, "robot", None) or []:
        name, _, value = item.partition("=")
        try:
            over[name.strip()] = float(value)
        except ValueError:
            raise CliError(f"--robot {item!r}: expected NAME=VALUE (SI units)") from None
    if getattr(args, "payload", None) is not None:
        over["payload"] = args.payload
    return PMCParameters.from_dict(over) if over else None


def write_json(data: Any, out: str | None) -> None:
    text = json.dumps(plain(data), indent=1 if out not in (None, "-") else None)
    if out in (None, "-"):
        sys.stdout.write(text + "\n")
    else:
        Path(out).write_text(text + "\n", encoding="utf-8")


def say(args: argparse.Namespace, text: str) -> None:
    if not args.quiet:
        print(text, file=sys.stderr)


def figure_format(path: str, fmt: str | None) -> str:
    if fmt:
        return fmt
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in ("png", "svg"):
        raise CliError(f"{path}: the figure name must end in .png or .svg (or give --format)")
    return suffix


def plots_module() -> Any:
    """:mod:`pmc_core.plots`, once matplotlib (the ``plots`` extra, imported by the figures
    themselves) is known to be there."""
    try:
        import matplotlib  # noqa: F401  (only checks that it is installed)
    except ImportError:
        raise CliError(
            "figures need matplotlib: pip install 'pmc-trajectory[plots]'", EXIT_FAILED
        ) from None
    return plots


def draw(args: argparse.Namespace, figure: str, *data: Any, note: str = "") -> None:
    """Write ``plots.<figure>(*data)`` to ``args.plot`` at ``--width``/``--height``/``--format``."""
    plots = plots_module()
    fmt = figure_format(args.plot, args.format)
    getattr(plots, figure)(*data, fmt=fmt, width=args.width, height=args.height, path=args.plot)
    say(args, f"wrote {args.plot}{note}")
