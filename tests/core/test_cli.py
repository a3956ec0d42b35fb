"""The ``pmc`` CLI and the CSV format: round trips against the library, clean errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pmc_core import adept_cycle, schedule
from pmc_core.cli import Progress, main
from pmc_core.io.csv import CsvError, csv_trajectory, parse_csv, to_csv

N = 201


@pytest.fixture
def cycle_csv(tmp_path: Path) -> Path:
    p = tmp_path / "cycle.csv"
    assert main(["-q", "adept", "--frequency", "2", "--samples", str(N), "-o", str(p)]) == 0
    return p


def _lines(path: Path) -> list[str]:
    return path.read_text().splitlines()


def _error(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err  # one line, no traceback
    assert err[0].startswith("pmc: error: ")
    return err[0]


# --------------------------------------------------------------------------- round trips


def test_adept_csv_is_the_library_cycle(cycle_csv):
    assert _lines(cycle_csv)[0] == "t,x,y,z,phi"
    times, poses, lines = parse_csv(cycle_csv.read_text())
    ref = adept_cycle(2.0, N)
    np.testing.assert_array_equal(times, ref.times)  # repr precision: exact
    np.testing.assert_array_equal(poses, ref.poses)
    assert lines[0] == 2 and lines[-1] == N + 1


@pytest.mark.parametrize("basis", ["torque", "acceleration"])
def test_schedule_round_trip_equals_the_library(tmp_path, cycle_csv, basis):
    out = tmp_path / "result.json"
    assert (
        main(
            ["-q", "schedule", str(cycle_csv), "--points", "auto", "--basis", basis, "-o", str(out)]
        )
        == 0
    )
    got = json.loads(out.read_text())
    ref = schedule(
        adept_cycle(2.0, N), critical_points="auto", basis=basis
    )  # not through the CSV reader
    np.testing.assert_allclose(got["times"], ref.times, rtol=0, atol=1e-15)
    np.testing.assert_allclose(got["ct"], ref.ct, rtol=1e-14)
    assert [(p["t"], p["A"], p["B"]) for p in got["critical_points"]] == ref.critical_points
    np.testing.assert_allclose(got["joints"]["psi_ddot"], ref.scheduled.psi_ddot, rtol=1e-12)
    for key in ref.peaks:
        np.testing.assert_allclose(got["peaks"][key]["scheduled"], ref.peaks[key].scheduled)
        assert got["peaks"][key]["reduction"] == pytest.approx(ref.peaks[key].reduction)
    if basis == "torque":
        np.testing.assert_allclose(got["torque"], ref.torque_scheduled, rtol=1e-12, atol=1e-15)
    else:
        assert got["torque"] is None
    assert got["limits"]["scheduled"]["ok"] == ref.limits.scheduled.ok


def test_units_flags_read_mm_and_degrees(tmp_path):
    p = tmp_path / "mm.csv"
    assert (
        main(
            [
                "-q",
                "adept",
                "--samples",
                str(N),
                "--length-unit",
                "mm",
                "--angle-unit",
                "deg",
                "-o",
                str(p),
            ]
        )
        == 0
    )
    row = [float(v) for v in _lines(p)[-1].split(",")]
    assert row[1] == pytest.approx(150.0) and row[4] == pytest.approx(0.0, abs=1e-9)
    mid = [float(v) for v in _lines(p)[1 + N // 2].split(",")]
    assert mid[4] == pytest.approx(-180.0)  # the 180 degree turn, in degrees
    out = tmp_path / "r.json"
    assert (
        main(
            [
                "-q",
                "schedule",
                str(p),
                "--length-unit",
                "mm",
                "--angle-unit",
                "deg",
                "--basis",
                "acceleration",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    ref = schedule(adept_cycle(1.0, N), critical_points="auto", basis="acceleration")
    np.testing.assert_allclose(json.loads(out.read_text())["ct"], ref.ct, rtol=1e-9)


def test_json_in_and_given_points(tmp_path):
    tr = adept_cycle(1.0, N)
    body = {
        "trajectory": {
            "times": tr.times.tolist(),
            "poses": (tr.poses * [1e3, 1e3, 1e3, 1]).tolist(),
        },
        "units": {"length": "mm"},
    }
    src = tmp_path / "body.json"
    src.write_text(json.dumps(body))
    out = tmp_path / "r.json"
    assert (
        main(
            [
                "-q",
                "schedule",
                str(src),
                "--points",
                "table1",
                "--basis",
                "acceleration",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    from pmc_core import TABLE1_POINTS

    ref = schedule(tr, critical_points=TABLE1_POINTS, basis="acceleration")
    got = json.loads(out.read_text())
    np.testing.assert_allclose(got["times"], ref.times, atol=1e-12)
    assert (
        main(
            [
                "-q",
                "schedule",
                str(src),
                "--points",
                "0.15,0.5,0.15;0.85,0.5,0.15",
                "--basis",
                "acceleration",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    assert len(json.loads(out.read_text())["critical_points"]) == 2


def test_schedule_plot_and_summary(tmp_path, cycle_csv, capsys):
    pytest.importorskip("matplotlib")
    fig = tmp_path / "fig.svg"
    assert (
        main(["schedule", str(cycle_csv), "--plot", str(fig), "--width", "800", "--height", "500"])
        == 0
    )
    out = capsys.readouterr()
    assert "peak torque" in out.out and "critical points" in out.out
    assert f"wrote {fig}" in out.err
    assert b'width="800px" height="500px"' in fig.read_bytes()[:600]


# --------------------------------------------------------------------------- bad input


def _write_bad(cycle_csv: Path, line: int, new: str) -> Path:
    rows = _lines(cycle_csv)
    rows[line - 1] = new.format(t=rows[line - 1].split(",")[0])
    cycle_csv.write_text("\n".join(rows) + "\n")
    return cycle_csv


@pytest.mark.parametrize(
    "line,new,expect",
    [
        (1, "time,x,y,z,phi", "line 1: expected the header"),
        (7, "0.1,0.2,0.3", "line 7: expected 5 values"),
        (9, "0.02,abc,0.3,-0.45,0", "line 9: column x: 'abc' is not a number"),
        (12, "0.02,0.15,0.36,-0.45,nan", "line 12: column phi"),
        (20, "0.0,0.15,0.36,-0.45,0", "line 20: column t: times must be strictly increasing"),
        (30, "{t},-0.15,0.36,-0.45,0", "line 30: poses[28], limb 2: outside_quadrant"),
        (40, "{t},0.15,0.36,-2.45,0", "line 40: poses[38], limb 1: unreachable"),
    ],
)
def test_bad_csv_gives_one_line_with_the_line_number(cycle_csv, capsys, line, new, expect):
    bad = _write_bad(cycle_csv, line, new)
    assert main(["schedule", str(bad)]) == 2
    msg = _error(capsys)
    assert f"{bad} {expect}" in msg


def test_bad_csv_in_a_subprocess_exit_code_and_no_traceback(cycle_csv):
    bad = _write_bad(cycle_csv, 7, "0.03,0.15,0.36,-0.45")
    proc = subprocess.run(
        [sys.executable, "-m", "pmc_core.cli", "schedule", str(bad)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    expect = f"pmc: error: {bad} line 7: expected 5 values (t,x,y,z,phi), found 4"
    assert proc.stderr.strip() == expect


def test_other_bad_input(tmp_path, capsys):
    assert main(["schedule", str(tmp_path / "missing.csv")]) == 2
    assert "no such file" in _error(capsys)
    few = tmp_path / "few.csv"
    few.write_text(to_csv(adept_cycle(samples=5).times[:3], adept_cycle(samples=5).poses[:3]))
    assert main(["schedule", str(few)]) == 2
    assert "line 4: times: at least 5 samples" in _error(capsys)
    empty = tmp_path / "empty.csv"
    empty.write_text("# only a comment\n")
    assert main(["schedule", str(empty)]) == 2
    assert "empty file" in _error(capsys)
    assert main(["adept", "--frequency", "-1"]) == 2
    assert "frequency" in _error(capsys)
    body = tmp_path / "b.json"
    body.write_text("{not json")
    assert main(["schedule", str(body)]) == 2
    assert "line 1: invalid JSON" in _error(capsys)
    ok = tmp_path / "ok.csv"
    ok.write_text(to_csv(adept_cycle(samples=N).times, adept_cycle(samples=N).poses))
    assert main(["schedule", str(ok), "--points", "0.5,oops"]) == 2
    assert "--points" in _error(capsys)
    assert main(["schedule", str(ok), "--points", "0.5,-2,0.1", "--basis", "acceleration"]) == 2
    assert "critical_points[0].A" in _error(capsys)


def test_csv_comments_blank_lines_and_bom():
    tr = adept_cycle(samples=11)
    text = "\ufeff# exported by a PLC\n" + to_csv(tr.times, tr.poses).replace("\n", "\n\n", 3)
    got = csv_trajectory(text)
    np.testing.assert_array_equal(got.poses, tr.poses)
    with pytest.raises(CsvError) as ei:
        csv_trajectory(text.replace("0.1,", "0.1x,", 1), source="plc.csv")
    assert ei.value.line is not None and str(ei.value).startswith(f"plc.csv line {ei.value.line}:")
    assert ei.value.to_detail()["line"] == ei.value.line


# --------------------------------------------------------------------------- other commands


def test_simulate_and_compare(tmp_path, capsys, cycle_csv):
    pytest.importorskip("pmc_core.control.closed_loop")
    out = tmp_path / "sim.json"
    assert (
        main(
            [
                "simulate",
                "--controller",
                "lqr",
                "--frequency",
                "4",
                "--samples",
                "201",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    sim = json.loads(out.read_text())  # the answer of POST /v1/simulate
    assert sim["summary"]["status"] == "ok" and len(sim["summary"]["max_torque"]) == 4
    assert len(sim["series"]["time"]) == sim["summary"]["samples"]
    assert "lqr at 4 Hz: ok" in capsys.readouterr().out
    pytest.importorskip("pmc_core.topp")
    assert main(["compare", str(cycle_csv), "--gridpoints", "200"]) == 0
    text = capsys.readouterr().out
    assert "toppra_time_optimal" in text and "min_peak_bound" in text


def test_progress_bar_lines_when_not_a_tty(capsys):
    import io

    buf = io.StringIO()
    bar = Progress(3, "sweep", stream=buf)
    for k in range(3):
        bar.step(f"run {k}")
    lines = buf.getvalue().splitlines()
    assert len(lines) == 3 and lines[-1].startswith("sweep [" + "#" * 24 + "] 3/3")
    quiet = io.StringIO()
    Progress(3, "x", enabled=False, stream=quiet).step()
    assert quiet.getvalue() == ""


def test_figures_writes_every_paper_figure(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    from PIL import Image

    from pmc_core.plots import PAPER_FIGURES

    out = tmp_path / "figs"
    rc = main(
        [
            "figures",
            str(out),
            "--samples",
            "201",
            "--width",
            "600",
            "--height",
            "400",
            "--frequencies",
            "4",
        ]
    )
    err = capsys.readouterr().err
    assert rc == 0, err
    assert "figures [" in err  # the progress bar, on stderr
    for name in PAPER_FIGURES:
        with Image.open(out / f"{name}.png") as img:
            img.load()
            assert img.size == (600, 400)


def test_python_m_pmc_core_prints_the_summary_and_starts_no_server():
    """The library's entry point never starts the service (that is ``python -m app``)."""
    proc = subprocess.run(
        [sys.executable, "-m", "pmc_core"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0] == "Adept cycle, 1 Hz, N = 1001"
    ref = schedule(adept_cycle(), basis="torque").peaks["torque"]
    assert f"({100 * ref.reduction:.1f} % lower)" in lines[1]
    assert "python -m app" in proc.stdout


# --------------------------------------------------------------------------- cam table


def test_schedule_writes_the_cam_table_of_resample(tmp_path, cycle_csv):
    from pmc_core import resample
    from pmc_core.io import csv_trajectory

    out = tmp_path / "cam.csv"
    args = ["-q", "schedule", str(cycle_csv), "--period", "0.001", "--csv", str(out)]
    assert main(args) == 0
    lines = _lines(out)
    header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    assert lines[header] == ",".join(
        ["t"] + [f"{f}{i}" for f in ("psi", "psi_dot", "torque") for i in range(1, 5)]
    )
    assert any("units: t s; psi rad; psi_dot rad/s; torque N*m" in c for c in lines[:header])
    table = np.loadtxt(out, delimiter=",", comments="#", skiprows=header + 1)
    ref = resample(
        schedule(csv_trajectory(cycle_csv.read_text()), critical_points="auto"), period=0.001
    )
    assert table.shape == (501, 13)  # 2 Hz: T = 0.5 s, both ends
    np.testing.assert_array_equal(table[:, 0], ref.times)
    np.testing.assert_array_equal(table[:, 1:5], ref.psi)
    np.testing.assert_array_equal(table[:, 9:13], ref.torque)
    # --samples, another field, rounding (--angle-unit applies to the input too)
    args = ["-q", "schedule", str(cycle_csv), "--samples", "11", "--csv", str(out)]
    assert main([*args, "--fields", "psi_ddot", "--decimals", "3"]) == 0
    table = np.loadtxt(out, delimiter=",", comments="#", skiprows=5)
    np.testing.assert_array_equal(table[:, 1:], np.round(ref.psi_ddot[::50], 3))


def test_schedule_takes_a_motor_axis_log(tmp_path, cycle_csv, capsys):
    from pmc_core import inverse_kinematics

    tr = csv_trajectory(cycle_csv.read_text())
    motors = tmp_path / "motors.csv"
    rows = np.column_stack([tr.times, inverse_kinematics(tr.poses)])
    motors.write_text(
        "t,psi1,psi2,psi3,psi4\n" + "\n".join(",".join(map(repr, r)) for r in rows.tolist())
    )
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["-q", "schedule", str(cycle_csv), "-o", str(a)]) == 0
    assert main(["-q", "schedule", str(motors), "--motors", "-o", str(b)]) == 0
    ja, jb = json.loads(a.read_text()), json.loads(b.read_text())
    np.testing.assert_allclose(jb["times"], ja["times"], rtol=0, atol=1e-9)


