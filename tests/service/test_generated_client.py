"""A client generated from the committed openapi.yaml (openapi-python-client, into a temporary folder:
nothing generated is committed) runs the README's walk-through against a live `oraclenet up`: list,
plan, create, a pipeline with a small budget, poll, plan on the new environment, render, delete."""

from __future__ import annotations

import importlib
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from service.examples import example
from tests.workers.test_workers_supervision import _up

ROOT = Path(__file__).resolve().parents[2]
GENERATOR = shutil.which("openapi-python-client", path=str(Path(sys.executable).parent))

pytestmark = [
    pytest.mark.skipif(GENERATOR is None, reason="openapi-python-client is not installed (requirements-dev.txt)"),
    pytest.mark.skipif(not (ROOT / "models" / "difficult3").is_dir(), reason="needs the shipped difficult3 model"),
]
PACKAGE = "oraclenet_client"
OPERATIONS = {
    "health", "ready", "list_environments", "create_environment", "get_environment", "delete_environment",
    "render_environment", "submit_job", "list_jobs", "get_job", "cancel_job", "delete_job", "plan", "plan_batch",
}


@pytest.fixture(scope="module")
def client_package(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ModuleType]:
    out = tmp_path_factory.mktemp("generated")
    assert GENERATOR is not None
    done = subprocess.run(
        [GENERATOR, "generate", "--path", str(ROOT / "openapi.yaml"), "--meta", "none",
         "--output-path", str(out / PACKAGE)],
        capture_output=True, text=True, timeout=300,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    # The one thing it leaves out is the PNG body, which it cannot model; everything else is generated.
    printed = done.stdout + done.stderr
    warnings = [line for line in printed.splitlines() if line.startswith("WARNING parsing")]
    assert warnings == ["WARNING parsing GET /environments/{name}/render.png within environments."], printed
    sys.path.insert(0, str(out))
    try:
        yield importlib.import_module(PACKAGE)
    finally:
        sys.path.remove(str(out))
        for name in [m for m in sys.modules if m == PACKAGE or m.startswith(PACKAGE + ".")]:
            del sys.modules[name]


def _api(package: ModuleType, tag: str, operation: str) -> Any:
    return importlib.import_module(f"{package.__name__}.api.{tag}.{operation}")


def test_generated_method_names_read_like_the_route_names(client_package: ModuleType) -> None:
    api = Path(str(client_package.__file__)).parent / "api"
    names = {p.stem for p in api.glob("*/*.py") if p.stem != "__init__"}
    assert names == OPERATIONS
    assert not [n for n in names if "_post" in n or "_get" in n or "__" in n]


def test_the_readme_walk_through_runs_through_the_generated_client(
    client_package: ModuleType, tmp_path: Path
) -> None:
    models = importlib.import_module(f"{PACKAGE}.models")
    shutil.copytree(ROOT / "models" / "difficult3", tmp_path / "models" / "difficult3")
    with _up(tmp_path, workers=1) as (base, _):
        client = client_package.Client(base_url=base, timeout=30.0, raise_on_unexpected_status=True)

        listed = _api(client_package, "environments", "list_environments").sync(client=client)
        by_name = {e.name: e for e in listed.environments}
        assert by_name["difficult3"].trained and by_name["difficult3"].builtin

        plan = _api(client_package, "planning", "plan")
        answer = plan.sync(client=client, body=models.PlanRequest.from_dict(example("plan_2d_request")["value"]))
        assert isinstance(answer, models.PlanOut) and answer.success
        assert answer.path[0] == [5.0, 5.0] and answer.path[-1] == [95.0, 95.0]

        # The README's corridor, with a budget that trains in seconds.
        spec = dict(example("environment_spec_2d")["value"])
        spec.update(oracle={"nodes_per_axis": 40, "paths": 300}, training={"max_minutes": 0.1, "threads": 1})
        created = _api(client_package, "environments", "create_environment").sync_detailed(
            client=client, body=models.EnvironmentSpec.from_dict(spec))
        assert created.status_code == 201 and created.headers["location"] == "/environments/corridor"
        assert created.parsed.name == "corridor" and not created.parsed.trained

        submitted = _api(client_package, "jobs", "submit_job").sync_detailed(
            "corridor", client=client, body=models.JobRequest.from_dict({"kind": "pipeline"}))
        assert submitted.status_code == 202
        job_id = submitted.parsed.id
        assert submitted.headers["location"] == f"/jobs/{job_id}"
        get_job = _api(client_package, "jobs", "get_job")
        deadline = time.monotonic() + 240
        job = get_job.sync(job_id, client=client)
        while job.status not in ("finished", "failed", "canceled", "stopped") and time.monotonic() < deadline:
            time.sleep(1)
            job = get_job.sync(job_id, client=client)
        assert job.status == "finished", job.to_dict()

        answer = plan.sync(client=client, body=models.PlanRequest.from_dict(example("plan_user_request")["value"]))
        assert isinstance(answer, models.PlanOut) and answer.success and answer.planner == "oraclenet"

        # The PNG is the one body the generator leaves unmodelled: read it raw, from a client that does
        # not treat an unmodelled 200 as unexpected.
        loose = client_package.Client(base_url=base, timeout=30.0)
        drawn = _api(client_package, "environments", "render_environment").sync_detailed(
            "corridor", client=loose, start="5,35", goal="5,5")
        assert drawn.status_code == 200 and drawn.content.startswith(b"\x89PNG")

        deleted = _api(client_package, "environments", "delete_environment").sync_detailed("corridor", client=client)
        assert deleted.status_code == 204
        gone = _api(client_package, "environments", "get_environment").sync("corridor", client=loose)
        assert isinstance(gone, models.ErrorResponse) and gone.error.code == models.ErrorCode.UNKNOWN_ENVIRONMENT
