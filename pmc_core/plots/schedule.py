"""Figures of a schedule: C_t (Fig. 1, 4), motor accelerations (Fig. 3, 5a), torques (Fig. 5b)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..scheduling.ct import TABLE1_POINTS, CriticalPoint, ct, ct_integral
from ..scheduling.result import ScheduleResult
from .render import (
    COLORS,
    DEFAULT_HEIGHT,
    DEFAULT_WIDTH,
    LIMIT_IN_VIEW,
    LINE_STYLES,
    MOTOR_NAMES,
    Format,
    mark_points,
    motor_columns,
    new_figure,
    points_note,
    prepare,
    render,
    style_axes,
    suptitle,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

Array = NDArray[np.float64]

__all__ = ["ct_construction", "ct_figure", "acceleration_figure", "torque_figure"]


def _profile_panels(
    result: ScheduleResult,
    original: Array,
    scheduled: Array | None,
    motors: list[int],
    ylabel: str,
    title: str,
    f: Mapping[str, float],
    fig: Figure,
    limit: float | None = None,
    unit: str = "",
) -> None:
    """One panel per C-drive; the motors of that drive in colour, original solid, scheduled
    dashed, ``±limit`` as black lines."""
    from matplotlib.lines import Line2D

    t0 = result.original_times
    drives = sorted({m // 2 for m in motors})
    axes = fig.axes
    peak = float(
        max(
            np.abs(original[:, motors]).max(),
            0.0 if scheduled is None else np.abs(scheduled[:, motors]).max(),
        )
    )
    # a limit far above the data would squash the curves flat: name it instead of drawing it
    limit_shown = limit is not None and limit <= LIMIT_IN_VIEW * peak
    for k, ax in enumerate(axes):
        drive = drives[k]
        for m in (m for m in motors if m // 2 == drive):
            ax.plot(t0, original[:, m], LINE_STYLES["original"], color=COLORS[m], lw=1.6)
            if scheduled is not None:
                ax.plot(
                    result.times, scheduled[:, m], LINE_STYLES["scheduled"], color=COLORS[m], lw=1.6
                )
        if limit is not None and limit_shown:
            ax.axhline(limit, color="k", lw=1.4)
            ax.axhline(-limit, color="k", lw=1.4)
        mark_points(ax, result.critical_points, result.cycle_time, float(result.times[0]))
        ax.set_xlim(float(result.times[0]), float(result.times[-1]))
        style_axes(
            ax,
            f,
            f"C-drive {drive + 1}" if len(axes) > 1 else "",
            "time t (s)" if k == len(axes) - 1 else "",
            ylabel,
        )
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
        ax.yaxis.get_offset_text().set_fontsize(f["tick"])
    # one legend for the figure, under the panels: colour = motor, line style = timing
    handles = [
        Line2D([], [], color=COLORS[m], lw=2.5, label=f"motor {MOTOR_NAMES[m]}") for m in motors
    ]
    if scheduled is not None:
        handles += [
            Line2D([], [], color="0.2", ls=LINE_STYLES[n], lw=1.6, label=n)
            for n in ("original", "scheduled")
        ]
    if limit is not None:
        text = (
            f"limit ±{limit:g} {unit}"
            if limit_shown
            else (f"limit ±{limit:g} {unit} off scale (peak {100 * peak / limit:.0f} % of it)")
        )
        handles.append(Line2D([], [], color="k" if limit_shown else "none", lw=1.4, label=text))
    if result.critical_points:
        handles.append(Line2D([], [], color="0.55", lw=0.9, ls=":", label="critical points"))
    fig.legend(
        handles=handles,
        loc="outside lower center",
        ncols=len(handles) if len(handles) <= 6 else (len(handles) + 1) // 2,
        fontsize=f["legend"],
        frameon=False,
    )
    suptitle(fig, title, f)


def _eq1_panel(
    a: Axes, f: Mapping[str, float], t: Array, c1: Array, T: float, pts: list[CriticalPoint]
) -> None:
    """Fig. 1a: eq. 1 with its added time, each point's peak and scheduled region ``2 B_i``."""
    a.plot(t, c1, color=COLORS[0], lw=2, label="$C_t$, eq. 1")
    a.fill_between(
        t,
        1.0,
        c1,
        where=c1 > 1,
        color="0.45",
        alpha=0.5,
        label=f"added time {np.trapezoid(c1 - 1, t):.3g} s",
    )
    for i, (tr, A, B) in enumerate(pts, start=1):
        a.annotate(
            f"$t_{i}$={tr:g}T\n$A_{i}$={A:g}",
            (tr * T, 1 + A),
            textcoords="offset points",
            xytext=(0, 6),
            ha="center",
            va="bottom",
            fontsize=f["legend"],
        )
        # the scheduled region 2 B_i, down to 5 % of A_i; staggered so neighbours don't overlap
        y = 0.93 - 0.08 * ((i - 1) % 2)
        a.annotate(
            "",
            (tr * T - B * T, y),
            (tr * T + B * T, y),
            arrowprops={"arrowstyle": "<->", "color": COLORS[1], "lw": 1.4},
        )
        a.text(
            tr * T,
            y + 0.01,
            f"$2B_{i}$",
            ha="center",
            va="bottom",
            color=COLORS[1],
            fontsize=f["legend"],
        )
    a.plot([], [], color=COLORS[1], lw=1.4, label="scheduled region $2B_i$ (to 5 % of $A_i$)")
    a.set_ylim(0.5, 1.0 + 1.5 * max([p[1] for p in pts] + [0.1]))
    style_axes(
        a,
        f,
        f"(a) original: integral {T + ct_integral(T, pts):.4g} s > T = {T:g} s",
        "",
        "$C_t$ (–)",
    )


