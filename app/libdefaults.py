"""The library's defaults and named constants, read from its source without importing it.

The request models take their defaults from the library (so the API and ``pmc_core`` cannot
disagree), but importing :mod:`pmc_core.topp` (toppra, which imports matplotlib),
:mod:`pmc_core.topp.cycle_time` (casadi) or :mod:`pmc_core.control` (scipy.signal) to build the
app would keep ~65 MB in every idle worker. So the values are read from the modules' source
with :mod:`ast`: literals, names bound to literals at module level, and names imported from a
sibling module (``from .pid import PID_BANDWIDTH_HZ``). Anything else falls back to importing
the module, so the answer is always the library's; ``tests/api/test_libdefaults.py`` checks
that both ways agree and that building the app imports none of the heavy modules.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import inspect
from functools import cache
from pathlib import Path
from typing import Any

__all__ = ["constants", "signature_defaults"]


class _NotStatic(Exception):
    """A value that is not a literal or a name bound to one."""


def _source(module: str) -> Path:
    """The file of ``module``, found from its top-level package's directory: ``find_spec``
    of a submodule would import its parent package (``pmc_core.control``: scipy.signal)."""
    top, *parts = module.split(".")
    spec = importlib.util.find_spec(top)
    if spec is None or spec.submodule_search_locations is None:
        raise _NotStatic(module)
    base = Path(next(iter(spec.submodule_search_locations))).joinpath(*parts)
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    raise _NotStatic(module)


@cache
def _tree(module: str) -> ast.Module:
    path = _source(module)
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _package(module: str) -> str:
    is_package = _source(module).name == "__init__.py"
    return module if is_package else module.rpartition(".")[0]


@cache
def _bindings(module: str) -> dict[str, ast.expr | tuple[str, str]]:
    """Module-level ``NAME = expr`` and ``from .x import NAME`` of ``module``."""
    out: dict[str, ast.expr | tuple[str, str]] = {}
    for node in _tree(module).body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            target = node.targets[0]
            if isinstance(target, ast.Name):
                out[target.id] = node.value
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            if node.value is not None:
                out[node.target.id] = node.value
        elif isinstance(node, ast.ImportFrom) and node.level > 0:
            base = _package(module)
            for _ in range(node.level - 1):
                base = base.rpartition(".")[0]
            source = f"{base}.{node.module}" if node.module else base
            for alias in node.names:
                out[alias.asname or alias.name] = (source, alias.name)
    return out


def _value(module: str, expr: ast.expr | tuple[str, str], depth: int = 0) -> Any:
    if depth > 8:
        raise _NotStatic(module)
    if isinstance(expr, tuple):  # imported from a sibling module
        source, name = expr
        binding = _bindings(source).get(name)
        if binding is None:
            raise _NotStatic(f"{source}.{name}")
        return _value(source, binding, depth + 1)
    if isinstance(expr, ast.Name):
        binding = _bindings(module).get(expr.id)
        if binding is None:
            raise _NotStatic(f"{module}.{expr.id}")
        return _value(module, binding, depth + 1)
    try:
        return ast.literal_eval(expr)
    except ValueError:
        raise _NotStatic(ast.unparse(expr)) from None


@cache
def _static_constants(module: str, names: tuple[str, ...]) -> dict[str, Any]:
    bindings = _bindings(module)
    return {name: _value(module, bindings[name]) for name in names}


def constants(module: str, *names: str) -> dict[str, Any]:
    """The values of the module-level constants ``names`` of ``module``."""
    try:
        return dict(_static_constants(module, names))
    except (_NotStatic, KeyError, SyntaxError, OSError):
        mod = importlib.import_module(module)
        return {name: getattr(mod, name) for name in names}


@cache
def _static_defaults(module: str, function: str) -> dict[str, Any]:
    for node in _tree(module).body:
        if isinstance(node, ast.FunctionDef) and node.name == function:
            args = node.args
            positional = [*args.posonlyargs, *args.args]
            pairs = list(
                zip(positional[len(positional) - len(args.defaults) :], args.defaults, strict=True)
            )
            pairs += [
                (a, d)
                for a, d in zip(args.kwonlyargs, args.kw_defaults, strict=True)
                if d is not None
            ]
            return {a.arg: _value(module, d) for a, d in pairs}
    raise _NotStatic(f"{module}.{function}")


def signature_defaults(module: str, function: str) -> dict[str, Any]:
    """``{argument: default}`` of the function ``module.function``, as
    :func:`inspect.signature` would give them."""
    try:
        return dict(_static_defaults(module, function))
    except (_NotStatic, SyntaxError, OSError):
        func = getattr(importlib.import_module(module), function)
        return {
            name: p.default
            for name, p in inspect.signature(func).parameters.items()
            if p.default is not inspect.Parameter.empty
        }
