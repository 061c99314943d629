"""How much the OMPL oracle's training paths of one query differ from run to run, and how the shortest
of several runs (`oracle.ompl_tries`) settles them.

    python benchmarks/oracle_consistency.py panda_shelf --queries 60 --tries 1 2 4 8

For each of `--queries` random queries that no straight motion solves, the oracle labels the query
twice, independently (two seeds), with each number of tries, exactly as a dataset path or an
aggregation label is made (`label_paths`: the shortest of that many simplified RRT-Connect runs, then
shortened and resampled as the spec asks). Reported per number of tries: the mean label length, how
far the two labels' lengths are apart (larger over smaller: the median, and the share of queries
over 1.1), and the cosine between their first steps, which is what the network learns from the start
state. Also the spread (longest over shortest) of six single runs. A network taught two paths of one
query 25% apart in length learns neither; the grid oracles' labels (A*) are the same every time.
Writes benchmarks/oracle_consistency.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oraclenet import atomic
from oraclenet.cli import load_environment
from oraclenet.evaluation import machine
from oraclenet.imitation import nontrivial_queries
from oraclenet.oracle.labelling import label_paths
from oraclenet.threads import limit_blas_threads

OUT = Path(__file__).resolve().parent
Array = NDArray[np.float64]


def measure(name: str, queries: int, tries: list[int]) -> dict[str, Any]:
    env = load_environment(name, "models")
    checker, space = env.checker, env.checker.space
    if env.spec.oracle.kind != "ompl":
        raise SystemExit(f"{name}'s oracle is {env.spec.oracle.kind}: its labels do not change from run to run")
    pairs = nontrivial_queries(checker, queries, np.random.default_rng(99))

    def length(p: Array) -> float:
        return float(space.distance(p[:-1], p[1:]).sum())

    singles = [label_paths(env.spec, checker, pairs, rng=np.random.default_rng(100 + k)) for k in range(6)]
    spreads = []
    for k in range(len(pairs)):
        lengths = [length(path) for path in (run[k] for run in singles) if path is not None]
        if len(lengths) >= 2:
            spreads.append(max(lengths) / min(lengths))
    spread = np.array(spreads)
    rows = []
    for n in tries:
        spec = env.spec.model_copy(update={"oracle": env.spec.oracle.model_copy(update={"ompl_tries": n})})
        began = time.perf_counter()
        a, b = (label_paths(spec, checker, pairs, rng=np.random.default_rng(seed)) for seed in (1, 2))
        took = (time.perf_counter() - began) / (2 * len(pairs))
        apart, cosines, lengths = [], [], []
        for p, q in zip(a, b):
            if p is None or q is None:
                continue
            lp, lq = length(p), length(q)
            apart.append(max(lp, lq) / min(lp, lq))
            lengths.append((lp + lq) / 2)
            u, v = space.difference(p[0], p[1]), space.difference(q[0], q[1])
            cosines.append(float(u @ v / (np.linalg.norm(u) * np.linalg.norm(v))))
        ratio, cos = np.array(apart), np.array(cosines)
        rows.append({
            "tries": n, "labelled": len(ratio), "mean_length": float(np.mean(lengths)),
            "apart_median": float(np.median(ratio)), "apart_over_1_1": float((ratio > 1.1).mean()),
            "first_step_cosine_mean": float(cos.mean()), "first_step_cosine_below_0_9": float((cos < 0.9).mean()),
            "seconds_a_label": took,
        })
        print(json.dumps(rows[-1]), flush=True)
    return {"environment": name, "queries": len(pairs), "single_run_spread_median": float(np.median(spread)),
            "single_run_spread_over_1_1": float((spread > 1.1).mean()), "rows": rows}


def markdown(record: dict[str, Any], command: str) -> str:
    lines = [
        "# The OMPL oracle's labels of one query, run to run",
        "",
        f"`{command}` on {record['machine']}. Each query labelled twice, independently, with each number of",
        "tries (the shortest of that many simplified RRT-Connect runs, then shortened and resampled as the",
        "dataset's paths are). `apart`: the larger label length over the smaller; `first-step cosine`:",
        "between the two labels' first steps, what the network learns at the start state.",
        "",
    ]
    for env in record["environments"]:
        lines += [
            f"**{env['environment']}**, {env['queries']} queries: six single runs' lengths spread (longest over "
            f"shortest) by {env['single_run_spread_median']:.3f} on the median query, by more than 1.1 on "
            f"{env['single_run_spread_over_1_1']:.0%} of them.",
            "",
            "| tries | mean label length | apart: median | apart > 1.1 | first-step cosine: mean | below 0.9 | "
            "ms a label |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in env["rows"]:
            lines.append(
                f"| {r['tries']} | {r['mean_length']:.3f} | {r['apart_median']:.3f} | {r['apart_over_1_1']:.0%} | "
                f"{r['first_step_cosine_mean']:.3f} | {r['first_step_cosine_below_0_9']:.0%} | "
                f"{r['seconds_a_label'] * 1e3:.0f} |"
            )
        lines.append("")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=60)
    parser.add_argument("--tries", type=int, nargs="+", default=[1, 2, 4, 8])
    args = parser.parse_args()
    limit_blas_threads(1)
    command = "python benchmarks/oracle_consistency.py " + " ".join(sys.argv[1:])
    record = {"command": command, "machine": machine(),
              "environments": [measure(name, args.queries, args.tries) for name in args.envs]}
    atomic.write_text(OUT / "oracle_consistency.json", json.dumps(record, indent=2) + "\n")
    atomic.write_text(OUT / "oracle_consistency.md", markdown(record, command))


if __name__ == "__main__":
    main()
