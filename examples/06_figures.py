"""The paper's figures from the library's results, as PNG files.

Shows: ``pmc_core.plots`` (off-screen, matplotlib's object API; no display needed): the C_t
construction of eq. 1-2 (Fig. 1), C_t with its critical points (Fig. 4), motor accelerations
and torques before and after scheduling (Fig. 3, 5), C_t against TOPP-RA, and the controller
comparison (Fig. 8-9).

Run: python examples/06_figures.py [output directory]   (default: a temporary directory)
"""

import sys
import tempfile
from pathlib import Path

from pmc_core import adept_cycle, compare_toppra, control_sweep, plots, schedule

out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="pmc_figs_"))
out.mkdir(parents=True, exist_ok=True)
size = {"width": 900, "height": 600}  # pixels (default 1200 x 800)

acc = schedule(adept_cycle(1.0), critical_points="auto", basis="acceleration")
tq = schedule(adept_cycle(4.0), critical_points="auto", basis="torque")
cycle4 = adept_cycle(4.0)
cmp = compare_toppra(cycle4, gridpoints=200)  # a coarse TOPP-RA grid keeps it quick
# Fig. 8-9 at two frequencies only (the paper's sweep is 1-4 Hz: several seconds more).
sweep = control_sweep([2.0, 4.0])

figures = {
    "fig1_ct_construction.png": lambda p: plots.ct_construction(path=p, **size),
    "fig3_accelerations.png": lambda p: plots.acceleration_figure(
        acc, scheduled=False, path=p, **size
    ),
    "fig4_ct.png": lambda p: plots.ct_figure(acc, path=p, **size),
    "fig5a_accelerations.png": lambda p: plots.acceleration_figure(acc, path=p, **size),
    "fig5b_torques_4hz.png": lambda p: plots.torque_figure(tq, path=p, **size),
    "toppra_comparison.png": lambda p: plots.toppra_figure(cmp, path=p, **size),
    "fig8_controller_sweep.png": lambda p: plots.sweep_figure(sweep, path=p, **size),
    "fig9_tracking_error.png": lambda p: plots.tracking_figure(
        {label: sweep.runs[(label, 4.0)] for label in sweep.labels}, path=p, **size
    ),
}
for name, draw in figures.items():
    path = out / name
    data = draw(path)  # the encoded image, also written to path
    print(f"wrote {path} ({len(data)} bytes)")
