"""The network does the planning: on queries that no straight motion solves, the shipped model's rollout
connects without repair far more often than a policy of zeros or of noise, and with repair it connects
every one with no fallback. These tests fail if the network is replaced by either."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.imitation import nontrivial_queries
from oraclenet.learning import ModelStore, Normalisation, NumpyPolicy, PolicyStep, checkpoint
from oraclenet.planners import OracleNetPlanner, Planner, PlanOptions

MODELS = Path(__file__).parents[1] / "models"
Array = NDArray[np.float64]


class _FakePolicy(NumpyPolicy):
    """A policy whose step is `move(x, rng)`: zeros (stand still) or noise of the real step's size."""

    def __init__(self, real: NumpyPolicy, move: Callable[[Array, np.random.Generator], Array]) -> None:
        self.network, self.norm, self._move = real.network, real.norm, move

    def stepper(self, batch: int, min_step: float = 0.0) -> PolicyStep:
        rng = np.random.default_rng(batch)
        return lambda x, goal, rows=None: self._move(x, rng)


def _zeros(real: NumpyPolicy) -> NumpyPolicy:
    return _FakePolicy(real, lambda x, rng: x.copy())


def _noise(real: NumpyPolicy) -> NumpyPolicy:
    step: Normalisation = real.norm
    return _FakePolicy(real, lambda x, rng: x + rng.normal(size=x.shape) * step.step)


@pytest.fixture(scope="module")
def simple1() -> Environment:
    spec = builtin_spec("simple1")
    return Environment(spec, checkpoint.load(ModelStore(MODELS).active_path("simple1"), spec))


@pytest.fixture(scope="module")
def arm3() -> Environment:
    spec = builtin_spec("arm3")
    return Environment(spec, checkpoint.load(ModelStore(MODELS).active_path("arm3"), spec))


def _success_rates(env: Environment, policy: NumpyPolicy, queries: list[tuple[Array, Array]]) -> tuple[float, float]:
    """(success with repair, success without repair), the fallback off in both."""
    planner = OracleNetPlanner(policy, env.checker, env.spec.planner)
    repaired = no_repair = 0
    for i, (s, g) in enumerate(queries):
        result = planner.plan(s, g, PlanOptions(seed=i, fallback=False))
        assert not result.stats.fallback
        repaired += result.success
        no_repair += planner.plan(s, g, PlanOptions(seed=i, fallback=False, repair=False)).success
    return repaired / len(queries), no_repair / len(queries)


def _network_plans(rates: tuple[float, float]) -> bool:
    with_repair, without_repair = rates
    return with_repair == 1.0 and without_repair >= 0.6


def test_the_shipped_network_plans_nontrivial_queries_alone(simple1: Environment) -> None:
    assert simple1.model is not None
    queries = nontrivial_queries(simple1.checker, 40, np.random.default_rng(5))
    assert _network_plans(_success_rates(simple1, simple1.model.policy(), queries))


@pytest.mark.parametrize("fake", [_zeros, _noise], ids=["zeros", "noise"])
def test_a_policy_of_zeros_or_noise_does_not(simple1: Environment, fake: Callable[[NumpyPolicy], NumpyPolicy]) -> None:
    # The same criterion as above must refuse a policy that has learnt nothing: repair and
    # bidirectional stitching alone do not pass it.
    assert simple1.model is not None
    queries = nontrivial_queries(simple1.checker, 40, np.random.default_rng(5))
    assert not _network_plans(_success_rates(simple1, fake(simple1.model.policy()), queries))


