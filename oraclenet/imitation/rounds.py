"""One round of oracle-labelled data aggregation (DAgger), in two steps that the queue runs as jobs:

1. `collect_shard`: the current model plans its share of the round's fresh queries; the states where it
   collided, stalled or left the oracle's path are labelled by the oracle (`oraclenet.oracle.labelling`)
   and returned as a dataset of new training paths.
2. `finetune`: the base dataset and every round's labelled paths so far, aggregated, fine-tune the model
   from its own weights; the round's figures (before and after, on held-apart queries that need the
   network) go with the new model.

Within a round, the fine-tune's epochs are told apart by how they plan, not by their validation loss:
after each epoch the weights plan a second set of held-apart queries (`select`), and the round returns
the epoch that planned best there, or the weights it started from where none did better. On arm6 and
panda_shelf a fine-tune lowered the validation loss (0.0430 -> 0.0418) while the repaired share of its
plans rose (10.5% -> 15.4%): the loss of the next waypoint is not the rollout's.

A round's model replaces the one it came from only where it does no worse on those queries (`improves`):
as in DAgger itself, which returns the best of its policies on validation, not the last. A round that
made the model worse is stored with its figures, but the model it came from stays active.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.evaluation.metrics import nontrivial
from oraclenet.imitation.collect import Visit, collect_visits, nontrivial_queries
from oraclenet.learning.checkpoint import Checkpoint
from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.training import TrainingOutcome, train
from oraclenet.oracle.dataset import FORMAT, Dataset, shard_sizes, validation_mask
from oraclenet.oracle.grid import GridGraph
from oraclenet.oracle.labelling import label_paths
from oraclenet.planners import OracleNetPlanner, PlanOptions, PlanResult
from oraclenet.progress import Progress, ProgressFn, ignore
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec

__all__ = [
    "aggregate", "aggregated", "collect_shard", "evaluate", "finetune", "improves", "select", "selection_queries",
]

Array = NDArray[np.float64]
# The held-apart evaluation queries of every round come from this stream, the queries that pick a
# fine-tune's epoch from the next (collection uses others): a round is judged on queries it was not chosen on.
_EVAL_STREAM = 1_000_003
_SELECT_STREAM = 1_000_033


def collect_shard(
    spec: EnvironmentSpec,
    model: Checkpoint,
    round_: int,
    shard: int,
    *,
    checker: CollisionChecker | None = None,
    graph: GridGraph | None = None,
    progress: ProgressFn = ignore,
) -> Dataset:
    """Shard `shard` of round `round_` (1-based): the labelled paths of the model's mistakes on its share
    of `spec.aggregation.queries` fresh queries, at most its share of `max_states`. Same inputs, same paths."""
    settings = spec.aggregation
    if not 0 <= shard < settings.shards:
        raise ValueError(f"shard {shard} does not exist: the spec aggregates in {settings.shards} shard(s)")
    checker = checker or collision_checker(spec)
    rng = np.random.default_rng([settings.seed, round_, shard])
    started = time.perf_counter()
    progress(Progress("collect", 0.0, f"round {round_}: rolling the model out"))
    queries = nontrivial_queries(checker, shard_sizes(settings.queries, settings.shards)[shard], rng)
    policy = model.policy()
    visits = collect_visits(
        policy, checker, spec.planner, queries, stall_fraction=settings.stall_fraction, rng=rng
    )
    collect_s = time.perf_counter() - started
    budget = shard_sizes(settings.max_states, settings.shards)[shard]
    mistakes = [v for v in visits.visits if v.mistake]
    others = [v for v in visits.visits if not v.mistake]
    chosen = _sample(mistakes, budget, rng)
    # Whether a proposal left the oracle's path shows only once the oracle has labelled its state:
    # the rest of the budget labels a sample of the proposals that looked fine.
    candidates = _sample(others, budget - len(chosen), rng)
    progress(Progress("label", 0.0, f"round {round_}: labelling {len(chosen) + len(candidates)} states"))
    started = time.perf_counter()
    labels = label_paths(
        spec, checker, [(v.state, v.target) for v in chosen + candidates], graph=graph, rng=rng
    )
    label_s = time.perf_counter() - started
    paths: list[Array] = []
    deviated = unlabelled = 0
    step = policy.norm.step
    for k, (visit, path) in enumerate(zip(chosen + candidates, labels)):
        if path is None or len(path) < 2:
            unlabelled += 1
            continue
        if k >= len(chosen):  # a candidate: kept only where the network left the oracle's next waypoint
            off = float(np.linalg.norm(policy.norm.difference(path[1], visit.proposal)))
            if off <= settings.deviation_steps * step:
                continue
            deviated += 1
        paths.append(path)
    validation = validation_mask(len(paths), spec.oracle.validation_fraction, rng)
    meta: dict[str, Any] = {
        "format": FORMAT,
        "environment": spec.name,
        "dataset_hash": spec.dataset_hash(),
        "kind": "aggregation",
        "round": round_,
        "shard": shard,
        "shards": settings.shards,
        "model_spec_hash": model.spec_hash,
        "collection": visits.to_dict(),
        "deviated": deviated,
        "unlabelled": unlabelled,
        "paths": len(paths),
        "timings": {"collect_s": collect_s, "label_s": label_s},
    }
    progress(Progress("label", 1.0, f"round {round_}: {len(paths)} labelled paths"))
    return Dataset(paths=paths, raw_paths=[p.copy() for p in paths], validation=validation, meta=meta)


def _sample(visits: list[Visit], n: int, rng: np.random.Generator) -> list[Visit]:
    if n <= 0:
        return []
    if len(visits) <= n:
        return list(visits)
    return [visits[i] for i in sorted(rng.choice(len(visits), size=n, replace=False))]


def evaluate(policy: NumpyPolicy, checker: CollisionChecker, spec: EnvironmentSpec) -> dict[str, Any]:
    """The policy on `spec.aggregation.eval_queries` held-apart queries that need the network, fallback
    off: success with and without repair, the repaired share of branch steps, plan times."""
    queries = _held_apart(checker, spec, _EVAL_STREAM)
    return nontrivial(_plans(policy, checker, spec, queries), _plans(policy, checker, spec, queries, repair=False))


def select(
    policy: NumpyPolicy, checker: CollisionChecker, spec: EnvironmentSpec, queries: Sequence[tuple[Array, Array]]
) -> tuple[float, float]:
    """How `policy` plans `queries` (`_held_apart`'s, not `evaluate`'s), fallback off: its neural success
    and its repaired share of branch steps."""
    plans = _plans(policy, checker, spec, queries)
    figures = nontrivial(plans, plans)
    if not figures["queries"]:
        return (1.0, 0.0)
    return (float(figures["neural_success_rate"]), float(figures["repaired_step_share"]))


def selection_queries(checker: CollisionChecker, spec: EnvironmentSpec) -> list[tuple[Array, Array]]:
    """The queries on which a round's fine-tune picks its epoch (`select`), apart from `evaluate`'s."""
    return _held_apart(checker, spec, _SELECT_STREAM)


def _held_apart(checker: CollisionChecker, spec: EnvironmentSpec, stream: int) -> list[tuple[Array, Array]]:
    """`spec.aggregation.eval_queries` queries that need the network, the same every time from `stream`."""
    return nontrivial_queries(checker, spec.aggregation.eval_queries, np.random.default_rng(stream))


def _plans(
    policy: NumpyPolicy, checker: CollisionChecker, spec: EnvironmentSpec, queries: Sequence[tuple[Array, Array]],
    repair: bool = True,
) -> list[PlanResult | None]:
    """`policy`'s plan of each query, fallback off, query i seeded with i."""
    planner = OracleNetPlanner(policy, checker, spec.planner)
    options = PlanOptions(fallback=False, repair=repair, other_routes=False)  # what the network does, alone
    return [planner.plan(s, g, replace(options, seed=i)) for i, (s, g) in enumerate(queries)]


