"""PNG drawings for the API (2D environments)."""

from __future__ import annotations

from oraclenet.planning import PlanResult
from oraclenet.render import environment_png
from oraclenet.spec import EnvironmentSpec
from service.errors import ApiError
from service.registry import PlannerRegistry
from service.schemas import PlanOptionsIn

PNG = "image/png"


def _drawable(spec: EnvironmentSpec) -> None:
    if spec.robot.kind != "point":
        raise ApiError(
            "NOT_RENDERABLE", f"drawing is available for 2D point-robot environments, not {spec.robot.kind!r}"
        )


def render_png(
    registry: PlannerRegistry, spec: EnvironmentSpec, start: list[float] | None, goal: list[float] | None, planner: str
) -> bytes:
    _drawable(spec)
    if start is None or goal is None:
        env = registry.environment(spec)
        return environment_png(env.checker.scene, env.checker.space, spec.name)
    from service.planning import run_plan

    result = run_plan(registry, spec, start, goal, planner, PlanOptionsIn())
    return render_result(registry, spec, result, start, goal)


def render_result(
    registry: PlannerRegistry, spec: EnvironmentSpec, result: PlanResult, start: list[float], goal: list[float]
) -> bytes:
    _drawable(spec)
    env = registry.environment(spec)
    title = f"{spec.name}: {result.planner}, length {result.length:.2f}"
    return environment_png(env.checker.scene, env.checker.space, title, [(result.planner, result.path)], (start, goal))
