"""The OracleNet planner: the rollout of a trained policy over one environment's collision checker,
then the RRT-Connect fallback where the rollout does not connect, then rewiring."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.errors import QueryError
from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.perceptron import FEW_ROWS
from oraclenet.oracle.ompl import ompl_plan
from oraclenet.planners.common import (
    Clock,
    PlanOptions,
    PlanResult,
    PlanRun,
    even_shares,
    polish_paths,
    validate_queries,
)
from oraclenet.planners.compiled import compiled_advance
from oraclenet.planners.rollout import Rollout, RolloutSettings, rollout_many, seeded_generators
from oraclenet.spec import PlannerSettings

__all__ = ["OracleNetPlanner"]

Array = NDArray[np.float64]

# What setting up an OMPL RRT-Connect costs before it searches: with less time than this left, the
# fallback would only overrun the deadline.
FALLBACK_MIN_S = 0.02
# The steps a one-way route may take beyond twice the bidirectional rollout's (`_other_routes`).
ROUTE_STEPS_OVER = 10
# The most queries whose other routes roll out in one call: their two routes, each a head and the goal
# it aims at, make `FEW_ROWS` rows, the most that the compiled advance takes and that the network steps
# as it would each alone (more take float32 matrix products, whose last bits depend on the batch).
ROUTE_CHUNK = FEW_ROWS // 4


class OracleNetPlanner:
    """Roll the step network out from both ends at once, each branch aiming at the other's head."""

    name = "oraclenet"

    def __init__(self, policy: NumpyPolicy, checker: CollisionChecker, settings: PlannerSettings | None = None) -> None:
        self.policy = policy
        self.checker = checker
        self.settings = settings = settings or PlannerSettings()
        self.epsilon = settings.repair_epsilon or policy.norm.step
        self.min_step = settings.min_step_fraction * policy.norm.step
        self._advance = compiled_advance(policy, checker, self.min_step)  # None: every step in numpy calls

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult:
        result = self.plan_many([(start, goal)], options)[0]
        if isinstance(result, QueryError):
            raise result
        return result

    def plan_many(
        self,
        queries: Sequence[tuple[ArrayLike, ArrayLike]],
        options: PlanOptions = PlanOptions(),
        seeds: Sequence[int | None] | None = None,
    ) -> list[PlanResult | QueryError]:
        """Plan every query at once: the rollouts run in lockstep (one network call per step for all
        their branches, batched checks), then each query takes its own fallback and rewiring. A query
        that cannot be planned for gets its `QueryError` in its place. `seeds[i]` seeds query i
        (default: `options.seed`), so a query's plan does not depend on its batch."""
        started = time.perf_counter()  # a plan's time includes its validation, as every planner's does
        if seeds is not None and len(seeds) != len(queries):
            raise ValueError(f"{len(seeds)} seeds for {len(queries)} queries: one a query, or none")
        if options.timeout_s is None and len(queries) > 1:
            # Without a deadline of its own, a batch gets what its queries would have one after another:
            # in lockstep, every query waits for the batch.
            options = replace(options, timeout_s=self.settings.deadline() * len(queries))
        deadline = self._deadline(options)
        checks0 = self.checker.checks
        runs: list[PlanRun | QueryError] = [
            e if isinstance(e, QueryError) else PlanRun(self.name, self.checker, *e, deadline, checked=True,
                                                        started=started)
            for e in validate_queries(self.checker, queries)
        ]
        valid = [r for r in runs if isinstance(r, PlanRun)]
        seeds = list(seeds) if seeds is not None else [options.seed] * len(queries)
        valid_seeds = [seed for seed, r in zip(seeds, runs) if isinstance(r, PlanRun)]
        rollouts = self._rollouts(valid, valid_seeds, options) if valid else []
        # The validation's and the rollout's checks are shared out evenly among the queries planned (a
        # refused query's result carries no stats); each query's own fallback and rewiring are its own.
        shares = even_shares(self.checker.checks - checks0, len(valid))
        finished = iter(self._finish_many(valid, rollouts, options, valid_seeds, shares))
        return [r if isinstance(r, QueryError) else next(finished) for r in runs]

    def _finish_many(
        self, runs: list[PlanRun], rollouts: list[Rollout], options: PlanOptions, seeds: list[int | None],
        shares: list[int],
    ) -> list[PlanResult]:
        """Each query's fallback, then every query's rewiring and shortcuts (`polish_paths`: where the
        checker batches cheaply, one batched check a round for all), then, asked for, its other routes
        (`_other_routes`), then each result. `shares`: each query's part of the validation's and the
        rollout's checks."""
        checker = self.checker
        own: list[int] = []
        found: list[tuple[Array | None, str]] = []
        for run, result, seed in zip(runs, rollouts, seeds):
            before = checker.checks
            found.append(self._fallback(run, result, options, seed))
            own.append(checker.checks - before)
        paths = [path for path, _ in found]
        todo: list[int] = []
        rewiring: list[Array] = []
        for i, path in enumerate(paths):
            if path is not None and runs[i].rewires(path, options.rewire):
                todo.append(i)
                rewiring.append(path)
        polished = polish_paths(checker, [runs[i] for i in todo], rewiring, self.settings.shortcuts(),
                                [seeds[i] for i in todo])
        for i, (path, checks) in zip(todo, polished):
            paths[i] = path
            own[i] += checks
        routes = self.settings.other_routes if options.other_routes is None else options.other_routes
        if routes and options.rewire and options.bidirectional:
            self._other_routes(self.settings.other_routes_above, runs, paths, own, options, seeds)
        out = []
        for run, path, (_, message), checks, share in zip(runs, paths, found, own, shares):
            run.checks0 = checker.checks - share - checks
            out.append(run.complete(path, message))
        return out

    def _rollouts(self, runs: list[PlanRun], seeds: list[int | None], options: PlanOptions) -> list[Rollout]:
        results = self._roll(np.array([r.start for r in runs]), np.array([r.goal for r in runs]), seeds, options,
                             options.bidirectional, runs[0].clock)
        for run, result in zip(runs, results):
            run.clock.lap("rollout")
            run.stats.rollouts = 0 if result.direct else 1
            if result.path is not None and not result.direct:
                run.stats.route = "bidirectional" if options.bidirectional else "from_start"
        return results

    def _roll(self, starts: Array, goals: Array, seeds: list[int | None], options: PlanOptions, bidirectional: bool,
              clock: Clock, max_repairs: int | None = None, bounds: list[int] | None = None) -> list[Rollout]:
        """`rollout_many` of these queries over this planner's pieces, within the deadline of `clock` (the
        first query's: it starts first, and the batch's deadline runs from it); a query past `max_repairs`
        repairs gives up (`RolloutSettings.max_repairs`), and query i stops at `bounds[i]` steps."""
        checker = self.checker
        return rollout_many(
            starts, goals,
            step=self.policy.stepper((2 if bidirectional else 1) * len(starts), self.min_step),
            are_valid=checker.are_valid,
            motions_are_free=checker.motions_are_free,
            wrap=checker.space.wrap,
            settings=RolloutSettings(
                max_steps=self._max_steps(options),
                epsilon=self.epsilon,
                repair_tries=self.settings.repair_tries,
                bidirectional=bidirectional,
                repair=options.repair,
                repair_batch=checker.repair_batch,
                joins_with_steps=checker.cheap_batches,
                max_repairs=max_repairs,
            ),
            rngs=seeded_generators(seeds),
            out_of_time=clock.past(self._deadline(options)),
            steps_free=checker.steps_are_free,
            advance=self._advance,
            bounds=bounds,
        )

    def _other_routes(
        self, above: float, runs: list[PlanRun], paths: list[Array | None], own: list[int], options: PlanOptions,
        seeds: list[int | None],
    ) -> None:
        """Where a rolled-out path, polished, is over `above` times the straight distance
        (`other_routes_above`), the network's one-way rollouts from start and from goal (one batch, each
        query's seed), polished alike; each such query keeps the shortest of its paths (in `paths`, its
        checks in `own`). They repair as the first did, with no fallback, a route giving up past
        `other_routes_repairs` repairs, and their steps, proposals and repairs add to the plan's."""
        space, checker = self.checker.space, self.checker
        todo = [i for i, (run, path) in enumerate(zip(runs, paths))
                if path is not None and run.stats.route is not None and not run.clock.past(run.timeout_s)()
                and space.path_length(path) > above * space.distance(run.start, run.goal)]
        if not todo:
            return
        # One way, a branch goes the whole way alone: twice the steps the two took, and a few more, each
        # query within its own bound, so that a query planned in a batch gets the path it gets alone. They
        # roll out in chunks of like bounds (`ROUTE_CHUNK`).
        bound = {i: min(self._max_steps(options), ROUTE_STEPS_OVER + 2 * runs[i].stats.steps)
                 for i in todo}
        order = sorted(todo, key=bound.__getitem__)
        rolled: dict[int, list[Rollout]] = {}
        for first in range(0, len(order), ROUTE_CHUNK):
            group = order[first : first + ROUTE_CHUNK]
            before = checker.checks
            starts = np.array([q for i in group for q in (runs[i].start, runs[i].goal)])
            results = self._roll(starts, starts.reshape(len(group), 2, -1)[:, ::-1].reshape(starts.shape),
                                 [seeds[i] for i in group for _ in range(2)],
                                 replace(options, max_steps=bound[group[-1]]), False, runs[group[0]].clock,
                                 self.settings.other_routes_repairs, [bound[i] for i in group for _ in range(2)])
            for k, (i, share) in enumerate(zip(group, even_shares(checker.checks - before, len(group)))):
                rolled[i] = results[2 * k : 2 * k + 2]
                own[i] += share
        found: list[tuple[int, str, Array]] = []
        for i in todo:
            stats = runs[i].stats
            runs[i].clock.lap("routes")
            for route, result in zip(("from_start", "from_goal"), rolled[i]):
                stats.rollouts += 1
                stats.steps, stats.proposals, stats.repairs = (
                    stats.steps + result.steps, stats.proposals + result.proposals, stats.repairs + result.repairs)
                if result.path is not None:
                    found.append((i, route, result.path if route == "from_start" else result.path[::-1].copy()))
        polished = polish_paths(checker, [runs[i] for i, _, _ in found], [p for _, _, p in found],
                                self.settings.shortcuts(), [seeds[i] for i, _, _ in found])
        for (i, route, _), (path, checks) in zip(found, polished):
            own[i] += checks
            best = paths[i]
            if best is not None and space.path_length(path) < space.path_length(best):
                paths[i], runs[i].stats.route = path, route

    def _fallback(
        self, run: PlanRun, result: Rollout, options: PlanOptions, seed: int | None
    ) -> tuple[Array | None, str]:
        """The rollout's path, or RRT-Connect's where it did not connect (if the fallback is on and time
        is left), with the message the result will carry; the rollout's figures go in the stats."""
        s, g, stats, clock, checker = run.start, run.goal, run.stats, run.clock, self.checker
        stats.steps, stats.proposals, stats.repairs = result.steps, result.proposals, result.repairs
        stats.timed_out, stats.direct = result.timed_out, result.direct
        stats.neural_success = result.path is not None
        path = result.path
        message = ""
        falls_back = path is None and options.fallback and self.settings.fallback != "none"
        if falls_back and not stats.timed_out and self._deadline(options) - clock.elapsed() < FALLBACK_MIN_S:
            stats.timed_out = True  # too little time left for the fallback to start: the deadline is what ended it
        if falls_back and not stats.timed_out:
            space = checker.space
            budget = self._budget(options, clock)
            fallback = ompl_plan(
                space.lo, space.hi, s, g,
                is_valid=checker.is_valid, segment_is_free=checker.segment_is_free, algorithm="rrtconnect",
                time_s=budget, seed=seed, continuous=space.continuous,
            )
            clock.lap("fallback")
            stats.fallback = True
            run.planner = "rrtconnect"
            path = fallback.path if fallback.exact else None
            # a fallback cut short by the deadline, not by its own budget, ran out of time
            stats.timed_out = path is None and budget < self.settings.fallback_time_s
            message = "the neural rollout did not connect; RRT-Connect fallback " + (
                "succeeded" if path is not None else "failed"
            )
        elif path is None:
            message = "timed out" if stats.timed_out else "the neural rollout did not connect"
        return path, message

    def _max_steps(self, options: PlanOptions) -> int:
        """The request's step bound, else the environment's (0 is a bound too: no network step)."""
        return self.settings.max_steps if options.max_steps is None else options.max_steps

    def _deadline(self, options: PlanOptions) -> float:
        return options.timeout_s if options.timeout_s is not None else self.settings.deadline()

    def _budget(self, options: PlanOptions, clock: Clock) -> float:
        """The fallback's time: its own budget, within what is left of the deadline."""
        return min(self.settings.fallback_time_s, max(1e-4, self._deadline(options) - clock.elapsed()))
