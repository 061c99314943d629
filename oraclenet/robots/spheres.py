"""A conservative sphere model of a robot's collision shapes, checked in numpy for whole batches (as VAMP
and cuRobo do): the first, cheap stage of a URDF arm's collision check.

A sphere shape is its own sphere. A cylinder is cut into `k` equal slices along its axis, each covered
by the sphere through its rims. Anything else (a box, a mesh) is covered through its bounding box in
the shape's frame: cut into `k` equal slices along the box's longest axis, each covered by the sphere
through its corners, so the spheres cover the box and the geometry inside it. A shape whose spheres touch no obstacle
box is clear of it, and two shapes whose spheres do not touch are clear of each other: the exact test
is needed only for the pairs the spheres cannot clear (and the caller's other cheap test, the shapes'
world boxes, clears some of those too).

Solid primitives (spheres, cylinders, boxes) also get inner balls: balls inside the shape, along its
axis, shrunk by `INNER_MARGIN`. An inner ball that reaches into a solid obstacle box, or into another
shape's inner ball, by more than that margin is a contact FCL must find too: a certain collision,
with no FCL call.
"""

from __future__ import annotations

from dataclasses import dataclass

import fcl
import numpy as np
from numpy.typing import NDArray

__all__ = ["INNER_MARGIN", "SphereModel", "cover_box", "cover_shape", "inscribe_shape"]

Array = NDArray[np.float64]
MAX_SPHERES = 8  # per shape: beyond that, the exact test is cheaper than more spheres
# Inner balls are this much smaller than the largest ball that fits: an overlap they find is deeper than
# FCL's tolerances and the scene boxes' padding (`BOX_PAD`), so FCL finds it too.
INNER_MARGIN = 1e-4


def cover_box(center: Array, half: Array, max_spheres: int = MAX_SPHERES) -> tuple[Array, Array]:
    """(centres (k, 3), radii (k,)) of spheres that together cover the box `center ± half`."""
    half = np.maximum(np.asarray(half, dtype=np.float64), 0.0)
    axis = int(np.argmax(half))
    across = float(np.max(np.delete(half, axis)))
    k = int(np.clip(np.ceil(half[axis] / max(across, 1e-9)), 1, max_spheres))
    step = 2 * half[axis] / k
    centres = np.repeat(np.asarray(center, dtype=np.float64)[None, :], k, axis=0)
    centres[:, axis] += -half[axis] + step * (np.arange(k) + 0.5)
    slice_half = half.copy()
    slice_half[axis] = step / 2
    return centres, np.full(k, float(np.linalg.norm(slice_half)))


def cover_shape(geometry: fcl.CollisionGeometry, center: Array, half: Array) -> tuple[Array, Array]:
    """(centres (k, 3), radii (k,)) of spheres that together cover a collision shape (in its frame)."""
    if isinstance(geometry, fcl.Sphere):
        return np.zeros((1, 3)), np.array([float(geometry.radius)])
    if isinstance(geometry, fcl.Cylinder):
        radius, length = float(geometry.radius), float(geometry.lz) / 2
        k = int(np.clip(np.ceil(length / max(radius, 1e-9)), 1, MAX_SPHERES))
        step = 2 * length / k
        centres = np.zeros((k, 3))
        centres[:, 2] = -length + step * (np.arange(k) + 0.5)
        return centres, np.full(k, float(np.hypot(radius, step / 2)))
    return cover_box(center, half)


def _along(half_length: float, radius: float, axis: int) -> tuple[Array, Array]:
    """Balls of `radius` centred on an axis, from end to end of a core of `half_length`, at most a
    radius apart (so together they fill the core's middle, not only its ends)."""
    reach = max(half_length - radius, 0.0)
    k = 1 + int(np.ceil(2 * reach / max(radius, 1e-9))) if reach > 0 else 1
    centres = np.zeros((k, 3))
    centres[:, axis] = np.linspace(-reach, reach, k) if k > 1 else 0.0
    return centres, np.full(k, radius - INNER_MARGIN)


