"""Every script of ``examples/`` runs and prints (or writes) what it claims.

Each ``examples/[0-9][0-9]_*.py`` runs in a subprocess with this interpreter, in a temporary
working directory, with that directory as its output argument; it must exit 0, and a check
per script parses its output (and the files it wrote) and tests the numbers. A new example
needs a check here, and a line in ``examples/README.md``.
"""

from __future__ import annotations

import os
import re
import struct
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
SCRIPTS = sorted(EXAMPLES.glob("[0-9][0-9]_*.py"))
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: Seconds one example may take (each runs in a few seconds on 2 cores).
TIMEOUT = 300
NUM = r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?"


def run_example(script: Path, workdir: Path) -> str:
    """Run ``script`` with ``workdir`` as cwd and output argument; its stdout."""
    env = dict(os.environ)
    # the checkout's library, whether or not the interpreter has the project installed
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), env.get("PYTHONPATH")) if p)
    env["MPLBACKEND"] = "Agg"
    proc = subprocess.run(
        [sys.executable, str(script), str(workdir)],
        cwd=workdir,
        env=env,
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )
    assert proc.returncode == 0, (
        f"{script.name} exited with {proc.returncode}\n"
        f"--- stdout\n{proc.stdout}\n--- stderr\n{proc.stderr}"
    )
    return proc.stdout


def table_rows(out: str, names: tuple[str, ...]) -> dict[str, list[str]]:
    """Whitespace-split rows of a printed table whose first column is one of ``names``."""
    rows = {}
    for line in out.splitlines():
        parts = line.split()
        if parts and parts[0] in names:
            rows[parts[0]] = parts[1:]
    assert set(rows) == set(names), f"rows {sorted(rows)} of {names} in:\n{out}"
    return rows


# --------------------------------------------------------------------------- checks


def check_schedule_adept(out: str, workdir: Path) -> None:
    peaks = re.findall(
        rf"peak (acceleration|torque): ({NUM}) -> ({NUM}) \S+, reduction ({NUM}) %", out
    )
    assert [p[0] for p in peaks] == ["acceleration", "torque"], out
    for _, before, after, reduction in peaks:
        before_, after_, red = float(before), float(after), float(reduction)
        assert red > 0.0 and after_ < before_
        assert red == pytest.approx(100.0 * (1.0 - after_ / before_), abs=0.5)
    # the cycle time is kept, to the printed 12 decimals
    times = re.findall(rf"cycle time: ({NUM}) s", out)
    assert len(times) == 2 and all(float(t) == pytest.approx(1.0, abs=1e-12) for t in times)
    assert len(re.findall(rf"t/T = ({NUM})\s+A = ({NUM})\s+B/T = ({NUM})", out)) >= 2
    assert len(re.findall(rf"Table 1 points, \w+: reduction ({NUM}) %", out)) == 2


