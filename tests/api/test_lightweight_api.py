"""An idle worker stays light and a request takes no needless thread hop.

- building the app (and its spec) imports none of toppra, matplotlib, casadi, scipy.signal,
  pmc_core.topp, pmc_core.control or pmc_core.scheduling.optimal; the warm-up then imports
  what a ``compute_limit`` needs warm (toppra, Clarabel, pmc_core.topp: a first comparison
  must stop at its budget, not after a cold import), and still none of matplotlib (toppra's
  debugging plots: ``pmc_core.topp.toppra_import``, ~30 MB), casadi, scipy.signal,
  pmc_core.control or pmc_core.scheduling.optimal; the first request that needs one imports
  it. The request models read their defaults from :mod:`pmc_core.defaults`
  (``test_defaults_api.py`` checks that they equal the functions' signatures);
- every dependency of the routes is ``async`` (FastAPI runs a plain ``def`` dependency in
  the thread pool: one more hop per request), and a small schedule request carries no
  background task (the heap trim is only for large ones).
"""

from __future__ import annotations

import inspect
import json
import subprocess
import sys

from app.core.deps import SettingsDep, app_settings, require_api_key
from app.services.common import TRIM_SAMPLES, release_task

_PROBE = """
import json, sys
from app.core.settings import Settings
from app.main import create_app
from app.services.health import warm_up
heavy = ("toppra", "matplotlib", "casadi", "pmc_core.control", "pmc_core.topp", "clarabel",
         "pmc_core.scheduling.optimal", "scipy.signal")
def loaded():
    return sorted({m.split(".")[0] if m.startswith(heavy[:3] + ("clarabel",)) else m
                   for m in sys.modules if m.startswith(heavy)})
app = create_app(Settings())
app.openapi()
built = loaded()
warm_up()
print(json.dumps([built, loaded()]))
"""


def test_building_the_app_imports_no_heavy_module_and_warming_it_only_toppra() -> None:
    out = subprocess.run(
        [sys.executable, "-c", _PROBE], capture_output=True, text=True, check=True, timeout=120
    )
    built, warmed = json.loads(out.stdout.strip().splitlines()[-1])
    assert built == []
    assert {"toppra", "clarabel", "pmc_core.topp.compare"} <= set(warmed), warmed
    assert not [
        m
        for m in warmed
        if m.startswith(
            (
                "matplotlib",
                "casadi",
                "pmc_core.control",
                "pmc_core.scheduling.optimal",
                "scipy.signal",
            )
        )
    ], warmed


def test_every_dependency_is_async() -> None:
    # the route dependencies of app.core.deps (SettingsDep, the API-key check of /v1)
    for func in (app_settings, require_api_key):
        assert inspect.iscoroutinefunction(func), func.__name__
    assert SettingsDep.__metadata__[0].dependency is app_settings


def test_only_large_requests_get_the_heap_trim_task() -> None:
    assert release_task(1001) is None
    task = release_task(TRIM_SAMPLES)
    assert task is None or task.args == (TRIM_SAMPLES,)  # None without glibc