def aggregated(base: Dataset, labelled: Sequence[Dataset]) -> Dataset:
    """`base`'s paths, then every round's labelled ones: what a round fine-tunes on (the base paths
    first, as `distil_base` flags them)."""
    return Dataset(
        paths=base.paths + [p for d in labelled for p in d.paths],
        raw_paths=base.raw_paths + [p for d in labelled for p in d.raw_paths],
        validation=np.concatenate([base.validation, *[d.validation for d in labelled]]),
        meta=base.meta,
    )


def _best_epoch(tried: Sequence[tuple[int, tuple[float, float]]], floor: float | None = None) -> int:
    """Of the epochs that succeed as often as the model they began from (`tried[0]`), or as `floor`
    allows (`_success_floor`), the one that repairs least, the earliest of equals: `improves`'s test, so
    that a single query more or less solved, of a hundred, does not outweigh a repaired share."""
    least = _success_floor(tried[0][1][0], floor)
    return min((repaired, epoch) for epoch, (ok, repaired) in tried if ok >= least)[1]


def _success_floor(before: float, floor: float | None) -> float:
    """The neural success a round's model must keep: its predecessor's, or where the spec sets
    `aggregation.neural_success_floor`, down to that floor but not below it (nor below a predecessor
    already under it)."""
    return before if floor is None else min(before, floor)


def improves(before: dict[str, Any], after: dict[str, Any], floor: float | None = None) -> tuple[bool, str]:
    """Whether a round's figures (`evaluate`'s, on the same held-apart queries) keep its model: neural
    success no lower (or no lower than `floor` allows: `_success_floor`) and the repaired share of branch
    steps no higher. The reason, in words, either way."""
    b_ok, a_ok = float(before["neural_success_rate"]), float(after["neural_success_rate"])
    b_rep, a_rep = float(before["repaired_step_share"]), float(after["repaired_step_share"])
    least = _success_floor(b_ok, floor)
    worse = []
    if a_ok < least:
        worse.append(f"neural success {b_ok:.1%} -> {a_ok:.1%}" + (f" (floor {least:.1%})" if least < b_ok else ""))
    if a_rep > b_rep:
        worse.append(f"repaired share {b_rep:.1%} -> {a_rep:.1%}")
    if worse:
        return False, "worse on the held-apart queries: " + ", ".join(worse)
    return True, f"no worse: neural success {b_ok:.1%} -> {a_ok:.1%}, repaired share {b_rep:.1%} -> {a_rep:.1%}"


