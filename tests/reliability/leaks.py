"""What must never be in an error body: a traceback, a source location, a filesystem path."""

from __future__ import annotations

import re

__all__ = ["LEAK_PATTERNS", "leaks"]

#: Signs of internals in a response body (checked on every fuzzed and faulted response).
LEAK_PATTERNS: tuple[re.Pattern[str], ...] = (
    re.compile(r"Traceback \(most recent call last\)"),
    re.compile(r'File "[^"]+", line \d+'),
    re.compile(r"\.py[\"']?, line \d+"),
    re.compile(r"site-packages|dist-packages"),
    re.compile(r"(?<![\w.])/(?:work|home|usr|opt|tmp|root|srv|src)/[\w.\-/]+"),
    re.compile(r"[A-Za-z]:\\\\[\w.\\\-]+"),
    re.compile(r"\b(?:TypeError|KeyError|AttributeError|IndexError|ZeroDivisionError)\b"),
)


def leaks(text: str) -> list[str]:
    """The internal-looking fragments found in ``text`` (empty: clean)."""
    return [m.group(0) for p in LEAK_PATTERNS for m in p.finditer(text)]
