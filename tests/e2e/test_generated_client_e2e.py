"""A client generated from the committed spec, as an MES team would make it: the dev extra's
``openapi-python-client`` generates it into a temporary folder with ``openapi/python-client.yaml``
(README, "Client"), and every operation is called on a real uvicorn process with the example
body the spec shows and no optional argument. Each must answer 2xx and parse into the typed
model the spec names (not ``None``).

Before the interop fix, the generated ``schedule_trajectory``, ``plot_schedule`` and
``plot_compare_toppra`` answered 422 on every call: the client sends every query parameter
that has a default in the spec, and ``length_unit`` beside a JSON body was refused.
"""

from __future__ import annotations

import importlib
import io
import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from _server import REPO, Server, start_server

pytestmark = pytest.mark.slow

SPEC = REPO / "openapi" / "openapi.json"
CONFIG = REPO / "openapi" / "python-client.yaml"
API_KEY = "generated-client-key"
PACKAGE = "pmc_generated_client"


@pytest.fixture(scope="module")
def generated(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ModuleType]:
    """The client package, generated now from the committed spec and imported."""
    root = tmp_path_factory.mktemp("client")
    bindir = str(Path(sys.executable).parent)
    run = subprocess.run(
        [
            str(Path(bindir) / "openapi-python-client"), "generate", "--path", str(SPEC),
            "--config", str(CONFIG), "--meta", "none", "--output-path", str(root / PACKAGE),
        ],
        capture_output=True, text=True, timeout=300,
        env={**os.environ, "PATH": f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}"},
    )  # fmt: skip
    assert run.returncode == 0, run.stdout + run.stderr
    # the generator warns about what it cannot type and drops it: with the config, nothing
    assert "Warning" not in run.stdout + run.stderr, run.stdout + run.stderr
    sys.path.insert(0, str(root))
    try:
        yield importlib.import_module(PACKAGE)
    finally:
        sys.path.remove(str(root))
        for name in [m for m in sys.modules if m == PACKAGE or m.startswith(PACKAGE + ".")]:
            del sys.modules[name]


@pytest.fixture(scope="module")
def keyed_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    log = tmp_path_factory.mktemp("client-server") / "server.log"
    srv = start_server([sys.executable, "-m", "app"], log, env={"PMC_API_KEY": API_KEY})
    yield srv
    srv.stop()


def _snake(name: str) -> str:
    return "".join(f"_{c.lower()}" if c.isupper() else c for c in name).lstrip("_")


def _model(pkg: ModuleType, schema: dict[str, Any]) -> Any:
    return getattr(importlib.import_module(f"{PACKAGE}.models"), schema["$ref"].split("/")[-1])


def _expected_types(pkg: ModuleType, op: dict[str, Any], status: int) -> tuple[type, ...]:
    """The Python types the spec's answer of ``status`` parses into."""
    types_module = importlib.import_module(f"{PACKAGE}.types")
    content = op["responses"][str(status)].get("content")
    if content is None:
        return (type(None),)
    media, body = next(iter(content.items()))
    if media == "application/json":
        schema = body["schema"]
        refs = [s for s in schema.get("anyOf", [schema]) if "$ref" in s]
        assert refs, f"{op['operationId']}: an untyped JSON answer"
        return tuple(_model(pkg, s) for s in refs)
    if media.startswith("image/"):
        return (types_module.File,)
    return (str,)


def _operations() -> list[tuple[str, str, dict[str, Any]]]:
    spec = json.loads(SPEC.read_text(encoding="utf-8"))
    return [
        (method, path, op)
        for path, item in sorted(spec["paths"].items())
        for method, op in sorted(item.items())
    ]


@pytest.mark.parametrize(
    ("method", "path", "op"), _operations(), ids=[o["operationId"] for _, _, o in _operations()]
)
def test_every_operation_through_the_generated_client(generated, keyed_server, method, path, op):
    pkg = generated
    client_module = importlib.import_module(f"{PACKAGE}.client")
    client = client_module.AuthenticatedClient(
        base_url=keyed_server.url, token=API_KEY, prefix="", auth_header_name="X-API-Key",
        timeout=importlib.import_module("httpx").Timeout(120.0),
    )  # fmt: skip
    tag = _snake(op["tags"][0]).replace("-", "_").replace(" ", "_")
    module = importlib.import_module(f"{PACKAGE}.api.{tag}.{op['operationId']}")
    kwargs: dict[str, Any] = {}
    for param in op.get("parameters", []):  # path parameters: the example the spec shows
        if param["in"] == "path":
            kwargs[param["name"]] = next(iter(param["examples"].values()))["value"]
    body = op.get("requestBody", {}).get("content", {}).get("application/json")
    if body is not None:
        example = next(iter(body["examples"].values()))["value"]
        kwargs["body"] = _model(pkg, body["schema"]).from_dict(example)
    response = module.sync_detailed(client=client, **kwargs)
    codes = {int(c) for c in op["responses"] if c.isdigit()}
    ok = {c for c in codes if 200 <= c < 300}
    # the examples name the built-in robot (read-only) and a schedule id none is stored under
    if (
        path.startswith(("/v1/robots/", "/v1/schedules/"))
        and path != "/v1/robots/default"
        or not ok
    ):
        ok |= codes & {404, 409}  # the example is the read-only built-in robot
    assert response.status_code in ok, (response.status_code, response.content[:300])
    if response.status_code >= 300:
        expected: tuple[type, ...] = (_model(pkg, {"$ref": "#/ErrorBody"}),)
    else:
        expected = _expected_types(pkg, op, response.status_code)
    assert isinstance(response.parsed, expected), (type(response.parsed), expected)
    if expected[0].__name__ == "File":
        assert response.content.startswith(b"\x89PNG"), response.content[:16]


def test_csv_body_through_the_generated_client(generated, keyed_server):
    """The ``text/csv`` body is typed too (a File), and its query options are arguments."""
    module = importlib.import_module(f"{PACKAGE}.api.scheduling.schedule_trajectory")
    client = importlib.import_module(f"{PACKAGE}.client").AuthenticatedClient(
        base_url=keyed_server.url, token=API_KEY, prefix="", auth_header_name="X-API-Key"
    )
    lines = ["t,x,y,z,phi"]
    spec = json.loads(SPEC.read_text(encoding="utf-8"))
    example = spec["components"]["schemas"]["Trajectory"]["examples"][0]
    for t, pose in zip(example["times"], example["poses"], strict=True):
        lines.append(",".join(str(v) for v in [t, *pose]))
    units = importlib.import_module(f"{PACKAGE}.models.schedule_trajectory_angle_unit")
    csv = ("\n".join(lines) + "\n").encode()
    file = importlib.import_module(f"{PACKAGE}.types").File(payload=io.BytesIO(csv))
    response = module.sync_detailed(
        client=client, body=file, angle_unit=units.ScheduleTrajectoryAngleUnit.RAD
    )
    assert response.status_code == 200, response.content[:300]
    full = importlib.import_module(f"{PACKAGE}.models").ScheduleResponse
    assert isinstance(response.parsed, full)
    assert response.parsed.cycle_time == pytest.approx(1.0)
