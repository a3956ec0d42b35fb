"""``pmc``: the library from the shell, for engineers and scripts.

::

    pmc adept --frequency 2 -o cycle.csv              the reference Adept cycle as CSV (or .json)
    pmc schedule cycle.csv --points auto -o result.json --plot fig.png
    pmc compare cycle.csv                             C_t vs TOPP-RA vs the peak-torque bound
    pmc simulate --controller lqr --frequency 4       closed loop on the 11-body plant
    pmc sweep                                         PID / LQR / LQR+VS at 1-4 Hz (Fig. 8)
    pmc figures out/                                  every figure of the paper's sections 2-5
    pmc serve                                         the HTTP service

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
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from .csvio import ANGLE_TO_RAD, LENGTH_TO_M, CsvError, csv_trajectory, read_csv, to_csv
from .errors import PmcError
from .params import PMCParameters
from .scheduling import TABLE1_POINTS, ScheduleResult, schedule
from .trajectory import PoseTrajectory, adept_cycle

__all__ = ["EXIT_FAILED", "EXIT_OK", "EXIT_USAGE", "Progress", "main", "schedule_json"]

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class CliError(Exception):
    """A one-line error for the user; ``code`` is the exit status."""

    def __init__(self, message: str, code: int = EXIT_USAGE):
        super().__init__(message)
        self.code = code


# --------------------------------------------------------------------------- progress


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


# --------------------------------------------------------------------------- input


def _units(args: argparse.Namespace) -> dict[str, Any]:
    return {"length": args.length_unit, "angle": args.angle_unit}


def _scale(units: dict[str, Any]) -> np.ndarray:
    lf, af = LENGTH_TO_M[units["length"]], ANGLE_TO_RAD[units["angle"]]
    return np.array([lf, lf, lf, af])


def _json_trajectory(
    text: str, source: str, units: dict[str, Any], params: PMCParameters | None
) -> tuple[PoseTrajectory, dict[str, Any]]:
    """A trajectory from a ``/v1/schedule``-style JSON body (its ``units`` win over flags)."""
    try:
        body = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CliError(f"{source} line {exc.lineno}: invalid JSON: {exc.msg}") from None
    if not isinstance(body, dict):
        raise CliError(f"{source}: expected a JSON object with 'trajectory'")
    tr = body.get("trajectory", body)
    if not isinstance(tr, dict) or "times" not in tr or "poses" not in tr:
        raise CliError(f"{source}: expected 'trajectory': {{'times': [...], 'poses': [...]}}")
    u = {**units, **(body.get("units") or {})}
    if u["length"] not in LENGTH_TO_M or u["angle"] not in ANGLE_TO_RAD:
        raise CliError(f"{source}: units: expected length m|mm and angle rad|deg, got {u}")
    try:
        times = np.asarray(tr["times"], dtype=float)
        poses = np.asarray(tr["poses"], dtype=float)
    except (TypeError, ValueError):
        raise CliError(f"{source}: trajectory.times and .poses must be numbers") from None
    if poses.ndim == 2 and poses.shape[1] == 4:
        poses = poses * _scale(u)
    return PoseTrajectory(times, poses, params), body


def load_trajectory(
    path: str, units: dict[str, Any], params: PMCParameters | None = None
) -> tuple[PoseTrajectory, dict[str, Any]]:
    """A CSV or JSON file (by its suffix; ``-`` reads CSV from stdin)."""
    if path == "-":
        tr = csv_trajectory(
            sys.stdin.read(),
            length_unit=units["length"],
            angle_unit=units["angle"],
            params=params,
            source="stdin",
        )
        return tr, {}
    p = Path(path)
    if not p.is_file():
        raise CliError(f"{path}: no such file")
    if p.suffix.lower() == ".json":
        try:
            return _json_trajectory(p.read_text(encoding="utf-8-sig"), path, units, params)
        except PmcError as exc:
            raise CliError(f"{path}: {exc}") from None
    tr = read_csv(
        p,
        length_unit=units["length"],
        angle_unit=units["angle"],
        params=params,
    )
    return tr, {}


def parse_points(text: str) -> str | list[tuple[float, float, float]]:
    """``auto``, ``optimal``, ``table1``, a JSON file, or ``t,A,B;t,A,B`` (t and B as fractions
    of T)."""
    if text in ("auto", "optimal"):
        return text
    if text.lower() == "table1":
        return [tuple(p) for p in TABLE1_POINTS]  # type: ignore[misc]
    if text.endswith(".json"):
        try:
            raw = json.loads(Path(text).read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise CliError(f"--points {text}: {exc}") from None
        raw = raw.get("critical_points", raw) if isinstance(raw, dict) else raw
        try:
            return [
                (float(p["t"]), float(p["A"]), float(p["B"]))
                if isinstance(p, dict)
                else (float(p[0]), float(p[1]), float(p[2]))
                for p in raw
            ]
        except (KeyError, IndexError, TypeError, ValueError):
            raise CliError(f"--points {text}: expected a list of {{t, A, B}}") from None
    out = []
    for k, chunk in enumerate(c for c in text.split(";") if c.strip()):
        try:
            t, A, B = (float(v) for v in chunk.split(","))
        except ValueError:
            raise CliError(
                f"--points: point {k + 1} {chunk!r}: expected 't,A,B' "
                "(e.g. '0.15,0.5,0.15;0.85,0.5,0.15'), 'auto' or 'table1'"
            ) from None
        out.append((t, A, B))
    return out


def _params(args: argparse.Namespace) -> PMCParameters | None:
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


# --------------------------------------------------------------------------- output


def _plain(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def schedule_json(result: ScheduleResult) -> dict[str, Any]:
    """The result as ``POST /v1/schedule`` answers it (SI units, radians)."""
    body: dict[str, Any] = {
        "cycle_time": result.cycle_time,
        "basis": result.basis,
        "critical_points": [{"t": t, "A": A, "B": B} for t, A, B in result.critical_points],
        "peaks": result.peaks,
        "limits": result.limits,
        "status": result.status,
        "message": result.message,
        "units": {"length": "m", "angle": "rad"},
        "times": result.times,
        "ct": result.ct,
        "trajectory": {"times": result.times, "poses": result.trajectory.poses},
        "joints": {
            "psi": result.scheduled.psi,
            "psi_dot": result.scheduled.psi_dot,
            "psi_ddot": result.scheduled.psi_ddot,
        },
        "torque": result.torque_scheduled,
        "torque_original": result.torque_original,
        "rms": result.rms,
    }
    return _plain(body)


def _write_json(data: Any, out: str | None) -> None:
    text = json.dumps(_plain(data), indent=1 if out not in (None, "-") else None)
    if out in (None, "-"):
        sys.stdout.write(text + "\n")
    else:
        Path(out).write_text(text + "\n", encoding="utf-8")


def _say(args: argparse.Namespace, text: str) -> None:
    if not args.quiet:
        print(text, file=sys.stderr)


def _fmt_from(path: str, fmt: str | None) -> str:
    if fmt:
        return fmt
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in ("png", "svg"):
        raise CliError(f"{path}: the figure name must end in .png or .svg (or give --format)")
    return suffix


def _plots() -> Any:
    try:
        import matplotlib  # noqa: F401

        from . import plots
    except ImportError:
        raise CliError(
            "figures need matplotlib: pip install 'pmc-trajectory[plots]'", EXIT_FAILED
        ) from None
    return plots


def _draw(args: argparse.Namespace, figure: str, *data: Any, note: str = "") -> None:
    """Write ``plots.<figure>(*data)`` to ``args.plot`` at ``--width``/``--height``/``--format``."""
    plots = _plots()
    fmt = _fmt_from(args.plot, args.format)
    getattr(plots, figure)(*data, fmt=fmt, width=args.width, height=args.height, path=args.plot)
    _say(args, f"wrote {args.plot}{note}")


# --------------------------------------------------------------------------- commands


def cmd_adept(args: argparse.Namespace) -> int:
    tr = adept_cycle(args.frequency, args.samples)
    units = _units(args)
    out = args.output
    if out and out.endswith(".json"):
        _write_json(
            {"trajectory": {"times": tr.times, "poses": tr.poses / _scale(units)}, "units": units},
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
        _say(
            args,
            f"wrote {out}: Adept cycle at {args.frequency:g} Hz, {len(tr)} samples "
            f"({units['length']}, {units['angle']})",
        )
    return EXIT_OK


def _schedule_from_args(args: argparse.Namespace) -> tuple[ScheduleResult, PoseTrajectory]:
    params = _params(args)
    tr, body = load_trajectory(args.input, _units(args), params)
    points: Any = parse_points(args.points) if args.points else body.get("critical_points", "auto")
    if isinstance(points, list) and points and isinstance(points[0], dict):
        points = [(p["t"], p["A"], p["B"]) for p in points]
    basis = args.basis or body.get("basis", "torque")
    cycle_time = args.cycle_time if args.cycle_time is not None else body.get("cycle_time")
    kw: dict[str, Any] = {} if args.gain is None else {"gain": args.gain}
    res = schedule(tr, points, basis, params, cycle_time, **kw)
    return res, tr


def cmd_schedule(args: argparse.Namespace) -> int:
    res, _ = _schedule_from_args(args)
    if args.output:
        _write_json(schedule_json(res), args.output)
        if args.output != "-":
            _say(args, f"wrote {args.output}")
    if args.plot:
        kind = args.plot_kind or ("torque" if res.torque_original is not None else "acceleration")
        figure = {
            "torque": "torque_figure",
            "acceleration": "acceleration_figure",
            "ct": "ct_figure",
        }
        _draw(args, figure[kind], res, note=f" ({kind}, {args.width}x{args.height})")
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
            f"peak {key}: {pk['original'].max():.6g} -> {pk['scheduled'].max():.6g} "
            f"{unit} ({100 * pk['reduction']:.2f} % lower)"
        )
        lim = (res.limits or {}).get("scheduled", {})
        lines.append("limits: " + ("kept" if lim.get("ok", True) else "EXCEEDED"))
        if not args.quiet:
            print("\n".join(lines))
    return EXIT_OK


def cmd_compare(args: argparse.Namespace) -> int:
    try:
        from .toppra_compare import compare_toppra
    except ImportError as exc:
        raise CliError(f"the TOPP-RA comparison is not available: {exc}", EXIT_FAILED) from None
    params = _params(args)
    tr, _ = load_trajectory(args.input, _units(args), params)
    points = parse_points(args.points) if args.points else "auto"
    kw: dict[str, Any] = {"gridpoints": args.gridpoints}
    if args.torque_limit is not None:
        kw["torque_limit"] = args.torque_limit
    cmp = compare_toppra(tr, critical_points=points, params=params, **kw)
    if args.output:
        _write_json(_comparison_json(cmp), args.output)
    if args.plot:
        _draw(args, "toppra_figure", cmp, tr)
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


def _comparison_json(cmp: Any) -> dict[str, Any]:
    from dataclasses import asdict

    methods = {}
    for name, m in cmp.methods.items():
        d = asdict(m)
        d.pop("extra", None)
        methods[name] = d
    return {
        "cycle_time": cmp.cycle_time,
        "torque_limit": cmp.torque_limit,
        "velocity_limit": cmp.velocity_limit,
        "gridpoints": cmp.gridpoints,
        "ct_auto_over_bound": cmp.ct_auto_over_bound,
        "methods": methods,
    }


_CONTROLLERS = {"pid": ("pid", False), "lqr": ("lqr", False), "lqr-vs": ("lqr", True)}


def _simulation_json(r: Any) -> dict[str, Any]:
    return {
        "controller": r.controller,
        "frequency": r.frequency,
        "velocity_scheduling": r.velocity_scheduling,
        "status": r.status,
        "message": r.message,
        "max_torque": r.max_torque,
        "tau_max": r.tau_max,
        "max_position_error_mm": float(np.max(r.position_error_mm)),
        "max_orientation_error_mrad": float(np.max(r.orientation_error_mrad)),
        "saturation_fraction": r.saturation_fraction,
        "time": r.time,
        "position_error_mm": r.position_error_mm,
        "orientation_error_mrad": r.orientation_error_mrad,
        "torques": r.torques,
    }


def _control() -> Any:
    try:
        from .control import simulate, sweep
    except ImportError as exc:
        raise CliError(f"closed-loop simulation is not available: {exc}", EXIT_FAILED) from None
    return simulate, sweep


def cmd_simulate(args: argparse.Namespace) -> int:
    simulate, _ = _control()
    controller, vs = _CONTROLLERS[args.controller]
    r = simulate.simulate_adept(
        args.frequency, controller, velocity_scheduling=vs or args.vs, samples=args.samples
    )
    if args.output:
        _write_json(_simulation_json(r), args.output)
    if args.plot:
        label = "LQR+VS" if r.velocity_scheduling else r.controller.upper()
        _draw(args, "tracking_figure", {label: r})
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
        _write_json({"rows": sw.rows()}, args.output)
    if args.plot:
        _draw(args, "sweep_figure", sw)
    if not args.quiet and args.output != "-":
        print(sweep.format_table(sw))
    return EXIT_OK if all(r.status == "ok" for r in sw.runs.values()) else EXIT_FAILED


def cmd_figures(args: argparse.Namespace) -> int:
    plots = _plots()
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
    _say(args, f"{len(written)} of {len(plots.PAPER_FIGURES)} figures in {out}/")
    return EXIT_OK if not failed else EXIT_FAILED


def cmd_serve(args: argparse.Namespace) -> int:
    if args.host:
        os.environ["PMC_HOST"] = args.host
    if args.port is not None:
        os.environ["PMC_PORT"] = str(args.port)
    try:
        from app.server import serve  # the web stack only here, never at import time
    except ImportError as exc:
        raise CliError(f"the service is not installed: {exc}", EXIT_FAILED) from None
    return int(serve())


# --------------------------------------------------------------------------- parser


def _add_units(p: argparse.ArgumentParser) -> None:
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


def _add_figure(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--plot", metavar="FIG", help=f"draw {what} (.png or .svg)")
    p.add_argument("--format", choices=("png", "svg"), help="figure format (default: by suffix)")
    p.add_argument("--width", type=int, default=1200, help="figure width (px, default 1200)")
    p.add_argument("--height", type=int, default=800, help="figure height (px, default 800)")


def _add_robot(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--robot",
        action="append",
        metavar="NAME=VALUE",
        help="override a robot parameter (model card names, SI), repeatable",
    )
    p.add_argument("--payload", type=float, help="payload at C (kg)")


def build_parser() -> argparse.ArgumentParser:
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

    p = command("adept", help="write the reference Adept cycle (CSV, or JSON by suffix)")
    p.add_argument("--frequency", type=float, default=1.0, help="cycles per second (Hz)")
    p.add_argument("--samples", type=int, default=1001, help="samples, both ends included")
    p.add_argument("-o", "--output", help="file (.csv or .json); default: CSV on stdout")
    _add_units(p)
    p.set_defaults(func=cmd_adept)

    p = command("schedule", help="velocity scheduling with C_t (eq. 1-2)")
    p.add_argument("input", help="trajectory: .csv (t,x,y,z,phi), .json, or - (CSV on stdin)")
    p.add_argument(
        "--points", help="'auto' (default), 'optimal', 'table1', 't,A,B;t,A,B' or a .json file"
    )
    p.add_argument("--basis", choices=("torque", "acceleration"), help="default torque")
    p.add_argument("--cycle-time", type=float, help="T (s); default: the trajectory's duration")
    p.add_argument("--gain", type=float, help="gain of the automatic rule (default: the library's)")
    p.add_argument("-o", "--output", help="result JSON (- for stdout)")
    p.add_argument(
        "--plot-kind",
        choices=("torque", "acceleration", "ct"),
        help="figure of --plot (default torque, or acceleration without torques)",
    )
    _add_units(p)
    _add_robot(p)
    _add_figure(p, "the torques (or --plot-kind) before and after")
    p.set_defaults(func=cmd_schedule)

    p = command("compare", help="C_t against TOPP-RA and the peak-torque bound")
    p.add_argument("input", help="trajectory: .csv, .json or -")
    p.add_argument("--points", help="critical points for 'ct_given' (see schedule)")
    p.add_argument("--gridpoints", type=int, default=1000, help="TOPP-RA gridpoints")
    p.add_argument("--torque-limit", type=float, help="motor torque limit (N·m)")
    p.add_argument("-o", "--output", help="result JSON (- for stdout)")
    _add_units(p)
    _add_robot(p)
    _add_figure(p, "torque against normalised time per method")
    p.set_defaults(func=cmd_compare)

    p = command("simulate", help="closed loop on the Adept cycle (PID, LQR, LQR+VS)")
    p.add_argument("--controller", choices=tuple(_CONTROLLERS), default="lqr")
    p.add_argument("--frequency", type=float, default=1.0, help="cycle frequency (Hz)")
    p.add_argument("--vs", action="store_true", help="with velocity scheduling")
    p.add_argument("--samples", type=int, default=1001)
    p.add_argument("-o", "--output", help="result JSON (- for stdout)")
    _add_figure(p, "the tracking error")
    p.set_defaults(func=cmd_simulate)

    p = command("sweep", help="PID / LQR / LQR+VS over frequencies (paper Fig. 8)")
    p.add_argument("--frequencies", type=float, nargs="+", default=[1.0, 2.0, 3.0, 4.0])
    p.add_argument("-o", "--output", help="rows as JSON (- for stdout)")
    _add_figure(p, "the max torque per scheme and frequency")
    p.set_defaults(func=cmd_sweep)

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

    p = command("serve", help="run the HTTP service (settings from PMC_* variables)")
    p.add_argument("--host", help="interface (PMC_HOST)")
    p.add_argument("--port", type=int, help="TCP port (PMC_PORT)")
    p.set_defaults(func=cmd_serve)
    return ap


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


if __name__ == "__main__":
    sys.exit(main())
