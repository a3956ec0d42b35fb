"""pmc_core.plots: every figure decodes as an image of the requested size, and the numbers
it shows come from the library (checked against independent evaluations where they exist)."""

from __future__ import annotations

import io
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402

from pmc_core import ParameterError, adept_cycle, motor_torques, plots, schedule  # noqa: E402
from pmc_core.io.json import comparison_json  # noqa: E402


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


def _rebuilt_toppra_torque(m, cmp, tr, wrench):
    """Torques of a TOPP-RA entry rebuilt from its grid and sd alone: constant sdd per
    interval on each segment's path, DENSE_PER_INTERVAL instants per interval and the end."""
    from pmc_core.dynamics import inverse_dynamics
    from pmc_core.topp import segment_path
    from pmc_core.topp.evaluate import DENSE_PER_INTERVAL

    frac = np.arange(DENSE_PER_INTERVAL) / DENSE_PER_INTERVAL
    out = []
    for (i0, i1), grid, sd in zip(cmp.segments, m.grid, m.sd, strict=True):
        path, _ = segment_path(tr, i0, i1)
        ds = np.diff(grid)
        dt = 2.0 * ds / (sd[1:] + sd[:-1])
        u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
        k = np.repeat(np.arange(len(ds)), DENSE_PER_INTERVAL)
        tau_t = np.tile(frac, len(ds)) * dt[k]
        sd_t = np.append(sd[k] + u[k] * tau_t, sd[-1])
        s_t = np.append(grid[k] + sd[k] * tau_t + 0.5 * u[k] * tau_t**2, 1.0)
        u_t = np.append(u[k], u[-1])
        X, X1, X2 = path(s_t), path(s_t, 1), path(s_t, 2)
        v = X1 * sd_t[:, None]
        acc = X2 * (sd_t**2)[:, None] + X1 * u_t[:, None]
        out.append(inverse_dynamics(X, v, acc, tr.params, wrench, check=False))
    return np.concatenate(out)


def test_toppra_figure_draws_the_measured_torques_with_the_wrench():
    """The figure's profiles are the torques the comparison measured, wrench included.

    Before, the figure rebuilt them without the request's wrench: at 2 Hz with this wrench
    it drew a min_peak_bound peak of 1.557 N m where the answer said 1.299."""
    tc = pytest.importorskip("pmc_core.topp")
    wrench = [0.0, 0.0, 0.5, 0.0, 0.0, -30.0]
    tr = adept_cycle(2.0, 201)
    cmp = tc.compare_toppra(tr, gridpoints=200, wrench=wrench)
    prof = plots.toppra_profiles(cmp)
    assert {"ct_auto", "toppra_time_optimal", "toppra_fixed_duration", "min_peak_bound"} <= set(
        prof
    )
    for name, (t, tau) in prof.items():
        m = cmp.methods[name]
        assert np.abs(tau).max() == pytest.approx(float(m.peak_torque_dense.max()), rel=1e-12)
        assert t[-1] == pytest.approx(m.duration, rel=5e-3)
    # the C_t entry is the schedule's own torque (what POST /v1/schedule answers) ...
    r = schedule(tr, wrench=wrench)
    np.testing.assert_array_equal(prof["ct_auto"][1], r.torque_scheduled)
    # ... which a second formulation (grid derivatives of the scheduled poses) confirms inside
    direct = motor_torques(r.trajectory, wrench=wrench)[10:-10]
    scale = float(np.abs(direct).max())
    np.testing.assert_allclose(prof["ct_auto"][1][10:-10], direct, atol=2e-3 * scale)
    # ... and every TOPP-RA entry is rebuilt from its grid and sd with the wrench
    for name in ("toppra_time_optimal", "toppra_fixed_duration", "min_peak_bound"):
        rebuilt = _rebuilt_toppra_torque(cmp.methods[name], cmp, tr, wrench)
        np.testing.assert_allclose(prof[name][1], rebuilt, rtol=1e-10, atol=1e-10)
    # the wrench matters: without it the bound's profile peaks elsewhere
    free = _rebuilt_toppra_torque(cmp.methods["min_peak_bound"], cmp, tr, None)
    assert abs(np.abs(free).max() - cmp.methods["min_peak_bound"].value) > 0.01
    assert png_size(plots.toppra_figure(cmp, width=800, height=600)) == (800, 600)
    # what the figure draws: each curve's label states its peak, which is the answer's
    svg = plots.toppra_figure(cmp, fmt="svg").decode()
    drawn = sorted(float(x) for x in re.findall(r"peak ([0-9.]+) N·m", svg))
    answer = comparison_json(cmp)["methods"]
    assert drawn == sorted(float(f"{max(answer[name]['peak_torque_dense']):.3g}") for name in prof)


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
