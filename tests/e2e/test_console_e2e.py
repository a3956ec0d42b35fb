"""The console (``/console``) as the cell engineer uses it: Debian's Chromium, driven by
Playwright, on a real uvicorn process with an empty data directory (and once more with
``PMC_API_KEY`` set). The form is filled through its labels; what the page shows is checked
against the API's own answer for the same body, fetched here with httpx: the "Torque peaks"
cells to the digits shown, the cam table byte for byte (but the per-request meta lines), the
stored id by ``GET /v1/schedules/{id}``, the exceedances at the instants the API names.
Every test also asserts that no request left the origin and the console logged no error.

Screenshots of the main views go to each test's tmp dir; with ``PMC_CONSOLE_SCREENSHOT=path``
the scheduled pick-and-place view is also written there (``docs/console.png`` in README).
"""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from _browser import CHROMIUM, CHROMIUM_ARGS, assert_not_blank, require_browser
from _server import Server, start_server

pytestmark = pytest.mark.slow

API_KEY = "console-e2e-key"
UNITS = {"length": "mm", "angle": "deg"}
START = [150.0, 362.132034, -450.0, 0.0]
END = [362.132034, 150.0, -450.0, -180.0]
#: The body the test expects the form below to send (written here, not read from the page).
PICK_PLACE = {
    "motion": {
        "kind": "pick_place", "start": START, "end": END, "lift": 25.0,
        "round_trip": True, "law": "septic",
    },
    "cycle_time": 1.0, "critical_points": "auto", "basis": "torque", "payload": 0.2,
    "units": UNITS,
}  # fmt: skip
#: Per-request lines of the cam table (they differ between any two requests by design).
_PER_REQUEST = (b"# meta.request_id:", b"# meta.computed_ms:")


def _launch(p: Any) -> Any:
    return p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    require_browser()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = _launch(p)
        yield b
        b.close()


def _server(tmp: Path, key: str | None) -> Server:
    data = tmp / "data"
    data.mkdir()
    return start_server(
        [sys.executable, "-m", "app"],
        tmp / "server.log",
        env={"PMC_API_KEY": key or "", "PMC_DATA_DIR": str(data)},
    )


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    srv = _server(tmp_path_factory.mktemp("console"), None)
    yield srv
    srv.stop()


class Watched:
    """A page with what it requested and logged: no other origin, no console error."""

    def __init__(self, page: Any, origin: str):
        self.page = page
        self.origin = origin
        self.requests: list[str] = []
        self.errors: list[str] = []
        page.on("request", lambda r: self.requests.append(r.url))
        page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        page.on("pageerror", lambda e: self.errors.append(f"pageerror: {e}"))

    def check(self, allowed_status: tuple[int, ...] = ()) -> None:
        foreign = [u for u in self.requests if not u.startswith(self.origin + "/")]
        foreign = [u for u in foreign if not u.startswith(("blob:", "data:"))]
        assert not foreign, foreign
        # an answer with an error status is logged by Chromium as "Failed to load resource"
        expected = [f"status of {s} " for s in allowed_status]
        errors = [e for e in self.errors if not any(x in e for x in expected)]
        assert not errors, errors


@pytest.fixture
def watched(browser: Any, server: Server) -> Iterator[Watched]:
    context = browser.new_context(viewport={"width": 1400, "height": 1000}, accept_downloads=True)
    w = Watched(context.new_page(), server.url)
    yield w
    context.close()


def _open(w: Watched) -> Any:
    page = w.page
    page.goto(f"{w.origin}/console")
    page.wait_for_function("document.querySelector('#robot').options.length >= 1")
    return page


def _fill_pick_place(page: Any, **changes: str) -> None:
    """The body of :data:`PICK_PLACE`, entered as an engineer does: by the labels."""
    label = page.get_by_label
    label("Robot", exact=True).select_option("default")
    label("Motion", exact=True).select_option(label="Pick and place")
    values = {
        "Start": ", ".join(map(str, START)), "End": ", ".join(map(str, END)), "Lift": "25",
        "Blend": "", "Cycle time": "1", "Payload": "0.2", "Velocity limit": "",
        "Acceleration limit": "", "Jerk limit": "", "Torque limit": "", **changes,
    }  # fmt: skip
    for name, value in values.items():
        label(name, exact=True).fill(value)
    label("Round trip", exact=True).check()
    label("Law", exact=True).select_option("septic")
    label("Critical points", exact=True).select_option("auto")
    label("Basis", exact=True).select_option("torque")


