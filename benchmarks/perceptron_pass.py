"""The step MLP's forward pass at a rollout's few rows: the compiled pass (`oraclenet.learning.perceptron`)
against one float32 BLAS product a layer (`NumpyPolicy`'s path for many rows), on a shipped model, in
one process, the two taking turns. The crossover is what `FEW_ROWS` is set from.

    python -m benchmarks.perceptron_pass simple1 arm6

Writes benchmarks/perceptron_pass.{md,json}.
"""

from __future__ import annotations

import argparse
import sys
import timeit
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.cli import load_environment
from oraclenet.evaluation import machine, write_records
from oraclenet.learning.perceptron import FEW_ROWS, perceptron_steps
from oraclenet.planners import OracleNetPlanner
from oraclenet.threads import limit_blas_threads

OUT = Path(__file__).resolve().parent
ROWS = (2, 4, 8, 12, 16, 24, 32, 64, 96, 128)


def measure(name: str, turns: int) -> dict[str, Any]:
    env = load_environment(name, "models")
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    policy = planner.policy
    compiled = policy.compiled_pass()
    assert compiled is not None, f"{name}'s network is not an MLP"
    weights, lo, half, continuous = compiled
    space = env.checker.space
    rng = np.random.default_rng(0)
    row: dict[str, Any] = {"environment": name, "units": policy.network.units, "layers": policy.network.layers,
                           "dof": space.dof, "rows": {}}
    for n in ROWS:
        x, goal = space.sample(rng, n), space.sample(rng, n)
        stepper = policy.stepper(n)

        def ours(x: np.ndarray = x, goal: np.ndarray = goal) -> Any:
            return perceptron_steps(weights, x, goal, lo, half, continuous, policy.network.goal_offset,
                                    policy.norm.step)

        def blas(x: np.ndarray = x, goal: np.ndarray = goal) -> Any:
            z = policy.norm.features(x, goal, policy.network.goal_offset).astype(np.float32)
            for w, b in [(weights.w0, weights.b0), *zip(weights.wh, weights.bh)]:
                z = np.maximum(z @ w + b, np.float32(0.0))
            return x + (z @ weights.head_w + weights.head_b).astype(np.float64) * policy.norm.step

        assert np.allclose(ours(), blas(), atol=1e-5) and np.allclose(stepper(x, goal), ours(), atol=1e-5)
        times: dict[str, list[float]] = {"compiled": [], "blas": []}
        for _ in range(turns):  # in turns, so that a busy spell of the machine falls on both
            for label, fn in (("compiled", ours), ("blas", blas)):
                times[label].append(min(timeit.repeat(fn, number=200, repeat=3)) / 200 * 1e6)
        row["rows"][str(n)] = {k: float(np.median(v)) for k, v in times.items()}
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--turns", type=int, default=5)
    args = parser.parse_args()
    limit_blas_threads()
    rows = [measure(name, args.turns) for name in args.envs]
    command = "python -m benchmarks.perceptron_pass " + " ".join(args.envs) + f" --turns {args.turns}"
    lines = [
        "# The step network's pass at a rollout's few rows",
        "",
        f"`{command}` on {machine()}: µs a pass (median of {args.turns} turns, each the best of 3 × 200 calls), "
        "the compiled pass (each row's nonzero inputs alone) against one float32 BLAS product a "
        f"layer, one BLAS thread. `FEW_ROWS` = {FEW_ROWS}: up to that many rows go through the compiled pass.",
        "",
        "| env | network | " + " | ".join(f"{n} rows" for n in ROWS) + " |",
        "|---|---|" + "---|" * len(ROWS),
    ]
    for r in rows:
        cells = [f"{r['rows'][str(n)]['compiled']:.1f} / {r['rows'][str(n)]['blas']:.1f}" for n in ROWS]
        lines.append(f"| {r['environment']} | {r['layers']}×{r['units']}, {r['dof']} DOF | " + " | ".join(cells) + " |")
    lines += ["", "Each cell: compiled / BLAS (µs)."]
    write_records(OUT / "perceptron_pass", command, {"rows": rows}, "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
