"""``/console``: the page and its assets are the package's, reference no other host, and the
vendored uPlot is byte for byte what its npm release ships (the sums pinned in
``scripts/vendor-uplot.sh``). The page in a real browser: tests/e2e/test_console_e2e.py."""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import pytest

from app.routes.console import CONSOLE_DIR

REPO = Path(__file__).resolve().parents[2]
ASSETS = CONSOLE_DIR / "assets"
_ANY_HOST = re.compile(r"(?:https?:)?//[a-z0-9-]+\.[a-z0-9.-]+", re.I)
_REF = re.compile(r"""(?:src|href)="([^"]+)\"""")
_IMPORT = re.compile(
    r"""^\s*(?:import|export)\b[^;]*?\bfrom\s+["']([^"']+)["']|\bimport\(\s*["']([^"']+)["']""",
    re.M,
)
#: A comment: a line of its own, or after code and a space (not the // of a URL).
_COMMENT = re.compile(r"^\s*//.*$|\s//\s.*$", re.M)


def test_the_page_is_html_with_a_policy_of_its_own_origin(client):
    r = client.get("/console")
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("text/html")
    csp = r.headers["content-security-policy"]
    assert "default-src 'none'" in csp and "connect-src 'self'" in csp
    assert "script-src 'self'" in csp and "unsafe" not in csp
    assert client.head("/console").status_code == 200
    assert "/console" not in client.get("/openapi.json").json()["paths"]


def test_the_page_references_only_its_own_assets(client):
    html = client.get("/console").text
    assert not _ANY_HOST.search(html), _ANY_HOST.findall(html)
    refs = [r for r in _REF.findall(html) if not r.startswith("data:")]
    assert "/console/assets/console.js" in refs and "/console/assets/console.css" in refs
    for ref in refs:
        assert ref.startswith("/"), ref
        assert client.get(ref).status_code == 200, ref


def test_every_script_imports_only_its_siblings_and_names_no_host(client):
    """The ES modules: relative imports only (the browser loads them from the same
    directory), no URL of another host in the page's own code."""
    scripts = sorted(p for p in ASSETS.glob("*.js"))
    assert {p.name for p in scripts} >= {"console.js", "api.js", "form.js", "plots.js", "views.js"}
    total = 0
    for path in scripts:
        text = path.read_text(encoding="utf-8")
        total += len(text.splitlines())
        code = _COMMENT.sub("", text)  # comments may cite a URL
        code = code.replace("http://www.w3.org/2000/svg", "")  # a namespace, not a request
        hosts = _ANY_HOST.findall(code)
        assert not hosts, (path.name, hosts)
        imports = [a or b for a, b in _IMPORT.findall(code)]
        if path.name == "console.js":
            assert set(imports) == {"./api.js", "./form.js", "./plots.js", "./views.js"}
        for target in imports:
            assert target.startswith("./"), (path.name, target)
            assert (ASSETS / target).is_file(), (path.name, target)
        r = client.get(f"/console/assets/{path.name}")
        assert r.status_code == 200 and "javascript" in r.headers["content-type"]
        assert r.content == path.read_bytes()
    assert total < 1500, f"{total} lines of JavaScript: keep the page small"
    css = client.get("/console/assets/console.css")
    assert css.headers["content-type"].startswith("text/css")
    assert not _ANY_HOST.search(css.text) and "@import" not in css.text


def _pinned() -> dict[str, str]:
    text = (REPO / "scripts" / "vendor-uplot.sh").read_text()
    return dict(re.findall(r"^(\w+)=(\S+)", text, re.M))


@pytest.mark.parametrize(
    "name, key",
    [
        ("uPlot.esm.js", "SHA256_ESM"),
        ("uPlot.min.css", "SHA256_CSS"),
        ("LICENSE", "SHA256_LICENSE"),
    ],
)
def test_vendored_uplot_is_the_release_as_published(client, name, key):
    pinned = _pinned()
    vendored = ASSETS / "vendor" / "uplot" / name
    assert hashlib.sha256(vendored.read_bytes()).hexdigest() == pinned[key]
    version = (ASSETS / "vendor" / "uplot" / "VERSION").read_text()
    assert version.startswith(f"uplot {pinned['UPLOT_VERSION']} ")
    assert client.get(f"/console/assets/vendor/uplot/{name}").content == vendored.read_bytes()
    if name == "LICENSE":
        assert "Permission is hereby granted" in vendored.read_text()


def test_the_page_and_its_assets_are_package_data():
    """What pyproject.toml ships: every file of app/console (tests/e2e/test_install_e2e.py
    fetches the page from an installed copy)."""
    import tomllib

    data = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    patterns = data["package-data"]["app"]
    app_dir = REPO / "app"
    shipped = {p for pattern in patterns for p in app_dir.glob(pattern) if p.is_file()}
    files = {p for p in CONSOLE_DIR.rglob("*") if p.is_file()}
    assert files and files <= shipped, sorted(str(p) for p in files - shipped)


def test_the_page_follows_the_proxy_root_path(make_client):
    from fastapi.testclient import TestClient

    proxied = TestClient(make_client().app, root_path="/pmc")
    html = proxied.get("/console").text
    assert '"/pmc/console/assets/console.js"' in html and "{{root}}" not in html


def test_the_page_needs_no_key_but_the_api_does(make_client):
    c = make_client(api_key="console-key")
    assert c.get("/console").status_code == 200
    assert c.get("/console/assets/console.js").status_code == 200
    assert c.get("/v1/robots").status_code == 401
