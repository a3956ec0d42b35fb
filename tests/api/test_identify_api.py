"""``POST /v1/robots/{name}/identify`` and ``GET /v1/trajectories/excitation`` through HTTP.

The truth is independent of the service: a robot with parameters drawn at random, whose log
is the library's model torques along the excitation motion (``_identification``, shared
with tests/core); the base parameters the service answers must be that robot's
(:func:`pmc_core.base_parameters` of the truth), a stored revision must carry exactly the
answer's parameters, and a schedule by the profile's name must be the schedule of those
parameters given inline.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from _identification import log_of, random_robot

from app.services import identify as identify_service
from pmc_core import PMCParameters, base_parameters, excitation_trajectory
from pmc_core.io.csv import LOG_CSV_HEADER

from .helpers import check_error, post_json, stable

URL = "/v1/robots/{}/identify"


@pytest.fixture(scope="module")
def motion():
    """A short excitation motion (4 s at 1 kHz: 4001 samples; at 2 ms the differentiation of
    the angles alone biases a base parameter by 0.7 %)."""
    return excitation_trajectory(4.0, period=0.001)


@pytest.fixture(scope="module")
def truth():
    return random_robot(np.random.default_rng(20261216))


@pytest.fixture(scope="module")
def log(motion, truth):
    """The truth's noise-free log along the motion, as plain arrays."""
    t, psi, tau = log_of(motion, truth)
    return np.asarray(t), np.asarray(psi), np.asarray(tau)


def log_body(t, psi, tau, **extra):
    return {"log": {"times": t, "motors": psi, "torques": tau}, **extra}


def log_csv(t, psi, tau):
    rows = [",".join(LOG_CSV_HEADER)]
    rows += [
        ",".join(repr(float(v)) for v in (ti, *q, *m)) for ti, q, m in zip(t, psi, tau, strict=True)
    ]
    return ("\n".join(rows) + "\n").encode()


def post_csv(client, url, data, **kw):
    return client.post(url, content=data, headers={"content-type": "text/csv", **kw})


def csv_error(r, **detail):
    """A CSV body's 422 (its message names the file's line, which check_error's leak check
    would take for a traceback's)."""
    assert r.status_code == 422, r.text
    data = r.json()
    assert data["code"] == "invalid_csv", data
    for k, v in detail.items():
        assert data["detail"].get(k) == v, (k, data)
    assert "Traceback" not in r.text and ".py" not in r.text


def test_identifies_the_robot_that_made_the_log(client, log, truth):
    r = post_json(client, URL.format("default"), log_body(*log))
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["status"] == "ok" and answer["stored"] is None
    true_base = base_parameters(truth)
    assert set(answer["base"]) == set(true_base)
    for k, v in true_base.items():
        assert answer["base"][k]["value"] == pytest.approx(v, rel=5e-3), k
    assert answer["period"] == pytest.approx(0.001)
    # the default prior, as meta.robot names it
    default = client.get("/v1/robots/default").json()["parameters"]
    assert answer["meta"]["robot"]["name"] == "default"
    assert answer["meta"]["robot"]["revision"] is None
    assert {"I_arm", "m_nut", "payload"} <= set(answer["unidentifiable"])
    assert answer["parameters"]["I_arm"] == default["I_arm"]["value"]  # kept from the prior


def test_csv_body_gives_the_json_answer(client, log):
    j = post_json(client, URL.format("default"), log_body(*log))
    c = post_csv(client, URL.format("default"), log_csv(*log))
    assert c.status_code == 200, c.text
    assert stable(c.json()) == stable(j.json())


def test_degrees_give_the_radian_answer(client, log):
    t, psi, tau = log
    rad = post_json(client, URL.format("default"), log_body(t, psi, tau)).json()
    deg = post_json(
        client, URL.format("default"), log_body(t, np.degrees(psi), tau, units={"angle": "deg"})
    )
    assert deg.status_code == 200, deg.text
    for k, v in rad["base"].items():
        assert deg.json()["base"][k]["value"] == pytest.approx(v["value"], rel=1e-9), k
    csv = post_csv(
        client, URL.format("default") + "?angle_unit=deg", log_csv(t, np.degrees(psi), tau)
    )
    assert csv.status_code == 200, csv.text
    for k, v in rad["base"].items():
        assert csv.json()["base"][k]["value"] == pytest.approx(v["value"], rel=1e-9), k


