"""Where a plan's time goes, per robot kind: the network, validity checks, motion checks, the compiled
advance of a rollout's steps (network, checks, repairs and joins in one call), repair,
rewiring (with shortcuts), the fallback, and the Python around them.

    python benchmarks/plan_profile.py simple1 difficult3 arm3 arm4 arm6 panda_shelf --queries 60

The planner's injected pieces (the policy step, the checker's checks, the repair step, rewiring and
the fallback) are wrapped in timers that count exclusive time: a motion check inside a repair counts as
motion checking, and the repair's own share is what it spends outside the checks (compiled rewiring and
shortcuts check inside their loops, so those checks count as rewiring). "Python" is what is
left of the plan's wall time. Queries are random valid pairs that no straight motion joins, planned one
at a time in one process with the default options (repair, rewire, fallback). Writes
benchmarks/plan_profile.{json,md}.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import torch

from oraclenet import atomic
from oraclenet.cli import load_environment
from oraclenet.evaluation import machine
from oraclenet.imitation import nontrivial_queries
from oraclenet.planners import OracleNetPlanner, PlanOptions
from oraclenet.threads import BLAS_THREADS, limit_blas_threads

OUT = Path(__file__).resolve().parent
# by name: the package re-exports functions named like some of its modules
common = importlib.import_module("oraclenet.planners.common")
neural = importlib.import_module("oraclenet.planners.neural")
rollout_module = importlib.import_module("oraclenet.planners.rollout")
STAGES = ("network", "validity", "motion", "advance", "repair", "rewire", "fallback")


class Profiler:
    """Exclusive time per stage: a timed call's children are taken off its own time."""

    def __init__(self) -> None:
        self.time: dict[str, float] = dict.fromkeys(STAGES, 0.0)
        self.calls: dict[str, int] = dict.fromkeys(STAGES, 0)
        self._children: list[float] = []

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        self._children.append(0.0)
        t0 = time.perf_counter()
        try:
            yield
        finally:
            spent = time.perf_counter() - t0
            children = self._children.pop()
            self.time[name] += spent - children
            self.calls[name] += 1
            if self._children:
                self._children[-1] += spent

    def wrap(self, name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        def timed(*args: Any, **kwargs: Any) -> Any:
            with self.stage(name):
                return fn(*args, **kwargs)

        return timed


def profile(env_name: str, queries: int) -> dict[str, Any]:
    env = load_environment(env_name, "models")
    checker = env.checker
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    pairs = nontrivial_queries(checker, queries, np.random.default_rng(7))
    planner.plan(*pairs[0], PlanOptions(seed=0))  # warm-up: a compiled kernel's first call loads it from the cache
    prof = Profiler()
    # The instance attributes shadow the bound methods that the planner, rewiring and OMPL look up.
    checks = (("is_valid", "validity"), ("are_valid", "validity"), ("motion_is_free", "motion"),
              ("motions_are_free", "motion"), ("segment_is_free", "motion"), ("segments_are_free", "motion"),
              # a rollout step's check: its new configuration and the motion there, one compiled call
              # where the robot has one, so it counts as motion checking
              ("steps_are_free", "motion"))
    for name, stage in checks:
        setattr(checker, name, prof.wrap(stage, getattr(checker, name)))
    stepper = planner.policy.stepper
    if planner._advance is not None:  # the compiled advance: network passes, checks and repairs in one call
        planner._advance = prof.wrap("advance", planner._advance)
    planner.policy.stepper = (  # type: ignore[method-assign]
        lambda batch, min_step=0.0: prof.wrap("network", stepper(batch, min_step))
    )
    patches = [
        (rollout_module, "repair_steps", "repair"), (common, "rewire", "rewire"), (common, "shortcut", "rewire"),
        (common, "shortcut_many", "rewire"), (neural, "ompl_plan", "fallback"),
        # where rewiring and shortcuts run in compiled loops (their checks with them), these time them
        (common, "rewire_paths", "rewire"), (common, "shortcut_paths", "rewire"),
        (common, "polish_paths", "rewire"), (neural, "polish_paths", "rewire"),
    ]
    originals = [(mod, attr, getattr(mod, attr)) for mod, attr, _ in patches]
    for mod, attr, stage in patches:
        setattr(mod, attr, prof.wrap(stage, getattr(mod, attr)))
    totals = []
    per_plan: list[dict[str, float]] = []
    try:
        for i, (s, g) in enumerate(pairs):
            before = dict(prof.time)
            t0 = time.perf_counter()
            planner.plan(s, g, PlanOptions(seed=i))
            totals.append(time.perf_counter() - t0)
            per_plan.append({k: prof.time[k] - before[k] for k in STAGES})
    finally:
        for mod, attr, fn in originals:
            setattr(mod, attr, fn)
    total = float(np.sum(totals))
    shares = {k: prof.time[k] / total for k in STAGES}
    shares["python"] = 1.0 - sum(shares.values())
    slowest = int(np.argmax(totals))
    return {
        "environment": env_name, "robot": env.spec.robot.kind, "dof": env.spec.dof, "queries": queries,
        "median_ms": float(np.median(totals) * 1e3), "p99_ms": float(np.percentile(totals, 99) * 1e3),
        "mean_ms": total / queries * 1e3, "share": shares,
        "mean_ms_by_stage": {k: prof.time[k] / queries * 1e3 for k in STAGES},
        "calls_per_plan": {k: prof.calls[k] / queries for k in STAGES},
        "slowest_plan": {"ms": totals[slowest] * 1e3, **{k: v * 1e3 for k, v in per_plan[slowest].items()}},
    }


def markdown(rows: list[dict[str, Any]], command: str) -> str:
    lines = [
        "# Where a plan's time goes",
        "",
        f"`{command}` on {machine()}, one process, one plan at a time, default options.",
        "Shares of the summed wall time; exclusive (a check inside a repair counts as a check). A rollout step's "
        "check (its new configuration and the motion there, one call) counts as motion; `advance` is the compiled "
        "run of a rollout's steps (`oraclenet.planners.compiled`: network passes, step checks, repairs and joins "
        "in one call, point robot and planar arms), so their repairs count there, not under repair.",
        "",
        "| env | robot | median / p99 (ms) | network | validity | motion | advance | repair | rewire | fallback "
        "| Python | checks per plan (validity / motion) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s, c = r["share"], r["calls_per_plan"]
        cells = [r["environment"], f"{r['robot']} ({r['dof']})", f"{r['median_ms']:.1f} / {r['p99_ms']:.1f}"]
        cells += [f"{s[k]:.0%}" for k in (*STAGES, "python")]
        cells.append(f"{c['validity']:.0f} / {c['motion']:.0f}")
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "The slowest plan of each environment (ms by stage):", ""]
    for r in rows:
        w = r["slowest_plan"]
        lines.append(f"- {r['environment']}: {w['ms']:.1f} ms = " + ", ".join(f"{k} {w[k]:.1f}" for k in STAGES))
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("envs", nargs="+")
    parser.add_argument("--queries", type=int, default=60)
    parser.add_argument("--blas-threads", type=int, default=BLAS_THREADS,
                        help="numpy's BLAS threads, as the service's processes set them (0: OpenBLAS's default)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    limit_blas_threads(args.blas_threads)
    command = "python benchmarks/plan_profile.py " + " ".join(sys.argv[1:])
    rows = []
    for env in args.envs:
        rows.append(profile(env, args.queries))
        print(json.dumps(rows[-1]), flush=True)
    record = {"command": command, "machine": machine(), "blas_threads": args.blas_threads, "rows": rows}
    atomic.write_text(OUT / "plan_profile.json", json.dumps(record, indent=2) + "\n")
    threads = args.blas_threads or "OpenBLAS's default (one a core)"
    blas = f"\nnumpy's BLAS threads a process: {threads} (`oraclenet.threads`).\n"
    atomic.write_text(OUT / "plan_profile.md", markdown(rows, command) + blas)
    return 0


if __name__ == "__main__":
    sys.exit(main())