def ct_construction(
    cycle_time: float = 1.0,
    critical_points: Sequence[CriticalPoint] = TABLE1_POINTS,
    *,
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    path: str | Path | None = None,
) -> bytes:
    """Paper Fig. 1: (a) the scaling function of eq. 1, whose area exceeds ``T``; (b) eq. 2,
    scaled so that the area above ``C_t = 1`` (slowed) equals the area below (sped up).

    Parameters
    ----------
    cycle_time : float
        ``T`` (s).
    critical_points : sequence of (t_i/T, A_i, B_i/T)
        Default: paper Table 1.
    """
    f = prepare(fmt, width, height)
    pts = list(critical_points)
    T = float(cycle_time)
    t = np.linspace(0.0, T, 2001)
    scale = T / (T + ct_integral(T, pts))
    c2 = ct(t, T, pts)
    c1 = c2 / scale
    fig = new_figure(width, height, 2, 1, sharex=True)
    a, b = fig.axes
    _eq1_panel(a, f, t, c1, T, pts)
    above, below = np.maximum(c2 - 1, 0), np.maximum(1 - c2, 0)
    b.plot(t, c2, color=COLORS[0], lw=2, label=f"$C_t$, eq. 2 (eq. 1 × {scale:.4f})")
    b.fill_between(
        t,
        1.0,
        c2,
        where=c2 > 1,
        color="0.3",
        alpha=0.6,
        label=f"slowed: {np.trapezoid(above, t):.4g} s",
    )
    b.fill_between(
        t,
        c2,
        1.0,
        where=c2 < 1,
        color="0.7",
        alpha=0.6,
        label=f"sped up: {np.trapezoid(below, t):.4g} s",
    )
    b.set_ylim(a.get_ylim())
    style_axes(
        b, f, f"(b) modified: integral {np.trapezoid(c2, t):.4g} s = T", "time t (s)", "$C_t$ (–)"
    )
    locs: dict[Any, Any] = {a: "lower center", b: "upper center"}
    for ax, loc in locs.items():
        ax.axhline(1.0, color="k", lw=1, ls="--")
        ax.set_xlim(0, T)
        ax.legend(fontsize=f["legend"], loc=loc, ncols=3, framealpha=0.9)
    suptitle(fig, "Time-step scaling function for velocity scheduling", f)
    return render(fig, fmt, width, height, path)