def test_store_creates_the_next_revision_and_schedules_use_it(client, log, truth, body):
    prior = {"payload": truth.payload, "tau_max": 9.0}
    first = client.put("/v1/robots/cell-9", json={"parameters": prior})
    assert first.status_code == 201
    r = post_json(client, URL.format("cell-9"), log_body(*log, store=True))
    assert r.status_code == 201, r.text
    answer = r.json()
    assert r.headers["ETag"] == '"cell-9@2"'
    assert r.headers["Location"] == "/v1/robots/cell-9/revisions/2"
    assert answer["stored"]["revision"] == 2 and answer["stored"]["name"] == "cell-9"
    assert answer["meta"]["robot"] == {
        "name": "cell-9", "revision": 1, "sha256": first.json()["sha256"]
    }  # fmt: skip
    stored = client.get(r.headers["Location"])
    assert stored.status_code == 200
    assert stored.json()["parameters"] == answer["parameters"]
    assert stored.json()["sha256"] == answer["stored"]["sha256"]
    assert client.get("/v1/robots/cell-9").json()["revision"] == 2
    # the prior's known values (geometry, limits, the payload) are kept
    assert answer["parameters"]["tau_max"] == 9.0
    assert answer["parameters"]["payload"] == pytest.approx(truth.payload)
    # identified, not the prior: the identified robot's masses are the truth's
    assert answer["parameters"]["m_forearm"] == pytest.approx(truth.m_forearm, rel=5e-3)
    # a schedule by name is the schedule of those parameters given inline
    by_name = post_json(client, "/v1/schedule", {**body, "robot": "cell-9"})
    inline = post_json(client, "/v1/schedule", {**body, "robot": answer["parameters"]})
    assert by_name.status_code == inline.status_code == 200, by_name.text
    a, b = by_name.json(), inline.json()
    assert a["meta"]["robot"]["revision"] == 2
    assert a["meta"]["robot"]["sha256"] == b["meta"]["robot"]["sha256"]
    a.pop("meta"), b.pop("meta")
    assert a == b
    default = post_json(client, "/v1/schedule", body).json()
    default.pop("meta")
    assert default != a  # the profile changed the answer


def test_store_honours_if_match(client, log):
    client.put("/v1/robots/cell-10", json={"parameters": {}})
    client.put("/v1/robots/cell-10", json={"parameters": {"payload": 0.1}})
    stale = post_json(
        client,
        URL.format("cell-10"),
        log_body(*log, store=True),
        headers={"If-Match": '"cell-10@1"'},
    )
    check_error(stale, 412, "precondition_failed", field="If-Match", current='"cell-10@2"')
    assert client.get("/v1/robots/cell-10").json()["revision"] == 2  # nothing stored
    ok = post_json(
        client,
        URL.format("cell-10"),
        log_body(*log, store=True),
        headers={"If-Match": '"cell-10@2"'},
    )
    assert ok.status_code == 201, ok.text
    assert ok.headers["ETag"] == '"cell-10@3"'


def test_csv_store_query(client, log):
    client.put("/v1/robots/cell-11", json={"parameters": {}})
    r = post_csv(client, URL.format("cell-11") + "?store=true", log_csv(*log))
    assert r.status_code == 201, r.text
    assert r.json()["stored"]["revision"] == 2


def test_unknown_robot_and_read_only_default(client, log):
    r = post_json(client, URL.format("no-such-cell"), log_body(*log))
    check_error(r, 404, "unknown_robot", field="name", name="no-such-cell")
    r = post_json(client, URL.format("default"), log_body(*log, store=True))
    check_error(r, 409, "read_only_robot", field="name")
    r = post_json(client, URL.format("bad name!"), log_body(*log))
    check_error(r, 422, "invalid_request", field="name")


