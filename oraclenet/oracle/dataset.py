"""Oracle datasets: N optimal paths between random free grid nodes, split for training and validation."""

from __future__ import annotations

import json
import re
import time
import zipfile
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from oraclenet import __version__, atomic
from oraclenet.collision.checker import CollisionChecker
from oraclenet.errors import ArtifactError
from oraclenet.geometry.paths import resample, rewire
from oraclenet.oracle.clearance import oracle_graph
from oraclenet.oracle.grid import GridGraph, make_grid
from oraclenet.oracle.search import sample_node_pairs, sample_source_targets, shortest_paths
from oraclenet.progress import Progress, ProgressFn, ignore
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec

if TYPE_CHECKING:  # its module imports OMPL, which only an OMPL oracle needs
    from oraclenet.oracle.sphere_clearance import ClearanceLevels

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


def shard_sizes(paths: int, shards: int) -> list[int]:
    """How many of `paths` each shard makes: as even as can be, the first ones one more."""
    base, extra = divmod(paths, shards)
    return [base + (1 if i < extra else 0) for i in range(shards)]


def generate_shard(
    spec: EnvironmentSpec,
    shard: int = 0,
    checker: CollisionChecker | None = None,
    graph: GridGraph | None = None,
    progress: ProgressFn = ignore,
    paths: int | None = None,
) -> Dataset:
    """Part `shard` of the dataset (of `spec.oracle.shards`): its own share of the paths, from its own
    random stream, so shards can be made in any order, anywhere, and merged into the same dataset.

    Grid oracle: draw node pairs, solve them optimally (`graph` is built if not given). OMPL oracle:
    random valid start and goal, solved by the OMPL planner and simplified. Then shorten and resample
    if the spec asks (see `OracleSettings`)."""
    settings = spec.oracle
    shards = settings.shards
    if not 0 <= shard < shards:
        raise ValueError(f"shard {shard} does not exist: the spec has {shards} shard(s)")
    checker = checker or collision_checker(spec)
    n = shard_sizes(paths or settings.paths, shards)[shard]
    # One shard keeps the single stream datasets were always drawn from.
    rng = np.random.default_rng(settings.seed if shards == 1 else [settings.seed, shard])
    timings: dict[str, float] = {}
    grid_meta: dict[str, Any] = {}

    if settings.kind == "grid" and graph is None:
        t0 = time.perf_counter()
        graph = make_grid(spec, checker, progress)
        timings["grid_s"] = time.perf_counter() - t0
    clear = None
    keep: ClearanceLevels | None = None
    if graph is not None:  # with a clearance, a copy: the cached grid keeps true lengths
        graph, clear = oracle_graph(graph, settings.clearance)
    elif settings.sphere_clearance is not None:
        from oraclenet.oracle.sphere_clearance import sphere_clearance  # OMPL's import, only where it plans

        keep = sphere_clearance(checker, settings)
        clear = keep.shortcut_keeps if keep is not None else None
    # A grid whose edges were checked more coarsely than the collision resolution may hold paths that
    # clip an obstacle between its checks: once shortened, those are checked again at the resolution,
    # dropped, and drawn anew.
    edges = settings.edge_resolution
    coarse = settings.kind == "grid" and edges is not None and edges > checker.resolution
    raw: list[Array] = []
    processed: list[Array] = []
    dropped = 0
    timings["oracle_s"] = timings["postprocess_s"] = 0.0
    while len(processed) < n:
        t0 = time.perf_counter()
        need = n - len(processed)
        if graph is not None:
            batch = _grid_paths(graph, need, settings.targets_per_source, rng, progress)
        else:
            batch = _ompl_paths(spec, checker, keep, need, rng, progress)
        timings["oracle_s"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        done = postprocess_paths(spec, checker, batch, progress, checker.path_is_free if coarse else None, clear)
        kept = [(r, p) for r, p in zip(batch, done) if p is not None]
        dropped += len(batch) - len(kept)
        if not kept and dropped > 10 * n:
            raise ValueError(f"nearly every grid path of {spec.name!r} clips an obstacle: use a finer edge_resolution")
        raw += [r for r, _ in kept]
        processed += [p for _, p in kept]
        timings["postprocess_s"] += time.perf_counter() - t0
    if graph is not None:
        grid_meta = {
            "free_nodes": int(graph.free.sum()), "grid_nodes": graph.size, "edges": int(graph.adjacency.nnz // 2),
            "dropped_paths": dropped,
        }

    validation = validation_mask(n, settings.validation_fraction, rng)
    raw_lengths = [checker.space.path_length(p) for p in raw]
    meta = {
        "format": FORMAT,
        "environment": spec.name,
        "dataset_hash": spec.dataset_hash(),
        "oracle": settings.kind,
        "shard": shard,
        "shards": shards,
        "paths": n,
        **grid_meta,
        "mean_raw_waypoints": float(np.mean([len(p) for p in raw])),
        "mean_waypoints": float(np.mean([len(p) for p in processed])),
        "mean_raw_length": float(np.mean(raw_lengths)),
        "seed": settings.seed,
        "timings": timings,
        "oraclenet_version": __version__,
    }
    progress(Progress("oracle", 1.0, f"{n} paths in {sum(timings.values()):.1f} s"))
    return Dataset(paths=processed, raw_paths=raw, validation=validation, meta=meta)


def validation_mask(n: int, fraction: float, rng: np.random.Generator) -> NDArray[np.bool_]:
    """Which of `n` paths are held out for validation: a random `fraction` of them."""
    mask = np.zeros(n, dtype=bool)
    mask[rng.permutation(n)[: int(round(n * fraction))]] = True
    return mask


def postprocess_paths(
    spec: EnvironmentSpec,
    checker: CollisionChecker,
    raw: list[Array],
    progress: ProgressFn,
    verify: Callable[[Array], bool] | None = None,
    clear: Callable[[Array, Array], bool] | None = None,
) -> list[Array | None]:
    """Shorten (rewire) and resample the oracle's paths, as the spec asks; None for a path that
    `verify` refuses once shortened (checked before resampling: resampled points lie on its segments).
    `clear`: a shortcut must also pass it (`oraclenet.oracle.clearance`)."""
    settings = spec.oracle
    processed: list[Array | None] = []

    def free(a: Array, b: Array) -> bool:
        return (clear is None or clear(a, b)) and checker.motion_is_free(a, b)

    for i, p in enumerate(raw):
        if settings.shorten:
            p = rewire(p, free, bisect=True)
        if verify is not None and not verify(p):
            processed.append(None)
            continue
        processed.append(p if settings.resample_step is None else resample(p, settings.resample_step, checker.space))
        if i % 200 == 199:
            progress(Progress("shorten", (i + 1) / len(raw), "shortening oracle paths"))
    return processed


def _grid_paths(
    graph: GridGraph, n: int, per_source: int | None, rng: np.random.Generator, progress: ProgressFn
) -> list[Array]:
    def report(f: float) -> None:
        progress(Progress("oracle", f, "optimal paths"))

    if per_source is None:
        pairs = sample_node_pairs(graph, n, rng)
        return [graph.coordinates(p) for p in shortest_paths(graph, pairs, report)]
    pairs = sample_source_targets(graph, n, per_source, rng)
    node_paths = shortest_paths(graph, pairs, report)
    # A reversed optimal path is optimal: half of them start where the others end.
    flip = rng.random(len(node_paths)) < 0.5
    return [graph.coordinates(p[::-1] if f else p) for p, f in zip(node_paths, flip)]


def _ompl_paths(
    spec: EnvironmentSpec, checker: CollisionChecker, keep: ClearanceLevels | None, n: int,
    rng: np.random.Generator, progress: ProgressFn,
) -> list[Array]:
    from oraclenet.oracle.sphere_clearance import oracle_path

    out: list[Array] = []
    attempts = 0
    started = time.perf_counter()
    while len(out) < n:
        attempts += 1
        if attempts > 20 * n + 100:
            raise ValueError(f"the OMPL oracle solved only {len(out)} of {attempts} random queries")
        start, goal = _valid_configuration(checker, rng), _valid_configuration(checker, rng)
        result = oracle_path(spec, checker, keep, rng, start, goal)
        if result.path is None:
            continue  # an unsolved query is drawn again: the dataset holds solved ones only
        out.append(result.path)
        if len(out) % 10 == 0:
            done = len(out) / n
            elapsed = time.perf_counter() - started
            progress(Progress("oracle", done, f"{len(out)}/{n} OMPL paths", eta_s=elapsed / done * (1 - done)))
    return out


def _valid_configuration(checker: CollisionChecker, rng: np.random.Generator, tries: int = 10_000) -> Array:
    for _ in range(tries):
        q = checker.space.sample(rng)
        if checker.is_valid(q):
            return q
    raise ValueError(f"no valid configuration in {tries} random samples: is the whole c-space in collision?")


def merge_shards(spec: EnvironmentSpec, parts: list[Dataset]) -> Dataset:
    """The whole dataset from its shards, in shard order. Refuses a missing, repeated or stale shard."""
    shards = spec.oracle.shards
    found = sorted(int(p.meta.get("shard", 0)) for p in parts)
    if found != list(range(shards)):
        raise ArtifactError(f"need shards 0..{shards - 1} of {spec.name!r}, got {found}")
    for p in parts:
        if p.meta.get("dataset_hash") != spec.dataset_hash() or p.meta.get("shards", 1) != shards:
            raise ArtifactError(f"shard {p.meta.get('shard')} of {spec.name!r} was made for another spec")
    parts = sorted(parts, key=lambda p: int(p.meta.get("shard", 0)))
    if shards == 1:
        return parts[0]
    timings: dict[str, float] = {}
    for p in parts:
        for k, v in p.meta["timings"].items():
            timings[k] = timings.get(k, 0.0) + float(v)
    n = sum(len(p.paths) for p in parts)
    meta = {
        **{k: v for k, v in parts[0].meta.items() if k not in {"shard", "timings"}},
        "paths": n,
        "mean_raw_waypoints": float(np.mean([len(x) for p in parts for x in p.raw_paths])),
        "mean_waypoints": float(np.mean([len(x) for p in parts for x in p.paths])),
        "mean_raw_length": float(
            np.average([p.meta["mean_raw_length"] for p in parts], weights=[len(p.paths) for p in parts])
        ),
        "timings": timings,  # summed over shards: the work done, not the wall time when they ran in parallel
        "shard_timings": [p.meta["timings"] for p in parts],
    }
    return Dataset(
        paths=[x for p in parts for x in p.paths],
        raw_paths=[x for p in parts for x in p.raw_paths],
        validation=np.concatenate([p.validation for p in parts]),
        meta=meta,
    )


def generate_dataset(
    spec: EnvironmentSpec,
    checker: CollisionChecker | None = None,
    progress: ProgressFn = ignore,
    paths: int | None = None,
    graph: GridGraph | None = None,
) -> Dataset:
    """Every shard in this process, one after another, merged: the dataset the queue's shard jobs make."""
    checker = checker or collision_checker(spec)
    t0 = time.perf_counter()
    built = spec.oracle.kind == "grid" and graph is None
    if built:
        graph = make_grid(spec, checker, progress)
    grid_s = time.perf_counter() - t0
    shards = spec.oracle.shards
    parts = [
        generate_shard(spec, i, checker, graph, _scaled(progress, i, shards), paths) for i in range(shards)
    ]
    merged = merge_shards(spec, parts)
    if built:
        merged.meta["timings"] = {"grid_s": grid_s, **merged.meta["timings"]}
    return merged


def _scaled(progress: ProgressFn, i: int, n: int) -> ProgressFn:
    if n == 1:
        return progress

    def inner(p: Progress) -> None:
        progress(Progress(p.stage, (i + p.fraction) / n, f"shard {i + 1}/{n}: {p.message}", eta_s=None))

    return inner


_RUN = re.compile(r"[0-9a-f]{1,32}")


def run_folder(data_dir: str | Path, env: str, run: str | None) -> Path:
    """The folder of one pipeline's (or dataset request's) own files under `env`'s datasets: `runs/<run>`,
    so no two requests ever read each other's shards (None: the environment's shared folder, for jobs
    queued before runs had ids)."""
    base = Path(data_dir) / "datasets" / env
    if run is None:
        return base
    if not _RUN.fullmatch(run):  # reaches the file system: hex only
        raise ValueError(f"invalid run id {run!r}")
    return base / "runs" / run


def shard_path(data_dir: str | Path, env: str, shard: int, shards: int, run: str | None = None) -> Path:
    """Where shard `shard` of `shards` of run `run`'s dataset is kept until the merge."""
    return run_folder(data_dir, env, run) / "shards" / f"{shard}-of-{shards}.npz"


def aggregation_path(
    data_dir: str | Path, env: str, round_: int, shard: int, shards: int, run: str | None = None
) -> Path:
    """Where shard `shard` of data-aggregation round `round_` of run `run` keeps its labelled paths."""
    return run_folder(data_dir, env, run) / "aggregation" / f"round-{round_}" / f"{shard}-of-{shards}.npz"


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
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile, zlib.error) as e:
        raise ArtifactError(f"dataset {path} is unreadable: {e}") from e
    if meta.get("format") != FORMAT:
        raise ArtifactError(f"dataset {path} has format {meta.get('format')!r}, expected {FORMAT!r}")
    if spec is not None and meta.get("dataset_hash") != spec.dataset_hash():
        raise ArtifactError(f"dataset {path} was made for another version of {spec.name!r}; regenerate it")
    return dataset


def stored_labels(data_dir: str | Path, spec: EnvironmentSpec, rounds: range) -> list[Dataset]:
    """The labelled paths of aggregation rounds `rounds` of `spec` in the data folder (its shared folder,
    where `oraclenet aggregate` keeps them: `keep_labels`), of those it holds."""
    shards = spec.aggregation.shards
    found = [aggregation_path(data_dir, spec.name, k, i, shards) for k in rounds for i in range(shards)]
    return [load_dataset(path, spec) for path in found if path.exists()]


def keep_labels(data_dir: str | Path, part: Dataset) -> None:
    """Keep one aggregation shard's labelled paths where `stored_labels` finds them."""
    m = part.meta
    save_dataset(part, aggregation_path(data_dir, str(m["environment"]), int(m["round"]), int(m["shard"]),
                                        int(m["shards"])))
