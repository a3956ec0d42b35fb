"""A real server process: uvicorn on a free loopback port, started and stopped per module.

The start-and-wait code is :mod:`tests._server`, shared with the reliability tests and the
load/fault scripts.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator

import pytest
from _server import REPO, Server, free_port, start_server

__all__ = ["REPO", "Server", "free_port", "start_server"]


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    """``python -m app`` (what ``make run`` runs) on a free port."""
    log = tmp_path_factory.mktemp("server") / "server.log"
    srv = start_server([sys.executable, "-m", "app"], log)
    yield srv
    srv.stop()
