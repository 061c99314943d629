"""Request and response models, in families: errors, health, environments, jobs, planning."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from oraclenet.spec import EnvironmentSpec


class _Out(BaseModel):
    model_config = ConfigDict(extra="forbid")


# --- errors -------------------------------------------------------------------------------------


class ErrorDetail(_Out):
    code: str = Field(description="machine-readable, e.g. START_STATE_IN_COLLISION")
    message: str
    field: str | None = Field(default=None, description="the request field at fault, dotted")


class ErrorResponse(_Out):
    error: ErrorDetail


def errors(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """The `responses=` entry documenting error statuses of a route."""
    descriptions = {
        401: "missing or wrong bearer token (only when ORACLENET_API_KEY is set)",
        403: "forbidden for built-in environments",
        404: "no such environment or job",
        406: "the Accept header names no type this route produces",
        409: "conflict with the current state",
        413: "request body too large",
        422: "invalid request, start or goal, or no path found",
        429: "a quota is full (user environments, or jobs not ended yet): try again after Retry-After",
        503: "the job queue or model store is unavailable",
        504: "the plan ran out of time",
    }
    return {s: {"model": ErrorResponse, "description": descriptions.get(s, "error")} for s in statuses}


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
    active_version: str | None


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


# --- jobs ---------------------------------------------------------------------------------------

JobKind = Literal["dataset", "train", "benchmark", "pipeline"]


class JobRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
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
    model_config = ConfigDict(extra="forbid")
    bidirectional: bool = True
    repair: bool = True
    rewire: bool = True
    fallback: bool = True
    max_steps: int | None = Field(default=None, ge=1, le=10_000)
    seed: int | None = Field(default=None, ge=0, le=2**32 - 1)
    timeout_ms: int | None = Field(default=None, ge=1, le=60_000)


class PlanRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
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


class PlanOut(_Out):
    path: list[list[float]]
    success: bool
    length: float
    planner: str
    stats: PlanStatsOut
    timings: dict[str, float]
    message: str = ""


class BatchQuery(BaseModel):
    model_config = ConfigDict(extra="forbid")
    start: list[float] = Field(max_length=64)
    goal: list[float] = Field(max_length=64)
    seed: int | None = Field(default=None, ge=0, le=2**32 - 1, description="this query's seed (default: options.seed)")


class PlanBatchRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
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
