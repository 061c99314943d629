"""Request and response models, in families: errors, health, environments, jobs, planning."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag

from oraclenet.spec import NAME_PATTERN, EnvironmentSpec
from service.errors import CODES, ErrorCode
from service.examples import error_example

# Requests are strict: `true` is not a seed, nor "5" a step count (lax pydantic would coerce both,
# and accept what the document refuses).
_REQUEST = ConfigDict(extra="forbid", strict=True)


class _Out(BaseModel):
    model_config = ConfigDict(extra="forbid")


# --- errors -------------------------------------------------------------------------------------


class ErrorDetail(_Out):
    code: ErrorCode = Field(description="machine-readable and stable: what went wrong")
    message: str = Field(description="for people: what was wrong and, where it helps, what to do")
    field: str | None = Field(default=None, description="the request field at fault, dotted")


class ErrorResponse(_Out):
    """Every error: one body shape, whatever the status."""

    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"examples": [error_example(ErrorCode.UNKNOWN_ENVIRONMENT)["value"]]}
    )
    error: ErrorDetail


def errors(*codes: ErrorCode) -> dict[int | str, dict[str, Any]]:
    """The `responses=` entry of a route's errors: under each status the codes the route can answer
    with there, each with an example body."""
    by_status: dict[int, list[ErrorCode]] = {}
    for code in codes:
        by_status.setdefault(CODES[code][0], []).append(code)
    out: dict[int | str, dict[str, Any]] = {}
    for status in sorted(by_status):
        listed = by_status[status]
        out[status] = {
            "model": ErrorResponse,
            "description": "; ".join(f"`{c.value}`: {CODES[c][1]}" for c in listed),
            "content": {"application/json": {"examples": {c.value: error_example(c) for c in listed}}},
        }
    return out


def links(parameter: str, source: str, described: dict[str, str]) -> dict[str, dict[str, Any]]:
    """OpenAPI links from a response to each operation of `described` (its id -> what it does next),
    passing `source`, a runtime expression into the response, as its path parameter `parameter`."""
    return {
        operation: {"operationId": operation, "parameters": {parameter: source}, "description": description}
        for operation, description in described.items()
    }


# --- health -------------------------------------------------------------------------------------


class HealthOut(_Out):
    status: Literal["ok"]
    version: str
    uptime_s: float


class Check(_Out):
    ok: bool
    detail: str


class ReadyOut(_Out):
    ready: bool
    redis: Check
    model_store: Check


# --- environments -------------------------------------------------------------------------------


class EnvironmentSummary(_Out):
    name: str
    builtin: bool
    description: str
    robot: str
    dof: int
    trained: bool
    active_version: str | None = None


class EnvironmentList(_Out):
    environments: list[EnvironmentSummary]


class ModelVersion(_Out):
    version: str
    active: bool
    spec_hash: str
    network: dict[str, Any] | None = None
    best_val_loss: float | None = None
    train_time_s: float | None = None
    epochs_run: int | None = None
    command: str | None = None


class EnvironmentDetail(_Out):
    name: str
    builtin: bool
    trained: bool
    spec_hash: str
    world_hash: str
    spec: EnvironmentSpec
    models: list[ModelVersion]


class OccupancySource(BaseModel):
    """An occupancy map file: a ROS `map_server` image (PGM or PNG) with its YAML's values, or a
    MovingAI `.map` grid."""

    model_config = _REQUEST
    format: Literal["ros", "movingai"]
    data: str = Field(max_length=1_500_000, description="the file's bytes in base64: the image, or the .map text")
    resolution: float = Field(default=1.0, gt=0, le=1000, description="ros: metres a cell")
    origin: list[float] = Field(default=[0.0, 0.0, 0.0], min_length=2, max_length=3,
                                description="ros: the lower-left corner [x, y, yaw]; yaw must be 0")
    occupied_thresh: float = Field(default=0.65, ge=0, le=1, description="ros: occupied above this")
    free_thresh: float = Field(default=0.196, ge=0, le=1, description="ros: free below this (between: unknown, "
                               "counted as occupied)")
    negate: bool = Field(default=False, description="ros: white is occupied")


class EnvironmentFromMap(BaseModel):
    """An environment made from an occupancy map: its occupied cells merged into boxes, its bounds the
    map's, a point robot; the other settings as in a spec (defaults where left out)."""

    model_config = _REQUEST
    name: str = Field(pattern=NAME_PATTERN)
    description: str = Field(default="", max_length=2000)
    occupancy: OccupancySource
    robot_radius: float = Field(default=0.0, ge=0, le=1000)
    oracle: dict[str, Any] | None = Field(default=None, description="oracle settings, over the import's defaults")
    training: dict[str, Any] | None = None
    network: dict[str, Any] | None = None
    planner: dict[str, Any] | None = None
    aggregation: dict[str, Any] | None = None


