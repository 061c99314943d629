"""Collecting the learner's mistakes: roll the current policy out on fresh queries, exactly as the planner
does (bidirectional, with repair, no fallback), and keep every proposal it made, marked with what went
wrong: it collided (or no free motion reached it), or it stalled (a step far shorter than trained)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.learning.network import NumpyPolicy, PolicyStep
from oraclenet.planners.rollout import RolloutSettings, rollout
from oraclenet.spec import PlannerSettings

__all__ = ["Collection", "Visit", "collect_visits", "learner_rollout", "learner_step", "nontrivial_queries"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Visit:
    """One proposal: the branch's head (a valid state), its target, what the network proposed, and why
    it is a mistake (`collided`, `stalled`, or `""` where nothing showed it yet)."""

    state: Array
    target: Array
    proposal: Array
    mistake: str


@dataclass
class Collection:
    visits: list[Visit] = field(default_factory=list)
    queries: int = 0
    connected: int = 0
    proposals: int = 0
    repairs: int = 0

    def to_dict(self) -> dict[str, float | int]:
        kinds = [v.mistake for v in self.visits]
        return {
            "queries": self.queries,
            "connected": self.connected,
            "proposals": self.proposals,
            "repaired_step_share": self.repairs / self.proposals if self.proposals else 0.0,
            "collided": kinds.count("collided"),
            "stalled": kinds.count("stalled"),
        }


def nontrivial_queries(checker: CollisionChecker, n: int, rng: np.random.Generator) -> list[tuple[Array, Array]]:
    """`n` random valid pairs that no single free straight motion joins: the queries that need the network."""
    out: list[tuple[Array, Array]] = []
    space = checker.space
    tries = 0
    while len(out) < n:
        tries += 1
        if tries > 1000 * n + 10_000:
            raise ValueError("almost every random pair is joined by a straight motion: nothing to learn from")
        s, g = space.sample(rng), space.sample(rng)
        if checker.is_valid(s) and checker.is_valid(g) and not checker.motion_is_free(s, g):
            out.append((s, g))
    return out


def learner_rollout(planner: PlannerSettings, checker: CollisionChecker, step: float) -> RolloutSettings:
    """The rollout the planner runs for a spec's `planner` settings over `checker`, with a network of
    trained step `step`: bidirectional, with repair (ε the spec's, else the step), no fallback. Whatever
    studies the learner's rollouts (the mistakes collected here, `benchmarks/repair_sites.py`) rolls
    out with these, so that it sees the steps a plan takes."""
    return RolloutSettings(planner.max_steps, planner.repair_epsilon or step, planner.repair_tries,
                           repair_batch=checker.repair_batch, joins_with_steps=checker.cheap_batches)


def learner_step(policy: NumpyPolicy, planner: PlannerSettings) -> PolicyStep:
    """The step function of one plan's two branches over `policy`, its short steps lengthened as the
    planner lengthens them (`PlannerSettings.min_step_fraction`): without that, a 7-DOF rollout creeps
    where a plan strides, and stalls that no plan makes would be labelled."""
    return policy.stepper(2, planner.min_step_fraction * policy.norm.step)


def collect_visits(
    policy: NumpyPolicy,
    checker: CollisionChecker,
    planner: PlannerSettings,
    queries: Sequence[tuple[Array, Array]],
    *,
    stall_fraction: float,
    rng: np.random.Generator,
) -> Collection:
    """Every proposal the policy makes on `queries`, each marked with its mistake, if one shows."""
    out = Collection()
    step = policy.norm.step
    settings = learner_rollout(planner, checker, step)

    def observe(query: int, branch: int, state: Array, target: Array, proposal: Array, taken: bool) -> None:
        moved = float(np.linalg.norm(policy.norm.difference(state, proposal)))
        mistake = "collided" if not taken else ("stalled" if moved < stall_fraction * step else "")
        out.visits.append(Visit(state, target, proposal, mistake))

    for s, g in queries:
        result = rollout(
            s, g, step=learner_step(policy, planner), are_valid=checker.are_valid,
            motions_are_free=checker.motions_are_free, wrap=checker.space.wrap, settings=settings, rng=rng,
            observe=observe, steps_free=checker.steps_are_free,
        )
        out.queries += 1
        out.connected += result.path is not None
        out.proposals += result.proposals
        out.repairs += result.repairs
    return out