def test_cam_table_options_are_checked(tmp_path, cycle_csv, capsys):
    out = tmp_path / "cam.csv"
    assert main(["-q", "schedule", str(cycle_csv), "--csv", str(out)]) == 2
    assert "--csv needs --period or --samples" in _error(capsys)
    assert main(["-q", "schedule", str(cycle_csv), "--period", "0.0007", "--csv", str(out)]) == 2
    assert "period: 0.0007 s does not divide the duration 0.5 s" in _error(capsys)
    args = ["-q", "schedule", str(cycle_csv), "--period", "0.001", "--csv", str(out)]
    assert main([*args, "--fields", "psi,speed"]) == 2
    assert "fields: 'speed' is not one of" in _error(capsys)


def _log_csv(path, params, deg=False, noise=0.0):
    """A motor log of the excitation motion with the torques of robot ``params``."""
    from pmc_core import excitation_trajectory, motor_torques

    tr = excitation_trajectory(6.0, period=2e-3)
    tau = motor_torques(tr, params=params)
    tau = tau + noise * np.random.default_rng(0).normal(size=tau.shape)
    psi = np.degrees(tr.joints.psi) if deg else tr.joints.psi
    lines = ["t,psi1,psi2,psi3,psi4,tau1,tau2,tau3,tau4"]
    rows = zip(tr.times, psi, tau, strict=True)
    lines += [",".join(f"{v:.17g}" for v in (t, *p, *q)) for t, p, q in rows]
    path.write_text("\n".join(lines) + "\n")
    return tr


