"""The settings of a spec that shape its oracle, network, training and planner."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from oraclenet.geometry.paths import Shortcuts
from oraclenet.spec.base import Positive, Strict

__all__ = [
    "HASH_NEUTRAL_DEFAULTS", "SERVING_ONLY", "AggregationSettings", "CollisionSettings", "NetworkSettings",
    "OracleSettings", "PlannerSettings", "TrainingSettings",
]


class CollisionSettings(Strict):
    """`resolution` is the largest c-space step between checked configurations along a segment.

    Robots whose swept volume FCL can check exactly (the point robot) check segments exactly, which is
    at least as strict as any resolution.
    """

    resolution: Positive = 0.5


class OracleSettings(Strict):
    """How the oracle's dataset is made.

    `grid`: A* optimal paths (many-goal Dijkstra) on a grid of `nodes_per_axis` per axis. Each
    Dijkstra search answers every target at once, so `targets_per_source` > 1 draws that many targets
    per source node (and reverses half the paths, so starts are as varied as goals): the cost falls by
    that factor with the paths still optimal. None: every pair drawn independently.

    `ompl`: for c-spaces too large for a grid, `ompl_planner` between random valid configurations,
    simplified (shortcut) within `ompl_time_s` per path; the shortest of `ompl_tries` independent runs
    (one run's paths of a query differ in length from run to run: benchmarks/oracle_consistency.md).

    `edge_resolution` trades the grid's build time for how finely its edges are checked.

    `shards`: the dataset is made in that many independent parts (separate queue jobs, so more
    workers make it faster); the result is the same however many run at once.

    `clearance` (grid oracle): paths that keep that c-space distance from obstacles where there is room,
    instead of grazing them; the network then lands fewer steps inside obstacles, and its paths are a
    little longer (benchmarks/capacity.md measures both). None: optimal paths. `sphere_clearance` (OMPL
    oracle, URDF arm): the same in metres, between the arm's covering spheres and the scene
    (`oraclenet.oracle.sphere_clearance`). `sphere_clearance_floor`: where a query's ends are not that
    clear, the distance halves, down to this floor, until they are (None: the plain checks at once).
    """

    kind: Literal["grid", "ompl"] = "grid"
    nodes_per_axis: int = Field(default=100, ge=2, le=2000)
    connectivity: Literal["orthogonal", "full"] = "full"
    # The c-space step at which grid edges are checked; None: the collision resolution. A coarser step
    # makes large grids affordable; the planners still check every motion they output at the resolution.
    edge_resolution: float | None = Field(default=None, gt=0)
    paths: int = Field(default=20_000, ge=10, le=2_000_000)
    targets_per_source: int | None = Field(default=None, ge=1, le=100_000)
    shards: int = Field(default=1, ge=1, le=64)
    ompl_planner: Literal["rrtconnect", "rrtstar"] = "rrtconnect"
    ompl_time_s: float = Field(default=1.0, gt=0, le=60)
    ompl_tries: int = Field(default=1, ge=1, le=64)
    validation_fraction: float = Field(default=0.2, gt=0, lt=0.9)
    shorten: bool = True
    resample_step: float | None = Field(default=2.0, gt=0)
    seed: int = 0
    clearance: float | None = Field(default=None, gt=0, le=1e6)
    sphere_clearance: float | None = Field(default=None, gt=0, le=1.0)
    sphere_clearance_floor: float | None = Field(default=None, gt=0, le=1.0)

    @model_validator(mode="after")
    def _every_shard_has_paths(self) -> OracleSettings:
        if self.shards > self.paths:
            raise ValueError(f"shards ({self.shards}) cannot exceed paths ({self.paths}): a shard would be empty")
        if self.clearance is not None and self.kind != "grid":
            raise ValueError("clearance needs the grid oracle (kind: grid)")
        if self.sphere_clearance is not None and self.kind != "ompl":
            raise ValueError("sphere_clearance needs the OMPL oracle (kind: ompl)")
        floor = self.sphere_clearance_floor
        if floor is not None and (self.sphere_clearance is None or floor > self.sphere_clearance):
            raise ValueError("sphere_clearance_floor needs a sphere_clearance at least as large")
        return self


# Settings that only shape how a plan is served, never a model (the aggregation rounds roll the network
# out without other routes): no value of theirs enters a hash, so a model trained before one was set
# still names the spec it came from.
# (`other_routes_above` entered the hash at values other than 1.1 until 2026-12-25: a spec saved with
# another value hashes anew.)
SERVING_ONLY: dict[str, frozenset[str]] = {
    "planner": frozenset({"other_routes", "other_routes_above", "other_routes_repairs", "tighten_sweeps"}),
}


# Settings added after models were shipped: at their defaults they leave a spec's hashes as they were. A
# tuple lists every value that does (a default that changed: specs saved with the old one hash as before).
HASH_NEUTRAL_DEFAULTS: dict[str, dict[str, object]] = {
    "oracle": {
        "edge_resolution": None, "targets_per_source": None, "shards": 1,
        "ompl_planner": "rrtconnect", "ompl_time_s": 1.0, "clearance": None, "ompl_tries": 1,
        "sphere_clearance": None, "sphere_clearance_floor": None,
    },
    "planner": {
        "shortcut_attempts": 40, "shortcut_time_s": (None, 0.02), "deadline_s": None,
        "min_step_fraction": 0.0,
    },
    "aggregation": {"distil_base": False, "neural_success_floor": None},
}


class NetworkSettings(Strict):
    """The paper's network is a stacked LSTM (4 × 256 in 2D), and `kind: lstm` trains it with the hidden
    state carried along each path. The default is the memoryless MLP head: on this project's 2D
    benchmark it learned faster on 2 CPU cores and needed far fewer repairs
    (benchmarks/network_comparison.md)."""

    kind: Literal["lstm", "mlp"] = "mlp"
    layers: int = Field(default=3, ge=1, le=8)
    units: int = Field(default=256, ge=4, le=1024)
    goal_offset: bool = True


class TrainingSettings(Strict):
    epochs: int = Field(default=60, ge=1, le=10_000)
    batch_size: int = Field(default=64, ge=1, le=8192)
    learning_rate: float = Field(default=3e-3, gt=0, lt=1)
    patience: int = Field(default=8, ge=1)
    max_minutes: float = Field(default=12.0, gt=0)
    seed: int = 0
    threads: int = Field(default=0, ge=0, le=256)


class PlannerSettings(Strict):
    max_steps: int = Field(default=150, ge=1, le=100_000)
    repair_epsilon: float | None = Field(default=None, gt=0)
    repair_tries: int = Field(default=40, ge=1, le=10_000)
    fallback: Literal["rrtconnect", "none"] = "rrtconnect"
    fallback_time_s: float = Field(default=1.0, gt=0, le=60)
    rrtstar_time_s: float = Field(default=1.0, gt=0, le=600)
    # After rewiring, shortcuts inside segments (`oraclenet.geometry.paths.shortcut`) for every planner
    # that rewires: at most this many tries (0: none), within the plan's deadline and, if set, within
    # `shortcut_time_s` of their own. Until 2026-12-24 that clock was 20 ms, and it cut the 7-DOF arm's
    # shortcuts short on a loaded machine, so that a seeded plan there changed with the load
    # (benchmarks/determinism.md); the tries bound their work without it.
    shortcut_attempts: int = Field(default=40, ge=0, le=10_000)
    shortcut_time_s: float | None = Field(default=None, gt=0, le=1)
    # Then up to this many sweeps of corner cuts (`oraclenet.geometry.corners.tighten`, 0: none), within
    # the same clock, for every planner alike: 40 random tries leave paths that wrap obstacles' corners
    # about 1% longer than they pull taut to (benchmarks/corner_cuts.md).
    tighten_sweeps: int = Field(default=8, ge=0, le=100)
    # A plan's deadline when the request names none (its `timeout_ms`); None: the fallback's budget plus
    # one second (`deadline`).
    deadline_s: float | None = Field(default=None, gt=0, le=60)
    # A plan asked for other routes (`PlanOptions.other_routes`) whose polished path is more than this
    # many times the straight distance from start to goal also rolls the network out one way from each
    # end (no fallback), polishes those paths alike, and keeps the shortest: two branches that meet
    # halfway now and then go round an obstacle on its long side (benchmarks/routes.md).
    other_routes_above: float = Field(default=1.1, ge=1)
    # Whether a plan tries the other routes when the request does not say (`PlanOptions.other_routes`
    # None): on in the built-in maps whose bidirectional paths miss the length targets without them
    # (benchmarks/routes_maps.md) and on the planar arms (routes_arms.md); off on simple1 and simple2,
    # which meet those targets without them, and on panda_shelf, whose routes would repair more.
    other_routes: bool = False
    # A one-way route refused more proposals than this gives up (None: it goes on while its steps last;
    # one that connects on the step that passes it keeps its path): on the arms, the routes that wander
    # from repair to repair are seldom the shortest, and their repairs would lift the repaired share
    # over 3% (benchmarks/routes_arms.md).
    other_routes_repairs: int | None = Field(default=None, ge=0, le=10_000)
    # A network step shorter than this share of the step it was trained to take is lengthened to it,
    # along its own direction and not past the head it aims at (0: as the network gives it). Data
    # aggregation rolls the network out with its steps lengthened too (`oraclenet.imitation.learner_step`),
    # so that it labels the states a plan reaches; a lengthened step is no stall, so where this is over
    # `aggregation.stall_fraction` its mistakes are collisions (panda_shelf's rounds of 2026-12-25-c
    # labelled no stall; with raw steps a round had labelled up to 277 among 9,000 collisions).
    min_step_fraction: float = Field(default=0.0, ge=0, le=1)

    def deadline(self) -> float:
        """The default deadline of a plan in this environment, fallback included (seconds)."""
        return self.deadline_s if self.deadline_s is not None else self.fallback_time_s + 1.0

    def shortcuts(self) -> Shortcuts:
        if self.shortcut_time_s is None:
            return Shortcuts(attempts=self.shortcut_attempts, sweeps=self.tighten_sweeps)
        return Shortcuts(attempts=self.shortcut_attempts, time_s=self.shortcut_time_s, sweeps=self.tighten_sweeps)


class AggregationSettings(Strict):
    """Oracle-labelled data aggregation (DAgger: Ross, Gordon and Bagnell, 2011), `rounds` times after the
    first training. Each round rolls the current model out on `queries` fresh random queries (in `shards`
    parallel jobs), keeps the states where a branch's proposal collided, stalled, or left the oracle's
    path, labels up to `max_states` of them with the oracle's path from the state to the branch's target
    (shortened and resampled as the dataset's paths are), adds them to the training data, and fine-tunes
    the model from its own weights for `finetune_minutes` at `learning_rate`. Each round's figures, on
    `eval_queries` held-apart queries that no straight motion solves, go in the model's record."""

    rounds: int = Field(default=0, ge=0, le=10)
    queries: int = Field(default=1000, ge=1, le=100_000)
    max_states: int = Field(default=4000, ge=1, le=100_000)
    shards: int = Field(default=1, ge=1, le=64)
    finetune_minutes: float = Field(default=5.0, gt=0, le=120)
    learning_rate: float = Field(default=1e-3, gt=0, lt=1)
    eval_queries: int = Field(default=100, ge=10, le=10_000)
    # A proposal this much shorter than the step the network was trained to take counts as a stall, and one
    # this far (in steps) from the oracle's next waypoint counts as leaving the oracle's path.
    stall_fraction: float = Field(default=0.1, gt=0, lt=1)
    deviation_steps: float = Field(default=1.0, gt=0, le=100)
    seed: int = 1
    # The base dataset's paths taught as the model being fine-tuned already steps along them, and only
    # the labelled ones as the oracle (`oraclenet.learning.training.train`'s `distil`): a model picked
    # for its rollouts over many rounds planned worse after one epoch pulled toward the oracle's
    # waypoints on the base paths, at every learning rate tried (benchmarks/finetune_drift.md).
    distil_base: bool = False
    # A round is kept only where its model succeeds (fallback off) as often as the one it came from. With
    # a floor, it may succeed less, down to the floor, where it repairs no more: on arm6, a round that cut
    # the repaired share from 4.2% to 3.7% was lost to one query of 300 (benchmarks/aggregation/2026-12-23).
    neural_success_floor: float | None = Field(default=None, ge=0, le=1)

    @model_validator(mode="after")
    def _every_shard_has_queries(self) -> AggregationSettings:
        if self.shards > self.queries:
            raise ValueError(f"shards ({self.shards}) cannot exceed queries ({self.queries})")
        return self