def _schedule(page: Any, expect: str = "done") -> None:
    page.get_by_role("button", name="Schedule", exact=True).click()
    page.wait_for_selector(f"main[data-state={expect}]", state="attached", timeout=120_000)


def _api(
    server: Server, body: dict[str, Any], key: str | None = None, accept: str = "application/json"
) -> httpx.Response:
    headers = {"Accept": accept} | ({"X-API-Key": key} if key else {})
    return httpx.post(f"{server.url}/v1/schedule", json=body, headers=headers, timeout=120)


def _table(page: Any, caption: str) -> dict[str, list[str]]:
    """The rows of the table with ``caption``: its row header -> the cells' texts."""
    table = page.locator("table", has=page.locator("caption", has_text=caption))
    assert table.locator("caption").inner_text().strip() == caption
    heads = [h.strip() for h in table.locator("thead th").all_inner_texts()]
    rows = {}
    for tr in table.locator("tbody tr, tfoot tr").all():
        cells = [c.strip() for c in tr.locator("th, td").all_inner_texts()]
        rows[cells[0]] = cells[1:]
    rows["_heads"] = heads
    return rows


def _shown(text: str) -> tuple[float, float]:
    """A shown number and half its last digit: '2.073' -> (2.073, 0.0005); '53.6 %' in %."""
    number = text.replace("%", "").strip()
    decimals = len(number.split(".")[1]) if "." in number else 0
    return float(number), 0.5 * 10.0**-decimals


def _assert_shown(text: str, value: float, scale: float = 1.0) -> None:
    shown, half = _shown(text)
    assert abs(shown - value * scale) <= half * (1 + 1e-9), (text, value * scale)


def _assert_peaks_table(rows: dict[str, list[str]], stats: dict[str, Any]) -> None:
    assert rows["_heads"] == ["motor", "original", "scheduled", "reduction"]
    for m, motor in enumerate(["1L", "1R", "2L", "2R"]):
        original, scheduled, reduction = rows[motor]
        _assert_shown(original, stats["original"][m])
        _assert_shown(scheduled, stats["scheduled"][m])
        per_motor = 1 - stats["scheduled"][m] / stats["original"][m]
        _assert_shown(reduction, per_motor, 100)
    overall = next(v for k, v in rows.items() if k.startswith("overall"))
    _assert_shown(overall[-1], stats["reduction"], 100)


def _shot(page: Any, path: Path) -> None:
    png = page.screenshot(full_page=True)
    path.write_bytes(png)
    assert_not_blank(png)


# ---- the tests ---------------------------------------------------------------------------


def test_pick_and_place_schedules_and_the_peak_tables_are_the_apis(watched, server, tmp_path):
    page = _open(watched)
    _fill_pick_place(page)
    _schedule(page)
    truth = _api(server, PICK_PLACE).json()
    _assert_peaks_table(_table(page, "Torque peaks"), truth["peaks"]["torque"])
    _assert_peaks_table(_table(page, "Acceleration peaks"), truth["peaks"]["acceleration"])
    # the plots are drawn (a canvas each), C_t with the answer's critical points
    for fig in ("psi", "psi_dot", "psi_ddot", "torque", "ct"):
        assert page.locator(f"#fig-{fig} canvas").count() >= 1, fig
    note = page.locator("#fig-ct .note").inner_text()
    assert note.count("(") - 1 == len(truth["critical_points"]) == 8  # "(t/T, A, B/T)" first
    assert page.locator("#top-view svg polyline").count() == 1
    assert page.locator("#side-view svg polyline").count() == 1
    # hover readout: the legend reads values under the cursor
    box = page.locator("#fig-psi_dot .u-over").bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.3, box["y"] + box["height"] / 2)
    legend = page.locator("#fig-psi_dot .u-legend").inner_text()
    assert re.search(r"1L scheduled\s*:?\s*-?[\d.]+", legend), legend
    mark = page.locator("#top-view circle.cursor.scheduled")
    assert mark.get_attribute("visibility") == "visible"
    # zoom from the keyboard: every linked time plot shows the same range
    page.get_by_label("From", exact=True).fill("0.2")
    page.get_by_label("to", exact=True).fill("0.4")
    page.get_by_role("button", name="Zoom", exact=True).press("Enter")
    ranges = page.locator("#time-plots .uplot").evaluate_all(
        "els => els.map(e => e.dataset.xRange)"
    )
    assert ranges == ["0.2 0.4"] * 5, ranges
    page.get_by_role("button", name="Whole cycle").click()
    ranges = page.locator("#time-plots .uplot").evaluate_all(
        "els => els.map(e => e.dataset.xRange.split(' ').map(Number))"
    )
    assert all(r == pytest.approx([0.0, 1.0], abs=1e-9) for r in ranges), ranges
    _shot(page, tmp_path / "pick_place.png")
    if os.environ.get("PMC_CONSOLE_SCREENSHOT"):  # README's: the top, a readout on the speeds
        page.evaluate("window.scrollTo(0, 0)")
        box = page.locator("#fig-psi_dot .u-over").bounding_box()
        page.mouse.move(box["x"] + box["width"] * 0.26, box["y"] + box["height"] * 0.4)
        clip = {"x": 0, "y": 0, "width": 1400, "height": 1180}
        page.screenshot(path=os.environ["PMC_CONSOLE_SCREENSHOT"], clip=clip, full_page=True)
    watched.check()