def inscribe_shape(geometry: fcl.CollisionGeometry, center: Array, half: Array) -> tuple[Array, Array]:
    """(centres (k, 3), radii (k,)) of balls inside a solid primitive (in its frame), each shrunk by
    `INNER_MARGIN`; none for a mesh or a convex piece, whose inside is not known here."""
    if isinstance(geometry, fcl.Sphere):
        return np.zeros((1, 3)), np.array([float(geometry.radius) - INNER_MARGIN])
    if isinstance(geometry, fcl.Cylinder):
        radius, length = float(geometry.radius), float(geometry.lz) / 2
        return _along(length, min(radius, length), 2)
    if isinstance(geometry, fcl.Box):
        half = np.asarray(half, dtype=np.float64)
        axis = int(np.argmax(half))
        centres, radii = _along(float(half[axis]), float(np.min(half)), axis)
        return centres + np.asarray(center, dtype=np.float64), radii
    return np.zeros((0, 3)), np.zeros(0)


@dataclass(frozen=True)
class SphereModel:
    """Spheres of every shape, in the shapes' frames (grouped by shape, in shape order), and the sphere
    pairs of the shape pairs that may collide with each other (grouped by shape pair, in pair order)."""

    shape: NDArray[np.intp]  # (m,) which shape each sphere covers
    local: Array  # (m, 4): homogeneous centres in their shape's frame
    radius: Array  # (m,)
    pair_a: NDArray[np.intp]  # sphere pairs to test for self-collision
    pair_b: NDArray[np.intp]
    shape_start: NDArray[np.intp]  # (shapes + 1,): where each shape's spheres begin (and end, last entry)
    pair_start: NDArray[np.intp]  # (self pairs + 1,): where each shape pair's sphere pairs begin (and end)
    # Per shape: whether its spheres' centres lie inside it (a sphere, a cylinder, a box: their slices'
    # centres are on the axis or inside the box). A mesh's bounding box slices may centre outside it.
    inner: NDArray[np.bool_]
    # Inner balls (`inscribe_shape`), grouped by shape: where each shape's begin (and end, last entry).
    ball_local: Array  # (b, 4): homogeneous centres in their shape's frame
    ball_radius: Array  # (b,)
    ball_start: NDArray[np.intp]  # (shapes + 1,)
    # Per shape, a sphere holding all its spheres (in its frame): where that one touches nothing, none
    # of them does, so a check clears a shape at once. Grown a hair past the farthest sphere's rim, so
    # that rounding in placing it never clears what a sphere inside it touches.
    bound_center: Array  # (shapes, 3)
    bound_radius: Array  # (shapes,)

    @classmethod
    def fit(
        cls, geometries: list[fcl.CollisionGeometry], centers: Array, halves: Array,
        self_pairs: tuple[tuple[int, int], ...],
    ) -> SphereModel:
        shape, local, radius, ball_local, ball_radius, ball_count = [], [], [], [], [], []
        inner = np.array([isinstance(g, fcl.Sphere | fcl.Cylinder | fcl.Box) for g in geometries], dtype=bool)
        for s, (g, c, h) in enumerate(zip(geometries, centers, halves)):
            cs, rs = cover_shape(g, c, h)
            shape += [s] * len(rs)
            local += [[*p, 1.0] for p in cs]
            radius += rs.tolist()
            bc, br = inscribe_shape(g, c, h)
            keep = br > 0
            ball_local += [[*p, 1.0] for p in bc[keep]]
            ball_radius += br[keep].tolist()
            ball_count.append(int(keep.sum()))
        shapes = np.array(shape, dtype=np.intp)
        of = [np.flatnonzero(shapes == s) for s in range(len(geometries))]
        pa = [i for a, b in self_pairs for i in of[a] for _ in of[b]]
        pb = [j for a, b in self_pairs for _ in of[a] for j in of[b]]
        counts = [len(of[a]) * len(of[b]) for a, b in self_pairs]
        xyz, radii = np.array(local).reshape(-1, 4)[:, :3], np.array(radius)
        bound_center = np.array([(xyz[o].min(axis=0) + xyz[o].max(axis=0)) / 2 for o in of]).reshape(-1, 3)
        bound_radius = np.array([np.max(np.linalg.norm(xyz[o] - c, axis=1) + radii[o])
                                 for o, c in zip(of, bound_center)])
        return cls(
            shapes, np.array(local).reshape(-1, 4), np.array(radius), np.array(pa, dtype=np.intp),
            np.array(pb, dtype=np.intp), np.concatenate([[0], np.cumsum([len(o) for o in of])]).astype(np.intp),
            np.concatenate([[0], np.cumsum(counts)]).astype(np.intp),
            inner, np.array(ball_local, dtype=np.float64).reshape(-1, 4), np.array(ball_radius, dtype=np.float64),
            np.concatenate([[0], np.cumsum(ball_count)]).astype(np.intp), bound_center,
            bound_radius * (1 + 1e-9) + 1e-9,
        )
