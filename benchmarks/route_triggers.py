"""Which plans should try the other routes: the length trigger against triggers that look at repairs.

The trigger `PlannerSettings.other_routes_above` uses (the polished path over a threshold times the
straight distance) against triggers that also look at the bidirectional rollout's repairs, by the
share of the routes' length gain each keeps for the share of plans it sends to them.

    python benchmarks/route_triggers.py arm3 arm4 arm6 --queries 1000

Each non-trivial query (Table I / II's, `random_queries` seed 0) is planned twice with the same seed:
the bidirectional rollout alone, and with the other routes tried whatever its length
(`other_routes_above: 1.0`). A query's *gain* is how much shorter the second path is; a trigger
*keeps* the gain of the queries it would send to the routes. A trigger worth having keeps more gain
for the plans it sends than the length threshold does at the same share. Writes
benchmarks/route_triggers.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.cli import load_environment
from oraclenet.evaluation import command_line, machine, measure_alone, write_records
from oraclenet.evaluation.runner import random_queries
from oraclenet.planners import OracleNetPlanner, PlanOptions

OUT = Path(__file__).resolve().parent
THRESHOLDS = (1.05, 1.1, 1.15, 1.2, 1.3)


def _triggers(ratio: np.ndarray, repairs: np.ndarray) -> dict[str, np.ndarray]:
    """Each trigger's choice of queries, by the bidirectional path's length over the straight distance
    and its rollout's repairs."""
    out = {f"length > {t:g} × straight": ratio > t for t in THRESHOLDS}
    out["repaired"] = repairs > 0
    for t in (1.1, 1.2, 1.3):
        out[f"length > {t:g} × straight, or repaired"] = (ratio > t) | (repairs > 0)
    for t in (1.05, 1.1):
        out[f"length > {t:g} × straight, and repaired"] = (ratio > t) & (repairs > 0)
    return out


def measure(name: str, queries: int) -> dict[str, Any]:
    env = load_environment(name, "models")
    base = env.planner("oraclenet")
    assert isinstance(base, OracleNetPlanner)
    every = OracleNetPlanner(base.policy, env.checker, env.spec.planner.model_copy(update={"other_routes_above": 1.0}))
    space = env.checker.space
    ratio, repairs, alone, routed = [], [], [], []
    for i, (s, g) in enumerate(random_queries(env, queries, np.random.default_rng(0))):
        first = base.plan(s, g, PlanOptions(seed=i, other_routes=False))
        if first.stats.direct or not first.success:
            continue
        second = every.plan(s, g, PlanOptions(seed=i, other_routes=True))
        ratio.append(first.length / space.distance(s, g))
        repairs.append(first.stats.repairs)
        alone.append(first.length)
        routed.append(second.length if second.success else first.length)
    gain = np.maximum(0.0, np.array(alone) - np.array(routed))
    total = float(gain.sum())
    rows = [{"trigger": label, "tried": float(mask.mean()),
             "gain_kept": float(gain[mask].sum() / total) if total > 0 else 1.0}
            for label, mask in _triggers(np.array(ratio), np.array(repairs)).items()]
    return {"environment": name, "queries": queries, "nontrivial": len(gain), "gain_total": total,
            "gaining": int((gain > 1e-3 * np.array(alone)).sum()), "rows": rows}


def markdown(results: list[dict[str, Any]], command: str) -> str:
    lines = [
        "# Which plans try the other routes: the length trigger against the repairs",
        "",
        f"`{command}` on {machine()}: Table I / II's queries less the direct ones, each planned with the",
        "bidirectional rollout alone and with the other routes tried whatever its length (same seed).",
        "*Tried*: the plans a trigger sends to the routes; *gain kept*: the share of the routes' total",
        "length gain those plans hold. `length > t × straight` is `other_routes_above: t`.",
        "",
        "| env | non-trivial | paths the routes shorten by > 0.1% | trigger | tried | gain kept |",
        "|---|---|---|---|---|---|",
    ]
    for res in results:
        for r in res["rows"]:
            lines.append(f"| {res['environment']} | {res['nontrivial']} | {res['gaining']} | {r['trigger']} "
                         f"| {r['tried']:.1%} | {r['gain_kept']:.1%} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=1000)
    parser.add_argument("--out", default=str(OUT / "route_triggers"))
    args = parser.parse_args()
    measure_alone()
    results = []
    for name in args.envs:
        results.append(measure(name, args.queries))
        print(json.dumps(results[-1]), file=sys.stderr)
    command = command_line(__file__)
    write_records(args.out, command, {"results": results}, markdown(results, command))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
