"""Environment specification: the one document that defines a static planning problem.

A spec names the c-space, the robot, the obstacles and every setting that shapes the oracle, the
network and training, so that its hash identifies exactly what a model was trained on.
"""

from __future__ import annotations

import base64
import hashlib
import json
import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from oraclenet.errors import SpecError

NAME_PATTERN = r"^[a-z0-9][a-z0-9_-]{0,62}$"
MAX_MESH_FACES = 20_000


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Pose(_Strict):
    """A rigid pose: translation `xyz` and roll-pitch-yaw `rpy` in radians (URDF convention)."""

    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @field_validator("xyz", "rpy")
    @classmethod
    def _finite(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if not all(math.isfinite(x) for x in v):
            raise ValueError("must be finite numbers")
        return v


Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]


class BoxObstacle(_Strict):
    type: Literal["box"] = "box"
    size: tuple[Positive, Positive, Positive]
    pose: Pose = Pose()


class SphereObstacle(_Strict):
    type: Literal["sphere"] = "sphere"
    radius: Positive
    pose: Pose = Pose()


class CylinderObstacle(_Strict):
    """A cylinder along its local z axis; in 2D it is a disc of `radius`."""

    type: Literal["cylinder"] = "cylinder"
    radius: Positive
    height: Positive = 2.0
    pose: Pose = Pose()


class PolygonObstacle(_Strict):
    """A simple polygon in the xy plane extruded along z by `height`, centred on z = 0 before `pose`."""

    type: Literal["polygon"] = "polygon"
    vertices: list[tuple[float, float]] = Field(min_length=3, max_length=1000)
    height: Positive = 2.0
    pose: Pose = Pose()

    @field_validator("vertices")
    @classmethod
    def _simple(cls, v: list[tuple[float, float]]) -> list[tuple[float, float]]:
        from shapely.geometry import Polygon

        if not all(math.isfinite(c) for p in v for c in p):
            raise ValueError("vertices must be finite numbers")
        poly = Polygon(v)
        if not poly.is_valid or poly.area <= 0:
            raise ValueError("vertices must form a simple polygon with non-zero area")
        return v


class MeshObstacle(_Strict):
    """A triangle mesh carried inline: `vertices` and `faces`, or `data` (base64 of a file trimesh loads).

    `file` is accepted only when a spec is loaded from disk; the loader inlines it, so a stored spec
    never refers to a path.
    """

    type: Literal["mesh"] = "mesh"
    vertices: list[tuple[float, float, float]] | None = None
    faces: list[tuple[int, int, int]] | None = None
    data: str | None = None
    file_type: str | None = Field(default=None, pattern=r"^[a-z0-9]{1,8}$")
    file: str | None = None
    scale: Positive = 1.0
    pose: Pose = Pose()

    @model_validator(mode="after")
    def _one_source(self) -> MeshObstacle:
        sources = [self.vertices is not None, self.data is not None, self.file is not None]
        if sum(sources) != 1:
            raise ValueError("give exactly one of vertices+faces, data (base64) or file")
        if self.vertices is not None:
            if not self.faces:
                raise ValueError("faces are required with vertices")
            if len(self.faces) > MAX_MESH_FACES:
                raise ValueError(f"at most {MAX_MESH_FACES} faces")
            n = len(self.vertices)
            if any(i < 0 or i >= n for f in self.faces for i in f):
                raise ValueError("a face indexes a vertex that does not exist")
        if self.data is not None:
            if self.file_type is None:
                raise ValueError("file_type (e.g. 'stl', 'obj') is required with data")
            try:
                base64.b64decode(self.data, validate=True)
            except ValueError as e:
                raise ValueError("data is not valid base64") from e
        return self


Obstacle = Annotated[
    BoxObstacle | SphereObstacle | CylinderObstacle | PolygonObstacle | MeshObstacle,
    Field(discriminator="type"),
]


class PointRobot(_Strict):
    """A disc (radius 0: a point) translating in the plane; its c-space is (x, y)."""

    kind: Literal["point"] = "point"
    radius: float = Field(default=0.0, ge=0, allow_inf_nan=False)


class PlanarLink(_Strict):
    """One rigid link of a planar arm: it spans `length` from its joint to the next, `width` across."""

    length: Positive
    width: Positive


