"""The commands of ``pmc``: one function per subcommand, from parsed arguments to an exit code."""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..identification.estimate import identify
from ..io import json as io_json
from ..io.csv import read_log_csv, read_motor_csv, to_csv
from ..io.json import plain
from ..io.setpoints import write_cam_csv
from ..scheduling.result import ScheduleResult
from ..scheduling.schedule import schedule
from ..trajectory import PoseTrajectory, adept_cycle
from .common import (
    EXIT_FAILED,
    EXIT_OK,
    CliError,
    Progress,
    draw,
    plots_module,
    robot_of,
    say,
    units_of,
    write_json,
)
from .inputs import load_trajectory, motion_from_args, parse_points

__all__ = [
    "schedule_json",
    "cmd_adept",
    "cmd_schedule",
    "cmd_compare",
    "CONTROLLERS",
    "cmd_simulate",
    "run_sweep",
    "cmd_sweep",
    "cmd_figures",
    "cmd_identify",
    "ROBOT_NAME",
]

#: A robot profile's name (the service's rule): 1-64 characters of ``[A-Za-z0-9._-]``.
ROBOT_NAME = re.compile(r"[A-Za-z0-9._-]{1,64}")


def schedule_json(result: ScheduleResult) -> dict[str, Any]:
    """The result as ``POST /v1/schedule`` answers it (SI units, radians), as plain JSON."""
    return plain(io_json.schedule_json(result))


def cmd_adept(args: argparse.Namespace) -> int:
    tr = adept_cycle(args.frequency, args.samples)
    units = units_of(args)
    out = args.output
    if out and out.endswith(".json"):
        write_json(
            io_json.trajectory_json(tr, length_unit=units["length"], angle_unit=units["angle"]),
            out,
        )
    else:
        text = to_csv(
            tr.times,
            tr.poses,
            length_unit=units["length"],
            angle_unit=units["angle"],
        )
        if out in (None, "-"):
            sys.stdout.write(text)
        else:
            Path(out).write_text(text, encoding="utf-8")
    if out not in (None, "-"):
        say(
            args,
            f"wrote {out}: Adept cycle at {args.frequency:g} Hz, {len(tr)} samples "
            f"({units['length']}, {units['angle']})",
        )
    return EXIT_OK


def _schedule_from_args(args: argparse.Namespace) -> tuple[ScheduleResult, PoseTrajectory]:
    params = robot_of(args)
    motion = args.pick_place is not None or args.waypoints is not None
    body: dict[str, Any] = {}
    if motion:
        tr = motion_from_args(args, params)
    elif _no_motion_flags(args) or getattr(args, "motors", False):
        if args.input == "-" or args.input.lower().endswith(".json"):
            raise CliError("--motors reads a CSV file (header t,psi1,psi2,psi3,psi4)")
        if not Path(args.input).is_file():
            raise CliError(f"{args.input}: no such file")
        tr = read_motor_csv(args.input, angle_unit=units_of(args)["angle"], params=params)
    else:
        tr, body = load_trajectory(args.input, units_of(args), params)
    points: Any = parse_points(args.points) if args.points else body.get("critical_points", "auto")
    if isinstance(points, list) and points and isinstance(points[0], dict):
        points = [(p["t"], p["A"], p["B"]) for p in points]
    basis = args.basis or body.get("basis", "torque")
    cycle_time = args.cycle_time if args.cycle_time is not None else body.get("cycle_time")
    if motion:
        cycle_time = None  # the motion is built at --cycle-time
    kw: dict[str, Any] = {} if args.gain is None else {"gain": args.gain}
    res = schedule(
        tr, critical_points=points, basis=basis, params=params, cycle_time=cycle_time, **kw
    )
    return res, tr


def _no_motion_flags(args: argparse.Namespace) -> bool:
    """Without --pick-place/--waypoints: an input, and none of their options (raises; False)."""
    if args.input is None:
        raise CliError(
            "schedule: give a trajectory file (or - for stdin), --pick-place START END or "
            "--waypoints FILE"
        )
    for name in ("lift", "end_lift", "blend", "law", "motion_samples"):
        if getattr(args, name) is not None:
            flag = "--" + name.replace("_", "-")
            raise CliError(f"{flag}: applies to --pick-place or --waypoints")
    if args.round_trip:
        raise CliError("--round-trip: applies to --pick-place")
    return False