def test_identify_writes_the_report_and_a_robot_profile_body(tmp_path, capsys):
    from pmc_core import PMCParameters, base_parameters

    truth = PMCParameters(m_pm=2.0, b_motor=3e-4, payload=0.5)
    log = tmp_path / "log.csv"
    _log_csv(log, truth, deg=True)
    out = tmp_path / "id.json"
    argv = ["identify", str(log), "--robot", "cell-7", "--robot", "payload=0.5"]
    assert main([*argv, "--angle-unit", "deg", "-o", str(out), "-q"]) == 0
    body = json.loads(out.read_text())
    rep = body["identification"]
    for k, v in base_parameters(truth).items():
        assert rep["base"][k]["value"] == pytest.approx(v, rel=1e-2), k
    assert body["robot"]["name"] == "cell-7" and body["robot"]["put"] == "/v1/robots/cell-7"
    put = body["robot"]["body"]
    assert put["description"].startswith("identified from log.csv")
    assert put["parameters"]["payload"] == 0.5  # the prior's, kept
    assert put["parameters"]["m_pm"] == pytest.approx(2.0, rel=1e-2)
    assert "tau_max" not in put["parameters"]  # only what differs from the defaults
    assert set(rep["unidentifiable"]) >= {"I_arm", "m_nut", "payload"}
    # --name wins over a bare --robot; without a name the body is still there
    assert main(["identify", str(log), "--angle-unit", "deg", "--name", "x.y", "-q"]) == 0
    assert json.loads(capsys.readouterr().out)["robot"]["name"] == "x.y"


