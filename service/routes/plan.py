from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Header, Request
from fastapi.responses import JSONResponse, Response

from service.deps import BatcherDep, CatalogDep, RegistryDep, SettingsDep, in_planning_thread, lane_of
from service.errors import QUERY_CODES, ApiError
from service.errors import ErrorCode as E
from service.examples import examples, json_content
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
        200: {
            "content": {
                **json_content("plan_2d_response", "plan_arm_response", "plan_routes_response", "plan_user_response"),
                PNG: {},
            },
            "description": "the plan as JSON, or drawn as PNG with `Accept: image/png`",
        },
        **errors(
            E.UNKNOWN_ENVIRONMENT, E.MODEL_NOT_TRAINED, E.GRID_NOT_BUILT, E.PLANNER_UNAVAILABLE, E.PAYLOAD_TOO_LARGE,
            *QUERY_CODES, E.PLANNING_FAILED, E.VALIDATION_ERROR, E.ARTIFACT_INVALID, E.TIMED_OUT,
        ),
    },
    operation_id="plan",
    summary="Plan a path between two configurations",
)
async def plan(
    request: Request,
    body: Annotated[
        PlanRequest,
        Body(openapi_examples=examples("plan_2d_request", "plan_arm_request", "plan_routes_request",
                                       "plan_user_request")),
    ],
    catalog: CatalogDep,
    registry: RegistryDep,
    batcher: BatcherDep,
    accept: Annotated[str | None, Header()] = None,
) -> Any:
    """Plan from `start` to `goal` in a built-in or user environment. The default planner, OracleNet,
    rolls the environment's trained network out from both ends, repairs waypoints that land in
    collision, and rewires the stitched path; `stats` says how much of the answer was the network's
    (`direct` when one straight motion sufficed, `fallback` when RRT-Connect had to finish it).
    `astar`, `rrtstar` and `rrtconnect` plan the same query with the oracle and the sampling planners.
    With `Accept: image/png` the answer is the path drawn over the environment (2D and planar arms)."""
    spec = catalog.get(body.environment)
    if batcher is not None and body.planner == "oraclenet":
        result = await batcher.plan(spec, body.start, body.goal, body.options)
    else:
        result = await in_planning_thread(
            request, run_plan, registry, spec, body.start, body.goal, body.planner, body.options,
            lane=lane_of(body.planner),
        )
    if _wants_png(accept):
        png = await in_planning_thread(request, render_result, registry, spec, result, body.start, body.goal)
        return Response(png, media_type=PNG)
    return JSONResponse(result.to_dict())


@router.post(
    "/plan/batch",
    response_model=PlanBatchOut,
    responses={
        200: {"content": json_content("plan_batch_response")},
        **errors(
            E.UNKNOWN_ENVIRONMENT, E.MODEL_NOT_TRAINED, E.GRID_NOT_BUILT, E.PLANNER_UNAVAILABLE, E.PAYLOAD_TOO_LARGE,
            E.VALIDATION_ERROR, E.LIMIT_EXCEEDED, E.ARTIFACT_INVALID,
        ),
    },
    operation_id="planBatch",
    summary="Plan many queries in one environment at once",
    description="Each query is answered in `results`, in order, with its plan or the error code it would have "
    "got alone; the batch itself fails only for what concerns all of it (an unknown environment, no trained "
    "model, too many queries). OracleNet steps every query's branches through one network call per step.",
)
async def plan_batch(
    request: Request,
    body: Annotated[PlanBatchRequest, Body(openapi_examples=examples("plan_batch_request"))],
    catalog: CatalogDep, registry: RegistryDep, settings: SettingsDep
) -> Any:
    if len(body.queries) > settings.max_batch_queries:
        raise ApiError("LIMIT_EXCEEDED", f"{len(body.queries)} queries; at most {settings.max_batch_queries} a batch",
                       "queries")
    spec = catalog.get(body.environment)
    queries = [(q.start, q.goal, q.seed) for q in body.queries]
    return await in_planning_thread(request, run_plan_batch, registry, spec, queries, body.planner, body.options,
                                    lane=lane_of(body.planner))
