"""How many steps one compiled advance call may run (`oraclenet.planners.rollout.ADVANCE_STEPS`),
swept in one process: the same non-trivial queries planned one by one and as one batch, the settings
taking turns, each setting's fastest turn kept (the machine's busy spells hit every setting alike).

    python benchmarks/advance_steps.py simple1 difficult3 arm4 arm6 --queries 200 --turns 4

Plans must come out the same whatever the setting: the advance decides every step as the rollout's
own calls would, and the setting only says how often Python takes over between its calls. Writes
benchmarks/advance_steps.{json,md}.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.cli import load_environment
from oraclenet.evaluation import machine, measure_alone, write_records
from oraclenet.imitation import nontrivial_queries
from oraclenet.planners import PlanOptions, PlanResult

OUT = Path(__file__).resolve().parent
# by name: the package re-exports a function so named
rollout: Any = importlib.import_module("oraclenet.planners.rollout")
SETTINGS = (16, 32, 64)


def measure(name: str, queries: int, turns: int) -> dict[str, Any]:
    env = load_environment(name, "models")
    planner = env.planner("oraclenet")
    pairs = nontrivial_queries(env.checker, queries, np.random.default_rng(1))
    for i, (s, g) in enumerate(pairs[:20]):  # kernels loaded, caches warm
        planner.plan(s, g, PlanOptions(seed=i))
    median: dict[int, list[float]] = {k: [] for k in SETTINGS}
    batch: dict[int, list[float]] = {k: [] for k in SETTINGS}
    paths: dict[int, list[Any]] = {}
    default = rollout.ADVANCE_STEPS
    try:
        for _ in range(turns):
            for k in SETTINGS:
                rollout.ADVANCE_STEPS = k
                took, found = [], []
                for i, (s, g) in enumerate(pairs):
                    t0 = time.perf_counter()
                    found.append(planner.plan(s, g, PlanOptions(seed=i)).path)
                    took.append(time.perf_counter() - t0)
                median[k].append(float(np.median(took)))
                paths.setdefault(k, found)
                t0 = time.perf_counter()
                planned = planner.plan_many(pairs, PlanOptions(), seeds=list(range(len(pairs))))
                batch[k].append(len(pairs) / (time.perf_counter() - t0))
                assert all(isinstance(r, PlanResult) and r.success for r in planned)
    finally:
        rollout.ADVANCE_STEPS = default
    same = {k: all(np.array_equal(a, b) for a, b in zip(paths[SETTINGS[0]], paths[k])) for k in SETTINGS}
    return {
        "environment": name, "queries": len(pairs), "turns": turns,
        "median_ms": {str(k): 1e3 * min(v) for k, v in median.items()},
        "batch_plans_per_s": {str(k): max(v) for k, v in batch.items()},
        "same_paths": {str(k): v for k, v in same.items()},
    }


def markdown(results: list[dict[str, Any]], command: str) -> str:
    head = " / ".join(str(k) for k in SETTINGS) + " steps"
    lines = [
        "# Steps a compiled advance call may run",
        "",
        f"`{command}` on {machine()}: one process, the settings taking turns on the same non-trivial queries;",
        "each setting's fastest turn. One by one: the median plan (ms); batch: all the queries in one",
        "`plan_many` (plans/s). `same`: every plan's path equal to the first setting's.",
        "",
        f"| env | median, one by one (ms): {head} | batch (plans/s): {head} | same paths |",
        "|---|---|---|---|",
    ]
    for r in results:
        one = " / ".join(f"{r['median_ms'][str(k)]:.3f}" for k in SETTINGS)
        many = " / ".join(f"{r['batch_plans_per_s'][str(k)]:.0f}" for k in SETTINGS)
        lines.append(f"| {r['environment']} | {one} | {many} | {all(r['same_paths'].values())} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=200)
    parser.add_argument("--turns", type=int, default=4)
    args = parser.parse_args()
    measure_alone()
    results = []
    for name in args.envs:
        results.append(measure(name, args.queries, args.turns))
        print(json.dumps(results[-1]), file=sys.stderr, flush=True)
    command = "python benchmarks/advance_steps.py " + " ".join(sys.argv[1:])
    write_records(OUT / "advance_steps", command, {"results": results}, markdown(results, command))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
