"""The TOPP-RA comparison's figure: motor torque against normalised time per method."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    pass
from numpy.typing import NDArray

from ..dynamics import inverse_dynamics
from ..scheduling import schedule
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


def toppra_profiles(
    comparison: Any,
    trajectory: Any,
    *,
    params: Any = None,
    per_interval: int = 8,
) -> dict[str, tuple[Array, Array]]:
    """Motor torque against time, ``(t (K,), tau (K, 4))``, of every method that succeeded.

    C_t entries are re-scheduled with their critical points (the library's
    :func:`~pmc_core.scheduling.schedule`); TOPP-RA entries are rebuilt from their
    ``extra["grid"]`` and ``extra["sd"]`` on each rest-to-rest segment path, with a constant
    ``sdd`` per grid interval (as toppra's ``ParametrizeConstAccel``) sampled ``per_interval``
    times, and the full inverse dynamics; a method with ``extra["times"]`` and
    ``extra["torque"]`` is taken as it is. A method without any of those is left out.
    """

    from ..topp import segment_path  # defers toppra

    P = trajectory.params if params is None else params
    out: dict[str, tuple[Array, Array]] = {}
    for name, m in comparison.methods.items():
        if m.status != "ok":
            continue
        extra = m.extra or {}
        if "times" in extra and "torque" in extra:  # a method that kept its own profile
            t = np.asarray(extra["times"], dtype=float)
            out[name] = (t - t[0], np.asarray(extra["torque"], dtype=float))
            continue
        if extra.get("critical_points"):  # a C_t of eq. 2 (an optimised one has none)
            r = schedule(
                trajectory,
                critical_points=[tuple(p) for p in extra["critical_points"]],
                basis="torque",
                params=P,
                cycle_time=comparison.cycle_time,
            )
            assert r.torque_scheduled is not None
            out[name] = (r.times - r.times[0], r.torque_scheduled)
            continue
        if "grid" not in extra or "sd" not in extra:
            continue
        frac = np.arange(per_interval) / per_interval
        ts, taus, t_off = [], [], 0.0
        for (i0, i1), grid, sd in zip(comparison.segments, extra["grid"], extra["sd"], strict=True):
            path, _ = segment_path(trajectory, i0, i1)
            grid, sd = np.asarray(grid, dtype=float), np.asarray(sd, dtype=float)
            ds = np.diff(grid)
            dt = 2.0 * ds / (sd[1:] + sd[:-1])
            u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
            k = np.repeat(np.arange(len(ds)), per_interval)
            tau_t = np.tile(frac, len(ds)) * dt[k]
            sd_t = sd[k] + u[k] * tau_t
            s_t = grid[k] + sd[k] * tau_t + 0.5 * u[k] * tau_t**2
            X, X1, X2 = path(s_t), path(s_t, 1), path(s_t, 2)
            v = X1 * sd_t[:, None]
            acc = X2 * (sd_t**2)[:, None] + X1 * u[k][:, None]
            taus.append(inverse_dynamics(X, v, acc, P, None, check=False))
            ts.append(t_off + np.concatenate(([0.0], np.cumsum(dt)))[k] + tau_t)
            t_off += float(dt.sum())
        out[name] = (np.concatenate(ts), np.concatenate(taus))
    return out


def toppra_figure(
    comparison: Any,
    trajectory: Any,
    *,
    params: Any = None,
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
    comparison : pmc_core.toppra_compare.ToppraComparison
    trajectory : PoseTrajectory
        The trajectory that was compared (the profiles are rebuilt on its path).
    """
    f = prepare(fmt, width, height)
    prof = toppra_profiles(comparison, trajectory, params=params)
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
