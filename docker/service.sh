#!/bin/sh
# Install and start the PMC trajectory service. The Dockerfile runs it, and so does the test
# tests/e2e/test_install_e2e.py in a fresh virtual environment (no Docker engine needed).
#
#   service.sh install [PROJECT_DIR]   pip-install the project from its own files (default .)
#   service.sh start                   run the service (uvicorn, settings from PMC_* / WORKERS)
#   service.sh healthcheck             exit 0 when GET /healthz answers 200
#
# PYTHON (default python3) picks the interpreter; PIP_ARGS adds pip options (CI passes
# "--no-deps" to install into a venv that already has the dependencies).
set -eu

PYTHON="${PYTHON:-python3}"
cmd="${1:-start}"

case "$cmd" in
install)
    project="${2:-.}"
    # shellcheck disable=SC2086  # PIP_ARGS is a list of options
    "$PYTHON" -m pip install --no-cache-dir --disable-pip-version-check ${PIP_ARGS:-} "$project"
    # fail now, not at the first request, when an import is broken
    "$PYTHON" -c "import app.main, pmc_core; app.main.create_app()"
    ;;
start)
    exec "$PYTHON" -m app
    ;;
healthcheck)
    exec "$PYTHON" - <<'PY'
import os, sys, urllib.request
port = os.environ.get("PMC_PORT", "8000")
try:
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=3) as r:
        sys.exit(0 if r.status == 200 else 1)
except Exception as exc:  # any failure is "unhealthy"
    print(f"unhealthy: {exc}", file=sys.stderr)
    sys.exit(1)
PY
    ;;
*)
    echo "usage: $0 install [PROJECT_DIR] | start | healthcheck" >&2
    exit 2
    ;;
esac