def test_limits_are_marked_at_the_instants_the_api_names(watched, server, tmp_path):
    page = _open(watched)
    limits = {"Velocity limit": "8000", "Acceleration limit": "150000, 150000, 300000, 300000"}
    _fill_pick_place(page, **limits, **{"Torque limit": "1.5"})
    _schedule(page)
    body = PICK_PLACE | {
        "axis_limits": {
            "velocity": 8000.0,
            "acceleration": [150000.0, 150000.0, 300000.0, 300000.0],
            "torque": 1.5,
        }
    }
    truth = _api(server, body).json()["axis_limits"]
    over = [
        (q, which, c["first_exceedance"])
        for which in ("original", "scheduled")
        for q, c in truth[which].items()
        if not c["ok"]
    ]
    assert {(q, w) for q, w, _ in over} >= {("velocity", "scheduled"), ("torque", "original")}
    items = page.locator("#exceedances li.over")
    assert items.count() == len(over)
    figure = {"velocity": "psi_dot", "acceleration": "psi_ddot", "torque": "torque"}
    for q, which, first in over:
        text = page.locator(f"#exceedances li[data-quantity={q}][data-which={which}]").inner_text()
        assert f"motor {first['motor']}" in text and f"t = {first['time']:.4f} s" in text, text
        marks = json.loads(page.locator(f"#fig-{figure[q]}").get_attribute("data-exceedances"))
        assert {"quantity": q, "which": which, "time": first["time"], "motor": first["motor"]} in (
            marks
        )
    assert page.locator("#exceedances li.ok").count() == 3 * 2 - len(over)  # jerk: no limit
    _shot(page, tmp_path / "limits.png")
    watched.check()


def _cam_lines(data: bytes) -> list[bytes]:
    return [line for line in data.split(b"\n") if not line.startswith(_PER_REQUEST)]


def test_the_downloaded_cam_table_is_the_apis_csv(watched, server):
    page = _open(watched)
    _fill_pick_place(page)
    _schedule(page)
    page.get_by_label("Period", exact=True).fill("0.004")
    page.get_by_label("Decimals", exact=True).fill("6")
    for field in ("psi", "psi_dot", "torque"):
        page.locator(f'input[name="fields"][value="{field}"]').check()
    with page.expect_download() as info:
        page.get_by_role("button", name="Download cam table").click()
    data = Path(info.value.path()).read_bytes()
    body = PICK_PLACE | {
        "output": {"period": 0.004, "fields": ["psi", "psi_dot", "torque"], "decimals": 6}
    }
    truth = _api(server, body, accept="text/csv")
    assert truth.headers["content-type"].startswith("text/csv")
    assert b"# meta.request_id:" in data and b"# meta.computed_ms:" in data
    assert _cam_lines(data) == _cam_lines(truth.content)
    assert b"t,psi1,psi2,psi3,psi4,psi_dot1" in data and data.count(b"\n0.") > 200
    assert page.locator("#download-out").get_attribute("data-state") == "done"
    watched.check()


