"""The paper's comparison (section 5.1, Fig. 8-9): PID, LQR and LQR with velocity scheduling
on the Adept cycle at several cycle frequencies.

:func:`control_sweep` runs the simulations; :func:`format_table` prints the max torque per run
(Fig. 8) with the tracking errors; :func:`plot_sweep` writes Fig. 8 (max torque against
frequency) and Fig. 9 (tracking error against time at the highest frequency) with the
figures of :mod:`pmc_core.plots` when matplotlib is installed.
``python -m pmc_core.control.sweep`` (or ``scripts/sweep_control.py``) does all three.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .simulate import DEFAULT_CONTROL_RATE, SimulationResult, simulate_adept

__all__ = [
    "SWEEP_CASES",
    "SWEEP_FREQUENCIES",
    "SweepResult",
    "control_sweep",
    "format_table",
    "plot_sweep",
    "main",
]

#: ``(label, controller, velocity_scheduling)`` of the paper's three schemes.
SWEEP_CASES: tuple[tuple[str, str, bool], ...] = (
    ("PID", "pid", False),
    ("LQR", "lqr", False),
    ("LQR+VS", "lqr", True),
)
#: Cycle frequencies of Fig. 8 (Hz).
SWEEP_FREQUENCIES: tuple[float, ...] = (1.0, 2.0, 3.0, 4.0)


@dataclass(frozen=True)
class SweepResult:
    """Runs of :func:`control_sweep`, keyed ``(label, frequency)``, and one row per run."""

    frequencies: tuple[float, ...]
    labels: tuple[str, ...]
    runs: dict[tuple[str, float], SimulationResult]

    def rows(self) -> list[dict[str, Any]]:
        out = []
        for f in self.frequencies:
            for lab in self.labels:
                r = self.runs[(lab, f)]
                out.append(
                    {
                        "scheme": lab,
                        "frequency": f,
                        "max_torque": float(r.max_torque.max()),
                        "max_torque_per_motor": r.max_torque.tolist(),
                        "max_position_error_mm": r.max_position_error_mm,
                        "rms_position_error_mm": r.rms_position_error_mm,
                        "max_orientation_error_mrad": r.max_orientation_error_mrad,
                        "saturation_fraction": r.saturation_fraction,
                        "status": r.status,
                    }
                )
        return out


def control_sweep(
    frequencies: Sequence[float] = SWEEP_FREQUENCIES,
    cases: Sequence[tuple[str, str, bool]] = SWEEP_CASES,
    *,
    control_rate: float = DEFAULT_CONTROL_RATE,
    **options: Any,
) -> SweepResult:
    """Simulate every scheme of ``cases`` on the Adept cycle at every frequency.

    ``options`` go to :func:`~.simulate.simulate_adept` (noise, mismatch, weights, ...).
    """
    runs: dict[tuple[str, float], SimulationResult] = {}
    for f in frequencies:
        for label, controller, vs in cases:
            runs[(label, float(f))] = simulate_adept(
                float(f),
                controller,  # type: ignore[arg-type]
                velocity_scheduling=vs,
                control_rate=control_rate,
                **options,
            )
    return SweepResult(tuple(float(f) for f in frequencies), tuple(c[0] for c in cases), runs)


def format_table(sweep: SweepResult) -> str:
    """Markdown table: max |tau| over the four motors and tracking errors, per run."""
    lines = [
        "| f (Hz) | scheme | max torque (N m) | max pos. error (mm) | rms pos. error (mm) "
        "| max orient. error (mrad) | saturated | status |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in sweep.rows():
        lines.append(
            f"| {row['frequency']:g} | {row['scheme']} | {row['max_torque']:.3f} "
            f"| {row['max_position_error_mm']:.3g} | {row['rms_position_error_mm']:.3g} "
            f"| {row['max_orientation_error_mrad']:.3g} "
            f"| {100 * row['saturation_fraction']:.1f} % | {row['status']} |"
        )
    return "\n".join(lines)


def plot_sweep(sweep: SweepResult, directory: str | Path) -> list[Path]:
    """Write ``control_max_torque.png`` (Fig. 8) and ``control_tracking_error.png`` (Fig. 9).

    Drawn by :func:`pmc_core.plots.sweep_figure` and :func:`pmc_core.plots.tracking_figure`
    (the figures of ``pmc figures``; object API, no pyplot state). Returns the written
    paths; an empty list when matplotlib is not installed.
    """
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return []
    from ..plots import sweep_figure, tracking_figure

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    f_hi = max(sweep.frequencies)
    paths = [out / "control_max_torque.png", out / "control_tracking_error.png"]
    sweep_figure(sweep, path=paths[0])
    tracking_figure({lab: sweep.runs[(lab, f_hi)] for lab in sweep.labels}, path=paths[1])
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: run the sweep, print the table, write the PNGs."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frequencies", type=float, nargs="+", default=list(SWEEP_FREQUENCIES))
    ap.add_argument("--control-rate", type=float, default=DEFAULT_CONTROL_RATE)
    ap.add_argument(
        "--unknown-payload",
        type=float,
        default=0.0,
        help="payload on the plant unknown to the controller (kg)",
    )
    ap.add_argument("--noise-std", type=float, default=0.0, help="angle noise (rad)")
    ap.add_argument("--encoder-counts", type=int, default=None)
    ap.add_argument("--plots", default="sweep_plots", help="directory for the PNGs ('' = none)")
    args = ap.parse_args(argv)
    sw = control_sweep(
        args.frequencies,
        control_rate=args.control_rate,
        unknown_payload=args.unknown_payload,
        noise_std=args.noise_std,
        encoder_counts=args.encoder_counts,
    )
    print(format_table(sw))
    if args.plots:
        paths = plot_sweep(sw, args.plots)
        for p in paths:
            print(f"wrote {p}")
        if not paths:
            print("matplotlib not installed: no plots")
    return 0 if all(r.status == "ok" for r in sw.runs.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
