from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Header, Request
from fastapi.responses import JSONResponse, Response

from service.deps import BatcherDep, CatalogDep, RegistryDep, SettingsDep, in_planning_thread
from service.errors import ApiError
from service.planning import run_plan, run_plan_batch
from service.rendering import PNG, render_result
from service.schemas import PlanBatchOut, PlanBatchRequest, PlanOut, PlanRequest, errors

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
    batcher: BatcherDep,
    accept: Annotated[str | None, Header()] = None,
) -> Any:
    spec = catalog.get(body.environment)
    if batcher is not None and body.planner == "oraclenet":
        result = await batcher.plan(spec, body.start, body.goal, body.options)
    else:
        result = await in_planning_thread(
            request, run_plan, registry, spec, body.start, body.goal, body.planner, body.options
        )
    if _wants_png(accept):
        png = await in_planning_thread(request, render_result, registry, spec, result, body.start, body.goal)
        return Response(png, media_type=PNG)
    return JSONResponse(result.to_dict())


@router.post(
    "/plan/batch",
    response_model=PlanBatchOut,
    responses=errors(404, 409, 413, 422),
    summary="Plan many queries in one environment at once",
    description="Each query is answered in `results`, in order, with its plan or the error code it would have "
    "got alone; the batch itself fails only for what concerns all of it (an unknown environment, no trained "
    "model, too many queries). OracleNet steps every query's branches through one network call per step.",
)
async def plan_batch(
    request: Request, body: PlanBatchRequest, catalog: CatalogDep, registry: RegistryDep, settings: SettingsDep
) -> Any:
    if len(body.queries) > settings.max_batch_queries:
        raise ApiError("LIMIT_EXCEEDED", f"{len(body.queries)} queries; at most {settings.max_batch_queries} a batch",
                       "queries")
    spec = catalog.get(body.environment)
    queries = [(q.start, q.goal, q.seed) for q in body.queries]
    return await in_planning_thread(request, run_plan_batch, registry, spec, queries, body.planner, body.options)
