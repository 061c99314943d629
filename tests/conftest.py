"""Session fixtures: the tiny environment, its dataset and a model trained on it (seconds, 1 thread)."""

from __future__ import annotations

import pytest
import torch

from oraclenet.collision.checker import CollisionChecker
from oraclenet.environment import Environment
from oraclenet.learning.checkpoint import Checkpoint
from oraclenet.learning.training import TrainingOutcome, train
from oraclenet.oracle.dataset import Dataset, generate_dataset
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec, parse_spec
from tests.support import TINY_RAW


@pytest.fixture(scope="session", autouse=True)
def _one_torch_thread() -> None:
    torch.set_num_threads(1)


@pytest.fixture(scope="session")
def tiny_spec() -> EnvironmentSpec:
    return parse_spec(TINY_RAW)


@pytest.fixture(scope="session")
def tiny_checker(tiny_spec: EnvironmentSpec) -> CollisionChecker:
    return collision_checker(tiny_spec)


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
        network=tiny_outcome.network,
        dof=tiny_outcome.dof,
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
