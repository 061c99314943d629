"""Planners behind one interface (`Planner.plan(start, goal, options) -> PlanResult`): OracleNet (the
paper's bidirectional rollout, `rollout`, with its fallback), A* on the oracle's grid, and OMPL's RRT*
and RRT-Connect. `common` holds what they share: options, the typed result, query validation."""

from oraclenet.planners.astar import AStarPlanner
from oraclenet.planners.common import (
    PLANNERS,
    Planner,
    PlanOptions,
    PlanResult,
    PlanStats,
    validate_queries,
    validate_query,
)
from oraclenet.planners.neural import OracleNetPlanner
from oraclenet.planners.rollout import RepairDraws, Rollout, RolloutSettings, repair_steps, rollout, rollout_many
from oraclenet.planners.sampling import OmplPlanner

__all__ = [
    "PLANNERS",
    "AStarPlanner",
    "OmplPlanner",
    "OracleNetPlanner",
    "PlanOptions",
    "PlanResult",
    "PlanStats",
    "Planner",
    "RepairDraws",
    "Rollout",
    "RolloutSettings",
    "rollout",
    "rollout_many",
    "repair_steps",
    "validate_queries",
    "validate_query",
]
