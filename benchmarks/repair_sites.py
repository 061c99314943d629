"""Where a URDF arm's network repairs: every branch proposal of the shipped model on non-trivial queries
(rolled out as the planner and data aggregation roll out, with repair, no fallback), grouped by how
clear the branch's head was (its covering spheres grown by 2, 4 and 8 cm, `SphereClearance`), by how
many steps the head was from its branch's root (the query's start or goal), and by whether the query's
two ends were themselves 8 cm clear. A proposal is *repaired* when it collided or no free motion
reached it.

    python benchmarks/repair_sites.py panda_shelf --queries 500

Then the same queries with shorter strides where the head is tight: each network proposal from a
head whose spheres grown by the margin touch the scene is cut to a fraction of its step, along its own
direction, before it is checked (a planner rule this script applies by wrapping the policy step; the
product does not). It asks whether the network's direction is right there and only its stride too long.
And once more with a refused proposal's own direction tried at half and a quarter of its step before
the random repair ("back off", counted as a repair): whether a repair along the network's way does
better than a random one.

It tells whether the repairs that keep panda_shelf's repaired share near 10% (issue 9's target: 3%)
come from tight starts and goals, which the query distribution sets and no network step escapes, or
from the open middle of paths, where a better imitation would remove them.
Writes benchmarks/repair_sites.{json,md}.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oraclenet.builtins import builtin_spec
from oraclenet.collision.checker import CollisionChecker
from oraclenet.evaluation import command_line, machine, measure_alone, write_records
from oraclenet.imitation import learner_rollout, learner_step, nontrivial_queries
from oraclenet.learning import ModelStore, checkpoint
from oraclenet.learning.network import NumpyPolicy, PolicyStep
from oraclenet.oracle.sphere_clearance import SphereClearance
from oraclenet.planners.rollout import RolloutSettings, rollout
from oraclenet.robots import collision_checker

OUT = Path(__file__).resolve().parent
MARGINS = (0.08, 0.04, 0.02)  # metres, widest first
# (margin m, fraction); "back off": no margin, a refused proposal's own direction at SHORTER's fractions first
STRIDES: tuple[tuple[float | None, float | str], ...] = (
    (None, 1.0), (0.02, 0.5), (0.02, 0.25), (0.04, 0.5), (0.04, 0.25), (None, "back off"))
SHORTER = (0.5, 0.25)  # fractions of a refused proposal's step tried along its own direction
STEP_BINS = ((0, 0, "first step"), (1, 2, "steps 2-3"), (3, 9, "steps 4-10"), (10, 10**9, "steps 11+"))

Array = NDArray[np.float64]


def clearance_class(state: Array, grown: list[SphereClearance]) -> str:
    """The widest margin whose grown spheres clear `state`, or 'under 2 cm'."""
    for margin, keep in zip(MARGINS, grown):
        if keep.clear(state):
            return f">= {margin * 100:.0f} cm"
    return f"< {MARGINS[-1] * 100:.0f} cm"


def step_class(k: int) -> str:
    return next(label for lo, hi, label in STEP_BINS if lo <= k <= hi)


def _shorter(checker: CollisionChecker, state: Array, proposal: Array) -> list[Array | None]:
    """For each of `SHORTER`'s fractions, the configuration that far along `state` -> `proposal`, where it
    and the motion to it are free (None where not)."""
    space, d = checker.space, checker.space.difference(state, proposal)
    out: list[Array | None] = []
    for f in SHORTER:
        q = space.wrap(state + f * d)
        out.append(q if checker.is_valid(q) and checker.motion_is_free(state, q) else None)
    return out


class _Sites:
    """Counts each proposal under its groups as the rollout reports it (`rollout`'s `observe`)."""

    def __init__(self, checker: CollisionChecker, grown: list[SphereClearance]) -> None:
        self.checker, self.grown = checker, grown
        self.seen: Counter[tuple[str, str]] = Counter()
        self.repaired: Counter[tuple[str, str]] = Counter()
        self.shorter: Counter[float] = Counter()
        self.landed: Counter[str] = Counter()
        self.begin(False)

    def begin(self, tight: bool) -> None:
        """A new query: its branches' step counts start again; `tight`: an end under the widest margin."""
        self.tight, self.steps, self.query = tight, [0, 0], Counter[str]()

    def observe(self, _q: int, branch: int, state: Array, _t: Array, proposal: Array, taken: bool) -> None:
        checker = self.checker
        if not taken:  # would the network's own direction, at a fraction of its step, have been free?
            for f, q in zip(SHORTER, _shorter(checker, state, proposal)):
                self.shorter[f] += q is not None
            self.landed["proposal in collision"] += not checker.is_valid(proposal)
        for key in (("clearance", clearance_class(state, self.grown)), ("steps", step_class(self.steps[branch])),
                    ("ends", "an end under 8 cm" if self.tight else "both ends 8 cm clear")):
            self.seen[key] += 1
            self.repaired[key] += not taken
        self.query["proposals"] += 1
        self.query["repairs"] += not taken
        self.steps[branch] += 1


def _shortened(network: PolicyStep, keep: SphereClearance | None, fraction: float, space: Any) -> PolicyStep:
    """`network`'s step with each proposal from a head that `keep` does not clear cut to `fraction`."""

    def step(x: Array, goal: Array, rows: Any = None) -> Array:
        p = network(x, goal, rows)
        for r in range(len(x) if keep is not None else 0):
            if not keep.clear(x[r]):  # type: ignore[union-attr]
                p[r] = space.wrap(x[r] + fraction * space.difference(x[r], p[r]))
        return p

    return step


def _backed_off(network: PolicyStep, checker: CollisionChecker, count: Counter[str]) -> PolicyStep:
    """`network`'s step; where a proposal is refused, its own direction at `SHORTER`'s fractions of its step
    is tried first, and one that is free is taken, counted in `count` as a repair (the network's waypoint
    was not free), before the rollout's random repair."""
    def step(x: Array, goal: Array, rows: Any = None) -> Array:
        p = network(x, goal, rows)
        for r in range(len(x)):
            if checker.is_valid(p[r]) and checker.motion_is_free(x[r], p[r]):
                continue
            q = next((q for q in _shorter(checker, x[r], p[r]) if q is not None), None)
            if q is not None:
                p[r], count["repairs"] = q, count["repairs"] + 1
        return p

    return step


def _setup(env: str, models: str) -> tuple[CollisionChecker, NumpyPolicy, RolloutSettings, Callable[[], PolicyStep]]:
    """The checker, policy and rollout settings a plan of `env` has, and a factory of its step function."""
    spec = builtin_spec(env)
    checker = collision_checker(spec)
    policy = checkpoint.load(ModelStore(models).active_path(env), spec).policy()
    return (checker, policy, learner_rollout(spec.planner, checker, policy.norm.step),
            lambda: learner_step(policy, spec.planner))


def measure(env: str, queries: int, models: str, seed: int) -> dict[str, Any]:
    checker, policy, settings, stepper = _setup(env, models)
    grown = [SphereClearance(checker, m) for m in MARGINS]
    sites = _Sites(checker, grown)
    per_query: list[dict[str, Any]] = []
    for i, (s, g) in enumerate(nontrivial_queries(checker, queries, np.random.default_rng(seed))):
        tight = not (grown[0].clear(s) and grown[0].clear(g))
        sites.begin(tight)
        result = rollout(s, g, step=stepper(), are_valid=checker.are_valid,
                         motions_are_free=checker.motions_are_free, wrap=checker.space.wrap, settings=settings,
                         rng=np.random.default_rng(i), observe=sites.observe, steps_free=checker.steps_are_free)
        per_query.append({"tight_end": tight, "connected": result.path is not None, **sites.query})
    seen, repaired, shorter, landed = sites.seen, sites.repaired, sites.shorter, sites.landed
    proposals = sum(q["proposals"] for q in per_query)
    groups: dict[str, list[dict[str, Any]]] = {}
    for (group, label), n in seen.items():
        groups.setdefault(group, []).append({"label": label, "proposals": n, "repairs": repaired[(group, label)]})
    order = {f">= {m * 100:.0f} cm": i for i, m in enumerate(MARGINS)} | {b[2]: i for i, b in enumerate(STEP_BINS)}
    for rows in groups.values():
        rows.sort(key=lambda r: order.get(r["label"], 99))
    no_repair = [q for q in per_query if q["repairs"] == 0]
    worst = sorted(per_query, key=lambda q: -q["repairs"])[: max(1, queries // 10)]
    return {
        "environment": env, "model": ModelStore(models).active_version(env), "queries": queries, "seed": seed,
        "proposals": proposals, "repairs": sum(q["repairs"] for q in per_query),
        "connected": sum(q["connected"] for q in per_query), "no_repair_queries": len(no_repair),
        "tight_end_queries": sum(q["tight_end"] for q in per_query),
        "no_repair_tight_end": sum(q["tight_end"] for q in no_repair), "groups": groups,
        "repairs_in_worst_tenth": sum(q["repairs"] for q in worst),
        "worst_tenth_tight_end": sum(q["tight_end"] for q in worst), "worst_tenth": len(worst),
        "repaired_in_collision": landed["proposal in collision"],
        "repaired_free_at_fraction": {str(f): shorter[f] for f in SHORTER},
    }


def strides(env: str, queries: int, models: str, seed: int) -> list[dict[str, Any]]:
    """The same queries with each proposal from a tight head cut to `fraction` of its step (see above)."""
    checker, policy, settings, stepper = _setup(env, models)
    space = checker.space
    rows = []
    for margin, fraction in STRIDES:
        keep = SphereClearance(checker, margin) if margin else None
        totals: Counter[str] = Counter()
        started = time.perf_counter()
        for i, (s, g) in enumerate(nontrivial_queries(checker, queries, np.random.default_rng(seed))):
            backed: Counter[str] = Counter()
            step = (_backed_off(stepper(), checker, backed) if isinstance(fraction, str)
                    else _shortened(stepper(), keep, fraction, space))
            result = rollout(s, g, step=step, are_valid=checker.are_valid, motions_are_free=checker.motions_are_free,
                             wrap=space.wrap, settings=settings, rng=np.random.default_rng(i),
                             steps_free=checker.steps_are_free)
            repairs = result.repairs + backed["repairs"]
            totals["proposals"] += result.proposals
            totals["repairs"] += repairs
            totals["connected"] += result.path is not None
            totals["no_repair"] += result.path is not None and repairs == 0
        rows.append({"margin": margin, "fraction": fraction, "seconds": time.perf_counter() - started, **totals})
    return rows


GROUPS = {
    "clearance": "the head's clearance (widest margin its grown spheres clear)",
    "steps": "the head's steps from its branch's root",
    "ends": "the query's ends",
}


def markdown(res: dict[str, Any], command: str) -> str:
    total, repairs = res["proposals"], res["repairs"]
    tight, q = res["tight_end_queries"], res["queries"]
    lines = [
        f"# Where {res['environment']}'s network repairs",
        "",
        f"`{command}` on {machine()}. The shipped model (`{res['model']}`), {q} non-trivial queries",
        "(seeded), rolled out with repair and no fallback. A *repair*: the proposal collided or no free",
        f"motion reached it. Over all: {total:,} proposals, {repairs:,} repaired ({repairs / total:.1%});",
        f"{res['connected']} of {q} connected, {res['no_repair_queries']} with no repair.",
        f"{tight} queries ({tight / q:.0%}) have an end whose spheres grown 8 cm touch the scene; "
        f"{res['no_repair_tight_end']} of those planned with no repair, against "
        f"{res['no_repair_queries'] - res['no_repair_tight_end']} of the other {q - tight}.",
        f"Of the repaired proposals, {res['repaired_in_collision'] / max(repairs, 1):.0%} landed in collision "
        "(the rest: no free motion reached them); the network's own direction at a fraction of its step "
        "would have been free for "
        + ", ".join(f"{n / max(repairs, 1):.0%} at {f}" for f, n in res["repaired_free_at_fraction"].items()) + ".",
        "",
        "| grouped by | group | share of proposals | repaired there | share of all repairs |",
        "|---|---|---|---|---|",
    ]
    for group, rows in res["groups"].items():
        for r in rows:
            rate = r["repairs"] / r["proposals"] if r["proposals"] else 0.0
            lines.append(f"| {GROUPS[group]} | {r['label']} | {r['proposals'] / total:.1%} | {rate:.1%} "
                         f"| {r['repairs'] / max(repairs, 1):.1%} |")
    lines += [
        "",
        f"The worst tenth of the queries (by repairs) holds {res['repairs_in_worst_tenth'] / max(repairs, 1):.0%} "
        f"of all repairs; {res['worst_tenth_tight_end']} of those {res['worst_tenth']} queries have an end "
        "under 8 cm.",
        "",
        "## Shorter strides where the head is tight, and a repair along the network's direction",
        "",
        "The same queries and seeds; one process, the variants one after another (seconds: the whole set,"
        " the wrapper's Python included).",
        "",
        "| stride | proposals | repairs | repaired share | no-repair success | connected | seconds |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in res["strides"]:
        label = ("as trained" if r["fraction"] == 1.0 else "back off (a repair)" if isinstance(r["fraction"], str)
                 else f"{r['fraction']} under {r['margin'] * 100:.0f} cm")
        lines.append(f"| {label} | {r['proposals']:,} | {r['repairs']:,} | {r['repairs'] / r['proposals']:.1%} "
                     f"| {r['no_repair'] / q:.1%} | {r['connected']} | {r['seconds']:.1f} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("env")
    parser.add_argument("--queries", type=int, default=500)
    parser.add_argument("--seed", type=int, default=7001)
    parser.add_argument("--models", default="models")
    parser.add_argument("--out", default=str(OUT / "repair_sites"))
    args = parser.parse_args()
    measure_alone()
    res = measure(args.env, args.queries, args.models, args.seed)
    res["strides"] = strides(args.env, args.queries, args.models, args.seed)
    command = command_line(__file__)
    write_records(args.out, command, res, markdown(res, command))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