def test_identify_bad_log_names_the_line(tmp_path, capsys):
    from pmc_core import PMCParameters

    log = tmp_path / "log.csv"
    _log_csv(log, PMCParameters())
    lines = log.read_text().splitlines()
    lines[41] = lines[41].replace(lines[41].split(",")[3], "nan", 1)
    log.write_text("\n".join(lines))
    assert main(["identify", str(log)]) == 2
    assert "log.csv line 42: column psi3: 'nan' is not finite" in capsys.readouterr().err
    _log_csv(log, PMCParameters())
    lines = log.read_text().splitlines()
    t, rest = lines[101].split(",", 1)
    lines[101] = f"{float(t) + 1e-3!r},{rest}"  # one step of 3 ms among 2 ms ones
    log.write_text("\n".join(lines))
    assert main(["identify", str(log)]) == 2
    assert "log.csv line 102: times[100]" in capsys.readouterr().err
    assert main(["identify", str(log), "--robot", "a", "--robot", "b"]) == 2
    assert main(["identify", str(log), "--name", "bad name"]) == 2


# --------------------------------------------------------------------------- motions from points


GATE_MM = ["150,362.13203435596427,-450,0", "362.13203435596427,150,-450,-180"]
GATE_FLAGS = ["--length-unit", "mm", "--angle-unit", "deg"]


