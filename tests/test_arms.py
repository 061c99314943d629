"""The built-in arms plan with their shipped models: planner invariants on random queries."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.learning import checkpoint
from oraclenet.learning.store import ModelStore
from oraclenet.planners import PlanOptions
from tests.support import random_free_points

ARMS = ["arm3", "arm4", "arm6", "panda_shelf"]
MODELS = Path(__file__).parents[1] / "models"


def _load(name: str) -> Environment:
    spec = builtin_spec(name)
    return Environment(spec, checkpoint.load(ModelStore(MODELS).active_path(spec.name), spec))


@pytest.fixture(scope="module", params=ARMS)
def arm(request: pytest.FixtureRequest) -> Environment:
    return _load(request.param)


def test_every_arm_ships_a_model_for_its_world(arm: Environment) -> None:
    assert arm.model is not None and arm.model.meta.get("dataset", {}).get("paths", 0) >= 1000


def test_plans_are_valid_joint_paths_from_start_to_goal(arm: Environment) -> None:
    checker, space = arm.checker, arm.checker.space
    pts = random_free_points(checker, 12, np.random.default_rng(7))
    planner = arm.planner("oraclenet")
    for i in range(0, len(pts), 2):
        s, g = pts[i], pts[i + 1]
        result = planner.plan(s, g, PlanOptions(seed=i))
        assert result.success, result.message
        p = result.path
        assert p.shape[1] == space.dof
        assert np.allclose(p[0], s) and np.allclose(p[-1], g)
        assert bool(space.contains(p).all())  # joint limits hold; continuous joints stay in [0, 2π]
        assert checker.path_is_free(p)
        assert result.length == pytest.approx(space.path_length(p))
        assert result.length >= float(space.distance(s, g)) - 1e-9  # never shorter than the straight line


@pytest.mark.parametrize("name", ["arm3", "arm4", "arm6"])  # the arms with a continuous base joint
def test_a_query_across_the_base_joint_seam_goes_the_short_way(name: str) -> None:
    arm = _load(name)
    space = arm.checker.space
    assert space.wraps
    rng = np.random.default_rng(3)
    for _ in range(200):  # a free pair near either side of the seam, straight-line free the short way
        s = random_free_points(arm.checker, 1, rng)[0]
        g = s.copy()
        s[0], g[0] = space.lo[0] + 0.1, space.hi[0] - 0.1
        if arm.checker.is_valid(s) and arm.checker.segment_is_free(s, g):
            break
    else:
        raise AssertionError("no free pair across the seam in 200 tries")
    result = arm.planner("oraclenet").plan(s, g)
    assert result.success and result.length == pytest.approx(0.2, abs=1e-6)
