"""Whether a seeded plan is the same on a loaded machine: every query planned in a fresh process on a
quiet machine, then again in another while busy loops keep every core loaded, and the paths compared.

    python benchmarks/determinism.py simple1 difficult3 arm4 arm6 panda_shelf --queries 200 --clocks none 0.02

A plan draws its repairs and shortcuts from its seed, so only a clock can make two plans of one seeded
query differ: a budget of time that a slow machine runs out of sooner. `--clocks` runs the whole
comparison once per shortcut clock (`planner.shortcut_time_s`; `none`: the shortcuts' tries bound them,
the default since 2026-12-24, and 0.02 the 20 ms clock before). No request names a deadline here, so
each plan has its environment's default one (seconds), which none comes near. Writes
benchmarks/determinism.{json,md}.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet import atomic
from oraclenet.cli import load_environment
from oraclenet.environment import Environment
from oraclenet.evaluation import machine, random_queries
from oraclenet.planners import PlanOptions
from oraclenet.threads import limit_blas_threads

OUT = Path(__file__).resolve().parent
PLANNERS = ("oraclenet", "rrtconnect")


def plan_all(envs: list[str], queries: int, clock: float | None) -> dict[str, Any]:
    """Every planner's plan of each environment's first `queries` non-trivial queries, seeded by their
    index: a hash of each path, its length and its time."""
    out: dict[str, Any] = {}
    for name in envs:
        env = load_environment(name, "models")
        if clock is not None:  # the spec as shipped but for the clock, which shaped no model
            planner_settings = env.spec.planner.model_copy(update={"shortcut_time_s": clock})
            env = Environment(env.spec.model_copy(update={"planner": planner_settings}), env.model)
        pairs = [(s, g) for s, g in random_queries(env, 4 * queries, np.random.default_rng(0))
                 if not env.checker.motion_is_free(s, g)][:queries]
        for planner_name in PLANNERS:
            planner = env.planner(planner_name)
            planner.plan(*pairs[0], PlanOptions(seed=0))  # the first plan loads compiled code from the cache
            rows = []
            for i, (s, g) in enumerate(pairs):
                began = time.perf_counter()
                r = planner.plan(s, g, PlanOptions(seed=i))
                took = time.perf_counter() - began
                rows.append([hashlib.sha256(np.round(r.path, 12).tobytes()).hexdigest()[:16], r.length, took])
            out[f"{name}/{planner_name}"] = rows
    return out


def _run(envs: list[str], queries: int, clock: float | None, burners: int) -> dict[str, Any]:
    """`plan_all` in a fresh process, with `burners` busy loops beside it."""
    loops = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(burners)]
    try:
        cmd = [sys.executable, __file__, "--worker", *envs, "--queries", str(queries)]
        if clock is not None:
            cmd += ["--clock", str(clock)]
        done = subprocess.run(cmd, check=True, capture_output=True, text=True, env={**os.environ})
    finally:
        for loop in loops:
            loop.kill()
            loop.wait()
    result: dict[str, Any] = json.loads(done.stdout)
    return result


def _ms(times: list[float]) -> dict[str, float]:
    t = np.array(times) * 1e3
    return {"median": float(np.median(t)), "p99": float(np.percentile(t, 99)), "max": float(t.max())}


def compare(quiet: dict[str, Any], loaded: dict[str, Any]) -> list[dict[str, Any]]:
    rows = []
    for key, a in quiet.items():
        b = loaded[key]
        differ = [i for i, (x, y) in enumerate(zip(a, b)) if x[0] != y[0]]
        change = [y[1] / x[1] - 1 for x, y in zip(a, b) if x[0] != y[0]]
        rows.append({
            "plans": key, "queries": len(a), "differ": len(differ), "first_differing": differ[:10],
            "length_change": {"min": min(change), "max": max(change)} if change else None,
            "quiet_ms": _ms([x[2] for x in a]), "loaded_ms": _ms([y[2] for y in b]),
        })
    return rows


def _clock(text: str) -> float | None:
    return None if text == "none" else float(text)


def markdown(report: dict[str, Any]) -> str:
    head = (
        "# Seeded plans on a quiet and on a loaded machine\n\n"
        f"`{report['command']}` on {report['machine']}. Each environment's first {report['queries']} "
        "non-trivial queries (random valid pairs that no straight motion joins, seed 0), each planned "
        "with its index as seed, in a fresh process on a quiet machine, then in another while "
        f"{report['burners']} busy loops kept the cores loaded; a plan *differs* where its path does. "
        "The shortcut clock is `planner.shortcut_time_s` (none: the tries alone bound the shortcuts). "
        "Times are median / p99 / max ms a plan.\n\n"
    )
    cols = ["shortcut clock", "plans", "queries", "differ", "length change where they differ",
            "quiet: median / p99 / max", "loaded: median / p99 / max"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for run in report["runs"]:
        clock = "none" if run["clock"] is None else f"{run['clock'] * 1e3:g} ms"
        for r in run["rows"]:
            change = r["length_change"]
            lines.append("| " + " | ".join([
                clock, r["plans"], str(r["queries"]), str(r["differ"]),
                "–" if change is None else f"{change['min'] * 100:+.3f}% to {change['max'] * 100:+.3f}%",
                " / ".join(f"{r['quiet_ms'][k]:.2f}" for k in ("median", "p99", "max")),
                " / ".join(f"{r['loaded_ms'][k]:.2f}" for k in ("median", "p99", "max")),
            ]) + " |")
    return head + "\n".join(lines) + "\n"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("envs", nargs="+")
    p.add_argument("--queries", type=int, default=200)
    p.add_argument("--burners", type=int, default=os.cpu_count() or 2, help="busy loops of the loaded run")
    p.add_argument("--clocks", nargs="+", default=["none"], help="shortcut clocks to compare (s, or none)")
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--clock", type=float, default=None, help=argparse.SUPPRESS)
    args = p.parse_args()
    limit_blas_threads()
    if args.worker:
        json.dump(plan_all(args.envs, args.queries, args.clock), sys.stdout)
        return 0
    runs = []
    for text in args.clocks:
        clock = _clock(text)
        quiet = _run(args.envs, args.queries, clock, 0)
        loaded = _run(args.envs, args.queries, clock, args.burners)
        runs.append({"clock": clock, "rows": compare(quiet, loaded)})
    report = {"command": "python benchmarks/determinism.py " + " ".join(sys.argv[1:]), "machine": machine(),
              "queries": args.queries, "burners": args.burners, "runs": runs}
    atomic.write_text(OUT / "determinism.json", json.dumps(report, indent=2) + "\n")
    atomic.write_text(OUT / "determinism.md", markdown(report))
    print(markdown(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
