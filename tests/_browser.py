"""Debian's Chromium for the browser tests (Playwright drives it; no browser download):
where it is, how it starts, and a check that a screenshot shows something. Importable as
``_browser`` (``tests/`` is on ``sys.path`` under pytest), like :mod:`tests._server`."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

__all__ = ["CHROMIUM", "CHROMIUM_ARGS", "assert_not_blank", "require_browser"]

CHROMIUM = "/usr/bin/chromium"
#: As the machine's own probe starts it: headless, and no connections to the closed network.
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]  # fmt: skip


def require_browser() -> None:
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} is missing: `make test` installs it (scripts/system-packages.sh)")
    pytest.importorskip("playwright.sync_api", reason="the dev extra installs playwright")


def assert_not_blank(png: bytes) -> None:
    """The screenshot has content: many distinct grey levels, not one flat colour."""
    import numpy as np
    from matplotlib.image import imread

    image = imread(io.BytesIO(png), format="png")
    grey = image[..., :3].mean(axis=2)
    assert image.shape[0] > 200 and image.shape[1] > 400
    assert grey.std() > 0.05, grey.std()
    assert len(np.unique(np.round(grey * 255))) > 20