def _write_cam_table(args: argparse.Namespace, res: ScheduleResult) -> None:
    """``--csv``: the cam table of the scheduled motion at ``--period`` or ``--samples``."""
    if args.period is None and args.samples is None:
        raise CliError("--csv needs --period or --samples (the tick spacing)")
    from ..scheduling.setpoints import resample  # loads scipy.interpolate

    sp = resample(res, period=args.period, samples=args.samples)
    units = units_of(args)
    write_cam_csv(
        args.csv,
        sp,
        fields=[f.strip() for f in args.fields.split(",") if f.strip()],
        decimals=args.decimals,
        length_unit=units["length"],
        angle_unit=units["angle"],
    )
    say(args, f"wrote {args.csv}: cam table, {len(sp)} ticks at {sp.period:.6g} s")


def cmd_schedule(args: argparse.Namespace) -> int:
    res, _ = _schedule_from_args(args)
    if args.csv:
        _write_cam_table(args, res)
    elif args.period is not None or args.samples is not None:
        raise CliError("--period and --samples set the ticks of --csv: give --csv too")
    if args.output:
        write_json(schedule_json(res), args.output)
        if args.output != "-":
            say(args, f"wrote {args.output}")
    if args.plot:
        kind = args.plot_kind or ("torque" if res.torque_original is not None else "acceleration")
        figure = {
            "torque": "torque_figure",
            "acceleration": "acceleration_figure",
            "ct": "ct_figure",
        }
        draw(args, figure[kind], res, note=f" ({kind}, {args.width}x{args.height})")
    if not args.output or args.output != "-":
        key = res.basis
        pk = res.peaks[key]
        unit = "N·m" if key == "torque" else "rad/s²"
        lines = [
            f"cycle time {res.cycle_time:.6g} s, basis {key}, "
            f"{len(res.critical_points)} critical points"
        ]
        lines += [f"  t/T = {t:.4f}  A = {A:.4f}  B/T = {B:.4f}" for t, A, B in res.critical_points]
        lines.append(
            f"peak {key}: {pk.original.max():.6g} -> {pk.scheduled.max():.6g} "
            f"{unit} ({100 * pk.reduction:.2f} % lower)"
        )
        lines.append("limits: " + ("kept" if res.limits.scheduled.ok else "EXCEEDED"))
        if not args.quiet:
            print("\n".join(lines))
    return EXIT_OK


def cmd_compare(args: argparse.Namespace) -> int:
    try:
        from ..topp import compare_toppra  # defers toppra
    except ImportError as exc:
        raise CliError(f"the TOPP-RA comparison is not available: {exc}", EXIT_FAILED) from None
    params = robot_of(args)
    tr, _ = load_trajectory(args.input, units_of(args), params)
    points = parse_points(args.points) if args.points else "auto"
    kw: dict[str, Any] = {"gridpoints": args.gridpoints}
    if args.torque_limit is not None:
        kw["torque_limit"] = args.torque_limit
    cmp = compare_toppra(tr, critical_points=points, params=params, **kw)
    if args.output:
        write_json(io_json.comparison_json(cmp), args.output)
    if args.plot:
        draw(args, "toppra_figure", cmp)
    if not args.quiet and args.output != "-":
        print(
            f"cycle time {cmp.cycle_time:.6g} s, torque limit "
            f"{float(np.max(cmp.torque_limit)):g} N·m"
        )
        print(f"{'method':24s} {'status':20s} {'duration (s)':>12s} {'peak torque (N·m)':>18s}")
        for name, m in cmp.methods.items():
            dur = "" if m.duration is None else f"{m.duration:.6g}"
            pk = (
                m.value
                if m.value is not None
                else (None if m.peak_torque_dense is None else float(np.max(m.peak_torque_dense)))
            )
            print(f"{name:24s} {m.status:20s} {dur:>12s} {'' if pk is None else f'{pk:.6g}':>18s}")
        if cmp.ct_auto_over_bound is not None:
            print(f"C_t (auto) peak / bound = {cmp.ct_auto_over_bound:.4f}")
    return EXIT_OK


CONTROLLERS = {"pid": ("pid", False), "lqr": ("lqr", False), "lqr-vs": ("lqr", True)}


def _control() -> Any:
    try:
        from ..control import closed_loop as simulate  # defers scipy.signal
        from ..control import sweep
    except ImportError as exc:
        raise CliError(f"closed-loop simulation is not available: {exc}", EXIT_FAILED) from None
    return simulate, sweep