def finetune(
    spec: EnvironmentSpec,
    model: Checkpoint,
    base: Dataset,
    labelled: Sequence[Dataset],
    round_: int,
    *,
    checker: CollisionChecker | None = None,
    progress: ProgressFn = ignore,
    before: dict[str, Any] | None = None,
) -> tuple[TrainingOutcome, dict[str, Any]]:
    """Fine-tune `model` on `base` plus every round's `labelled` paths; returns the new weights and the
    round's record (what was collected, the figures before and after, and whether the new model is
    `kept`: `improves`). `before`: the model's figures if known already (the previous round's "after"),
    else they are measured."""
    checker = checker or collision_checker(spec)
    settings = spec.aggregation
    data = aggregated(base, labelled)
    before = before or evaluate(model.policy(), checker, spec)
    # epoch 0 is the model as it came: a fine-tune whose every epoch plans worse returns it unchanged
    judged_on = selection_queries(checker, spec)
    tried = [(0, select(model.policy(), checker, spec, judged_on), model.weights)]

    def try_epoch(_train_s: float, epoch: int, weights: dict[str, torch.Tensor]) -> None:
        policy = NumpyPolicy(model.network, model.norm, weights)
        tried.append((epoch, select(policy, checker, spec, judged_on), weights))

    outcome = train(
        spec, data, progress, start_from=(model.weights, model.norm), max_minutes=settings.finetune_minutes,
        learning_rate=settings.learning_rate, snapshot=try_epoch, snapshot_weights="last",
        distil=np.arange(len(data.paths)) < len(base.paths) if settings.distil_base else None,
    )
    chosen = _best_epoch([(epoch, figures) for epoch, figures, _ in tried], settings.neural_success_floor)
    weights = tried[chosen][2]  # tried[k] is epoch k's
    outcome = replace(outcome, weights=weights)
    after = before if chosen == 0 else evaluate(NumpyPolicy(outcome.network, outcome.norm, weights), checker, spec)
    this_round = [d.meta for d in labelled if d.meta.get("round") == round_]
    kept, why = (improves(before, after, settings.neural_success_floor) if chosen
                 else (False, "no epoch planned better than the model it began from"))
    record = {
        "round": round_,
        "labelled_paths_this_round": sum(int(m["paths"]) for m in this_round),
        "labelled_paths_total": len(data.paths) - len(base.paths),
        "base_paths": len(base.paths),
        "collection": [m["collection"] | {"deviated": m["deviated"], "timings": m["timings"]} for m in this_round],
        "finetune": {k: v for k, v in outcome.metrics.items() if k != "history"}
        | {"learning_rate": settings.learning_rate, "budget_minutes": settings.finetune_minutes,
           "distil_base": settings.distil_base,
           "chosen_epoch": chosen,
           "epochs": [{"epoch": e, "neural_success_rate": k[0], "repaired_step_share": k[1]} for e, k, _ in tried]},
        "before": before,
        "after": after,
        "kept": kept,
        "kept_why": why,
    }
    return outcome, record


def aggregate(
    spec: EnvironmentSpec,
    model: Checkpoint,
    base: Dataset,
    *,
    graph: GridGraph | None = None,
    first_round: int = 1,
    earlier: Sequence[Dataset] = (),
    collected: Callable[[Dataset], None] | None = None,
    progress: ProgressFn = ignore,
) -> Iterator[tuple[TrainingOutcome, dict[str, Any]]]:
    """Every round of `spec.aggregation` in this process, one after the other (the CLI's way; the queue
    runs each round's shards as separate jobs). Yields each round's weights and record as it ends; the
    next round starts from the last model kept. Rounds are numbered from `first_round`: a model that
    already went through rounds goes on after them, on queries of its own (a round's number seeds them).
    `earlier`: the labelled paths of rounds before (aggregated with this run's, as DAgger aggregates
    every round's); `collected` is handed each shard as it is labelled (to keep it for the next run)."""
    checker = collision_checker(spec)
    labelled: list[Dataset] = list(earlier)
    current = model
    before: dict[str, Any] | None = None
    for round_ in range(first_round, first_round + spec.aggregation.rounds):
        for shard in range(spec.aggregation.shards):
            part = collect_shard(spec, current, round_, shard, checker=checker, graph=graph, progress=progress)
            labelled.append(part)
            if collected is not None:
                collected(part)
        outcome, record = finetune(
            spec, current, base, labelled, round_, checker=checker, progress=progress, before=before
        )
        yield outcome, record
        if not record["kept"]:
            continue
        before = record["after"]
        current = Checkpoint(
            outcome.network, outcome.dof, outcome.norm, outcome.weights, current.spec_hash, current.spec,
            outcome.metrics, current.meta,
        )
