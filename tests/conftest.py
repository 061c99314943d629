"""Shared fixtures: one tiny 20 x 20 environment, its oracle dataset and a tiny trained model.

Everything here is sized to keep the suite fast on a loaded 2-core machine.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest
import torch

from oraclenet.checkpoint import Checkpoint
from oraclenet.collision import CollisionChecker
from oraclenet.dataset import Dataset, generate_dataset
from oraclenet.environment import Environment
from oraclenet.spec import EnvironmentSpec, parse_spec
from oraclenet.training import TrainingOutcome, train

# A wall x in [9, 11], y in [0, 14] (touching the lower bound, so left and right only meet above it),
# a disc, and a non-convex L-shaped polygon.
TINY_RAW: dict[str, Any] = {
    "name": "tiny",
    "description": "a tiny test environment",
    "bounds": [[0, 20], [0, 20]],
    "obstacles": [
        {"type": "box", "size": [2, 14, 2], "pose": {"xyz": [10, 7, 0]}},
        {"type": "cylinder", "radius": 2, "pose": {"xyz": [4, 15, 0]}},
        {"type": "polygon", "vertices": [[13, 13], [18, 13], [18, 18], [16, 18], [16, 15], [13, 15]]},
    ],
    "oracle": {"nodes_per_axis": 20, "paths": 300, "resample_step": 1.0},
    "network": {"layers": 1, "units": 16},
    "training": {"epochs": 3, "batch_size": 32, "threads": 1},
    "planner": {"max_steps": 60, "fallback_time_s": 0.5, "rrtstar_time_s": 0.2},
}

# A query whose straight line crosses the wall: the path must climb above y = 14.
HARD_START = np.array([8.0, 2.0])
HARD_GOAL = np.array([12.0, 2.0])
# The exact optimum: up to the wall's top-left corner, across its top, down to the goal.
HARD_OPTIMUM = 2 * float(np.hypot(1.0, 12.0)) + 2.0


def tiny_raw(**overrides: Any) -> dict[str, Any]:
    """A deep copy of TINY_RAW with top-level keys replaced."""
    raw = copy.deepcopy(TINY_RAW)
    raw.update(copy.deepcopy(overrides))
    return raw


def random_free_points(checker: CollisionChecker, n: int, rng: np.random.Generator) -> np.ndarray:
    out = []
    while len(out) < n:
        q = checker.space.sample(rng)
        if checker.is_valid(q):
            out.append(q)
    return np.array(out)


@pytest.fixture(scope="session", autouse=True)
def _one_torch_thread() -> None:
    torch.set_num_threads(1)


@pytest.fixture(scope="session")
def tiny_spec() -> EnvironmentSpec:
    return parse_spec(TINY_RAW)


@pytest.fixture(scope="session")
def tiny_checker(tiny_spec: EnvironmentSpec) -> CollisionChecker:
    return CollisionChecker.from_spec(tiny_spec)


@pytest.fixture(scope="session")
def tiny_dataset(tiny_spec: EnvironmentSpec) -> Dataset:
    return generate_dataset(tiny_spec)


@pytest.fixture(scope="session")
def tiny_outcome(tiny_spec: EnvironmentSpec, tiny_dataset: Dataset) -> TrainingOutcome:
    return train(tiny_spec, tiny_dataset)


@pytest.fixture(scope="session")
def tiny_model(tiny_spec: EnvironmentSpec, tiny_outcome: TrainingOutcome) -> Checkpoint:
    """The trained model as the planner sees it (built in memory, not read back from a file)."""
    return Checkpoint(
        config=tiny_outcome.config,
        norm=tiny_outcome.norm,
        weights=tiny_outcome.weights,
        spec_hash=tiny_spec.spec_hash(),
        spec=tiny_spec.model_dump(mode="json"),
        metrics=tiny_outcome.metrics,
        meta={},
    )


@pytest.fixture(scope="session")
def tiny_env(tiny_spec: EnvironmentSpec, tiny_model: Checkpoint) -> Environment:
    return Environment(tiny_spec, tiny_model)
