"""The rq job functions. Each takes only names and primitives (the queue serialises with JSON) and
returns a JSON-serialisable summary. Errors propagate: rq marks the job failed and keeps the traceback.
"""

from __future__ import annotations

import hashlib
import math
import time
from typing import Any

import numpy as np
from rq import get_current_job

from oraclenet.errors import ArtifactError
from oraclenet.learning import checkpoint
from oraclenet.oracle.dataset import (
    Dataset,
    aggregation_path,
    generate_dataset,
    generate_shard,
    load_dataset,
    merge_shards,
    save_dataset,
    shard_path,
)
from oraclenet.oracle.grid import cached_grid, grid_path
from oraclenet.spec import EnvironmentSpec
from runtime.catalog import Catalog
from runtime.settings import get_settings
from workers.progress import as_progress_fn, report

# Of a train job that must first make its dataset, the share of the progress bar the dataset takes.
DATASET_SHARE = 0.3


def _json_safe(value: Any) -> Any:
    """Plain JSON: NaN/inf become None, tuples become lists, numpy scalars become Python numbers."""
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, bool) or value is None or isinstance(value, (str, int)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if hasattr(value, "item"):  # numpy / torch scalars
        return _json_safe(value.item())
    return str(value)


def _job_info() -> dict[str, Any]:
    job = get_current_job()
    if job is None:
        return {"job_id": None, "command": "workers.jobs (called directly)"}
    return {"job_id": job.id, "command": f"rq job {job.func_name}({', '.join(map(repr, job.args))})"}


def _set_threads() -> None:
    import torch

    threads = get_settings().worker_torch_threads
    if threads > 0:
        torch.set_num_threads(threads)


def grid(env: str) -> dict[str, Any]:
    """Build `env`'s oracle grid once and keep it on disk, for every shard job of its dataset."""
    started = time.perf_counter()
    report("starting", 0.0, message=f"grid for {env}", force=True)
    settings = get_settings()
    spec = Catalog(settings).get(env)
    path = grid_path(settings.data_dir, spec.name)
    graph = cached_grid(spec, path, progress=as_progress_fn(0.0, 1.0))
    report("done", 1.0, message=f"{int(graph.free.sum())} of {graph.size} nodes free", eta_s=0.0)
    summary: dict[str, Any] = _json_safe({
        "environment": spec.name, "path": str(path), "grid_nodes": graph.size,
        "free_nodes": int(graph.free.sum()), "elapsed_s": time.perf_counter() - started,
    })
    return summary


def _same_shards(env: str, spec: EnvironmentSpec, shards: int) -> None:
    if spec.oracle.shards != shards:
        raise ArtifactError(
            f"{env!r} now makes its dataset in {spec.oracle.shards} shards, not the {shards} this job was queued for"
        )


def dataset_shard(
    env: str, shard: int, shards: int, paths: int | None = None, run: str | None = None
) -> dict[str, Any]:
    """Make shard `shard` of `shards` of `env`'s dataset (`paths` overrides the spec's total) and save it
    in the folder of `run` (the request it belongs to)."""
    _set_threads()
    started = time.perf_counter()
    report("starting", 0.0, message=f"dataset shard {shard} of {env}", force=True)
    settings = get_settings()
    spec = Catalog(settings).get(env)
    _same_shards(env, spec, shards)
    graph = None
    if spec.oracle.kind == "grid":  # normally built by the pipeline's grid job; built here if not
        graph = cached_grid(spec, grid_path(settings.data_dir, spec.name))
    part = generate_shard(spec, shard, graph=graph, progress=as_progress_fn(0.0, 1.0), paths=paths)
    path = shard_path(settings.data_dir, spec.name, shard, spec.oracle.shards, run)
    save_dataset(part, path)  # atomic: the merge never sees half a shard
    report("done", 1.0, message=f"{part.meta['paths']} oracle paths", eta_s=0.0)
    summary: dict[str, Any] = _json_safe({
        "environment": spec.name, "shard": shard, "shards": spec.oracle.shards, "paths": part.meta["paths"],
        "path": str(path), "timings": part.meta["timings"], "elapsed_s": time.perf_counter() - started,
    })
    return summary


def merge(env: str, shards: int, paths: int | None = None, run: str | None = None) -> dict[str, Any]:
    """Merge `env`'s shards of `run` into its dataset (the file training reads), then delete the shards.
    Run again after it succeeded, it finds the dataset of its run in place and changes nothing."""
    report("starting", 0.0, message=f"merging the dataset of {env}", force=True)
    settings = get_settings()
    catalog = Catalog(settings)
    spec = catalog.get(env)
    _same_shards(env, spec, shards)
    files = [shard_path(settings.data_dir, spec.name, i, shards, run) for i in range(shards)]
    target = catalog.dataset_path(spec.name)
    if run is not None and not any(f.exists() for f in files) and target.exists():
        data = load_dataset(target, spec)
        if data.meta.get("run") != run:
            raise ArtifactError(f"the shards of run {run} of {env!r} are gone, and the dataset is another run's")
    else:
        data = merge_shards(spec, [load_dataset(f, spec) for f in files])
        expected = paths or spec.oracle.paths
        if data.meta["paths"] != expected:
            raise ArtifactError(f"the shards of {env!r} hold {data.meta['paths']} paths, {expected} asked for")
        if run is not None:
            data.meta["run"] = run
        save_dataset(data, target)
        for f in files:
            f.unlink(missing_ok=True)
    report("done", 1.0, message=f"{data.meta['paths']} oracle paths", eta_s=0.0)
    summary: dict[str, Any] = _json_safe({
        "environment": spec.name, "paths": data.meta["paths"], "shards": shards,
        "path": str(catalog.dataset_path(spec.name)), "timings": data.meta["timings"], "meta": data.meta,
    })
    return summary


def train(env: str) -> dict[str, Any]:
    """Train `env`'s model on its dataset (generated first if missing) and make it the active version.

    The store moves ACTIVE only after the new checkpoint is completely written, so a failure at any
    point leaves the previous model active."""
    _set_threads()
    from oraclenet.learning.training import train as train_model

    started = time.perf_counter()
    report("starting", 0.0, message=f"training {env}", force=True)
    catalog = Catalog(get_settings())
    spec = catalog.get(env)
    path = catalog.dataset_path(spec.name)
    if path.exists():
        data = load_dataset(path, spec)
        train_start = 0.0
    else:  # a train job on its own makes the whole dataset in-process first
        graph = None
        if spec.oracle.kind == "grid":
            graph = cached_grid(spec, grid_path(catalog.settings.data_dir, spec.name))
        data = generate_dataset(spec, progress=as_progress_fn(0.0, DATASET_SHARE), graph=graph)
        save_dataset(data, path)
        train_start = DATASET_SHARE
    key = _train_key(spec, data)
    earlier = catalog.store.made_from(spec.name, "train_key", key)
    if earlier is not None:  # this job ran before (or one with the same inputs): nothing changes
        return _already(spec.name, earlier, "trained from these inputs", elapsed_s=time.perf_counter() - started)
    outcome = train_model(spec, data, progress=as_progress_fn(train_start, 1.0))
    report("saving", 0.999, message="saving the checkpoint", force=True)
    info = {**_job_info(), "dataset": data.meta, "train_key": key}
    version, new = catalog.store.save_once(spec.name, checkpoint.to_dict(spec, outcome, info), info, "train_key")
    if not new:  # another run of the same inputs saved first (a retry racing a run thought dead)
        return _already(spec.name, version, "trained from these inputs", elapsed_s=time.perf_counter() - started)
    metrics = {k: v for k, v in outcome.metrics.items() if k != "history"}
    summary = {
        "environment": spec.name,
        "version": version,
        "best_val_loss": metrics.get("best_val_loss"),
        "metrics": metrics,
        "dataset_generated": train_start > 0,
        "elapsed_s": time.perf_counter() - started,
    }
    report("done", 1.0, message=f"model {version}", eta_s=0.0)
    return _json_safe(summary)  # type: ignore[no-any-return]


def _train_key(spec: EnvironmentSpec, data: Dataset) -> str:
    """What a training's result depends on: the spec (its network, training settings and world) and
    the dataset's paths and validation split (not its record, whose timings differ from run to run).
    Equal keys, equal models: a second run makes no second model."""
    digest = hashlib.sha256(spec.spec_hash().encode())
    digest.update(np.ascontiguousarray(data.validation, dtype=np.bool_).tobytes())
    for path in data.paths:
        digest.update(np.ascontiguousarray(path, dtype=np.float64).tobytes())
    return digest.hexdigest()[:32]


def _already(env: str, version: str, how: str, **extra: Any) -> dict[str, Any]:
    """The summary of a training job whose model exists already: nothing changes."""
    report("done", 1.0, message=f"model {version} was already {how}", eta_s=0.0)
    return _json_safe({"environment": env, "version": version, "already_trained": True, **extra})  # type: ignore[no-any-return]


def _same_aggregation_shards(env: str, spec: EnvironmentSpec, shards: int) -> None:
    if spec.aggregation.shards != shards:
        raise ArtifactError(
            f"{env!r} now aggregates in {spec.aggregation.shards} shards, not the {shards} this job was queued for"
        )


def collect(env: str, round_: int, shard: int, shards: int, run: str | None = None) -> dict[str, Any]:
    """Data aggregation, round `round_`, shard `shard` of `shards`: the active model plans its share of
    the round's fresh queries, and the oracle labels the states where it went wrong."""
    _set_threads()
    from oraclenet.imitation import collect_shard

    report("starting", 0.0, message=f"aggregation round {round_}, shard {shard} of {env}", force=True)
    catalog = Catalog(get_settings())
    spec = catalog.get(env)
    _same_aggregation_shards(env, spec, shards)
    version = catalog.store.active_version(spec.name)
    model = checkpoint.load(catalog.store.active_path(spec.name), spec)
    graph = None
    if spec.oracle.kind == "grid":
        graph = cached_grid(spec, grid_path(catalog.settings.data_dir, spec.name))
    part = collect_shard(spec, model, round_, shard, graph=graph, progress=as_progress_fn(0.0, 1.0))
    part.meta["model_version"] = version
    path = aggregation_path(catalog.settings.data_dir, spec.name, round_, shard, shards, run)
    save_dataset(part, path)
    report("done", 1.0, message=f"{part.meta['paths']} labelled paths", eta_s=0.0)
    return _json_safe({"environment": spec.name, "round": round_, "shard": shard, "path": str(path),  # type: ignore[no-any-return]
                       "model_version": version, **{k: part.meta[k] for k in ("paths", "collection", "timings")}})


def finetune(env: str, round_: int, shards: int, run: str | None = None) -> dict[str, Any]:
    """Data aggregation, round `round_`: fine-tune the active model on the dataset and every round's
    labelled paths so far, with the round's figures in the new model's record. The new model becomes
    active only where it does no worse on the held-apart queries (`oraclenet.imitation.improves`)."""
    _set_threads()
    from oraclenet.imitation import finetune as finetune_model

    report("starting", 0.0, message=f"aggregation round {round_} of {env}: fine-tuning", force=True)
    catalog = Catalog(get_settings())
    spec = catalog.get(env)
    _same_aggregation_shards(env, spec, shards)
    data_dir = catalog.settings.data_dir
    version = catalog.store.active_version(spec.name)
    model = checkpoint.load(catalog.store.active_path(spec.name), spec)
    labelled = [
        load_dataset(aggregation_path(data_dir, spec.name, k, i, shards, run), spec)
        for k in range(1, round_ + 1)
        for i in range(shards)
    ]
    collected_by = {d.meta.get("model_version") for d in labelled if d.meta.get("round") == round_}
    if collected_by != {version}:
        raise ArtifactError(f"round {round_} of {env!r} was collected with {sorted(map(str, collected_by))}, "
                            f"but the active model is {version}: another job moved it")
    key = f"{version}:round-{round_}"
    earlier = catalog.store.made_from(spec.name, "finetune_key", key)
    if earlier is not None:  # this round ran before from this model: nothing changes
        return _already(spec.name, earlier, f"fine-tuned from {version}", round=round_, from_version=version)
    base = load_dataset(catalog.dataset_path(spec.name), spec)
    done = model.meta.get("aggregation") or []
    known = done[-1]["after"] if done and done[-1].get("round") == round_ - 1 else None  # this model's figures
    outcome, record = finetune_model(
        spec, model, base, labelled, round_, progress=as_progress_fn(0.0, 0.99), before=known
    )
    history = [*(model.meta.get("aggregation") or []), {**record, "from_version": version}]
    info = {**_job_info(), "dataset": base.meta, "aggregation": history, "finetune_key": key}
    report("saving", 0.999, message="saving the checkpoint", force=True)
    new, made = catalog.store.save_once(spec.name, checkpoint.to_dict(spec, outcome, info), info, "finetune_key",
                                        activate=record["kept"])
    if not made:
        return _already(spec.name, new, f"fine-tuned from {version}", round=round_, from_version=version)
    report("done", 1.0, message=f"model {new}" + ("" if record["kept"] else f", not made active: {record['kept_why']}"),
           eta_s=0.0)
    return _json_safe({"environment": spec.name, "round": round_, "version": new, "from_version": version,  # type: ignore[no-any-return]
                       "active": record["kept"], "why": record["kept_why"],
                       "before": record["before"], "after": record["after"]})


def benchmark(env: str, queries: int = 100) -> dict[str, Any]:
    """The Table I row of `env`'s active model over `queries` random queries (RRT* on the first 10)."""
    _set_threads()
    from oraclenet.environment import Environment
    from oraclenet.evaluation.runner import run_benchmark

    report("starting", 0.0, message=f"benchmark of {env}", force=True)
    catalog = Catalog(get_settings())
    spec = catalog.get(env)
    path = catalog.store.active_path(spec.name)  # ModelNotTrained if there is none
    model = checkpoint.load(path, spec)
    started = time.perf_counter()

    def progress(i: int, n: int) -> None:
        done = i / n
        elapsed = time.perf_counter() - started
        report("benchmark", min(done, 0.999), message=f"{i}/{n} queries", eta_s=elapsed / done * (1 - done))

    environment = Environment(spec, model)
    if spec.oracle.kind == "grid":  # the dataset's grid from disk, not a rebuild (a minute for a 4-link arm)
        environment.use_grid(cached_grid(spec, grid_path(catalog.settings.data_dir, spec.name), environment.checker))
    row, _ = run_benchmark(environment, queries, rrtstar_queries=min(10, queries), progress=progress)
    row["model_version"] = path.stem
    report("done", 1.0, message=f"{queries} queries", eta_s=0.0)
    return _json_safe(row)  # type: ignore[no-any-return]


def on_failure(job: Any, connection: Any, exc_type: Any, exc_value: Any, traceback: Any) -> None:
    """rq's failure callback for the grid, shard and merge jobs: once a job will not be retried, the
    jobs waiting on it (and theirs) are canceled with the cause, instead of waiting forever."""
    if job.should_retry:
        return
    from runtime.cancellation import end_dependents

    end_dependents(connection, job, f"a job it waited for failed ({exc_type.__name__}: {exc_value})")