def test_store_shows_an_id_the_api_knows(watched, server):
    page = _open(watched)
    _fill_pick_place(page)
    _schedule(page)
    page.get_by_role("button", name="Store", exact=True).click()
    out = page.locator("#store-out")
    page.wait_for_selector("#store-out:is([data-state=done], [data-state=error])")
    assert out.get_attribute("data-state") == "done", out.inner_text()
    stored = page.locator("#stored-id").inner_text().strip()
    r = httpx.get(f"{server.url}/v1/schedules/{stored}", timeout=30)
    assert r.status_code == 200, r.text
    assert r.json()["id"] == stored
    link = page.locator("#store-out a").get_attribute("href")
    assert link.startswith(server.url + "/v1/schedules/") and stored in link
    watched.check()


def test_an_unreachable_end_is_shown_beside_end(watched, server, tmp_path):
    page = _open(watched)
    unreachable = "900, 150, -450, -180"
    _fill_pick_place(page, End=unreachable)
    _schedule(page, expect="error")
    body = PICK_PLACE | {"motion": PICK_PLACE["motion"] | {"end": [900.0, 150.0, -450.0, -180.0]}}
    truth = _api(server, body)
    assert truth.status_code == 422
    err = truth.json()
    assert err["code"] == "unreachable_pose" and err["detail"]["field"] == "motion.end"
    end = page.get_by_label("End", exact=True)
    assert end.get_attribute("aria-invalid") == "true"
    described = end.get_attribute("aria-describedby").split()
    box = page.locator(f"[id='{described[-1]}']")
    text = box.inner_text()
    for part in ("422", err["code"], err["message"], "field motion.end"):
        assert part in text, (part, text)
    assert box.is_visible()
    # beside End: the error box follows End's field
    assert page.evaluate(
        "id => document.getElementById(id).previousElementSibling.contains("
        "document.getElementById('end'))",
        described[-1],
    )
    assert end.input_value() == unreachable  # nothing lost from the form
    assert page.get_by_label("Start", exact=True).input_value() == ", ".join(map(str, START))
    assert page.locator("#result-body").is_hidden()  # no plot shown as if it were a result
    _shot(page, tmp_path / "error.png")
    watched.check(allowed_status=(422,))
    # corrected, it schedules: the invalid mark goes
    end.fill(", ".join(map(str, END)))
    _schedule(page)
    assert end.get_attribute("aria-invalid") is None


def test_the_url_of_a_view_reproduces_it_in_a_new_page(browser, watched, server):
    page = _open(watched)
    _fill_pick_place(page, Lift="30", Payload="0.4", **{"Cycle time": "0.8"})
    page.get_by_label("Basis", exact=True).select_option("acceleration")
    page.get_by_label("Critical points", exact=True).select_option("table")
    for k, row in enumerate([("0.2", "0.5", "0.1"), ("0.7", "0.4", "0.12")]):
        page.get_by_role("button", name="Add critical point").click()
        for name, value in zip(("t/T", "A", "B/T"), row, strict=True):
            page.get_by_label(f"Critical point {k + 1} {name}", exact=True).fill(value)
    _schedule(page)
    link = page.url
    assert "#" in link
    first = _table(page, "Acceleration peaks")
    assert "not in the answer" in page.locator("#torque-peaks-box").inner_text()
    # a fresh context: no localStorage, only the link
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    other = Watched(context.new_page(), server.url)
    try:
        other.page.goto(link)
        other.page.wait_for_selector("main[data-state=done]", state="attached", timeout=120_000)
        assert _table(other.page, "Acceleration peaks") == first
        label = other.page.get_by_label
        assert label("Lift", exact=True).input_value() == "30"
        assert label("Cycle time", exact=True).input_value() == "0.8"
        assert label("Critical points", exact=True).input_value() == "table"
        assert label("Critical point 2 B/T", exact=True).input_value() == "0.12"
        other.check()
    finally:
        context.close()
    body = PICK_PLACE | {
        "motion": PICK_PLACE["motion"] | {"lift": 30.0},
        "cycle_time": 0.8,
        "payload": 0.4,
        "basis": "acceleration",
        "critical_points": [{"t": 0.2, "A": 0.5, "B": 0.1}, {"t": 0.7, "A": 0.4, "B": 0.12}],
    }
    _assert_peaks_table(first, _api(server, body).json()["peaks"]["acceleration"])
    # the last inputs are kept: a page opened without the link has them back
    page.goto(f"{server.url}/console")
    page.wait_for_function("document.querySelector('#robot').options.length >= 1")
    assert page.get_by_label("Lift", exact=True).input_value() == "30"
    watched.check()


