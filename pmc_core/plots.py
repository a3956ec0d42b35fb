"""Figures of the paper's sections 2, 4 and 5 from the library's results, as PNG or SVG bytes.

=========================  =====================================================  =========
function                   shows                                                  paper
=========================  =====================================================  =========
:func:`ct_construction`    C_t of eq. 1 and its normalised form eq. 2, the areas   Fig. 1
:func:`ct_figure`          C_t of a schedule with its critical points             Fig. 4
:func:`acceleration_figure` motor accelerations, before (and after) scheduling    Fig. 3, 5a
:func:`torque_figure`      motor torques before and after, with the limit         Fig. 5b
:func:`toppra_figure`      torque vs normalised time per method, with the bound   (C_t vs TOPP-RA)
:func:`sweep_figure`       peak motor torque vs frequency per controller          Fig. 8
:func:`tracking_figure`    tracking error vs time per controller                  Fig. 9
=========================  =====================================================  =========

Every function returns the encoded image (``fmt="png"`` or ``"svg"``) of ``width`` x
``height`` pixels (default 1200 x 800) and also writes it to ``path`` when given. The size
is exact: a PNG has that many pixels; an SVG has ``width="...px" height="...px"`` on its root.

matplotlib is an optional dependency (extra ``plots``) and is imported inside the functions,
never at import time. Figures are built with the object API (``matplotlib.figure.Figure`` on
the Agg canvas), not ``pyplot``: no global state, so threads of the service can draw at once.
"""

from __future__ import annotations

import io
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from .errors import ParameterError
from .scheduling import TABLE1_POINTS, CriticalPoint, ScheduleResult, ct, ct_integral

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "DEFAULT_HEIGHT",
    "DEFAULT_WIDTH",
    "FORMATS",
    "MAX_PIXELS",
    "MOTOR_NAMES",
    "acceleration_figure",
    "ct_construction",
    "ct_figure",
    "sweep_figure",
    "torque_figure",
    "toppra_figure",
    "tracking_figure",
]

Array = NDArray[np.float64]
Format = Literal["png", "svg"]

#: Image formats and their media types.
FORMATS: dict[str, str] = {"png": "image/png", "svg": "image/svg+xml"}
#: Default image size (pixels).
DEFAULT_WIDTH, DEFAULT_HEIGHT = 1200, 800
#: Smallest and largest side (pixels) a figure may have.
MIN_SIDE, MAX_SIDE = 200, 4000
#: Largest image (pixels), to bound the memory of one figure.
MAX_PIXELS = 4000 * 3000
#: Motor names, in the library's column order.
MOTOR_NAMES = ("1L", "1R", "2L", "2R")

#: A limit line is drawn when it is at most this many times the largest plotted value.
LIMIT_IN_VIEW = 2.5

_DPI = 100.0
_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
_STYLES = {"original": "-", "scheduled": "--"}


# --------------------------------------------------------------------------- rendering


def _check_size(fmt: str, width: int, height: int) -> None:
    if fmt not in FORMATS:
        raise ParameterError(f"fmt: expected 'png' or 'svg', got {fmt!r}", field="format")
    for name, v in (("width", width), ("height", height)):
        if int(v) != v or not MIN_SIDE <= v <= MAX_SIDE:
            raise ParameterError(
                f"{name}: expected an integer in [{MIN_SIDE}, {MAX_SIDE}] pixels, got {v}",
                field=name,
            )
    if width * height > MAX_PIXELS:
        raise ParameterError(
            f"width x height: {width} x {height} is more than {MAX_PIXELS} pixels", field="width"
        )


def _new_figure(width: int, height: int, nrows: int = 1, ncols: int = 1, **kw: Any) -> Figure:
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    layout = ConstrainedLayoutEngine(h_pad=0.08, w_pad=0.08)
    fig = Figure(figsize=(width / _DPI, height / _DPI), dpi=_DPI, layout=layout)
    fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig


def _font(width: int, height: int) -> dict[str, float]:
    """Font sizes (pt) that stay readable from 600 x 400 to 4000 x 3000 pixels (and the
    figure width, px, for wrapping titles)."""
    base = float(np.clip(min(width / 1200.0, height / 800.0) * 13.0, 8.0, 26.0))
    return {
        "title": base * 1.2,
        "label": base,
        "tick": base * 0.9,
        "legend": base * 0.85,
        "width": float(width),
    }


