"""Oracle-labelled data aggregation on the tiny environment: labels are the oracle's paths from the very
states the learner reached, mistakes are found where they happen, and a round fine-tunes the model with
its figures recorded."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import torch
from numpy.typing import NDArray

import oraclenet.imitation.rounds as rounds
from oraclenet.collision.checker import CollisionChecker
from oraclenet.imitation import (
    aggregate,
    collect_shard,
    collect_visits,
    finetune,
    improves,
    learner_rollout,
    nontrivial_queries,
)
from oraclenet.learning import Checkpoint, NumpyPolicy, PolicyStep
from oraclenet.oracle import Dataset, make_grid
from oraclenet.oracle.labelling import label_paths
from oraclenet.planners import AStarPlanner, OracleNetPlanner, PlanOptions
from oraclenet.planners.rollout import rollout, rollout_many
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec, PlannerSettings, parse_spec
from tests.support import HARD_GOAL, HARD_OPTIMUM, HARD_START, random_free_points, tiny_raw

Array = NDArray[np.float64]


class _Still(NumpyPolicy):
    """A policy that never moves: every proposal stalls."""

    def __init__(self, real: NumpyPolicy) -> None:
        self.network, self.norm = real.network, real.norm

    def stepper(self, batch: int, min_step: float = 0.0) -> PolicyStep:
        return lambda x, goal, rows=None: x.copy()


def _aggregating(**settings: object) -> EnvironmentSpec:
    values: dict[str, object] = {
        "rounds": 1,
        "queries": 30,
        "max_states": 60,
        "finetune_minutes": 0.05,
        "eval_queries": 10,
    }
    values.update(settings)
    return parse_spec(tiny_raw(aggregation=values))


def test_grid_labels_are_the_oracles_paths_from_the_state(
    tiny_spec: EnvironmentSpec, tiny_checker: CollisionChecker
) -> None:
    graph = make_grid(tiny_spec, tiny_checker)
    pairs = [(HARD_START, HARD_GOAL), (HARD_GOAL, HARD_START), (np.array([2.0, 2.0]), np.array([3.0, 3.0]))]
    labels = label_paths(tiny_spec, tiny_checker, pairs, graph=graph)
    for (s, t), path in zip(pairs, labels):
        assert path is not None
        assert np.allclose(path[0], s) and np.allclose(path[-1], t)
        assert tiny_checker.path_is_free(path)
    # Over the wall and back down: what A* on the same grid finds, rewired as dataset paths are (with no
    # shortcuts or corner cuts inside segments, which the dataset's paths do not get either); near the
    # continuous optimum.
    unpolished = PlannerSettings(shortcut_attempts=0, tighten_sweeps=0)
    astar = AStarPlanner(graph, tiny_checker, settings=unpolished).plan(HARD_START, HARD_GOAL)
    for path in labels[:2]:
        assert path is not None
        length = tiny_checker.space.path_length(path)
        assert HARD_OPTIMUM - 1e-6 <= length <= HARD_OPTIMUM * 1.10
        assert length == pytest.approx(astar.length, rel=0.03)
    # Resampled at the dataset's step, as the network's training paths are.
    first, step = labels[0], tiny_spec.oracle.resample_step
    assert first is not None and step is not None
    assert np.linalg.norm(np.diff(first, axis=0), axis=1).max() <= step + 1e-9


def test_labelling_many_states_at_once_labels_each_as_alone(
    tiny_spec: EnvironmentSpec, tiny_checker: CollisionChecker
) -> None:
    # One compiled call runs every state's search, reusing the arrays the searches before it touched.
    graph = make_grid(tiny_spec, tiny_checker)
    pairs = [(HARD_START, HARD_GOAL), (np.array([2.0, 18.0]), np.array([18.0, 2.0])), (HARD_GOAL, HARD_START)]
    together = label_paths(tiny_spec, tiny_checker, pairs, graph=graph)
    for pair, label in zip(pairs, together):
        (alone,) = label_paths(tiny_spec, tiny_checker, [pair], graph=graph)
        assert label is not None and alone is not None
        assert np.array_equal(label, alone)


def test_ompl_labels_join_state_and_target() -> None:
    spec = parse_spec(tiny_raw(oracle={"kind": "ompl", "paths": 20, "ompl_time_s": 0.2, "resample_step": 1.0}))
    checker = collision_checker(spec)
    (path,) = label_paths(spec, checker, [(HARD_START, HARD_GOAL)], rng=np.random.default_rng(0))
    assert path is not None and np.allclose(path[0], HARD_START) and np.allclose(path[-1], HARD_GOAL)
    assert checker.path_is_free(path)


def test_the_learner_is_rolled_out_as_the_planner_rolls_it_out(
    tiny_model: Checkpoint, tiny_checker: CollisionChecker, tiny_spec: EnvironmentSpec,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The mistakes collected must be the ones a plan makes: a repair step, a step bound, a check order
    # or a stride of their own would label states that no plan reaches. The settings are off their
    # defaults so that a collection that left one out would roll out otherwise.
    settings = tiny_spec.planner.model_copy(update={"repair_epsilon": 0.37, "repair_tries": 7,
                                                    "min_step_fraction": 1.0})
    seen: dict[str, dict[str, object]] = {}

    def spy(name: str, real: Callable[..., object]) -> Callable[..., object]:
        def call(*args: object, **kwargs: object) -> object:
            seen.setdefault(name, kwargs)
            return real(*args, **kwargs)
        return call

    monkeypatch.setattr("oraclenet.planners.neural.rollout_many", spy("plan", rollout_many))
    monkeypatch.setattr("oraclenet.imitation.collect.rollout", spy("collect", rollout))
    policy = tiny_model.policy()
    OracleNetPlanner(policy, tiny_checker, settings).plan(HARD_START, HARD_GOAL, PlanOptions(seed=0, fallback=False))
    collect_visits(policy, tiny_checker, settings, [(HARD_START, HARD_GOAL)], stall_fraction=0.1,
                   rng=np.random.default_rng(0))
    plan, collect = seen["plan"], seen["collect"]
    assert plan["settings"] == collect["settings"] == learner_rollout(settings, tiny_checker, policy.norm.step)
    plan_step, collect_step, raw = plan["step"], collect["step"], policy.stepper(2)
    assert callable(plan_step) and callable(collect_step)
    heads = random_free_points(tiny_checker, 40, np.random.default_rng(1))
    lengthened = 0
    for x, goal in zip(heads[0::2], heads[1::2]):
        pair, aims = np.stack([x, goal]), np.stack([goal, x])
        np.testing.assert_allclose(collect_step(pair, aims), plan_step(pair, aims))
        lengthened += not np.allclose(collect_step(pair, aims), raw(pair, aims))
    assert lengthened  # the stride setting was in play


def test_collection_marks_the_learners_mistakes(
    tiny_model: Checkpoint, tiny_checker: CollisionChecker, tiny_spec: EnvironmentSpec
) -> None:
    queries = nontrivial_queries(tiny_checker, 5, np.random.default_rng(0))
    assert all(not tiny_checker.motion_is_free(s, g) for s, g in queries)
    still = collect_visits(
        _Still(tiny_model.policy()),
        tiny_checker,
        tiny_spec.planner,
        queries,
        stall_fraction=0.1,
        rng=np.random.default_rng(0),
    )
    assert still.queries == 5 and still.connected == 0
    assert still.visits and all(v.mistake == "stalled" for v in still.visits)
    real = collect_visits(
        tiny_model.policy(), tiny_checker, tiny_spec.planner, queries, stall_fraction=0.1, rng=np.random.default_rng(0)
    )
    assert all(tiny_checker.is_valid(v.state) for v in real.visits)  # every state is one the learner reached
    collided = [v for v in real.visits if v.mistake == "collided"]
    assert all(
        not (tiny_checker.is_valid(v.proposal) and tiny_checker.motion_is_free(v.state, v.proposal)) for v in collided
    )


def test_a_shard_is_labelled_paths_and_the_same_every_time(tiny_model: Checkpoint) -> None:
    spec = _aggregating()
    checker = collision_checker(spec)
    graph = make_grid(spec, checker)
    a = collect_shard(spec, tiny_model, 1, 0, checker=checker, graph=graph)
    b = collect_shard(spec, tiny_model, 1, 0, checker=checker, graph=graph)
    assert a.meta["round"] == 1 and a.meta["paths"] == len(a.paths) <= 60
    assert a.meta["collection"]["queries"] == 30
    assert len(a.paths) == len(b.paths) and all(np.array_equal(p, q) for p, q in zip(a.paths, b.paths))
    assert all(checker.path_is_free(p) for p in a.paths)
    with pytest.raises(ValueError, match="shard 1 does not exist"):
        collect_shard(spec, tiny_model, 1, 1, checker=checker, graph=graph)


def _judged(monkeypatch: pytest.MonkeyPatch, keys: list[tuple[float, float]]) -> None:
    """`select` answers `keys[k]` to its k-th call (the model as it came, then each epoch; the last key
    for any later epoch), so a test knows which epoch plans best."""
    calls = iter(range(10**6))
    monkeypatch.setattr(rounds, "select", lambda *_: keys[min(next(calls), len(keys) - 1)])


def test_a_round_fine_tunes_from_the_models_weights_and_records_its_figures(
    tiny_model: Checkpoint, tiny_dataset: Dataset, monkeypatch: pytest.MonkeyPatch
) -> None:
    _judged(monkeypatch, [(1.0, 0.5), (1.0, 0.0)])  # every epoch plans better than the model as it came
    spec = _aggregating()
    checker = collision_checker(spec)
    shard = collect_shard(spec, tiny_model, 1, 0, checker=checker, graph=make_grid(spec, checker))
    outcome, record = finetune(spec, tiny_model, tiny_dataset, [shard], 1, checker=checker)
    assert record["round"] == 1 and record["labelled_paths_this_round"] == len(shard.paths)
    assert record["base_paths"] == len(tiny_dataset.paths)
    for when in ("before", "after"):
        figures = record[when]
        assert figures["queries"] == 10
        assert {"no_repair_success_rate", "repaired_step_share", "neural_success_rate", "time_s"} <= set(figures)
    assert outcome.norm == tiny_model.norm  # the inputs keep their meaning
    assert outcome.metrics["train_sequences"] > 2 * len(tiny_dataset.train_paths)  # the labelled paths were added
    # The fine-tuned weights plan: the figures "after" come from them.
    policy = NumpyPolicy(outcome.network, outcome.norm, outcome.weights)
    assert policy.stepper(2)(np.stack([HARD_START, HARD_GOAL]), np.stack([HARD_GOAL, HARD_START])).shape == (2, 2)
    assert PlanOptions().fallback  # the evaluation turned it off itself
    assert (record["kept"], record["kept_why"]) == improves(record["before"], record["after"])


def test_rounds_on_a_model_that_had_rounds_go_on_after_them_on_new_queries(
    tiny_model: Checkpoint, tiny_dataset: Dataset
) -> None:
    # `oraclenet aggregate` on a shipped model that went through rounds 1 and 2: numbered 1 again, its
    # round would roll out on round 1's very queries (a round's number seeds them), not on fresh ones.
    spec = _aggregating()
    checker = collision_checker(spec)
    graph = make_grid(spec, checker)
    ((_, record),) = list(aggregate(spec, tiny_model, tiny_dataset, graph=graph, first_round=3))
    assert record["round"] == 3
    first, third = (collect_shard(spec, tiny_model, n, 0, checker=checker, graph=graph) for n in (1, 3))
    assert not (len(first.paths) == len(third.paths) and all(np.array_equal(p, q) for p, q in zip(first.paths,
                                                                                                third.paths)))


def test_a_fine_tune_returns_the_epoch_that_plans_best_not_the_lowest_loss(
    tiny_model: Checkpoint, tiny_dataset: Dataset, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The next waypoint's loss can fall while the rollouts get worse: the round returns the epoch whose
    # plans on held-apart queries were best.
    spec = _aggregating(finetune_minutes=0.2)
    checker = collision_checker(spec)
    shard = collect_shard(spec, tiny_model, 1, 0, checker=checker, graph=make_grid(spec, checker))
    # epoch 2 repairs least, but solves fewer queries than the model did: epoch 1 is the round's
    _judged(monkeypatch, [(0.9, 0.5), (0.9, 0.1), (0.8, 0.05), (1.0, 0.3)])
    outcome, record = finetune(spec, tiny_model, tiny_dataset, [shard], 1, checker=checker)
    tuned = record["finetune"]
    assert outcome.metrics["epochs_run"] >= 3 and tuned["chosen_epoch"] == 1
    assert [e["repaired_step_share"] for e in tuned["epochs"][:4]] == [0.5, 0.1, 0.05, 0.3]
    assert any(not torch.equal(outcome.weights[k], tiny_model.weights[k]) for k in tiny_model.weights)


def test_a_success_floor_lets_an_epoch_that_repairs_less_solve_a_little_less(
    tiny_model: Checkpoint, tiny_dataset: Dataset, monkeypatch: pytest.MonkeyPatch
) -> None:
    # With aggregation.neural_success_floor, the epoch picked may solve fewer held-apart queries than
    # the model did, down to the floor: epoch 2 repairs less than epoch 1 and stays above 0.85; epoch 3
    # repairs least but falls below it.
    spec = _aggregating(finetune_minutes=0.2, neural_success_floor=0.85)
    checker = collision_checker(spec)
    shard = collect_shard(spec, tiny_model, 1, 0, checker=checker, graph=make_grid(spec, checker))
    _judged(monkeypatch, [(0.9, 0.5), (0.9, 0.1), (0.86, 0.05), (0.8, 0.01)])
    _, record = finetune(spec, tiny_model, tiny_dataset, [shard], 1, checker=checker)
    assert record["finetune"]["epochs_run"] >= 3 and record["finetune"]["chosen_epoch"] == 2


def test_a_fine_tune_whose_every_epoch_plans_worse_gives_the_model_back(
    tiny_model: Checkpoint, tiny_dataset: Dataset, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = _aggregating()
    checker = collision_checker(spec)
    shard = collect_shard(spec, tiny_model, 1, 0, checker=checker, graph=make_grid(spec, checker))
    _judged(monkeypatch, [(0.9, 0.01), (1.0, 0.2), (0.8, 0.0)])
    outcome, record = finetune(spec, tiny_model, tiny_dataset, [shard], 1, checker=checker)
    assert record["finetune"]["chosen_epoch"] == 0 and not record["kept"]
    assert record["after"] == record["before"]
    assert all(torch.equal(outcome.weights[k], tiny_model.weights[k]) for k in tiny_model.weights)


def test_a_round_that_does_worse_is_not_kept() -> None:
    # DAgger keeps the best policy on validation, not the last: a round that repairs more, or succeeds
    # less, must not replace the model it came from.
    before = {"neural_success_rate": 0.99, "repaired_step_share": 0.156}
    assert improves(before, {"neural_success_rate": 0.99, "repaired_step_share": 0.12})[0]
    assert improves(before, dict(before))[0]
    kept, why = improves(before, {"neural_success_rate": 0.99, "repaired_step_share": 0.193})
    assert not kept and "repaired share 15.6% -> 19.3%" in why
    kept, why = improves(before, {"neural_success_rate": 0.97, "repaired_step_share": 0.10})
    assert not kept and "neural success 99.0% -> 97.0%" in why


def test_a_success_floor_keeps_a_round_that_repairs_less_and_solves_one_query_less() -> None:
    # arm6's round 14 (benchmarks/aggregation/2026-12-23): repaired share 4.2% -> 3.7%, and one of 300
    # held-apart queries no longer connected without the fallback. The target is 99.5%.
    before = {"neural_success_rate": 1.0, "repaired_step_share": 0.042}
    round_14 = {"neural_success_rate": 299 / 300, "repaired_step_share": 0.037}
    assert not improves(before, round_14)[0]
    assert improves(before, round_14, 0.995)[0]
    kept, why = improves(before, {"neural_success_rate": 0.99, "repaired_step_share": 0.03}, 0.995)
    assert not kept and "neural success 100.0% -> 99.0% (floor 99.5%)" in why
    # the floor trades success for repairs only: a round that repairs more is not kept for it
    assert not improves(before, {"neural_success_rate": 1.0, "repaired_step_share": 0.05}, 0.995)[0]
    # and a model already below the floor must not lose more
    below = {"neural_success_rate": 0.99, "repaired_step_share": 0.042}
    assert not improves(below, {"neural_success_rate": 0.985, "repaired_step_share": 0.01}, 0.995)[0]
