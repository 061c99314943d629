"""Checkpoints: self-describing, loadable with weights_only=True, refused for another spec."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest
import torch

from oraclenet.errors import ArtifactError
from oraclenet.learning import checkpoint
from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.training import TrainingOutcome
from oraclenet.spec import EnvironmentSpec, parse_spec
from tests.support import tiny_raw


class Payload:
    """A class no checkpoint should ever make torch.load instantiate."""

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (print, ("arbitrary code ran",))


def _assert_same_model(loaded: checkpoint.Checkpoint, spec: EnvironmentSpec, outcome: TrainingOutcome) -> None:
    assert loaded.network == outcome.network and loaded.dof == outcome.dof and loaded.norm == outcome.norm
    assert loaded.spec_hash == spec.spec_hash()
    assert parse_spec(loaded.spec) == spec
    assert loaded.weights.keys() == outcome.weights.keys()
    assert all(torch.equal(loaded.weights[k], outcome.weights[k]) for k in outcome.weights)
    assert loaded.metrics["history"] == outcome.metrics["history"]
    # the loaded policy plans exactly as the trained one
    x, goal = np.array([[2.0, 2.0], [15.0, 5.0]]), np.array([[5.0, 18.0], [18.0, 2.0]])
    fresh = NumpyPolicy(outcome.network, outcome.norm, outcome.weights)
    a, b = loaded.policy().stepper(2), fresh.stepper(2)
    for _ in range(3):
        x_a, x_b = a(x, goal), b(x, goal)
        assert np.array_equal(x_a, x_b)
        x = x_a


def test_round_trip_as_written_by_to_dict(
    tmp_path: Path, tiny_spec: EnvironmentSpec, tiny_outcome: TrainingOutcome
) -> None:
    path = tmp_path / "model.pt"
    checkpoint.save(checkpoint.to_dict(tiny_spec, tiny_outcome), path)
    _assert_same_model(checkpoint.load(path, tiny_spec), tiny_spec, tiny_outcome)


def test_round_trip_with_weights_only_load(
    tmp_path: Path, tiny_spec: EnvironmentSpec, tiny_outcome: TrainingOutcome
) -> None:
    path = tmp_path / "sub" / "model.pt"
    checkpoint.save(checkpoint.to_dict(tiny_spec, tiny_outcome, {"command": "test"}), path)
    assert [p.name for p in path.parent.iterdir()] == ["model.pt"]  # no temp file left beside it
    raw = torch.load(path, weights_only=True)  # plain types and tensors only
    assert raw["format"] == checkpoint.FORMAT
    loaded = checkpoint.load(path, tiny_spec)
    _assert_same_model(loaded, tiny_spec, tiny_outcome)
    assert loaded.meta["environment"] == "tiny" and loaded.meta["command"] == "test"
    assert loaded.meta["seed"] == tiny_spec.training.seed
    assert set(loaded.meta["versions"]) == {"oraclenet", "torch", "numpy", "python"}
    # no spec given: loads without the check
    assert checkpoint.load(path).spec_hash == tiny_spec.spec_hash()


def test_checkpoint_for_another_spec_is_refused(
    tmp_path: Path, tiny_spec: EnvironmentSpec, tiny_outcome: TrainingOutcome
) -> None:
    path = tmp_path / "model.pt"
    checkpoint.save(checkpoint.to_dict(tiny_spec, tiny_outcome), path)
    moved = tiny_raw()
    moved["obstacles"][0]["pose"]["xyz"] = [10, 7.5, 0]
    with pytest.raises(ArtifactError, match="different world") as info:
        checkpoint.load(path, parse_spec(moved))
    assert info.value.code == "ARTIFACT_INVALID"
    checkpoint.load(path, parse_spec(tiny_raw(description="same model, new words")))
    # other network or training settings plan in the same world: the model still applies
    retrained = tiny_raw()
    retrained["training"]["epochs"] = 99
    checkpoint.load(path, parse_spec(retrained))


def test_missing_corrupt_and_foreign_files_are_artifact_errors(
    tmp_path: Path, tiny_spec: EnvironmentSpec, tiny_outcome: TrainingOutcome
) -> None:
    with pytest.raises(ArtifactError, match="no checkpoint"):
        checkpoint.load(tmp_path / "missing.pt")
    good = tmp_path / "good.pt"
    checkpoint.save(checkpoint.to_dict(tiny_spec, tiny_outcome), good)
    blob = good.read_bytes()
    (tmp_path / "truncated.pt").write_bytes(blob[: len(blob) // 2])
    with pytest.raises(ArtifactError, match="unreadable"):
        checkpoint.load(tmp_path / "truncated.pt")
    (tmp_path / "empty.pt").write_bytes(b"")
    with pytest.raises(ArtifactError):
        checkpoint.load(tmp_path / "empty.pt")
    torch.save({"weights": {}}, tmp_path / "other.pt")
    with pytest.raises(ArtifactError, match="not an"):
        checkpoint.load(tmp_path / "other.pt")
    torch.save([1, 2, 3], tmp_path / "list.pt")
    with pytest.raises(ArtifactError):
        checkpoint.load(tmp_path / "list.pt")


def test_a_pickle_with_arbitrary_objects_is_not_unpickled(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "evil.pt"
    with open(path, "wb") as f:
        torch.save({"format": checkpoint.FORMAT, "payload": Payload()}, f, pickle_module=pickle)
    with pytest.raises(ArtifactError):
        checkpoint.load(path)
    assert "arbitrary code ran" not in capsys.readouterr().out


def test_a_checkpoint_missing_fields_is_an_artifact_error(tmp_path: Path, tiny_spec: EnvironmentSpec) -> None:
    torch.save({"format": checkpoint.FORMAT, "spec_hash": tiny_spec.spec_hash()}, tmp_path / "partial.pt")
    with pytest.raises(ArtifactError, match="missing"):
        checkpoint.load(tmp_path / "partial.pt", tiny_spec)
