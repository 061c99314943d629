"""Environment specification: the one document that defines a static planning problem.

A spec names the c-space, the robot, the obstacles and every setting that shapes the oracle, the
network and training, so that its hash identifies exactly what a model was trained on.
"""

from __future__ import annotations

import hashlib
import json
import math

from pydantic import Field, field_validator, model_validator

from oraclenet.spec.base import MAX_COORDINATE, MIN_EXTENT, NAME_PATTERN, Strict
from oraclenet.spec.obstacles import Obstacle
from oraclenet.spec.robots import PlanarArmRobot, PointRobot, Robot, SerialArmRobot
from oraclenet.spec.settings import (
    HASH_NEUTRAL_DEFAULTS,
    SERVING_ONLY,
    AggregationSettings,
    CollisionSettings,
    NetworkSettings,
    OracleSettings,
    PlannerSettings,
    TrainingSettings,
)

__all__ = ["EnvironmentSpec"]

_NO_AGGREGATION = AggregationSettings().model_dump(mode="json")


class EnvironmentSpec(Strict):
    name: str = Field(pattern=NAME_PATTERN)
    description: str = Field(default="", max_length=2000)
    # A factory, not an instance: a default object on a union makes OpenAPI client generators give up.
    robot: Robot = Field(default_factory=PointRobot, description="default: a point robot of radius 0")
    bounds: list[tuple[float, float]] = Field(min_length=1, max_length=32)
    obstacles: list[Obstacle] = Field(default_factory=list, max_length=2000)
    # Per c-space axis: whether it wraps around (a continuous joint). None: no axis wraps.
    continuous: list[bool] | None = None
    collision: CollisionSettings = CollisionSettings()
    oracle: OracleSettings = OracleSettings()
    network: NetworkSettings = NetworkSettings()
    training: TrainingSettings = TrainingSettings()
    planner: PlannerSettings = PlannerSettings()
    aggregation: AggregationSettings = AggregationSettings()

    @field_validator("bounds")
    @classmethod
    def _ordered(cls, v: list[tuple[float, float]]) -> list[tuple[float, float]]:
        for i, (lo, hi) in enumerate(v):
            if not (math.isfinite(lo) and math.isfinite(hi)) or lo >= hi:
                raise ValueError(f"axis {i}: need finite lo < hi, got [{lo}, {hi}]")
            if max(abs(lo), abs(hi)) > MAX_COORDINATE or hi - lo < MIN_EXTENT:
                raise ValueError(
                    f"axis {i}: [{lo}, {hi}] must lie within ±{MAX_COORDINATE:g} and span at least {MIN_EXTENT:g}"
                )
        return v

    @model_validator(mode="after")
    def _robot_matches_bounds(self) -> EnvironmentSpec:
        if self.robot.kind == "point" and len(self.bounds) != 2:
            raise ValueError("a point robot has a 2-D c-space: bounds needs 2 axes")
        if isinstance(self.robot, PlanarArmRobot) and len(self.bounds) != self.robot.dof:
            raise ValueError(
                f"a planar arm with {self.robot.dof} links has a {self.robot.dof}-D c-space: "
                f"bounds has {len(self.bounds)} axes"
            )
        if self.oracle.sphere_clearance is not None and not isinstance(self.robot, SerialArmRobot):
            raise ValueError("oracle.sphere_clearance needs a URDF arm (robot.kind: urdf)")
        if isinstance(self.robot, SerialArmRobot):
            try:
                chain = self.robot.chain()
            except ValueError as e:
                raise ValueError(f"robot.urdf: {e}") from e
            if len(self.bounds) != len(chain.joints):
                raise ValueError(
                    f"the URDF chain has {len(chain.joints)} actuated joints, so the c-space is "
                    f"{len(chain.joints)}-D: bounds has {len(self.bounds)} axes"
                )
            for i, ((lo, hi), joint) in enumerate(zip(self.bounds, chain.joints)):
                if joint.limits is not None and (lo < joint.limits[0] - 1e-9 or hi > joint.limits[1] + 1e-9):
                    raise ValueError(
                        f"bounds: axis {i} [{lo}, {hi}] exceeds joint {joint.name!r}'s limits "
                        f"[{joint.limits[0]}, {joint.limits[1]}]"
                    )
        return self

    @model_validator(mode="after")
    def _continuous_axes(self) -> EnvironmentSpec:
        if self.continuous is None:
            return self
        if len(self.continuous) != len(self.bounds):
            raise ValueError(
                f"continuous: needs one flag per c-space axis ({len(self.bounds)}), got {len(self.continuous)}"
            )
        for i, (wraps, (lo, hi)) in enumerate(zip(self.continuous, self.bounds)):
            if wraps and abs((hi - lo) - 2 * math.pi) > 1e-9:
                raise ValueError(
                    f"continuous: axis {i} wraps, so its bounds must span exactly 2π "
                    f"(e.g. [0, 6.283185307179586]), got [{lo}, {hi}] (span {hi - lo})"
                )
        return self

    @property
    def dof(self) -> int:
        return len(self.bounds)

    def _hash(self, fields: set[str]) -> str:
        payload = self.model_dump(mode="json", include=fields)
        if payload.get("continuous", 0) is None:
            del payload["continuous"]  # specs without the field hash as they did before it existed
        if payload.get("aggregation") == _NO_AGGREGATION:
            del payload["aggregation"]  # nor do specs that aggregate no data (the field came later)
        for section, keys in SERVING_ONLY.items():
            for key in keys & set(payload.get(section, {})):
                payload[section].pop(key)
        for section, defaults in HASH_NEUTRAL_DEFAULTS.items():
            for key, default in defaults.items():
                neutral = default if isinstance(default, tuple) else (default,)
                if section in payload and payload[section].get(key, neutral[0]) in neutral:
                    payload[section].pop(key, None)
        blob = json.dumps(payload, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def spec_hash(self) -> str:
        """Everything that shaped a trained model (name and description left out)."""
        return self._hash(set(type(self).model_fields) - {"name", "description"})

    def world_hash(self) -> str:
        """The planning problem alone: a model trained with other network or training settings still
        plans correctly in a world with the same hash."""
        return self._hash({"robot", "bounds", "continuous", "obstacles", "collision"})

    def dataset_hash(self) -> str:
        """What an oracle dataset depends on: the world and the oracle settings."""
        return self._hash({"robot", "bounds", "continuous", "obstacles", "collision", "oracle"})
