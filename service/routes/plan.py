from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Header, Request
from fastapi.responses import Response

from service.deps import BatcherDep, CatalogDep, RegistryDep, SettingsDep, in_planning_thread, lane_of
from service.errors import QUERY_CODES, ApiError
from service.errors import ErrorCode as E
from service.examples import examples, json_content
from service.planning import run_plan, run_plan_batch
from service.rendering import PNG, render_result
from service.responses import PlanJSONResponse, plan_content
from service.schemas import PlanBatchOut, PlanBatchRequest, PlanOut, PlanRequest, errors

router = APIRouter(tags=["planning"])


JSON = "application/json"


def _answer_type(accept: str | None) -> str:
    """What `POST /plan` answers in: of JSON and PNG, the one `accept` weighs highest (a type weighs
    what the most specific range that names it says; `q=0` refuses it), the one listed first on a tie,
    JSON without the header. 406 NOT_ACCEPTABLE, before any planning, where it takes neither."""
    if not accept:
        return JSON
    ranges: list[tuple[str, float, int]] = []  # (range, weight, position)
    for position, part in enumerate(accept.split(",")):
        kind, *params = (field.strip() for field in part.split(";"))
        weight = 1.0
        for param in params:
            name, _, value = param.partition("=")
            if name.strip().lower() == "q":
                try:
                    weight = float(value)
                except ValueError:
                    weight = 0.0  # a weight that does not parse accepts nothing
        if kind:
            ranges.append((kind.lower(), weight, position))
    best: tuple[tuple[float, int], str] | None = None
    for offered in (JSON, PNG):
        names = {offered: 3, offered.split("/")[0] + "/*": 2, "*/*": 1}  # how specific each range is
        matching = [(names[kind], weight, position) for kind, weight, position in ranges if kind in names]
        if not matching:
            continue
        _, weight, position = max(matching)
        if weight > 0 and (best is None or (weight, -position) > best[0]):
            best = ((weight, -position), offered)
    if best is None:
        raise ApiError("NOT_ACCEPTABLE", f"this route answers {JSON} or {PNG}; the request's Accept takes neither")
    return best[1]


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
            *QUERY_CODES, E.PLANNING_FAILED, E.VALIDATION_ERROR, E.ARTIFACT_INVALID, E.TIMED_OUT, E.NOT_ACCEPTABLE,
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
    answer_type = _answer_type(accept)
    spec = catalog.get(body.environment)
    if batcher is not None and body.planner == "oraclenet":
        result = await batcher.plan(spec, body.start, body.goal, body.options)
    else:
        result = await in_planning_thread(
            request, run_plan, registry, spec, body.start, body.goal, body.planner, body.options,
            lane=lane_of(body.planner),
        )
    if answer_type == PNG:
        png = await in_planning_thread(request, render_result, registry, spec, result, body.start, body.goal)
        return Response(png, media_type=PNG)
    return PlanJSONResponse(plan_content(result))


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
    # answered as built (`run_plan_batch` follows `PlanBatchOut`), not validated against it again
    return PlanJSONResponse(await in_planning_thread(request, run_plan_batch, registry, spec, queries, body.planner,
                                                     body.options, lane=lane_of(body.planner)))
