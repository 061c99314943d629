"""The model store: versions, the ACTIVE pointer, and what a crash while saving leaves behind."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import pytest
import torch

from oraclenet import atomic
from oraclenet.errors import ArtifactError, ModelNotTrained
from oraclenet.learning import checkpoint
from oraclenet.learning.store import ModelStore
from oraclenet.learning.training import TrainingOutcome
from oraclenet.spec import EnvironmentSpec


@pytest.fixture()
def data(tiny_spec: EnvironmentSpec, tiny_outcome: TrainingOutcome) -> dict[str, Any]:
    return checkpoint.to_dict(tiny_spec, tiny_outcome)


@pytest.fixture()
def clock(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Make the store's clock advance one second per save, so versions are distinct."""
    now = [1_700_000_000]
    real_gmtime = time.gmtime

    def gmtime(secs: float | None = None) -> time.struct_time:
        now[0] += 1
        return real_gmtime(now[0])

    monkeypatch.setattr("oraclenet.learning.store.time.gmtime", gmtime)
    return now


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def test_no_model_is_model_not_trained(tmp_path: Path) -> None:
    store = ModelStore(tmp_path)
    assert store.active_version("tiny") is None
    with pytest.raises(ModelNotTrained) as info:
        store.active_path("tiny")
    assert info.value.code == "MODEL_NOT_TRAINED"
    (tmp_path / "tiny").mkdir()
    (tmp_path / "tiny" / "ACTIVE").write_text("../../etc/passwd\n")  # not a version name
    with pytest.raises(ModelNotTrained):
        store.active_path("tiny")


def test_saved_model_becomes_active_and_loads(
    tmp_path: Path, data: dict[str, Any], tiny_spec: EnvironmentSpec, clock: list[int]
) -> None:
    store = ModelStore(tmp_path)
    version = store.save("tiny", data, {"command": "oraclenet train tiny"})
    assert version.endswith("-" + tiny_spec.spec_hash()[:8])
    assert store.active_version("tiny") == version
    path = store.active_path("tiny")
    assert path == tmp_path / "tiny" / f"{version}.pt"
    assert checkpoint.load(path, tiny_spec).spec_hash == tiny_spec.spec_hash()
    [info] = store.versions("tiny")
    assert info["version"] == version and info["active"] is True
    assert info["command"] == "oraclenet train tiny" and info["metrics"]["epochs_run"] == 3
    assert _leftovers(tmp_path / "tiny") == []


def test_a_new_version_becomes_active_and_old_ones_stay_listed(
    tmp_path: Path, data: dict[str, Any], clock: list[int]
) -> None:
    store = ModelStore(tmp_path)
    v1 = store.save("tiny", data)
    v2 = store.save("tiny", data)
    assert v1 != v2
    assert store.active_version("tiny") == v2
    listed = store.versions("tiny")
    assert [v["version"] for v in listed] == [v1, v2]
    assert [v["active"] for v in listed] == [False, True]
    assert (tmp_path / "tiny" / f"{v1}.pt").exists()


def test_a_version_saved_without_activating_leaves_the_active_one_serving(
    tmp_path: Path, data: dict[str, Any], clock: list[int]
) -> None:
    # A fine-tuning round that did worse is stored for the record, but the model it came from serves on.
    store = ModelStore(tmp_path)
    v1 = store.save("tiny", data)
    v2 = store.save("tiny", data, activate=False)
    assert store.active_version("tiny") == v1
    assert [(v["version"], v["active"]) for v in store.versions("tiny")] == [(v1, True), (v2, False)]
    assert (tmp_path / "tiny" / f"{v2}.pt").exists()


