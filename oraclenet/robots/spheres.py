"""A conservative sphere model of a robot's collision shapes, checked in numpy for whole batches (as VAMP
and cuRobo do): the first, cheap stage of a URDF arm's collision check.

A sphere shape is its own sphere. A cylinder is cut into `k` equal slices along its axis, each covered
by the sphere through its rims. Anything else (a box, a mesh) is covered through its bounding box in
the shape's frame: cut into `k` equal slices along the box's longest axis, each covered by the sphere
through its corners, so the spheres cover the box and the geometry inside it. A shape whose spheres touch no obstacle
box is clear of it, and two shapes whose spheres do not touch are clear of each other: the exact test
is needed only for the pairs the spheres cannot clear (and the caller's other cheap test, the shapes'
world boxes, clears some of those too).
"""

from __future__ import annotations

from dataclasses import dataclass

import fcl
import numpy as np
from numpy.typing import NDArray

__all__ = ["SphereModel", "cover_box", "cover_shape"]

Array = NDArray[np.float64]
MAX_SPHERES = 8  # per shape: beyond that, the exact test is cheaper than more spheres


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


@dataclass(frozen=True)
class SphereModel:
    """Spheres of every shape, in the shapes' frames (grouped by shape, in shape order), and the sphere
    pairs of the shape pairs that may collide with each other (grouped by shape pair, in pair order)."""

    shape: NDArray[np.intp]  # (m,) which shape each sphere covers
    local: Array  # (m, 4): homogeneous centres in their shape's frame
    radius: Array  # (m,)
    pair_a: NDArray[np.intp]  # sphere pairs to test for self-collision
    pair_b: NDArray[np.intp]
    shape_start: NDArray[np.intp]  # where each shape's spheres begin
    pair_start: NDArray[np.intp]  # where each shape pair's sphere pairs begin
    # Per shape: whether its spheres' centres lie inside it (a sphere, a cylinder, a box: their slices'
    # centres are on the axis or inside the box). A mesh's bounding box slices may centre outside it.
    inner: NDArray[np.bool_]

    @classmethod
    def fit(
        cls, geometries: list[fcl.CollisionGeometry], centers: Array, halves: Array,
        self_pairs: tuple[tuple[int, int], ...],
    ) -> SphereModel:
        shape, local, radius = [], [], []
        inner = np.array([isinstance(g, fcl.Sphere | fcl.Cylinder | fcl.Box) for g in geometries], dtype=bool)
        for s, (g, c, h) in enumerate(zip(geometries, centers, halves)):
            cs, rs = cover_shape(g, c, h)
            shape += [s] * len(rs)
            local += [[*p, 1.0] for p in cs]
            radius += rs.tolist()
        shapes = np.array(shape, dtype=np.intp)
        of = [np.flatnonzero(shapes == s) for s in range(len(geometries))]
        pa = [i for a, b in self_pairs for i in of[a] for _ in of[b]]
        pb = [j for a, b in self_pairs for _ in of[a] for j in of[b]]
        counts = [len(of[a]) * len(of[b]) for a, b in self_pairs]
        return cls(
            shapes, np.array(local).reshape(-1, 4), np.array(radius), np.array(pa, dtype=np.intp),
            np.array(pb, dtype=np.intp), np.array([o[0] for o in of], dtype=np.intp),
            np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.intp) if counts else np.zeros(0, np.intp),
            inner,
        )

    def world(self, placed: Array) -> Array:
        """(n, m, 3): every sphere's centre for shapes placed at `placed` (n, shapes, 4, 4)."""
        centres: Array = np.einsum("nmij,mj->nmi", placed[:, self.shape, :3, :], self.local)
        return centres

    def shapes_touch_boxes(
        self, world: Array, config: NDArray[np.intp], shape: NDArray[np.intp], lo: Array, hi: Array
    ) -> NDArray[np.bool_]:
        """(k,) whether the spheres of shape[i] in configuration config[i] touch the box [lo[i], hi[i]];
        False is certain: that shape clears that box. Only the k pairs asked about are computed."""
        spheres, owner, starts = self._spheres_of(shape)
        c = world[config[owner], spheres]
        gap = c - np.clip(c, lo[owner], hi[owner])
        hit = np.einsum("kd,kd->k", gap, gap) <= self.radius[spheres] ** 2
        return _any_per_group(hit, starts, len(shape))

    def centres_inside_boxes(
        self, world: Array, config: NDArray[np.intp], shape: NDArray[np.intp], lo: Array, hi: Array
    ) -> NDArray[np.bool_]:
        """(k,) whether a sphere centre of shape[i] in configuration config[i] lies strictly inside the box
        (lo[i], hi[i]), for shapes whose centres are inside them (`inner`; False for the others): True is
        certain, that shape meets whatever solid fills that box."""
        out = np.zeros(len(shape), dtype=bool)
        keep = np.flatnonzero(self.inner[shape])
        if not keep.size:
            return out
        config, shape, lo, hi = config[keep], shape[keep], lo[keep], hi[keep]
        spheres, owner, starts = self._spheres_of(shape)
        c = world[config[owner], spheres]
        inside = np.all((c > lo[owner]) & (c < hi[owner]), axis=1)
        out[keep] = _any_per_group(inside, starts, len(shape))
        return out

    def _spheres_of(self, shape: NDArray[np.intp]) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
        """The spheres of every shape[i], flat: (sphere rows, their i, where each i's rows start)."""
        counts = np.diff(np.append(self.shape_start, len(self.shape)))[shape]
        return _expand(self.shape_start[shape], counts)

    def pairs_touch(self, world: Array, config: NDArray[np.intp], pair: NDArray[np.intp]) -> NDArray[np.bool_]:
        """(k,) whether the spheres of self pair[i] touch each other in configuration config[i]."""
        counts = np.diff(np.append(self.pair_start, len(self.pair_a)))[pair]
        rows, owner, starts = _expand(self.pair_start[pair], counts)
        a, b = self.pair_a[rows], self.pair_b[rows]
        d = world[config[owner], a] - world[config[owner], b]
        hit = np.einsum("kd,kd->k", d, d) <= (self.radius[a] + self.radius[b]) ** 2
        return _any_per_group(hit, starts, len(pair))


def _expand(first: NDArray[np.intp], counts: NDArray[np.intp]) -> tuple[NDArray[np.intp], NDArray[np.intp],
                                                                          NDArray[np.intp]]:
    """Rows first[i] .. first[i] + counts[i] − 1 of every group i, flat: (rows, their group, group starts)."""
    owner = np.repeat(np.arange(len(first)), counts)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.intp) if len(counts) else np.zeros(0, np.intp)
    rows = first[owner] + (np.arange(len(owner)) - starts[owner])
    return rows, owner, starts


def _any_per_group(hit: NDArray[np.bool_], starts: NDArray[np.intp], groups: int) -> NDArray[np.bool_]:
    if groups == 0:
        return np.zeros(0, dtype=bool)
    out: NDArray[np.bool_] = np.logical_or.reduceat(hit, starts)
    return out
