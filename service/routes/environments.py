from __future__ import annotations

import contextlib
import os
from typing import Annotated, Any

from fastapi import APIRouter, Body, Query, Request, Response, status

from oraclenet.errors import SpecError
from oraclenet.spec import EnvironmentSpec, parse_spec
from runtime.settings import Settings
from service.deps import Authorised, CatalogDep, RegistryDep, SettingsDep, in_planning_thread
from service.errors import QUERY_CODES, ApiError
from service.errors import ErrorCode as E
from service.examples import examples, json_content
from service.rendering import PNG, render_png
from service.schemas import (
    EnvironmentDetail,
    EnvironmentFromMap,
    EnvironmentList,
    EnvironmentSummary,
    ModelVersion,
    NewEnvironment,
    errors,
    links,
)

router = APIRouter(prefix="/environments", tags=["environments"])


def check_limits(spec: EnvironmentSpec, settings: Settings) -> None:
    """Caps from the settings, so one spec cannot ask for more than the machine should give."""
    limits: list[tuple[str, float, float]] = [
        ("oracle.paths", spec.oracle.paths, settings.max_paths),
        # An OMPL oracle has no grid: its nodes_per_axis is unused.
        ("oracle.nodes_per_axis", spec.oracle.nodes_per_axis**spec.dof if spec.oracle.kind == "grid" else 0,
         settings.max_grid_nodes),
        ("network.layers", spec.network.layers, settings.max_layers),
        ("network.units", spec.network.units, settings.max_units),
        ("training.epochs", spec.training.epochs, settings.max_epochs),
        ("training.max_minutes", spec.training.max_minutes, settings.max_train_minutes),
        ("training.threads", spec.training.threads, os.cpu_count() or 1),
        ("training.patience", spec.training.patience, settings.max_epochs),
        ("planner.rrtstar_time_s", spec.planner.rrtstar_time_s, settings.max_plan_time_s),
        ("planner.fallback_time_s", spec.planner.fallback_time_s, settings.max_plan_time_s),
        ("planner.deadline_s", spec.planner.deadline(), settings.max_plan_time_s),
        # An OMPL oracle's worst case is every path spending its whole budget.
        ("oracle.paths × oracle.ompl_time_s",
         spec.oracle.paths * spec.oracle.ompl_time_s if spec.oracle.kind == "ompl" else 0, settings.max_oracle_cpu_s),
        ("aggregation.rounds × aggregation.finetune_minutes",
         spec.aggregation.rounds * spec.aggregation.finetune_minutes, settings.max_train_minutes),
    ]
    for field, value, cap in limits:
        if value > cap:
            what = "grid nodes (nodes_per_axis ** dof)" if field == "oracle.nodes_per_axis" else field
            raise ApiError("LIMIT_EXCEEDED", f"{what} is {value}; this server allows at most {cap}", field)


def _spec_from_map(body: EnvironmentFromMap) -> EnvironmentSpec:
    """The spec an occupancy map makes, with the body's settings over the import's defaults."""
    import base64
    import binascii

    from oraclenet.occupancy import read_map, spec_from_map

    source = body.occupancy
    try:
        raw = base64.b64decode(source.data, validate=True)
    except (binascii.Error, ValueError):
        raise ApiError("INVALID_SPEC", "occupancy.data is not base64", "occupancy.data") from None
    try:
        grid = read_map(raw, source.format, source.model_dump(exclude={"format", "data"}))
        data = spec_from_map(grid, body.name, body.description, body.robot_radius)
        for key in ("oracle", "training", "network", "planner", "aggregation"):
            given = getattr(body, key)
            if given:
                data[key] = {**data.get(key, {}), **given}
        return parse_spec(data)
    except SpecError as e:
        raise ApiError("INVALID_SPEC", e.message, "occupancy") from e


FREE_SPACE_SAMPLES = 2000


def _refuse_without_free_space(spec: EnvironmentSpec) -> None:
    """422 where no random configuration of the space is free (an obstacle filling it, an arm that
    always hits itself): nothing could be planned, and a dataset job would search for free states forever."""
    import numpy as np

    from oraclenet.robots import collision_checker

    checker = collision_checker(spec)
    samples = checker.space.sample(np.random.default_rng(0), FREE_SPACE_SAMPLES)
    if not checker.are_valid(samples).any():
        raise ApiError("INVALID_SPEC", f"none of {FREE_SPACE_SAMPLES} random configurations is free: the obstacles "
                       "(or the robot itself) fill the space", "obstacles")


