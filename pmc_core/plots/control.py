"""Figures of the controller sweep: peak torque against frequency (Fig. 8) and tracking error
against time (Fig. 9).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError
from .render import (
    COLORS,
    DEFAULT_HEIGHT,
    DEFAULT_WIDTH,
    LIMIT_IN_VIEW,
    Format,
    new_figure,
    prepare,
    render,
    style_axes,
    suptitle,
)

__all__ = ["SCHEME_STYLES", "sweep_figure", "tracking_figure"]


#: Line styles of the controller schemes (paper Fig. 9: PID dashed, LQR solid, LQR+VS dash-dot).
SCHEME_STYLES: dict[str, str] = {"PID": "--", "LQR": "-", "LQR+VS": "-."}


_SCHEME_COLORS: dict[str, str] = {"PID": COLORS[1], "LQR": COLORS[0], "LQR+VS": COLORS[2]}


def _scheme_color(label: str, k: int) -> str:
    return _SCHEME_COLORS.get(label, COLORS[(k + 3) % len(COLORS)])


def sweep_figure(
    sweep: Any,
    *,
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    path: str | Path | None = None,
) -> bytes:
    """Paper Fig. 8: the largest motor torque along the cycle per controller scheme and
    cycle frequency (grouped bars, the value on each), with the torque limit.

    Parameters
    ----------
    sweep : pmc_core.control.sweep.SweepResult
        ``frequencies``, ``labels`` and ``runs[(label, frequency)]`` (a ``SimulationResult``
        with ``max_torque`` (4,) and ``tau_max``).
    """
    f = prepare(fmt, width, height)
    freqs, labels = list(sweep.frequencies), list(sweep.labels)
    if not freqs or not labels:
        raise ParameterError("sweep: no runs to plot", field="sweep")
    fig = new_figure(width, height)
    (ax,) = fig.axes
    n = len(labels)
    w = 0.8 / n
    x = np.arange(len(freqs), dtype=float)
    top = 0.0
    for k, lab in enumerate(labels):
        runs = [sweep.runs[(lab, fr)] for fr in freqs]
        peaks = np.array([float(np.max(r.max_torque)) for r in runs])
        top = max(top, float(peaks.max()))
        bars = ax.bar(
            x + (k - (n - 1) / 2) * w,
            peaks,
            w * 0.95,
            color=_scheme_color(lab, k),
            label=lab,
            edgecolor="k",
            lw=0.6,
        )
        ax.bar_label(
            bars,
            [
                f"{p:.2f}" + ("" if r.status == "ok" else f"\n{r.status}")
                for p, r in zip(peaks, runs, strict=True)
            ],
            fontsize=f["legend"] * 0.9,
            padding=2,
        )
    tau_max = float(next(iter(sweep.runs.values())).tau_max)
    if tau_max <= LIMIT_IN_VIEW * top:
        ax.axhline(tau_max, color="k", lw=1.4, ls="--", label=f"torque limit {tau_max:g} N·m")
        top = max(top, tau_max)
    ax.set_ylim(0, top * 1.15)
    ax.set_xticks(x, [f"{fr:g} Hz" for fr in freqs])
    style_axes(
        ax,
        f,
        "Maximum actuator torque along the Adept cycle (VS: velocity scheduling)",
        "cycle frequency f (Hz)",
        "max |motor torque| over the four motors (N·m)",
    )
    ax.grid(False, axis="x")
    ax.legend(fontsize=f["legend"], loc="center left", framealpha=0.9)
    return render(fig, fmt, width, height, path)


def tracking_figure(
    runs: Mapping[str, Any],
    *,
    log: bool = True,
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    path: str | Path | None = None,
) -> bytes:
    """Paper Fig. 9: trajectory-tracking error against time per controller scheme (PID
    dashed, LQR solid, LQR with velocity scheduling dash-dot): position error of C (mm) and
    orientation error of the peppermill (mrad).

    Parameters
    ----------
    runs : mapping of label to SimulationResult
        Each with ``time`` (K,), ``position_error_mm`` (K,), ``orientation_error_mrad`` (K,),
        ``frequency``.
    log : bool
        Logarithmic error axes (the schemes differ by an order of magnitude).
    """
    f = prepare(fmt, width, height)
    if not runs:
        raise ParameterError("runs: no simulation to plot", field="runs")
    fig = new_figure(width, height, 2, 1, sharex=True)
    a1, a2 = fig.axes
    freqs = sorted({float(r.frequency) for r in runs.values()})
    for k, (lab, r) in enumerate(runs.items()):
        style, color = SCHEME_STYLES.get(lab, "-"), _scheme_color(lab, k)
        for ax, y, name in (
            (a1, r.position_error_mm, "mm"),
            (a2, r.orientation_error_mrad, "mrad"),
        ):
            y = np.asarray(y, dtype=float)
            yy = np.where(y > 0, y, np.nan) if log else y
            ax.plot(
                r.time,
                yy,
                style,
                color=color,
                lw=1.8,
                label=f"{lab}: max {np.nanmax(y):.3g} {name}",
            )
    for ax in (a1, a2):
        if log:  # from two decades under the smallest scheme's peak (start-up transient cut)
            ax.set_yscale("log")
            peaks = [np.nanmax(ln.get_ydata()) for ln in ax.get_lines()]
            peaks = [p for p in peaks if np.isfinite(p) and p > 0] or [1.0]
            ax.set_ylim(min(peaks) * 1e-2, max(peaks) * 2.0)
        ax.legend(fontsize=f["legend"], loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    t_end = max(float(r.time[-1]) for r in runs.values())
    a1.set_xlim(0, t_end)
    ftxt = " / ".join(f"{fr:g}" for fr in freqs)
    style_axes(a1, f, "position error of C", "", r"$|\mathbf{p} - \mathbf{p}_d|$ (mm)")
    style_axes(
        a2, f, "orientation error of the peppermill", "time t (s)", r"$|\phi - \phi_d|$ (mrad)"
    )
    suptitle(fig, f"Trajectory-tracking error at {ftxt} Hz", f)
    return render(fig, fmt, width, height, path)
