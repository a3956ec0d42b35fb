"""The numeric arrays of a JSON body, parsed straight into numpy.

A 1001-sample trajectory is ~1000 small lists and 5000 floats. Validated by pydantic
(``list[float]``, ``list[Vec4]``) it is copied into as many new lists, then turned into an
array by the service, and the answer echoes the poses as lists again. Instead, the JSON
route (:class:`app.core.routing.FastJSONRoute`) turns the parsed lists of the body's
``trajectory`` into float64 arrays here, and the schema's fields take such an array as it
is (:func:`keep_array`): what pydantic would have made of the list, without the copies.

The conversion is exact or not at all: :func:`exact_array` returns ``None`` whenever
pydantic might judge the list differently (a bool, a null, a string, a ragged or nested row,
a wrong row length, an empty list, an integer too large for int64), and such a list stays a
list, so that pydantic's error, with the field and the sample index, is the one the client
gets. NaN / Infinity tokens (read by :mod:`json`, not orjson) never take this path.
"""

from __future__ import annotations

from collections.abc import Mapping
from itertools import chain
from operator import getitem
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pydantic import ValidatorFunctionWrapHandler

__all__ = ["exact_array", "keep_array", "parse_arrays"]

Array = NDArray[np.float64]


def exact_array(value: Any, columns: int | None = None) -> Array | None:
    """``value`` (a list from the JSON parser) as a float64 array of shape ``(N,)``
    (``columns`` None) or ``(N, columns)``, exactly the numbers strict pydantic would make
    of it (ints become floats); ``None`` whenever it is not certainly that.

    Three passes over the Python objects, each in C: the row lengths, a sum that raises on
    anything but numbers (a null, a string, a list, a dict: ``np.fromiter`` would turn a
    null into NaN and "1.5" into 1.5), then ``np.fromiter`` over the flattened rows. 0.4 ms
    for 1001 poses, against 0.57 ms for ``np.asarray`` of the nested lists, which infers
    the shape and dtype the slow way."""
    if type(value) is not list or not value:
        return None
    n = len(value)
    try:
        if columns is None:
            items: Any = value
        elif set(map(len, value)) == {columns}:  # len() of a number row: TypeError
            items = chain.from_iterable(value)
        else:
            return None
        sum(items, 0.0)  # numbers only (bools, see below); a huge int: OverflowError
        items = value if columns is None else chain.from_iterable(value)
        a = np.fromiter(items, np.float64, n if columns is None else n * columns)
    except (TypeError, ValueError, OverflowError):
        return None
    # a bool is a number to sum and fromiter: look at the entries equal to 0 or 1 (a pose's
    # phi is often 0.0: a thousand of them, fetched and typed by map, not a Python loop)
    where = np.flatnonzero((a == 0.0) | (a == 1.0))
    if where.size:
        if columns is None:
            items = map(value.__getitem__, where.tolist())
        else:
            rows, cols = np.divmod(where, columns)
            items = map(getitem, map(value.__getitem__, rows.tolist()), cols.tolist())
        if bool in set(map(type, items)):
            return None
    return a if columns is None else a.reshape(n, columns)


def parse_arrays(doc: Any, fields: Mapping[str, int | None], key: str = "trajectory") -> None:
    """Replace, in place, the lists ``doc[key][name]`` for ``name`` in ``fields`` (the row
    length, or None for a flat list) by their :func:`exact_array` where there is one."""
    if type(doc) is not dict:
        return
    part = doc.get(key)
    if type(part) is not dict:
        return
    for name, columns in fields.items():
        array = exact_array(part.get(name), columns)
        if array is not None:
            part[name] = array


def keep_array(columns: int | None) -> Any:
    """A wrap validator for a ``list[float]`` (``columns`` None) or ``list[list[float]]``
    field: an array of :func:`parse_arrays` (float64, that shape) is taken as it is, anything
    else is validated as the annotation says. Only the JSON route makes such arrays; the
    JSON schema is the annotation's."""

    def validate(value: Any, handler: ValidatorFunctionWrapHandler) -> Any:
        if (
            type(value) is np.ndarray
            and value.dtype == np.float64
            and (value.ndim == 1 if columns is None else value.shape[1:] == (columns,))
        ):
            return value
        return handler(value)

    return validate
