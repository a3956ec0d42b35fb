"""Property-based requests from the OpenAPI spec (schemathesis): never a 500, and every
status and body is one the spec documents.

Only this service's own operations are fuzzed (others' routes have their own tests); the
examples are few, to keep the suite fast, and the generated data are derandomized."""

from __future__ import annotations

import warnings

import pytest
from hypothesis import HealthCheck, settings

from app.core.settings import Settings
from app.main import create_app

schemathesis = pytest.importorskip("schemathesis")
from schemathesis.checks import not_a_server_error  # noqa: E402
from schemathesis.specs.openapi.checks import (  # noqa: E402
    response_schema_conformance,
    status_code_conformance,
)

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

OWN = ("schedule_trajectory", "get_adept_cycle", "get_robot", "get_health", "get_readiness")

_app = create_app(Settings(max_samples=2000))
with TestClient(_app):  # run the warm-up once
    pass
schema = schemathesis.openapi.from_asgi("/openapi.json", _app)
schema = schema.include(operation_id=list(OWN))


@schema.parametrize()
@settings(max_examples=30, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
def test_no_server_error(case):
    case.call_and_validate(
        checks=[not_a_server_error, status_code_conformance, response_schema_conformance]
    )
