"""The architecture holds: import-linter's contracts of pyproject.toml are kept (the layers
of pmc_core and of its subpackages, no service or web framework in the library)."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_import_linter_contracts_are_kept():
    exe = shutil.which("lint-imports", path=str(Path(sys.executable).parent))
    assert exe is not None, "import-linter is a dev dependency"
    proc = subprocess.run([exe], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    contracts = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"][
        "contracts"
    ]
    assert f"Contracts: {len(contracts)} kept, 0 broken." in proc.stdout


def test_the_layers_contract_names_every_subpackage():
    """A new subpackage of pmc_core must get a place in the layers (else nothing checks it)."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    top = next(c for c in config["contracts"] if c.get("containers") == ["pmc_core"])
    named = {name.strip() for layer in top["layers"] for name in layer.split("|")}
    present = {
        p.stem if p.is_file() else p.name
        for p in (ROOT / "pmc_core").iterdir()
        if (p.suffix == ".py" or (p / "__init__.py").is_file()) and not p.name.startswith("__")
    }
    assert present == named


#: The layout's bar: no module of the library or the service over this many lines.
MODULE_LINES_MAX = 500


def test_every_module_of_the_library_and_the_service_is_at_most_500_lines():
    sizes = {
        str(p.relative_to(ROOT)): len(p.read_text(encoding="utf-8").splitlines())
        for pkg in ("pmc_core", "app")
        for p in (ROOT / pkg).rglob("*.py")
    }
    assert sizes, "no modules found"
    over = {name: n for name, n in sizes.items() if n > MODULE_LINES_MAX}
    assert not over, over
