"""The built-in arms plan with their shipped models: planner invariants on random queries."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.learning import checkpoint
from oraclenet.learning.store import ModelStore
from oraclenet.planners import PlanOptions
from tests.support import random_free_points

ARMS = ["arm3", "arm4", "arm6", "panda_shelf"]
MODELS = Path(__file__).parents[1] / "models"
Array = NDArray[np.float64]


def _load(name: str) -> Environment:
    spec = builtin_spec(name)
    return Environment(spec, checkpoint.load(ModelStore(MODELS).active_path(spec.name), spec))


@pytest.fixture(scope="module", params=ARMS)
def arm(request: pytest.FixtureRequest) -> Environment:
    return _load(request.param)


def test_every_arm_ships_a_model_for_its_world(arm: Environment) -> None:
    assert arm.model is not None and arm.model.meta.get("dataset", {}).get("paths", 0) >= 1000


def _nontrivial_pairs(arm: Environment, n: int, rng: np.random.Generator) -> list[tuple[Array, Array]]:
    """Free pairs that no single straight motion joins: only the network (or the fallback) solves them."""
    out: list[tuple[Array, Array]] = []
    while len(out) < n:
        s, g = random_free_points(arm.checker, 2, rng)
        if not arm.checker.segment_is_free(s, g):
            out.append((s, g))
    return out


def test_plans_are_valid_joint_paths_from_start_to_goal(arm: Environment) -> None:
    checker, space = arm.checker, arm.checker.space
    planner = arm.planner("oraclenet")
    neural = 0
    for i, (s, g) in enumerate(_nontrivial_pairs(arm, 6, np.random.default_rng(7))):
        result = planner.plan(s, g, PlanOptions(seed=i))
        assert result.success, result.message
        p = result.path
        assert p.shape[1] == space.dof
        assert np.allclose(p[0], s) and np.allclose(p[-1], g)
        assert bool(space.contains(p).all())  # joint limits hold; continuous joints stay in [0, 2π]
        assert checker.path_is_free(p)
        assert result.length == pytest.approx(space.path_length(p))
        assert result.length > float(space.distance(s, g))  # the straight line is blocked
        neural += result.stats.neural_success and result.stats.steps > 0
    assert neural >= 4  # most by the network's own rollout, not by the fallback


@pytest.mark.parametrize("name", ["arm3", "arm4", "arm6"])  # the arms with a continuous base joint
def test_a_query_across_the_base_joint_seam_goes_the_short_way(name: str) -> None:
    arm = _load(name)
    checker, space = arm.checker, arm.checker.space
    assert space.wraps
    rng = np.random.default_rng(3)
    # Base angles 0.1 either side of the seam, the other joints apart enough that no straight motion
    # joins them: the rollout must find its way, and crossing the seam is the short way round.
    for _ in range(500):
        s, g = random_free_points(checker, 2, rng)
        s[0], g[0] = space.lo[0] + 0.1, space.hi[0] - 0.1
        if checker.is_valid(s) and checker.is_valid(g) and not checker.segment_is_free(s, g):
            result = arm.planner("oraclenet").plan(s, g, PlanOptions(seed=0, fallback=False))
            if result.success:
                break
    else:
        raise AssertionError("no non-trivial pair across the seam that the network solved in 500 tries")
    assert result.stats.steps > 0
    # Any path that does not cross the seam turns the base by at least 2π − 0.2 on its own.
    assert result.length < 2 * np.pi - 0.2
    unwrapped = np.abs(np.diff(result.path[:, 0]))
    assert (unwrapped > np.pi).any()  # some step of the path goes over the seam
