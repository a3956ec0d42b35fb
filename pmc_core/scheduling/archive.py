"""A compact binary container of named float64 arrays and a JSON header: what
:meth:`~pmc_core.scheduling.result.ScheduleResult.to_bytes` writes.

Layout (all integers little-endian)::

    b"PMCARCH" + version (1 byte) + header length (uint32) + header (UTF-8 JSON) + arrays

The header is ``{"meta": <the caller's JSON>, "arrays": [[name, shape, offset], ...]}``; the
arrays follow as raw little-endian float64 in C order, each at its byte offset from the start
of the array section. Floats in the JSON header are written in their shortest round-trip form
and the arrays as their bytes, so a round trip is exact, bit for bit. Reading maps the arrays
onto the bytes (no copy) and marks them read-only.
"""

from __future__ import annotations

import json
import struct
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError

__all__ = ["ARCHIVE_MAGIC", "ARCHIVE_VERSION", "pack_arrays", "unpack_arrays"]

Array = NDArray[np.float64]

#: The first bytes of every archive.
ARCHIVE_MAGIC = b"PMCARCH"
#: The layout's version (the byte after the magic).
ARCHIVE_VERSION = 1
_DTYPE = np.dtype("<f8")
_HEAD = struct.Struct("<BI")  # version, header length


def pack_arrays(meta: Mapping[str, Any], arrays: Mapping[str, Array]) -> bytes:
    """The archive of ``arrays`` (any shapes, cast to float64) and ``meta`` (JSON-able)."""
    index: list[list[Any]] = []
    parts: list[bytes] = []
    offset = 0
    for name, value in arrays.items():
        data = np.ascontiguousarray(value, dtype=_DTYPE)
        index.append([name, list(data.shape), offset])
        parts.append(data.tobytes())
        offset += data.nbytes
    header = json.dumps(
        {"meta": meta, "arrays": index}, separators=(",", ":"), allow_nan=False
    ).encode()
    return ARCHIVE_MAGIC + _HEAD.pack(ARCHIVE_VERSION, len(header)) + header + b"".join(parts)


def unpack_arrays(data: bytes) -> tuple[dict[str, Any], dict[str, Array]]:
    """``(meta, arrays)`` of an archive of :func:`pack_arrays`; the arrays read-only views of
    ``data``. A damaged or foreign blob is a :class:`~pmc_core.errors.ParameterError`."""
    start = len(ARCHIVE_MAGIC) + _HEAD.size
    if len(data) < start or not data.startswith(ARCHIVE_MAGIC):
        raise ParameterError("data: not a PMC archive (no magic)", field="data")
    version, length = _HEAD.unpack_from(data, len(ARCHIVE_MAGIC))
    if version != ARCHIVE_VERSION:
        raise ParameterError(
            f"data: archive version {version}, this library reads {ARCHIVE_VERSION}",
            field="data",
        )
    try:
        header = json.loads(data[start : start + length])
    except ValueError as exc:
        raise ParameterError(f"data: damaged archive header ({exc})", field="data") from None
    body = memoryview(data)[start + length :]
    arrays: dict[str, Array] = {}
    for name, shape, offset in header["arrays"]:
        count = int(np.prod(shape, dtype=np.int64))
        if offset + 8 * count > len(body):
            raise ParameterError(f"data: archive truncated at array {name!r}", field="data")
        a = np.frombuffer(body, dtype=_DTYPE, count=count, offset=offset).reshape(shape)
        arrays[name] = a  # read-only: a view of immutable bytes
    return dict(header["meta"]), arrays