def check_csv_log(out: str, workdir: Path) -> None:
    n = int(re.search(r"cycle\.csv \((\d+) samples\)", out).group(1))
    log = np.loadtxt(workdir / "cycle.csv", delimiter=",", skiprows=1)
    assert (workdir / "cycle.csv").read_text().splitlines()[0] == "t,x,y,z,phi"
    assert log.shape == (n, 5)
    assert float(re.search(rf"max pose difference ({NUM})", out).group(1)) < 1e-9
    assert float(re.search(rf"reduction ({NUM}) %", out).group(1)) > 0.0
    # the scheduled file (SI): the same poses as the log (mm, deg), new time steps, same T
    sched = np.loadtxt(workdir / "scheduled.csv", delimiter=",", skiprows=1)
    assert sched.shape == log.shape
    np.testing.assert_allclose(sched[:, 1:4] * 1e3, log[:, 1:4], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(np.degrees(sched[:, 4]), log[:, 4], rtol=1e-12, atol=1e-9)
    steps = np.diff(sched[:, 0])
    assert (steps > 0).all() and steps.max() > 1.01 * steps.min()
    assert sched[-1, 0] - sched[0, 0] == pytest.approx(log[-1, 0] - log[0, 0], rel=1e-12)
    assert "same poses True" in out
    assert re.search(r"error, as expected: .*bad\.csv line 3: ", out), out


def check_compare_toppra(out: str, workdir: Path) -> None:
    methods = ("ct_auto", "toppra_time_optimal", "toppra_fixed_duration", "min_peak_bound")
    rows = table_rows(out, methods)
    assert all(r[0] == "ok" for r in rows.values()), rows
    T = float(re.search(rf"cycle time ({NUM}) s", out).group(1))
    duration = {m: float(r[1]) for m, r in rows.items()}
    peak = {m: float(r[2]) for m, r in rows.items()}
    bound = float(re.search(rf"bound: ({NUM}) N\*m", out).group(1))
    assert bound == pytest.approx(peak["min_peak_bound"], rel=1e-3) and bound > 0.0
    # the bound's own re-timing reaches it: densely a little above (the grid relaxation)
    dense = float(re.search(rf"bound re-timing, dense peak: ({NUM}) N\*m", out).group(1))
    assert bound <= dense <= 1.1 * bound
    # the bound is the lowest peak any re-timing at T can have: C_t and TOPP-RA at T are above
    assert peak["ct_auto"] >= bound and peak["toppra_fixed_duration"] >= bound
    assert duration["ct_auto"] == pytest.approx(T, rel=1e-6)
    assert duration["toppra_fixed_duration"] == pytest.approx(T, rel=1e-6)
    assert duration["toppra_time_optimal"] < T
    ratio = float(re.search(rf"peak / bound = ({NUM})", out).group(1))
    assert ratio == pytest.approx(peak["ct_auto"] / bound, rel=1e-3) and ratio >= 1.0


def check_optimal_ct(out: str, workdir: Path) -> None:
    assert re.search(r"optimal_schedule: status (optimal|improved)\b", out), out
    peaks = dict(re.findall(rf"(auto|optimal)\s+peak torque ({NUM}) N\*m, reduction", out))
    reductions = re.findall(rf"peak torque {NUM} N\*m, reduction ({NUM}) %", out)
    assert len(peaks) == 2 and len(reductions) == 2
    assert float(peaks["optimal"]) < float(peaks["auto"])
    assert all(float(r) > 0.0 for r in reductions)
    kept = float(re.search(rf"optimal cycle time kept: ({NUM}) s", out).group(1))
    assert kept == pytest.approx(1.0, abs=1e-12)
    rows = table_rows(out, ("unscheduled", "ct_auto", "ct_optimal", "toppra_time_optimal"))
    assert all(r[0] == "ok" for r in rows.values()), rows
    T = {m: float(r[1]) for m, r in rows.items()}
    assert all(0.0 < t < 1.0 for t in T.values())  # the 1 Hz cycle can run faster
    assert T["ct_optimal"] < T["unscheduled"]
    # TOPP-RA's time-optimal duration is the limit of any re-timing (1 %: grid relaxation)
    assert T["toppra_time_optimal"] <= 1.01 * T["ct_optimal"]


def check_closed_loop(out: str, workdir: Path) -> None:
    assert "all in the left half-plane: True" in out
    residual = float(re.search(rf"CARE residual ({NUM})", out).group(1))
    assert residual < 1e-9
    rows = table_rows(out, ("PID", "LQR", "LQR+VS"))
    assert all(r[0] == "ok" for r in rows.values()), rows
    torque = {k: float(r[1]) for k, r in rows.items()}
    pos = {k: float(r[2]) for k, r in rows.items()}
    rot = {k: float(r[3]) for k, r in rows.items()}
    # the paper's section 5.1 at 4 Hz: LQR tracks far better than PID, and velocity
    # scheduling lowers the peak torque of the LQR
    assert pos["LQR"] < 0.1 * pos["PID"] and rot["LQR"] < 0.1 * rot["PID"]
    assert torque["LQR+VS"] < torque["LQR"]


def check_figures(out: str, workdir: Path) -> None:
    wrote = re.findall(r"wrote (\S+\.png) \((\d+) bytes\)", out)
    assert len(wrote) >= 8, out
    for name, size in wrote:
        path = Path(name)
        assert path.parent == workdir, f"{path} is not in the output directory {workdir}"
        data = path.read_bytes()
        assert data[:8] == PNG_SIGNATURE, f"{path} is not a PNG"
        assert len(data) == int(size) and len(data) > 5000
        assert data[12:16] == b"IHDR"
        assert struct.unpack(">II", data[16:24]) == (900, 600), f"{path}: size"
    assert sorted(p.name for p in workdir.glob("*.png")) == sorted(Path(n).name for n, _ in wrote)


def check_pick_place(out: str, workdir: Path) -> None:
    n = int(re.search(r"gate cycle: (\d+) samples, T = 1 s, analytic True", out).group(1))
    assert n == 1001
    assert "at B at T/2: True; traverse 25.000 mm above A" in out
    before, after, red = (float(v) for v in re.search(
        rf"peak torque: ({NUM}) -> ({NUM}) N\*m, reduction ({NUM}) %", out).groups())  # fmt: skip
    assert after < before and red == pytest.approx(100.0 * (1.0 - after / before), abs=0.01)
    assert float(re.search(rf"cycle time kept: ({NUM}) s", out).group(1)) == pytest.approx(1.0)
    assert "within the motor limits: True" in out
    ticks, size = (int(v) for v in re.search(r"cam table at 4 ms: (\d+) ticks, (\d+) bytes",
                                             out).groups())  # fmt: skip
    assert ticks == 251  # 1 s at 4 ms, both ends
    cam = workdir / "cam.csv"
    assert cam.stat().st_size == size
    table = np.loadtxt(cam, delimiter=",", comments="#", skiprows=5)
    assert table.shape == (ticks, 13)
    np.testing.assert_allclose(np.diff(table[:, 0]), 0.004, atol=1e-6)
    assert np.abs(table[[0, -1], 5:9]).max() == 0.0  # at rest at both ends
    assert np.abs(table[125, 5:9]).max() < 1e-4 * np.abs(table[:, 5:9]).max()  # and at B


def check_pick_place_http(out: str, workdir: Path) -> None:
    size = int(re.search(r"request: (\d+) bytes", out).group(1))
    assert size == (workdir / "pick_place.json").stat().st_size and size < 1024
    before, after, red = (float(v) for v in re.search(
        rf"peak torque: ({NUM}) -> ({NUM}) N\*m, reduction ({NUM}) %", out).groups())  # fmt: skip
    assert after < before and red == pytest.approx(100.0 * (1.0 - after / before), abs=0.01)
    assert "motion echoed in meta: pick_place" in out
    ticks, nbytes = (int(v) for v in re.search(r"cam table: (\d+) ticks, (\d+) bytes",
                                               out).groups())  # fmt: skip
    assert ticks == 251 and (workdir / "cam.csv").stat().st_size == nbytes
    lines = [x for x in (workdir / "cam.csv").read_text().splitlines() if not x.startswith("#")]
    assert lines[0] == "t,psi1,psi2,psi3,psi4,psi_dot1,psi_dot2,psi_dot3,psi_dot4"
    table = np.loadtxt(lines[1:], delimiter=",")
    assert table.shape == (ticks, 9)
    np.testing.assert_allclose(np.diff(table[:, 0]), 0.004, atol=1e-6)
    assert np.abs(table[[0, -1], 5:9]).max() == 0.0  # at rest at both ends (deg/s)


CHECKS: dict[str, Callable[[str, Path], None]] = {
    "01_schedule_adept": check_schedule_adept,
    "02_csv_log": check_csv_log,
    "03_compare_toppra": check_compare_toppra,
    "04_optimal_ct": check_optimal_ct,
    "05_closed_loop": check_closed_loop,
    "06_figures": check_figures,
    "07_pick_place": check_pick_place,
    "08_pick_place_http": check_pick_place_http,
}


# --------------------------------------------------------------------------- tests


def test_there_are_examples():
    assert len(SCRIPTS) >= 6, f"examples missing in {EXAMPLES}"


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_example_runs_and_prints_what_it_claims(script: Path, tmp_path: Path):
    check = CHECKS.get(script.stem)
    assert check is not None, f"{script.name}: add a check of its output to CHECKS"
    out = run_example(script, tmp_path)
    check(out, tmp_path)


def test_readme_lists_every_example():
    readme = (EXAMPLES / "README.md").read_text(encoding="utf-8")
    listed = set(re.findall(r"`(\d\d_\w+\.py)`", readme))
    assert listed == {s.name for s in SCRIPTS}


def test_every_check_has_its_example():
    assert set(CHECKS) == {s.stem for s in SCRIPTS}
