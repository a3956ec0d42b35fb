"""Every test session gets its own empty data directory: the service's default SQLite store
(``PMC_DATA_DIR``) never lands in the work tree nor in a developer's ``./data``, and a
``PMC_DATABASE_URL`` of the calling shell never reaches a test server."""

from __future__ import annotations

import os
import shutil
import tempfile

import pytest

_DATA_DIR: list[str] = []


def pytest_configure(config: pytest.Config) -> None:
    data = tempfile.mkdtemp(prefix="pmc-test-data-")
    _DATA_DIR.append(data)
    os.environ["PMC_DATA_DIR"] = data  # each xdist worker configures its own
    os.environ.pop("PMC_DATABASE_URL", None)


def pytest_unconfigure(config: pytest.Config) -> None:
    for d in _DATA_DIR:
        shutil.rmtree(d, ignore_errors=True)
