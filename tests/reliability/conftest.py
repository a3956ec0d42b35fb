"""Fixtures of the reliability tests: real uvicorn processes on free loopback ports.

Every server here binds 127.0.0.1 only and is stopped by the fixture (SIGINT, then kill), so
a failed test never leaves a process behind. ``served(...)`` starts one with extra settings.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from _server import REPO, Server, start_uvicorn

from app.core.settings import Settings
from app.main import create_app

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

__all__ = ["API_KEY", "REPO", "Server", "start_uvicorn"]

#: The API key the fuzzed and secured servers run with.
API_KEY = "reliability-test-key"


@pytest.fixture
def served(tmp_path: Path) -> Iterator[Callable[..., Server]]:
    """``served(workers=1, **env)``: a started server, stopped after the test."""
    started: list[Server] = []

    def start(workers: int = 1, **env: str) -> Server:
        srv = start_uvicorn(tmp_path / f"server{len(started)}.log", workers=workers, env=env)
        started.append(srv)
        return srv

    yield start
    for srv in started:
        srv.stop()


@pytest.fixture
def make_client() -> Iterator[Callable[..., TestClient]]:
    """``make_client(**settings)``: a started in-process TestClient (500s answered, not raised)."""
    opened: list[TestClient] = []

    def make(**overrides: Any) -> TestClient:
        c = TestClient(create_app(Settings(**overrides)), raise_server_exceptions=False)
        c.__enter__()
        opened.append(c)
        return c

    yield make
    for c in opened:
        c.__exit__(None, None, None)
