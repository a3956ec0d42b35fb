"""``POST /v1/schedule`` for a PLC: ``output`` (fixed-period setpoints, pages), the cam table
(``Accept: text/csv``), ``include=setpoints``, motor-axis input, ``axis_limits`` and the
assembly-mode / parallel-singularity rejections.

The truths are independent of the service: the library called directly
(:func:`pmc_core.resample` of :func:`pmc_core.schedule` of the same trajectory), the whole
answer for its pages, the JSON answer for the CSV one, the pose input for the motor input,
and numpy's ``argmax`` of the library's setpoints for where a limit is first exceeded.
"""

from __future__ import annotations

import io
import json
from typing import Any

import numpy as np
import pytest

from app.schemas.setpoints import Output, SetpointField
from pmc_core import (
    FOREARM_SIN_MIN,
    PoseTrajectory,
    adept_cycle,
    inverse_kinematics,
    resample,
    schedule,
)
from pmc_core.io.csv import parse_motor_csv
from pmc_core.io.setpoints import DEFAULT_SETPOINT_FIELDS, MAX_DECIMALS, SETPOINT_FIELDS

from .helpers import UNSTABLE_META, adept_body, check_error, post_json

N = 201  # samples of the Adept cycle (T = 1 s): quick, and 4 ms ticks fall between samples


@pytest.fixture(scope="module")
def cycle() -> Any:
    return adept_cycle(samples=N)


@pytest.fixture
def small() -> dict[str, Any]:
    return adept_body(N)


def _sp(r: Any) -> dict[str, Any]:
    assert r.status_code == 200, r.text
    return r.json()["setpoints"]


def _cam(text: str) -> tuple[list[str], list[str], np.ndarray]:
    """The table's own comment lines (not ``meta``'s), header and the numbers of a cam
    table."""
    lines = text.splitlines()
    comments = [ln for ln in lines if ln.startswith("#") and not ln.startswith("# meta.")]
    rest = [ln for ln in lines if not ln.startswith("#")]
    data = np.loadtxt(io.StringIO("\n".join(rest[1:])), delimiter=",", ndmin=2)
    return comments, rest[0].split(","), data


# --- the defaults are the library's ---------------------------------------------------------


def test_output_defaults_and_fields_are_the_library_s():
    assert SetpointField.__args__ == SETPOINT_FIELDS  # type: ignore[attr-defined]
    out = Output(period=0.004)
    assert tuple(out.fields) == DEFAULT_SETPOINT_FIELDS
    assert out.offset == 0 and out.limit is None and out.decimals is None
    assert Output.model_json_schema()["properties"]["decimals"]["anyOf"][0]["maximum"] == (
        MAX_DECIMALS
    )


def test_forearm_sin_min_default_is_the_library_s(client):
    schemas = client.get("/openapi.json").json()["components"]["schemas"]
    for name in ("ScheduleRequest", "CompareToppraRequest", "MinimumCycleTimeRequest"):
        assert schemas[name]["properties"]["forearm_sin_min"]["default"] == FOREARM_SIN_MIN


# --- setpoints against the library ------------------------------------------------------------


def test_setpoints_equal_the_library_s_resample(client, small, cycle):
    r = post_json(client, "/v1/schedule", {**small, "output": {"period": 0.004}})
    sp = _sp(r)
    truth = resample(schedule(cycle), period=0.004)
    assert sp["total"] == len(truth) == 251 and sp["offset"] == 0
    assert sp["period"] == pytest.approx(0.004, rel=1e-12)
    assert set(sp) == {"period", "total", "offset", "times", *DEFAULT_SETPOINT_FIELDS}
    np.testing.assert_array_equal(sp["times"], truth.times)
    for f in DEFAULT_SETPOINT_FIELDS:
        np.testing.assert_allclose(sp[f], getattr(truth, f), rtol=1e-12, atol=1e-12)
    assert "times" in r.json() and "joints" in r.json()  # include=full keeps everything