def test_the_toppra_tab_draws_the_comparison(watched, server, tmp_path):
    page = _open(watched)
    _fill_pick_place(page, **{"Velocity limit": "30000"})
    _schedule(page)
    page.get_by_role("tab", name="TOPP-RA").click()
    page.get_by_label("Gridpoints", exact=True).fill("200")
    page.get_by_role("button", name="Compare", exact=True).click()
    page.wait_for_selector("#panel-toppra[data-state=done]", state="attached", timeout=120_000)
    body = {k: v for k, v in PICK_PLACE.items()} | {
        "gridpoints": 200,
        "velocity_limit": 30000 * 3.141592653589793 / 180,  # the page's deg/s, in rad/s
    }
    truth = httpx.post(f"{server.url}/v1/compare/toppra", json=body, timeout=120).json()
    assert truth["velocity_limit"][0] == pytest.approx(523.5987755982989)
    rows = page.locator("#toppra-comparison tbody tr")
    assert rows.count() == len(truth["methods"])
    for name, m in truth["methods"].items():
        cells = page.locator(f"#toppra-comparison tr[data-method={name}] td").all_inner_texts()
        assert cells[0] == m["status"]
        for i in range(4):
            _assert_shown(cells[2 + i], m["peak_torque_dense"][i])
    for motor in ("1L", "1R", "2L", "2R"):
        assert page.locator(f"#fig-toppra-{motor} canvas").count() >= 1
    assert "view=toppra" in page.url
    _shot(page, tmp_path / "toppra.png")
    # given points: a new schedule on this tab compares again, C_t with them drawn too
    page.get_by_label("Critical points", exact=True).select_option("table")
    page.get_by_role("button", name="Take the answer's points").click()
    _schedule(page)
    page.wait_for_selector("#toppra-comparison tr[data-method=ct_given]", timeout=120_000)
    assert page.locator("#fig-toppra-1L .u-legend").inner_text().count("C_t") == 2
    watched.check()


def test_copy_request_gives_the_body_and_a_curl_line_that_answers_the_same(watched, server):
    page = _open(watched)
    _fill_pick_place(page)
    _schedule(page)
    page.get_by_role("button", name="Copy request").click()
    body = json.loads(page.get_by_label("Request body (JSON)").input_value())
    assert body == PICK_PLACE
    curl = page.get_by_label("curl", exact=True).input_value()
    assert curl.startswith("curl ") and f"{server.url}/v1/schedule" in curl
    if shutil.which("curl"):
        out = subprocess.run(shlex.split(curl), capture_output=True, timeout=120, check=True)
        assert json.loads(out.stdout)["peaks"] == _api(server, PICK_PLACE).json()["peaks"]
    watched.check()


def test_waypoints_adept_and_csv_motions_schedule(watched, server, tmp_path):
    page = _open(watched)
    label = page.get_by_label
    label("Motion", exact=True).select_option(label="Waypoints")
    assert label("Point 4 phi", exact=True).input_value() == "-180"
    label("Blend", exact=True).fill("10")
    label("Cycle time", exact=True).fill("1")
    _schedule(page)
    assert "Scheduled" in page.locator("#status").inner_text()
    # a bad waypoint is marked in its row
    label("Point 2 z", exact=True).fill("-450")
    _schedule(page, expect="error")
    assert "motion.points" in page.locator("#status").inner_text()
    assert page.locator("#points [aria-invalid=true]").count() == 1
    label("Point 2 z", exact=True).fill("-425")
    label("Motion", exact=True).select_option(label="Adept cycle")
    _schedule(page)
    adept = httpx.get(
        f"{server.url}/v1/trajectories/adept", params={"length": "mm", "angle": "deg"}
    ).json()
    body = {"trajectory": adept["trajectory"], "cycle_time": 1.0, "units": UNITS}
    truth = _api(server, body | {"critical_points": "auto", "basis": "torque"})
    _assert_peaks_table(_table(page, "Torque peaks"), truth.json()["peaks"]["torque"])
    csv = tmp_path / "cycle.csv"
    rows = zip(adept["trajectory"]["times"], adept["trajectory"]["poses"], strict=True)
    csv.write_text("t,x,y,z,phi\n" + "".join(f"{t},{','.join(map(str, p))}\n" for t, p in rows))
    label("Motion", exact=True).select_option(label="Upload CSV")
    label("CSV file", exact=True).set_input_files(str(csv))
    _schedule(page)
    assert label("Velocity limit", exact=True).is_disabled()
    _shot(page, tmp_path / "csv.png")
    # TOPP-RA takes no CSV body: the page compares the answer's unscheduled trajectory
    page.get_by_role("tab", name="TOPP-RA").click()
    page.wait_for_selector("#panel-toppra[data-state=done]", state="attached", timeout=120_000)
    assert page.locator("#toppra-comparison tr[data-method=ct_auto] td").first.inner_text() == "ok"
    watched.check(allowed_status=(422,))


