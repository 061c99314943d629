from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Header, Request
from fastapi.responses import JSONResponse, Response

from service.deps import CatalogDep, RegistryDep, in_planning_thread
from service.planning import run_plan
from service.rendering import PNG, render_result
from service.schemas import PlanOut, PlanRequest, errors

router = APIRouter(tags=["planning"])


def _wants_png(accept: str | None) -> bool:
    """PNG only when the client prefers it to JSON (e.g. `Accept: image/png`)."""
    if not accept:
        return False
    kinds = [part.split(";")[0].strip().lower() for part in accept.split(",")]
    return PNG in kinds and ("application/json" not in kinds or kinds.index(PNG) < kinds.index("application/json"))


@router.post(
    "/plan",
    response_model=PlanOut,
    responses={
        200: {"content": {PNG: {}}, "description": "the plan as JSON, or drawn as PNG with `Accept: image/png`"},
        **errors(404, 409, 413, 422, 504),
    },
    summary="Plan a path between two configurations",
)
async def plan(
    request: Request,
    body: PlanRequest,
    catalog: CatalogDep,
    registry: RegistryDep,
    accept: Annotated[str | None, Header()] = None,
) -> Any:
    spec = catalog.get(body.environment)
    result = await in_planning_thread(
        request, run_plan, registry, spec, body.start, body.goal, body.planner, body.options
    )
    if _wants_png(accept):
        png = await in_planning_thread(request, render_result, registry, spec, result, body.start, body.goal)
        return Response(png, media_type=PNG)
    return JSONResponse(result.to_dict())
