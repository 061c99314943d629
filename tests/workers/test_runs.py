"""Shard and merge files belong to the request that made them: two dataset requests of one environment
never read each other's shards, and a merge run again after it succeeded changes nothing."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from oraclenet.errors import ArtifactError
from oraclenet.oracle.dataset import load_dataset, shard_path
from runtime.catalog import Catalog
from runtime.settings import Settings, get_settings
from tests.workers.helpers import tiny_raw, write_env
from workers import jobs


@pytest.fixture()
def local(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Settings]:
    """The job functions, called in this process, on folders of their own."""
    monkeypatch.setenv("ORACLENET_DATA_DIR", str(tmp_path / "data"))
    monkeypatch.setenv("ORACLENET_MODELS_DIR", str(tmp_path / "models"))
    get_settings.cache_clear()
    settings = get_settings()
    write_env(settings, tiny_raw("runs", oracle={"shards": 2, "paths": 40}))
    yield settings
    get_settings.cache_clear()


def test_two_requests_keep_their_shards_apart_and_a_merge_runs_twice(local: Settings) -> None:
    for run, paths in (("aa", 40), ("bb", 20)):
        for shard in (0, 1):
            jobs.dataset_shard("runs", shard, 2, paths=paths, run=run)
    assert shard_path(local.data_dir, "runs", 0, 2, "aa") != shard_path(local.data_dir, "runs", 0, 2, "bb")
    first = jobs.merge("runs", 2, paths=40, run="aa")
    assert first["paths"] == 40
    assert not shard_path(local.data_dir, "runs", 0, 2, "aa").exists()  # merged, then gone
    assert jobs.merge("runs", 2, paths=40, run="aa")["paths"] == 40  # again: its dataset, unchanged
    spec = Catalog(local).get("runs")
    assert load_dataset(Catalog(local).dataset_path("runs"), spec).meta["run"] == "aa"
    # The other request's shards were never touched by the first merge.
    assert jobs.merge("runs", 2, paths=20, run="bb")["paths"] == 20
    with pytest.raises(ArtifactError, match="another run"):
        jobs.merge("runs", 2, paths=40, run="aa")  # its shards are gone and the dataset is bb's now


def test_a_run_id_cannot_reach_outside_its_folder(local: Settings) -> None:
    with pytest.raises(ValueError):
        shard_path(local.data_dir, "runs", 0, 2, "../../etc")