def test_stored_robot_profiles_follow_default_and_schedule_by_name(watched, server):
    put = httpx.put(
        f"{server.url}/v1/robots/cell-7",
        json={"parameters": {"payload": 0.35, "tau_max": 8.0}, "description": "gripper G2"},
    )
    assert put.status_code in (200, 201), put.text
    page = _open(watched)
    robot = page.get_by_label("Robot", exact=True)
    page.wait_for_function("document.querySelector('#robot').options.length >= 2")
    options = robot.locator("option").all_inner_texts()
    assert options[0] == "default" and options[1].startswith("cell-7")
    _fill_pick_place(page, Payload="")
    robot.select_option("cell-7")
    _schedule(page)
    body = PICK_PLACE | {"robot": "cell-7"}
    del body["payload"]
    truth = _api(server, body).json()
    assert truth["meta"]["robot"]["name"] == "cell-7"
    _assert_peaks_table(_table(page, "Torque peaks"), truth["peaks"]["torque"])
    # a bad critical point is marked in its cell
    page.get_by_label("Critical points", exact=True).select_option("table")
    page.get_by_role("button", name="Add critical point").click()
    for name, value in (("t/T", "0.5"), ("A", "-3"), ("B/T", "0.1")):
        page.get_by_label(f"Critical point 1 {name}", exact=True).fill(value)
    _schedule(page, expect="error")
    cell = page.get_by_label("Critical point 1 A", exact=True)
    assert cell.get_attribute("aria-invalid") == "true"
    assert "critical_points[0].A" in page.locator("#status").inner_text()
    watched.check(allowed_status=(422,))


def test_every_control_is_labelled_and_the_form_is_keyboard_usable(watched):
    page = _open(watched)
    unlabelled = page.evaluate(
        """() => [...document.querySelectorAll('input, select, textarea, button')]
        .filter(e => !(e.labels && e.labels.length) && !e.getAttribute('aria-label')
                     && !(e.tagName === 'BUTTON' && e.textContent.trim()))
        .map(e => e.outerHTML)"""
    )
    assert not unlabelled, unlabelled
    page.get_by_label("Start", exact=True).focus()
    for _ in range(40):  # Tab reaches the Schedule button; Enter schedules
        if page.evaluate("document.activeElement.id") == "schedule":
            break
        page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.id") == "schedule"
    page.keyboard.press("Enter")
    page.wait_for_selector("main[data-state=done]", state="attached", timeout=120_000)
    tab = page.get_by_role("tab", name="Schedule")
    tab.focus()
    page.keyboard.press("ArrowRight")
    assert page.get_by_role("tab", name="TOPP-RA").get_attribute("aria-selected") == "true"
    watched.check()


# ---- with PMC_API_KEY ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def key_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    srv = _server(tmp_path_factory.mktemp("console-key"), API_KEY)
    yield srv
    srv.stop()


def test_with_an_api_key_the_page_asks_for_it_and_schedules(browser, key_server, tmp_path):
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    w = Watched(context.new_page(), key_server.url)
    try:
        page = w.page
        page.goto(f"{key_server.url}/console")
        key = page.get_by_label("API key", exact=True)
        key.wait_for(state="visible")
        _fill_pick_place(page)
        _schedule(page, expect="error")  # no key yet: 401 beside the key field
        assert key.get_attribute("aria-invalid") == "true"
        assert "401 unauthorized" in page.locator("#status").inner_text()
        key.fill(API_KEY)
        key.dispatch_event("change")
        _schedule(page)
        truth = _api(key_server, PICK_PLACE, key=API_KEY).json()
        _assert_peaks_table(_table(page, "Torque peaks"), truth["peaks"]["torque"])
        page.get_by_role("button", name="Copy request").click()
        curl = page.get_by_label("curl", exact=True).input_value()
        assert '-H "X-API-Key: $PMC_API_KEY"' in curl and API_KEY not in curl
        assert API_KEY not in page.url
        _shot(page, tmp_path / "api_key.png")
        w.check(allowed_status=(401,))
    finally:
        context.close()
