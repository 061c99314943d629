"""The paper's Tables I and II for one environment: plan time, success and path-length ratios of
OracleNet against A* (rewired) and RRT*, over random continuous queries, all in one run on one machine."""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oraclenet.environment import Environment
from oraclenet.evaluation.metrics import length_ratio, nontrivial, rate, speedup, times
from oraclenet.planners import PlanOptions, PlanResult

__all__ = ["machine", "random_queries", "run_benchmark"]

Array = NDArray[np.float64]


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return f"{cpu}, {cores} cores, Python {platform.python_version()}"


def random_queries(env: Environment, n: int, rng: np.random.Generator) -> list[tuple[Array, Array]]:
    """`n` pairs of valid continuous configurations, each pair distinct."""
    out: list[tuple[Array, Array]] = []
    space, checker = env.checker.space, env.checker
    while len(out) < n:
        s, g = space.sample(rng), space.sample(rng)
        if checker.is_valid(s) and checker.is_valid(g) and space.distance(s, g) > 1e-6:
            out.append((s, g))
    return out


def _succeeded(r: PlanResult) -> bool:
    return r.success


def run_benchmark(
    env: Environment,
    queries: int,
    rrtstar_queries: int | None = None,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
    astar_queries: int | None = None,
    tries: int = 3,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Returns the table row and the raw per-query records (for figures). RRT* and A* run on the first
    `rrtstar_queries` and `astar_queries` queries (None: all); an environment whose oracle is not a
    grid has no A*. OracleNet plans each query that needs the network `tries` times in all: first
    interleaved with the baselines, then in passes of its own (`nontrivial`'s `time_s` is the first of
    those, `time_s_interleaved` the first pass, `time_s_fastest` each query's fastest)."""
    rng = np.random.default_rng(seed)
    pairs = random_queries(env, queries, rng)
    n_rrt = queries if rrtstar_queries is None else min(queries, rrtstar_queries)
    n_astar = queries if astar_queries is None else min(queries, astar_queries)
    if env.spec.oracle.kind != "grid":
        n_astar = 0
    if n_astar:
        _ = env.grid  # built before timing: the grid is the A* planner's precomputed map, as in the paper
    oraclenet, rrtstar = env.planner("oraclenet"), env.planner("rrtstar")
    astar = env.planner("astar") if n_astar else None
    records: dict[str, list[PlanResult | None]] = {"oraclenet": [], "norepair": [], "astar": [], "rrtstar": []}
    # Untimed warm-up: a compiled kernel's first call in a process loads it from numba's cache (or
    # compiles it), which is no plan's time. Plans are seeded, so it changes none of the results.
    for s, g in pairs[:20]:
        if not oraclenet.plan(s, g, PlanOptions(seed=0)).stats.direct:
            break
    for i, (s, g) in enumerate(pairs):
        records["oraclenet"].append(oraclenet.plan(s, g, PlanOptions(seed=i)))
        records["norepair"].append(oraclenet.plan(s, g, PlanOptions(seed=i, repair=False, fallback=False)))
        # seeded as OracleNet's: the shortcuts after its rewiring draw at random, so an unseeded A* path
        # came out 1-2% longer or shorter from one run to the next (and the worst ratio with it)
        records["astar"].append(astar.plan(s, g, PlanOptions(seed=i)) if astar is not None and i < n_astar else None)
        records["rrtstar"].append(rrtstar.plan(s, g, PlanOptions(seed=i + 1)) if i < n_rrt else None)
        if progress is not None:
            progress(i + 1, queries)
    # In the first pass each plan follows the previous query's RRT* search (a second of it) and A*'s,
    # which leave the caches cold: on the 2D maps, a plan's median after RRT*'s search was 2.3-4.3x
    # that of OracleNet's own pass, and garbage collection no part of it (benchmarks/first_pass.md).
    # So the tail is timed again in passes of OracleNet's own; and as this host's cores are shared,
    # each query's fastest try shows what of it was other tenants' load. Plans are seeded: each try
    # plans as the first did.
    tried = {
        i: [r.timings["total_s"]] for i, r in enumerate(records["oraclenet"]) if r is not None and not r.stats.direct
    }
    for _ in range(tries - 1):
        for i, spent in tried.items():
            spent.append(oraclenet.plan(*pairs[i], PlanOptions(seed=i)).timings["total_s"])

    on = records["oraclenet"]
    ok = [r for r in on if r is not None and r.success]

    row: dict[str, Any] = {
        "environment": env.spec.name,
        "robot": env.spec.robot.kind,
        "dof": env.spec.dof,
        "spec_hash": env.spec.spec_hash(),
        "queries": queries,
        "rrtstar_queries": n_rrt,
        "astar_queries": n_astar,
        # Over all queries, the direct ones (no network step) included:
        "success_rate": rate(on, _succeeded, queries),
        "neural_success_rate": rate(on, lambda r: r.stats.neural_success, queries),
        "no_repair_success_rate": rate(records["norepair"], _succeeded, queries),
        "fallback_rate": rate(on, lambda r: r.stats.fallback, queries),
        "astar_success_rate": rate(records["astar"], _succeeded, n_astar) if n_astar else None,
        "rrtstar_success_rate": rate(records["rrtstar"], _succeeded, max(1, n_rrt)),
        "time_s": {name: times(records[name]) for name in ("oraclenet", "astar", "rrtstar")},
        "length_ratio": {name: length_ratio(on, records[name]) for name in ("astar", "rrtstar")},
        "astar_speedup": speedup(on, records["astar"]),
        # Apart: the share one straight motion solved, and the figures over the queries that need the network.
        "direct_rate": rate(on, lambda r: r.stats.direct, queries),
        "nontrivial": nontrivial(on, records["norepair"], list(tried.values()) if tries > 1 else ()),
        "repairs_mean": float(np.mean([r.stats.repairs for r in ok])) if ok else None,
        "steps_mean": float(np.mean([r.stats.steps for r in ok])) if ok else None,
        "collision_checks_mean": float(np.mean([r.stats.collision_checks for r in ok])) if ok else None,
        "network": {**env.model.network.model_dump(mode="json"), "dof": env.model.dof} if env.model else None,
        "offline": _offline(env),
        "rrtstar_budget_s": env.spec.planner.rrtstar_time_s,
        "machine": machine(),
        "date": time.strftime("%Y-%m-%d"),
    }
    return row, {"pairs": pairs, "records": records}


def _offline(env: Environment) -> dict[str, Any] | None:
    """What the model cost to make: dataset stages and training, as its checkpoint recorded them."""
    if env.model is None:
        return None
    dataset = env.model.meta.get("dataset") or {}
    m = env.model.metrics
    return {
        "dataset_paths": dataset.get("paths"),
        "dataset_timings_s": dataset.get("timings"),
        "train_time_s": m.get("train_time_s"),
        "epochs_run": m.get("epochs_run"),
        "best_val_loss": m.get("best_val_loss"),
        "stopped": m.get("stopped"),
        "threads": m.get("threads"),
        "command": env.model.meta.get("command"),
        "code": env.model.meta.get("code"),
    }
