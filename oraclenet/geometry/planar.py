"""The obstacles' cross-section with the plane z = 0 (`Footprint`): what planar robots are checked against.

A grid oracle needs the occupancy of millions of arm configurations, and FCL answers one query per
Python call: a 40⁴ grid of a 4-link arm would take many minutes. Where every obstacle crosses the
plane as a prism or a vertical cylinder (their cross-section does not change across the robot's
thickness), the same answer is exact in 2D, and compiled loops give it in about a microsecond a link
(`oraclenet.geometry.capsules` for discs and capsules, `oraclenet.geometry.chains` for arms).
`oraclenet.collision.footprint` says whether a scene qualifies; FCL stays the reference (tests
compare the two).

Obstacles become convex polygons (boxes, and each convex piece of a polygon obstacle) and circles
(vertical cylinders, and spheres centred on the plane).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["Footprint", "StepKernel", "assemble_footprint"]


@dataclass(frozen=True)
class Footprint:
    """Obstacles where they cross the plane: convex polygons padded to a common vertex count (the
    last vertex repeated: a zero-length edge neither separates nor touches), and circles."""

    vertices: Array  # (P, K, 2), counter-clockwise
    normals: Array  # (P, K, 2), outward edge normals (zero for padding edges)
    extents: Array  # (P, K, 2): min and max of each polygon's projection on each of its normals
    circles: Array  # (C, 3): centre x, y and radius

    @cached_property
    def kernel_arrays(self) -> tuple[Array, Array, Array, Array, Array, Array]:
        """What the compiled tests take, in their order: vertices, normals, extents, every polygon's
        axis-aligned bounding box (lo and hi, each (P, 2)) and circles."""
        return (self.vertices, self.normals, self.extents, self.vertices.min(axis=1), self.vertices.max(axis=1),
                self.circles)



@dataclass(frozen=True)
class StepKernel:
    """What a planar robot's compiled step check takes, for compiled code that checks its own steps (a
    rollout's, `oraclenet.planners.compiled`): a disc of `radius` (padded as its checks pad it), or an
    arm of `lengths` (then `radius` is unused), against `footprint`."""

    footprint: Footprint
    radius: float = 0.0
    base: tuple[float, float] = (0.0, 0.0)
    lengths: Array | None = None  # an arm's links (None: a disc)
    half_widths: Array | None = None
    capsule: bool = False


def assemble_footprint(polygons: list[Array], circles: list[tuple[float, float, float]]) -> Footprint:
    k = max((len(p) for p in polygons), default=3)
    vertices = np.zeros((len(polygons), k, 2))
    normals = np.zeros((len(polygons), k, 2))
    for i, p in enumerate(polygons):
        if _signed_area(p) < 0:
            p = p[::-1]
        vertices[i, : len(p)] = p
        vertices[i, len(p) :] = p[-1]
        edges = np.roll(vertices[i], -1, axis=0) - vertices[i]
        outward = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        norm = np.linalg.norm(outward, axis=1, keepdims=True)
        normals[i] = np.divide(outward, norm, out=np.zeros_like(outward), where=norm > 1e-12)
    projections = np.einsum("pkd,pjd->pkj", normals, vertices)  # polygon p on its own normal k
    extents = np.stack([projections.min(axis=2), projections.max(axis=2)], axis=-1)
    return Footprint(vertices, normals, extents, np.asarray(circles, dtype=np.float64).reshape(-1, 3))


def _signed_area(p: Array) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
