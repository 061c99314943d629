"""The container files, checked without a Docker engine, against what can drift: the entry points the
launcher runs, the packages the project ships, and the pinned requirements the Makefile installs."""

from __future__ import annotations

import re
import shlex
import tomllib
from pathlib import Path
from typing import Any

import pytest
import yaml

from runtime.launcher import API_MODULE_ARGS, WORKER_MODULE_ARGS

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def compose() -> dict[str, Any]:
    data = yaml.safe_load((ROOT / "docker-compose.yml").read_text())
    assert isinstance(data, dict)
    return data


@pytest.fixture(scope="module")
def dockerfile() -> str:
    return (ROOT / "Dockerfile").read_text()


def _words(value: Any) -> list[str]:
    return [str(v) for v in value] if isinstance(value, list) else shlex.split(str(value))


def _without_python_m(words: list[str]) -> list[str]:
    """`python -m uvicorn ...` and `uvicorn ...` run the same module."""
    return words[2:] if words[:2] in (["python", "-m"], ["python3", "-m"]) else words


def test_compose_and_image_run_what_the_launcher_runs(compose: dict[str, Any], dockerfile: str) -> None:
    api = _without_python_m(_words(compose["services"]["api"]["command"]))
    assert tuple(api[: len(API_MODULE_ARGS)]) == API_MODULE_ARGS
    worker = _without_python_m(_words(compose["services"]["worker"]["command"]))
    assert tuple(worker) == WORKER_MODULE_ARGS
    cmd = re.search(r"^CMD\s+(\[.*\])\s*$", dockerfile, re.MULTILINE)
    assert cmd is not None
    image = _without_python_m(yaml.safe_load(cmd.group(1)))
    assert tuple(image[: len(API_MODULE_ARGS)]) == API_MODULE_ARGS


def test_entry_points_exist() -> None:
    # What the commands name must import: a renamed module would make the image start nothing.
    import importlib

    from runtime.settings import Settings

    module, _, factory = API_MODULE_ARGS[1].partition(":")
    app = getattr(importlib.import_module(module), factory)(Settings(redis_url=None))
    assert app.title == "OracleNet Service"
    assert importlib.util.find_spec(f"{WORKER_MODULE_ARGS[0]}.__main__") is not None


def test_image_copies_every_package_the_project_installs(dockerfile: str) -> None:
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    packages = {p.rstrip("*") for p in pyproject["tool"]["setuptools"]["packages"]["find"]["include"]}
    copied = set(re.findall(r"^COPY\s+(?:--\S+\s+)*(\S+)\s+\./\1\s*$", dockerfile, re.MULTILINE))
    assert packages <= copied, f"the image lacks {sorted(packages - copied)}"
    for package in packages:
        assert (ROOT / package / "__init__.py").exists()


def test_image_installs_the_pins_the_makefile_installs(dockerfile: str) -> None:
    makefile = (ROOT / "Makefile").read_text()
    dev = (ROOT / "requirements-dev.txt").read_text().split()
    # The Makefile installs requirements-dev.txt, which pulls in requirements.txt: the runtime pins.
    assert "-r requirements-dev.txt" in makefile and "-r" in dev and "requirements.txt" in dev
    install = re.search(r"^RUN pip install .*-r (\S+)", dockerfile, re.MULTILINE)
    assert install is not None and install.group(1) == "requirements.txt"
    assert f"COPY {install.group(1)}" in dockerfile
    # The CPU index serves the torch that requirements.txt pins; a CUDA torch would be several GB.
    assert "download.pytorch.org/whl/cpu" in install.group(0)
    assert re.search(r"^torch==2\.13\.0$", (ROOT / "requirements.txt").read_text(), re.MULTILINE)


def test_services_share_the_stores_and_wait_for_redis(compose: dict[str, Any], dockerfile: str) -> None:
    services = compose["services"]
    api, worker = services["api"], services["worker"]
    for service in (api, worker):
        assert service["depends_on"] == {"redis": {"condition": "service_healthy"}}
        assert service["environment"]["REDIS_URL"].startswith("redis://redis:")
    # Both read the folders the image's settings point at, from the same volumes.
    for name in ("ORACLENET_MODELS_DIR", "ORACLENET_DATA_DIR"):
        folder = re.search(rf"{name}=(\S+)", dockerfile)
        assert folder is not None
        assert any(v.endswith(f":{folder.group(1)}") for v in api["volumes"])
    assert sorted(api["volumes"]) == sorted(worker["volumes"])
    # A worker serves no HTTP: the image's API health check must not mark it unhealthy.
    assert worker["healthcheck"] == {"disable": True}
    assert "ports" not in worker and "container_name" not in worker  # it scales


def test_build_context_leaves_out_local_state() -> None:
    ignored = set((ROOT / ".dockerignore").read_text().split())
    assert {".venv", "data", ".git"} <= ignored


def test_image_and_setup_compile_the_collision_kernels_where_they_run(dockerfile: str) -> None:
    # The first check of each robot kind would otherwise wait ~20 s for numba in a fresh container or
    # checkout; in the image the cache must be a folder the service's user may write to.
    call = 'python -c "from oraclenet.kernels import compile_kernels; compile_kernels()"'
    assert call in dockerfile
    cache = re.search(r"NUMBA_CACHE_DIR=(\S+)", dockerfile)
    assert cache is not None
    install = dockerfile.index("pip install --no-deps --no-build-isolation .")
    assert install < dockerfile.index(call) < dockerfile.index(f"chown -R oraclenet:oraclenet /srv {cache.group(1)}")
    assert dockerfile.index(f"chown -R oraclenet:oraclenet /srv {cache.group(1)}") < dockerfile.index("USER oraclenet")
    # make setup / run / test: from a clean cache, again whenever a kernel module changes (numba's cache
    # of a kernel does not notice a change to another module's kernel it compiles in)
    makefile = (ROOT / "Makefile").read_text()
    again = '$(BIN)/python -c "from oraclenet.kernels import clear_kernel_caches, compile_kernels; ' \
            'clear_kernel_caches(); compile_kernels()"'
    assert again in makefile
    assert "$(KERNELS): $(STAMP) $(KERNEL_SOURCES)" in makefile
    assert all(f"{target}: $(KERNELS)" in makefile for target in ("setup", "run", "test"))
