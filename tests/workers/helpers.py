"""Helpers of the worker tests: the tiny environment, storing a user environment, waiting on a job."""

from __future__ import annotations

import copy
import json
import time
from collections.abc import Callable
from typing import Any

from rq.job import Job

from oraclenet.spec import parse_spec
from runtime import queue as wq
from runtime.settings import Settings

TINY: dict[str, Any] = {
    "name": "tiny",
    "description": "a tiny environment for the worker tests",
    "bounds": [[0, 20], [0, 20]],
    "obstacles": [{"type": "box", "size": [2, 14, 2], "pose": {"xyz": [10, 7, 0]}}],
    "oracle": {"nodes_per_axis": 20, "paths": 300, "resample_step": 1.0},
    "network": {"kind": "mlp", "layers": 1, "units": 16},
    "training": {"epochs": 2, "max_minutes": 1, "batch_size": 32},
    "planner": {"max_steps": 60, "fallback_time_s": 0.5, "rrtstar_time_s": 0.1},
}
ENDED = {"finished", "failed", "canceled", "stopped"}


def tiny_raw(name: str = "tiny", **sections: dict[str, Any]) -> dict[str, Any]:
    raw = copy.deepcopy(TINY)
    raw["name"] = name
    for key, value in sections.items():
        raw[key] = {**raw.get(key, {}), **value}
    return raw


Submit = Callable[[str, str, dict[str, Any]], list[Job]]


def write_env(settings: Settings, raw: dict[str, Any]) -> None:
    """Store a user environment exactly as service/catalog.py does."""
    spec = parse_spec(raw)
    path = settings.user_envs_dir / f"{spec.name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(spec.model_dump(mode="json"), indent=1))


def wait_for(
    job: Job, statuses: set[str] = ENDED, timeout: float = 120.0, seen: list[dict[str, Any]] | None = None
) -> dict[str, Any]:
    """Poll the job's view until its status is one of `statuses`; return that view."""
    deadline = time.monotonic() + timeout
    while True:
        view = wq.job_view(job)
        if seen is not None:
            seen.append(view)
        if view["status"] in statuses:
            return view
        if time.monotonic() > deadline:
            raise AssertionError(f"job {job.id} still {view['status']} after {timeout} s: {view}")
        time.sleep(0.1)