def test_pick_place_cam_table_is_the_library_motion(tmp_path):
    from pmc_core import pick_place, resample

    out = tmp_path / "cam.csv"
    args = ["-q", "schedule", "--pick-place", *GATE_MM, "--lift", "25", "--cycle-time", "0.5"]
    assert main([*args, *GATE_FLAGS, "--period", "0.004", "--csv", str(out)]) == 0
    lines = _lines(out)
    header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    table = np.loadtxt(out, delimiter=",", comments="#", skiprows=header + 1)
    A = [0.150, 0.150 + 0.300 / np.sqrt(2), -0.450, 0.0]
    B = [0.150 + 0.300 / np.sqrt(2), 0.150, -0.450, -np.pi]
    ref = resample(schedule(pick_place(A, B, lift=0.025, cycle_time=0.5)), period=0.004)
    assert table.shape == (126, 13)  # 0.5 s at 4 ms, both ends
    np.testing.assert_allclose(table[:, 0], ref.times, rtol=0, atol=1e-15)
    np.testing.assert_allclose(table[:, 1:5], np.degrees(ref.psi), rtol=1e-12)
    np.testing.assert_allclose(
        table[:, 9:13], ref.torque, rtol=0, atol=1e-9 * np.abs(ref.torque).max()
    )
    # the other options reach the library: septic, round trip, blend, end lift, samples
    res = tmp_path / "r.json"
    more = ["--law", "septic", "--round-trip", "--blend", "10", "--end-lift", "30"]
    assert main([*args, *GATE_FLAGS, *more, "--motion-samples", "401", "-o", str(res)]) == 0
    got = json.loads(res.read_text())
    motion = pick_place(A, B, lift=0.025, end_lift=0.030, blend=0.010, law="septic",
                        round_trip=True, cycle_time=0.5, samples=401)  # fmt: skip
    ref = schedule(motion)
    assert len(got["times"]) == 401
    np.testing.assert_allclose(got["times"], ref.times, rtol=0, atol=1e-15)
    np.testing.assert_allclose(motion.poses[200], B, atol=1e-15)  # at END at T/2
    # the 30 mm descent from a 25 mm lift: the traverse rises 5 mm towards END
    assert -0.425 < motion.poses[:, 2].max() < -0.420


def test_waypoints_file_with_comments_and_per_corner_blends(tmp_path):
    from pmc_core import waypoints

    pts = np.array([[150.0, 362.0, -450.0, 0.0], [150.0, 362.0, -420.0, 0.0],
                    [360.0, 150.0, -420.0, -90.0], [360.0, 150.0, -450.0, -180.0]])  # fmt: skip
    f = tmp_path / "wp.csv"
    body = "\n".join(",".join(map(repr, p)) for p in pts.tolist())
    f.write_text("\ufeff# a gate (mm, degrees)\nx,y,z,phi\n\n" + body + "\n")
    res = tmp_path / "r.json"
    args = ["-q", "schedule", "--waypoints", str(f), "--blend", "10,12", "--cycle-time", "0.6"]
    assert main([*args, *GATE_FLAGS, "-o", str(res)]) == 0
    si = pts * [1e-3, 1e-3, 1e-3, np.pi / 180]
    ref = schedule(waypoints(si, blend=[0.010, 0.012], cycle_time=0.6))
    got = json.loads(res.read_text())
    np.testing.assert_allclose(got["times"], ref.times, rtol=0, atol=1e-15)
    np.testing.assert_allclose(got["joints"]["psi_ddot"], ref.scheduled.psi_ddot, rtol=1e-10)