def _wrap(text: str, width_px: float, pt: float) -> str:
    """``text`` broken into lines that fit ``width_px`` at ``pt`` points (mean glyph 0.5 em)."""
    import textwrap

    per_line = max(20, int(width_px / (0.5 * pt * _DPI / 72.0)))
    return "\n".join(textwrap.wrap(text, per_line, break_on_hyphens=False)) if text else text


def _suptitle(fig: Figure, text: str, f: Mapping[str, float]) -> None:
    fig.suptitle(_wrap(text, fig.get_figwidth() * _DPI * 0.95, f["title"]), fontsize=f["title"])


def _style(ax: Axes, f: Mapping[str, float], title: str, xlabel: str, ylabel: str) -> None:
    width = f["width"] * ax.get_position().width
    ax.set_title(_wrap(title, width, f["title"]), fontsize=f["title"])
    ax.set_xlabel(xlabel, fontsize=f["label"])
    ax.set_ylabel(ylabel, fontsize=f["label"])
    ax.tick_params(labelsize=f["tick"])
    ax.grid(True, alpha=0.3)


_SVG_ROOT = re.compile(rb'(<svg\b[^>]*?)\swidth="[^"]*"\s+height="[^"]*"')


def _render(fig: Figure, fmt: str, width: int, height: int, path: str | Path | None) -> bytes:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    if fmt == "svg":
        fig.savefig(buf, format="svg", metadata={"Date": None})
        data = buf.getvalue()
        # The SVG backend sizes in points (72/in); state the requested pixels, keep the viewBox.
        data = _SVG_ROOT.sub(
            lambda m: m.group(1) + f' width="{width}px" height="{height}px"'.encode(), data, 1
        )
    else:
        fig.savefig(buf, format="png", dpi=_DPI)
        data = buf.getvalue()
    if path is not None:
        Path(path).write_bytes(data)
    return data


# --------------------------------------------------------------------------- helpers


def _original_times(result: ScheduleResult) -> Array:
    """The unscheduled grid, from ``dt'_k = ct_k dt_k``."""
    t = result.times
    out = np.empty_like(t)
    out[0] = t[0]
    np.cumsum(np.diff(t) / result.ct, out=out[1:])
    out[1:] += t[0]
    return out


def _motors(motors: Sequence[int]) -> list[int]:
    ms = [int(m) for m in motors]
    if not ms or any(m not in range(4) for m in ms):
        raise ParameterError(
            f"motors: expected indices in 0..3, got {list(motors)}", field="motors"
        )
    return ms


def _mark_points(ax: Axes, points: Sequence[CriticalPoint], T: float, t0: float = 0.0) -> None:
    for tr, _A, _B in points:
        ax.axvline(t0 + tr * T, color="0.55", lw=0.9, ls=":", zorder=0)


