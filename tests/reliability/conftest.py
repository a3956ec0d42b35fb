"""Fixtures of the reliability tests: real uvicorn processes on free loopback ports.

Every server here binds 127.0.0.1 only and is stopped by the fixture (SIGINT, then kill), so
a failed test never leaves a process behind. ``served(...)`` starts one with extra settings.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import pytest

from app.config import Settings
from app.main import create_app

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

REPO = Path(__file__).resolve().parents[2]
#: The API key the fuzzed and secured servers run with.
API_KEY = "reliability-test-key"


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class Server:
    process: subprocess.Popen[bytes]
    url: str
    log: Path

    def stop(self, timeout: float = 20.0) -> int:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)
        return int(self.process.returncode)


def start_uvicorn(
    log: Path, *, workers: int = 1, env: dict[str, str] | None = None, timeout: float = 90.0
) -> Server:
    """``uvicorn --factory app.main:create_app`` on 127.0.0.1:<free port>, ready (/readyz)."""
    port = free_port()
    full_env = {
        **os.environ, "PMC_HOST": "127.0.0.1", "PMC_PORT": str(port), "PMC_API_KEY": "",
        "PMC_ACCESS_LOG": "false", "PMC_LOG_LEVEL": "warning", **(env or {}),
    }
    cmd = [
        sys.executable, "-m", "uvicorn", "--factory", "app.main:create_app",
        "--host", "127.0.0.1", "--port", str(port), "--workers", str(workers),
        "--log-level", "warning", "--no-access-log", "--no-server-header",
    ]
    out = log.open("wb")
    proc = subprocess.Popen(cmd, cwd=REPO, env=full_env, stdout=out, stderr=subprocess.STDOUT)
    server = Server(proc, f"http://127.0.0.1:{port}", log)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"server exited with {proc.returncode}:\n{log.read_text()}")
        try:
            if httpx.get(f"{server.url}/readyz", timeout=1.0).status_code == 200:
                return server
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    server.stop()
    raise RuntimeError(f"server not ready after {timeout} s:\n{log.read_text()}")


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