def _nan_body(log, field, index, column):
    t, psi, tau = (np.array(a, dtype=float) for a in log)
    target = {"times": t, "motors": psi, "torques": tau}[field]
    if target.ndim == 1:
        target[index] = np.nan
    else:
        target[index, column] = np.nan
    doc = {"log": {"times": t.tolist(), "motors": psi.tolist(), "torques": tau.tolist()}}
    return json.dumps(doc).encode()  # NaN tokens, as Python clients write them


@pytest.mark.parametrize(("field", "index"), [("times", 7), ("motors", 123), ("torques", 1500)])
def test_nan_names_the_field_and_sample(client, log, field, index):
    r = post_json(client, URL.format("default"), _nan_body(log, field, index, 2))
    data = check_error(r, 422, "invalid_trajectory", field=f"log.{field}", index=index)
    assert data["message"].startswith(f"log.{field}[{index}]")


def test_nan_in_a_csv_names_the_line(client, log):
    t, psi, tau = log
    text = log_csv(t, psi, tau).decode().splitlines()
    cells = text[11].split(",")
    cells[6] = "nan"
    text[11] = ",".join(cells)
    r = post_csv(client, URL.format("default"), "\n".join(text).encode())
    csv_error(r, line=12)
    assert r.json()["message"] == "body line 12: column tau2: 'nan' is not finite"


def test_too_few_samples(client, log):
    t, psi, tau = (a[:99] for a in log)
    r = post_json(client, URL.format("default"), log_body(t, psi, tau))
    data = check_error(r, 422, "invalid_trajectory", field="log.times")
    assert "at least 100 samples" in data["message"]


def test_non_uniform_period_names_the_sample(client, log):
    t, psi, tau = log
    t = t.copy()
    t[500:] += 0.00025  # one step of 1.25 ms in a 1 ms log
    r = post_json(client, URL.format("default"), log_body(t, psi, tau))
    check_error(r, 422, "invalid_trajectory", field="log.times", index=500)
    r = post_csv(client, URL.format("default"), log_csv(t, psi, tau))
    csv_error(r, field="log.times", index=500, line=502)


def test_wrong_shapes(client, log):
    t, psi, tau = (np.asarray(a).tolist() for a in log)
    psi[42] = psi[42][:3]
    r = post_json(client, URL.format("default"), log_body(t, psi, tau))
    check_error(r, 422, "invalid_shape", field="log.motors", index=42)
    t, psi, tau = (np.asarray(a).tolist() for a in log)
    r = post_json(client, URL.format("default"), log_body(t, psi, tau[:-1]))
    data = check_error(r, 422, "invalid_shape", field="log.torques")
    assert data["message"].startswith("log.torques: expected shape")
    r = post_json(client, URL.format("default"), {"log": {"times": t, "motors": psi}})
    check_error(r, 422, "missing_field", field="log.torques")


def test_cutoff_is_checked_against_the_sampling_rate(client, log):
    r = post_json(client, URL.format("default"), log_body(*log, cutoff_hz=600.0))  # fs/2 = 500
    check_error(r, 422, "invalid_parameter", field="cutoff_hz")
    r = post_json(client, URL.format("default"), log_body(*log, cutoff_hz="high"))
    check_error(r, 422, "invalid_request", field="cutoff_hz")


def test_query_beside_a_json_body(client, log):
    agree = post_json(client, URL.format("default") + "?store=false&angle_unit=rad", log_body(*log))
    assert agree.status_code == 200, agree.text
    r = post_json(client, URL.format("default") + "?cutoff_hz=10", log_body(*log))
    check_error(r, 422, "invalid_request", field="cutoff_hz", type="conflict")


def test_sample_limit(make_client, log):
    c = make_client(max_samples=1000)
    r = post_json(c, URL.format("default"), log_body(*log))
    check_error(r, 413, "too_many_samples", samples=4001, max_samples=1000)
    r = post_csv(c, URL.format("default"), log_csv(*log))
    check_error(r, 413, "too_many_samples", samples=4001)


