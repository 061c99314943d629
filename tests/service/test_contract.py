"""The committed openapi.yaml is what the app serves."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
import yaml

from runtime.settings import Settings
from service.app import create_app

ROOT = Path(__file__).resolve().parents[2]
MakeSettings = Callable[..., Settings]  # the make_settings fixture (tests/service/conftest.py)
FIX = "openapi.yaml is out of date: run `python scripts/export_openapi.py` and commit the result"


def test_committed_openapi_matches_the_app(make_settings: MakeSettings) -> None:
    committed = yaml.safe_load((ROOT / "openapi.yaml").read_text())
    served = create_app(make_settings()).openapi()
    assert committed == served, FIX


def test_document_does_not_depend_on_settings_but_the_key(make_settings: MakeSettings) -> None:
    # Only whether a key is set shows (as the bearer scheme): caps, Redis and folders do not.
    keyed = create_app(make_settings(api_key="k", max_paths=10, redis_url=None)).openapi()
    assert keyed == create_app(make_settings(api_key="other")).openapi()
    assert create_app(make_settings(max_paths=10)).openapi() == create_app(make_settings()).openapi()


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("export_openapi", ROOT / "scripts" / "export_openapi.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_export_script_check_mode(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    script = _script()
    assert script.main(["--check"]) == 0, capsys.readouterr().err + "\n" + FIX
    stale = tmp_path / "openapi.yaml"
    stale.write_text((ROOT / "openapi.yaml").read_text().replace("OracleNet Service", "Something Else", 1))
    capsys.readouterr()
    assert script.main(["--check", "--output", str(stale)]) == 1
    out = capsys.readouterr()
    assert "-  title: Something Else" in out.out and "+  title: OracleNet Service" in out.out
    assert "export_openapi.py" in out.err
    fresh = tmp_path / "fresh.yaml"
    assert script.main(["--output", str(fresh)]) == 0
    assert fresh.read_text() == (ROOT / "openapi.yaml").read_text()  # stable output


def test_bearer_auth_is_declared_only_where_it_is_enforced(make_settings: Any) -> None:
    from fastapi.testclient import TestClient

    from service.app import create_app

    with TestClient(create_app(make_settings())) as open_app:
        doc = open_app.get("/openapi.json").json()
        assert "securitySchemes" not in doc.get("components", {})
        assert not [op for item in doc["paths"].values() for op in item.values() if "security" in op]
        assert open_app.post("/environments", json={}).status_code == 422  # open: no 401
    with TestClient(create_app(make_settings(api_key="s3cret"))) as guarded:
        doc = guarded.get("/openapi.json").json()
        assert "HTTPBearer" in doc["components"]["securitySchemes"]
        assert "security" in doc["paths"]["/environments"]["post"]
        assert guarded.post("/environments", json={}).status_code == 401
