"""Oracle datasets: N optimal paths between random free grid nodes, split for training and validation."""

from __future__ import annotations

import json
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oraclenet import __version__, atomic
from oraclenet.collision import CollisionChecker
from oraclenet.errors import ArtifactError
from oraclenet.grid import build_grid
from oraclenet.oracle import sample_node_pairs, shortest_paths
from oraclenet.paths import resample, rewire
from oraclenet.progress import Progress, ProgressFn, ignore
from oraclenet.spec import EnvironmentSpec

Array = NDArray[np.float64]
FORMAT = "oraclenet-dataset/1"


@dataclass
class Dataset:
    """`paths` are what the network learns from; `raw_paths` are the oracle's grid paths as found."""

    paths: list[Array]
    raw_paths: list[Array]
    validation: NDArray[np.bool_]
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def train_paths(self) -> list[Array]:
        return [p for p, v in zip(self.paths, self.validation) if not v]

    @property
    def validation_paths(self) -> list[Array]:
        return [p for p, v in zip(self.paths, self.validation) if v]


def generate_dataset(
    spec: EnvironmentSpec,
    checker: CollisionChecker | None = None,
    progress: ProgressFn = ignore,
    paths: int | None = None,
) -> Dataset:
    """Build the grid, draw node pairs, solve them optimally, then shorten and resample if the spec
    asks (see `OracleSettings`)."""
    settings = spec.oracle
    checker = checker or CollisionChecker.from_spec(spec)
    n = paths or settings.paths
    rng = np.random.default_rng(settings.seed)
    timings: dict[str, float] = {}

    t0 = time.perf_counter()
    progress(Progress("grid", 0.0, "building the c-space grid"))
    graph = build_grid(checker, settings.nodes_per_axis, settings.connectivity)
    timings["grid_s"] = time.perf_counter() - t0
    progress(Progress("grid", 1.0, f"{int(graph.free.sum())} of {graph.size} nodes free"))

    t0 = time.perf_counter()
    pairs = sample_node_pairs(graph, n, rng)
    node_paths = shortest_paths(graph, pairs, lambda f: progress(Progress("oracle", f, "optimal paths")))
    raw = [graph.coordinates(p) for p in node_paths]
    timings["oracle_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    processed = raw
    if settings.shorten:
        processed = []
        for i, p in enumerate(raw):
            processed.append(rewire(p, checker.motion_is_free, bisect=True))
            if i % 1000 == 999:
                progress(Progress("shorten", (i + 1) / n, "shortening oracle paths"))
    if settings.resample_step is not None:
        processed = [resample(p, settings.resample_step, checker.space) for p in processed]
    timings["postprocess_s"] = time.perf_counter() - t0

    validation = np.zeros(n, dtype=bool)
    validation[rng.permutation(n)[: int(round(n * settings.validation_fraction))]] = True
    raw_lengths = [checker.space.path_length(p) for p in raw]
    meta = {
        "format": FORMAT,
        "environment": spec.name,
        "dataset_hash": spec.dataset_hash(),
        "paths": n,
        "free_nodes": int(graph.free.sum()),
        "grid_nodes": graph.size,
        "edges": int(graph.adjacency.nnz // 2),
        "mean_raw_waypoints": float(np.mean([len(p) for p in raw])),
        "mean_waypoints": float(np.mean([len(p) for p in processed])),
        "mean_raw_length": float(np.mean(raw_lengths)),
        "seed": settings.seed,
        "timings": timings,
        "oraclenet_version": __version__,
    }
    progress(Progress("oracle", 1.0, f"{n} paths in {sum(timings.values()):.1f} s"))
    return Dataset(paths=processed, raw_paths=raw, validation=validation, meta=meta)


def dataset_path(data_dir: str | Path, env: str) -> Path:
    """Where an environment's dataset lives under a data folder: `datasets/<env>/dataset.npz`, in a
    folder of its own so that no environment name can land on another kind of file."""
    return Path(data_dir) / "datasets" / env / "dataset.npz"


def _flatten(paths: list[Array]) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
    offsets = np.r_[0, np.cumsum([len(p) for p in paths])].astype(np.int64)
    points = np.concatenate(paths).astype(np.float32) if paths else np.zeros((0, 0), np.float32)
    return points, offsets


def _split(points: NDArray[np.float32], offsets: NDArray[np.int64]) -> list[Array]:
    return [points[a:b].astype(np.float64) for a, b in zip(offsets[:-1], offsets[1:])]


def save_dataset(dataset: Dataset, path: str | Path) -> None:
    """Compressed, self-describing, written atomically."""
    points, offsets = _flatten(dataset.paths)
    raw_points, raw_offsets = _flatten(dataset.raw_paths)
    with atomic.atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez_compressed(
            f,
            points=points,
            offsets=offsets,
            raw_points=raw_points,
            raw_offsets=raw_offsets,
            validation=dataset.validation,
            meta=np.array(json.dumps(dataset.meta)),
        )


def load_dataset(path: str | Path, spec: EnvironmentSpec | None = None) -> Dataset:
    """Load a dataset; with `spec`, refuse one generated for a different spec."""
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            dataset = Dataset(
                paths=_split(z["points"], z["offsets"]),
                raw_paths=_split(z["raw_points"], z["raw_offsets"]),
                validation=z["validation"].astype(bool),
                meta=meta,
            )
    except FileNotFoundError as e:
        raise ArtifactError(f"no dataset at {path}") from e
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile) as e:
        raise ArtifactError(f"dataset {path} is unreadable: {e}") from e
    if meta.get("format") != FORMAT:
        raise ArtifactError(f"dataset {path} has format {meta.get('format')!r}, expected {FORMAT!r}")
    if spec is not None and meta.get("dataset_hash") != spec.dataset_hash():
        raise ArtifactError(f"dataset {path} was made for another version of {spec.name!r}; regenerate it")
    return dataset
