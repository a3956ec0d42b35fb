"""POST /v1/schedule/plot and /v1/compare/toppra/plot: images of the requested size and
format, the JSON endpoint's body and errors."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402

from app.services.plots import choose_format  # noqa: E402

from .helpers import adept_body, stable, without_request_id  # noqa: E402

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
    r = client.post(
        f"/v1/schedule/plot?format=svg&kind={kind}&width=900&height=600", json=adept_body(SMALL)
    )
    _svg(r, (900, 600))


def test_format_by_accept_header(client):
    body = adept_body(SMALL, basis="acceleration")
    _svg(
        client.post("/v1/schedule/plot", json=body, headers={"Accept": "image/svg+xml"}),
        (1200, 800),
    )
    _png(
        client.post(
            "/v1/schedule/plot?width=640&height=480",
            json=body,
            headers={"Accept": "image/svg+xml;q=0.4, image/png"},
        ),
        (640, 480),
    )
    # format= wins over Accept
    _png(
        client.post("/v1/schedule/plot?format=png", json=body, headers={"Accept": "image/svg+xml"}),
        (1200, 800),
    )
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
    assert without_request_id(err) == without_request_id(
        client.post("/v1/schedule", json=body).json()
    )
    r = client.post("/v1/schedule/plot?kind=torque", json=adept_body(SMALL, basis="acceleration"))
    assert r.status_code == 422
    r = client.post("/v1/schedule/plot?width=10", json=adept_body(SMALL))
    assert r.status_code == 422


def test_compare_plot(client):
    body = adept_body(SMALL, gridpoints=200)
    _png(client.post("/v1/compare/toppra/plot?width=800&height=600", json=body), (800, 600))


# --------------------------------------------------------------------------- text/csv bodies


def _csv(samples=SMALL, **units):
    from pmc_core import adept_cycle
    from pmc_core.io.csv import to_csv

    tr = adept_cycle(samples=samples)
    return to_csv(tr.times, tr.poses, **units)


def test_schedule_csv_body_answers_as_the_json_body(client):
    csv = _csv()
    r = client.post(
        "/v1/schedule?basis=acceleration", content=csv, headers={"content-type": "text/csv"}
    )
    assert r.status_code == 200, r.text
    # repr-precision CSV holds the same floats as the JSON body: the same answer, exactly
    ref = client.post("/v1/schedule", json=adept_body(SMALL, basis="acceleration"))
    assert stable(r.json()) == stable(ref.json())


def test_schedule_csv_units_and_options(client):
    csv = _csv(length_unit="mm", angle_unit="deg")
    r = client.post(
        "/v1/schedule?length_unit=mm&angle_unit=deg&cycle_time=0.5&include=summary",
        content=csv,
        headers={"content-type": "text/csv; charset=utf-8"},
    )
    assert r.status_code == 200, r.text
    got = r.json()
    assert got["units"] == {"length": "mm", "angle": "deg"} and got["cycle_time"] == 0.5
    ref = client.post("/v1/schedule?include=summary", json=adept_body(SMALL, cycle_time=0.5)).json()
    assert got["peaks"]["torque"]["scheduled"] == pytest.approx(
        ref["peaks"]["torque"]["scheduled"], rel=1e-9
    )


@pytest.mark.parametrize(
    "edit,line,code",
    [
        (lambda rows: rows.__setitem__(0, "t,x,y,z"), 1, "invalid_csv"),
        (lambda rows: rows.__setitem__(6, "0.1,0.2"), 7, "invalid_csv"),
        (lambda rows: rows.__setitem__(9, rows[9].replace(",", ",-", 1)), 10, "invalid_csv"),
    ],
)
def test_schedule_csv_errors_name_the_line(client, edit, line, code):
    rows = _csv().splitlines()
    edit(rows)
    r = client.post("/v1/schedule", content="\n".join(rows), headers={"content-type": "text/csv"})
    assert r.status_code == 422
    err = r.json()
    assert err["code"] == code and err["detail"]["line"] == line
    assert err["message"].startswith(f"body line {line}: ")


def test_plot_routes_take_csv_bodies(client):
    r = client.post(
        "/v1/schedule/plot?format=svg&width=700&height=500",
        content=_csv(),
        headers={"content-type": "text/csv"},
    )
    _svg(r, (700, 500))


def test_spec_documents_the_csv_body(client):
    op = client.get("/openapi.json").json()["paths"]["/v1/schedule"]["post"]
    assert set(op["requestBody"]["content"]) == {"application/json", "text/csv"}
    assert {"length_unit", "angle_unit"} <= {p["name"] for p in op["parameters"]}
    plot = client.get("/openapi.json").json()["paths"]["/v1/schedule/plot"]["post"]
    assert {"image/png", "image/svg+xml"} <= set(plot["responses"]["200"]["content"])


@pytest.mark.parametrize("url", ["/v1/schedule", "/v1/schedule/plot?format=svg"])
@pytest.mark.parametrize(
    ("query", "field", "kind", "where"),
    [
        ("payload=0.5", "payload", "conflict", "payload"),
        ("angle_unit=deg", "angle_unit", "conflict", "units.angle"),
        ("basis=acceleration", "basis", "conflict", "basis"),
        ("payload=null&payload=null", "payload", "repeated", None),
    ],
)
def test_csv_query_parameters_that_contradict_a_json_body_are_rejected(
    client, url, query, field, kind, where
):
    """The CSV body's query parameters were silently ignored with a JSON body: a client
    sending ?payload=0.5 got an answer without payload (schemathesis: a schema-violating
    ?payload=null accepted). A value the JSON body contradicts is a 422 naming both."""
    sep = "&" if "?" in url else "?"
    r = client.post(f"{url}{sep}{query}", json=adept_body(SMALL))
    assert r.status_code == 422, r.text
    err = r.json()
    assert err["code"] == "invalid_request"
    assert err["detail"]["field"] == field
    assert err["detail"]["in"] == "query"
    assert err["detail"]["type"] == kind
    if where is not None:
        assert err["detail"]["body_field"] == where
        assert f"conflicts with the JSON body's {where}" in err["message"]
    # the same query with a CSV body is taken
    r = client.post(
        f"{url}{sep}{query.split('&')[0]}".replace("payload=null", "payload=0.5"),
        content=_csv(),
        headers={"content-type": "text/csv"},
    )
    assert r.status_code == 200, r.text


@pytest.mark.parametrize("url", ["/v1/schedule", "/v1/schedule/plot?format=svg"])
@pytest.mark.parametrize(
    ("query", "extra"),
    [
        ("length_unit=m&angle_unit=rad", {}),  # what Swagger UI and generated clients sent
        ("angle_unit=deg", {"units": {"length": "m", "angle": "deg"}}),
        ("payload=0.5", {"payload": 0.5}),
        ("payload=0.5&gain=2", {"payload": 0.5, "gain": 2.0}),
        ("basis=torque", {}),  # the body's default
    ],
)
def test_csv_query_parameters_that_agree_with_a_json_body_are_accepted(client, url, query, extra):
    """A query value equal to the JSON body's own (or its default) changes nothing, so it
    is not ignored: the answer is the one without the query."""
    sep = "&" if "?" in url else "?"
    body = {**adept_body(SMALL), **extra}
    if "units" in extra:  # adept_body's poses are in rad
        body["trajectory"] = {
            "times": body["trajectory"]["times"],
            "poses": [[*p[:3], float(np.degrees(p[3]))] for p in body["trajectory"]["poses"]],
        }
    with_query = client.post(f"{url}{sep}{query}", json=body)
    without = client.post(url, json=body)
    assert with_query.status_code == without.status_code == 200, with_query.text
    if "plot" not in url:  # figures carry render ids; the numbers must be the same
        assert stable(with_query.json()) == stable(without.json())


@pytest.mark.parametrize("route", ["/v1/schedule/plot", "/v1/compare/toppra/plot"])
def test_plot_routes_take_every_field_of_the_json_body(client, route):
    """The plot of a body is the schedule of that body: max_jerk_ratio is not dropped (the
    plot routes once had their own copy of the request path and ignored it)."""
    body = {**adept_body(SMALL), "max_jerk_ratio": 2.0}
    json_route = route.removesuffix("/plot")
    plot, answer = client.post(route, json=body), client.post(json_route, json=body)
    assert answer.status_code in (200, 422)
    if answer.status_code == 422:
        assert plot.status_code == 422
        assert without_request_id(plot.json()) == without_request_id(answer.json())
    else:
        assert plot.status_code == 200


@pytest.mark.parametrize("query", ["cycle_time=inf", "cycle_time=nan", "gain=inf", "payload=nan"])
def test_a_non_finite_csv_query_option_is_refused_not_dropped(client, query):
    """orjson writes inf/nan as null, the option's "default": ?cycle_time=inf with a CSV
    body answered the default cycle time. Now a 422 naming the option."""
    r = client.post(
        f"/v1/schedule?include=summary&{query}",
        content=_csv(),
        headers={"content-type": "text/csv"},
    )
    assert r.status_code == 422, r.text
    assert r.json()["detail"]["field"] == query.split("=")[0]


@pytest.mark.parametrize("extra", [{"output": {"period": 0.01}}, {"axis_limits": {"torque": 5.0}}])
def test_the_figure_refuses_what_it_would_not_draw(client, extra):
    r = client.post("/v1/schedule/plot?format=svg", json={**adept_body(SMALL), **extra})
    assert r.status_code == 422, r.text
    assert r.json()["detail"]["field"] == next(iter(extra))
