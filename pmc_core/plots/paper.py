"""Every figure of the paper's sections 2-5, written to a directory."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..scheduling import schedule
from ..scheduling.result import ScheduleResult
from ..trajectory import adept_cycle
from .control import sweep_figure, tracking_figure
from .render import DEFAULT_HEIGHT, DEFAULT_WIDTH, Format, check_size
from .schedule import acceleration_figure, ct_construction, ct_figure, torque_figure
from .topp import toppra_figure

__all__ = ["PAPER_FIGURES", "paper_figures"]


#: File stem and what each figure of :func:`paper_figures` shows.
PAPER_FIGURES: dict[str, str] = {
    "fig1_ct_construction": "C_t of eq. 1 and eq. 2 with Table 1's points (Fig. 1)",
    "fig3_accelerations": "motor accelerations at 1 Hz and the critical points (Fig. 3)",
    "fig4_ct": "C_t of the automatic schedule at 1 Hz (Fig. 4)",
    "fig5a_accelerations": "motor accelerations before and after scheduling, 1 Hz (Fig. 5a)",
    "fig5b_torques": "motor torques before and after scheduling, 1 Hz (Fig. 5b)",
    "fig5b_torques_4hz": "the same at 4 Hz, near the torque limit",
    "toppra_comparison": "C_t against TOPP-RA and the bound, 4 Hz",
    "fig8_controller_sweep": "max torque per controller scheme at 1-4 Hz (Fig. 8)",
    "fig9_tracking_error": "tracking error per controller scheme at 4 Hz (Fig. 9)",
}


def paper_figures(
    directory: str | Path,
    *,
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    samples: int = 1001,
    sweep_frequencies: Sequence[float] = (1.0, 2.0, 3.0, 4.0),
    progress: Any = None,
) -> tuple[list[Path], dict[str, str]]:
    """Write every figure of :data:`PAPER_FIGURES` for the default robot into ``directory``.

    ``sweep_frequencies`` are those of Fig. 8 (Fig. 9 is at the highest). Each figure that
    cannot be drawn (a module missing, a solver failing) is reported, not
    raised, so the others are still written. ``progress(name)`` is called after each one.

    Returns
    -------
    written : list of Path
    failed : dict of figure name to the reason
    """
    check_size(fmt, width, height)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    kw: dict[str, Any] = {"fmt": fmt, "width": width, "height": height}
    cache: dict[str, Any] = {}

    def sched(freq: float, basis: Any) -> ScheduleResult:
        key = f"{freq}-{basis}"
        if key not in cache:
            cache[key] = schedule(adept_cycle(freq, samples), critical_points="auto", basis=basis)
        return cache[key]

    def sweep() -> Any:
        if "sweep" not in cache:
            from ..control.sweep import control_sweep  # defers scipy.signal

            cache["sweep"] = control_sweep(tuple(sweep_frequencies))
        return cache["sweep"]

    def toppra(p: Path) -> None:
        from ..topp import compare_toppra  # defers toppra (and its matplotlib import)

        tr = adept_cycle(4.0, samples)
        toppra_figure(compare_toppra(tr), path=p, **kw)

    jobs: dict[str, Any] = {
        "fig1_ct_construction": lambda p: ct_construction(path=p, **kw),
        "fig3_accelerations": lambda p: acceleration_figure(
            sched(1.0, "acceleration"), scheduled=False, path=p, **kw
        ),
        "fig4_ct": lambda p: ct_figure(sched(1.0, "acceleration"), path=p, **kw),
        "fig5a_accelerations": lambda p: acceleration_figure(
            sched(1.0, "acceleration"), path=p, **kw
        ),
        "fig5b_torques": lambda p: torque_figure(sched(1.0, "torque"), path=p, **kw),
        "fig5b_torques_4hz": lambda p: torque_figure(sched(4.0, "torque"), path=p, **kw),
        "toppra_comparison": toppra,
        "fig8_controller_sweep": lambda p: sweep_figure(sweep(), path=p, **kw),
        "fig9_tracking_error": lambda p: tracking_figure(
            {lab: sweep().runs[(lab, max(sweep().frequencies))] for lab in sweep().labels},
            path=p,
            **kw,
        ),
    }
    written: list[Path] = []
    failed: dict[str, str] = {}
    for name in PAPER_FIGURES:
        p = out / f"{name}.{fmt}"
        try:
            jobs[name](p)
            written.append(p)
        except Exception as exc:  # reported, the other figures still come
            failed[name] = f"{type(exc).__name__}: {exc}"
        if progress is not None:
            progress(name)
    return written, failed