def test_samples_and_units(client, small, cycle):
    deg = adept_body(N, units={"length": "mm", "angle": "deg"})
    deg["trajectory"]["poses"] = (
        np.asarray(small["trajectory"]["poses"]) * [1e3, 1e3, 1e3, 180 / np.pi]
    ).tolist()
    out = {"samples": 101, "fields": ["poses", "psi", "psi_ddot"]}
    sp = _sp(post_json(client, "/v1/schedule", {**deg, "output": out}))
    truth = resample(schedule(cycle), samples=101)
    assert sp["total"] == 101 and sp["period"] == pytest.approx(0.01)
    np.testing.assert_allclose(sp["psi"], np.degrees(truth.psi), rtol=1e-9, atol=1e-9)
    peak = np.abs(np.degrees(truth.psi_ddot)).max()  # mm/deg in and out: rounding, not law
    np.testing.assert_allclose(sp["psi_ddot"], np.degrees(truth.psi_ddot), atol=1e-9 * peak)
    np.testing.assert_allclose(
        sp["poses"], truth.poses * [1e3, 1e3, 1e3, 180 / np.pi], rtol=1e-9, atol=1e-9
    )


def test_pages_concatenated_equal_the_whole(client, small):
    out = {"period": 0.004, "fields": list(SETPOINT_FIELDS), "decimals": 9}
    whole = _sp(post_json(client, "/v1/schedule?include=setpoints", {**small, "output": out}))
    pages, offset = [], 0
    while True:
        page = _sp(
            post_json(
                client,
                "/v1/schedule?include=setpoints",
                {**small, "output": {**out, "offset": offset, "limit": 60}},
            )
        )
        assert page["total"] == whole["total"] and page["offset"] == offset
        if not page["times"]:
            break
        pages.append(page)
        offset += 60
    assert [len(p["times"]) for p in pages] == [60, 60, 60, 60, 11]
    for key in ("times", *SETPOINT_FIELDS):
        joined = [row for p in pages for row in p[key]]
        assert joined == whole[key], key  # identical, not close: the same numbers


def test_include_setpoints_has_no_dense_arrays(client, small):
    out = {"period": 0.004, "fields": ["psi"], "decimals": 6}
    data = post_json(client, "/v1/schedule?include=setpoints", {**small, "output": out}).json()
    summary = post_json(client, "/v1/schedule?include=summary", small).json()
    assert set(data) == set(summary) | {"setpoints"}
    assert set(data["setpoints"]) == {"period", "total", "offset", "times", "psi"}
    assert all(v == round(v, 6) for row in data["setpoints"]["psi"] for v in row)
    # summary with an output: no setpoints (the output only says where axis_limits looks)
    data = post_json(client, "/v1/schedule?include=summary", {**small, "output": out}).json()
    assert set(data) == set(summary)


@pytest.mark.parametrize("decimals", [None, 6])
def test_cam_table_carries_the_json_numbers(client, small, decimals):
    out: dict[str, Any] = {"period": 0.004, "fields": ["psi", "psi_dot", "torque"]}
    if decimals is not None:
        out["decimals"] = decimals
    body = {**small, "output": out}
    js = _sp(post_json(client, "/v1/schedule?include=setpoints", body))
    r = post_json(client, "/v1/schedule", body, headers={"accept": "text/csv"})
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("text/csv")
    assert "accept" in r.headers["vary"].lower()
    comments, header, data = _cam(r.text)
    assert header == ["t"] + [f"{f}{i}" for f in out["fields"] for i in range(1, 5)]
    assert any("1L, 1R, 2L, 2R" in c for c in comments)
    assert any("psi rad" in c and "psi_dot rad/s" in c and "torque N*m" in c for c in comments)
    expected = np.column_stack([js["times"], js["psi"], js["psi_dot"], js["torque"]])
    if decimals is None:
        np.testing.assert_array_equal(data, expected)  # repr and orjson: the same doubles
    else:
        np.testing.assert_allclose(data, expected, rtol=0, atol=1e-12)


