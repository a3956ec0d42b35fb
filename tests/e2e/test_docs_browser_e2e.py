"""The docs page as its users use it: Debian's Chromium, driven by Playwright, on a real
uvicorn process. Every operation of ``/docs`` is expanded, "Try it out", "Execute" with the
example the page shows, and must answer 2xx with its documented content type; with
``PMC_API_KEY`` set, the same after "Authorize".

Before the interop fix, 5 of the 11 operations answered 422 here: Swagger UI sends every query
parameter that has a default (``length_unit=m`` beside a JSON body was refused), and the
bodies of ``/v1/simulate`` and ``/v1/cycle-time/minimum`` had no example, so the page filled
the schema's placeholders.
"""

from __future__ import annotations

import io
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from _server import Server, start_server

pytestmark = pytest.mark.slow

CHROMIUM = "/usr/bin/chromium"
#: As the machine's own probe starts it: headless, and no connections to the closed network.
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]  # fmt: skip
API_KEY = "docs-browser-key"


def _require_browser() -> None:
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} is missing: `make test` installs it (scripts/system-packages.sh)")
    pytest.importorskip("playwright.sync_api", reason="the dev extra installs playwright")


@pytest.fixture(scope="module", params=[None, API_KEY], ids=["open", "api-key"])
def docs_server(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[tuple[Server, str | None]]:
    key = request.param
    log = tmp_path_factory.mktemp("docs-browser") / "server.log"
    srv = start_server([sys.executable, "-m", "app"], log, env={"PMC_API_KEY": key or ""})
    yield srv, key
    srv.stop()


def _example_path(path: str, op: dict[str, Any]) -> str:
    """The path Swagger UI requests: its path parameters filled with the spec's examples."""
    for param in op.get("parameters", []):
        if param["in"] == "path":
            value = next(iter(param["examples"].values()))["value"]
            path = path.replace("{" + param["name"] + "}", str(value))
    return path


def _expected(path: str, op: dict[str, Any]) -> tuple[set[int], set[str]]:
    """The statuses an answer from "Try it out" may have, and its content types: the
    documented 2xx; for the robot routes, whose path example is the read-only built-in robot
    ``default``, also its documented 404 (no revision 1) and 409 (read-only)."""
    codes = {int(c) for c in op["responses"] if c.isdigit()}
    ok = {c for c in codes if 200 <= c < 300}
    # the examples name the built-in robot (read-only) and a schedule id none is stored under
    if (
        path.startswith(("/v1/robots/", "/v1/schedules/"))
        and path != "/v1/robots/default"
        or not ok
    ):
        ok |= codes & {404, 409}
    types: set[str] = set()
    for c in ok:
        types |= set(op["responses"][str(c)].get("content", {}))
    return ok, types or {"application/json"}


def _authorize(page: Any, key: str) -> None:
    page.locator("button.authorize").first.click()
    modal = page.locator(".modal-ux")
    modal.locator("input").first.fill(key)
    modal.locator("button.authorize").first.click()
    modal.locator("button.btn-done").first.click()


def test_every_operation_answers_from_try_it_out(docs_server, tmp_path) -> None:
    _require_browser()
    from playwright.sync_api import sync_playwright

    srv, key = docs_server
    spec = httpx.get(f"{srv.url}/openapi.json").json()
    ops = {
        op["operationId"]: (method.upper(), _example_path(path, op), *_expected(path, op))
        for path, item in spec["paths"].items()
        for method, op in item.items()
    }
    answered: dict[str, tuple[int, str]] = {}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.goto(f"{srv.url}/docs")
            page.wait_for_selector(".opblock")
            if key:
                _authorize(page, key)
            blocks = page.locator(".opblock")
            assert blocks.count() == len(ops)
            for i in range(blocks.count()):
                block = blocks.nth(i)
                op_id = str(block.get_attribute("id")).split("-", 2)[2]
                method, path, statuses, types = ops[op_id]
                block.locator(".opblock-summary").first.click()
                try_out = block.locator("button.try-out__btn")
                if try_out.count() and try_out.first.inner_text().strip() == "Try it out":
                    try_out.first.click()
                url = f"{srv.url}{path}"

                def ours(r: Any, url: str = url, method: str = method) -> bool:
                    return r.url.split("?")[0] == url and r.request.method == method

                with page.expect_response(ours, timeout=120_000) as info:
                    block.locator("button.execute").first.click()
                response = info.value
                ctype = response.headers.get("content-type", "").split(";")[0]
                answered[op_id] = (response.status, ctype)
                assert response.status in statuses, (op_id, response.status, response.text())
                assert response.status == 204 or ctype in types, (op_id, ctype, types)
                # the page shows the answer's code too
                shown = block.locator(".live-responses-table tbody .response-col_status").first
                shown.wait_for()
                assert shown.inner_text().strip().startswith(str(response.status))
                if op_id == "schedule_trajectory":
                    shot = block.screenshot()
            (tmp_path / "schedule_trajectory.png").write_bytes(shot)
        finally:
            browser.close()
    assert set(answered) == set(ops)
    _assert_not_blank(shot)


def _assert_not_blank(png: bytes) -> None:
    """The screenshot has content: many distinct grey levels, not one flat colour."""
    import numpy as np
    from matplotlib.image import imread

    image = imread(io.BytesIO(png), format="png")
    grey = image[..., :3].mean(axis=2)
    assert image.shape[0] > 200 and image.shape[1] > 400
    assert grey.std() > 0.05, grey.std()
    assert len(np.unique(np.round(grey * 255))) > 20
