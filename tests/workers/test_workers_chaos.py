"""A short chaos run (benchmarks/chaos.py): pipelines through `oraclenet up` while work horses, workers,
the embedded Redis and the launcher itself are killed. Nothing is lost, nothing ends without its cause,
no model is made twice from the same inputs, every model loads, and `/plan` keeps answering."""

from __future__ import annotations

import pytest

from benchmarks.chaos import chaos
from tests.workers.test_workers_launcher import ROOT

pytestmark = pytest.mark.skipif(not (ROOT / "models" / "simple1").is_dir(), reason="needs the shipped simple1 model")


def test_kills_lose_nothing_and_repeat_nothing() -> None:
    result = chaos(seconds=40, kills=8, envs=2, targets=("horse", "worker", "redis", "launcher"), seed=3, settle_s=180)
    assert result["kill_count"] >= 4, result["kills"]
    assert result["jobs"] > 0
    # What each job not ended is waiting in (its status and stage) says which recovery missed it.
    assert result["lost"] == [] and result["unfinished"] == [], (result["stuck"], result["statuses"], result["kills"])
    assert result["failed_without_cause"] == []
    assert result["duplicate_models"] == [] and result["unloadable_models"] == []
    assert result["statuses"]["finished"] > 0
    assert result["plan_availability"] >= 0.99, result["plan_availability"]
