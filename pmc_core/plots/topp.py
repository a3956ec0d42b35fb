"""The TOPP-RA comparison's figure: motor torque against normalised time per method."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .render import (
    COLORS,
    DEFAULT_HEIGHT,
    DEFAULT_WIDTH,
    Format,
    new_figure,
    prepare,
    render,
    style_axes,
    suptitle,
)

if TYPE_CHECKING:  # pragma: no cover (pmc_core.topp loads toppra)
    from ..topp import ToppraComparison

Array = NDArray[np.float64]

__all__ = ["toppra_profiles", "toppra_figure"]


_METHOD_LABELS = {
    "ct_auto": "$C_t$, automatic points",
    "ct_given": "$C_t$, given points",
    "toppra_fixed_duration": "TOPP-RA at the cycle time",
    "min_peak_bound": "TOPP-RA at the bound (lowest peak at T)",
    "toppra_time_optimal": "TOPP-RA time-optimal",
}


_METHOD_STYLES = {
    "ct_auto": ("-", COLORS[0]),
    "ct_given": ("-", COLORS[4]),
    "toppra_fixed_duration": ("--", COLORS[1]),
    "min_peak_bound": ("-.", COLORS[2]),
    "toppra_time_optimal": ("-", COLORS[3]),
}


def toppra_profiles(comparison: ToppraComparison) -> dict[str, tuple[Array, Array]]:
    """Motor torque against time, ``(t (K,), tau (K, 4))``, of every method that succeeded:
    the :class:`~pmc_core.topp.result.Profile` each method was measured on (with the
    request's robot and wrench), so the figure shows the very torques the peaks report."""
    return {
        name: (m.profile.times, m.profile.torque)
        for name, m in comparison.methods.items()
        if m.status == "ok" and m.profile is not None
    }


def toppra_figure(
    comparison: ToppraComparison,
    *,
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    path: str | Path | None = None,
) -> bytes:
    """C_t against TOPP-RA on one path: the largest motor torque ``max_m |tau_m|`` against
    normalised time ``t / duration`` per method. Top: the re-timings at the cycle time with the
    bound (the lowest peak any re-timing can have at T) as a line; bottom: the time-optimal
    TOPP-RA at the torque limit, also a line.

    Parameters
    ----------
    comparison : pmc_core.topp.ToppraComparison
        Its methods carry the torque profiles drawn (:func:`toppra_profiles`).
    """
    f = prepare(fmt, width, height)
    prof = toppra_profiles(comparison)
    fig = new_figure(width, height, 2, 1, sharex=True)
    a, b = fig.axes
    bound = comparison.methods.get("min_peak_bound")
    limit = float(np.max(comparison.torque_limit))
    for name, (t, tau) in prof.items():
        env = np.abs(tau).max(axis=1)
        m = comparison.methods[name]
        ls, color = _METHOD_STYLES.get(name, ("-", "0.3"))
        ax = b if name == "toppra_time_optimal" else a
        ax.plot(
            t / t[-1],
            env,
            ls,
            color=color,
            lw=1.8,
            label=f"{_METHOD_LABELS.get(name, name)}: peak {env.max():.3g} N·m, {m.duration:.4g} s",
        )
    if bound is not None and bound.status == "ok" and bound.value is not None:
        a.axhline(
            bound.value,
            color="k",
            lw=1.4,
            ls=":",
            label=f"bound: lowest peak at T = {comparison.cycle_time:.4g} s, {bound.value:.3g} N·m",
        )
    b.axhline(limit, color="k", lw=1.4, label=f"torque limit {limit:g} N·m")
    missing = [
        n
        for n, m in comparison.methods.items()
        if n not in prof and n != "min_peak_bound" or m.status != "ok"
    ]
    note = (
        ""
        if not missing
        else "; not shown: " + ", ".join(f"{n} ({comparison.methods[n].status})" for n in missing)
    )
    style_axes(
        a,
        f,
        f"at the cycle time T = {comparison.cycle_time:.4g} s{note}",
        "",
        "max |motor torque| (N·m)",
    )
    style_axes(
        b,
        f,
        "time-optimal under the motor limits",
        "normalised time t / duration (–)",
        "max |motor torque| (N·m)",
    )
    ncols = 2 if width >= 1000 else 1  # long labels: one column on small figures
    for ax in (a, b):
        ax.set_xlim(0, 1)
        hi = ax.get_ylim()[1]
        rows = -(-len(ax.get_legend_handles_labels()[1]) // ncols)
        ax.set_ylim(0, hi * (1.0 + 0.17 * rows))  # room for the legend above the curves
        ax.legend(fontsize=f["legend"], loc="upper center", ncols=ncols, framealpha=0.9)
    suptitle(fig, "Velocity scheduling ($C_t$) against TOPP-RA on the same path and dynamics", f)
    return render(fig, fmt, width, height, path)
