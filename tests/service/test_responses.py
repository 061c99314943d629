"""The planning routes' orjson encoding (`service.responses`): the JSON `PlanResult.to_dict` gives, byte
for byte apart, from the core's arrays and dataclasses as they are."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from oraclenet.environment import Environment
from oraclenet.planners import PlanOptions, PlanResult
from service.responses import PlanJSONResponse, plan_content


def _as_sent(result: PlanResult) -> object:
    return json.loads(bytes(PlanJSONResponse(plan_content(result)).body))


def test_a_plan_goes_out_as_to_dict_says(tiny_env: Environment) -> None:
    result = tiny_env.planner("oraclenet").plan([2.0, 2.0], [18.0, 2.0], PlanOptions(seed=1))
    assert result.success and len(result.path) > 2
    assert _as_sent(result) == json.loads(json.dumps(result.to_dict()))


def test_views_numpy_scalars_and_failures_go_out_alike(tiny_env: Environment) -> None:
    # what orjson's numpy support does not take itself (a reversed view, numpy's own scalars) goes
    # through the fallback, to the same JSON
    result = tiny_env.planner("oraclenet").plan([2.0, 2.0], [18.0, 2.0], PlanOptions(seed=1))
    stats = replace(result.stats, steps=np.int64(result.stats.steps))  # type: ignore[arg-type]
    odd = replace(result, path=result.path[::-1], length=np.float64(result.length), stats=stats)
    assert not odd.path.flags["C_CONTIGUOUS"]
    assert _as_sent(odd) == json.loads(json.dumps({**result.to_dict(), "path": result.path[::-1].tolist()}))
    failed = PlanResult(np.zeros((0, 2)), False, 0.0, "oraclenet", message="no path")
    assert _as_sent(failed) == json.loads(json.dumps(failed.to_dict()))


def test_what_json_cannot_say_is_refused() -> None:
    with pytest.raises(TypeError):
        PlanJSONResponse({"path": object()})
