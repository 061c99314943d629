"""The OracleNet planner: the rollout of a trained policy over one environment's collision checker,
then the RRT-Connect fallback where the rollout does not connect, then rewiring."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from oraclenet.collision.checker import CollisionChecker
from oraclenet.learning.network import NumpyPolicy
from oraclenet.oracle.ompl import ompl_plan
from oraclenet.planners.common import Clock, PlanOptions, PlanResult, PlanRun
from oraclenet.planners.rollout import RolloutSettings, rollout
from oraclenet.spec import PlannerSettings

__all__ = ["OracleNetPlanner"]


class OracleNetPlanner:
    """Roll the step network out from both ends at once, each branch aiming at the other's head."""

    name = "oraclenet"

    def __init__(self, policy: NumpyPolicy, checker: CollisionChecker, settings: PlannerSettings | None = None) -> None:
        self.policy = policy
        self.checker = checker
        self.settings = settings = settings or PlannerSettings()
        self.epsilon = settings.repair_epsilon or policy.norm.step

    def plan(self, start: ArrayLike, goal: ArrayLike, options: PlanOptions = PlanOptions()) -> PlanResult:
        run = PlanRun(self.name, self.checker, start, goal)
        s, g, stats, clock = run.start, run.goal, run.stats, run.clock
        checker = self.checker
        timeout = options.timeout_s
        result = rollout(
            s, g,
            step=self.policy.stepper(2 if options.bidirectional else 1),
            is_valid=checker.is_valid,
            motion_is_free=checker.motion_is_free,
            wrap=checker.space.wrap,
            settings=RolloutSettings(
                max_steps=options.max_steps or self.settings.max_steps,
                epsilon=self.epsilon,
                repair_tries=self.settings.repair_tries,
                bidirectional=options.bidirectional,
                repair=options.repair,
            ),
            rng=np.random.default_rng(options.seed),
            out_of_time=(lambda: clock.elapsed() > timeout) if timeout is not None else (lambda: False),
        )
        stats.steps, stats.proposals, stats.repairs = result.steps, result.proposals, result.repairs
        stats.timed_out, stats.direct = result.timed_out, result.direct
        stats.neural_success = result.path is not None
        path = result.path
        clock.lap("rollout")
        message = ""
        if path is None and options.fallback and self.settings.fallback != "none" and not stats.timed_out:
            space = checker.space
            fallback = ompl_plan(
                space.lo, space.hi, s, g,
                is_valid=checker.is_valid, segment_is_free=checker.segment_is_free, algorithm="rrtconnect",
                time_s=self._budget(options, clock), seed=options.seed, continuous=space.continuous,
            )
            clock.lap("fallback")
            stats.fallback = True
            run.planner = "rrtconnect"
            path = fallback.path if fallback.exact else None
            message = "the neural rollout did not connect; RRT-Connect fallback " + (
                "succeeded" if path is not None else "failed"
            )
        elif path is None:
            message = "timed out" if stats.timed_out else "the neural rollout did not connect"
        return run.finish(path, options.rewire, message, shortcuts=self.settings.shortcuts(), seed=options.seed)

    def _budget(self, options: PlanOptions, clock: Clock) -> float:
        budget = self.settings.fallback_time_s
        if options.timeout_s is not None:
            budget = min(budget, max(1e-3, options.timeout_s - clock.elapsed()))
        return budget