def cmd_simulate(args: argparse.Namespace) -> int:
    simulate, _ = _control()
    controller, vs = CONTROLLERS[args.controller]
    r = simulate.simulate_adept(
        args.frequency, controller, velocity_scheduling=vs or args.vs, samples=args.samples
    )
    if args.output:
        write_json(io_json.simulation_json(r), args.output)
    if args.plot:
        label = "LQR+VS" if r.velocity_scheduling else r.controller.upper()
        draw(args, "tracking_figure", {label: r})
    if not args.quiet and args.output != "-":
        print(
            f"{args.controller} at {args.frequency:g} Hz: {r.status}; max torque "
            f"{float(np.max(r.max_torque)):.4g} N·m (limit {r.tau_max:g}), max position error "
            f"{float(np.max(r.position_error_mm)):.4g} mm, max orientation error "
            f"{float(np.max(r.orientation_error_mrad)):.4g} mrad"
        )
    return EXIT_OK if r.status == "ok" else EXIT_FAILED


def run_sweep(frequencies: Sequence[float], progress: Progress) -> Any:
    """The controller sweep, one run at a time so that the bar moves."""
    _, sweep = _control()
    runs: dict[tuple[str, float], Any] = {}
    for f in frequencies:
        for case in sweep.SWEEP_CASES:
            part = sweep.control_sweep([f], [case])
            runs.update(part.runs)
            progress.step(f"{case[0]} at {f:g} Hz")
    return sweep.SweepResult(
        tuple(float(f) for f in frequencies), tuple(c[0] for c in sweep.SWEEP_CASES), runs
    )


def cmd_sweep(args: argparse.Namespace) -> int:
    _, sweep = _control()
    bar = Progress(len(args.frequencies) * len(sweep.SWEEP_CASES), "sweep", enabled=not args.quiet)
    sw = run_sweep(args.frequencies, bar)
    if args.output:
        write_json({"rows": sw.rows()}, args.output)
    if args.plot:
        draw(args, "sweep_figure", sw)
    if not args.quiet and args.output != "-":
        print(sweep.format_table(sw))
    return EXIT_OK if all(r.status == "ok" for r in sw.runs.values()) else EXIT_FAILED


def cmd_figures(args: argparse.Namespace) -> int:
    plots = plots_module()
    out = Path(args.directory)
    out.mkdir(parents=True, exist_ok=True)
    bar = Progress(len(plots.PAPER_FIGURES), "figures", enabled=not args.quiet)
    written, failed = plots.paper_figures(
        out,
        fmt=args.format,
        width=args.width,
        height=args.height,
        samples=args.samples,
        sweep_frequencies=args.frequencies,
        progress=bar.step,
    )
    for name, why in failed.items():
        print(f"pmc: {name}: not drawn: {why}", file=sys.stderr)
    if not args.quiet:
        for p in written:
            print(p)
    say(args, f"{len(written)} of {len(plots.PAPER_FIGURES)} figures in {out}/")
    return EXIT_OK if not failed else EXIT_FAILED


def _identify_robot(args: argparse.Namespace) -> tuple[str | None, argparse.Namespace]:
    """Split ``--robot``: ``NAME=VALUE`` items are the prior's overrides, one bare item is
    the profile's name (as ``--name``, which wins)."""
    items = list(args.robot or [])
    names = [i for i in items if "=" not in i]
    if len(names) > 1:
        raise CliError(f"--robot: one profile name at most, got {', '.join(names)}")
    name = args.name or (names[0] if names else None)
    if name is not None and not ROBOT_NAME.fullmatch(name):
        raise CliError(f"--name {name!r}: expected 1-64 characters of A-Z a-z 0-9 . _ -")
    prior_args = argparse.Namespace(robot=[i for i in items if "=" in i], payload=args.payload)
    return name, prior_args


def cmd_identify(args: argparse.Namespace) -> int:
    name, prior_args = _identify_robot(args)
    prior = robot_of(prior_args)
    t, psi, tau = read_log_csv(args.input, angle_unit=args.angle_unit)
    res = identify(t, psi, tau, params=prior, cutoff_hz=args.cutoff)
    source = Path(args.input).name
    description = (
        f"identified from {source} ({len(t)} samples at {1.0 / res.period:.6g} Hz, "
        f"cutoff {res.cutoff_hz:.6g} Hz, condition number {res.condition_number:.4g})"
    )
    out = {
        "identification": io_json.identification_json(res),
        "robot": {
            "name": name,
            "put": f"/v1/robots/{name}" if name else None,
            "body": io_json.profile_body(res.parameters, description),
        },
    }
    write_json(out, args.output)
    rel = res.relative_std_errors
    for k, v in res.base.items():
        say(args, f"{k:>10} = {v:.6g} +- {100 * rel[k]:.2g} %")
    for k in res.unidentifiable:
        say(args, f"{k:>10}: not identifiable from the log, the prior's value kept")
    if args.output not in (None, "-"):
        say(args, f"wrote {args.output}: {res.status.value}, {res.samples} samples in the fit")
    return EXIT_OK
