import subprocess
import sys


def test_pmc_core_imports_no_web_framework():
    """STYLE.md rule 1: the library stays plain (checked in a fresh interpreter)."""
    code = (
        "import sys, pmc_core, pmc_core.scheduling, pmc_core.trajectory, pmc_core.kinematics\n"
        "import importlib, pkgutil\n"
        "for m in pkgutil.walk_packages(pmc_core.__path__, 'pmc_core.'):\n"
        "    if m.name != 'pmc_core.__main__': importlib.import_module(m.name)\n"
        "bad = [m for m in ('fastapi', 'pydantic', 'starlette', 'uvicorn') if m in sys.modules]\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
