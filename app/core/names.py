"""The names a request gives stored things: a robot profile (``cell-7``) and a reference to
one of its revisions (``cell-7@3``). Here, below the store and the routes, because the
request parsing of :mod:`app.core.routing` checks them too."""

from __future__ import annotations

__all__ = ["NAME_LENGTH", "NAME_PATTERN", "REF_PATTERN"]

#: Longest robot name.
NAME_LENGTH = 64
#: A profile name: 1-64 characters of letters, digits, '.', '_' and '-'.
NAME_PATTERN = rf"^[A-Za-z0-9._-]{{1,{NAME_LENGTH}}}$"
#: A name as a request's ``robot`` gives it: ``cell-7`` (latest) or ``cell-7@3`` (pinned).
REF_PATTERN = rf"^[A-Za-z0-9._-]{{1,{NAME_LENGTH}}}(@[1-9][0-9]{{0,8}})?$"