class PlanarArmRobot(_Strict):
    """A serial chain of revolute joints in the plane z = 0, the first at `base`; its c-space is the
    joint angles (radians), one per link. Joint angles accumulate: link i's absolute angle is the sum
    of joints 0..i."""

    kind: Literal["planar_arm"] = "planar_arm"
    base: tuple[float, float] = (0.0, 0.0)
    links: list[PlanarLink] = Field(min_length=1, max_length=12)
    link_shape: Literal["box", "capsule"] = "box"

    @field_validator("base")
    @classmethod
    def _finite_base(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not all(math.isfinite(x) for x in v):
            raise ValueError("must be finite numbers")
        return v

    @property
    def dof(self) -> int:
        return len(self.links)


class SerialArmRobot(_Strict):
    """A serial arm described by a URDF: its c-space is the URDF's actuated joints, in order along the
    chain from `base_link` to `tip_link`. Collision geometry comes from the URDF's `<collision>`
    elements: boxes, cylinders, spheres, or meshes.

    `urdf` holds the XML itself and `meshes` the bytes (base64) of every mesh file it names, keyed by
    the filename as written in the URDF. A spec file may give `file` instead: the URDF and the meshes
    it names (relative to it) are then read and inlined when the spec is loaded from disk, so a stored
    spec never points at the filesystem.
    """

    kind: Literal["urdf"] = "urdf"
    urdf: str = Field(min_length=1, max_length=1_000_000)
    meshes: dict[str, str] = Field(default_factory=dict, max_length=64)
    base: Pose = Pose()
    base_link: str | None = None  # None: the URDF's root link
    tip_link: str | None = None  # None: the chain's only leaf
    self_collision: bool = True
    # Link pairs never checked against each other, beyond the adjacent ones (an SRDF's disabled pairs).
    allowed_contacts: list[tuple[str, str]] = Field(default_factory=list, max_length=1000)
    tool_point: tuple[float, float, float] = (0.0, 0.0, 0.0)  # in the tip link's frame: the traced point

    @field_validator("tool_point")
    @classmethod
    def _finite_tool(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if not all(math.isfinite(x) for x in v):
            raise ValueError("must be finite numbers")
        return v

    @property
    def dof(self) -> int:
        from oraclenet.serial_arm import parse_chain

        return len(parse_chain(self).joints)


Robot = Annotated[PointRobot | PlanarArmRobot | SerialArmRobot, Field(discriminator="kind")]


class CollisionSettings(_Strict):
    """`resolution` is the largest c-space step between checked configurations along a segment.

    Robots whose swept volume FCL can check exactly (the point robot) check segments exactly, which is
    at least as strict as any resolution.
    """

    resolution: Positive = 0.5


class OracleSettings(_Strict):
    """How the oracle's dataset is made.

    `grid`: A* optimal paths (many-goal Dijkstra) on a grid of `nodes_per_axis` per axis. Each
    Dijkstra search answers every target at once, so `targets_per_source` > 1 draws that many targets
    per source node (and reverses half the paths, so starts are as varied as goals): the cost falls by
    that factor with the paths still optimal. None: every pair drawn independently.

    `ompl`: for c-spaces too large for a grid, `ompl_planner` between random valid configurations,
    simplified (shortcut) within `ompl_time_s` per path.

    `edge_resolution` trades the grid's build time for how finely its edges are checked.

    `shards`: the dataset is made in that many independent parts (separate queue jobs, so more
    workers make it faster); the result is the same however many run at once.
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
    validation_fraction: float = Field(default=0.2, gt=0, lt=0.9)
    shorten: bool = True
    resample_step: float | None = Field(default=2.0, gt=0)
    seed: int = 0

    @model_validator(mode="after")
    def _every_shard_has_paths(self) -> OracleSettings:
        if self.shards > self.paths:
            raise ValueError(f"shards ({self.shards}) cannot exceed paths ({self.paths}): a shard would be empty")
        return self


# Settings added after models were shipped: at their defaults they leave a spec's hashes as they were.
_HASH_NEUTRAL_DEFAULTS = {
    "oracle": {
        "edge_resolution": None, "targets_per_source": None, "shards": 1,
        "ompl_planner": "rrtconnect", "ompl_time_s": 1.0,
    }
}


class NetworkSettings(_Strict):
    """The paper's network is a stacked LSTM (4 × 256 in 2D), and `kind: lstm` trains it with the hidden
    state carried along each path. The default is the memoryless MLP head: on this project's 2D
    benchmark it learned faster on 2 CPU cores and needed far fewer repairs
    (benchmarks/network_comparison.md)."""

    kind: Literal["lstm", "mlp"] = "mlp"
    layers: int = Field(default=3, ge=1, le=8)
    units: int = Field(default=256, ge=4, le=1024)
    goal_offset: bool = True


class TrainingSettings(_Strict):
    epochs: int = Field(default=60, ge=1, le=10_000)
    batch_size: int = Field(default=64, ge=1, le=8192)
    learning_rate: float = Field(default=3e-3, gt=0, lt=1)
    patience: int = Field(default=8, ge=1)
    max_minutes: float = Field(default=12.0, gt=0)
    seed: int = 0
    threads: int = Field(default=0, ge=0, le=256)


class PlannerSettings(_Strict):
    max_steps: int = Field(default=150, ge=1, le=100_000)
    repair_epsilon: float | None = Field(default=None, gt=0)
    repair_tries: int = Field(default=40, ge=1, le=10_000)
    fallback: Literal["rrtconnect", "none"] = "rrtconnect"
    fallback_time_s: float = Field(default=1.0, gt=0, le=60)
    rrtstar_time_s: float = Field(default=1.0, gt=0, le=600)


class EnvironmentSpec(_Strict):
    name: str = Field(pattern=NAME_PATTERN)
    description: str = Field(default="", max_length=2000)
    robot: Robot = PointRobot()
    bounds: list[tuple[float, float]] = Field(min_length=1, max_length=32)
    obstacles: list[Obstacle] = Field(default_factory=list, max_length=2000)
    # Per c-space axis: whether it wraps around (a continuous joint). None: no axis wraps.
    continuous: list[bool] | None = None
    collision: CollisionSettings = CollisionSettings()
    oracle: OracleSettings = OracleSettings()
    network: NetworkSettings = NetworkSettings()
    training: TrainingSettings = TrainingSettings()
    planner: PlannerSettings = PlannerSettings()

    @field_validator("bounds")
    @classmethod
    def _ordered(cls, v: list[tuple[float, float]]) -> list[tuple[float, float]]:
        for i, (lo, hi) in enumerate(v):
            if not (math.isfinite(lo) and math.isfinite(hi)) or lo >= hi:
                raise ValueError(f"axis {i}: need finite lo < hi, got [{lo}, {hi}]")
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
        if isinstance(self.robot, SerialArmRobot):
            from oraclenet.serial_arm import parse_chain

            try:
                chain = parse_chain(self.robot)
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
        for section, defaults in _HASH_NEUTRAL_DEFAULTS.items():
            for key, default in defaults.items():
                if section in payload and payload[section].get(key, default) == default:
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


def _inline_mesh_files(raw: dict[str, Any], base: Path) -> None:
    for obstacle in raw.get("obstacles") or []:
        if isinstance(obstacle, dict) and obstacle.get("type") == "mesh" and obstacle.get("file") is not None:
            path = (base / str(obstacle.pop("file"))).resolve()
            try:
                blob = path.read_bytes()
            except OSError as e:
                raise SpecError(f"obstacles: mesh file {path.name!r} cannot be read: {e.strerror}") from e
            obstacle["data"] = base64.b64encode(blob).decode()
            obstacle.setdefault("file_type", path.suffix.lstrip(".").lower())


def _inline_urdf_file(raw: dict[str, Any], base: Path) -> None:
    robot = raw.get("robot")
    if isinstance(robot, dict) and robot.get("kind") == "urdf" and robot.get("file") is not None:
        path = (base / str(robot.pop("file"))).resolve()
        try:
            robot["urdf"] = text = path.read_text()
        except (OSError, UnicodeDecodeError) as e:
            raise SpecError(f"robot.file: URDF {path.name!r} cannot be read: {e}") from e
        meshes = robot.setdefault("meshes", {})
        for name in re.findall(r"<mesh[^>]*\sfilename\s*=\s*[\"']([^\"']+)[\"']", text):
            if name in meshes:
                continue
            local = name.removeprefix("file://")
            try:
                meshes[name] = base64.b64encode((path.parent / local).read_bytes()).decode()
            except OSError as e:
                raise SpecError(f"robot.file: mesh {name!r} named by the URDF cannot be read: {e.strerror}") from e


def format_validation_error(error: ValidationError) -> str:
    parts = []
    for item in error.errors():
        where = ".".join(str(p) for p in item["loc"]) or "spec"
        parts.append(f"{where}: {item['msg']}")
    return "; ".join(parts)


def parse_spec(raw: Any, *, allow_files: bool = False, base: Path | None = None) -> EnvironmentSpec:
    """Validate a spec from already-parsed data. Mesh `file`s are refused unless `allow_files`."""
    if not isinstance(raw, dict):
        raise SpecError("spec: must be a mapping")
    raw = json.loads(json.dumps(raw))  # a private copy, so inlining never mutates the caller's data
    if allow_files:
        _inline_mesh_files(raw, base or Path.cwd())
        _inline_urdf_file(raw, base or Path.cwd())
    else:
        robot = raw.get("robot")
        if isinstance(robot, dict) and robot.get("file") is not None:
            raise SpecError("robot.file: file paths are not accepted here; send the URDF inline as robot.urdf")
        for i, obstacle in enumerate(raw.get("obstacles") or []):
            if isinstance(obstacle, dict) and obstacle.get("file") is not None:
                raise SpecError(f"obstacles.{i}.file: file paths are not accepted here; send the mesh inline")
    try:
        return EnvironmentSpec.model_validate(raw)
    except ValidationError as e:
        raise SpecError(format_validation_error(e)) from e


def load_spec(path: str | Path) -> EnvironmentSpec:
    """Load a spec from a YAML or JSON file; mesh files are resolved relative to it and inlined."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(f"{path}: cannot be read: {e.strerror}") from e
    try:
        raw = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    except (yaml.YAMLError, json.JSONDecodeError) as e:
        raise SpecError(f"{path}: not valid YAML/JSON: {e}") from e
    return parse_spec(raw, allow_files=True, base=path.parent)
