"""Settings from the environment, CORS, and how serve() starts uvicorn from them."""

from __future__ import annotations

from pathlib import Path

import pytest

from app import server
from app.core.settings import Settings, get_settings


def test_settings_from_environment(monkeypatch):
    monkeypatch.setenv("PMC_HOST", "0.0.0.0")
    monkeypatch.setenv("PMC_PORT", "9001")
    monkeypatch.setenv("WORKERS", "3")
    monkeypatch.setenv("PMC_MAX_SAMPLES", "5000")
    monkeypatch.setenv("PMC_MAX_BODY_BYTES", "2048")
    monkeypatch.setenv("PMC_CORS_ORIGINS", "http://hmi.local, http://mes.local")
    monkeypatch.setenv("PMC_LOG_LEVEL", "warning")
    monkeypatch.setenv("PMC_API_KEY", "k1")
    s = Settings()
    assert (s.host, s.port, s.workers, s.max_samples, s.max_body_bytes) == (
        "0.0.0.0",
        9001,
        3,
        5000,
        2048,
    )
    assert s.cors_origin_list == ["http://hmi.local", "http://mes.local"]
    assert s.log_level == "warning" and s.api_key.get_secret_value() == "k1"
    assert s.docs_url == "http://127.0.0.1:9001/docs"
    monkeypatch.setenv("PMC_WORKERS", "4")  # the prefixed name wins
    assert Settings().workers == 4


@pytest.mark.parametrize(
    ("name", "value"), [("PMC_PORT", "-1"), ("WORKERS", "0"), ("PMC_LOG_LEVEL", "loud")]
)
def test_bad_settings_fail_at_start(monkeypatch, name, value):
    monkeypatch.setenv(name, value)
    with pytest.raises(ValueError):
        Settings()


def test_get_settings_is_cached():
    assert get_settings() is get_settings()


def test_serve_runs_uvicorn_from_settings(monkeypatch, caplog):
    calls = []
    configs = []
    monkeypatch.setattr(server.uvicorn, "run", lambda target, **kw: calls.append((target, kw)))
    # this process's logging stays pytest's (caplog needs propagation to the root logger)
    monkeypatch.setattr(server.logging.config, "dictConfig", configs.append)
    monkeypatch.delenv("PROMETHEUS_MULTIPROC_DIR", raising=False)
    monkeypatch.setattr(
        server, "get_settings", lambda: Settings(port=8123, workers=2, access_log=False)
    )
    with caplog.at_level("INFO", logger="app"):
        assert server.serve() == 0
    # two workers: a fresh directory for their metrics, which /metrics sums
    shared = server.os.environ.pop("PROMETHEUS_MULTIPROC_DIR")
    assert Path(shared).is_dir() and not any(Path(shared).iterdir())
    Path(shared).rmdir()
    assert configs == [calls[0][1]["log_config"]]
    target, kw = calls[0]
    assert target == "app.main:create_app" and kw["factory"] is True
    assert (kw["host"], kw["port"], kw["workers"], kw["access_log"]) == (
        "127.0.0.1",
        8123,
        2,
        False,
    )
    assert "docs at http://127.0.0.1:8123/docs" in caplog.text


def test_cors_only_when_configured(make_client):
    pre = {"Origin": "http://hmi.local", "Access-Control-Request-Method": "POST"}
    off = make_client().options("/v1/schedule", headers=pre)
    assert "access-control-allow-origin" not in off.headers
    on = make_client(cors_origins="http://hmi.local").options("/v1/schedule", headers=pre)
    assert on.status_code == 200
    assert on.headers["access-control-allow-origin"] == "http://hmi.local"