def ct_figure(
    result: ScheduleResult,
    *,
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    path: str | Path | None = None,
) -> bytes:
    """Paper Fig. 4: the normalised ``C_t`` of a schedule against the original time, each
    critical point marked with its ``t_i``, ``A_i`` and ``B_i``; above 1 is slowed down.

    A schedule without critical points (``critical_points="optimal"``, whose ``C_t`` is not of
    the eq. 2 form) is drawn from the factor it applied, ``dt'_k / dt_k``."""
    f = prepare(fmt, width, height)
    T, pts = result.cycle_time, result.critical_points
    t0 = float(result.times[0])
    tg = result.original_times
    fig = new_figure(width, height)
    (ax,) = fig.axes
    if pts:
        tt = t0 + np.linspace(0.0, T, 2001)
        c = ct(tt - t0, T, pts)
        label = "$C_t$ (eq. 2)"
    else:  # the applied factor is the curve
        tt = np.repeat(tg, 2)[1:-1]
        c = np.repeat(result.ct, 2)
        label = "$C_t$ as applied" + (" (optimised)" if result.status == "optimal" else "")
    ax.fill_between(tt, 1.0, c, where=c > 1, color="0.3", alpha=0.35, label="slowed down")
    ax.fill_between(tt, c, 1.0, where=c < 1, color="0.7", alpha=0.35, label="sped up")
    ax.plot(tt, c, color=COLORS[0], lw=2.2, label=label)
    if pts:
        ax.step(
            tg[:-1],
            result.ct,
            where="post",
            color=COLORS[4],
            lw=1,
            alpha=0.9,
            label="applied $dt'_k/dt_k$",
        )
    c = np.concatenate([c, result.ct])
    ax.axhline(1.0, color="k", lw=1, ls="--")
    for i, (tr, A, B) in enumerate(pts, start=1):
        ti = t0 + tr * T
        ci = float(ct(tr * T, T, pts))
        ax.plot(
            [ti],
            [ci],
            "o",
            color=COLORS[1],
            ms=8,
            zorder=5,
            label="critical points" if i == 1 else None,
        )
        ax.annotate(
            f"$t_{i}$ = {tr:.3g} T\n$A_{i}$ = {A:.3g}\n$B_{i}$ = {B:.3g} T",
            (ti, ci),
            textcoords="offset points",
            xytext=(0, 10),
            ha="center",
            va="bottom",
            fontsize=f["legend"],
        )
    top = float(max(c.max(), 1.0))
    bottom = min(0.5, float(c.min()) - 0.05)
    ax.set_ylim(bottom, top + 0.3 * (top - bottom))
    ax.set_xlim(t0, t0 + T)
    style_axes(
        ax,
        f,
        f"Time-step scaling function, T = {T:.4g} s ({1 / T:.3g} Hz), basis {result.basis}",
        "original time t (s)",
        "$C_t$ = dt'/dt (–)",
    )
    ax.legend(fontsize=f["legend"], loc="lower center", ncols=5, framealpha=0.9)
    return render(fig, fmt, width, height, path)


def acceleration_figure(
    result: ScheduleResult,
    *,
    scheduled: bool = True,
    motors: Sequence[int] = (0, 1, 2, 3),
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    path: str | Path | None = None,
) -> bytes:
    """Paper Fig. 3 (``scheduled=False``: the original motor accelerations, where the
    critical points are) and Fig. 5a (before, solid, and after scheduling, dashed).

    One panel per C-drive; dotted verticals at the critical points.
    """
    f = prepare(fmt, width, height)
    ms = motor_columns(motors)
    fig = new_figure(width, height, len({m // 2 for m in ms}), 1, sharex=True)
    acc = result.peaks["acceleration"]
    if scheduled:
        title = (
            f"Motor accelerations before and after velocity scheduling, "
            f"T = {result.cycle_time:.4g} s: peak {acc.original.max():.4g} → "
            f"{acc.scheduled.max():.4g} rad/s² ({100 * acc.reduction:.1f} % lower)"
        )
    else:
        title = (
            f"Motor accelerations at {1 / result.cycle_time:.3g} Hz "
            f"(peak {acc.original.max():.4g} rad/s²), {points_note(result.critical_points)}"
        )
    _profile_panels(
        result,
        result.original.psi_ddot,
        result.scheduled.psi_ddot if scheduled else None,
        ms,
        "motor acceleration (rad/s²)",
        title,
        f,
        fig,
    )
    return render(fig, fmt, width, height, path)


def torque_figure(
    result: ScheduleResult,
    *,
    motors: Sequence[int] = (0, 1, 2, 3),
    tau_max: float | None = None,
    fmt: Format = "png",
    width: int = DEFAULT_WIDTH,
    height: int = DEFAULT_HEIGHT,
    path: str | Path | None = None,
) -> bytes:
    """Paper Fig. 5b: motor torques before (solid) and after scheduling (dashed), the torque
    limit ``±tau_max`` as black lines (default: the limit the schedule was checked against).

    Raises
    ------
    ParameterError
        The result has no torques (it was scheduled with ``basis="acceleration"``).
    """
    f = prepare(fmt, width, height)
    if result.torque_original is None or result.torque_scheduled is None:
        raise ParameterError(
            "result: no motor torques; schedule with basis='torque' for a torque figure",
            field="basis",
        )
    ms = motor_columns(motors)
    limit = tau_max if tau_max is not None else result.limits.tau_max
    fig = new_figure(width, height, len({m // 2 for m in ms}), 1, sharex=True)
    tq = result.peaks["torque"]
    title = (
        f"Motor torques before and after velocity scheduling, T = {result.cycle_time:.4g} s: "
        f"peak {tq.original.max():.3g} → {tq.scheduled.max():.3g} N·m "
        f"({100 * tq.reduction:.1f} % lower)"
    )
    _profile_panels(
        result,
        result.torque_original,
        result.torque_scheduled,
        ms,
        "motor torque (N·m)",
        title,
        f,
        fig,
        limit=limit,
        unit="N·m",
    )
    return render(fig, fmt, width, height, path)