def _spec_or_map(value: Any) -> str:
    return "map" if isinstance(value, dict) and "occupancy" in value else "spec"


# The body of `POST /environments`: a spec, or a map (told apart by `occupancy`, so that a bad spec is
# reported against the spec's fields alone, not against both shapes). The tags are service.errors'
# BODY_TAGS, which it drops from an error's location.
NewEnvironment = Annotated[
    Annotated[EnvironmentSpec, Tag("spec")] | Annotated[EnvironmentFromMap, Tag("map")],
    Discriminator(_spec_or_map),
]


# --- jobs ---------------------------------------------------------------------------------------

JobKind = Literal["dataset", "train", "benchmark", "pipeline"]


class JobRequest(BaseModel):
    model_config = _REQUEST
    kind: JobKind
    paths: int | None = Field(default=None, ge=10, description="dataset size (default: the spec's)")
    queries: int = Field(default=100, ge=1, description="benchmark queries")


class JobOut(_Out):
    id: str
    kind: str | None
    env: str | None
    status: str
    stage: str | None = None
    progress: float = 0.0
    loss: float | None = None
    val_loss: float | None = None
    epoch: int | None = None
    epochs: int | None = None
    eta_s: float | None = None
    message: str | None = None
    result: dict[str, Any] | None = None
    error: str | None = None
    enqueued_at: str | None = None
    started_at: str | None = None
    ended_at: str | None = None
    depends_on: list[str] = []


class JobList(_Out):
    jobs: list[JobOut]
    next_before: float | None = Field(default=None, description="pass as `before` for the next page; null: last page")


# --- planning -----------------------------------------------------------------------------------

PlannerName = Literal["oraclenet", "astar", "rrtstar", "rrtconnect"]


class PlanOptionsIn(BaseModel):
    model_config = _REQUEST
    bidirectional: bool = True
    repair: bool = True
    rewire: bool = True
    fallback: bool = True
    max_steps: int | None = Field(default=None, ge=1, le=10_000)
    seed: int | None = Field(default=None, ge=0, le=2**32 - 1)
    timeout_ms: int | None = Field(default=None, ge=1, le=60_000)
    other_routes: bool | None = Field(default=None, description=(
        "OracleNet: where the path is long for its ends, also roll the network out one way from start and "
        "from goal, and return the shortest path: shorter paths, at more time. Omitted or null: the "
        "environment's setting (planner.other_routes)"))


class PlanRequest(BaseModel):
    model_config = _REQUEST
    environment: str = Field(max_length=64)
    start: list[float] = Field(max_length=64)
    goal: list[float] = Field(max_length=64)
    planner: PlannerName = "oraclenet"
    options: PlanOptionsIn = PlanOptionsIn()


class PlanStatsOut(_Out):
    steps: int = Field(description="network steps; each advances every branch once")
    proposals: int = Field(description="waypoints the network proposed, over all branches and steps")
    repairs: int = Field(description="proposals that landed in collision and were replaced by a repair step")
    collision_checks: int
    waypoints_before_rewire: int
    neural_success: bool = Field(description="the network's rollout (with repair) joined start and goal")
    fallback: bool = Field(description="the path came from the fallback planner (RRT-Connect)")
    timed_out: bool
    direct: bool = Field(description="one free straight motion joined start and goal; the network never stepped")
    rollouts: int = Field(description="the network's rollouts this plan ran: 1, or 3 where it also tried the one-way "
                          "routes (options.other_routes); steps, proposals and repairs add up all of theirs")
    route: Literal["bidirectional", "from_start", "from_goal"] | None = Field(
        description="which rollout's path the plan returns: both ways, or one way from start or from goal; "
        "null: none of the network's")


class PlanOut(_Out):
    path: list[list[float]]
    success: bool
    length: float
    planner: str
    stats: PlanStatsOut
    timings: dict[str, float]
    message: str = ""


class BatchQuery(BaseModel):
    model_config = _REQUEST
    start: list[float] = Field(max_length=64)
    goal: list[float] = Field(max_length=64)
    seed: int | None = Field(default=None, ge=0, le=2**32 - 1, description="this query's seed (default: options.seed)")


class PlanBatchRequest(BaseModel):
    model_config = _REQUEST
    environment: str = Field(max_length=64)
    queries: list[BatchQuery] = Field(min_length=1, max_length=256, description="at most 256, or the service's "
                                      "lower `max_batch_queries`")
    planner: PlannerName = "oraclenet"
    options: PlanOptionsIn = PlanOptionsIn()


class BatchItemOut(_Out):
    """One query's answer: its plan, or the error it would have got alone (with the HTTP status)."""

    ok: bool
    plan: PlanOut | None = None
    error: ErrorDetail | None = None
    status: int = Field(description="the status this query alone would have answered with")


class PlanBatchOut(_Out):
    results: list[BatchItemOut]
    succeeded: int
    time_s: float = Field(description="the whole batch's planning time")
