"""Encodings of setpoints: JSON pages, the cam-table CSV, axis limits, motor-axis CSV input."""

import io

import numpy as np
import orjson
import pytest

from pmc_core import (
    ParameterError,
    adept_cycle,
    check_axis_limits,
    inverse_kinematics,
    resample,
    schedule,
)
from pmc_core.io import (
    CsvError,
    axis_limits_json,
    cam_columns,
    motor_csv_trajectory,
    setpoints_json,
    to_cam_csv,
)

ALL = ("poses", "psi", "psi_dot", "psi_ddot", "torque")


@pytest.fixture(scope="module")
def setpoints():
    return resample(schedule(adept_cycle(samples=501), critical_points="auto"), period=0.004)


def _read_cam(text):
    lines = [line for line in text.splitlines() if not line.startswith("#")]
    return lines[0].split(","), np.loadtxt(io.StringIO("\n".join(lines[1:])), delimiter=",")


@pytest.mark.parametrize("decimals", [None, 6, 2])
def test_csv_and_json_carry_the_same_numbers(setpoints, decimals):
    kw = {"fields": ALL, "decimals": decimals, "length_unit": "mm", "angle_unit": "deg"}
    page = orjson.loads(
        orjson.dumps(setpoints_json(setpoints, **kw), option=orjson.OPT_SERIALIZE_NUMPY)
    )
    header, table = _read_cam(to_cam_csv(setpoints, **kw))
    assert header == cam_columns(ALL) and header[:5] == ["t", "x", "y", "z", "phi"]
    assert header[5:9] == ["psi1", "psi2", "psi3", "psi4"]
    assert page["total"] == len(setpoints) == 251 and page["period"] == 0.004
    np.testing.assert_array_equal(table[:, 0], page["times"])
    for i, f in enumerate(ALL):
        np.testing.assert_array_equal(table[:, 1 + 4 * i : 5 + 4 * i], page[f])
    # the units: mm and degrees for the poses, degrees (per s) for the motors, N m, s
    ref = {f: getattr(setpoints, f) for f in ALL}
    want = {
        "poses": ref["poses"] * [1e3, 1e3, 1e3, 180 / np.pi],
        "psi": np.degrees(ref["psi"]),
        "psi_dot": np.degrees(ref["psi_dot"]),
        "psi_ddot": np.degrees(ref["psi_ddot"]),
        "torque": ref["torque"],
    }
    for f in ALL:
        if decimals is None:
            np.testing.assert_allclose(page[f], want[f], rtol=1e-15, atol=1e-12)
        else:
            np.testing.assert_array_equal(page[f], np.round(want[f], decimals))


def test_pages_concatenated_equal_the_whole(setpoints):
    whole = setpoints_json(setpoints, decimals=6)
    pages, offset = [], 0
    while True:
        page = setpoints_json(setpoints, decimals=6, offset=offset, limit=60)
        assert page["offset"] == offset and page["total"] == 251
        if len(page["times"]) == 0:
            break
        pages.append(page)
        offset += len(page["times"])
    assert [len(p["times"]) for p in pages] == [60, 60, 60, 60, 11]
    for f in ("times", "psi", "psi_dot", "torque"):
        np.testing.assert_array_equal(np.concatenate([p[f] for p in pages]), whole[f])
    assert set(whole) == {"period", "total", "offset", "times", "psi", "psi_dot", "torque"}
    csv_pages = [to_cam_csv(setpoints, offset=o, limit=100) for o in (0, 100, 200)]
    stacked = np.vstack([_read_cam(t)[1] for t in csv_pages])
    np.testing.assert_array_equal(stacked, _read_cam(to_cam_csv(setpoints))[1])


@pytest.mark.parametrize(
    "kw,field",
    [
        ({"fields": ["psi", "speed"]}, "fields"),
        ({"fields": []}, "fields"),
        ({"limit": 0}, "limit"),
        ({"offset": -1}, "offset"),
        ({"decimals": -1}, "decimals"),
        ({"decimals": 2.5}, "decimals"),
        ({"angle_unit": "grad"}, "angle_unit"),
    ],
)
def test_bad_page_options_are_named(setpoints, kw, field):
    for fn in (setpoints_json, to_cam_csv):
        with pytest.raises(ParameterError) as err:
            fn(setpoints, **kw)
        assert err.value.field == field


def test_axis_limits_json_names_motors_in_the_angle_unit(setpoints):
    peak = np.abs(setpoints.psi_dot).max(axis=0)
    limits = check_axis_limits(setpoints, velocity=list(peak * [2, 2, 0.5, 2]), jerk=1e12)
    out = axis_limits_json(limits, angle_unit="deg")
    assert out["velocity"]["ok"] is False and out["velocity"]["first_exceedance"]["motor"] == "2L"
    np.testing.assert_allclose(out["velocity"]["peak"], np.degrees(peak))
    assert out["acceleration"] == {
        "peak": list(np.degrees(np.abs(setpoints.psi_ddot).max(axis=0))),
        "limit": None,
        "ok": True,
        "first_exceedance": None,
    }
    assert out["jerk"]["ok"] and out["torque"]["limit"] == [setpoints.params.tau_max] * 4
    orjson.dumps(out)  # plain JSON


def test_motor_csv_reads_through_fk_and_names_lines():
    tr = adept_cycle(samples=21)
    psi = np.degrees(inverse_kinematics(tr.poses))
    body = "\n".join(",".join(map(repr, r)) for r in np.column_stack([tr.times, psi]).tolist())
    text = "# a PLC log\nt,psi1,psi2,psi3,psi4\n" + body + "\n"
    back = motor_csv_trajectory(text, angle_unit="deg")
    np.testing.assert_allclose(back.poses, tr.poses, rtol=0, atol=1e-12)
    with pytest.raises(CsvError, match=r"csv line 2: expected the header 't,psi1,psi2,psi3,psi4'"):
        motor_csv_trajectory(text.replace("psi4", "psi5"))
    bad = text.splitlines()
    bad[7] = bad[7].rsplit(",", 1)[0]
    with pytest.raises(CsvError, match=r"csv line 8: expected 5 values \(t,psi1,psi2,psi3,psi4\)"):
        motor_csv_trajectory("\n".join(bad), angle_unit="deg")
    bad = text.splitlines()
    cells = bad[9].split(",")
    cells[1] = repr(float(cells[1]) + 20000.0)  # psi_1L: the C-drive 1 slides 1.1 m
    bad[9] = ",".join(cells)
    with pytest.raises(CsvError, match=r"csv line 10: motors\[7\], limb") as err:
        motor_csv_trajectory("\n".join(bad), angle_unit="deg")
    assert (err.value.line, err.value.index, err.value.field) == (10, 7, "motors")
