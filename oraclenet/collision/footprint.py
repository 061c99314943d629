"""Which scenes the batched planar check is exact for: the obstacles' cross-sections with the plane z = 0."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import trimesh
from numpy.typing import NDArray
from shapely.geometry import Polygon

from oraclenet.geometry.planar import Footprint, assemble_footprint
from oraclenet.spec import BoxObstacle, CylinderObstacle, Obstacle, PolygonObstacle, SphereObstacle

__all__ = ["footprint"]

Array = NDArray[np.float64]


def footprint(obstacles: Sequence[Obstacle], band: float, capsules: bool = False) -> Footprint | None:
    """The obstacles' cross-sections with the plane, or None where one of them is not the same
    throughout the slab |z| ≤ band (tilted, ending inside the slab, a mesh): then only FCL is exact.
    A sphere centred on the plane is exact for `capsules` (whose cores lie in the plane: the nearest
    points are in it) and, for slab links, only when the slab is negligibly thin beside it."""
    polygons: list[Array] = []
    circles: list[tuple[float, float, float]] = []
    for o in obstacles:
        x, y, z = o.pose.xyz
        roll, pitch, yaw = o.pose.rpy
        if isinstance(o, SphereObstacle):
            if abs(z) > o.radius + band:
                continue
            if z != 0.0 or (not capsules and band > 1e-3 * o.radius):
                return None
            circles.append((x, y, o.radius))
            continue
        if roll != 0.0 or pitch != 0.0:
            return None
        if isinstance(o, BoxObstacle):
            half = o.size[2] / 2
        elif isinstance(o, CylinderObstacle | PolygonObstacle):
            half = o.height / 2
        else:
            return None
        if z - half > band or z + half < -band:
            continue  # wholly above or below the arm
        if z - half > -band or z + half < band:
            return None  # ends inside the slab
        c, s = math.cos(yaw), math.sin(yaw)
        rotation = np.array([[c, -s], [s, c]])
        if isinstance(o, CylinderObstacle):
            circles.append((x, y, o.radius))
        elif isinstance(o, BoxObstacle):
            hx, hy = o.size[0] / 2, o.size[1] / 2
            local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
            polygons.append(local @ rotation.T + (x, y))
        else:
            flat, triangles = trimesh.creation.triangulate_polygon(Polygon(o.vertices), engine="earcut")
            for t in triangles:
                polygons.append(np.asarray(flat[t], dtype=np.float64) @ rotation.T + (x, y))
    return assemble_footprint(polygons, circles)
