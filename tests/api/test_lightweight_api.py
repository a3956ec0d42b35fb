"""An idle worker stays light and a request takes no needless thread hop.

- building the app (and its spec) and warming it up imports none of toppra, matplotlib,
  casadi, scipy.signal, pmc_core.topp, pmc_core.control or pmc_core.scheduling.optimal
  (~65 MB per worker otherwise); the first request that needs one imports it. The request
  models read their defaults from :mod:`pmc_core.defaults` (``test_defaults_api.py`` checks
  that they equal the functions' signatures);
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
app = create_app(Settings())
app.openapi()
warm_up()
heavy = ("toppra", "matplotlib", "casadi", "pmc_core.control", "pmc_core.topp",
         "pmc_core.topp.cycle_time", "pmc_core.scheduling.optimal", "scipy.signal")
print(json.dumps(sorted(m for m in sys.modules if m.startswith(heavy))))
"""


def test_building_and_warming_the_app_imports_no_heavy_module() -> None:
    out = subprocess.run(
        [sys.executable, "-c", _PROBE], capture_output=True, text=True, check=True, timeout=120
    )
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []


def test_every_dependency_is_async() -> None:
    # the route dependencies of app.core.deps (SettingsDep, the API-key check of /v1)
    for func in (app_settings, require_api_key):
        assert inspect.iscoroutinefunction(func), func.__name__
    assert SettingsDep.__metadata__[0].dependency is app_settings


def test_only_large_requests_get_the_heap_trim_task() -> None:
    assert release_task(1001) is None
    task = release_task(TRIM_SAMPLES)
    assert task is None or task.args == (TRIM_SAMPLES,)  # None without glibc
