"""Obstacles of a static scene: solid primitives, extruded polygons and meshes, each placed by a pose."""

from __future__ import annotations

import base64
import math
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator
from shapely.geometry import Polygon

from oraclenet.geometry.mesh import MAX_MESH_FACES
from oraclenet.spec.base import Coordinate, Positive, Strict

__all__ = [
    "BoxObstacle", "CylinderObstacle", "MeshObstacle", "Obstacle", "PolygonObstacle", "Pose", "SphereObstacle",
]


class Pose(Strict):
    """A rigid pose: translation `xyz` and roll-pitch-yaw `rpy` in radians (URDF convention)."""

    xyz: tuple[Coordinate, Coordinate, Coordinate] = (0.0, 0.0, 0.0)
    rpy: tuple[Coordinate, Coordinate, Coordinate] = (0.0, 0.0, 0.0)

    @field_validator("xyz", "rpy")
    @classmethod
    def _finite(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if not all(math.isfinite(x) for x in v):
            raise ValueError("must be finite numbers")
        return v



class BoxObstacle(Strict):
    type: Literal["box"] = "box"
    size: tuple[Positive, Positive, Positive]
    pose: Pose = Pose()


class SphereObstacle(Strict):
    type: Literal["sphere"] = "sphere"
    radius: Positive
    pose: Pose = Pose()


class CylinderObstacle(Strict):
    """A cylinder along its local z axis; in 2D it is a disc of `radius`."""

    type: Literal["cylinder"] = "cylinder"
    radius: Positive
    height: Positive = 2.0
    pose: Pose = Pose()


class PolygonObstacle(Strict):
    """A simple polygon in the xy plane extruded along z by `height`, centred on z = 0 before `pose`."""

    type: Literal["polygon"] = "polygon"
    vertices: list[tuple[Coordinate, Coordinate]] = Field(min_length=3, max_length=1000)
    height: Positive = 2.0
    pose: Pose = Pose()

    @field_validator("vertices")
    @classmethod
    def _simple(cls, v: list[tuple[float, float]]) -> list[tuple[float, float]]:
        if not all(math.isfinite(c) for p in v for c in p):
            raise ValueError("vertices must be finite numbers")
        poly = Polygon(v)
        if not poly.is_valid or poly.area <= 0:
            raise ValueError("vertices must form a simple polygon with non-zero area")
        return v


class MeshObstacle(Strict):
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
