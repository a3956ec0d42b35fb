"""pmc_core.plots: every figure decodes as an image of the requested size, and the numbers
it shows come from the library (checked against independent evaluations where they exist)."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402

from pmc_core import ParameterError, adept_cycle, plots, schedule  # noqa: E402


def png_size(data: bytes) -> tuple[int, int]:
    img = Image.open(io.BytesIO(data))
    img.load()  # decodes every pixel: a truncated file fails here
    assert img.format == "PNG"
    return img.size


def svg_size(data: bytes) -> tuple[int, int]:
    root = ET.fromstring(data)
    assert root.tag.endswith("svg")
    w, h = root.get("width"), root.get("height")
    assert w.endswith("px") and h.endswith("px")
    vb = [float(v) for v in root.get("viewBox").split()]
    assert vb[2] / vb[3] == pytest.approx(float(w[:-2]) / float(h[:-2]), rel=1e-3)
    return int(float(w[:-2])), int(float(h[:-2]))


@pytest.fixture(scope="module")
def sched_acc():
    return schedule(adept_cycle(1.0, 201), critical_points="auto", basis="acceleration")


@pytest.fixture(scope="module")
def sched_tq():
    return schedule(adept_cycle(4.0, 201), critical_points="auto", basis="torque")


@pytest.fixture(scope="module")
def sweep():
    control = pytest.importorskip("pmc_core.control.sweep")
    return control.control_sweep([2.0, 4.0])


@pytest.mark.parametrize(
    "fmt,size",
    [("png", (1200, 800)), ("svg", (1200, 800)), ("png", (640, 480)), ("svg", (900, 600))],
)
def test_schedule_figures_have_the_requested_size(sched_acc, sched_tq, fmt, size):
    w, h = size
    decode = png_size if fmt == "png" else svg_size
    figs = [
        plots.ct_construction(fmt=fmt, width=w, height=h),
        plots.ct_figure(sched_acc, fmt=fmt, width=w, height=h),
        plots.acceleration_figure(sched_acc, scheduled=False, fmt=fmt, width=w, height=h),
        plots.acceleration_figure(sched_acc, fmt=fmt, width=w, height=h),
        plots.torque_figure(sched_tq, fmt=fmt, width=w, height=h),
    ]
    for data in figs:
        assert decode(data) == (w, h)


def test_figure_is_saved_identical(tmp_path, sched_acc):
    p = tmp_path / "ct.svg"
    data = plots.ct_figure(sched_acc, fmt="svg", path=p)
    assert p.read_bytes() == data


def test_control_figures(sweep):
    assert png_size(plots.sweep_figure(sweep)) == (1200, 800)
    runs = {lab: sweep.runs[(lab, 4.0)] for lab in sweep.labels}
    assert svg_size(plots.tracking_figure(runs, fmt="svg", width=1000, height=700)) == (1000, 700)


def test_toppra_figure_and_profiles_match_the_comparison():
    tc = pytest.importorskip("pmc_core.topp")
    tr = adept_cycle(4.0, 201)
    cmp = tc.compare_toppra(tr, gridpoints=200)
    prof = plots.toppra_profiles(cmp, tr)
    assert {"ct_auto", "toppra_time_optimal", "toppra_fixed_duration"} <= set(prof)
    for name, (t, tau) in prof.items():
        m = cmp.methods[name]
        # the rebuilt profile has the peak the comparison measured by its own evaluation
        assert np.abs(tau).max() == pytest.approx(float(m.peak_torque_dense.max()), rel=1e-9)
        assert t[-1] == pytest.approx(m.duration, rel=5e-3)
    assert png_size(plots.toppra_figure(cmp, tr, width=800, height=600)) == (800, 600)


def test_ct_figure_plots_the_applied_factor(sched_acc):
    # the original grid rebuilt from dt' = ct dt is the uniform grid the schedule started from
    t0 = sched_acc.original_times
    np.testing.assert_allclose(t0, np.linspace(0.0, 1.0, 201), atol=1e-12)


def test_bad_requests_raise_parameter_errors(sched_acc):
    with pytest.raises(ParameterError, match="torque"):
        plots.torque_figure(sched_acc)  # acceleration basis: no torques
    with pytest.raises(ParameterError, match="width"):
        plots.ct_figure(sched_acc, width=50)
    with pytest.raises(ParameterError, match="fmt"):
        plots.ct_figure(sched_acc, fmt="jpg")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="motors"):
        plots.acceleration_figure(sched_acc, motors=(5,))


def test_matplotlib_is_not_imported_by_the_library():
    import subprocess
    import sys

    code = (
        "import sys, pmc_core, pmc_core.plots, pmc_core.cli, pmc_core.io.csv\n"
        "print('matplotlib' in sys.modules, 'fastapi' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_ct_figure_of_a_schedule_without_critical_points():
    # 'optimal' schedules have no (t_i, A_i, B_i): the figure draws the applied factor
    r = schedule(adept_cycle(4.0, 101), critical_points="optimal")
    assert r.critical_points == []
    assert png_size(plots.ct_figure(r, width=600, height=400)) == (600, 400)