def test_other_routes_shorten_long_paths_with_the_networks_one_way_rollouts(arm3: Environment) -> None:
    # arm3's base joint wraps: two branches meeting halfway now and then swing round the long way.
    # With other routes, a plan whose path is long for its ends also rolls out one way from each end
    # and keeps the shortest; one whose path is not long is planned exactly as without them. arm3
    # takes them unasked (`planner.other_routes`), and a request may still say no.
    env, spec, model = arm3, arm3.spec, arm3.model
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    space, above = env.checker.space, spec.planner.other_routes_above
    assert model is not None and spec.planner.other_routes
    off_by_default = OracleNetPlanner(model.policy(), env.checker,
                                      spec.planner.model_copy(update={"other_routes": False}))
    queries = nontrivial_queries(env.checker, 40, np.random.default_rng(5))
    shortened = 0
    for i, (s, g) in enumerate(queries):
        alone = planner.plan(s, g, PlanOptions(seed=i, other_routes=False))
        routes = planner.plan(s, g, PlanOptions(seed=i))
        assert alone.stats.rollouts == 1 and alone.stats.route == "bidirectional"
        assert routes.success and env.checker.path_is_free(routes.path)
        assert np.allclose(routes.path[0], s) and np.allclose(routes.path[-1], g)
        long = alone.length > above * space.distance(s, g)
        assert routes.stats.rollouts == (3 if long else 1)
        assert routes.length <= alone.length
        if not long:
            assert np.array_equal(routes.path, alone.path)
        if routes.stats.route != "bidirectional":
            assert long and routes.length < alone.length
            assert routes.stats.proposals > alone.stats.proposals  # their steps count in the plan's
            shortened += 1
        # unasked, the plan is what a request asking for them gets where the environment's default is off
        assert np.array_equal(off_by_default.plan(s, g, PlanOptions(seed=i, other_routes=True)).path, routes.path)
    assert shortened >= 3


def test_a_route_past_its_repair_cap_is_given_up_and_only_costs_length(arm3: Environment) -> None:
    # arm3's routes give up past `other_routes_repairs`: capped at none, a plan repairs no more than
    # uncapped, and where a route that repaired was what shortened the path, it is longer.
    env, spec, model = arm3, arm3.spec, arm3.model
    assert model is not None and spec.planner.other_routes_repairs is not None
    planners = {cap: OracleNetPlanner(model.policy(), env.checker, spec.planner.model_copy(
        update={"other_routes_repairs": cap})) for cap in (0, None)}
    fewer = longer = 0
    for i, (s, g) in enumerate(nontrivial_queries(env.checker, 60, np.random.default_rng(8))):
        capped, free = (planners[cap].plan(s, g, PlanOptions(seed=i, fallback=False)) for cap in (0, None))
        assert capped.success and free.success and capped.stats.rollouts == free.stats.rollouts
        assert capped.stats.repairs <= free.stats.repairs and capped.length >= free.length - 1e-9
        fewer += capped.stats.repairs < free.stats.repairs
        longer += capped.length > free.length + 1e-9
    assert fewer >= 3 and longer >= 1


def test_every_planners_path_has_its_corners_cut() -> None:
    # difficult3's paths wrap the ends of its walls: with the corner cuts (the maps' default) OracleNet's
    # and A*'s plans come out shorter than with none, most by more than 0.1%, A*'s never longer
    # (OracleNet's may keep another route, weighed cut).
    from oraclenet.planners import AStarPlanner

    spec = builtin_spec("difficult3")
    env = Environment(spec, checkpoint.load(ModelStore(MODELS).active_path("difficult3"), spec))
    assert env.model is not None and spec.planner.tighten_sweeps > 0 and spec.planner.other_routes
    uncut = spec.planner.model_copy(update={"tighten_sweeps": 0})
    planners: dict[str, tuple[Planner, Planner]] = {
        "oraclenet": (env.planner("oraclenet"), OracleNetPlanner(env.model.policy(), env.checker, uncut)),
        "astar": (env.planner("astar"), AStarPlanner(env.grid, env.checker, settings=uncut)),
    }
    shorter = {name: 0 for name in planners}
    lengths: dict[str, list[tuple[float, float]]] = {name: [] for name in planners}
    for i, (s, g) in enumerate(nontrivial_queries(env.checker, 25, np.random.default_rng(8))):
        for name, (cut, plain) in planners.items():
            a, b = cut.plan(s, g, PlanOptions(seed=i)), plain.plan(s, g, PlanOptions(seed=i))
            assert a.success and env.checker.path_is_free(a.path)
            assert name != "astar" or a.length <= b.length + 1e-9
            shorter[name] += a.length < 0.999 * b.length
            lengths[name].append((a.length, b.length))
    for name in planners:
        cut_total, plain_total = np.sum(lengths[name], axis=0)
        assert shorter[name] >= 10 and cut_total < 0.995 * plain_total
