"""The service's layout holds: ``core`` <- ``schemas`` <- ``services`` <- ``routes`` <- ``main``.

Each layer of ``app`` imports only the layers below it, a route module imports no other
route module (what two routes share lives in ``core`` or ``services``), and no module imports
another module's ``_private`` name (what two modules share is public in one of them).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

APP = Path(__file__).resolve().parents[2] / "app"

#: Layers from the bottom; a module may import its own layer and those before it.
LAYERS = ("core", "schemas", "services", "routes")


def _modules() -> dict[str, tuple[str, ast.Module]]:
    """``{module: (its package, its syntax tree)}`` of every module of ``app``."""
    out = {}
    for path in sorted(APP.rglob("*.py")):
        parts = path.relative_to(APP.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        package = name if parts[-1] == "__init__" else name.rpartition(".")[0]
        out[name] = (package, ast.parse(path.read_text(encoding="utf-8"), filename=str(path)))
    return out


MODULES = _modules()


def _imports(module: str) -> list[tuple[str, list[str]]]:
    """``(imported module, names)`` of every import of ``module``, relative ones resolved."""
    package, tree = MODULES[module]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = node.module or ""
            if node.level:
                base = package
                for _ in range(node.level - 1):
                    base = base.rpartition(".")[0]
                target = f"{base}.{node.module}" if node.module else base
            found.append((target, [a.name for a in node.names]))
        elif isinstance(node, ast.Import):
            found += [(a.name, []) for a in node.names]
    return found


def _layer(module: str) -> int | None:
    parts = module.split(".")
    if len(parts) > 1 and parts[0] == "app" and parts[1] in LAYERS:
        return LAYERS.index(parts[1])
    return None


def test_the_layout_has_every_layer() -> None:
    assert {m.split(".")[1] for m in MODULES if m.count(".") >= 1} >= set(LAYERS)
    assert "app.main" in MODULES and "app.service" not in MODULES


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _layer(m) is not None))
def test_each_layer_imports_only_the_layers_below(module: str) -> None:
    own = _layer(module)
    assert own is not None
    for target, names in _imports(module):
        targets = [target, *(f"{target}.{n}" for n in names)]
        layers = [_layer(t) for t in targets if t.startswith("app.") and t in MODULES]
        assert all(layer is not None and layer <= own for layer in layers), (module, target)
        if own == LAYERS.index("routes"):  # no route module imports another
            assert not any(t.startswith("app.routes.") for t in targets if t in MODULES), (
                module,
                target,
            )


def test_no_private_name_is_imported_across_modules() -> None:
    bad = [
        (module, target, name)
        for module in MODULES
        for target, names in _imports(module)
        for name in names
        if name.startswith("_") and not name.startswith("__")
    ]
    assert bad == []
