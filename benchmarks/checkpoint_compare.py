"""Two checkpoints of one built-in environment side by side, before one replaces the other: on the same
fresh non-trivial query sets, fallback off, each query planned by both in turn (one process, one plan at
a time), with and without repair. Several sets, because a few hundred queries of a hard environment
disagree with each other by more than two models do.

    python benchmarks/checkpoint_compare.py panda_shelf models/panda_shelf/A.pt CANDIDATE.pt \\
        --sets 21:100 777:600 4242:600 9001:2000 --name panda_candidate

Writes benchmarks/NAME.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet import atomic
from oraclenet.builtins import builtin_spec
from oraclenet.evaluation import machine, measure_alone
from oraclenet.evaluation.metrics import nontrivial
from oraclenet.imitation import nontrivial_queries
from oraclenet.learning import checkpoint
from oraclenet.planners import OracleNetPlanner, PlanOptions, PlanResult
from oraclenet.robots import collision_checker

OUT = Path(__file__).resolve().parent


def subsets(plans: dict[str, list[PlanResult]], sizes: tuple[int, ...], draws: int = 4000) -> dict[str, Any]:
    """How far a smaller query set's repaired share strays: of `draws` sets of each size drawn from these
    plans (with replacement, a bootstrap), each model's standard deviation (points) and how often
    "after" repairs less than "before"."""
    counts = {label: np.array([(p.stats.repairs, p.stats.proposals) for p in ps], dtype=float)
              for label, ps in plans.items()}
    rng = np.random.default_rng(0)
    out = {}
    for size in sizes:
        shares: dict[str, list[float]] = {label: [] for label in counts}
        for _ in range(draws):
            pick = rng.integers(0, len(plans["before"]), size)
            for label, c in counts.items():
                shares[label].append(c[pick, 0].sum() / max(c[pick, 1].sum(), 1.0))
        after_less = np.mean(np.array(shares["after"]) < np.array(shares["before"]))
        out[str(size)] = {"sd_points": {k: float(np.std(v) * 100) for k, v in shares.items()},
                          "after_repairs_less": float(after_less)}
    return out


def compare(env: str, paths: dict[str, Path], sets: list[tuple[int, int]]) -> list[dict[str, Any]]:
    """Each (seed, count) set's figures for each labelled checkpoint; the last set's also how sets of
    200, 488 (Table II's non-trivial share of 1,000) and 1,000 of its queries would stray (`subsets`)."""
    spec = builtin_spec(env)
    checker = collision_checker(spec)
    planners = {label: OracleNetPlanner(checkpoint.load(p, spec).policy(), checker, spec.planner)
                for label, p in paths.items()}
    rows = []
    for seed, count in sets:
        queries = nontrivial_queries(checker, count, np.random.default_rng(seed))
        plans: dict[str, dict[bool, list[PlanResult]]] = {label: {True: [], False: []} for label in planners}
        for i, (s, g) in enumerate(queries):  # taking turns: a busy spell hits both
            for label, planner in planners.items():
                for repair in (True, False):
                    plans[label][repair].append(planner.plan(s, g, PlanOptions(seed=i, fallback=False, repair=repair,
                                                                                      other_routes=False)))
        for label in planners:
            figures = nontrivial(plans[label][True], plans[label][False])
            t_ms = np.array([p.timings["total_s"] * 1e3 for p in plans[label][True]])
            rows.append({"seed": seed, "queries": len(queries), "model": label, **figures,
                         "time_ms": {"median": float(np.median(t_ms)), "p99": float(np.percentile(t_ms, 99)),
                                     "max": float(t_ms.max())}})
    rows[-1]["subsets"] = subsets({label: plans[label][True] for label in planners}, (200, 488, 1000))
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env")
    parser.add_argument("before", type=Path, help="the checkpoint in use")
    parser.add_argument("after", type=Path, help="the candidate")
    parser.add_argument("--sets", nargs="+", default=["21:100", "777:600"], help="SEED:QUERIES of each query set")
    parser.add_argument("--name", required=True, help="the output files' stem, in benchmarks/")
    args = parser.parse_args()
    measure_alone()  # as the service's processes
    sets = [(int(a), int(b)) for a, b in (s.split(":") for s in args.sets)]
    rows = compare(args.env, {"before": args.before, "after": args.after}, sets)
    command = "python benchmarks/checkpoint_compare.py " + " ".join(sys.argv[1:])
    result = {"environment": args.env, "before": str(args.before), "after": str(args.after), "machine": machine(),
              "command": command, "rows": rows}
    atomic.write_text(OUT / f"{args.name}.json", json.dumps(result, indent=2) + "\n")
    lines = [f"# {args.env}: two checkpoints side by side", "",
             f"`{command}` on {result['machine']}: fallback off, each query planned by both in turn.", "",
             f"- before: `{args.before}`", f"- after: `{args.after}`", "",
             "| query set (seed) | non-trivial queries | model | no-repair success | repaired share | neural success "
             "| median / p99 / max (ms) |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        t = r["time_ms"]
        lines.append(f"| {r['seed']} | {r['queries']} | {r['model']} | {r['no_repair_success_rate']:.1%} | "
                     f"{r['repaired_step_share']:.2%} | {r['neural_success_rate']:.1%} | "
                     f"{t['median']:.1f} / {t['p99']:.1f} / {t['max']:.1f} |")
    lines += ["", f"Sets of fewer of the last set's {rows[-1]['queries']} queries (a bootstrap of 4,000 draws a size):",
              "", "| queries | repaired share's standard deviation, before / after (points) "
              "| sets where after repairs less |", "|---|---|---|"]
    for size, f in rows[-1]["subsets"].items():
        lines.append(f"| {size} | {f['sd_points']['before']:.2f} / {f['sd_points']['after']:.2f} | "
                     f"{f['after_repairs_less']:.1%} |")
    atomic.write_text(OUT / f"{args.name}.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
