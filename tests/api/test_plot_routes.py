"""POST /v1/schedule/plot and /v1/compare/toppra/plot: images of the requested size and
format, the JSON endpoint's body and errors."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import pytest

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402

from app.routes.plots import choose_format  # noqa: E402

from .helpers import adept_body  # noqa: E402

SMALL = 201


def _png(resp, size):
    assert resp.status_code == 200, resp.text
    assert resp.headers["content-type"] == "image/png"
    img = Image.open(io.BytesIO(resp.content))
    img.load()
    assert img.size == size


def _svg(resp, size):
    assert resp.status_code == 200, resp.text
    assert resp.headers["content-type"].startswith("image/svg+xml")
    root = ET.fromstring(resp.content)
    assert (root.get("width"), root.get("height")) == (f"{size[0]}px", f"{size[1]}px")


def test_schedule_plot_png_default(client):
    _png(client.post("/v1/schedule/plot", json=adept_body(SMALL)), (1200, 800))


@pytest.mark.parametrize("kind", ["torque", "acceleration", "ct"])
def test_schedule_plot_kinds_svg_by_query(client, kind):
    r = client.post(f"/v1/schedule/plot?format=svg&kind={kind}&width=900&height=600",
                    json=adept_body(SMALL))
    _svg(r, (900, 600))


def test_format_by_accept_header(client):
    body = adept_body(SMALL, basis="acceleration")
    _svg(client.post("/v1/schedule/plot", json=body, headers={"Accept": "image/svg+xml"}),
         (1200, 800))
    _png(client.post("/v1/schedule/plot?width=640&height=480", json=body,
                     headers={"Accept": "image/svg+xml;q=0.4, image/png"}), (640, 480))
    # format= wins over Accept
    _png(client.post("/v1/schedule/plot?format=png", json=body,
                     headers={"Accept": "image/svg+xml"}), (1200, 800))
    r = client.post("/v1/schedule/plot", json=body, headers={"Accept": "application/pdf"})
    assert r.status_code == 406
    assert r.json()["code"] == "not_acceptable"


def test_choose_format_rules():
    assert choose_format(None, None) == "png"
    assert choose_format(None, "*/*") == "png"
    assert choose_format(None, "image/*, image/svg+xml") == "svg"  # explicit beats wildcard
    assert choose_format(None, "image/svg+xml;q=0.9, image/png;q=0.8") == "svg"
    assert choose_format("png", "image/svg+xml") == "png"


def test_schedule_plot_errors_are_the_json_endpoint_errors(client):
    body = adept_body(SMALL)
    body["trajectory"]["poses"][7][0] = -0.1
    r = client.post("/v1/schedule/plot", json=body)
    assert r.status_code == 422
    err = r.json()
    assert err["code"] == "unreachable_pose" and err["detail"]["index"] == 7
    assert err == client.post("/v1/schedule", json=body).json()
    r = client.post("/v1/schedule/plot?kind=torque", json=adept_body(SMALL, basis="acceleration"))
    assert r.status_code == 422
    r = client.post("/v1/schedule/plot?width=10", json=adept_body(SMALL))
    assert r.status_code == 422


def test_compare_plot(client):
    body = adept_body(SMALL, gridpoints=200)
    _png(client.post("/v1/compare/toppra/plot?width=800&height=600", json=body), (800, 600))