@pytest.mark.parametrize(
    "extra,expect",
    [
        (["--lift", "-1"], "--lift: lift: must be a finite length >= 0"),
        (["--lift", "25", "--blend", "20"], "--blend: blend: 0.02 m does not fit at the top of"),
        (["--lift", "25", "--blend", "5,5"], "--blend '5,5': expected a number"),
        (["--lift", "25", "--motion-samples", "3"], "--motion-samples: samples: must be an"),
        (["--lift", "600"], "--pick-place: path["),
        ([], "--lift: required with --pick-place"),
    ],
)
def test_pick_place_errors_name_the_option(capsys, extra, expect):
    argv = ["schedule", "--pick-place", *GATE_MM, *GATE_FLAGS, "--cycle-time", "1", *extra]
    assert main(argv) == 2
    assert expect in _error(capsys)
    # both sources at once: argparse's own usage error, exit 2 too
    with pytest.raises(SystemExit) as info:
        main([*argv, "--waypoints", "x.csv"])
    assert info.value.code == 2
    assert "not allowed with argument --pick-place" in capsys.readouterr().err


def test_motion_options_are_checked(tmp_path, capsys, cycle_csv):
    f = tmp_path / "wp.csv"
    f.write_text("x,y,z,phi\n150,362,-450,0\n\n150,362,-450,90\n")
    args = ["schedule", "--waypoints", str(f), *GATE_FLAGS, "--cycle-time", "1"]
    assert main(args) == 2
    assert f"{f} line 4: points[1]: at the position of points[0]" in _error(capsys)
    f.write_text("x,y,phi\n")
    assert main(args) == 2
    assert "line 1: expected the header 'x,y,z,phi'" in _error(capsys)
    assert main([*args[:-2]]) == 2
    assert "--cycle-time: required with --waypoints" in _error(capsys)
    assert main([*args, "--round-trip"]) == 2
    assert "--round-trip: applies to --pick-place" in _error(capsys)
    assert main(["schedule", str(cycle_csv), "--lift", "25"]) == 2
    assert "--lift: applies to --pick-place or --waypoints" in _error(capsys)
    assert main(["schedule", str(cycle_csv), "--pick-place", *GATE_MM, "--lift", "1"]) == 2
    assert "not both" in _error(capsys)
    assert main(["schedule"]) == 2
    assert "give a trajectory file" in _error(capsys)
    assert (
        main(["schedule", "--pick-place", "1,2", GATE_MM[1], "--lift", "1", "--cycle-time", "1"])
        == 2
    )
    assert "--pick-place START '1,2': expected x,y,z,phi" in _error(capsys)


@pytest.mark.parametrize(
    "text,expect",
    [
        ("x,y,z\n1,2,3\n", "line 1: expected the header 'x,y,z,phi'"),
        ("x,y,z,phi\n1,2,3\n", "line 2: expected 4 values (x,y,z,phi), found 3"),
        ("# c\nx,y,z,phi\n1,2,abc,0\n", "line 3: column z: 'abc' is not a number"),
        ("x,y,z,phi\n1,2,3,inf\n", "line 2: column phi: 'inf' is not finite"),
        ("# nothing\n", "line 1: empty file"),
    ],
)
def test_points_csv_errors_name_the_line(text, expect):
    from pmc_core.io.points import parse_points_csv

    with pytest.raises(CsvError, match=expect.replace("(", r"\(").replace(")", r"\)")):
        parse_points_csv(text, source="wp.csv")
    pts, lines = parse_points_csv("\ufeffX,Y,Z,PHI\n# c\n\n150,300,-450,90\n", length_unit="mm",
                                  angle_unit="deg")  # fmt: skip
    np.testing.assert_allclose(pts, [[0.15, 0.3, -0.45, np.pi / 2]], rtol=1e-15)
    assert lines.tolist() == [4]
