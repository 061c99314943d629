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


# --- the document as a product: names, examples, errors as data, links --------------------------

OPERATIONS = {
    ("get", "/health"): "health", ("get", "/ready"): "ready",
    ("get", "/environments"): "listEnvironments", ("post", "/environments"): "createEnvironment",
    ("get", "/environments/{name}"): "getEnvironment", ("delete", "/environments/{name}"): "deleteEnvironment",
    ("get", "/environments/{name}/render.png"): "renderEnvironment",
    ("post", "/environments/{name}/jobs"): "submitJob", ("get", "/jobs"): "listJobs",
    ("get", "/jobs/{job_id}"): "getJob", ("delete", "/jobs/{job_id}"): "deleteJob",
    ("post", "/jobs/{job_id}/cancel"): "cancelJob", ("post", "/plan"): "plan", ("post", "/plan/batch"): "planBatch",
}


def _doc() -> dict[str, Any]:
    loaded: dict[str, Any] = yaml.safe_load((ROOT / "openapi.yaml").read_text())
    return loaded


def _operations(doc: dict[str, Any]) -> dict[tuple[str, str], dict[str, Any]]:
    return {(m, p): op for p, item in doc["paths"].items() for m, op in item.items() if isinstance(op, dict)}


def _validator(doc: dict[str, Any], schema: dict[str, Any]) -> Any:
    import jsonschema

    # OpenAPI 3.1 schemas are JSON Schema 2020-12; their $refs point into the document's components.
    return jsonschema.Draft202012Validator({**schema, "components": doc["components"]})


def test_every_operation_has_a_chosen_name_a_tag_a_summary_and_a_description() -> None:
    from oraclenet import __version__

    doc = _doc()
    operations = _operations(doc)
    assert {k: op["operationId"] for k, op in operations.items()} == OPERATIONS
    declared_tags = {t["name"] for t in doc["tags"]}
    for key, op in operations.items():
        assert op.get("summary") and op.get("description"), key
        assert op.get("tags") and set(op["tags"]) <= declared_tags, key
    assert doc["info"]["version"] == __version__
    assert "Within one major version" in doc["info"]["description"]


def test_examples_cover_every_body_and_are_valid_against_their_own_schemas() -> None:
    doc = _doc()
    checked = 0
    for key, op in _operations(doc).items():
        bodies = []
        if "requestBody" in op:
            bodies.append(("request", op["requestBody"]["content"]["application/json"]))
        for status, response in op["responses"].items():
            json_body = response.get("content", {}).get("application/json")
            if json_body is not None:
                bodies.append((status, json_body))
        for where, media in bodies:
            assert media.get("examples"), f"{key} {where}: no example"
            validator = _validator(doc, media["schema"])
            for name, example in media["examples"].items():
                errors = [e.message for e in validator.iter_errors(example["value"])]
                assert errors == [], f"{key} {where} example {name}: {errors}"
                checked += 1
    assert checked > 60


def test_error_codes_are_an_enum_and_each_operation_lists_its_own_under_each_status() -> None:
    from service.errors import CODES, STATUS_BY_CODE, ErrorCode

    doc = _doc()
    assert doc["components"]["schemas"]["ErrorCode"]["enum"] == [c.value for c in ErrorCode]
    assert doc["components"]["schemas"]["ErrorDetail"]["properties"]["code"]["$ref"] == "#/components/schemas/ErrorCode"
    assert set(CODES) | {ErrorCode.HTTP_ERROR} == set(ErrorCode)
    plan_errors = doc["paths"]["/plan"]["post"]["responses"]["422"]["content"]["application/json"]["examples"]
    assert {"START_STATE_IN_COLLISION", "PLANNING_FAILED", "VALIDATION_ERROR"} <= set(plan_errors)
    for key, op in _operations(doc).items():
        for status, response in op["responses"].items():
            if status.startswith(("4", "5")) and key != ("get", "/ready"):
                codes = set(response["content"]["application/json"]["examples"])
                assert codes, key
                assert {STATUS_BY_CODE[c] for c in codes} == {int(status)}, (key, status, codes)
                assert all(f"`{c}`" in response["description"] for c in codes)


def test_every_code_the_code_raises_is_in_the_enum() -> None:
    # A code that is not in the enum would answer 500 and break the document's promise.
    import re

    from service.errors import STATUS_BY_CODE

    raised: set[str] = set()
    for folder in ("service", "runtime", "oraclenet"):
        for path in (ROOT / folder).rglob("*.py"):
            text = path.read_text()
            raised |= set(re.findall(r'ApiError\(\s*"([A-Z_]+)"', text))
            raised |= set(re.findall(r'code = "([A-Z_]+)"', text))
            raised |= {f"{w}_{rest}" for rest in re.findall(r'QueryError\(\s*f"\{kind\}_([A-Z_]+)"', text)
                       for w in ("START", "GOAL")}
    raised.discard("ORACLENET_ERROR")  # the base class's, never raised itself
    assert raised and raised <= set(STATUS_BY_CODE), raised - set(STATUS_BY_CODE)


def test_links_chain_a_created_environment_and_a_submitted_job() -> None:
    doc = _doc()
    by_id = {op["operationId"]: op for op in _operations(doc).values()}
    created = doc["paths"]["/environments"]["post"]["responses"]["201"]["links"]
    submitted = doc["paths"]["/environments/{name}/jobs"]["post"]["responses"]["202"]["links"]
    assert {link["operationId"] for link in created.values()} == {
        "getEnvironment", "plan", "submitJob", "renderEnvironment", "deleteEnvironment"}
    assert created["plan"]["requestBody"]["environment"] == "$response.body#/name"
    assert {link["operationId"] for link in submitted.values()} == {"getJob", "cancelJob", "deleteJob"}
    for link in [*created.values(), *submitted.values()]:
        target = by_id[link["operationId"]]
        names = {p["name"] for p in target.get("parameters", []) if p["in"] == "path"}
        assert set(link.get("parameters", {})) == names, link


def test_the_committed_document_passes_openapi_spec_validator() -> None:
    from openapi_spec_validator import validate

    validate(_doc())


def test_the_readme_curl_bodies_are_the_documents_examples() -> None:
    import json
    import re

    from service.examples import _stored

    values = [e["value"] for e in _stored().values()]
    readme = (ROOT / "README.md").read_text()
    bodies = [json.loads(b) for b in re.findall(r"-d '(\{.*?\})'", readme, flags=re.S)]
    assert len(bodies) >= 5
    missing = [b for b in bodies if b not in values]
    assert missing == [], f"README bodies that no example shows (run scripts/make_examples.py): {missing}"
