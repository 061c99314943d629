"""Fixed time: OracleNet against RRT-Connect as users get it (OMPL's RRT-Connect, OMPL's path simplifier,
then the same rewiring and shortcuts), on the same random valid queries that no straight motion solves,
in one process on the same collision checker, each planner in passes of its own taking turns (and one
pass interleaved query by query, beside); then the same queries as one batch (`plan_many`), and under
deadlines.

    python benchmarks/fixed_time.py simple1 difficult1 difficult3 arm3 arm4 arm6 panda_shelf --queries 100

Writes benchmarks/fixed_time.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from oraclenet import atomic
from oraclenet.cli import load_environment
from oraclenet.evaluation import machine
from oraclenet.imitation import nontrivial_queries
from oraclenet.kernels import compile_kernels
from oraclenet.planners import OracleNetPlanner, PlanOptions, PlanResult
from oraclenet.threads import BLAS_THREADS, limit_blas_threads

OUT = Path(__file__).resolve().parent
# The targets: p99 by robot kind (ms), and the speed ratio of medians against RRT-Connect.
P99_TARGET_MS = {"point": 5.0, "planar_arm": 20.0, "urdf": 30.0}
RATIO_TARGET = 10.0


def _times(t_ms: np.ndarray) -> dict[str, float]:
    return {"median": float(np.median(t_ms)), "p99": float(np.percentile(t_ms, 99)), "max": float(t_ms.max())}


def measure(name: str, queries: int, deadline_ms: float | None, repeats: int = 1) -> dict[str, Any]:
    """Each planner plans the queries in `repeats` passes of its own, one plan after another as a service
    runs them, the two taking turns pass by pass (in either order by turns, so both see the host's busy
    spells alike); `repeats` > 1 adds each query's fastest, as this machine's cores are shared and what
    another tenant's load adds to a plan is not the planner's. A pass interleaved query by query comes
    first, apart (`interleaved`): there each OracleNet plan follows an RRT-Connect plan, whose search of
    some milliseconds leaves the caches cold for it, which OracleNet's sub-millisecond plans hardly do
    for RRT-Connect's (in two runs: OracleNet's median there 41-64% up on the maps and 9-41% on the
    planar arms, RRT-Connect's -9% to +22%, as the host's spells had it)."""
    env = load_environment(name, "models")
    checker = env.checker
    pairs = nontrivial_queries(checker, queries, np.random.default_rng(21))
    ours_planner = env.planner("oraclenet")
    assert isinstance(ours_planner, OracleNetPlanner)
    rrt = env.planner("rrtconnect")
    for i, (s, g) in enumerate(pairs[:5]):  # warm-up: caches, the first OMPL setup
        ours_planner.plan(s, g, PlanOptions(seed=i))
        rrt.plan(s, g, PlanOptions(seed=i))
    ours, theirs = [], []
    for i, (s, g) in enumerate(pairs):  # plans are seeded: every pass plans as this one
        ours.append(ours_planner.plan(s, g, PlanOptions(seed=i)))
        theirs.append(rrt.plan(s, g, PlanOptions(seed=i)))
    interleaved_o = _times(np.array([r.timings["total_s"] * 1e3 for r in ours]))
    interleaved_t = _times(np.array([r.timings["total_s"] * 1e3 for r in theirs]))
    ours_ms, theirs_ms = np.zeros((repeats, len(pairs))), np.zeros((repeats, len(pairs)))
    for round_ in range(repeats):
        turns = ((ours_planner, ours_ms), (rrt, theirs_ms))
        for planner, spent in turns if round_ % 2 == 0 else turns[::-1]:
            for i, (s, g) in enumerate(pairs):
                spent[round_, i] = planner.plan(s, g, PlanOptions(seed=i)).timings["total_s"] * 1e3
    both = [(a, b) for a, b in zip(ours, theirs) if a.success and b.success]
    ratios = np.array([a.length / b.length for a, b in both if b.length > 0])
    t0 = time.perf_counter()
    batch = ours_planner.plan_many(pairs, PlanOptions(), seeds=list(range(len(pairs))))
    batch_s = time.perf_counter() - t0
    one_by_one_s = float(ours_ms[0].sum()) / 1e3  # its own first pass
    kind = env.spec.robot.kind
    deadline = deadline_ms if deadline_ms is not None else P99_TARGET_MS[kind]
    timed = [ours_planner.plan(s, g, PlanOptions(seed=i, timeout_s=deadline / 1e3)) for i, (s, g) in enumerate(pairs)]
    overrun = np.array([r.timings["total_s"] * 1e3 - deadline for r in timed])
    o, t = _times(ours_ms.ravel()), _times(theirs_ms.ravel())
    fo, ft = _times(ours_ms.min(axis=0)), _times(theirs_ms.min(axis=0))
    fastest = {"repeats": repeats, "oraclenet_ms": fo, "rrtconnect_ms": ft,
               "speed_ratio_medians": ft["median"] / fo["median"]}
    return {
        "environment": name, "robot": kind, "dof": env.spec.dof, "queries": len(pairs),
        "oraclenet_ms": o, "rrtconnect_ms": t,
        "speed_ratio_medians": t["median"] / o["median"],
        "fastest_of_repeats": fastest,
        "interleaved": {"oraclenet_ms": interleaved_o, "rrtconnect_ms": interleaved_t,
                        "speed_ratio_medians": interleaved_t["median"] / interleaved_o["median"]},
        "length_ratio_mean": float(ratios.mean()), "length_ratio_max": float(ratios.max()),
        "oraclenet_success": float(np.mean([r.success for r in ours])),
        "oraclenet_neural_success": float(np.mean([r.stats.neural_success for r in ours])),
        "oraclenet_fallback_rate": float(np.mean([r.stats.fallback for r in ours])),
        "rrtconnect_success": float(np.mean([r.success for r in theirs])),
        "batch": {
            "plans_per_s": len(pairs) / batch_s, "one_by_one_plans_per_s": len(pairs) / one_by_one_s,
            "gain": one_by_one_s / batch_s,
            "success": float(np.mean([isinstance(r, PlanResult) and r.success for r in batch])),
        },
        "deadline": {
            "deadline_ms": deadline, "success": float(np.mean([r.success for r in timed])),
            "overrun_ms_max": float(overrun.max()), "overrun_ms_p99": float(np.percentile(overrun, 99)),
            "within_5ms": bool(overrun.max() <= 5.0),
        },
        "targets": {
            "speed_ratio": t["median"] / o["median"] >= RATIO_TARGET,
            "p99": o["p99"] <= P99_TARGET_MS[kind],
            "max_le_2x_p99": o["max"] <= 2 * o["p99"],
            "length_le_rrtconnect": float(ratios.mean()) <= 1.0,
        },
    }


def markdown(rows: list[dict[str, Any]], command: str) -> str:
    def flag(ok: bool, text: str) -> str:
        return text if ok else f"**{text}** (missed)"

    lines = [
        "# Fixed time: OracleNet against RRT-Connect + simplify + rewire",
        "",
        f"`{command}` on {machine()}: one process, one plan at a time, on the same queries (random valid",
        "pairs that no straight motion joins) and the same collision checker. Each planner plans them in",
        "passes of its own, one plan after another as a service runs them, the two taking turns pass by pass;",
        "a pass interleaved query by query, beside, has each OracleNet plan follow an RRT-Connect plan, whose",
        "search leaves the caches cold for it (in two runs, OracleNet's median there was 41-64% up on the maps",
        "and 9-41% on the planar arms; RRT-Connect's moved -9% to +22%).",
        "RRT-Connect is the service's `rrtconnect` planner: OMPL's RRT-Connect, OMPL's simplifier, then the",
        "same rewiring and shortcuts as OracleNet. Targets: OracleNet ≥ 10× faster (ratio of medians) with",
        "paths no longer; p99 ≤ 5 ms (2D), ≤ 20 ms (planar arms), ≤ 30 ms (7-DOF); max ≤ 2 × p99.",
        "",
        "| env | OracleNet median / p99 / max (ms) | RRT-Connect median / p99 (ms) | speed ratio | length ratio "
        "(mean / max) | success (neural) | batch: plans/s (× one by one) | deadline: overrun max (ms), success "
        "| interleaved query by query: OracleNet / RRT-Connect median (ms), speed ratio |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        o, t, tg, b, d = r["oraclenet_ms"], r["rrtconnect_ms"], r["targets"], r["batch"], r["deadline"]
        mixed = r["interleaved"]
        times = f"{o['median']:.1f} / {o['p99']:.1f} / {o['max']:.1f}"
        ratio = f"{r['speed_ratio_medians']:.1f}×"
        length = f"{r['length_ratio_mean']:.3f}"
        overrun = f"{d['overrun_ms_max']:+.1f}"
        lines.append(
            f"| {r['environment']} | {flag(tg['p99'] and tg['max_le_2x_p99'], times)} "
            f"| {t['median']:.1f} / {t['p99']:.1f} | {flag(tg['speed_ratio'], ratio)} "
            f"| {flag(tg['length_le_rrtconnect'], length)} / {r['length_ratio_max']:.2f} "
            f"| {r['oraclenet_success']:.1%} ({r['oraclenet_neural_success']:.1%}) "
            f"| {b['plans_per_s']:.0f} ({b['gain']:.1f}×) "
            f"| {flag(d['within_5ms'], overrun)} at {d['deadline_ms']:g} ms, {d['success']:.0%} "
            f"| {mixed['oraclenet_ms']['median']:.2f} / {mixed['rrtconnect_ms']['median']:.1f}, "
            f"{mixed['speed_ratio_medians']:.1f}× |"
        )
    repeats = rows[0]["fastest_of_repeats"]["repeats"] if rows else 1
    if repeats > 1:
        lines += [
            "",
            f"Each query's fastest of its {repeats} tries, both planners alike (the table above counts every try):",
            "this machine's 2 cores are shared with other tenants, and what their load adds to a plan is not",
            "the planner's.",
            "",
            "| env | OracleNet median / p99 / max (ms) | RRT-Connect median / p99 (ms) | speed ratio |",
            "|---|---|---|---|",
        ]
        for r in rows:
            f, kind = r["fastest_of_repeats"], r["robot"]
            o, t = f["oraclenet_ms"], f["rrtconnect_ms"]
            times = f"{o['median']:.1f} / {o['p99']:.1f} / {o['max']:.1f}"
            ratio = f"{f['speed_ratio_medians']:.1f}×"
            kept = o["p99"] <= P99_TARGET_MS[kind] and o["max"] <= 2 * o["p99"]
            lines.append(f"| {r['environment']} | {flag(kept, times)} | {t['median']:.1f} / {t['p99']:.1f} "
                         f"| {flag(f['speed_ratio_medians'] >= RATIO_TARGET, ratio)} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--deadline-ms", type=float, default=None, help="default: the p99 target of the robot kind")
    parser.add_argument("--repeats", type=int, default=1,
                        help="passes of each planner over the queries, taking turns; > 1 adds each query's fastest")
    parser.add_argument("--blas-threads", type=int, default=BLAS_THREADS,
                        help="numpy's BLAS threads, as the service's processes set them (0: OpenBLAS's default)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    limit_blas_threads(args.blas_threads)
    # Every kernel loaded (from numba's cache), as in a process that has planned before: loading one
    # the first time a batch needs it (some 20 ms) is not a plan's time.
    compile_kernels()
    command = "python benchmarks/fixed_time.py " + " ".join(sys.argv[1:])
    rows = []
    for name in args.envs:
        rows.append(measure(name, args.queries, args.deadline_ms, args.repeats))
        print(json.dumps(rows[-1]), flush=True)
    record = {"command": command, "machine": machine(), "blas_threads": args.blas_threads, "rows": rows}
    atomic.write_text(OUT / "fixed_time.json", json.dumps(record, indent=2) + "\n")
    threads = args.blas_threads or "OpenBLAS's default (one a core)"
    blas = f"\nnumpy's BLAS threads a process: {threads} (`oraclenet.threads`).\n"
    atomic.write_text(OUT / "fixed_time.md", markdown(rows, command) + blas)
    return 0


if __name__ == "__main__":
    sys.exit(main())
