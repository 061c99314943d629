"""Oracle datasets: what generation produces, the split, and safe saving and loading."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np
import pytest

from oraclenet.collision.checker import CollisionChecker
from oraclenet.errors import ArtifactError
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.oracle import dataset as dataset_module
from oraclenet.oracle import grid as grid_module
from oraclenet.oracle.dataset import FORMAT, Dataset, generate_dataset, load_dataset, save_dataset
from oraclenet.progress import Progress
from oraclenet.spec import EnvironmentSpec, parse_spec
from tests.support import tiny_raw


def test_generated_paths_are_valid_short_and_evenly_stepped(
    tiny_spec: EnvironmentSpec, tiny_dataset: Dataset, tiny_checker: CollisionChecker
) -> None:
    n = tiny_spec.oracle.paths
    assert len(tiny_dataset.paths) == len(tiny_dataset.raw_paths) == len(tiny_dataset.validation) == n
    space = ConfigurationSpace(tiny_spec.bounds)
    step = tiny_spec.oracle.resample_step
    assert step is not None
    for p, raw in zip(tiny_dataset.paths, tiny_dataset.raw_paths):
        assert len(p) >= 2 and p.shape[1] == 2
        assert np.allclose(p[0], raw[0]) and np.allclose(p[-1], raw[-1])  # same endpoints: free grid nodes
        assert tiny_checker.path_is_free(p)
        assert space.path_length(p) <= space.path_length(raw) + 1e-9  # shortened, never lengthened
        assert np.all(np.linalg.norm(np.diff(p, axis=0), axis=1) <= step + 1e-9)
    meta = tiny_dataset.meta
    assert meta["format"] == FORMAT and meta["dataset_hash"] == tiny_spec.dataset_hash()
    assert meta["paths"] == n and meta["grid_nodes"] == 400 and 0 < meta["free_nodes"] < 400
    assert set(meta["timings"]) == {"grid_s", "oracle_s", "postprocess_s"}


def test_validation_split_fraction(tiny_spec: EnvironmentSpec, tiny_dataset: Dataset) -> None:
    n = tiny_spec.oracle.paths
    assert tiny_dataset.validation.sum() == round(n * tiny_spec.oracle.validation_fraction) == 60
    assert len(tiny_dataset.train_paths) == 240 and len(tiny_dataset.validation_paths) == 60
    half = parse_spec(tiny_raw(oracle={**tiny_raw()["oracle"], "validation_fraction": 0.5}))
    other = generate_dataset(half, paths=40)
    assert other.validation.sum() == 20


def test_generation_is_deterministic_and_seeded(tiny_spec: EnvironmentSpec) -> None:
    a = generate_dataset(tiny_spec, paths=30)
    b = generate_dataset(tiny_spec, paths=30)
    assert all(np.array_equal(x, y) for x, y in zip(a.raw_paths, b.raw_paths))
    assert np.array_equal(a.validation, b.validation)
    c = generate_dataset(parse_spec(tiny_raw(oracle={**tiny_raw()["oracle"], "seed": 7})), paths=30)
    assert not all(np.array_equal(x[[0, -1]], y[[0, -1]]) for x, y in zip(a.raw_paths, c.raw_paths))


def test_generation_without_postprocessing_keeps_grid_paths(tiny_spec: EnvironmentSpec) -> None:
    spec = parse_spec(tiny_raw(oracle={"nodes_per_axis": 20, "paths": 20, "shorten": False, "resample_step": None}))
    ds = generate_dataset(spec)
    assert all(np.array_equal(p, r) for p, r in zip(ds.paths, ds.raw_paths))
    for p in ds.raw_paths:  # grid moves: 1 or sqrt(2) with 1 x 1 cells
        steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
        assert np.all(np.isclose(steps, 1.0) | np.isclose(steps, np.sqrt(2)))


def test_generation_reports_progress(tiny_spec: EnvironmentSpec) -> None:
    seen: list[Progress] = []
    generate_dataset(tiny_spec, progress=seen.append, paths=20)
    stages = [p.stage for p in seen]
    assert stages[0] == "grid" and "oracle" in stages
    assert all(0.0 <= p.fraction <= 1.0 for p in seen)
    assert seen[-1].fraction == 1.0


def test_save_load_round_trip(tmp_path: Path, tiny_spec: EnvironmentSpec, tiny_dataset: Dataset) -> None:
    path = tmp_path / "ds" / "dataset.npz"
    save_dataset(tiny_dataset, path)
    loaded = load_dataset(path, tiny_spec)
    assert len(loaded.paths) == len(tiny_dataset.paths)
    for a, b in zip(loaded.paths + loaded.raw_paths, tiny_dataset.paths + tiny_dataset.raw_paths):
        assert a.shape == b.shape and a.dtype == np.float64
        assert np.allclose(a, b, atol=1e-5)  # stored as float32
    assert np.array_equal(loaded.validation, tiny_dataset.validation)
    assert loaded.meta == tiny_dataset.meta
    assert len(loaded.train_paths) == len(tiny_dataset.train_paths)


def test_saving_is_atomic_and_leaves_no_temp_files(tmp_path: Path, tiny_dataset: Dataset) -> None:
    path = tmp_path / "dataset.npz"
    save_dataset(tiny_dataset, path)
    save_dataset(tiny_dataset, path)  # overwrite in place
    assert [p.name for p in tmp_path.iterdir()] == ["dataset.npz"]


def test_a_failed_save_keeps_the_previous_file(
    tmp_path: Path, tiny_dataset: Dataset, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "dataset.npz"
    save_dataset(tiny_dataset, path)
    before = path.read_bytes()

    def crash(f: IO[bytes], **arrays: Any) -> None:
        f.write(b"PK\x03\x04 half a zip")
        raise OSError("disk full")

    monkeypatch.setattr("oraclenet.oracle.dataset.np.savez_compressed", crash)
    small = Dataset([np.zeros((2, 2))], [np.zeros((2, 2))], np.array([True]), {"format": FORMAT})
    with pytest.raises(OSError, match="disk full"):
        save_dataset(small, path)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["dataset.npz"]
    assert len(load_dataset(path).paths) == len(tiny_dataset.paths)


def test_loading_with_another_spec_is_refused(tmp_path: Path, tiny_dataset: Dataset) -> None:
    path = tmp_path / "dataset.npz"
    save_dataset(tiny_dataset, path)
    moved = tiny_raw()
    moved["obstacles"][1]["pose"]["xyz"] = [4, 16, 0]
    with pytest.raises(ArtifactError, match="another version") as info:
        load_dataset(path, parse_spec(moved))
    assert info.value.code == "ARTIFACT_INVALID"
    load_dataset(path, parse_spec(tiny_raw(description="only the description changed")))


def test_missing_and_foreign_files_are_artifact_errors(tmp_path: Path) -> None:
    with pytest.raises(ArtifactError, match="no dataset"):
        load_dataset(tmp_path / "nope.npz")
    (tmp_path / "garbage.npz").write_bytes(b"this is not a dataset at all")
    with pytest.raises(ArtifactError):
        load_dataset(tmp_path / "garbage.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ArtifactError):
        load_dataset(tmp_path / "other.npz")
    np.savez(tmp_path / "old.npz", points=np.zeros((0, 2)), offsets=np.zeros(1, np.int64),
             raw_points=np.zeros((0, 2)), raw_offsets=np.zeros(1, np.int64), validation=np.zeros(0, bool),
             meta=np.array('{"format": "oraclenet-dataset/0"}'))
    with pytest.raises(ArtifactError, match="format"):
        load_dataset(tmp_path / "old.npz")


def _truncate(blob: bytes) -> bytes:
    return blob[: len(blob) // 2]


def _damage(blob: bytes) -> bytes:
    mid = len(blob) // 2
    return blob[:mid] + b"\x00" * 64 + blob[mid + 64 :]


def _empty(blob: bytes) -> bytes:
    return b""


@pytest.mark.parametrize("corrupt", [_truncate, _damage, _empty], ids=["truncated", "damaged", "empty"])
def test_a_corrupt_file_is_an_artifact_error(
    tmp_path: Path, tiny_dataset: Dataset, corrupt: Callable[[bytes], bytes]
) -> None:
    path = tmp_path / "dataset.npz"
    save_dataset(tiny_dataset, path)
    path.write_bytes(corrupt(path.read_bytes()))
    with pytest.raises(ArtifactError):
        load_dataset(path)


def _sharded(**oracle: object) -> EnvironmentSpec:
    raw = tiny_raw()
    return parse_spec({**raw, "oracle": {**raw["oracle"], "paths": 120, **oracle}})


def test_shards_made_apart_merge_into_the_dataset_made_at_once(tmp_path: Path) -> None:
    spec = _sharded(shards=3, targets_per_source=10)
    whole = generate_dataset(spec)
    parts = [dataset_module.generate_shard(spec, i) for i in (2, 0, 1)]  # any order, as workers finish
    assert [len(p.paths) for p in sorted(parts, key=lambda p: p.meta["shard"])] == [40, 40, 40]
    merged = dataset_module.merge_shards(spec, parts)
    assert len(merged.paths) == len(whole.paths) == 120 and merged.meta["paths"] == 120
    for a, b in zip(merged.paths, whole.paths):
        assert np.array_equal(a, b)
    assert np.array_equal(merged.validation, whole.validation)
    # Saved and loaded like any dataset; shards are checked against the spec.
    save_dataset(merged, tmp_path / "d.npz")
    assert len(load_dataset(tmp_path / "d.npz", spec).paths) == 120
    with pytest.raises(ArtifactError, match="need shards 0..2"):
        dataset_module.merge_shards(spec, parts[:2])
    with pytest.raises(ArtifactError, match="another spec"):
        dataset_module.merge_shards(_sharded(shards=3, targets_per_source=10, seed=5), parts)


def test_many_targets_per_source_still_gives_optimal_varied_paths(tiny_checker: CollisionChecker) -> None:
    spec = _sharded(targets_per_source=30, shorten=False, resample_step=None)
    data = generate_dataset(spec)
    starts = {tuple(p[0]) for p in data.raw_paths}
    goals = {tuple(p[-1]) for p in data.raw_paths}
    # 4 Dijkstra sources, but half the paths are reversed: starts are as varied as goals.
    assert len(starts) > 20 and len(goals) > 20
    for p in data.raw_paths:
        assert tiny_checker.path_is_free(p)


def test_the_grid_is_kept_on_disk_and_rebuilt_when_the_world_changes(tmp_path: Path) -> None:
    spec = _sharded()
    path = tmp_path / "grid.npz"
    first = grid_module.cached_grid(spec, path)
    stamp = path.stat().st_mtime_ns
    again = grid_module.cached_grid(spec, path)
    assert path.stat().st_mtime_ns == stamp  # read back, not rebuilt
    assert np.array_equal(first.free, again.free) and (first.adjacency != again.adjacency).nnz == 0
    raw = spec.model_dump(mode="json")
    moved = parse_spec({**raw, "obstacles": raw["obstacles"][:1]})
    other = grid_module.cached_grid(moved, path)
    assert other.free.sum() > first.free.sum()
    path.write_bytes(b"not a grid")  # a damaged file is rebuilt, not trusted
    assert np.array_equal(grid_module.cached_grid(spec, path).free, first.free)


def test_the_ompl_oracle_solves_random_queries(tiny_checker: CollisionChecker) -> None:
    spec = _sharded(kind="ompl", paths=12, ompl_time_s=0.2, shards=2)
    data = generate_dataset(spec)
    assert len(data.paths) == 12 and data.meta["oracle"] == "ompl"
    for raw, p in zip(data.raw_paths, data.paths):
        assert tiny_checker.path_is_free(raw) and tiny_checker.path_is_free(p)


def test_paths_of_a_coarsely_checked_grid_that_clip_are_redrawn() -> None:
    from oraclenet.builtins import builtin_spec

    raw = builtin_spec("arm3").model_dump(mode="json")
    oracle = {**raw["oracle"], "nodes_per_axis": 12, "paths": 60, "shards": 1, "targets_per_source": 20}
    coarse = parse_spec({**raw, "oracle": {**oracle, "edge_resolution": 2.0}})  # edges checked at one midpoint
    data = generate_dataset(coarse)
    assert len(data.paths) == 60 and data.meta["dropped_paths"] > 0
    fine = generate_dataset(parse_spec({**raw, "oracle": oracle}))
    assert len(fine.paths) == 60 and fine.meta["dropped_paths"] == 0  # checked at the resolution already


def test_files_written_atomically_are_readable_by_others(tmp_path: Path) -> None:
    # A spec or a model written for the service must not come out private to its writer (mkstemp's 0600).
    from oraclenet import atomic

    atomic.write_text(tmp_path / "spec.yaml", "name: x\n")
    assert (tmp_path / "spec.yaml").stat().st_mode & 0o777 == 0o644
