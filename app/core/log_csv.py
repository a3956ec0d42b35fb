"""The ``text/csv`` body of ``POST /v1/robots/{name}/identify``: a motor log
``t,psi1,psi2,psi3,psi4,tau1,tau2,tau3,tau4``, as a drive or a PLC writes it.

The same conventions as the trajectory CSV of ``POST /v1/schedule``
(:mod:`app.core.routing`): the CSV becomes the JSON body before validation, its options sit
in the query (no spec default; beside a JSON body a value that agrees with the body is
accepted, a conflicting one is a 422 naming both), and its errors name the line.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, cast

import numpy as np

from pmc_core import PmcError
from pmc_core.io.csv import LOG_CSV_HEADER, CsvError, parse_log_csv
from pmc_core.units import ANGLE_TO_RAD, AngleUnit

from .errors import LOG_FIELD_PATHS, relocate
from .routing import CsvOrJSONRoute, decode_csv, query_number

__all__ = ["LOG_CSV_FIELDS", "LOG_CSV_OPENAPI", "LogCsvOrJSONRoute", "log_csv_body"]

#: Query parameters of a ``text/csv`` log and where each sits in the JSON body.
LOG_CSV_FIELDS: dict[str, tuple[str, ...]] = {
    "angle_unit": ("units", "angle"),
    "cutoff_hz": ("cutoff_hz",),
    "store": ("store",),
}

_NOTE = "With a JSON body: accepted when equal to the body's {field} (or its default), else 422."

#: OpenAPI of the CSV log body and its query parameters.
LOG_CSV_OPENAPI: dict[str, Any] = {
    "requestBody": {
        "content": {
            "text/csv": {
                "schema": {
                    "type": "string",
                    "format": "binary",
                    "description": f"header {','.join(LOG_CSV_HEADER)}, then one sample a "
                    "line at a fixed period (t in s, motor angles by angle_unit, motor "
                    "torques in N*m, motor order 1L, 1R, 2L, 2R); # lines are comments",
                },
                "example": ",".join(LOG_CSV_HEADER) + "\n0.0,...\n0.001,...\n...",
            }
        }
    },
    "parameters": [
        {
            "name": "angle_unit",
            "in": "query",
            "required": False,
            "description": "text/csv bodies: unit of psi1..psi4 (rad | deg; default rad). "
            + _NOTE.format(field="units.angle"),
            "schema": {"type": "string", "enum": ["rad", "deg"]},
        },
        {
            "name": "cutoff_hz",
            "in": "query",
            "required": False,
            "description": "text/csv bodies: as the JSON body's 'cutoff_hz' (same default). "
            + _NOTE.format(field="'cutoff_hz'"),
            "schema": {"type": "number"},
        },
        {
            "name": "store",
            "in": "query",
            "required": False,
            "description": "text/csv bodies: as the JSON body's 'store' (true | false; "
            "default false). " + _NOTE.format(field="'store'"),
            "schema": {"type": "boolean"},
        },
    ],
}


def log_csv_body(data: bytes, query: Mapping[str, str]) -> dict[str, Any]:
    """The JSON body of a ``text/csv`` log: the log from the CSV (checked by the library,
    errors with the line and the body field), the options from the query."""
    text = decode_csv(data)
    angle = query.get("angle_unit", "rad")
    if angle not in ANGLE_TO_RAD:
        raise CsvError(
            f"angle_unit must be rad|deg, got {angle!r}",
            line=None,
            source="query",
            field="angle_unit",
        )
    try:
        times, psi, torque = parse_log_csv(text, angle_unit=cast(AngleUnit, angle), source="body")
    except PmcError as exc:
        raise relocate(exc, LOG_FIELD_PATHS) from None
    body: dict[str, Any] = {
        "log": {  # contiguous: orjson writes the arrays directly
            "times": np.ascontiguousarray(times),
            "motors": np.ascontiguousarray(psi),
            "torques": np.ascontiguousarray(torque),
        },
        "units": {"angle": "rad"},  # parse_log_csv gives radians
    }
    if "cutoff_hz" in query:
        body["cutoff_hz"] = query_number(query["cutoff_hz"])
    if "store" in query:
        flag = query["store"].lower()
        body["store"] = {"true": True, "false": False}.get(flag, query["store"])
    return body


class LogCsvOrJSONRoute(CsvOrJSONRoute):
    """A JSON body, or a ``text/csv`` motor log (:func:`log_csv_body`)."""

    csv_fields = LOG_CSV_FIELDS

    def csv_document(self, data: bytes, query: Mapping[str, str]) -> dict[str, Any]:
        return log_csv_body(data, query)
