"""Property-based tests of the COMMITTED openapi.yaml against the app in-process (ASGI), with
schemathesis' default checks: no server errors, only documented status codes, and content types,
headers and bodies that match the document.

The schema is loaded at import time and the app is built in a module fixture (with private data and
models folders, the test Redis and a queue no worker listens on: enqueued jobs only need to enqueue
fine, and are never run). `schemathesis.pytest.from_fixture` would be the natural way to do this,
but schemathesis 4.32.5's lazy loader reads `request.node._nodeid`, which pytest 9 no longer has.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from pydantic import SecretStr
from schemathesis.config import SchemathesisConfig

from service.app import create_app
from tests.service.support import IsolatedSettings, clean_queue

if TYPE_CHECKING:
    # Case[...] of an OpenAPI operation; schemathesis defines this alias for type checkers only.
    from schemathesis.specs.openapi.schemas import OpenApiCase

ROOT = Path(__file__).resolve().parents[2]

# The same configuration as a live `schemathesis run` (schemathesis.toml: which operations refuse
# well-formed data with a documented 422 for rules JSON Schema cannot state).
CONFIG = SchemathesisConfig.from_path(ROOT / "schemathesis.toml")
schema = schemathesis.openapi.from_path(ROOT / "openapi.yaml", config=CONFIG)
# With a key set, the documented bearer scheme is enforced, so the auth checks (a missing or wrong token
# must be refused with 401) test something; the cases themselves carry the right token.
API_KEY = "schemathesis-key"
AUTH = {"Authorization": f"Bearer {API_KEY}"}


@pytest.fixture(scope="module")
def app(tmp_path_factory: pytest.TempPathFactory, redis_url: str, queue_name: str) -> Any:
    root = tmp_path_factory.mktemp("schemathesis")
    app = create_app(
        IsolatedSettings(
            data_dir=root / "data", models_dir=root / "models", redis_url=redis_url, queue_name=queue_name,
            plan_threads=1, api_key=SecretStr(API_KEY),
        )
    )
    return app


@schema.parametrize()
@settings(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
def test_api_conforms_to_openapi_yaml(case: OpenApiCase, app: Any) -> None:
    # What schemathesis.openapi.from_asgi sets: calls, and the probes some checks send (e.g. ignored_auth),
    # go to the app in-process. (`case.operation.schema` is parametrize's copy of `schema`.)
    case.operation.schema.app = app
    case.call_and_validate(app=app, headers=AUTH)


@pytest.fixture(scope="module")
def stateful_app(tmp_path_factory: pytest.TempPathFactory, redis_url: str, queue_name: str) -> Iterator[Any]:
    """An app of its own, on a queue of its own, that each stateful scenario resets."""
    name = f"{queue_name}-stateful"
    root = tmp_path_factory.mktemp("stateful")
    yield create_app(
        IsolatedSettings(
            data_dir=root / "data", models_dir=root / "models", redis_url=redis_url, queue_name=name,
            plan_threads=1, api_key=SecretStr(API_KEY),
        )
    ), name
    clean_queue(redis_url, name)


def test_stateful_workflows_follow_the_links(stateful_app: tuple[Any, str], redis_url: str) -> None:
    # Schemathesis' stateful mode chains calls through the document's links (create an environment,
    # then get, render, train or delete it; submit a job, then get, cancel or delete it), so the
    # responses of one step must carry what the next one needs.
    from fastapi.testclient import TestClient
    from hypothesis import settings as hypothesis_settings

    app, queue = stateful_app
    client = TestClient(app)
    base = schema.as_state_machine()
    assert base.bundles, "no links in openapi.yaml: stateful tests would have nothing to follow"

    class Workflow(base):  # type: ignore[misc,valid-type]
        def setup(self) -> None:
            # Every scenario starts from the same server state. What an earlier one created (an
            # environment, queued jobs against the quotas) would make the same calls answer 409 or
            # 429, so that a failing scenario replayed by Hypothesis takes other steps, and it reports
            # FlakyStrategyDefinition instead of the failure.
            clean_queue(redis_url, queue)
            for env in client.get("/environments").json()["environments"]:
                if not env["builtin"]:
                    assert client.delete(f"/environments/{env['name']}", headers=AUTH).status_code == 204

        def get_call_kwargs(self, case: Any) -> dict[str, Any]:
            case.operation.schema.app = app
            return {"app": app, "headers": AUTH}

    Workflow.run(
        settings=hypothesis_settings(
            max_examples=25, stateful_step_count=6, deadline=None,
            suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
            # The same scenarios on every run, so that CI and a developer see the same ones; the live
            # run (benchmarks/contract_live.py) is the one that explores.
            derandomize=True, database=None,
        )
    )
