"""The obstacle scene: trimesh geometry for drawing and export, FCL geometry for collision checking.

FCL checks a BVH mesh by its triangles only, so a robot wholly inside a non-convex mesh would not
collide. Solid primitives and convex pieces avoid that: polygons are split into convex prisms (one per
triangle of the polygon), and meshes are used as a convex hull when they are convex.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import fcl
import numpy as np
import trimesh
from numpy.typing import NDArray
from shapely.geometry import Polygon

from oraclenet.collision.footprint import footprint
from oraclenet.errors import SpecError
from oraclenet.geometry.mesh import MeshError, convex, fcl_geometry, mesh_from_arrays, mesh_from_base64
from oraclenet.geometry.planar import Footprint
from oraclenet.geometry.transforms import fcl_transform, pose_matrix
from oraclenet.spec import (
    BoxObstacle,
    CylinderObstacle,
    EnvironmentSpec,
    MeshObstacle,
    Obstacle,
    PolygonObstacle,
    SphereObstacle,
)

Box3 = tuple[float, float, float]


def _prism(triangle: NDArray[np.float64], height: float) -> fcl.Convex:
    z0, z1 = -height / 2, height / 2
    a, b, c = (np.append(p, 0.0) for p in triangle)
    if np.cross(b - a, c - a)[2] < 0:  # outward normals need counter-clockwise order seen from +z
        b, c = c, b
    verts = np.array([[*a[:2], z0], [*b[:2], z0], [*c[:2], z0], [*a[:2], z1], [*b[:2], z1], [*c[:2], z1]])
    faces = np.array([[0, 2, 1], [3, 4, 5], [0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [2, 0, 3], [2, 3, 5]])
    return convex(verts, faces)


def _load_mesh(obstacle: MeshObstacle) -> trimesh.Trimesh:
    try:
        if obstacle.vertices is not None:
            mesh = mesh_from_arrays(obstacle.vertices, obstacle.faces or [], "obstacles: mesh")
        else:
            assert obstacle.data is not None and obstacle.file_type is not None  # the spec requires both
            mesh = mesh_from_base64(obstacle.data, obstacle.file_type, "obstacles: mesh data")
    except MeshError as e:
        raise SpecError(str(e)) from e
    if obstacle.scale != 1.0:
        mesh.apply_scale(obstacle.scale)  # type: ignore[no-untyped-call]
    return mesh


@dataclass(frozen=True)
class ObstacleGeometry:
    """One obstacle: its mesh in world coordinates, and the FCL pieces that stand for its solid, each
    with a world axis-aligned box that contains it (rows of `boxes`: lo xyz, hi xyz)."""

    mesh: trimesh.Trimesh
    pieces: tuple[fcl.CollisionObject, ...]
    boxes: NDArray[np.float64]
    footprint: Polygon | None  # its outline in the xy plane, for 2D drawing
    solid_box: bool = False  # its one piece is exactly its box (unrotated): a point inside that box is inside it


# The pieces' boxes are this much larger than the pieces: they only preselect pieces for the exact test.
BOX_PAD = 1e-6


def _box_of(points: NDArray[np.float64], matrix: NDArray[np.float64], pad: float = 0.0) -> NDArray[np.float64]:
    world = points @ matrix[:3, :3].T + matrix[:3, 3]
    box: NDArray[np.float64] = np.r_[world.min(axis=0) - pad, world.max(axis=0) + pad]
    return box


def _corners(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


def build_obstacle(obstacle: Obstacle) -> ObstacleGeometry:
    matrix = pose_matrix(obstacle.pose.xyz, obstacle.pose.rpy)
    transform = fcl_transform(matrix)
    pieces: list[fcl.CollisionObject]
    boxes: list[NDArray[np.float64]]
    if isinstance(obstacle, BoxObstacle):
        mesh = trimesh.creation.box(extents=obstacle.size)
        pieces = [fcl.CollisionObject(fcl.Box(*obstacle.size), transform)]
        half = np.asarray(obstacle.size) / 2
        boxes = [_box_of(_corners(-half, half), matrix)]
    elif isinstance(obstacle, SphereObstacle):
        mesh = trimesh.creation.icosphere(subdivisions=3, radius=obstacle.radius)
        pieces = [fcl.CollisionObject(fcl.Sphere(obstacle.radius), transform)]
        r = np.full(3, obstacle.radius)
        boxes = [np.r_[matrix[:3, 3] - r, matrix[:3, 3] + r]]
    elif isinstance(obstacle, CylinderObstacle):
        mesh = trimesh.creation.cylinder(radius=obstacle.radius, height=obstacle.height, sections=48)
        pieces = [fcl.CollisionObject(fcl.Cylinder(obstacle.radius, obstacle.height), transform)]
        ext = np.array([obstacle.radius, obstacle.radius, obstacle.height / 2])
        boxes = [_box_of(_corners(-ext, ext), matrix)]
    elif isinstance(obstacle, PolygonObstacle):
        polygon = Polygon(obstacle.vertices)
        mesh = trimesh.creation.extrude_polygon(polygon, obstacle.height, engine="earcut")
        mesh.apply_translation([0, 0, -obstacle.height / 2])
        flat_vertices, triangles = trimesh.creation.triangulate_polygon(polygon, engine="earcut")
        pieces = [
            fcl.CollisionObject(_prism(flat_vertices[t], obstacle.height), transform) for t in triangles
        ]
        h = obstacle.height / 2
        boxes = [
            _box_of(np.array([[*p, z] for p in flat_vertices[t] for z in (-h, h)]), matrix) for t in triangles
        ]
    else:
        mesh = _load_mesh(obstacle)
        pieces = [fcl.CollisionObject(fcl_geometry(mesh), transform)]
        boxes = [_box_of(np.asarray(mesh.vertices, float), matrix)]
    mesh = mesh.copy()
    mesh.apply_transform(matrix)
    padded = np.array(boxes) + np.r_[-np.ones(3), np.ones(3)] * BOX_PAD
    solid = isinstance(obstacle, BoxObstacle) and not any(obstacle.pose.rpy)
    return ObstacleGeometry(mesh=mesh, pieces=tuple(pieces), boxes=padded, footprint=_footprint(mesh), solid_box=solid)


def _footprint(mesh: trimesh.Trimesh) -> Polygon | None:
    """Outline of the mesh where it crosses z = 0 (the plane 2D robots move in)."""
    if mesh.bounds[0][2] > 0 or mesh.bounds[1][2] < 0:
        return None
    try:
        section = mesh.section(plane_origin=[0, 0, 0], plane_normal=[0, 0, 1])
        if section is None:
            return None
        planar, to_3d = section.to_2D()
        polygons = [p for p in planar.polygons_full]
        if not polygons:
            return None
        from shapely.affinity import affine_transform
        from shapely.ops import unary_union

        m = to_3d
        merged = unary_union(polygons)
        return affine_transform(merged, [m[0, 0], m[0, 1], m[1, 0], m[1, 1], m[0, 3], m[1, 3]])
    except (ValueError, IndexError):  # degenerate sections have no outline worth drawing
        return None


class Scene:
    """All obstacles of one environment: their FCL pieces, and a flat broadphase over their boxes."""

    def __init__(self, spec: EnvironmentSpec) -> None:
        self.obstacles = tuple(build_obstacle(o) for o in spec.obstacles)
        objects = [piece for o in self.obstacles for piece in o.pieces]
        self.is_empty = not objects
        # A flat broadphase: numpy finds the pieces whose boxes overlap a query's box, and FCL tests
        # only those. For the tens of pieces of a planning scene this costs a few microseconds, where
        # an FCL collision manager's Python callback costs tens.
        self.pieces: tuple[fcl.CollisionObject, ...] = tuple(objects)
        boxes = np.concatenate([o.boxes for o in self.obstacles]) if objects else np.zeros((0, 6))
        self.box_lo: NDArray[np.float64] = boxes[:, :3].copy()
        self.box_hi: NDArray[np.float64] = boxes[:, 3:].copy()
        # Per piece: whether it is exactly its box (less the padding), so a point inside it is in collision.
        solid = [o.solid_box for o in self.obstacles for _ in o.pieces]
        self.solid_box: NDArray[np.bool_] = np.array(solid, dtype=bool)
        self._boxes = [tuple(float(v) for v in row) for row in boxes]
        self._request = fcl.CollisionRequest()
        self._obstacle_specs = tuple(spec.obstacles)
        self._footprints: dict[tuple[float, bool], Footprint | None] = {}

    def planar_footprint(self, band: float, capsules: bool = False) -> Footprint | None:
        """The obstacles' cross-section with the plane z = 0, exact for a robot within |z| ≤ band, or
        None where some obstacle is not the same throughout that slab (see `oraclenet.geometry.planar`)."""
        key = (band, capsules)
        if key not in self._footprints:
            self._footprints[key] = footprint(self._obstacle_specs, band, capsules)
        return self._footprints[key]

    def collides(self, obj: fcl.CollisionObject, lo: Box3, hi: Box3) -> bool:
        """Whether `obj`, which lies within the box [lo, hi], touches any obstacle."""
        lx, ly, lz = lo
        hx, hy, hz = hi
        if len(self._boxes) <= 64:  # a Python loop beats numpy's per-call overhead at this size
            overlap: Iterable[int] = [
                i for i, (ax, ay, az, bx, by, bz) in enumerate(self._boxes)
                if ax <= hx and bx >= lx and ay <= hy and by >= ly and az <= hz and bz >= lz
            ]
        else:
            q_lo, q_hi = np.array(lo), np.array(hi)
            overlap = np.flatnonzero(((self.box_lo <= q_hi) & (self.box_hi >= q_lo)).all(axis=1)).tolist()
        return any(fcl.collide(obj, self.pieces[i], self._request, fcl.CollisionResult()) for i in overlap)

    def to_trimesh(self) -> trimesh.Scene:
        scene = trimesh.Scene()
        for i, obstacle in enumerate(self.obstacles):
            scene.add_geometry(obstacle.mesh, geom_name=f"obstacle_{i}")
        return scene
