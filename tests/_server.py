"""Real server processes for the e2e and reliability tests and the load/fault scripts.

One copy of the start-and-wait code: a command (``python -m app``, uvicorn with
``--workers N``, or ``docker/service.sh start``) on 127.0.0.1 and a free port, ready once
``/readyz`` answers 200, stopped with SIGINT (then SIGKILL). Nothing here binds another
address. Importable as ``_server`` from the conftests (``tests/`` is on ``sys.path`` under
pytest) and as ``tests._server`` from ``bench/``.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import httpx

__all__ = ["REPO", "Server", "free_port", "start_server", "start_uvicorn", "uvicorn_command"]

REPO = Path(__file__).resolve().parents[1]
#: Environment every test server gets (before the caller's): loopback, no key, quiet.
BASE_ENV = {"PMC_HOST": "127.0.0.1", "PMC_API_KEY": "", "PMC_ACCESS_LOG": "false"}


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class Server:
    """A started server process and its base URL."""

    process: subprocess.Popen[bytes]
    url: str
    log: Path

    def stop(self, timeout: float = 20.0) -> int:
        """SIGINT (uvicorn's graceful shutdown), SIGKILL after ``timeout``; the exit code."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)
        return int(self.process.returncode)


def uvicorn_command(port: int, workers: int = 1) -> list[str]:
    """``uvicorn --factory app.main:create_app`` on 127.0.0.1:``port``, quiet."""
    return [
        sys.executable, "-m", "uvicorn", "--factory", "app.main:create_app",
        "--host", "127.0.0.1", "--port", str(port), "--workers", str(workers),
        "--log-level", "warning", "--no-access-log", "--no-server-header",
    ]  # fmt: skip


def start_server(
    cmd: list[str],
    log: Path,
    *,
    cwd: Path = REPO,
    env: dict[str, str] | None = None,
    port: int | None = None,
    timeout: float = 90.0,
    workers: int = 1,
) -> Server:
    """Start ``cmd`` with ``PMC_PORT`` set and wait until ``/readyz`` answers 200; with
    several ``workers`` a few more probes, since each worker warms up on its own."""
    port = port or free_port()
    full_env = {**os.environ, **BASE_ENV, "PMC_PORT": str(port), **(env or {})}
    with log.open("wb") as out:  # the child keeps its own descriptor
        proc = subprocess.Popen(cmd, cwd=cwd, env=full_env, stdout=out, stderr=subprocess.STDOUT)
    server = Server(proc, f"http://127.0.0.1:{port}", log)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"server exited with {proc.returncode}:\n{log.read_text()[-4000:]}")
        try:
            if httpx.get(f"{server.url}/readyz", timeout=1.0).status_code == 200:
                for _ in range(4 * (workers - 1)):
                    httpx.get(f"{server.url}/readyz", timeout=5.0)
                return server
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    server.stop()
    raise RuntimeError(f"server not ready after {timeout} s:\n{log.read_text()[-4000:]}")


def start_uvicorn(
    log: Path, *, workers: int = 1, env: dict[str, str] | None = None, timeout: float = 90.0
) -> Server:
    """:func:`uvicorn_command` on a free port, ready (``PMC_LOG_LEVEL=warning``)."""
    port = free_port()
    return start_server(
        uvicorn_command(port, workers), log, port=port, timeout=timeout, workers=workers,
        env={"PMC_LOG_LEVEL": "warning", **(env or {})},
    )  # fmt: skip