def test_cam_table_page(client, small):
    body = {**small, "output": {"period": 0.004, "fields": ["psi"], "offset": 100, "limit": 5}}
    comments, _, data = _cam(
        post_json(client, "/v1/schedule", body, headers={"accept": "text/csv"}).text
    )
    assert data.shape == (5, 5) and "ticks 100..104" in comments[0]
    np.testing.assert_allclose(data[:, 0], 0.004 * np.arange(100, 105), atol=1e-12)


def _csv_meta(text: str) -> dict[str, Any]:
    """The ``# meta.<key>: <JSON>`` lines of a CSV answer, as the JSON answer's ``meta``."""
    meta: dict[str, Any] = {}
    for line in text.splitlines():
        if line.startswith("# meta."):
            key, _, value = line[len("# meta.") :].partition(": ")
            meta[key] = json.loads(value)
    return meta


def test_cam_table_carries_the_json_meta(client, small):
    # a stored-profile-free robot override and axis limits: meta.robot and options not trivial
    out = {"period": 0.004, "fields": ["psi"], "decimals": 6, "offset": 10, "limit": 20}
    body = {**small, "robot": {"tau_max": 9.0}, "output": out}
    js = post_json(client, "/v1/schedule?include=setpoints", body).json()
    r = post_json(
        client, "/v1/schedule", body, headers={"accept": "text/csv", "x-request-id": "cam-1"}
    )
    assert r.status_code == 200, r.text
    lines = r.text.splitlines()
    meta_lines = [ln for ln in lines if ln.startswith("# meta.")]
    assert lines[: len(meta_lines)] == meta_lines  # first, above the units and the header
    meta = _csv_meta(r.text)
    assert list(meta) == list(js["meta"])  # one line per key, in the JSON answer's order
    assert meta["request_id"] == "cam-1" and meta["computed_ms"] >= 0
    assert {k: v for k, v in meta.items() if k not in UNSTABLE_META} == {
        k: v for k, v in js["meta"].items() if k not in UNSTABLE_META
    }
    assert meta["options"]["output"] == {**out, "samples": None}
    # the units lines are still there, and every reader still reads the table
    comments, header, data = _cam(r.text)
    assert any("psi rad" in c for c in comments) and header == ["t", "psi1", "psi2", "psi3", "psi4"]
    times, psi, _ = parse_motor_csv(r.text)  # pmc_core.io.csv: # lines skipped
    np.testing.assert_allclose(times, js["setpoints"]["times"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(psi, js["setpoints"]["psi"], rtol=0, atol=1e-12)
    no_header = "\n".join(ln for ln in lines if ln != ",".join(header))
    loaded = np.loadtxt(io.StringIO(no_header), delimiter=",", comments="#", ndmin=2)
    np.testing.assert_array_equal(loaded, data)
    assert loaded.shape == (20, 5)


def test_meta_options_carry_output_and_axis_limits(client, small):
    out = {"period": 0.004, "fields": ["psi", "torque"]}
    body = {**small, "output": out, "axis_limits": {"acceleration": 2000.0, "torque": [8, 8, 9, 9]}}
    for include in ("setpoints", "full", "summary"):
        meta = post_json(client, f"/v1/schedule?include={include}", body).json()["meta"]
        options = meta["options"]
        assert options["output"] == {
            **out, "samples": None, "decimals": None, "offset": 0, "limit": None
        }  # fmt: skip
        # the effective limits: velocity defaults to omega_max (rad/s here), torque as given
        assert options["axis_limits"] == {
            "acceleration": [2000.0] * 4, "jerk": None, "torque": [8.0, 8.0, 9.0, 9.0],
            "velocity": [628.0] * 4,
        }  # fmt: skip
    deg = {**body, "units": {"length": "m", "angle": "deg"}, "axis_limits": {}}
    options = post_json(client, "/v1/schedule?include=summary", deg).json()["meta"]["options"]
    assert options["axis_limits"]["velocity"] == pytest.approx([np.degrees(628.0)] * 4)
    assert options["axis_limits"]["torque"] == [10.0] * 4
    plain = post_json(client, "/v1/schedule?include=summary", small).json()["meta"]["options"]
    assert plain["output"] is None and plain["axis_limits"] is None


def test_accept_negotiation(client, small):
    body = {**small, "output": {"period": 0.01}}
    both = "text/csv, application/json;q=0.5"
    for accept, media in [("text/csv", "text/csv"), ("application/json", "application/json"),
                          (both, "text/csv"), ("*/*", "application/json"),
                          ("application/json;q=0.2, text/*", "text/csv")]:  # fmt: skip
        r = post_json(client, "/v1/schedule", body, headers={"accept": accept})
        assert r.status_code == 200 and r.headers["content-type"].startswith(media), accept
    # no output: CSV cannot be answered; 406 when it is the only acceptable type
    check_error(
        post_json(client, "/v1/schedule", small, headers={"accept": "text/csv"}),
        406, "not_acceptable", field="output",
    )  # fmt: skip
    r = post_json(client, "/v1/schedule", small, headers={"accept": both})
    assert r.status_code == 200 and r.headers["content-type"].startswith("application/json")
    check_error(
        post_json(client, "/v1/schedule?include=setpoints", small),
        422, "invalid_request", field="output",
    )  # fmt: skip
    check_error(
        post_json(client, "/v1/schedule", {**body, "axis_limits": {}},
                  headers={"accept": "text/csv"}),
        422, "invalid_request", field="axis_limits",
    )  # fmt: skip


@pytest.mark.parametrize(
    ("output", "field", "status"),
    [
        ({"period": -0.004}, "output.period", 422),
        ({"period": 0.0}, "output.period", 422),
        ({"period": 0.003}, "output.period", 422),  # does not divide T = 1 s
        ({"samples": 1}, "output.samples", 422),
        ({"samples": 2.5}, "output.samples", 422),
        ({"period": 0.004, "samples": 251}, "output.samples", 422),
        ({}, "output.samples", 422),
        ({"period": 0.004, "fields": ["psi", "jerk"]}, "output.fields", 422),
        ({"period": 0.004, "fields": []}, "output.fields", 422),
        ({"period": 0.004, "limit": 0}, "output.limit", 422),
        ({"period": 0.004, "offset": -1}, "output.offset", 422),
        ({"period": 0.004, "offset": 2**31}, "output.offset", 422),
        ({"period": 0.004, "limit": 10**30}, "output.limit", 422),
        ({"period": 0.004, "decimals": 18}, "output.decimals", 422),
        ({"period": 0.004, "speed": 1}, "output.speed", 422),
        ({"period": 1e-9}, "output.period", 413),  # 10^9 ticks: the sample limit
        ({"samples": 10**12}, "output.samples", 413),
    ],
)
def test_bad_output_names_its_field(client, small, output, field, status):
    r = client.post("/v1/schedule", json={**small, "output": output})  # json: ints > 64 bits
    code = "too_many_samples" if status == 413 else r.json().get("code")
    data = check_error(r, status, code, field=field)
    if output.get("period") == 0.003:  # the library's message: the two nearest periods
        assert "0.00299401198" in data["message"] and "0.003003003" in data["message"]


def test_offset_past_the_end_is_an_empty_page(client, small):
    sp = _sp(post_json(client, "/v1/schedule", {**small, "output": {"samples": 11, "offset": 50}}))
    assert sp["total"] == 11 and sp["offset"] == 50 and sp["times"] == [] and sp["psi"] == []


# --- motor-axis input -------------------------------------------------------------------------


def test_motor_input_schedules_as_the_poses(client, small, cycle):
    motors = inverse_kinematics(cycle.poses)
    by_motors = {"trajectory": {"times": small["trajectory"]["times"], "motors": motors.tolist()}}
    out = {"output": {"period": 0.004}, "axis_limits": {"acceleration": 1000.0}}
    a = post_json(client, "/v1/schedule", {**small, **out}).json()
    b = post_json(client, "/v1/schedule", {**by_motors, **out}).json()
    for pa, pb in zip(a["critical_points"], b["critical_points"], strict=True):
        assert pb == pytest.approx(pa, abs=1e-9)

    # FK(IK(x)) = x to ~1e-16 m; the grid derivatives amplify it, so "within 1e-9" is
    # relative to each quantity's peak (1e-9 rad/s^2 of a 1600 rad/s^2 peak is not a bound)
    def close(x: Any, y: Any) -> None:
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-9 * max(1.0, np.abs(y).max()))

    for key in ("times", "ct", "torque"):
        close(b[key], a[key])
    for key in ("psi", "psi_dot", "psi_ddot"):
        close(b["joints"][key], a["joints"][key])
    close(b["trajectory"]["poses"], a["trajectory"]["poses"])
    for key in ("psi", "psi_dot", "torque"):
        close(b["setpoints"][key], a["setpoints"][key])
    assert (
        a["axis_limits"]["scheduled"]["acceleration"]["first_exceedance"]
        == (b["axis_limits"]["scheduled"]["acceleration"]["first_exceedance"])
    )


def test_motor_input_in_degrees_and_as_csv(client, small, cycle):
    motors = inverse_kinematics(cycle.poses)
    ref = post_json(client, "/v1/schedule?include=summary", small).json()
    deg = {
        "trajectory": {
            "times": small["trajectory"]["times"],
            "motors": np.degrees(motors).tolist(),
        },
        "units": {"angle": "deg"},
    }
    a = post_json(client, "/v1/schedule?include=summary", deg).json()
    assert a["peaks"]["torque"]["scheduled"] == pytest.approx(
        ref["peaks"]["torque"]["scheduled"], abs=1e-9
    )
    lines = ["# a PLC's motor log", "t,psi1,psi2,psi3,psi4"]
    lines += [
        ",".join(repr(float(v)) for v in [t, *m]) for t, m in zip(cycle.times, motors, strict=True)
    ]
    r = client.post(
        "/v1/schedule?include=summary",
        content="\n".join(lines) + "\n",
        headers={"content-type": "text/csv"},
    )
    assert r.status_code == 200, r.text
    assert r.json()["peaks"]["torque"]["scheduled"] == pytest.approx(
        ref["peaks"]["torque"]["scheduled"], abs=1e-9
    )


def test_motor_input_errors_name_the_field(client, small, cycle):
    motors = inverse_kinematics(cycle.poses).tolist()
    times = small["trajectory"]["times"]
    both = {"trajectory": {**small["trajectory"], "motors": motors}}
    check_error(post_json(client, "/v1/schedule", both), 422, "invalid_request",
                field="trajectory.motors")  # fmt: skip
    neither = {"trajectory": {"times": times}}
    check_error(post_json(client, "/v1/schedule", neither), 422, "missing_field",
                field="trajectory.motors")  # fmt: skip
    bad = [row[:] for row in motors]
    bad[7] = [row + 40.0 for row in bad[7]]  # far beyond the reach
    data = check_error(
        post_json(client, "/v1/schedule", {"trajectory": {"times": times, "motors": bad}}),
        422, "unreachable_pose", field="trajectory.motors", index=7,
    )  # fmt: skip
    assert data["detail"]["limb"] in (1, 2)
    lines = ["t,psi1,psi2,psi3,psi4"] + [
        ",".join(map(repr, [t, *m])) for t, m in zip(times, bad, strict=True)
    ]
    r = client.post("/v1/schedule", content="\n".join(lines), headers={"content-type": "text/csv"})
    assert r.status_code == 422 and r.json()["code"] == "invalid_csv"  # its message names line 9
    assert {"field": "trajectory.motors", "line": 9, "index": 7}.items() <= r.json()[
        "detail"
    ].items()


def test_other_operations_take_motors(client, cycle):
    """Through the shared build_trajectory: the cheapest of them answers for motors."""
    sub = adept_cycle(samples=21)
    motors = inverse_kinematics(sub.poses).tolist()
    body = {"trajectory": {"times": sub.times.tolist(), "motors": motors}}
    # the truth is the library's FK of the same motors given as poses: the closed loop is
    # sensitive to 1e-14 m in the poses (at 200 Hz on 21 samples, 10.29 vs 9.97 mm max
    # error for IK(x) given back as motors), so the poses themselves are no truth here
    fk = PoseTrajectory.from_motors(sub.times, motors).poses
    poses = {"trajectory": {"times": sub.times.tolist(), "poses": fk.tolist()}}
    a = post_json(client, "/v1/simulate?include=summary", {**body, "control_rate": 200.0})
    b = post_json(client, "/v1/simulate?include=summary", {**poses, "control_rate": 200.0})
    assert a.status_code == 200, a.text
    for key in ("max_position_error_mm", "max_torque"):
        assert a.json()["summary"][key] == pytest.approx(
            b.json()["summary"][key], rel=1e-9, abs=1e-12
        ), key
    r = post_json(client, "/v1/schedule/plot?format=svg", body)
    assert r.status_code in (200, 501), r.text


# --- per-axis limits --------------------------------------------------------------------------


def test_axis_limits_default_to_the_robot_s(client, small):
    ax = post_json(client, "/v1/schedule?include=summary", {**small, "axis_limits": {}}).json()
    ax = ax["axis_limits"]
    for which in ("original", "scheduled"):
        assert ax[which]["velocity"]["limit"] == [628.0] * 4  # omega_max
        assert ax[which]["torque"]["limit"] == [10.0] * 4  # tau_max
        assert ax[which]["acceleration"]["limit"] is None and ax[which]["jerk"]["ok"] is True
    r = post_json(client, "/v1/schedule", {**small, "axis_limits": {"torque": 0.0}})
    check_error(r, 422, "invalid_request", field="axis_limits.torque")
    r = post_json(client, "/v1/schedule", {**small, "axis_limits": {"jerk": [1.0, 2.0]}})
    check_error(r, 422, "invalid_request", field="axis_limits.jerk")


@pytest.mark.parametrize("angle", ["rad", "deg"])
def test_a_limit_just_under_the_peak_is_first_exceeded_there(client, small, cycle, angle):
    """On the setpoints: the truth is numpy's argmax of the library's own resample."""
    truth = resample(schedule(cycle), period=0.004)
    acc = np.abs(truth.psi_ddot)
    motor = int(np.argmax(acc.max(axis=0)))
    peak = acc[:, motor].max()
    k = int(np.argmax(acc[:, motor]))
    scale = 1.0 if angle == "rad" else 180.0 / np.pi
    limits = [1e9] * 4
    limits[motor] = peak * scale * (1 - 1e-7)
    body = {
        **small,
        "output": {"period": 0.004},
        "axis_limits": {"acceleration": limits},
        "units": {"angle": angle},
    }
    if angle == "deg":
        body["trajectory"] = {
            "times": small["trajectory"]["times"],
            "poses": (np.asarray(small["trajectory"]["poses"]) * [1, 1, 1, scale]).tolist(),
        }
    check = post_json(client, "/v1/schedule?include=setpoints", body).json()["axis_limits"]
    acc_check = check["scheduled"]["acceleration"]
    assert acc_check["ok"] is False
    assert acc_check["first_exceedance"] == {
        "time": pytest.approx(truth.times[k], abs=1e-12),
        "motor": ["1L", "1R", "2L", "2R"][motor],
    }
    assert acc_check["peak"][motor] == pytest.approx(peak * scale, rel=1e-9)
    assert acc_check["limit"] == pytest.approx(limits)
    assert check["scheduled"]["velocity"]["ok"] and check["scheduled"]["torque"]["ok"]
    # the original motion, resampled at the same ticks (torque scheduling raises the
    # acceleration peaks: the original keeps this limit)
    res = schedule(cycle)
    orig = resample(res.trajectory.with_times(res.original_times, check=False), period=0.004)
    np.testing.assert_allclose(
        check["original"]["acceleration"]["peak"],
        np.abs(orig.psi_ddot).max(axis=0) * scale,
        rtol=1e-9,
    )
    assert check["original"]["acceleration"]["ok"] is bool(
        (np.abs(orig.psi_ddot).max(axis=0) * scale <= limits).all()
    )


def test_axis_limits_on_the_samples_without_output(client, small, cycle):
    res = schedule(cycle)
    tau = np.abs(res.torque_scheduled)
    motor = int(np.argmax(tau.max(axis=0)))
    k = int(np.argmax(tau[:, motor]))
    limit = [100.0] * 4
    limit[motor] = tau[k, motor] * (1 - 1e-9)
    body = {**small, "axis_limits": {"torque": limit}}
    ax = post_json(client, "/v1/schedule?include=summary", body).json()["axis_limits"]
    assert ax["scheduled"]["torque"]["first_exceedance"] == {
        "time": pytest.approx(res.times[k], abs=1e-12),
        "motor": ["1L", "1R", "2L", "2R"][motor],
    }
    np.testing.assert_allclose(ax["scheduled"]["torque"]["peak"], tau.max(axis=0), rtol=1e-12)
    np.testing.assert_allclose(
        ax["original"]["torque"]["peak"], np.abs(res.torque_original).max(axis=0), rtol=1e-12
    )


# --- the assembly mode and the parallel singularity -------------------------------------------


@pytest.mark.parametrize(
    ("pose", "limb", "reason"),
    [
        ([0.3, 0.05, 0.3, 0.0], 1, "assembly_mode"),  # nut 1 above its elbow
        ([0.05, 0.4, 0.2, 0.0], 2, "assembly_mode"),
        ([0.3, 0.2, 0.14, 0.0], 1, "forearm_horizontal"),  # -D_h1 / l = 0.060 < 0.1
        ([0.2, 0.3, 0.14, 0.0], 2, "forearm_horizontal"),
    ],
)
def test_new_rejections_through_the_api(client, pose, limb, reason):
    good = [0.2, 0.3, -0.45, 0.0]
    body = {"trajectory": {"times": [0, 0.25, 0.5, 0.75, 1.0], "poses": [good] * 3 + [pose, good]}}
    data = check_error(
        post_json(client, "/v1/schedule", body), 422, "unreachable_pose",
        field="trajectory.poses", index=3, limb=limb, reason=reason,
    )  # fmt: skip
    assert f"poses[3], limb {limb}: {reason}" in data["message"]


def test_forearm_sin_min_is_the_margin(client, small):
    """The Adept cycle passes the default margin and fails a margin above its forearms'."""
    assert post_json(client, "/v1/schedule?include=summary", small).status_code == 200
    check_error(
        post_json(client, "/v1/schedule", {**small, "forearm_sin_min": 0.95}),
        422, "unreachable_pose", field="trajectory.poses", index=0, limb=2,
        reason="forearm_horizontal",
    )  # fmt: skip
    check_error(
        post_json(client, "/v1/schedule", {**small, "forearm_sin_min": 1.5}),
        422, "invalid_request", field="forearm_sin_min",
    )  # fmt: skip


# --- text/csv bodies: output in the query ------------------------------------------------------


def _csv(cycle: Any) -> str:
    rows = [
        ",".join(repr(float(v)) for v in [t, *p])
        for t, p in zip(cycle.times, cycle.poses, strict=True)
    ]
    return "t,x,y,z,phi\n" + "\n".join(rows) + "\n"


def test_csv_body_with_output_in_the_query(client, small, cycle):
    q = "period=0.004&fields=psi,psi_dot&decimals=6&offset=10&limit=20"
    r = client.post(
        f"/v1/schedule?include=setpoints&{q}",
        content=_csv(cycle),
        headers={"content-type": "text/csv", "accept": "text/csv"},
    )
    assert r.status_code == 200, r.text
    _, header, data = _cam(r.text)
    out = {"period": 0.004, "fields": ["psi", "psi_dot"], "decimals": 6, "offset": 10, "limit": 20}
    js = _sp(post_json(client, "/v1/schedule?include=setpoints", {**small, "output": out}))
    assert header[:2] == ["t", "psi1"] and data.shape == (20, 9)
    np.testing.assert_allclose(data[:, 1:5], js["psi"], atol=1e-12)
    bad = client.post(
        "/v1/schedule?samples=1", content=_csv(cycle), headers={"content-type": "text/csv"}
    )
    check_error(bad, 422, "invalid_request", field="output.samples")


def test_output_query_beside_a_json_body(client, small):
    out = {"period": 0.004, "decimals": 6}
    agree = "period=0.004&fields=psi,psi_dot,torque&decimals=6&offset=0"
    r = post_json(client, f"/v1/schedule?include=setpoints&{agree}", {**small, "output": out})
    assert r.status_code == 200, r.text
    data = check_error(
        post_json(client, "/v1/schedule?period=0.002", {**small, "output": out}),
        422, "invalid_request", field="period", body_field="output.period",
    )  # fmt: skip
    assert "output.period" in data["message"]
    check_error(
        post_json(client, "/v1/schedule?fields=psi", {**small, "output": out}),
        422, "invalid_request", field="fields", body_field="output.fields",
    )  # fmt: skip
    check_error(  # no output in the body: the query's period would be ignored
        post_json(client, "/v1/schedule?period=0.004", small),
        422, "invalid_request", field="period", body_field="output.period",
    )  # fmt: skip


def test_spec_documents_setpoints(client):
    spec = client.get("/openapi.json").json()
    op = spec["paths"]["/v1/schedule"]["post"]
    ok = op["responses"]["200"]["content"]
    assert list(ok) == ["application/json", "text/csv"]
    refs = [s["$ref"].split("/")[-1] for s in ok["application/json"]["schema"]["anyOf"]]
    assert refs == ["ScheduleResponse", "ScheduleSetpoints", "ScheduleSummary"]
    assert "406" in op["responses"]
    include = next(p for p in op["parameters"] if p["name"] == "include")
    assert include["schema"]["enum"] == ["full", "summary", "setpoints"]
    for name in ("period", "samples", "fields", "decimals", "offset", "limit"):
        p = next(p for p in op["parameters"] if p["name"] == name)
        assert "default" not in p["schema"], name  # CSV-only: no spec default
    schemas = spec["components"]["schemas"]
    assert {"setpoints", "meta"} <= set(schemas["ScheduleSetpoints"]["required"])
    assert {"poses", "motors"} <= set(schemas["TrajectoryInput"]["properties"])
    # compare has no PLC options: its body has no output
    assert "output" not in schemas["CompareToppraRequest"]["properties"]


def test_the_plc_example_answers_setpoints_and_the_cam_table(client):
    spec = client.get("/openapi.json").json()
    media = spec["paths"]["/v1/schedule"]["post"]["requestBody"]["content"]["application/json"]
    plc = media["examples"]["plc"]["value"]
    data = post_json(client, "/v1/schedule?include=setpoints", plc).json()
    assert data["setpoints"]["total"] == 251 and len(data["setpoints"]["times"]) == 50
    assert set(data["axis_limits"]) == {"original", "scheduled"}
    cam = {k: v for k, v in plc.items() if k != "axis_limits"}
    r = post_json(client, "/v1/schedule", cam, headers={"accept": "text/csv"})
    assert r.status_code == 200 and _cam(r.text)[1][:2] == ["t", "psi1"]
