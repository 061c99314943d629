"""Is the 2D length gap to A* slack that a local optimiser would take out? (issue 9's "length ≤ 1.00 of
rewired A*", missed by 0.1-0.9% on six maps.) Both planners' paths as the product returns them, then
both tightened alike until nothing moves: every segment halved `--subdivide` times, so that waypoints
can slide along an obstacle, then sweeps in which each interior waypoint moves toward the nearest point
of the chord between its neighbours, by the largest of 1, 1/2, ..., 1/16 of the way whose two motions
are free (`CollisionChecker.segments_are_free`, as every planner's checks). What is left of the gap is
not slack about a corner: the two paths go round different obstacles.

    python -m benchmarks.path_tightening difficult3 difficult4 simple3 --queries 60

`shortcut_budget.md` asks the same of the shortcut budget. Writes benchmarks/path_tightening.{md,json}.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oraclenet.cli import load_environment
from oraclenet.collision.checker import CollisionChecker
from oraclenet.evaluation import machine, write_records
from oraclenet.imitation import nontrivial_queries
from oraclenet.planners import PlanOptions

OUT = Path(__file__).resolve().parent
FRACTIONS = np.array([1.0, 0.5, 0.25, 0.125, 0.0625])
Array = NDArray[np.float64]


def tighten(path: Array, checker: CollisionChecker, subdivide: int, sweeps: int) -> Array:
    """`path` (free) subdivided, then pulled taut waypoint by waypoint; still free, never longer."""
    space = checker.space
    for _ in range(subdivide):
        middle = space.wrap(path[:-1] + 0.5 * space.difference(path[:-1], path[1:]))
        finer = np.empty((2 * len(path) - 1, path.shape[1]))
        finer[0::2], finer[1::2] = path, middle
        path = finer
    path = path.copy()
    for _ in range(sweeps):
        moved = 0.0
        for i in range(1, len(path) - 1):
            a, v, b = path[i - 1], path[i], path[i + 1]
            chord, offset = space.difference(a, b), space.difference(a, v)
            t = float(np.clip(offset @ chord / max(float(chord @ chord), 1e-18), 0.0, 1.0))
            toward = space.difference(v, space.wrap(a + t * chord))
            candidates = space.wrap(v[None, :] + FRACTIONS[:, None] * toward[None, :])
            k = len(candidates)
            free = checker.segments_are_free(np.concatenate([np.repeat(a[None, :], k, 0), candidates]),
                                             np.concatenate([candidates, np.repeat(b[None, :], k, 0)]))
            ok = free[:k] & free[k:]
            if ok.any():
                best = candidates[int(np.argmax(ok))]  # the largest free move
                moved += float(np.linalg.norm(space.difference(v, best)))
                path[i] = best
        if moved < 1e-9:
            break
    return path


def measure(name: str, queries: int, subdivide: int, sweeps: int) -> dict[str, Any]:
    env = load_environment(name, "models")
    checker = env.checker
    length = checker.space.path_length
    pairs = nontrivial_queries(checker, queries, np.random.default_rng(5))
    ours, astar = env.planner("oraclenet"), env.planner("astar")
    before, after, ours_shrunk, astar_shrunk, took = [], [], [], [], []
    for i, (s, g) in enumerate(pairs):
        o, a = ours.plan(s, g, PlanOptions(seed=i)), astar.plan(s, g, PlanOptions(seed=i))
        if not (o.success and a.success) or o.path is None or a.path is None:
            continue
        began = time.perf_counter()
        o_taut = tighten(o.path, checker, subdivide, sweeps)
        took.append(time.perf_counter() - began)
        a_taut = tighten(a.path, checker, subdivide, sweeps)
        assert checker.path_is_free(o_taut) and checker.path_is_free(a_taut)
        before.append(length(o.path) / length(a.path))
        after.append(length(o_taut) / length(a_taut))
        ours_shrunk.append(length(o_taut) / length(o.path))
        astar_shrunk.append(length(a_taut) / length(a.path))
    return {"environment": name, "queries": len(before), "as_planned": _summary(np.array(before)),
            "tightened": _summary(np.array(after)),
            "oraclenet_tightened_over_planned": float(np.mean(ours_shrunk)),
            "astar_tightened_over_planned": float(np.mean(astar_shrunk)),
            "ms_a_path": float(np.mean(took) * 1e3)}


def _summary(ratios: np.ndarray) -> dict[str, float]:
    return {"mean": float(ratios.mean()), "max": float(ratios.max()), "longer_share": float(np.mean(ratios > 1.001))}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=60)
    parser.add_argument("--subdivide", type=int, default=3)
    parser.add_argument("--sweeps", type=int, default=30)
    args = parser.parse_args()
    rows = [measure(name, args.queries, args.subdivide, args.sweeps) for name in args.envs]
    command = ("python -m benchmarks.path_tightening " + " ".join(args.envs)
               + f" --queries {args.queries} --subdivide {args.subdivide} --sweeps {args.sweeps}")
    lines = [
        "# OracleNet's length against A*'s, both pulled taut", "",
        f"`{command}` on {machine()}. OracleNet's and A*'s paths on the same non-trivial queries, as planned "
        f"(rewired and shortcut), then both tightened alike: every segment halved {args.subdivide} times, then "
        f"up to {args.sweeps} sweeps moving each waypoint toward its neighbours' chord as far as its motions "
        "stay free (`benchmarks/path_tightening.py`). Cells: mean / max of OracleNet's length over A*'s, and "
        "the share of paths more than 0.1% longer; then how much each planner's paths shrank.", "",
        "| env | queries | as planned | both tightened | OracleNet tightened / planned | A* tightened / planned "
        "| tightening (ms a path, Python) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        p, t = r["as_planned"], r["tightened"]
        lines.append(f"| {r['environment']} | {r['queries']} "
                     f"| {p['mean']:.4f} / {p['max']:.3f}, {p['longer_share']:.0%} "
                     f"| {t['mean']:.4f} / {t['max']:.3f}, {t['longer_share']:.0%} "
                     f"| {r['oraclenet_tightened_over_planned']:.4f} | {r['astar_tightened_over_planned']:.4f} "
                     f"| {r['ms_a_path']:.0f} |")
    write_records(OUT / "path_tightening", command, {"rows": rows}, "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