def _points_note(points: Sequence[CriticalPoint]) -> str:
    if not points:
        return "no critical points"
    return "critical points t/T: " + ", ".join(f"{p[0]:.3g}" for p in points)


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

    t0 = _original_times(result)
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
            ax.plot(t0, original[:, m], _STYLES["original"], color=_COLORS[m], lw=1.6)
            if scheduled is not None:
                ax.plot(
                    result.times, scheduled[:, m], _STYLES["scheduled"], color=_COLORS[m], lw=1.6
                )
        if limit is not None and limit_shown:
            ax.axhline(limit, color="k", lw=1.4)
            ax.axhline(-limit, color="k", lw=1.4)
        _mark_points(ax, result.critical_points, result.cycle_time, float(result.times[0]))
        ax.set_xlim(float(result.times[0]), float(result.times[-1]))
        _style(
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
        Line2D([], [], color=_COLORS[m], lw=2.5, label=f"motor {MOTOR_NAMES[m]}") for m in motors
    ]
    if scheduled is not None:
        handles += [
            Line2D([], [], color="0.2", ls=_STYLES[n], lw=1.6, label=n)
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
    _suptitle(fig, title, f)


def _prepare(fmt: str, width: int, height: int) -> dict[str, float]:
    _check_size(fmt, width, height)
    return _font(width, height)


# --------------------------------------------------------------------------- C_t (Fig. 1, 4)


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
    f = _prepare(fmt, width, height)
    pts = list(critical_points)
    T = float(cycle_time)
    t = np.linspace(0.0, T, 2001)
    scale = T / (T + ct_integral(T, pts))
    c2 = ct(t, T, pts)
    c1 = c2 / scale
    fig = _new_figure(width, height, 2, 1, sharex=True)
    a, b = fig.axes
    a.plot(t, c1, color=_COLORS[0], lw=2, label="$C_t$, eq. 1")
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
            arrowprops={"arrowstyle": "<->", "color": _COLORS[1], "lw": 1.4},
        )
        a.text(
            tr * T,
            y + 0.01,
            f"$2B_{i}$",
            ha="center",
            va="bottom",
            color=_COLORS[1],
            fontsize=f["legend"],
        )
    a.plot([], [], color=_COLORS[1], lw=1.4, label="scheduled region $2B_i$ (to 5 % of $A_i$)")
    a.set_ylim(0.5, 1.0 + 1.5 * max([p[1] for p in pts] + [0.1]))
    _style(
        a,
        f,
        f"(a) original: integral {T + ct_integral(T, pts):.4g} s > T = {T:g} s",
        "",
        "$C_t$ (–)",
    )
    above, below = np.maximum(c2 - 1, 0), np.maximum(1 - c2, 0)
    b.plot(t, c2, color=_COLORS[0], lw=2, label=f"$C_t$, eq. 2 (eq. 1 × {scale:.4f})")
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
    _style(
        b, f, f"(b) modified: integral {np.trapezoid(c2, t):.4g} s = T", "time t (s)", "$C_t$ (–)"
    )
    locs: dict[Any, Any] = {a: "lower center", b: "upper center"}
    for ax, loc in locs.items():
        ax.axhline(1.0, color="k", lw=1, ls="--")
        ax.set_xlim(0, T)
        ax.legend(fontsize=f["legend"], loc=loc, ncols=3, framealpha=0.9)
    _suptitle(fig, "Time-step scaling function for velocity scheduling", f)
    return _render(fig, fmt, width, height, path)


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
    f = _prepare(fmt, width, height)
    T, pts = result.cycle_time, result.critical_points
    t0 = float(result.times[0])
    tg = _original_times(result)
    fig = _new_figure(width, height)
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
    ax.plot(tt, c, color=_COLORS[0], lw=2.2, label=label)
    if pts:
        ax.step(
            tg[:-1],
            result.ct,
            where="post",
            color=_COLORS[4],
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
            color=_COLORS[1],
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
    _style(
        ax,
        f,
        f"Time-step scaling function, T = {T:.4g} s ({1 / T:.3g} Hz), basis {result.basis}",
        "original time t (s)",
        "$C_t$ = dt'/dt (–)",
    )
    ax.legend(fontsize=f["legend"], loc="lower center", ncols=5, framealpha=0.9)
    return _render(fig, fmt, width, height, path)


# --------------------------------------------------------------------------- Fig. 3, 5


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
    f = _prepare(fmt, width, height)
    ms = _motors(motors)
    fig = _new_figure(width, height, len({m // 2 for m in ms}), 1, sharex=True)
    acc = result.peaks["acceleration"]
    if scheduled:
        title = (
            f"Motor accelerations before and after velocity scheduling, "
            f"T = {result.cycle_time:.4g} s: peak {acc['original'].max():.4g} → "
            f"{acc['scheduled'].max():.4g} rad/s² ({100 * acc['reduction']:.1f} % lower)"
        )
    else:
        title = (
            f"Motor accelerations at {1 / result.cycle_time:.3g} Hz "
            f"(peak {acc['original'].max():.4g} rad/s²), {_points_note(result.critical_points)}"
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
    return _render(fig, fmt, width, height, path)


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
    f = _prepare(fmt, width, height)
    if result.torque_original is None or result.torque_scheduled is None:
        raise ParameterError(
            "result: no motor torques; schedule with basis='torque' for a torque figure",
            field="basis",
        )
    ms = _motors(motors)
    limit = tau_max if tau_max is not None else (result.limits or {}).get("tau_max")
    fig = _new_figure(width, height, len({m // 2 for m in ms}), 1, sharex=True)
    tq = result.peaks["torque"]
    title = (
        f"Motor torques before and after velocity scheduling, T = {result.cycle_time:.4g} s: "
        f"peak {tq['original'].max():.3g} → {tq['scheduled'].max():.3g} N·m "
        f"({100 * tq['reduction']:.1f} % lower)"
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
    return _render(fig, fmt, width, height, path)


# --------------------------------------------------------------------------- Fig. 8, 9

#: Line styles of the controller schemes (paper Fig. 9: PID dashed, LQR solid, LQR+VS dash-dot).
SCHEME_STYLES: dict[str, str] = {"PID": "--", "LQR": "-", "LQR+VS": "-."}
_SCHEME_COLORS: dict[str, str] = {"PID": _COLORS[1], "LQR": _COLORS[0], "LQR+VS": _COLORS[2]}


def _scheme_color(label: str, k: int) -> str:
    return _SCHEME_COLORS.get(label, _COLORS[(k + 3) % len(_COLORS)])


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
    f = _prepare(fmt, width, height)
    freqs, labels = list(sweep.frequencies), list(sweep.labels)
    if not freqs or not labels:
        raise ParameterError("sweep: no runs to plot", field="sweep")
    fig = _new_figure(width, height)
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
    _style(
        ax,
        f,
        "Maximum actuator torque along the Adept cycle (VS: velocity scheduling)",
        "cycle frequency f (Hz)",
        "max |motor torque| over the four motors (N·m)",
    )
    ax.grid(False, axis="x")
    ax.legend(fontsize=f["legend"], loc="center left", framealpha=0.9)
    return _render(fig, fmt, width, height, path)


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
    f = _prepare(fmt, width, height)
    if not runs:
        raise ParameterError("runs: no simulation to plot", field="runs")
    fig = _new_figure(width, height, 2, 1, sharex=True)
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
    _style(a1, f, "position error of C", "", r"$|\mathbf{p} - \mathbf{p}_d|$ (mm)")
    _style(a2, f, "orientation error of the peppermill", "time t (s)", r"$|\phi - \phi_d|$ (mrad)")
    _suptitle(fig, f"Trajectory-tracking error at {ftxt} Hz", f)
    return _render(fig, fmt, width, height, path)


# --------------------------------------------------------------------------- TOPP-RA

_METHOD_LABELS = {
    "ct_auto": "$C_t$, automatic points",
    "ct_given": "$C_t$, given points",
    "toppra_fixed_duration": "TOPP-RA at the cycle time",
    "min_peak_bound": "TOPP-RA at the bound (lowest peak at T)",
    "toppra_time_optimal": "TOPP-RA time-optimal",
}
_METHOD_STYLES = {
    "ct_auto": ("-", _COLORS[0]),
    "ct_given": ("-", _COLORS[4]),
    "toppra_fixed_duration": ("--", _COLORS[1]),
    "min_peak_bound": ("-.", _COLORS[2]),
    "toppra_time_optimal": ("-", _COLORS[3]),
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
    from .dynamics import inverse_dynamics
    from .scheduling import schedule
    from .toppra_compare import _segment_path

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
                [tuple(p) for p in extra["critical_points"]],
                "torque",
                P,
                comparison.cycle_time,
            )
            assert r.torque_scheduled is not None
            out[name] = (r.times - r.times[0], r.torque_scheduled)
            continue
        if "grid" not in extra or "sd" not in extra:
            continue
        frac = np.arange(per_interval) / per_interval
        ts, taus, t_off = [], [], 0.0
        for (i0, i1), grid, sd in zip(comparison.segments, extra["grid"], extra["sd"], strict=True):
            path, _ = _segment_path(trajectory, i0, i1)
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
    f = _prepare(fmt, width, height)
    prof = toppra_profiles(comparison, trajectory, params=params)
    fig = _new_figure(width, height, 2, 1, sharex=True)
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
    _style(
        a,
        f,
        f"at the cycle time T = {comparison.cycle_time:.4g} s{note}",
        "",
        "max |motor torque| (N·m)",
    )
    _style(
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
    _suptitle(fig, "Velocity scheduling ($C_t$) against TOPP-RA on the same path and dynamics", f)
    return _render(fig, fmt, width, height, path)


# --------------------------------------------------------------------------- the paper's set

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
    from .trajectory import adept_cycle

    _check_size(fmt, width, height)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    kw: dict[str, Any] = {"fmt": fmt, "width": width, "height": height}
    cache: dict[str, Any] = {}

    def sched(freq: float, basis: Any) -> ScheduleResult:
        from .scheduling import schedule

        key = f"{freq}-{basis}"
        if key not in cache:
            cache[key] = schedule(adept_cycle(freq, samples), "auto", basis)
        return cache[key]

    def sweep() -> Any:
        if "sweep" not in cache:
            from .control.sweep import control_sweep

            cache["sweep"] = control_sweep(tuple(sweep_frequencies))
        return cache["sweep"]

    def toppra(p: Path) -> None:
        from .toppra_compare import compare_toppra

        tr = adept_cycle(4.0, samples)
        toppra_figure(compare_toppra(tr), tr, path=p, **kw)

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
