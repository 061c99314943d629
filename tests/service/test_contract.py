"""The committed openapi.yaml is what the app serves."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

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


def test_document_does_not_depend_on_settings(make_settings: MakeSettings) -> None:
    keyed = create_app(make_settings(api_key="k", max_paths=10, redis_url=None)).openapi()
    assert keyed == create_app(make_settings()).openapi()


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