def _summary(catalog: CatalogDep, name: str, builtin: bool) -> EnvironmentSummary:
    spec = catalog.get(name)
    version = catalog.store.active_version(name)
    return EnvironmentSummary(
        name=name, builtin=builtin, description=spec.description, robot=spec.robot.kind, dof=spec.dof,
        trained=version is not None, active_version=version,
    )


@router.get(
    "",
    response_model=EnvironmentList,
    responses={200: {"content": json_content("environment_list")}},
    operation_id="listEnvironments",
    summary="Built-in and user environments",
)
def list_environments(catalog: CatalogDep) -> EnvironmentList:
    """Every environment this server knows, built-in first, with its robot, its c-space's dimension and
    whether a trained model serves it (`active_version`)."""
    return EnvironmentList(environments=[_summary(catalog, e.name, e.builtin) for e in catalog.entries()])


@router.post(
    "",
    status_code=status.HTTP_201_CREATED,
    response_model=EnvironmentDetail,
    responses={
        201: {
            "content": json_content("environment_created"),
            "links": {
                **links("name", "$response.body#/name", {
                    "getEnvironment": "the environment just created",
                    "submitJob": "train it: a `pipeline` job makes its dataset, then its model",
                    "renderEnvironment": "draw it",
                    "deleteEnvironment": "delete it, with its datasets, models and jobs",
                }),
                "plan": {
                    "operationId": "plan",
                    "requestBody": {
                        "environment": "$response.body#/name",
                        "start": ["$response.body#/spec/bounds/0/0", "$response.body#/spec/bounds/1/0"],
                        "goal": ["$response.body#/spec/bounds/0/1", "$response.body#/spec/bounds/1/1"],
                        "planner": "astar",
                    },
                    "description": "plan across it, corner to corner (a 2D environment; A* once its grid is built, "
                    "OracleNet once trained)",
                },
            },
        },
        **errors(
            E.UNAUTHORIZED, E.ENVIRONMENT_EXISTS, E.PAYLOAD_TOO_LARGE, E.INVALID_SPEC, E.VALIDATION_ERROR,
            E.LIMIT_EXCEEDED, E.QUOTA_EXCEEDED,
        ),
    },
    dependencies=[Authorised],
    operation_id="createEnvironment",
    summary="Create an environment from a spec (geometry inline)",
)
def create_environment(
    body: Annotated[NewEnvironment, Body(openapi_examples=examples("environment_spec_2d", "environment_from_map"))],
    catalog: CatalogDep,
    settings: SettingsDep,
    response: Response,
) -> EnvironmentDetail:
    """Add a user environment: its bounds, robot (a point, a planar arm or a URDF arm), obstacles with
    their geometry inline, and the settings of its oracle, network, training and planner; or an
    occupancy map (a ROS `map_server` image or a MovingAI `.map`, in base64), whose occupied cells
    become boxes. It is checked (finite, within this server's caps, with free space to plan in)
    before it is stored; it has no model until a `pipeline` job has trained one. `Location` names
    the new environment."""
    spec = body if isinstance(body, EnvironmentSpec) else _spec_from_map(body)
    for i, obstacle in enumerate(spec.obstacles):  # before parse_spec, which refuses them without naming the field
        if getattr(obstacle, "file", None) is not None:
            raise ApiError("INVALID_SPEC", "file paths are not accepted; send the mesh inline", f"obstacles.{i}.file")
    try:
        spec = parse_spec(spec.model_dump(mode="json"))  # refuses mesh file paths
    except SpecError as e:
        raise ApiError("INVALID_SPEC", e.message) from e
    check_limits(spec, settings)
    users = sum(1 for e in catalog.entries() if not e.builtin)
    if users >= settings.max_user_environments:
        raise ApiError("QUOTA_EXCEEDED", f"{users} user environments; at most {settings.max_user_environments}: "
                       "delete one first", headers={"Retry-After": str(settings.retry_after_s)})
    try:
        from oraclenet.collision.scene import Scene

        Scene(spec)  # geometry that cannot be built (e.g. unreadable mesh data) fails here, not in a job
    except SpecError as e:
        raise ApiError("INVALID_SPEC", e.message) from e
    _refuse_without_free_space(spec)
    catalog.create(spec)
    response.headers["Location"] = f"/environments/{spec.name}"
    return get_environment(spec.name, catalog)


