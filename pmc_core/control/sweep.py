"""The paper's comparison (section 5.1, Fig. 8-9): PID, LQR and LQR with velocity scheduling
on the Adept cycle at several cycle frequencies.

:func:`control_sweep` runs the simulations; :func:`format_table` prints the max torque per run
(Fig. 8) with the tracking errors. The figures (Fig. 8 and 9) are drawn by
:func:`pmc_core.plots.sweep_figure` and :func:`pmc_core.plots.tracking_figure`; ``pmc sweep``
runs it from the shell.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..defaults import DEFAULT_CONTROL_RATE
from .closed_loop import SimulationResult, simulate_adept

__all__ = ["SWEEP_CASES", "SWEEP_FREQUENCIES", "SweepResult", "control_sweep", "format_table"]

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

    ``options`` go to :func:`~.closed_loop.simulate_adept` (noise, mismatch, weights, ...).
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
