"""PNG drawings for the API: the plane of a point robot, the workspace of a planar arm, a 3D view of a
URDF arm (see `oraclenet.render.spec_png`)."""

from __future__ import annotations

from oraclenet.planners import PlanResult
from oraclenet.render.figures import spec_png
from oraclenet.spec import EnvironmentSpec
from service.registry import PlannerRegistry
from service.schemas import PlanOptionsIn

PNG = "image/png"


def render_png(
    registry: PlannerRegistry, spec: EnvironmentSpec, start: list[float] | None, goal: list[float] | None, planner: str
) -> bytes:
    if start is None or goal is None:
        env = registry.environment(spec)
        return spec_png(spec, env.checker.scene, env.checker.space, spec.name)
    from service.planning import run_plan

    result = run_plan(registry, spec, start, goal, planner, PlanOptionsIn())
    return render_result(registry, spec, result, start, goal)


def render_result(
    registry: PlannerRegistry, spec: EnvironmentSpec, result: PlanResult, start: list[float], goal: list[float]
) -> bytes:
    env = registry.environment(spec)
    title = f"{spec.name}: {result.planner}, length {result.length:.2f}"
    return spec_png(spec, env.checker.scene, env.checker.space, title, [(result.planner, result.path)], (start, goal))
