"""The robot profile store itself (:class:`app.store.RobotStore`), on a SQLite file and on a
real PostgreSQL server (``database_url``: both): concurrent PUTs, reads after delete, the
revision cache, the same answers through the app on either database."""

from __future__ import annotations

import threading
from collections.abc import Iterator

import pytest

from app.store import (
    PreconditionFailed,
    ReadOnlyRobot,
    RobotStore,
    UnknownRevision,
    UnknownRobot,
    parameters_sha256,
)
from pmc_core import PMCParameters

from .helpers import adept_body, post_json

PUTS = 20


@pytest.fixture
def store(database_url: str) -> Iterator[RobotStore]:
    s = RobotStore(database_url)
    s.open()
    yield s
    s.dispose()


def _concurrent_puts(store: RobotStore, name: str, n: int) -> list[int]:
    """``n`` threads PUT ``name`` at once (released together); the revisions they got."""
    barrier = threading.Barrier(n)
    got: list[int] = []
    errors: list[BaseException] = []

    def put(i: int) -> None:
        barrier.wait()
        try:
            got.append(store.put(name, PMCParameters(tau_max=5.0 + i)).revision)
        except BaseException as exc:  # reported below
            errors.append(exc)

    threads = [threading.Thread(target=put, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    return got


def test_concurrent_puts_give_consecutive_revisions(store):
    """20 PUTs of a new name at once, then 20 more of the existing name: 1..40, each once,
    and each revision holds the parameters its own PUT sent."""
    first = _concurrent_puts(store, "cell-7", PUTS)
    more = _concurrent_puts(store, "cell-7", PUTS)
    assert sorted(first + more) == list(range(1, 2 * PUTS + 1))
    assert store.latest("cell-7").revision == 2 * PUTS
    fresh = RobotStore(str(store.url.render_as_string(hide_password=False)))  # no cache
    taus = sorted(fresh.revision("cell-7", r).parameters.tau_max for r in range(1, 2 * PUTS + 1))
    assert taus == sorted([5.0 + i for i in range(PUTS)] * 2)
    fresh.dispose()


def test_profiles_round_trip_and_errors(store):
    params = PMCParameters(tau_max=8.0, m_arm=1.7, b_motor=3.1e-4)
    p = store.put("cell-7", params, description="gripper G2")
    assert (p.revision, p.etag, p.sha256) == (1, '"cell-7@1"', parameters_sha256(params))
    fresh = RobotStore(str(store.url.render_as_string(hide_password=False)))
    got = fresh.latest("cell-7")
    assert got == p and got.parameters == params  # float for float, through the database
    with pytest.raises(PreconditionFailed):
        fresh.put("cell-7", params, if_match='"cell-7@7"')
    assert fresh.latest("cell-7").revision == 1
    with pytest.raises(ReadOnlyRobot):
        fresh.put("default", params)
    with pytest.raises(UnknownRevision):
        fresh.revision("cell-7", 2)
    with pytest.raises(UnknownRobot):
        fresh.latest("ghost")
    fresh.delete("cell-7")
    with pytest.raises(UnknownRobot):
        store.latest("cell-7")  # the other store (its cache) sees the delete at once
    assert store.revision("cell-7", 1) == p
    assert [x.name for x in store.list()] == []
    fresh.dispose()


def test_cache_serves_revisions_without_the_database(store):
    p = store.put("cell-7", PMCParameters(tau_max=8.0))
    store.dispose()
    store.engine.dispose()
    calls: list[str] = []
    real_connect, real_raw = store.engine.connect, store.engine.raw_connection

    def counting_connect():  # type: ignore[no-untyped-def]
        calls.append("connect")
        return real_connect()

    def counting_raw():  # type: ignore[no-untyped-def]
        calls.append("connect")
        return real_raw()

    store.engine.connect = counting_connect  # type: ignore[method-assign]
    store.engine.raw_connection = counting_raw  # type: ignore[method-assign]
    assert store.resolve("cell-7", 1) is p  # pinned and cached: no database call
    assert calls == []
    assert store.resolve("cell-7") is p  # latest: one lookup of the revision number
    assert calls == ["connect"]


def test_the_app_answers_alike_on_either_database(make_client, database_url):
    c = make_client(database_url=database_url)
    assert c.get("/readyz").json()["checks"]["database"] == "ok"
    r = c.put("/v1/robots/cell-7", json={"parameters": {"tau_max": 8.0}})
    assert r.status_code == 201 and r.headers["etag"] == '"cell-7@1"'
    small = adept_body(101)
    named = post_json(c, "/v1/schedule?include=summary", {**small, "robot": "cell-7"}).json()
    inline = post_json(c, "/v1/schedule?include=summary", {**small, "robot": {"tau_max": 8.0}})
    assert {k: v for k, v in named.items() if k != "meta"} == {
        k: v for k, v in inline.json().items() if k != "meta"
    }
    assert named["meta"]["robot"]["sha256"] == r.json()["sha256"]
    assert c.delete("/v1/robots/cell-7").status_code == 204
    assert c.get("/v1/robots/cell-7").status_code == 404
    assert c.get("/v1/robots/cell-7/revisions/1").status_code == 200
