"""An API process loads the compiled kernels as it starts, so its first plan of each robot kind runs as
fast as the next (numba loads a cached kernel into a process the first time it is called there, which
took a first 30 ms panda_shelf request past its deadline: `benchmarks/first_request.md`)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

# A fresh process: which of the kernels a plan calls are loaded once the app has started, before any
# request (a kernel's dispatcher lists the signatures loaded into this process).
_CHILD = """
import json, sys, tempfile
from fastapi.testclient import TestClient
from runtime.settings import Settings
from service.app import create_app
from oraclenet.planners.compiled import _advance
from oraclenet.robots.sphere_motion import motion_stage
from oraclenet.learning.perceptron import perceptron_kernel
app = create_app(Settings(redis_url=None, data_dir=tempfile.mkdtemp(), warm_kernels=sys.argv[1] == "on"))
with TestClient(app):
    print(json.dumps({k.__name__: len(k.signatures) for k in (_advance, motion_stage, perceptron_kernel)}))
"""


def _loaded(warm: bool) -> dict[str, int]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORACLENET_") and k != "REDIS_URL"}
    done = subprocess.run([sys.executable, "-c", _CHILD, "on" if warm else "off"], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    loaded: dict[str, int] = json.loads(done.stdout.strip().splitlines()[-1])
    return loaded


@pytest.mark.parametrize("warm", [True, False])
def test_the_app_loads_the_kernels_before_its_first_request_unless_told_not_to(warm: bool) -> None:
    loaded = _loaded(warm)
    # the rollout's compiled advance (point robot, planar arms), the URDF arm's motion checks, the network
    if warm:
        assert all(n > 0 for n in loaded.values()), loaded
    else:
        assert all(n == 0 for n in loaded.values()), loaded
