"""An idle worker stays light and a request takes no needless thread hop.

- the request models' defaults, read from the library's source (:mod:`app.libdefaults`),
  equal what :func:`inspect.signature` and the imported modules give;
- building the app (and its spec) and warming it up imports none of toppra, matplotlib,
  casadi or pmc_core.control (~65 MB per worker otherwise); the first request that needs
  one imports it;
- every dependency of the routes is ``async`` (FastAPI runs a plain ``def`` dependency in
  the thread pool: one more hop per request), and a small schedule request carries no
  background task (the heap trim is only for large ones).
"""

from __future__ import annotations

import inspect
import json
import subprocess
import sys
from typing import Any

from app.core.deps import SettingsDep, app_settings, require_api_key
from app.libdefaults import _static_constants, _static_defaults, constants, signature_defaults
from app.service import TRIM_SAMPLES, release_task


def _signature(func: Any) -> dict[str, Any]:
    return {
        n: p.default
        for n, p in inspect.signature(func).parameters.items()
        if p.default is not inspect.Parameter.empty
    }


def test_static_defaults_equal_the_imported_ones() -> None:
    import pmc_core.topp as tc
    from pmc_core import schedule
    from pmc_core.control import simulate_closed_loop
    from pmc_core.topp.cycle_time import minimum_cycle_time

    cases = [
        ("pmc_core.control.closed_loop", "simulate_closed_loop", simulate_closed_loop),
        ("pmc_core.topp.cycle_time", "minimum_cycle_time", minimum_cycle_time),
        ("pmc_core.scheduling.schedule", "schedule", schedule),
    ]
    for module, name, func in cases:
        static = _static_defaults(module, name)  # the source path itself, no fallback
        assert static == _signature(func), name
        assert signature_defaults(module, name) == static
    names = (
        "DEFAULT_COMPUTE_LIMIT",
        "DEFAULT_GRIDPOINTS",
        "MAX_GRIDPOINTS",
        "MIN_SEGMENT_INTERVALS",
    )
    expected = {n: getattr(tc, n) for n in names}
    assert _static_constants("pmc_core.defaults", names) == expected
    assert constants("pmc_core.defaults", *names) == expected


def test_non_literal_values_fall_back_to_the_import() -> None:
    # adept_cycle's default start pose is an expression (0.3 / np.sqrt(2.0)): imported instead
    from pmc_core import adept_cycle

    assert signature_defaults("pmc_core.trajectory", "adept_cycle") == _signature(adept_cycle)


_PROBE = """
import json, sys
from app.core.settings import Settings
from app.main import create_app
from app.service import warm_up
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
