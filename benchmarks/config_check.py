"""What one configuration's collision check costs, amortised over batches, per robot kind: the checker's
`are_valid` on batches of random configurations in the bounds (the batched numpy checks, with exact
FCL wherever they cannot decide), beside the one-at-a-time exact check (`is_valid`) on the same
configurations, with both answers compared.

    python -m benchmarks.config_check simple1 arm3 arm6 panda_shelf

Target (issue 10): ≤ 20 µs a configuration for the 7-DOF arm, amortised over batches. Writes
benchmarks/config_check.{md,json}.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet import atomic
from oraclenet.cli import load_environment
from oraclenet.evaluation import machine

OUT = Path(__file__).resolve().parent
BATCHES = (64, 1024, 4096)
TARGET_US = {"urdf": 20.0}


def measure(name: str, repeats: int = 5) -> dict[str, Any]:
    env = load_environment(name, "models")
    checker, space = env.checker, env.checker.space
    rng = np.random.default_rng(0)
    row: dict[str, Any] = {"environment": name, "robot": env.spec.robot.kind, "dof": space.dof, "batched_us": {}}
    for size in BATCHES:
        qs = space.lo + rng.random((size, space.dof)) * (space.hi - space.lo)
        checker.are_valid(qs[:8])  # warm
        best = min(_timed(lambda batch=qs: checker.are_valid(batch)) for _ in range(repeats))
        row["batched_us"][str(size)] = best / size * 1e6
    qs = space.lo + rng.random((256, space.dof)) * (space.hi - space.lo)
    one = [checker.is_valid(q) for q in qs]
    row["one_at_a_time_us"] = _timed(lambda: [checker.is_valid(q) for q in qs]) / len(qs) * 1e6
    row["agree"] = bool(np.array_equal(np.asarray(one), checker.are_valid(qs)))
    row["free_share"] = float(np.mean(one))
    target = TARGET_US.get(row["robot"])
    row["target_us"] = target
    row["within_target"] = None if target is None else bool(min(row["batched_us"].values()) <= target)
    return row


def _timed(fn: Any) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    args = parser.parse_args()
    rows = [measure(name) for name in args.envs]
    info = machine()
    atomic.write_text(OUT / "config_check.json", json.dumps({"machine": info, "rows": rows}, indent=2) + "\n")
    lines = [
        "# One configuration's collision check, amortised",
        "",
        f"`python -m benchmarks.config_check {' '.join(args.envs)}` on {info}, one process: the checker's",
        "`are_valid` on batches of random configurations in the bounds (best of 5), and `is_valid` one at a time on",
        "256 of them; `agree`: both gave the same answers. Target: ≤ 20 µs for the 7-DOF arm.",
        "",
        "| env | robot (dof) | " + " | ".join(f"batch {b} (µs)" for b in BATCHES)
        + " | one at a time (µs) | agree | free |",
        "|---|---|" + "---|" * len(BATCHES) + "---|---|---|",
    ]
    for r in rows:
        cells = []
        for b in BATCHES:
            v = r["batched_us"][str(b)]
            missed = r["target_us"] is not None and v > r["target_us"]
            cells.append(f"**{v:.1f}** (missed)" if missed else f"{v:.1f}")
        lines.append(f"| {r['environment']} | {r['robot']} ({r['dof']}) | " + " | ".join(cells)
                     + f" | {r['one_at_a_time_us']:.1f} | {r['agree']} | {r['free_share']:.0%} |")
    atomic.write_text(OUT / "config_check.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
