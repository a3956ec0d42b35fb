"""A real server process: uvicorn on a free loopback port, started and stopped per module."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest

REPO = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class Server:
    process: subprocess.Popen[str]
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


def start_server(cmd: list[str], log: Path, *, cwd: Path = REPO, env: dict[str, str] | None = None,
                 port: int | None = None, timeout: float = 60.0) -> Server:
    """Start ``cmd`` with ``PMC_PORT`` set, wait until ``/readyz`` answers 200."""
    port = port or free_port()
    full_env = {**os.environ, "PMC_HOST": "127.0.0.1", "PMC_PORT": str(port),
                "PMC_ACCESS_LOG": "false", "PMC_API_KEY": "", **(env or {})}
    out = log.open("w")
    proc = subprocess.Popen(cmd, cwd=cwd, env=full_env, stdout=out, stderr=subprocess.STDOUT,
                            text=True)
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


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    """``python -m pmc_core`` (what ``make run`` runs) on a free port."""
    log = tmp_path_factory.mktemp("server") / "server.log"
    srv = start_server([sys.executable, "-m", "pmc_core"], log)
    yield srv
    srv.stop()
