"""The paper's comparison (section 5.1, Fig. 8-9): PID, LQR and LQR with velocity scheduling
on the Adept cycle at several cycle frequencies.

:func:`control_sweep` runs the simulations; :func:`format_table` prints the max torque per run
(Fig. 8) with the tracking errors; :func:`plot_sweep` draws Fig. 8 (max torque against
frequency) and Fig. 9 (tracking error against time at the highest frequency) when matplotlib
is installed (imported lazily, Agg backend). ``python -m pmc_core.control.sweep`` (or
``scripts/sweep_control.py``) does all three.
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
            f"| {row['max_position_error_mm']:.4f} | {row['rms_position_error_mm']:.4f} "
            f"| {row['max_orientation_error_mrad']:.3f} "
            f"| {100 * row['saturation_fraction']:.1f} % | {row['status']} |"
        )
    return "\n".join(lines)


def plot_sweep(sweep: SweepResult, directory: str | Path) -> list[Path]:
    """Write ``control_max_torque.png`` (Fig. 8) and ``control_tracking_error.png`` (Fig. 9).

    Returns the written paths; an empty list when matplotlib is not installed.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    styles = {"PID": "--", "LQR": "-", "LQR+VS": "-."}
    paths = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for lab in sweep.labels:
        peaks = [float(sweep.runs[(lab, f)].max_torque.max()) for f in sweep.frequencies]
        ax.plot(sweep.frequencies, peaks, styles.get(lab, "-"), marker="o", label=lab)
    ax.set_xlabel("cycle frequency f (Hz)")
    ax.set_ylabel("max |motor torque| (N m)")
    ax.set_title("Maximum actuator torque along the Adept cycle (cf. paper Fig. 8)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    p = out / "control_max_torque.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    paths.append(p)
    f_hi = max(sweep.frequencies)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    for lab in sweep.labels:
        r = sweep.runs[(lab, f_hi)]
        a1.plot(r.time, r.position_error_mm, styles.get(lab, "-"), label=lab)
        a2.plot(r.time, r.orientation_error_mrad, styles.get(lab, "-"), label=lab)
    a1.set_ylabel("position error (mm)")
    a2.set_ylabel("orientation error (mrad)")
    a2.set_xlabel("time (s)")
    a1.set_title(f"Trajectory-tracking error at {f_hi:g} Hz (cf. paper Fig. 9)")
    for a in (a1, a2):
        a.set_yscale("log")
        a.grid(True, alpha=0.3)
    a1.legend()
    fig.tight_layout()
    p = out / "control_tracking_error.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    paths.append(p)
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