def test_the_docs_example_identifies_the_default_robot(client):
    spec = client.get("/openapi.json").json()
    op = spec["paths"]["/v1/robots/{name}/identify"]["post"]
    name = next(iter(op["parameters"][0]["examples"].values()))["value"]
    assert name == "default"
    example = next(iter(op["requestBody"]["content"]["application/json"]["examples"].values()))
    r = client.post(URL.format(name), json=example["value"])
    assert r.status_code == 200, r.text
    for k, v in base_parameters(PMCParameters()).items():  # 5 ms: a few % of bias
        assert r.json()["base"][k]["value"] == pytest.approx(v, rel=0.05), k
    assert "text/csv" in op["requestBody"]["content"]
    assert {p["name"] for p in op["parameters"] if p["in"] == "query"} == {
        "angle_unit", "cutoff_hz", "store"
    }  # fmt: skip
    assert all("default" not in p["schema"] for p in op["parameters"] if p["in"] == "query")


# --- GET /v1/trajectories/excitation -------------------------------------------------------


def test_excitation_answer_validates_and_schedules(client):
    r = client.get("/v1/trajectories/excitation?duration=2&period=0.01")
    assert r.status_code == 200, r.text
    answer = r.json()
    assert set(answer) == {"trajectory", "units", "meta"}
    times = np.array(answer["trajectory"]["times"])
    assert times.shape == (201,) and np.allclose(np.diff(times), 0.01)
    poses = np.array(answer["trajectory"]["poses"])
    assert poses.shape == (201, 4)
    assert np.allclose(poses[0], poses[-1])  # at rest at the same pose at both ends
    s = post_json(client, "/v1/schedule", answer)
    assert s.status_code == 200, s.text
    assert s.json()["cycle_time"] == pytest.approx(2.0)


def test_excitation_is_cached_per_worker(client, monkeypatch):
    url = "/v1/trajectories/excitation?duration=2&period=0.01"
    first = client.get(url)
    import app.services.identify as service

    def not_again(*args, **kwargs):  # a second computation of the same motion is a bug
        raise AssertionError("computed twice")

    monkeypatch.setattr(service, "excitation_trajectory", not_again)
    again = client.get(url)
    assert again.status_code == 200
    assert stable(again.json()) == stable(first.json())
    assert again.json()["meta"]["request_id"] != first.json()["meta"]["request_id"]


def test_excitation_bad_query(client):
    r = client.get("/v1/trajectories/excitation?duration=0.5")
    check_error(r, 422, "invalid_parameter", field="duration")
    r = client.get("/v1/trajectories/excitation?period=-1")
    check_error(r, 422, "invalid_request", field="period", **{"in": "query"})
    r = client.get("/v1/trajectories/excitation?duration=nan")
    check_error(r, 422, "invalid_request", field="duration")
    r = client.get("/v1/trajectories/excitation?duration=2&period=1")
    check_error(r, 422, "invalid_parameter", field="period")


def test_excitation_sample_limit_before_computing(make_client, monkeypatch):
    c = make_client(max_samples=1000)
    calls: list[object] = []
    monkeypatch.setattr(identify_service, "excitation_trajectory", lambda *a, **k: calls.append(a))
    r = c.get("/v1/trajectories/excitation?duration=10&period=0.001")
    check_error(r, 413, "too_many_samples", samples=10001, max_samples=1000)
    assert calls == []  # refused before the motion was computed
    r = c.get("/v1/trajectories/excitation?duration=1e300&period=1e-300")
    check_error(r, 413, "too_many_samples")


def test_a_put_during_identification_is_not_overwritten(client, log, monkeypatch):
    """Without If-Match, storing is guarded by the prior's own ETag: a revision PUT while
    the log is being identified is a 412, not followed by a revision built on the older
    prior."""
    import app.services.identify as service

    client.put("/v1/robots/cell-12", json={"parameters": {}})
    real = service.identify

    def identify_while_someone_puts(*args, **kwargs):
        result = real(*args, **kwargs)
        r = client.put("/v1/robots/cell-12", json={"parameters": {"payload": 0.2}})
        assert r.status_code == 201
        return result

    monkeypatch.setattr(service, "identify", identify_while_someone_puts)
    r = post_json(client, URL.format("cell-12"), log_body(*log, store=True))
    check_error(r, 412, "precondition_failed")
    latest = client.get("/v1/robots/cell-12").json()
    assert latest["revision"] == 2 and latest["parameters"]["payload"] == 0.2
