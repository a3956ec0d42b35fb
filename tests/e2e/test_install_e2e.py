"""docker/service.sh, the Dockerfile's install-and-start steps, in a fresh venv.

Fast on purpose: the venv gets the dependencies from the dev venv (a ``.pth`` line) and the
script installs only the project (``PIP_ARGS=--no-deps``; the build backend comes from the
package index, as in the image) from a copy of the files the Dockerfile copies; the service
then starts from that install, outside the source tree.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import httpx
import pytest

from .conftest import REPO, free_port, start_server

SCRIPT = REPO / "docker" / "service.sh"


def _copy_project(dst: Path) -> Path:
    """What the Dockerfile COPYs (pyproject.toml README.md pmc_core app)."""
    dst.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(REPO / name, dst / name)
    for pkg in ("pmc_core", "app"):
        shutil.copytree(REPO / pkg, dst / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    return dst


def test_dockerfile_runs_the_script_as_non_root_with_healthcheck():
    text = (REPO / "Dockerfile").read_text()
    assert "FROM python:3.11-slim" in text
    assert "pmc-service install" in text and 'CMD ["pmc-service", "start"]' in text
    assert "USER pmc" in text and "HEALTHCHECK" in text and '"healthcheck"' in text
    assert "WORKERS=" in text
    for line in (ln for ln in text.splitlines() if ln.startswith("COPY")):
        src = line.split()[1:-1]
        assert all((REPO / s).exists() for s in src), line


@pytest.mark.skipif(shutil.which("sh") is None, reason="needs a POSIX shell")
def test_script_installs_and_starts_in_a_fresh_venv(tmp_path):
    project = _copy_project(tmp_path / "src")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    py = venv / "bin" / "python"
    site = Path(
        subprocess.check_output(
            [py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], text=True
        ).strip()
    )
    # dependencies (and pip itself) from the dev venv; .pth files there are not run
    (site / "_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {**os.environ, "PYTHON": str(py), "PIP_ARGS": "--no-deps -q"}
    subprocess.run(
        ["sh", str(SCRIPT), "install", str(project)], cwd=tmp_path, env=env, check=True, timeout=300
    )
    where = subprocess.check_output(
        [py, "-c", "import app, pmc_core; print(app.__file__); print(pmc_core.__file__)"],
        cwd=tmp_path,
        text=True,
    )
    assert all(line.startswith(str(site)) for line in where.split()), where
    installed = site / "app" / "console"
    assert (installed / "index.html").is_file() and (installed / "assets" / "console.js").is_file()

    port = free_port()
    env.update(PMC_PORT=str(port), WORKERS="2")
    server = start_server(
        ["sh", str(SCRIPT), "start"], tmp_path / "server.log", cwd=tmp_path, env=env, port=port
    )
    try:
        check = subprocess.run(["sh", str(SCRIPT), "healthcheck"], env=env, timeout=30)
        assert check.returncode == 0
        r = httpx.get(f"{server.url}/v1/trajectories/adept?samples=11", timeout=10)
        assert r.status_code == 200
        # the console is package data: the page and its assets come from the install
        page = httpx.get(f"{server.url}/console", timeout=10)
        assert page.status_code == 200 and "/console/assets/console.js" in page.text
        for asset in ("console.js", "form.js", "console.css", "vendor/uplot/uPlot.esm.js"):
            got = httpx.get(f"{server.url}/console/assets/{asset}", timeout=10)
            assert got.status_code == 200, asset
            assert got.content == (project / "app" / "console" / "assets" / asset).read_bytes()
        assert "2 worker(s)" in server.log.read_text()
    finally:
        assert server.stop() == 0, server.log.read_text()
    down = subprocess.run(
        ["sh", str(SCRIPT), "healthcheck"], env=env, timeout=30, capture_output=True
    )
    assert down.returncode == 1


def test_script_rejects_unknown_commands():
    r = subprocess.run(["sh", str(SCRIPT), "deploy"], capture_output=True, text=True)
    assert r.returncode == 2 and "usage" in r.stderr
