"""What the Tables' first pass does to OracleNet's tail: there each plan follows the previous query's
A* plan and, on the first `rrtstar_queries` queries, RRT*'s second-long search. The same queries are
then planned in passes of OracleNet's own, one plan after another, as the service runs them.

    python benchmarks/first_pass.py simple1 simple4 difficult1 difficult3 --queries 1000 --rrtstar-queries 100

Queries, seeds and the interleaving are `oraclenet benchmark`'s (`run_benchmark`), over the queries no
straight motion joins. A `gc.callbacks` hook adds up the garbage collections that ran inside each timed
plan, to tell collections apart from cold caches. Writes benchmarks/first_pass.{json,md}.
"""

from __future__ import annotations

import argparse
import gc
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet import atomic
from oraclenet.cli import load_environment
from oraclenet.evaluation import machine, random_queries
from oraclenet.oracle.grid import cached_grid, grid_path
from oraclenet.planners import PlanOptions
from oraclenet.threads import limit_blas_threads

OUT = Path(__file__).resolve().parent


class Collections:
    """Seconds of garbage collection between two instants, from `gc.callbacks`."""

    def __init__(self) -> None:
        self.spans: list[tuple[float, float]] = []
        self._start = 0.0
        gc.callbacks.append(self._hook)

    def _hook(self, phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            self._start = time.perf_counter()
        else:
            self.spans.append((self._start, time.perf_counter()))

    def within(self, a: float, b: float) -> float:
        return sum(e - s for s, e in self.spans if s >= a and e <= b)


def _tail(t: list[float]) -> dict[str, float]:
    a = np.array(t)
    p99 = float(np.percentile(a, 99))
    return {"n": len(a), "median": float(np.median(a)), "p99": p99, "max": float(a.max()),
            "max_over_p99": float(a.max() / p99)}


def measure(name: str, queries: int, rrtstar_queries: int, data_dir: str) -> dict[str, Any]:
    env = load_environment(name, "models")
    env.use_grid(cached_grid(env.spec, grid_path(data_dir, env.spec.name), env.checker))
    pairs = random_queries(env, queries, np.random.default_rng(0))
    oraclenet, astar, rrtstar = env.planner("oraclenet"), env.planner("astar"), env.planner("rrtstar")
    for s, g in pairs[:20]:  # the runner's warm-up
        if not oraclenet.plan(s, g, PlanOptions(seed=0)).stats.direct:
            break
    gcs = Collections()
    first: dict[str, list[float]] = {"after RRT* and A*": [], "after A* alone": []}
    gc_s, needs = 0.0, []
    for i, (s, g) in enumerate(pairs):
        a = time.perf_counter()
        r = oraclenet.plan(s, g, PlanOptions(seed=i))
        b = time.perf_counter()
        if not r.stats.direct:
            needs.append(i)
            gc_s += gcs.within(a, b)
            # query i's plan follows query i-1's baselines: RRT* ran on the first rrtstar_queries queries
            first["after RRT* and A*" if 0 < i <= rrtstar_queries else "after A* alone"].append(r.timings["total_s"])
        oraclenet.plan(s, g, PlanOptions(seed=i, repair=False, fallback=False))
        astar.plan(s, g, PlanOptions(seed=i))
        if i < rrtstar_queries:
            rrtstar.plan(s, g, PlanOptions(seed=i + 1))
    own: list[list[float]] = [[], []]
    own_gc = 0.0
    for run in own:
        for i in needs:
            a = time.perf_counter()
            run.append(oraclenet.plan(*pairs[i], PlanOptions(seed=i)).timings["total_s"])
            own_gc += gcs.within(a, time.perf_counter())
    interleaved = first["after RRT* and A*"] + first["after A* alone"]
    return {
        "environment": name, "queries": queries, "rrtstar_queries": rrtstar_queries, "nontrivial": len(needs),
        "first_pass": _tail(interleaved),
        **{k: _tail(v) for k, v in first.items() if v},
        "own_pass_1": _tail(own[0]), "own_pass_2": _tail(own[1]),
        "gc_s_in_first_pass_plans": gc_s, "gc_s_in_own_pass_plans": own_gc,
    }


def _ms(t: dict[str, float]) -> str:
    return f"{t['median'] * 1e3:.2f} / {t['p99'] * 1e3:.2f} / {t['max'] * 1e3:.2f} ({t['max_over_p99']:.1f} ×)"


def markdown(rows: list[dict[str, Any]], command: str) -> str:
    head = (
        "# The Tables' first pass against OracleNet's own\n\n"
        f"`{command}` on {machine()}, one process. Over the queries no straight motion joins; times are "
        "median / p99 / max ms (max ÷ p99). In the Tables' first pass each OracleNet plan follows the "
        "previous query's A* plan and, on the first `rrtstar_queries`, RRT*'s one-second search; OracleNet's "
        "own passes plan the same queries (same seeds, same plans) one after another. `gc` is the garbage "
        "collection that ran inside the timed plans, summed.\n\n"
    )
    cols = ["env", "queries", "first pass", "… after RRT* and A*", "… after A* alone", "own pass", "own pass again",
            "gc in first / own passes (ms)"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        lines.append("| " + " | ".join([
            r["environment"], str(r["nontrivial"]), _ms(r["first_pass"]),
            f"{_ms(r['after RRT* and A*'])}, n={r['after RRT* and A*']['n']}" if "after RRT* and A*" in r else "–",
            _ms(r["after A* alone"]), _ms(r["own_pass_1"]), _ms(r["own_pass_2"]),
            f"{r['gc_s_in_first_pass_plans'] * 1e3:.1f} / {r['gc_s_in_own_pass_plans'] * 1e3:.1f}",
        ]) + " |")
    return head + "\n".join(lines) + "\n"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("envs", nargs="+")
    p.add_argument("--queries", type=int, default=1000)
    p.add_argument("--rrtstar-queries", type=int, default=100)
    p.add_argument("--data-dir", default="data", help="where the grids are kept (built when missing)")
    args = p.parse_args()
    limit_blas_threads()
    rows = [measure(e, args.queries, args.rrtstar_queries, args.data_dir) for e in args.envs]
    command = "python benchmarks/first_pass.py " + " ".join(sys.argv[1:])
    atomic.write_text(OUT / "first_pass.json", json.dumps({"command": command, "rows": rows}, indent=2) + "\n")
    atomic.write_text(OUT / "first_pass.md", markdown(rows, command))
    print(markdown(rows, command))
    return 0


if __name__ == "__main__":
    sys.exit(main())