@router.get(
    "/{name}",
    response_model=EnvironmentDetail,
    responses={
        200: {"content": json_content("environment_detail")},
        **errors(E.UNKNOWN_ENVIRONMENT, E.VALIDATION_ERROR),
    },
    operation_id="getEnvironment",
    summary="An environment's spec and models",
)
def get_environment(name: str, catalog: CatalogDep) -> EnvironmentDetail:
    """The environment's full spec, its hashes (the spec's, and the world's that models are tied to),
    and every stored model version with its training figures; `active` marks the one that serves."""
    spec = catalog.get(name)
    models = []
    for info in catalog.store.versions(name):
        metrics: dict[str, Any] = info.get("metrics") or {}
        models.append(
            ModelVersion(
                version=info["version"], active=info["active"], spec_hash=info.get("spec_hash", ""),
                network=(info.get("network") or None), best_val_loss=metrics.get("best_val_loss"),
                train_time_s=metrics.get("train_time_s"), epochs_run=metrics.get("epochs_run"),
                command=info.get("command"),
            )
        )
    return EnvironmentDetail(
        name=name, builtin=catalog.is_builtin(name), trained=catalog.store.active_version(name) is not None,
        spec_hash=spec.spec_hash(), world_hash=spec.world_hash(), spec=spec, models=models,
    )


@router.delete(
    "/{name}",
    status_code=status.HTTP_204_NO_CONTENT,
    responses=errors(E.UNAUTHORIZED, E.BUILTIN_ENVIRONMENT, E.UNKNOWN_ENVIRONMENT, E.VALIDATION_ERROR),
    dependencies=[Authorised],
    operation_id="deleteEnvironment",
    summary="Delete a user environment with its datasets and models",
)
def delete_environment(name: str, request: Request, catalog: CatalogDep, registry: RegistryDep) -> Response:
    """Cancel every job of the environment, then delete its spec, datasets and models. Built-in
    environments cannot be deleted (403)."""
    if catalog.is_builtin(name):
        catalog.delete(name)  # raises BUILTIN_ENVIRONMENT
    catalog.get(name)  # 404 before touching the queue
    _cancel_jobs(request, name)
    catalog.delete(name)
    registry.forget(name)
    return Response(status_code=status.HTTP_204_NO_CONTENT)


def _cancel_jobs(request: Request, name: str) -> None:
    """Best effort: with no queue reachable there is nothing queued to cancel from here."""
    import redis

    connection = request.app.state.redis
    if connection is None:
        return
    from runtime.cancellation import cancel_jobs_of
    from runtime.queue import get_queue

    with contextlib.suppress(redis.exceptions.RedisError, OSError):
        cancel_jobs_of(connection, get_queue(connection, request.app.state.settings), name)


def _point(text: str | None, which: str) -> list[float] | None:
    if text is None:
        return None
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise ApiError(f"{which.upper()}_STATE_INVALID", f"{which} must be comma-separated numbers", which) from None


@router.get(
    "/{name}/render.png",
    response_class=Response,
    responses={
        200: {"content": {PNG: {}}, "description": "a PNG drawing"},
        **errors(
            E.UNKNOWN_ENVIRONMENT, E.MODEL_NOT_TRAINED, E.GRID_NOT_BUILT, E.PLANNER_UNAVAILABLE, *QUERY_CODES,
            E.PLANNING_FAILED, E.VALIDATION_ERROR, E.ARTIFACT_INVALID, E.TIMED_OUT,
        ),
    },
    operation_id="renderEnvironment",
    summary="Draw an environment, and the planned path when start and goal are given",
)
async def render_environment(
    request: Request,
    name: str,
    catalog: CatalogDep,
    registry: RegistryDep,
    start: Annotated[str | None, Query(description="comma-separated, e.g. 10,10", max_length=512)] = None,
    goal: Annotated[str | None, Query(description="comma-separated, e.g. 90,90", max_length=512)] = None,
    planner: Annotated[str, Query(pattern="^(oraclenet|astar|rrtstar|rrtconnect)$")] = "oraclenet",
) -> Response:
    """A PNG of the environment: the map of a point robot's world, or a planar arm in its workspace
    (a URDF arm in a fixed 3D view with its end-effector's trace). Given both `start` and `goal`, the
    path `planner` finds is drawn over it, as `POST /plan` would answer it."""
    spec = catalog.get(name)
    s, g = _point(start, "start"), _point(goal, "goal")
    if (s is None) != (g is None):
        raise ApiError("VALIDATION_ERROR", "give both start and goal, or neither", "start" if s is None else "goal")
    png = await in_planning_thread(request, render_png, registry, spec, s, g, planner)
    return Response(png, media_type=PNG)