def test_two_saves_in_the_same_second_keep_both_versions(
    tmp_path: Path, data: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    frozen = time.gmtime(1_700_000_000)
    monkeypatch.setattr("oraclenet.learning.store.time.gmtime", lambda secs=None: frozen)
    store = ModelStore(tmp_path)
    v1 = store.save("tiny", data)
    v2 = store.save("tiny", data)
    assert v1 != v2 and len(store.versions("tiny")) == 2


def test_a_crash_while_writing_the_checkpoint_keeps_the_previous_model(
    tmp_path: Path, data: dict[str, Any], tiny_spec: EnvironmentSpec, clock: list[int], monkeypatch: pytest.MonkeyPatch
) -> None:
    store = ModelStore(tmp_path)
    v1 = store.save("tiny", data)

    def crash_half_way(target: str | Path, blob: bytes) -> None:
        with atomic.atomic_path(target) as tmp:
            tmp.write_bytes(blob[: len(blob) // 2])
            raise OSError("killed mid-write")

    monkeypatch.setattr("oraclenet.learning.checkpoint.atomic.write_bytes", crash_half_way)
    with pytest.raises(OSError, match="mid-write"):
        store.save("tiny", data)
    monkeypatch.undo()
    assert store.active_version("tiny") == v1
    assert checkpoint.load(store.active_path("tiny"), tiny_spec).spec_hash == tiny_spec.spec_hash()
    assert [v["version"] for v in store.versions("tiny")] == [v1]
    assert {p.name for p in (tmp_path / "tiny").iterdir()} == {"ACTIVE", f"{v1}.json", f"{v1}.pt"}


def test_a_crash_before_moving_active_keeps_the_previous_model(
    tmp_path: Path, data: dict[str, Any], tiny_spec: EnvironmentSpec, clock: list[int], monkeypatch: pytest.MonkeyPatch
) -> None:
    store = ModelStore(tmp_path)
    v1 = store.save("tiny", data)
    real = atomic.write_text

    def crash_on_active(target: str | Path, text: str) -> None:
        if Path(target).name == "ACTIVE":
            raise OSError("killed before ACTIVE moved")
        real(target, text)

    monkeypatch.setattr("oraclenet.learning.store.atomic.write_text", crash_on_active)
    with pytest.raises(OSError):
        store.save("tiny", data)
    monkeypatch.undo()
    assert store.active_version("tiny") == v1
    checkpoint.load(store.active_path("tiny"), tiny_spec)
    assert [v["active"] for v in store.versions("tiny")] == [True, False]
    assert _leftovers(tmp_path / "tiny") == []


def test_active_model_file_missing_is_an_artifact_error(tmp_path: Path, data: dict[str, Any]) -> None:
    store = ModelStore(tmp_path)
    version = store.save("tiny", data)
    (tmp_path / "tiny" / f"{version}.pt").unlink()
    with pytest.raises(ArtifactError, match="missing"):
        store.active_path("tiny")


def test_delete_removes_every_version(tmp_path: Path, data: dict[str, Any]) -> None:
    store = ModelStore(tmp_path)
    store.save("tiny", data)
    store.delete("tiny")
    assert store.active_version("tiny") is None and not (tmp_path / "tiny").exists()
    store.delete("tiny")  # deleting nothing is fine


@pytest.mark.parametrize("name", ["../escape", "a/b", "", "UPPER", ".hidden", "/abs"])
def test_invalid_environment_names_never_reach_the_file_system(tmp_path: Path, name: str) -> None:
    store = ModelStore(tmp_path / "models")
    with pytest.raises(ValueError):
        store.active_version(name)
    with pytest.raises(ValueError):
        store.save(name, {"spec_hash": "0" * 16, "metrics": {}, "weights": {"w": torch.zeros(1)}})
    assert not (tmp_path / "models").exists()


def test_a_name_with_a_trailing_newline_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError):
        ModelStore(tmp_path).active_version("tiny\n")


def test_two_runs_of_one_training_that_finish_together_store_one_model(
    tmp_path: Path, data: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    # A retried job can race the run it replaced (thought dead, still saving): equal keys, one model.
    import threading

    real_save = checkpoint.save

    def slow_save(d: dict[str, Any], path: Path) -> None:
        time.sleep(0.2)  # both runs are past their first check before either has saved
        real_save(d, path)

    monkeypatch.setattr("oraclenet.learning.store.checkpoint.save", slow_save)
    store = ModelStore(tmp_path)
    start = threading.Barrier(2)
    results: list[tuple[str, bool]] = []

    def run() -> None:
        start.wait()
        results.append(store.save_once("tiny", data, {"train_key": "k1"}, "train_key"))

    threads = [threading.Thread(target=run) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(new for _, new in results) == [False, True]
    assert results[0][0] == results[1][0]
    assert [v["version"] for v in store.versions("tiny")] == [results[0][0]]
    again, new = store.save_once("tiny", data, {"train_key": "k2"}, "train_key")
    assert new and again != results[0][0] and store.active_version("tiny") == again
