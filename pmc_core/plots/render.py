"""Figure rendering shared by every figure: sizes, fonts, styles and the PNG/SVG encoder.

matplotlib is imported inside the functions, never at import time. Figures are built with the
object API (``matplotlib.figure.Figure`` on the Agg canvas), not ``pyplot``: no global state,
so threads of the service can draw at once.
"""

from __future__ import annotations

import io
import re
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..errors import ParameterError
from ..scheduling.ct import CriticalPoint

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "FORMATS",
    "DEFAULT_WIDTH",
    "DEFAULT_HEIGHT",
    "MIN_SIDE",
    "MAX_SIDE",
    "MAX_PIXELS",
    "MOTOR_NAMES",
    "LIMIT_IN_VIEW",
    "DPI",
    "COLORS",
    "LINE_STYLES",
    "check_size",
    "new_figure",
    "font_sizes",
    "wrap_text",
    "suptitle",
    "style_axes",
    "render",
    "motor_columns",
    "mark_points",
    "points_note",
    "prepare",
]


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
DPI = 100.0


COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
LINE_STYLES = {"original": "-", "scheduled": "--"}


def check_size(fmt: str, width: int, height: int) -> None:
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


def new_figure(width: int, height: int, nrows: int = 1, ncols: int = 1, **kw: Any) -> Figure:
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    layout = ConstrainedLayoutEngine(h_pad=0.08, w_pad=0.08)
    fig = Figure(figsize=(width / DPI, height / DPI), dpi=DPI, layout=layout)
    fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig


def font_sizes(width: int, height: int) -> dict[str, float]:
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


def wrap_text(text: str, width_px: float, pt: float) -> str:
    """``text`` broken into lines that fit ``width_px`` at ``pt`` points (mean glyph 0.5 em)."""
    per_line = max(20, int(width_px / (0.5 * pt * DPI / 72.0)))
    return "\n".join(textwrap.wrap(text, per_line, break_on_hyphens=False)) if text else text


def suptitle(fig: Figure, text: str, f: Mapping[str, float]) -> None:
    fig.suptitle(wrap_text(text, fig.get_figwidth() * DPI * 0.95, f["title"]), fontsize=f["title"])


def style_axes(ax: Axes, f: Mapping[str, float], title: str, xlabel: str, ylabel: str) -> None:
    width = f["width"] * ax.get_position().width
    ax.set_title(wrap_text(title, width, f["title"]), fontsize=f["title"])
    ax.set_xlabel(xlabel, fontsize=f["label"])
    ax.set_ylabel(ylabel, fontsize=f["label"])
    ax.tick_params(labelsize=f["tick"])
    ax.grid(True, alpha=0.3)


_SVG_ROOT = re.compile(rb'(<svg\b[^>]*?)\swidth="[^"]*"\s+height="[^"]*"')


def render(fig: Figure, fmt: str, width: int, height: int, path: str | Path | None) -> bytes:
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
        fig.savefig(buf, format="png", dpi=DPI)
        data = buf.getvalue()
    if path is not None:
        Path(path).write_bytes(data)
    return data


def motor_columns(motors: Sequence[int]) -> list[int]:
    ms = [int(m) for m in motors]
    if not ms or any(m not in range(4) for m in ms):
        raise ParameterError(
            f"motors: expected indices in 0..3, got {list(motors)}", field="motors"
        )
    return ms


def mark_points(ax: Axes, points: Sequence[CriticalPoint], T: float, t0: float = 0.0) -> None:
    for tr, _A, _B in points:
        ax.axvline(t0 + tr * T, color="0.55", lw=0.9, ls=":", zorder=0)


def points_note(points: Sequence[CriticalPoint]) -> str:
    if not points:
        return "no critical points"
    return "critical points t/T: " + ", ".join(f"{p[0]:.3g}" for p in points)


def prepare(fmt: str, width: int, height: int) -> dict[str, float]:
    check_size(fmt, width, height)
    return font_sizes(width, height)
