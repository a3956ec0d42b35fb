"""A throwaway PostgreSQL server for the tests: Debian's ``postgresql`` binaries, a data
directory and a Unix socket in a temporary directory, no TCP port, stopped at the end.

PostgreSQL refuses to run as root, and the tests run as root in CI: then ``initdb`` and
``pg_ctl`` run as the unprivileged user ``nobody`` (``runuser -u nobody --``), which owns the
data and socket directories. Importable as ``_postgres`` from the conftests, like
:mod:`_server`.
"""

from __future__ import annotations

import glob
import os
import pwd
import shutil
import subprocess
import tempfile
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

__all__ = ["PostgresServer", "find_bindir", "postgres_server"]

#: The unprivileged user the server runs as when the tests run as root.
UNPRIVILEGED = "nobody"


def find_bindir() -> Path | None:
    """Directory of ``initdb`` and ``pg_ctl``: on ``PATH``, else Debian's
    ``/usr/lib/postgresql/<version>/bin`` of the highest version installed."""
    initdb = shutil.which("initdb")
    if initdb and shutil.which("pg_ctl"):
        return Path(initdb).parent
    found = sorted(
        glob.glob("/usr/lib/postgresql/*/bin/initdb"),
        key=lambda p: [int(x) if x.isdigit() else 0 for x in Path(p).parts[-3].split(".")],
    )
    return Path(found[-1]).parent if found else None


@dataclass
class PostgresServer:
    """A running server: its socket directory and the superuser ``postgres``; it can be
    stopped, started and restarted (``pg_ctl``) to test what the service does meanwhile."""

    socket_dir: Path
    bindir: Path
    data_dir: Path
    options: str

    def pg_ctl(self, *args: str) -> None:
        """``pg_ctl -D <data> -w <args>`` as the server's user (``start`` with its options)."""
        extra = ["-o", self.options, "-l", str(self.socket_dir / "server.log")]
        cmd = [str(self.bindir / "pg_ctl"), "-D", str(self.data_dir), "-w", "-t", "60", *args]
        if args and args[0] in ("start", "restart"):
            cmd += extra
        subprocess.run(_as_user(cmd), check=True, capture_output=True, cwd=self.data_dir.parent)

    def restart(self) -> None:
        """``pg_ctl restart -m fast``: every client connection is closed by the server."""
        self.pg_ctl("restart", "-m", "fast")

    def stop(self) -> None:
        self.pg_ctl("stop", "-m", "fast")

    def start(self) -> None:
        self.pg_ctl("start")

    def url(self, database: str = "postgres") -> str:
        """SQLAlchemy URL (psycopg 3) of ``database`` over the Unix socket."""
        return f"postgresql+psycopg://postgres@/{database}?host={self.socket_dir}"

    def new_database(self) -> str:
        """A fresh empty database; its SQLAlchemy URL."""
        import psycopg

        name = f"t_{uuid.uuid4().hex[:12]}"
        with psycopg.connect(
            host=str(self.socket_dir), user="postgres", dbname="postgres", autocommit=True
        ) as conn:
            conn.execute(f'CREATE DATABASE "{name}"')
        return self.url(name)


def _as_user(cmd: list[str]) -> list[str]:
    if os.geteuid() != 0:
        return cmd
    return ["runuser", "-u", UNPRIVILEGED, "--", *cmd]


@contextmanager
def postgres_server() -> Iterator[PostgresServer]:
    """Start a server (``initdb``, ``pg_ctl start``), yield it, stop it and remove its files.
    Raises :class:`RuntimeError` when PostgreSQL is not installed or does not start."""
    bindir = find_bindir()
    if bindir is None:
        raise RuntimeError(
            "PostgreSQL is not installed (no initdb on PATH nor in /usr/lib/postgresql/*/bin);"
            " `make test` installs Debian's postgresql when it runs as root"
        )
    root = Path(tempfile.mkdtemp(prefix="pmc-pg-"))
    root.chmod(0o755)  # the unprivileged user must reach its directories inside
    data, sock = root / "data", root / "sock"
    data.mkdir()
    sock.mkdir()
    if os.geteuid() == 0:
        user = pwd.getpwnam(UNPRIVILEGED)
        for d in (data, sock):
            os.chown(d, user.pw_uid, user.pw_gid)
    log = sock / "server.log"
    run = {"check": True, "capture_output": True, "text": True, "cwd": root}
    try:
        subprocess.run(
            _as_user(
                [str(bindir / "initdb"), "-D", str(data), "-U", "postgres", "-A", "trust",
                 "-E", "UTF8", "--no-sync"]
            ),
            **run,
        )  # fmt: skip
        opts = f"-k {sock} -c listen_addresses='' -c fsync=off -c max_connections=200"
        subprocess.run(
            _as_user([str(bindir / "pg_ctl"), "-D", str(data), "-o", opts, "-l", str(log),
                      "-w", "-t", "60", "start"]),
            **run,
        )  # fmt: skip
    except subprocess.CalledProcessError as exc:
        text = log.read_text() if log.exists() else ""
        shutil.rmtree(root, ignore_errors=True)
        raise RuntimeError(f"PostgreSQL did not start: {exc.stderr}\n{text[-2000:]}") from exc
    try:
        yield PostgresServer(sock, bindir, data, opts)
    finally:
        subprocess.run(
            _as_user([str(bindir / "pg_ctl"), "-D", str(data), "-m", "fast", "-w", "stop"]),
            capture_output=True,
            cwd=root,
        )
        shutil.rmtree(root, ignore_errors=True)
