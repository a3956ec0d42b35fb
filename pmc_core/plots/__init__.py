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
The figures only draw: every profile they show comes with the result they are given.

matplotlib is an optional dependency (extra ``plots``) and is imported inside the functions,
never at import time (:mod:`.render`).
"""

from .control import sweep_figure, tracking_figure
from .paper import PAPER_FIGURES, paper_figures
from .render import DEFAULT_HEIGHT, DEFAULT_WIDTH, FORMATS, MAX_PIXELS, MOTOR_NAMES
from .schedule import acceleration_figure, ct_construction, ct_figure, torque_figure
from .topp import toppra_figure, toppra_profiles

__all__ = [
    "DEFAULT_HEIGHT",
    "DEFAULT_WIDTH",
    "FORMATS",
    "MAX_PIXELS",
    "MOTOR_NAMES",
    "PAPER_FIGURES",
    "acceleration_figure",
    "ct_construction",
    "ct_figure",
    "paper_figures",
    "sweep_figure",
    "torque_figure",
    "toppra_figure",
    "toppra_profiles",
    "tracking_figure",
]
