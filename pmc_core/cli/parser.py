"""The argument parser of ``pmc``: one function per subcommand's options."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..defaults import DEFAULT_GRIDPOINTS, DEFAULT_LAW, MOTION_LAWS
from .commands import (
    CONTROLLERS,
    cmd_adept,
    cmd_compare,
    cmd_figures,
    cmd_identify,
    cmd_schedule,
    cmd_simulate,
    cmd_sweep,
)
from .remote import add_schedules

__all__ = ["COMMANDS", "add_figure", "add_motion", "add_robot", "add_units", "build_parser"]


def add_units(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--length-unit",
        choices=("m", "mm"),
        default="m",
        help="unit of x, y, z in CSV/JSON trajectories (default m)",
    )
    p.add_argument(
        "--angle-unit",
        choices=("rad", "deg"),
        default="rad",
        help="unit of phi in CSV/JSON trajectories (default rad)",
    )


def add_figure(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--plot", metavar="FIG", help=f"draw {what} (.png or .svg)")
    p.add_argument("--format", choices=("png", "svg"), help="figure format (default: by suffix)")
    p.add_argument("--width", type=int, default=1200, help="figure width (px, default 1200)")
    p.add_argument("--height", type=int, default=800, help="figure height (px, default 800)")


def add_robot(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--robot",
        action="append",
        metavar="NAME=VALUE",
        help="override a robot parameter (names of docs/model.md section 4, SI), repeatable",
    )
    p.add_argument("--payload", type=float, help="payload at C (kg)")


def add_motion(p: argparse.ArgumentParser) -> None:
    """A motion from points instead of a trajectory file (docs/model.md section 8)."""
    g = p.add_argument_group(
        "a motion from points, instead of a trajectory file (lengths in --length-unit, "
        "angles in --angle-unit; T is --cycle-time)"
    )
    src = g.add_mutually_exclusive_group()
    src.add_argument(
        "--pick-place",
        nargs=2,
        metavar=("START", "END"),
        help="poses x,y,z,phi: straight up --lift from START, across, straight down to END",
    )
    src.add_argument(
        "--waypoints", metavar="FILE", help="CSV of points, header x,y,z,phi ('#' comments)"
    )
    g.add_argument("--lift", type=float, help="--pick-place: height of the straight lift")
    g.add_argument(
        "--end-lift", type=float, help="--pick-place: height of the descent (default: level)"
    )
    g.add_argument(
        "--blend",
        help="corner rounding, from the corner along each leg: one number, or for --waypoints "
        "one per interior point (a,b,...); default the largest that fits",
    )
    g.add_argument(
        "--round-trip", action="store_true", help="--pick-place: out to END and back (T/2 each)"
    )
    g.add_argument(
        "--law", choices=MOTION_LAWS, help=f"timing law along the path (default {DEFAULT_LAW})"
    )
    g.add_argument(
        "--motion-samples",
        type=int,
        help="samples of the motion, uniform in time (default 1001; --samples is the cam table's)",
    )


Adder = Callable[..., argparse.ArgumentParser]


def _adept(command: Adder) -> None:
    p = command("adept", help="write the reference Adept cycle (CSV, or JSON by suffix)")
    p.add_argument("--frequency", type=float, default=1.0, help="cycles per second (Hz)")
    p.add_argument("--samples", type=int, default=1001, help="samples, both ends included")
    p.add_argument("-o", "--output", help="file (.csv or .json); default: CSV on stdout")
    add_units(p)
    p.set_defaults(func=cmd_adept)


def _schedule(command: Adder) -> None:
    p = command("schedule", help="velocity scheduling with C_t (eq. 1-2)")
    p.add_argument(
        "input",
        nargs="?",
        help="trajectory: .csv (t,x,y,z,phi), .json, or - (CSV on stdin); or a motion from "
        "points (--pick-place, --waypoints)",
    )
    p.add_argument(
        "--points", help="'auto' (default), 'optimal', 'table1', 't,A,B;t,A,B' or a .json file"
    )
    p.add_argument("--basis", choices=("torque", "acceleration"), help="default torque")
    p.add_argument("--cycle-time", type=float, help="T (s); default: the trajectory's duration")
    p.add_argument("--gain", type=float, help="gain of the automatic rule (default: the library's)")
    p.add_argument("-o", "--output", help="result JSON (- for stdout): POST /v1/schedule's answer")
    p.add_argument(
        "--motors",
        action="store_true",
        help="the input CSV is a motor-axis log, header t,psi1,psi2,psi3,psi4 (--angle-unit)",
    )
    p.add_argument("--csv", help="write the cam table (fixed-period setpoints) to this CSV file")
    tick = p.add_mutually_exclusive_group()
    tick.add_argument("--period", type=float, help="cam-table tick period (s); must divide T")
    tick.add_argument("--samples", type=int, help="cam-table ticks M >= 2 (period T/(M-1))")
    p.add_argument(
        "--fields",
        default="psi,psi_dot,torque",
        help="cam-table columns: comma list of poses, psi, psi_dot, psi_ddot, torque",
    )
    p.add_argument("--decimals", type=int, help="round the cam table to this many decimals")
    p.add_argument(
        "--plot-kind",
        choices=("torque", "acceleration", "ct"),
        help="figure of --plot (default torque, or acceleration without torques)",
    )
    add_units(p)
    add_robot(p)
    add_figure(p, "the torques (or --plot-kind) before and after")
    add_motion(p)
    p.set_defaults(func=cmd_schedule)


def _compare(command: Adder) -> None:
    p = command("compare", help="C_t against TOPP-RA and the peak-torque bound")
    p.add_argument("input", help="trajectory: .csv, .json or -")
    p.add_argument("--points", help="critical points for 'ct_given' (see schedule)")
    p.add_argument("--gridpoints", type=int, default=DEFAULT_GRIDPOINTS, help="TOPP-RA gridpoints")
    p.add_argument("--torque-limit", type=float, help="motor torque limit (N·m)")
    p.add_argument("-o", "--output", help="result JSON (- for stdout): the HTTP answer's")
    add_units(p)
    add_robot(p)
    add_figure(p, "torque against normalised time per method")
    p.set_defaults(func=cmd_compare)


def _simulate(command: Adder) -> None:
    p = command("simulate", help="closed loop on the Adept cycle (PID, LQR, LQR+VS)")
    p.add_argument("--controller", choices=tuple(CONTROLLERS), default="lqr")
    p.add_argument("--frequency", type=float, default=1.0, help="cycle frequency (Hz)")
    p.add_argument("--vs", action="store_true", help="with velocity scheduling")
    p.add_argument("--samples", type=int, default=1001)
    p.add_argument("-o", "--output", help="result JSON (- for stdout): the HTTP answer's")
    add_figure(p, "the tracking error")
    p.set_defaults(func=cmd_simulate)


def _sweep(command: Adder) -> None:
    p = command("sweep", help="PID / LQR / LQR+VS over frequencies (paper Fig. 8)")
    p.add_argument("--frequencies", type=float, nargs="+", default=[1.0, 2.0, 3.0, 4.0])
    p.add_argument("-o", "--output", help="rows as JSON (- for stdout)")
    add_figure(p, "the max torque per scheme and frequency")
    p.set_defaults(func=cmd_sweep)


def _figures(command: Adder) -> None:
    p = command("figures", help="every figure of the paper's sections 2-5")
    p.add_argument("directory")
    p.add_argument("--format", choices=("png", "svg"), default="png")
    p.add_argument("--width", type=int, default=1200)
    p.add_argument("--height", type=int, default=800)
    p.add_argument("--samples", type=int, default=1001, help="samples of the Adept cycle")
    p.add_argument(
        "--frequencies",
        type=float,
        nargs="+",
        default=[1.0, 2.0, 3.0, 4.0],
        help="cycle frequencies of the controller sweep (Hz)",
    )
    p.set_defaults(func=cmd_figures)


def _identify(command: Adder) -> None:
    p = command("identify", help="identify the robot's base parameters from a motor log")
    p.add_argument("input", help="log CSV: t,psi1,psi2,psi3,psi4,tau1,tau2,tau3,tau4")
    p.add_argument(
        "--robot",
        action="append",
        metavar="NAME=VALUE | PROFILE",
        help="the prior: override a robot parameter (repeatable); a bare name (no '=') is "
        "the profile's name, as --name",
    )
    p.add_argument("--payload", type=float, help="payload at C while logging (kg)")
    p.add_argument("--name", help="profile name for the PUT /v1/robots/{name} body")
    p.add_argument("--cutoff", type=float, help="low-pass cutoff (Hz; default the library's)")
    p.add_argument(
        "--angle-unit", choices=("rad", "deg"), default="rad", help="unit of psi (default rad)"
    )
    p.add_argument("-o", "--output", help="report JSON (- or default: stdout)")
    p.set_defaults(func=cmd_identify)


#: The subcommands, in the order ``pmc --help`` lists them.
COMMANDS = (_adept, _schedule, _compare, _simulate, _sweep, _figures, _identify, add_schedules)


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``pmc``: global ``-q``/``--debug`` (also after the command) and one
    subparser per entry of :data:`COMMANDS`."""
    ap = argparse.ArgumentParser(
        prog="pmc",
        description="Velocity scheduling, dynamics and control of the PMC.",
        epilog="Trajectories: CSV with header t,x,y,z,phi, or JSON. Exit 2 on bad input.",
    )
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress bars or messages")
    ap.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    # -q / --debug also after the command (``pmc figures out -q``)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "-q",
        "--quiet",
        action="store_true",
        default=argparse.SUPPRESS,
        help="no progress bars or messages",
    )
    common.add_argument(
        "--debug", action="store_true", default=argparse.SUPPRESS, help="show tracebacks"
    )

    def command(name: str, **kw: Any) -> argparse.ArgumentParser:
        return sub.add_parser(name, parents=[common], **kw)

    for add in COMMANDS:
        add(command)
    return ap
