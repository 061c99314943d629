"""Offline training: it learns, reports progress, stops early, and is reproducible from its seed."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import torch

from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.training import TrainingOutcome, step_scale, train
from oraclenet.oracle.dataset import Dataset, generate_dataset
from oraclenet.progress import Progress
from oraclenet.spec import EnvironmentSpec, parse_spec
from tests.support import tiny_raw


def small_spec(**training: Any) -> EnvironmentSpec:
    settings = {"epochs": 1, "batch_size": 16, "threads": 1, **training}
    return parse_spec(tiny_raw(training=settings))


@pytest.fixture(scope="module")
def small_dataset() -> Dataset:
    return generate_dataset(small_spec(), paths=60)


def test_training_reduces_the_loss(tiny_outcome: TrainingOutcome, tiny_spec: EnvironmentSpec) -> None:
    m = tiny_outcome.metrics
    history = m["history"]
    assert [h["epoch"] for h in history] == [1, 2, 3]
    assert history[-1]["loss"] < history[0]["loss"]
    assert history[-1]["val_loss"] < history[0]["val_loss"]
    assert all(math.isfinite(h["val_loss"]) and h["val_loss"] > 0 for h in history)
    assert m["best_val_loss"] == min(h["val_loss"] for h in history)
    assert m["epochs_run"] == 3 and m["stopped"] == "epochs"
    assert m["train_sequences"] == 2 * 240 and m["val_sequences"] == 2 * 60  # each path both ways
    assert m["parameters"] == sum(v.numel() for v in tiny_outcome.weights.values())
    assert tiny_outcome.norm.step == tiny_spec.oracle.resample_step
    assert tiny_outcome.norm.lo == (0.0, 0.0) and tiny_outcome.norm.hi == (20.0, 20.0)


def test_trained_policy_steps_towards_the_goal(tiny_outcome: TrainingOutcome) -> None:
    policy = NumpyPolicy(tiny_outcome.network, tiny_outcome.norm, tiny_outcome.weights)
    x = np.array([[2.0, 18.0], [18.0, 2.0], [2.0, 8.0]])
    goal = np.array([[8.0, 18.0], [18.0, 10.0], [2.0, 2.0]])  # straight, free shots
    nxt = policy.stepper(3)(x, goal)
    before = np.linalg.norm(goal - x, axis=1)
    after = np.linalg.norm(goal - nxt, axis=1)
    assert np.all(after < before)


def test_progress_reports_epochs_losses_and_eta(small_dataset: Dataset) -> None:
    seen: list[Progress] = []
    spec = small_spec(epochs=2)
    outcome = train(spec, small_dataset, progress=seen.append)
    assert seen and all(p.stage == "train" for p in seen)
    assert all(p.epochs == 2 and p.epoch in (1, 2) for p in seen)
    assert all(p.eta_s is not None and p.eta_s >= 0 for p in seen)
    assert all(p.loss is not None and math.isfinite(p.loss) for p in seen)
    ends = [p for p in seen if p.val_loss is not None]
    assert [p.epoch for p in ends] == [1, 2]
    assert ends[-1].fraction == 1.0 and ends[-1].eta_s == 0.0
    assert [p.val_loss for p in ends] == [h["val_loss"] for h in outcome.metrics["history"]]
    fractions = [p.fraction for p in seen]
    assert fractions == sorted(fractions)


def test_early_stopping_when_validation_stops_improving(small_dataset: Dataset) -> None:
    # A learning rate so small the validation loss cannot improve by the 1e-6 it takes.
    spec = small_spec(epochs=20, patience=2, learning_rate=1e-12)
    m = train(spec, small_dataset).metrics
    assert m["stopped"] == "early_stopping"
    assert m["epochs_run"] == 3 and m["best_epoch"] == 1


def test_same_seed_same_weights_other_seed_other_weights(small_dataset: Dataset) -> None:
    a = train(small_spec(seed=3), small_dataset)
    b = train(small_spec(seed=3), small_dataset)
    c = train(small_spec(seed=4), small_dataset)
    assert a.weights.keys() == b.weights.keys()
    assert all(torch.equal(a.weights[k], b.weights[k]) for k in a.weights)
    assert a.metrics["history"] == b.metrics["history"]
    assert not all(torch.equal(a.weights[k], c.weights[k]) for k in a.weights)


def test_mlp_network_trains(small_dataset: Dataset) -> None:
    spec = parse_spec(tiny_raw(network={"kind": "mlp", "layers": 2, "units": 8}, training={"epochs": 1, "threads": 1}))
    out = train(spec, small_dataset)
    assert out.network.kind == "mlp"
    assert math.isfinite(out.metrics["best_val_loss"])
    assert "body.2.weight" in out.weights and not any("lstm" in k or "weight_hh" in k for k in out.weights)


def test_training_needs_validation_paths(small_dataset: Dataset) -> None:
    no_val = Dataset(small_dataset.paths, small_dataset.raw_paths, np.zeros(len(small_dataset.paths), bool))
    with pytest.raises(ValueError, match="validation"):
        train(small_spec(), no_val)


def test_step_scale_without_resampling_is_the_median_step() -> None:
    spec = parse_spec(tiny_raw(oracle={"resample_step": None}))
    paths = [np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]]), np.array([[0.0, 0.0], [0.0, 1.0]]), np.zeros((1, 2))]
    assert step_scale(spec, paths) == 1.0
    assert step_scale(parse_spec(tiny_raw(oracle={"resample_step": 2.5})), paths) == 2.5  # the spec's step


def test_a_fine_tune_keeps_the_steps_of_the_paths_it_distils(small_dataset: Dataset) -> None:
    # Aggregation rounds fine-tune a model picked for how it plans; `distil` teaches the flagged paths
    # as that model already steps along them, so that only the others (the new labels) move it.
    spec = small_spec(epochs=2)
    start = train(spec, small_dataset)
    ours = NumpyPolicy(start.network, start.norm, start.weights)
    states = np.concatenate(small_dataset.paths[:10])
    goals = np.repeat(small_dataset.paths[0][-1:], len(states), axis=0)

    def moved(weights: dict[str, torch.Tensor]) -> float:
        after = NumpyPolicy(start.network, start.norm, weights)
        n = len(states)
        return float(np.abs(after.stepper(n)(states, goals) - ours.stepper(n)(states, goals)).max())

    begin = (start.weights, start.norm)
    every = np.ones(len(small_dataset.paths), dtype=bool)
    taught = train(spec, small_dataset, start_from=begin, learning_rate=1e-2)
    kept = train(spec, small_dataset, start_from=begin, learning_rate=1e-2, distil=every)
    assert moved(taught.weights) > 10 * moved(kept.weights)
