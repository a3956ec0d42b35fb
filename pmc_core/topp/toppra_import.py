"""toppra without its matplotlib.

toppra imports ``matplotlib.pyplot`` at module level (``toppra.algorithm.algorithm``,
``toppra.parametrizer``) for debugging plots this library never draws. Loading pyplot costs
~1 s and ~30 MB in every process that compares, every service worker among them, since the
service warms TOPP-RA up at startup (so that a request's ``compute_limit`` holds from the
first one on). :func:`import_toppra` imports toppra with placeholder modules standing in for
``matplotlib`` and ``matplotlib.pyplot``; they are taken out of ``sys.modules`` right after,
so every later ``import matplotlib`` gets the real one, and toppra's own ``plt`` loads the
real pyplot on its first attribute access (its plot methods still work).
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any

__all__ = ["DeferredModule", "import_toppra"]


class DeferredModule(types.ModuleType):
    """Stands in for module ``name``: the first attribute asked for imports the real one."""

    def __getattr__(self, attr: str) -> Any:
        if attr.startswith("__"):
            raise AttributeError(attr)
        return getattr(importlib.import_module(self.__name__), attr)


def import_toppra() -> None:
    """Import toppra (idempotent), without loading matplotlib unless it already is."""
    if "toppra" in sys.modules or "matplotlib.pyplot" in sys.modules:
        importlib.import_module("toppra")
        return
    mpl, pyplot = DeferredModule("matplotlib"), DeferredModule("matplotlib.pyplot")
    mpl.pyplot = pyplot  # type: ignore[attr-defined]  # `import matplotlib.pyplot as plt`
    placed = {"matplotlib": mpl, "matplotlib.pyplot": pyplot}
    had_mpl = "matplotlib" in sys.modules
    if had_mpl:
        del placed["matplotlib"]
    sys.modules.update(placed)
    try:
        importlib.import_module("toppra")
    finally:
        for name, module in placed.items():
            if sys.modules.get(name) is module:
                del sys.modules[name]


import_toppra()
