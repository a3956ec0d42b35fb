"""A schedule stored and restored (ScheduleResult.to_bytes / from_bytes): every array equal bit
for bit, every scalar equal, and what is computed from it (setpoints, the cam table) the same
bytes as from the result itself; a damaged blob is an error naming ``data``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pmc_core import ParameterError, ScheduleResult, adept_cycle, resample, schedule
from pmc_core.io import to_cam_csv
from pmc_core.motions import adept_gate
from pmc_core.scheduling.archive import pack_arrays, unpack_arrays

CASES = {
    "auto-torque": lambda: schedule(adept_cycle(samples=401)),
    "acceleration": lambda: schedule(adept_cycle(samples=401), basis="acceleration"),
    "table1-wrench": lambda: schedule(
        adept_cycle(2.0, samples=401),
        critical_points=[(0.15, 0.5, 0.15), (0.85, 0.5, 0.15)],
        wrench=[0, 0, 0.5, 0, 0, -30.0],
    ),
    "optimal-jerk": lambda: schedule(
        adept_cycle(samples=301), critical_points="optimal", max_jerk_ratio=2.0
    ),
    "motion": lambda: schedule(adept_gate(1.0, samples=401)),
}


def _equal(a: object, b: object, where: str) -> None:
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.shape == b.shape, where
        assert a.tobytes() == b.tobytes(), f"{where}: not bit for bit"
    elif dataclasses.is_dataclass(a) and not isinstance(a, type):
        for f in dataclasses.fields(a):
            _equal(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), where
        for k in a:
            _equal(a[k], b[k], f"{where}[{k}]")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), where  # type: ignore[arg-type]
        for i, (x, y) in enumerate(zip(a, b, strict=True)):  # type: ignore[call-overload]
            _equal(x, y, f"{where}[{i}]")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


@pytest.mark.parametrize("name", list(CASES))
def test_a_restored_schedule_is_the_schedule_bit_for_bit(name):
    r = CASES[name]()
    q = ScheduleResult.from_bytes(r.to_bytes())
    for f in dataclasses.fields(ScheduleResult):
        if f.name != "trajectory":
            _equal(getattr(r, f.name), getattr(q, f.name), f.name)
    for attr in ("times", "poses", "velocities", "accelerations", "jerks"):
        _equal(getattr(r.trajectory, attr), getattr(q.trajectory, attr), f"trajectory.{attr}")
    assert q.trajectory.params == r.trajectory.params
    assert q.trajectory.analytic == r.trajectory.analytic
    _equal(r.pose_rates, q.pose_rates, "pose_rates")
    _equal(r.original_times, q.original_times, "original_times")
    if r.trajectory.exact_source is not None:  # a motion's exact derivatives come back too
        _equal(r.trajectory.exact_source, q.trajectory.exact_source, "exact_source")
    else:
        assert q.trajectory.exact_source is None


@pytest.mark.parametrize("name", ["auto-torque", "motion"])
def test_setpoints_of_a_restored_schedule_are_the_same_bytes(name):
    r = CASES[name]()
    q = ScheduleResult.from_bytes(r.to_bytes())
    a, b = resample(r, period=0.004), resample(q, period=0.004)
    fields = ["poses", "psi", "psi_dot", "psi_ddot", "torque"]
    assert to_cam_csv(a, fields=fields, decimals=9) == to_cam_csv(b, fields=fields, decimals=9)
    for k in ("times", *fields):
        assert getattr(a, k).tobytes() == getattr(b, k).tobytes(), k


def test_a_shared_array_is_stored_once_and_the_size_is_about_430_bytes_a_sample():
    r = CASES["auto-torque"]()
    assert r.scheduled.psi is r.original.psi  # the same poses: the same motor angles
    data = r.to_bytes()
    _, arrays = unpack_arrays(data)
    assert "scheduled.psi" not in arrays and "original.psi" in arrays
    assert 350 * 401 < len(data) < 450 * 401, len(data)


def test_the_archive_round_trips_floats_exactly_and_refuses_a_damaged_blob():
    x = np.array([[0.1, 1e-300], [np.pi, -0.0]])
    meta, arrays = unpack_arrays(pack_arrays({"v": 0.1 + 0.2, "n": None}, {"x": x}))
    assert meta == {"v": 0.1 + 0.2, "n": None}
    assert arrays["x"].tobytes() == x.tobytes() and not arrays["x"].flags.writeable
    blob = CASES["auto-torque"]().to_bytes()
    for bad, match in (
        (b"nope" + blob, "no magic"),
        (blob[:7] + b"\x09" + blob[8:], "version 9"),
        (blob[: len(blob) // 2], "truncated"),
        (pack_arrays({"format": "Other"}, {}), "not the archive of a ScheduleResult"),
    ):
        with pytest.raises(ParameterError, match=match) as info:
            ScheduleResult.from_bytes(bad)
        assert info.value.field == "data"
