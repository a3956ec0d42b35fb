"""No ``_private`` name crosses a module boundary in pmc_core or app: what two modules share is
public in one of them. (The layers themselves are import-linter's contracts.)"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted(p for pkg in ("pmc_core", "app") for p in (ROOT / pkg).rglob("*.py"))


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def crossings(tree: ast.Module) -> list[str]:
    """``from x import _y`` of the project's modules, and ``module._y`` attribute uses."""
    out = []
    imported_modules = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            ours = node.level > 0 or (node.module or "").split(".")[0] in ("pmc_core", "app")
            if ours:
                out += [f"line {node.lineno}: {a.name}" for a in node.names if _private(a.name)]
                imported_modules |= {a.asname or a.name for a in node.names}
        elif isinstance(node, ast.Import):
            imported_modules |= {
                (a.asname or a.name).split(".")[0]
                for a in node.names
                if a.name.split(".")[0] in ("pmc_core", "app")
            }
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and _private(node.attr)
            and isinstance(node.value, ast.Name)
            and node.value.id in imported_modules
        ):
            out.append(f"line {node.lineno}: {node.value.id}.{node.attr}")
    return out


def test_the_check_sees_a_crossing():
    tree = ast.parse("from .dynamics.noc import _x\nfrom . import plots\nplots._render(1)\n")
    assert len(crossings(tree)) == 2
    assert not crossings(ast.parse("from numpy import _NoValue\nimport os\nos._exit\n"))


@pytest.mark.parametrize("path", SOURCES, ids=[str(p.relative_to(ROOT)) for p in SOURCES])
def test_no_private_name_crosses_a_module(path: Path):
    assert not crossings(ast.parse(path.read_text(encoding="utf-8"))), path
