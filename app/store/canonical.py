"""The canonical form of a robot parameter set and its SHA-256: what ties an answer to a robot.

Canonical bytes: orjson of the *full* ``{name: value}`` set (every field of
:class:`pmc_core.PMCParameters`, values as floats), keys sorted, no whitespace. orjson writes
each float as its shortest round-trip decimal (``0.0002``, ``30.0``), the same on every
machine and Python version, so equal parameter sets hash equal, wherever computed. The
stored profiles (:mod:`app.store.store`) and ``meta.robot.sha256`` of every answer use these
two functions.
"""

from __future__ import annotations

import hashlib
from functools import lru_cache

import orjson

from pmc_core import PMCParameters

__all__ = ["canonical_parameters", "default_sha256", "parameters_sha256"]


def canonical_parameters(params: PMCParameters) -> bytes:
    """The canonical JSON bytes of the full parameter set (sorted keys, floats)."""
    return orjson.dumps(
        {k: float(v) for k, v in params.to_dict().items()}, option=orjson.OPT_SORT_KEYS
    )


def parameters_sha256(params: PMCParameters) -> str:
    """Hex SHA-256 of :func:`canonical_parameters`."""
    return hashlib.sha256(canonical_parameters(params)).hexdigest()


@lru_cache(maxsize=1)
def default_sha256() -> str:
    """:func:`parameters_sha256` of the default set (computed once)."""
    return parameters_sha256(PMCParameters())
