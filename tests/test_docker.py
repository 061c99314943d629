"""The container files, checked without a Docker engine: compose's shape and that the images run the
same entry points the tests exercise (the API factory and `python -m workers`)."""

from __future__ import annotations

import re
import shlex
from pathlib import Path
from typing import Any

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
API_COMMAND = "uvicorn service.app:create_app --factory"


@pytest.fixture(scope="module")
def compose() -> dict[str, Any]:
    data = yaml.safe_load((ROOT / "docker-compose.yml").read_text())
    assert isinstance(data, dict)
    return data


@pytest.fixture(scope="module")
def dockerfile() -> str:
    return (ROOT / "Dockerfile").read_text()


def command(service: dict[str, Any]) -> str:
    value = service["command"]
    return " ".join(value) if isinstance(value, list) else " ".join(shlex.split(value))


def test_three_services(compose: dict[str, Any]) -> None:
    assert set(compose["services"]) == {"redis", "api", "worker"}
    assert compose["services"]["redis"]["image"].startswith("redis:7-alpine")


def test_healthchecks(compose: dict[str, Any]) -> None:
    services = compose["services"]
    redis_check = services["redis"]["healthcheck"]["test"]
    assert "redis-cli" in redis_check and "ping" in redis_check
    api_check = " ".join(services["api"]["healthcheck"]["test"])
    assert "urllib" in api_check and "/health" in api_check
    # The image's HEALTHCHECK probes the API; a worker serves no HTTP, so it must not inherit it.
    assert services["worker"]["healthcheck"] == {"disable": True}


def test_dependencies_wait_for_a_healthy_redis(compose: dict[str, Any]) -> None:
    for name in ("api", "worker"):
        assert compose["services"][name]["depends_on"] == {"redis": {"condition": "service_healthy"}}


def test_environment_and_shared_volumes(compose: dict[str, Any]) -> None:
    api, worker = compose["services"]["api"], compose["services"]["worker"]
    for service in (api, worker):
        env = service["environment"]
        assert env["REDIS_URL"] == "redis://redis:6379/0"
        assert env["ORACLENET_MODELS_DIR"] == "/srv/models" and env["ORACLENET_DATA_DIR"] == "/srv/data"
    assert sorted(api["volumes"]) == sorted(worker["volumes"]) == ["data:/srv/data", "models:/srv/models"]
    assert {"models", "data"} <= set(compose["volumes"])


def test_worker_scales(compose: dict[str, Any]) -> None:
    worker = compose["services"]["worker"]
    assert "ports" not in worker and "container_name" not in worker
    assert "container_name" not in compose["services"]["api"]


def test_commands_are_the_tested_entry_points(compose: dict[str, Any], dockerfile: str) -> None:
    from service.app import create_app
    from service.settings import Settings
    from workers.__main__ import main  # noqa: F401  # what `python -m workers` runs (tests/workers run it too)

    assert callable(create_app) and create_app(Settings(redis_url=None)).title == "OracleNet Service"
    assert command(compose["services"]["api"]).startswith(API_COMMAND)
    assert command(compose["services"]["worker"]) == "python -m workers"
    cmd = re.search(r"^CMD\s+(\[.*\])\s*$", dockerfile, re.MULTILINE)
    assert cmd is not None
    assert " ".join(yaml.safe_load(cmd.group(1))).startswith(API_COMMAND)


def test_dockerfile(dockerfile: str) -> None:
    assert re.search(r"^FROM python:3\.11-slim\b", dockerfile, re.MULTILINE)
    user = re.search(r"^USER\s+(\S+)", dockerfile, re.MULTILINE)
    assert user is not None and user.group(1) not in ("root", "0")
    assert re.search(r"^HEALTHCHECK\b.*\n?.*urllib\.request.*/health", dockerfile, re.MULTILINE)
    install = re.search(r"^RUN pip install .*-r requirements\.txt", dockerfile, re.MULTILINE)
    assert install is not None and "--extra-index-url https://download.pytorch.org/whl/cpu" in install.group(0)
    assert "COPY requirements.txt" in dockerfile
    assert "torch==2.13.0" in (ROOT / "requirements.txt").read_text()  # the pin the CPU index serves


def test_dockerignore() -> None:
    ignored = set((ROOT / ".dockerignore").read_text().split())
    assert {".venv", "data", ".git", ".pytest_cache", ".mypy_cache", "**/__pycache__"} <= ignored
